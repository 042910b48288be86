"""Partial examples and the example library, with versioned JSON files.

A partial example holds only the features that were measured for one object, plus its
class. The library keeps its examples both as Python objects (for saving and reports) and
as numpy tables (for the vectorised selection measures of the learners):

* ``codes`` -- one integer per example and feature: the *branch* its value falls in, or
  ``UNKNOWN`` (-1). Boolean and nominal values get one code per distinct value. Numeric
  values are merged by single linkage within the feature's expected error (Tan, section 3:
  two values whose difference is within the error fall into the same branch), so a code is
  a cluster of values; clusters that a new value bridges are merged.
* ``nums`` -- the raw numeric values (NaN when unknown), for distances.
* ``labels`` -- the class of each example as an index into ``classes``.
"""

from __future__ import annotations

import bisect
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import InvalidTypeError, InvalidValueError, LibraryFileError, UnknownNameError
from .features import Feature, Kind, Value, check_features, value_problem
from .files import write_text_atomic

#: array types of the library's tables and the learners' index sets
IntArray = npt.NDArray[np.int64]
FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

UNKNOWN = -1  # code of a value not measured for that example
UNSEEN = -2  # code of a value that no saved example has (matches nothing)

FILE_FORMAT = "cslearn-library"
FILE_VERSION = 1


@dataclass(frozen=True)
class Example:
    """A (partial) example: the measured feature values of one object and its class.

    Attributes:
        values: feature name -> value, only for the features that were measured.
        label: the saved class (one whose attempt succeeded).
        name: what the object was (for reports), e.g. ``"tennis-can"``.
        works: other classes seen to work on the object (what the probe reported with the
            success; see :attr:`cslearn.probe.Attempt.works`). Empty: only ``label``, as
            in every domain where one class works per object.
    """

    values: Mapping[str, Value]
    label: str
    name: str = ""
    works: frozenset[str] = frozenset()

    @property
    def classes(self) -> frozenset[str]:
        """Every class seen to work on the object: ``label`` and :attr:`works`."""
        return self.works | {self.label}


class _NumericCodebook:
    """Single-linkage clusters of the numeric values of one feature (merging within error)."""

    def __init__(self, error: float):
        self.error = float(error) + 1e-9
        self.values: list[float] = []  # sorted distinct values
        self.codes: list[int] = []  # cluster code of each value
        self.next_code = 0

    def lookup(self, x: float) -> int:
        """The code of the cluster ``x`` matches (nearest when it touches two), else UNSEEN."""
        i = bisect.bisect_left(self.values, x)
        best, best_d = UNSEEN, None
        for k in (i - 1, i):
            if 0 <= k < len(self.values):
                d = abs(self.values[k] - x)
                if d <= self.error and (best_d is None or d < best_d):
                    best, best_d = self.codes[k], d
        return best

    def add(self, x: float) -> tuple[int, tuple[int, int] | None]:
        """Insert ``x``; returns its code and a ``(from, to)`` merge when it bridged clusters."""
        i = bisect.bisect_left(self.values, x)
        if i < len(self.values) and self.values[i] == x:
            return self.codes[i], None
        left = self.codes[i - 1] if i > 0 and x - self.values[i - 1] <= self.error else None
        right = self.codes[i] if i < len(self.values) and self.values[i] - x <= self.error else None
        merge = None
        if left is None and right is None:
            code = self.next_code
            self.next_code += 1
        elif left is not None and right is not None and left != right:
            code, gone = min(left, right), max(left, right)
            self.codes = [code if c == gone else c for c in self.codes]
            merge = (gone, code)
        else:  # one cluster touched (or both sides are the same one)
            code = next(c for c in (left, right) if c is not None)
        self.values.insert(i, x)
        self.codes.insert(i, code)
        return code, merge


