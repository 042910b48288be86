"""`cshero run`: tables, the JSON document on stdout with `--json -`, exit status 2."""

import argparse
import json
import os
from pathlib import Path

import pytest

from hero_sim.cli import main, parsers
from hero_sim.cli import run as cli_run
from hero_sim.errors import CSHeroError
from hero_sim.sweep import ProcessExecutor, SweepOptions

KEYS = {
    "avg_cost",
    "total_errors",
    "examples",
    "library_size",
    "total_cost",
    "features_per_example",
    "asymptotic_avg_cost",
    "runs",
    "converged_runs",
}


@pytest.fixture(scope="module")
def simple_doc(tmp_path_factory):
    path = tmp_path_factory.mktemp("out") / "simple.json"
    rrd = path.with_suffix(".rrd")
    assert main(["run", "simple_example", "--json", str(path), "--rrd", str(rrd)]) == 0
    return json.loads(path.read_text()) | {"_rrd": str(rrd)}


def test_simple_example_document(simple_doc):
    assert simple_doc["scenario"] == "simple_example" and simple_doc["kind"] == "simple"
    assert set(simple_doc["learners"]) == {"cs-id3", "id3", "cs-ibl", "ibl"}
    cs = simple_doc["learners"]["cs-id3"]
    assert set(cs) >= KEYS
    assert (cs["total_errors"], cs["total_cost"], cs["examples"]) == (5, 1600, 7)
    t = cs["trace"][3]
    assert t["object"] == "tennis-can" and t["predicted"] == "Small-Cup-Grasp"
    assert [m["feature"] for m in t["measured"]] == ["Depth", "Width"] and t["cost"] == 300
    assert simple_doc["learners"]["id3"]["total_cost"] == 3000


def test_simple_example_is_recorded_object_by_object(simple_doc):
    """The first learner's run (cs-id3) is recorded: one object per trace entry, every
    measurement and every attempt in the log."""
    from hero_sim.recording.reader import read_recording

    rec = read_recording(simple_doc["_rrd"])
    trace = simple_doc["learners"]["cs-id3"]["trace"]
    assert rec["objects"] == list(range(len(trace)))
    texts = [line["text"] for line in rec["log"]]
    assert sum(t.startswith("grasp ") for t in texts) == sum(len(i["attempts"]) for i in trace)
    assert sum(t.startswith("measure ") for t in texts) == sum(len(i["measured"]) for i in trace)
    assert rec["plots"]["cumulative_errors"][-1] == simple_doc["learners"]["cs-id3"]["total_errors"]


def test_json_to_stdout_and_tables_to_stderr(capsys):
    assert (
        main(
            ["run", "simple_example", "--learner", "id3", "--json", "-", "--seed", "3", "--no-rrd"]
        )
        == 0
    )
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert doc["seed"] == 3 and list(doc["learners"]) == ["id3"]
    assert "avg cost" in err and "id3" in err


def test_synthetic_grid_cells(tmp_path, capsys):
    path = tmp_path / "grid.toml"
    path.write_text(
        'kind = "synthetic"\nconcept = "A and (B or not C)"\nirrelevant = [0, 1]\n'
        "cost_conditions = [3]\nruns = 1\nwindow = 20\nmax_objects = 300\n"
    )
    assert main(["run", str(path), "--json", "-", "--no-rrd", "--workers", "1"]) == 0
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert [(c["irrelevant"], c["cost_condition"]) for c in doc["cells"]] == [(0, 3), (1, 3)]
    for cell in doc["cells"]:
        assert cell["optimal_cost"] > 0
        for block in cell["learners"].values():
            assert set(block) >= KEYS and "trace" not in block
    assert "optimal" in err


@pytest.mark.parametrize(
    "argv, words",
    [
        (["run", "nope"], "no such scenario"),
        (["run", "simple_example", "--learner", "c4.5"], "unknown learner 'c4.5'"),
    ],
)
def test_user_mistakes_exit_2_without_traceback(capsys, argv, words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err


@pytest.mark.slow
def test_synthetic_grid_in_a_process_pool_equals_serial(tmp_path):
    """The grid's cells run as a sweep (--workers 2): same cells as in-process, streamed."""
    path = tmp_path / "grid.toml"
    path.write_text(
        'kind = "synthetic"\nconcept = "A and B"\nirrelevant = [0, 1]\n'
        "cost_conditions = [2]\nruns = 1\nwindow = 20\nmax_objects = 200\n"
    )
    serial, pooled = tmp_path / "serial.json", tmp_path / "pooled.json"
    assert main(["run", str(path), "--json", str(serial), "--workers", "1", "--no-rrd"]) == 0
    assert (
        main(["run", str(path), "--json", str(pooled), "--workers", "2", "--no-rrd", "--quiet"])
        == 0
    )
    a, b = json.loads(serial.read_text()), json.loads(pooled.read_text())
    assert a["cells"] == b["cells"] and len(a["cells"]) == 2
    lines = (tmp_path / "pooled.jsonl").read_text().splitlines()
    assert len(lines) == 1 + 2  # header + one line per cell


def test_command_line_flags_become_sweep_options():
    parser = argparse.ArgumentParser()
    parsers.add_run_arguments(parser)
    opts = cli_run.sweep_options(parser.parse_args([]))
    assert opts == SweepOptions()
    assert opts.recording_paths(["a", "b"], "quickstart", 0) == [
        Path("runs/quickstart-0.rrd"),
        None,
    ]
    opts = cli_run.sweep_options(
        parser.parse_args(
            ["--no-rrd", "--workers", "3", "--resume", "--quiet", "--record-first", "4"]
        )
    )
    assert (opts.record, opts.workers, opts.resume, opts.quiet) == (False, 3, True, True)
    assert opts.recording_paths(["a"], "q", 0) == [None]
    assert isinstance(opts.make_executor(), ProcessExecutor)
    for bad, message in (
        ("--no-rrd --rrd x.rrd", "contradict"),
        ("--address auto", "--executor ray"),
    ):
        with pytest.raises(CSHeroError, match=message):
            cli_run.sweep_options(parser.parse_args(bad.split()))
    # Counts out of range are refused by the parser already, and by SweepOptions for
    # callers that build the options another way.
    for flag, value, message in (("workers", 0, "at least 1"), ("record_first", -2, "-1")):
        with pytest.raises(SystemExit):
            parser.parse_args([f"--{flag.replace('_', '-')}", str(value)])
        args = parser.parse_args([])
        setattr(args, flag, value)
        with pytest.raises(CSHeroError, match=message):
            cli_run.sweep_options(args)


def test_stdout_that_cannot_be_written_is_one_error_and_the_files_stay(tmp_path):
    """stdout to /dev/full, or closed: one line, exit 2; the result document written to a
    file before the report is kept."""
    import subprocess
    import sys

    code = "import sys; from hero_sim.cli import main; sys.exit(main(sys.argv[1:]))"
    doc = tmp_path / "doc.json"
    with open("/dev/full", "w") as full:
        p = subprocess.run(
            [sys.executable, "-c", code, "run", "simple_example", "--no-rrd", "--json", str(doc)],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
        )
    assert p.returncode == 2 and p.stderr.strip().splitlines() == [
        "cshero: error: cannot write to stdout: No space left on device"
    ]
    assert json.loads(doc.read_text())["scenario"] == "simple_example"
    p = subprocess.run(
        [sys.executable, "-c", code, "run", "simple_example", "--no-rrd", "--json", "-"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        pass_fds=(),
        preexec_fn=lambda: os.close(1),
    )
    assert p.returncode == 2 and "stdout is closed" in p.stderr, p.stderr
