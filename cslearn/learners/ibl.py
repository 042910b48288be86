"""IBL (section 2.2): nearest neighbour with Euclidean distance, as a framework instance.

It measures every feature before predicting (a void class prediction until then),
predicts the class of the nearest saved example (ties: most common, then alphabetical),
and saves only the examples it mispredicted.
"""

from __future__ import annotations

from ..framework import Notes, ObjectState
from ..library import IntArray
from .distance import InstanceLearner, distances, nearest_class


class IBL(InstanceLearner[Notes, IntArray]):
    """IBL over the learner's features (no parameters)."""

    name = "ibl"

    def new_notes(self) -> Notes:
        return Notes()

    def identify(self, state: ObjectState[Notes]) -> IntArray:
        return self.library.indices_without(state.excluded)

    def predict(self, state: ObjectState[Notes], idx: IntArray) -> str | None:
        if state.untried(self.features):
            return None  # measure everything first
        d = distances(self.library, idx, state.values)
        return nearest_class(self.library, idx, d.now)

    def select(self, state: ObjectState[Notes], idx: IntArray) -> str | None:
        return state.next_of_all(self.features)

    def discriminate(self, state: ObjectState[Notes], error: bool) -> str | None:
        return None  # every feature is known already