class Library:
    """The saved examples of one learner, over a fixed list of features."""

    def __init__(self, features: Sequence[Feature], examples: Iterable[Example] = ()):
        self.features = check_features(features)
        self.index = {f.name: j for j, f in enumerate(self.features)}
        self.examples: list[Example] = []
        self.classes: list[str] = []
        self.class_index: dict[str, int] = {}
        nf = len(self.features)
        self._cap = 16
        self._codes = np.full((self._cap, nf), UNKNOWN, dtype=np.int32)
        self._nums = np.full((self._cap, nf), np.nan)
        self._labels = np.zeros(self._cap, dtype=np.int32)
        self._works = np.zeros((self._cap, 4), dtype=bool)  # example x class: seen to work
        self.ncodes = np.zeros(nf, dtype=np.int64)  # codes in use per feature (upper bound)
        self._discrete: list[dict[Value, int]] = [{} for _ in self.features]
        self._numeric = [
            _NumericCodebook(f.error) if f.kind is Kind.NUMERIC else None for f in self.features
        ]
        self.numeric_mask = np.array([f.kind is Kind.NUMERIC for f in self.features], bool)
        spans = np.array([f.high - f.low for f in self.features], float)
        self.spans = np.where(spans > 0, spans, 1.0)
        self.multiple = False  # some example has more than one class seen to work
        self.version = 0  # bumped on every change, for caches
        self.layout = 0  # bumped when codes are renumbered (merges) or a class appears
        for e in examples:
            self.add(e)

    # ---- tables -------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.examples)

    @property
    def codes(self) -> np.ndarray:
        return self._codes[: len(self.examples)]

    @property
    def nums(self) -> np.ndarray:
        return self._nums[: len(self.examples)]

    @property
    def labels(self) -> np.ndarray:
        return self._labels[: len(self.examples)]

    @property
    def works(self) -> BoolArray:
        """(examples x classes): the classes seen to work on each example (its label's
        column always)."""
        out: BoolArray = self._works[: len(self.examples), : len(self.classes)]
        return out

    def common(self, idx: IntArray) -> BoolArray:
        """Mask over :attr:`classes` of those seen to work on every example of ``idx``
        (none for no examples). With one class per example: the label of a pure node."""
        if not idx.size:
            return np.zeros(len(self.classes), bool)
        if not self.multiple:  # one class per example: the common one is a shared label
            out = np.zeros(len(self.classes), bool)
            labels = self.labels[idx]
            if (labels == labels[0]).all():
                out[labels[0]] = True
            return out
        shared: BoolArray = np.asarray(self.works[idx].all(axis=0))
        return shared

    def agreeing(self, classes: Iterable[str], idx: IntArray | None = None) -> BoolArray:
        """Mask over the examples ``idx`` (default all) seen to work with one of
        ``classes``: the examples a new one that works with ``classes`` agrees with."""
        if idx is None:
            idx = np.arange(len(self.examples))
        cols = np.array([self.class_index[c] for c in classes if c in self.class_index], np.int64)
        if not cols.size:
            return np.zeros(idx.size, bool)
        out: BoolArray = np.asarray(self.works[np.ix_(idx, cols)].any(axis=1))
        return out

    def code_of(self, feature: str | int, value: Value | None) -> int:
        """The branch code ``value`` falls in for ``feature`` (UNSEEN if no example has it)."""
        j = feature if isinstance(feature, int) else self.index[feature]
        if value is None:
            return UNKNOWN
        book = self._numeric[j]
        if book is not None:
            return book.lookup(float(value))
        return self._discrete[j].get(value, UNSEEN)

    def check(self, example: object) -> Example:
        """``example`` when it is an :class:`Example` over this library's features with
        values of their kinds and a class name, else the library's error naming what is
        wrong (:class:`~cslearn.errors.UnknownNameError` for a feature it does not have)."""
        if not isinstance(example, Example):
            raise InvalidTypeError(f"a library holds Example objects, not {example!r}")
        if not isinstance(example.label, str) or not example.label:
            raise InvalidValueError(
                f"example {example.name!r}: label must be a class name, not {example.label!r}"
            )
        if not isinstance(example.works, frozenset) or not all(
            isinstance(c, str) and c for c in example.works
        ):
            raise InvalidTypeError(
                f"example {example.name!r}: works must be a frozenset of class names, "
                f"not {example.works!r}"
            )
        if not isinstance(example.values, Mapping):
            raise InvalidTypeError(
                f"example {example.name!r}: values must map feature names to values, "
                f"not {example.values!r}"
            )
        for name, value in example.values.items():
            j = self.index.get(name) if isinstance(name, str) else None
            if j is None:
                raise UnknownNameError(
                    "feature", str(name), self.index, f"example {example.name!r}"
                )
            want = value_problem(self.features[j], value)
            if want is not None:
                raise InvalidValueError(
                    f"example {example.name!r}: feature {name!r} "
                    f"({self.features[j].kind.value}) must be {want}, not {value!r}"
                )
        return example

    def add(self, example: Example) -> None:
        """Save one example (checked first: see :meth:`check`)."""
        self.check(example)
        n = len(self.examples)
        if n == self._cap:
            self._grow()
        row_codes = self._codes[n]
        for name, value in example.values.items():
            j = self.index[name]
            book = self._numeric[j]
            if book is not None:
                code, merge = book.add(float(value))
                self._nums[n, j] = float(value)
                if merge is not None:  # a value bridged two clusters: one branch now
                    col = self._codes[:n, j]
                    col[col == merge[0]] = merge[1]
                    self.layout += 1
                self.ncodes[j] = max(self.ncodes[j], book.next_code)
            else:
                table = self._discrete[j]
                if value not in table:
                    table[value] = len(table)
                    self.ncodes[j] = len(table)
                code = table[value]
            row_codes[j] = code
        for c in [example.label, *sorted(example.works)]:
            if c not in self.class_index:
                self.layout += 1
                self.class_index[c] = len(self.classes)
                self.classes.append(c)
        if len(self.classes) > self._works.shape[1]:
            wider = np.zeros((self._cap, 2 * len(self.classes)), dtype=bool)
            wider[:, : self._works.shape[1]] = self._works
            self._works = wider
        self._labels[n] = self.class_index[example.label]
        self._works[n, [self.class_index[c] for c in example.classes]] = True
        if example.works - {example.label}:
            self.multiple = True
        self.examples.append(example)
        self.version += 1

    def _grow(self) -> None:
        self._cap *= 2
        nf = len(self.features)
        codes = np.full((self._cap, nf), UNKNOWN, dtype=np.int32)
        nums = np.full((self._cap, nf), np.nan)
        labels = np.zeros(self._cap, dtype=np.int32)
        works = np.zeros((self._cap, self._works.shape[1]), dtype=bool)
        n = len(self.examples)
        codes[:n], nums[:n], labels[:n] = self._codes[:n], self._nums[:n], self._labels[:n]
        works[:n] = self._works[:n]
        self._codes, self._nums, self._labels, self._works = codes, nums, labels, works

    def indices_without(self, excluded: Iterable[str], idx: np.ndarray | None = None) -> np.ndarray:
        """Indices of the examples (of ``idx``; default all) whose class is not in ``excluded``."""
        if idx is None:
            idx = np.arange(len(self.examples))
        bad = [self.class_index[c] for c in excluded if c in self.class_index]
        if bad:
            idx = idx[~np.isin(self.labels[idx], bad)]
        return idx

    def differences(
        self, values: Mapping[str, Value], idx: IntArray | None = None
    ) -> tuple[IntArray, FloatArray]:
        """Per-feature differences between ``values`` and saved examples (section 2).

        Returns ``(cols, diff)``: the feature columns known in ``values`` and an
        ``(examples x len(cols))`` matrix with 0/1 for non-numeric values, the normalised
        difference for numeric ones (0 within the expected error) and 0.5 where the saved
        example does not know the feature.
        """
        if idx is None:
            idx = np.arange(len(self.examples))
        cols = np.array([self.index[k] for k in values if k in self.index], dtype=np.int64)
        if cols.size == 0:
            return cols, np.zeros((idx.size, 0))
        codes = self.codes[np.ix_(idx, cols)]
        new_codes = np.array([self.code_of(int(j), values[self.features[j].name]) for j in cols])
        diff = (codes != new_codes).astype(float)
        num = self.numeric_mask[cols]
        if num.any():
            ncols = cols[num]
            new_nums = np.array([float(values[self.features[j].name]) for j in ncols])
            d = np.abs(self.nums[np.ix_(idx, ncols)] - new_nums) / self.spans[ncols]
            same = codes[:, num] == new_codes[num]
            diff[:, num] = np.where(same, 0.0, np.minimum(d, 1.0))
        diff[codes == UNKNOWN] = 0.5
        return cols, diff

    def column_difference(self, feature: str, value: Value) -> np.ndarray:
        """Per-example difference to ``value`` on one feature (0.5 where unknown)."""
        j = self.index[feature]
        codes = self.codes[:, j]
        code = self.code_of(j, value)
        diff = (codes != code).astype(float)
        if self.numeric_mask[j]:
            d = np.abs(self.nums[:, j] - float(value)) / self.spans[j]
            diff = np.where(codes == code, 0.0, np.minimum(d, 1.0))
        diff[codes == UNKNOWN] = 0.5
        out: FloatArray = diff
        return out

    # ---- files --------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        return {
            "format": FILE_FORMAT,
            "version": FILE_VERSION,
            "features": [_feature_to_json(f) for f in self.features],
            "examples": [_example_to_json(e) for e in self.examples],
        }

    def save(self, path: str | Path) -> None:
        """Write the library as versioned JSON, atomically: through a temporary file in the
        same folder, fsync'd and renamed over ``path``, so a reader (or a crash) sees the
        old file or the whole new one, never a part.

        Raises:
            LibraryFileError: the folder is missing or not writable, or the disk is full.
        """
        write_atomic(path, json.dumps(self.to_json(), indent=1) + "\n")

    @classmethod
    def load(
        cls,
        path: str | Path,
        features: Sequence[Feature] | None = None,
        classes: Iterable[str] | None = None,
    ) -> Library:
        """Read a library file; with ``features``, the file must be over the same features.

        Every example is checked before any is used: its values must be of its feature's
        kind (true/false, a string, a finite number), and with ``classes`` its label must be
        one of them (the robot's class vocabulary).

        Raises:
            LibraryFileError: missing, not JSON, another format/version, other features,
                or malformed examples -- the message names the file and the example.
        """
        file_features, examples = _read_library_file(Path(path), features, classes)
        return cls(file_features, examples)


