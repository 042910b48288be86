"""What the task layer keeps of a grasp: the memo's records survive their JSON form with
the centring error, and the recording's log line says it."""

from __future__ import annotations

import numpy as np

from hero_sim import events as ev
from hero_sim.recording.draw import grasp_text
from hero_sim.task.knowledge import GraspRecord, ObjectKnowledge


def knowledge(grasps) -> ObjectKnowledge:
    return ObjectKnowledge(
        slug="can",
        center=(0.0, 0.0),
        axis_deg=0.0,
        support_deg=np.array([0.0, 90.0]),
        support_m=np.array([0.03, 0.03]),
        grasps=grasps,
    )


def test_records_keep_the_centring_error_through_json():
    k = knowledge(
        {
            ("Front-Wrap", 0): GraspRecord(True, "", 1.37),
            ("Front-Pinch", 90): GraspRecord(False, "pushed", None),
        }
    )
    back = ObjectKnowledge.from_json(k.to_json())
    assert back.grasps == k.grasps
    # A row written without the centring error reads it as unknown.
    old = k.to_json()
    old["grasps"] = [row[:4] for row in old["grasps"]]
    assert ObjectKnowledge.from_json(old).grasps[("Front-Wrap", 0)] == GraspRecord(True, "")


def test_the_log_line_gives_the_centring_error_when_the_fingers_closed():
    level, line = grasp_text(ev.GraspAttempted(1.0, "Front-Wrap@6in,0deg", True, "", 12.0, 2.46))
    assert level == "INFO" and "2.5 mm off the object's centre" in line
    _, none = grasp_text(ev.GraspAttempted(1.0, "Front-Wrap@6in,0deg", False, "pushed", 12.0))
    assert "mm off" not in none
