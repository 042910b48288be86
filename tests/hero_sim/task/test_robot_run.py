"""End to end: CS-HERO learns on the simulated robot (issue 5), checked against physics."""

from __future__ import annotations

import dataclasses
import json
import textwrap

import pytest

from hero_sim.cli import main
from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import run_robot
from hero_sim.task.classes import parse_grasp_label

pytestmark = pytest.mark.physics  # MuJoCo simulations

SMALL = """
kind = "robot"
description = "three objects, noise off"
seed = 3
learners = ["cs-id3", "id3"]
training = ["soda-can-upright", "tumbler-16oz-upright", "closed-box-11x9x12"]
start_distances = [35]
start_orientations = [250]
noise = false
grasp_costs = "table5"
window = 6
max_objects = 40
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("scen") / "small.toml"
    path.write_text(SMALL)
    scenario = load_scenario(str(path))
    doc = run_robot(scenario, scenario.learners, scenario.seed, progress=False)
    return scenario, doc


def test_learning_converges_and_errors_stop(small):
    _, doc = small
    for name in ("cs-id3", "id3"):
        block = doc["learners"][name]
        assert block["converged_runs"] == 1, name
        trace = block["trace"]
        prefix = int(block["examples"])
        # After the prefix (the convergence window) no object is mispredicted.
        assert trace[prefix:], name
        assert not any(item["error"] for item in trace[prefix:]), name
        assert block["total_errors"] >= 1  # the first object has no prediction


def test_cs_id3_measures_fewer_features_and_pays_less_than_id3(small):
    _, doc = small
    cs, id3 = doc["learners"]["cs-id3"], doc["learners"]["id3"]
    assert cs["features_per_example"] < id3["features_per_example"]
    assert id3["features_per_example"] == 72
    assert cs["avg_cost"] < 0.5 * id3["avg_cost"]


def test_every_grasp_attempt_in_the_trace_is_confirmed_by_physics(small):
    """A fresh referee (no shared memo) re-simulates each attempt: same outcome."""
    from hero_sim.grasping.referee import Referee

    scenario, doc = small
    fresh = Referee()
    objects = scenario.objects()
    checked = 0
    for item in doc["learners"]["cs-id3"]["trace"]:
        for g in item["grasps"]:
            if g.get("held") or not g.get("seconds", 1) and "not executed" in g["cause"]:
                continue  # not executed: the object was already in the hand
            proc, theta = parse_grasp_label(g["label"])
            if proc == "No-Grab":
                succeeded = any(
                    fresh.attempt(objects[item["object"]], p, t).success
                    for t in (0, 90, 180, 270)
                    for p in (
                        "Front-Pinch",
                        "Front-Wrap",
                        "Top-Pinch",
                        "Top-Vert-Grip",
                        "Top-Hor-Grip",
                    )
                )
                assert g["success"] == (not succeeded)
            else:
                out = fresh.attempt(objects[item["object"]], proc, g["approach"])
                assert out.success == g["success"], (item["object"], g)
            checked += 1
    assert checked >= len(doc["learners"]["cs-id3"]["trace"])


def test_trace_lists_moves_procedures_and_grasps(small):
    _, doc = small
    item = next(i for i in doc["learners"]["cs-id3"]["trace"] if i["measured"])
    assert item["moves"] and {"from", "to", "seconds"} <= set(item["moves"][0])
    assert item["procedures"]
    measured_cost = sum(m["cost"] for m in item["measured"])
    grasp_cost = sum(g["seconds"] for g in item["grasps"])
    assert item["cost"] == pytest.approx(measured_cost + grasp_cost)


def _write(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(textwrap.dedent(text))
    return str(p)


@pytest.mark.parametrize(
    "change, words",
    [
        (
            'training = ["soda-can-upright", "no-such-thing"]',
            ["training[1]", "no-such-thing", "soda-can-lying"],
        ),
        ('learners = ["cs-id4"]', ["learners[0]", "cs-id4", "cs-ibl"]),
        ("start_distances = [3]", ["start_distances[0]", "inside", "closed-box-11x9x12"]),
        ("orders = -2", ["orders", "[1, "]),
        ('grasp_costs = "free"', ["grasp_costs", "ignore", "table5"]),
        ("test_passes = 2", ["test_passes", "needs test objects"]),
        ("test_passes = 0", ["test_passes", "[1, "]),
        (
            'params = { cs-id3 = { identification = "tree" } }',
            ["params.cs-id3", "'path' or 'distance'"],
        ),
    ],
)
def test_invalid_scenarios_are_rejected_with_exit_status_2(tmp_path, capsys, change, words):
    lines = [
        ln
        for ln in SMALL.strip().splitlines()
        if not ln.startswith(change.split("=")[0].strip() + " ")
    ]
    path = _write(tmp_path, "\n".join(lines + [change]) + "\n")
    assert main(["run", path, "--no-rrd", "--quiet", "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "bad.toml" in err
    for w in words:
        assert w in err, (w, err)


def test_cli_runs_writes_the_document_and_a_recording(tmp_path, capsys):
    from hero_sim.recording.reader import read_recording

    scen = _write(tmp_path, SMALL.replace('learners = ["cs-id3", "id3"]', 'learners = ["cs-id3"]'))
    out, rrd = tmp_path / "doc.json", tmp_path / "run.rrd"
    assert (
        main(["run", scen, "--json", str(out), "--rrd", str(rrd), "--quiet", "--workers", "1"]) == 0
    )
    doc = json.loads(out.read_text())
    assert doc["kind"] == "robot"
    trace = doc["learners"]["cs-id3"]["trace"]
    rec = read_recording(rrd)
    for path in (
        "world/robot/base",
        "world/object",
        "world/sonar/rays",
        "vision/image",
        "tree/text",
        "log",
        "plots/cumulative_errors",
    ):
        assert any(p == path or p.startswith(path + "/") for p in rec["entity_paths"]), path
    assert rec["objects"] == list(range(len(trace)))
    # Every measured procedure's pings are in the recording; every grasp attempt is logged.
    # Every procedure the trace says ran on an object has its pings on that object's index.
    ran = {(item["index"] - 1, p) for item in trace for p in item["procedures"]}
    assert ran == {(p["object"], p["procedure"]) for p in rec["pings"]}
    n_attempts = sum(len(item["grasps"]) for item in trace)
    assert sum(line["text"].startswith("grasp ") for line in rec["log"]) == n_attempts


def _stable(doc):
    """The document without wall-clock figures (they differ from run to run)."""
    doc = json.loads(json.dumps(doc))
    doc.pop("wall_seconds", None)
    return doc


def test_same_seed_same_result_serial_and_in_a_process_pool(tmp_path):
    from hero_sim.sweep import ProcessExecutor

    path = tmp_path / "two.toml"
    path.write_text(
        SMALL.replace("start_orientations = [250]", "start_orientations = [0, 250]").replace(
            "noise = false", "noise = true"
        )
    )
    scenario = load_scenario(str(path))
    learners = ["cs-id3"]
    first = run_robot(scenario, learners, 5, progress=False)
    again = run_robot(scenario, learners, 5, progress=False)
    pooled = run_robot(scenario, learners, 5, progress=False, executor=ProcessExecutor(2))
    assert first["learners"]["cs-id3"]["runs"] == 2
    assert _stable(first) == _stable(again) == _stable(pooled)
    other = run_robot(scenario, learners, 6, progress=False)
    # Another seed draws other sonar noise, so some measured value differs.
    values = lambda d: [m["value"] for i in d["learners"]["cs-id3"]["trace"] for m in i["measured"]]  # noqa: E731
    assert values(other) != values(first)


def test_a_saved_library_lets_the_next_session_start_trained(tmp_path, capsys):
    scen = _write(tmp_path, SMALL.replace('learners = ["cs-id3", "id3"]', 'learners = ["cs-id3"]'))
    lib = tmp_path / "lib.json"
    common = ["--no-rrd", "--quiet", "--workers", "1"]
    assert (
        main(["run", scen, "--save-library", str(lib), "--json", str(tmp_path / "a.json"), *common])
        == 0
    )
    first = json.loads((tmp_path / "a.json").read_text())["learners"]["cs-id3"]
    assert first["total_errors"] >= 1 and lib.is_file()
    assert (
        main(["run", scen, "--library", str(lib), "--json", str(tmp_path / "b.json"), *common]) == 0
    )
    again = json.loads((tmp_path / "b.json").read_text())["learners"]["cs-id3"]
    assert again["total_errors"] == 0  # it already knows these objects
    lib.write_text(lib.read_text()[:50])  # a truncated file
    capsys.readouterr()
    assert main(["run", scen, "--library", str(lib), *common]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "lib.json" in err


def test_an_unstable_grasp_simulation_stops_with_a_clear_error(monkeypatch):
    """A grasp whose simulation raised MuJoCo warnings is never learned from."""
    from hero_sim.errors import SimulationError
    from hero_sim.grasping.controllers import GraspOutcome
    from hero_sim.grasping.referee import Referee
    from hero_sim.task.environment import RobotEnvironment
    from hero_sim.world.catalog import get_object

    def unstable(self, obj, procedure, theta_deg, placement=None, **_):
        return GraspOutcome(
            True,
            None,
            0.1,
            5.0,
            0.0,
            procedure=procedure,
            theta_deg=theta_deg,
            warnings={"mjWARN_BADQACC": 1},
        )

    monkeypatch.setattr(Referee, "attempt", unstable)
    env = RobotEnvironment(
        {"soda-can-upright": get_object("soda-can-upright")}, noise=False, grasp_costs="table5"
    )
    with pytest.raises(SimulationError, match="soda-can-upright.*unstable.*BADQACC"):
        env.grasp("soda-can-upright", "Front-Wrap", 0)


def test_test_passes_present_the_test_objects_again_to_a_learner_that_kept_learning(tmp_path):
    text = (
        SMALL.replace('learners = ["cs-id3", "id3"]', 'learners = ["cs-id3"]')
        + 'test = ["soda-bottle-upright", "closed-box-10x10x10", "magazine-box-upright-up"]\n'
        + "test_passes = 2\n"
    )
    path = tmp_path / "passes.toml"
    path.write_text(text)
    scenario = load_scenario(str(path))
    test = run_robot(scenario, ["cs-id3"], scenario.seed, progress=False)["learners"]["cs-id3"][
        "test"
    ]
    first, (again,) = test, test["repeats"]
    assert again["pass"] == 2 and len(again["objects"]) == len(first["objects"]) == 3
    for block in (first, again):
        assert block["first_attempt_success"] == sum(
            o["first_attempt_success"] for o in block["objects"]
        )
        assert block["per_run"] == [block["first_attempt_success"]]  # one run
    # What pass 1's failures and recoveries taught it: far fewer attempts the second time
    # (noise off, so the objects read the same).
    attempts = [sum(len(o["attempts"]) for o in b["objects"]) for b in (first, again)]
    assert attempts[1] < attempts[0]


def test_a_sweep_file_resumes_only_under_the_settings_that_wrote_it(tmp_path):
    import dataclasses

    from hero_sim.scenarios.robot import settings_digest

    path = tmp_path / "s.toml"
    path.write_text(SMALL)
    a, b = load_scenario(str(path)), load_scenario(str(path))
    assert settings_digest(a) == settings_digest(b)
    assert settings_digest(dataclasses.replace(a, description="other words")) == settings_digest(a)
    for change in ({"window": 7}, {"noise": True}, {"orders": 2}):
        assert settings_digest(dataclasses.replace(a, **change)) != settings_digest(a), change
    # A second test pass needs test objects (validation refuses it without them).
    tested = dataclasses.replace(a, test=("soda-can-lying",))
    assert settings_digest(tested) != settings_digest(a)
    assert settings_digest(dataclasses.replace(tested, test_passes=2)) != settings_digest(tested)


VARIED = """
kind = "robot"
description = "two objects, the world varies, failures leave their effects"
seed = 4
learners = ["cs-id3"]
training = ["soda-can-lying", "soda-can-upright"]
start_distances = [35]
start_orientations = [250]
noise = true
placement_yaw = "random"
execution_noise = true
failure_effects = "physical"
grasp_costs = "table5"
window = 2
max_objects = 4
"""


def test_same_seed_same_result_where_the_world_varies(tmp_path):
    """Placements, execution errors and physical failure effects all flow from the seed:
    serial, again, and in a process pool give the same document."""
    from hero_sim.sweep import ProcessExecutor

    path = tmp_path / "varied.toml"
    path.write_text(VARIED)
    scenario = load_scenario(str(path))
    first = run_robot(scenario, ["cs-id3"], 4, progress=False)
    again = run_robot(scenario, ["cs-id3"], 4, progress=False)
    pooled = run_robot(
        dataclasses.replace(scenario, orders=2),
        ["cs-id3"],
        4,
        progress=False,
        executor=ProcessExecutor(2),
    )
    assert _stable(first) == _stable(again)
    trace = first["learners"]["cs-id3"]["trace"]
    placements = [item["placement"] for item in trace]
    assert len({(p["x_in"], p["y_in"], p["yaw_deg"]) for p in placements}) == len(trace)
    # The pooled sweep's first order is the serial run (its second order is another).
    assert (
        _stable(pooled)["learners"]["cs-id3"]["trace"]
        == _stable(first)["learners"]["cs-id3"]["trace"]
    )
    # Every attempt started from the state it was in: after a physical failure, the next
    # attempt on that object starts where the last one left it.
    for item in trace:
        for before, after in zip(item["grasps"], item["grasps"][1:]):
            if "left_at" in before and "start" in after:
                assert after["start"]["moved_to"] == before["left_at"]["moved_to"]
