"""cslearn: cost-sensitive learning of classification knowledge (Tan, 1993).

Pure learning: features, partial examples, the Table 1 framework, CS-ID3, CS-IBL, and
the ID3 / IBL baselines. Imports numpy only; never the simulator.

Example (section 2.1.1's first object, with a table-driven probe)::

    >>> from cslearn import CSID3, Feature, Kind, TableProbe, run_object
    >>> features = [Feature("Height", Kind.NUMERIC, cost=300, error=0.5, high=10)]
    >>> learner = CSID3(features)
    >>> probe = TableProbe(features, {"Height": 8}, label="Ball-Can-Grasp",
    ...                    labels=["Ball-Can-Grasp", "Small-Cup-Grasp"])
    >>> run_object(learner, probe).correct
    'Ball-Can-Grasp'
"""

from .errors import (
    CSLearnError,
    InvalidTypeError,
    InvalidValueError,
    LibraryFileError,
    UnknownNameError,
)
from .features import Feature, Kind, Value
from .framework import Learner, Notes, ObjectRecord, ObjectState, run_object
from .learners import CSIBL, CSID3, IBL, ID3, LEARNERS, make_learner
from .library import Example, Library
from .measures import MEASURES, choose, get_measure, information, norton, nunez, tan
from .probe import Attempt, Measurement, Probe, TableProbe
from .runs import RunResult, run_sequence

__all__ = [
    "CSID3",
    "CSIBL",
    "ID3",
    "IBL",
    "LEARNERS",
    "make_learner",
    "Learner",
    "ObjectState",
    "Notes",
    "Feature",
    "Kind",
    "Value",
    "Example",
    "Library",
    "run_object",
    "run_sequence",
    "ObjectRecord",
    "RunResult",
    "Probe",
    "TableProbe",
    "Measurement",
    "Attempt",
    "MEASURES",
    "get_measure",
    "choose",
    "tan",
    "nunez",
    "norton",
    "information",
    "CSLearnError",
    "UnknownNameError",
    "LibraryFileError",
    "InvalidValueError",
    "InvalidTypeError",
]
