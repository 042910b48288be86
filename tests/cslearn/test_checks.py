"""Every registered learner passes the framework's conformance check, and the check
catches the mistakes it names."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from cslearn.checks import LearnerCheckError, check_learner
from cslearn.features import Feature
from cslearn.learners import CSID3, IBL, LEARNERS


@pytest.mark.parametrize("name", sorted(LEARNERS))
def test_every_registered_learner_conforms(name):
    check_learner(LEARNERS[name])


class RenamesItsParameter(CSID3):
    name = "renames"

    def __init__(self, features: Sequence[Feature], depth: int = 0):
        super().__init__(features, lookahead=depth)  # stored as lookahead, not depth


class HidesParameters(CSID3):
    name = "hides"

    def __init__(self, features: Sequence[Feature], **options):
        super().__init__(features, **options)


class AcceptsAnything(IBL):
    name = "accepts"

    def __init__(self, features: Sequence[Feature], k: object = 1):
        super().__init__(features)
        self.k = k


class Forgetful(IBL):
    name = "forgetful"

    def update(self, state, error):
        return error  # says it saved the example, saves nothing


@pytest.mark.parametrize(
    "cls,words",
    [
        (RenamesItsParameter, "not stored under its own name"),
        (HidesParameters, "hide parameters"),
        (AcceptsAnything, "accepted"),
        (Forgetful, "did not grow"),
    ],
)
def test_the_check_names_the_broken_rule(cls, words):
    with pytest.raises(LearnerCheckError, match=words):
        check_learner(cls)
