"""Grasp classes: the names the learners predict and the probe executes.

A class is a Table 5 procedure with its approach position: ``Front-Wrap@6in,90deg``, or
``Front-Wrap@6in,*`` when the procedure works from every approach orientation (the
paper's "don't care"), or ``No-Grab`` (do nothing).

The class saved after a success is what the robot can know (:func:`saved_label`): the
procedure and the approach it used (``Top-Hor-Grip@6in,180deg``). It saves ``*`` only
with evidence of its own:

* overhead vision saw a round footprint (its sighting says ``round``, or the
  silhouette's extent from its centre varies by at most :data:`ROUND_SPREAD_M` over all
  directions: an upright can or cup), so no approach differs from another; or
* its own successes with the procedure, on descriptions that match this one (every
  feature both measured agrees within its expected error, at least one shared), came
  from all four approach orientations -- each success counts for the approach it ran
  from, also one saved as ``*`` (a round can's ``*`` counting for all four would pass
  to a lying can that shares one value with it, where other approaches fail).

**Several grasps may work on one object** (an upright can takes a Front-Wrap or a
Top-Hor-Grip), so what works is a set, and one rule (:func:`save_rule`) decides what is
saved after every success, in every robot scenario:

* the classes seen to work are the class of the grasp that succeeded (its procedure
  from the approach it was executed from) and the ``*`` class when :func:`saved_label`
  names one; the class of every approach only when vision saw a round footprint (any
  approach is the same one). A class that failed on this presentation is never among
  them, nor is its procedure's ``*``;
* the saved class is the one of those that the robot's earlier successes on matching
  descriptions were saved as most often (ties: Table 5's order), so an object is saved
  under the class its matching examples already carry whenever that class worked now;
  with no such success it is the class :func:`saved_label` names.

The example keeps the other classes seen to work (:attr:`cslearn.library.Example.works`)
and the learners read the set: a tree leaf takes a class seen to work on all its
examples where one exists, so a ``Front-Wrap@6in,*`` and a ``Front-Wrap@6in,90deg``
example of one object agree on ``Front-Wrap@6in,90deg`` instead of splitting the tree.

The referee's view of all 20 grasps is a test oracle and the grasp matrix's business;
the robot never reads it to name a class.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Sequence

import numpy as np

from cslearn.errors import UnknownNameError
from hero_sim.grasping.table5 import APPROACHES, GRASP_DISTANCE_IN, GRASP_SECONDS, NO_GRAB
from hero_sim.grasping.table5 import GRASPS as GRASP_PROCEDURES

__all__ = [
    "APPROACHES",
    "GRASP_DISTANCE_IN",
    "GRASP_PROCEDURES",
    "GRASP_SECONDS",
    "NO_GRAB",
    "grasp_label",
    "parse_grasp_label",
    "grasp_labels",
    "saved_label",
    "covered",
    "save_rule",
    "round_footprint",
    "ROUND_SPREAD_M",
]

_LABEL = re.compile(r"^(?P<proc>[A-Za-z-]+)@6in,(?:(?P<theta>\d+)deg|\*)$")


def grasp_label(procedure: str, theta: int | None) -> str:
    """The class name of ``procedure`` from approach ``theta`` (None: any orientation)."""
    if procedure == NO_GRAB:
        return NO_GRAB
    where = "*" if theta is None else f"{int(theta)}deg"
    return f"{procedure}@{GRASP_DISTANCE_IN}in,{where}"


def parse_grasp_label(label: str) -> tuple[str, int | None]:
    """(procedure, approach orientation or None for ``*``) of a class name."""
    if label == NO_GRAB:
        return NO_GRAB, None
    m = _LABEL.match(label)
    if (
        m
        and m["proc"] in GRASP_PROCEDURES
        and (m["theta"] is None or int(m["theta"]) in APPROACHES)
    ):
        return m["proc"], None if m["theta"] is None else int(m["theta"])
    raise UnknownNameError("grasp class", label, grasp_labels())


def grasp_labels(no_grab_first: bool = True) -> list[str]:
    """Every class, in the order a guess tries them.

    The procedures in Table 5 order from each approach orientation; No-Grab first when a
    teacher verifies it (doing nothing costs nothing), last when the robot has to pay for
    the verdict in attempts (it concludes No-Grab once every grasp has failed).
    """
    grasps = [grasp_label(p, t) for p in GRASP_PROCEDURES for t in APPROACHES]
    return [NO_GRAB] + grasps if no_grab_first else grasps + [NO_GRAB]


#: A footprint whose extent from its centre varies by at most this (m) over all
#: directions is round: two fine-window pixels (1.5 mm each) of quantisation. Upright
#: cans, bottles and cups measure 1.0-1.6 mm; the most nearly round box in the catalog
#: (2x2x2 in) about 10 mm.
ROUND_SPREAD_M = 0.003


def round_footprint(support_m) -> bool:
    """Whether overhead vision's support function (extent from the centre along each
    direction, m) describes a round footprint."""
    support = np.asarray(support_m, float)
    return bool(support.size) and float(support.max() - support.min()) <= ROUND_SPREAD_M


def saved_label(procedure: str, theta: int, approaches: Iterable[int], round_seen: bool) -> str:
    """The class saved after ``procedure`` succeeded from ``theta`` (see the module doc).

    Args:
        approaches: approach orientations the robot's own matching successes of
            ``procedure`` came from (``theta`` is added).
        round_seen: overhead vision saw a round footprint.
    """
    seen = set(approaches) | {theta}
    if round_seen or seen >= set(APPROACHES):
        return grasp_label(procedure, None)
    return grasp_label(procedure, theta)


def covered(label: str) -> set[str]:
    """The classes a success saved as ``label`` shows to work: itself, and for a ``*``
    class (it works from every approach) the class of each approach."""
    procedure, theta = parse_grasp_label(label)
    if procedure == NO_GRAB or theta is not None:
        return {label}
    return {label} | {grasp_label(procedure, t) for t in APPROACHES}


def table5_order(label: str) -> tuple[int, int]:
    """Sort key of Table 5's order: the procedure, then ``*`` before each approach."""
    procedure, theta = parse_grasp_label(label)
    rank = GRASP_PROCEDURES.index(procedure) if procedure in GRASP_PROCEDURES else -1
    return rank, -1 if theta is None else APPROACHES.index(theta)


def save_rule(
    procedure: str,
    theta: int,
    default: str,
    carried: Sequence[str],
    failed: Iterable[tuple[str, int]] = (),
    round_seen: bool = False,
) -> tuple[str, frozenset[str]]:
    """The class to save after ``procedure`` from ``theta`` succeeded, and the other
    classes seen to work on the object (see the module doc).

    Args:
        procedure, theta: the grasp that succeeded and the approach it came from.
        default: the class :func:`saved_label` names for the success.
        carried: the classes the robot saved for its earlier successes on matching
            descriptions (one per success).
        failed: the (procedure, approach) pairs that failed on this presentation.
        round_seen: vision saw a round footprint.
    """
    refused: set[str] = set()
    for p, t in failed:
        refused |= {grasp_label(p, t), grasp_label(p, None)}
    now = {grasp_label(procedure, theta), default}
    if round_seen:
        now |= covered(default)
    now -= refused - {grasp_label(procedure, theta)}
    votes = Counter(c for c in carried if c in now)
    if votes:
        saved = min(votes, key=lambda c: (-votes[c], table5_order(c)))
    else:
        saved = default if default in now else grasp_label(procedure, theta)
    return saved, frozenset(now - {saved})