def _read_library_file(
    path: Path, features: Sequence[Feature] | None, classes: Iterable[str] | None
) -> tuple[list[Feature], list[Example]]:
    """The features and checked examples of a library file (see :meth:`Library.load`)."""
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError:
        raise LibraryFileError(f"{path}: no such library file") from None
    except IsADirectoryError:
        raise LibraryFileError(f"{path}: is a directory, not a library file") from None
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise LibraryFileError(
            f"{path}: not a readable JSON library file ({exc}); delete it or restore it"
        ) from None
    if not isinstance(doc, dict) or doc.get("format") != FILE_FORMAT:
        raise LibraryFileError(f"{path}: not a {FILE_FORMAT} file (key 'format')")
    if doc.get("version") != FILE_VERSION or isinstance(doc.get("version"), bool):
        raise LibraryFileError(
            f"{path}: library file version {doc.get('version')!r}, this program reads "
            f"version {FILE_VERSION}; re-create the library"
        )
    raw_features = doc.get("features")
    if not isinstance(raw_features, list):
        raise LibraryFileError(f"{path}: key 'features' must be a list of features")
    file_features = []
    for j, d in enumerate(raw_features):
        try:
            file_features.append(_feature_from_json(d))
        except (KeyError, TypeError, ValueError, AttributeError, OverflowError) as exc:
            raise LibraryFileError(
                f"{path}: feature {j} is malformed ({_problem(exc)}); re-create the library"
            ) from None
    if len({f.name for f in file_features}) != len(file_features):
        raise LibraryFileError(f"{path}: a feature name appears twice in 'features'")
    if features is not None:
        want = [(f.name, f.kind) for f in features]
        have = [(f.name, f.kind) for f in file_features]
        if want != have:
            raise LibraryFileError(
                f"{path}: the library was saved for other features "
                f"({', '.join(n for n, _ in have)}); expected {', '.join(n for n, _ in want)}"
            )
        file_features = list(features)
    raw_examples = doc.get("examples")
    if not isinstance(raw_examples, list):
        raise LibraryFileError(f"{path}: key 'examples' must be a list of examples")
    vocabulary = None if classes is None else set(classes)
    by_name = {f.name: f for f in file_features}
    examples = [
        _example_from_json(path, k, e, by_name, vocabulary) for k, e in enumerate(raw_examples)
    ]
    return file_features, examples


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (:func:`cslearn.files.write_text_atomic`).

    Raises:
        LibraryFileError: the file cannot be written (missing folder, no space, ...).
    """
    try:
        write_text_atomic(path, text)
    except OSError as exc:
        raise LibraryFileError(f"cannot write library {path}: {exc.strerror or exc}") from None


def _problem(exc: Exception) -> str:
    if isinstance(exc, KeyError):
        return f"missing key {exc.args[0]!r}"
    return str(exc)


def _example_from_json(
    path: Path, k: int, e: object, features: Mapping[str, Feature], classes: set[str] | None
) -> Example:
    """One example of a library file, every value and the label checked."""
    where = f"{path}: example {k}"
    if not isinstance(e, dict):
        raise LibraryFileError(f"{where} is malformed: not an object with 'label' and 'values'")
    name = e.get("name", "")
    if not isinstance(name, str):
        raise LibraryFileError(f"{where} is malformed: 'name' must be a string, not {name!r}")
    where = f"{where}{f' ({name})' if name else ''}"
    label = e.get("label")
    if not isinstance(label, str) or not label:
        raise LibraryFileError(
            f"{where} is malformed: 'label' must be a class name (a string), not {label!r}"
        )
    if classes is not None and label not in classes:
        shown = ", ".join(sorted(classes)[:8]) + (", ..." if len(classes) > 8 else "")
        raise LibraryFileError(f"{where}: unknown class {label!r}; valid classes: {shown}")
    values = e.get("values")
    if not isinstance(values, dict):
        raise LibraryFileError(
            f"{where} is malformed: 'values' must be an object (feature -> value)"
        )
    for fname, value in values.items():
        f = features.get(fname)
        if f is None:
            raise LibraryFileError(
                f"{where}: has unknown features {[fname]}; valid: {', '.join(sorted(features))}"
            )
        want = value_problem(f, value)
        if want is not None:
            raise LibraryFileError(
                f"{where}: feature {fname!r} ({f.kind.value}) must be {want}, not {value!r}"
            )
    works = e.get("works", [])
    if not isinstance(works, list) or not all(isinstance(c, str) and c for c in works):
        raise LibraryFileError(f"{where} is malformed: 'works' must be a list of class names")
    if classes is not None and not set(works) <= classes:
        raise LibraryFileError(
            f"{where}: unknown classes in 'works': {sorted(set(works) - classes)}"
        )
    return Example(values=dict(values), label=label, name=name, works=frozenset(works))


def _example_to_json(e: Example) -> dict[str, Any]:
    out: dict[str, Any] = {"name": e.name, "label": e.label, "values": dict(e.values)}
    if e.works - {e.label}:
        out["works"] = sorted(e.works - {e.label})
    return out


def _feature_to_json(f: Feature) -> dict[str, Any]:
    return {
        "name": f.name,
        "kind": f.kind.value,
        "cost": f.cost,
        "group": f.group,
        "error": f.error,
        "low": f.low,
        "high": f.high,
    }


def _feature_from_json(d: object) -> Feature:
    if not isinstance(d, dict):
        raise TypeError(f"must be an object, not {d!r}")
    if not isinstance(d.get("name"), str) or not isinstance(d.get("group"), (str, type(None))):
        raise TypeError("'name' must be a string and 'group' a string or null")
    for key in ("cost", "error", "low", "high"):
        v = d.get(key, 0.0)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{key!r} must be a finite number, not {v!r}")
    return Feature(
        name=str(d["name"]),
        kind=Kind(d["kind"]),
        cost=float(d["cost"]),
        group=d.get("group"),
        error=float(d.get("error", 0.0)),
        low=float(d.get("low", 0.0)),
        high=float(d.get("high", 1.0)),
    )


def majority(library: Library, idx: np.ndarray) -> str | None:
    """The class of a leaf over the examples ``idx``: one seen to work on all of them
    where there is one (of those, the alphabetically first that some example was saved
    as, else the alphabetically first), else the most common label; ties go to the
    alphabetically first class.

    Among classes that all work, the choice does not count labels: two objects presented
    in turn, saved under two classes that both work on each, would otherwise flip the
    leaf at every presentation (the leading label alternates with the tie), and the tree
    would never settle though no prediction fails.

    Alphabetical order is what reproduces section 2.1.1 (object 7 reaches a node whose
    examples are one Ball-Can-Grasp and one Small-Cup-Grasp, and the text says it is
    classified correctly as Ball-Can-Grasp).
    """
    if idx.size == 0:
        return None
    counts = np.bincount(library.labels[idx], minlength=len(library.classes))
    if library.multiple:
        common = library.common(idx)
        if common.any():  # saved labels first: an example's own class before its others
            saved = common & (counts > 0)
            return min(library.classes[k] for k in np.flatnonzero(saved if saved.any() else common))
    top = counts.max()
    return min(library.classes[k] for k in np.flatnonzero(counts == top))
