"""A domain read from recorded complete descriptions: a CSV of feature values and the
classes that worked, and a JSON cost model with state-dependent (moving) costs.

This is the robot domain as a dataset (``cshero export-dataset`` writes it): every
learner runs on it through a table-driven :class:`RecordedProbe`, with the robot's
costs -- a feature's cost depends on where the robot stands, a procedure is paid once --
and without the simulator.

The files (``NAME.csv`` and ``NAME.json``, written together):

* CSV, one row per object: ``object`` (its name), ``classes`` (the classes that worked,
  joined by ``;``; none: the empty string), then one column per feature in the cost
  model's order. A Boolean is ``true``/``false``, a number its decimal text (Python
  ``repr``: it reads back bit for bit), a nominal value its text, and an empty cell a
  feature that could not be measured on that object.
* JSON (``format = "cslearn-recorded-domain"``, ``version = 1``):

  - ``features``: ``name``, ``kind`` (boolean, nominal, numeric), ``group`` (the
    procedure: one measurement reveals its group), ``cost`` (the procedure's own
    seconds), ``error``, ``low``, ``high``, and ``position`` (the sensing position it is
    measured from, a name of ``positions``);
  - ``positions``: the sensing positions (the robot's 12); ``starts``: the start
    positions the costs are also given from;
  - ``labels``: every class a learner may try, in guessing order;
  - ``objects``: per object, ``feature_costs``: from each start and each position (a
    name), the cost of every feature measured from there (its procedure's seconds plus
    the move to its position), in feature order; and ``moves``: from each start and
    position, the seconds to each position.

A class name ending in ``*`` ("any approach") works when a class that worked begins
with what precedes the ``*``; the class ``No-Grab`` (:data:`NOTHING_WORKS`) works when
nothing did.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import LibraryFileError, UnknownNameError
from ..features import Feature, Kind, Value
from ..probe import Attempt, Measurement

FORMAT = "cslearn-recorded-domain"
VERSION = 1
NOTHING_WORKS = "No-Grab"


@dataclass(frozen=True)
class RecordedObject:
    """One recorded description: values (None: not measurable), the classes that worked,
    and per start or position the cost of every feature from there."""

    name: str
    values: Mapping[str, Value | None]
    worked: frozenset[str]
    feature_costs: Mapping[str, tuple[float, ...]]
    moves: Mapping[str, tuple[float, ...]]


class RecordedDomain:
    """The objects and cost model of a recorded dataset (see the module doc)."""

    def __init__(
        self,
        features: Sequence[Feature],
        positions: Sequence[str],
        feature_positions: Mapping[str, str],
        starts: Sequence[str],
        labels: Sequence[str],
        objects: Sequence[RecordedObject],
    ):
        self.features = list(features)
        self.positions = list(positions)
        self.feature_positions = dict(feature_positions)
        self.starts = list(starts)
        self.labels = list(labels)
        self.objects = {o.name: o for o in objects}

    def probe(self, name: str, start: str | None = None) -> RecordedProbe:
        """Object ``name`` in front of the learner, the robot at ``start`` (default: the
        first start)."""
        try:
            obj = self.objects[name]
        except KeyError:
            raise UnknownNameError("object", name, self.objects) from None
        where = self.starts[0] if start is None else start
        if where not in self.starts:
            raise UnknownNameError("start", where, self.starts)
        return RecordedProbe(self, obj, where)

    def draw(self, rng: np.random.Generator, start: str | None = None) -> RecordedProbe:
        """A probe of an object drawn uniformly (objects in file order)."""
        names = list(self.objects)
        return self.probe(names[int(rng.integers(len(names)))], start)

    # ---- files ------------------------------------------------------------------------
    def save(self, stem: str | Path) -> tuple[Path, Path]:
        """Write ``STEM.csv`` and ``STEM.json``; returns their paths."""
        stem = Path(stem)
        csv_path, json_path = stem.with_suffix(".csv"), stem.with_suffix(".json")
        with csv_path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["object", "classes", *(f.name for f in self.features)])
            for o in self.objects.values():
                cells = [_cell(o.values.get(f.name)) for f in self.features]
                w.writerow([o.name, ";".join(sorted(o.worked)), *cells])
        model = {
            "format": FORMAT,
            "version": VERSION,
            "features": [
                {
                    "name": f.name,
                    "kind": f.kind.value,
                    "group": f.group_key,
                    "cost": f.cost,
                    "error": f.error,
                    "low": f.low,
                    "high": f.high,
                    "position": self.feature_positions[f.name],
                }
                for f in self.features
            ],
            "positions": self.positions,
            "starts": self.starts,
            "labels": self.labels,
            "objects": {
                o.name: {
                    "feature_costs": {k: list(v) for k, v in o.feature_costs.items()},
                    "moves": {k: list(v) for k, v in o.moves.items()},
                }
                for o in self.objects.values()
            },
        }
        json_path.write_text(json.dumps(model) + "\n")
        return csv_path, json_path

    @classmethod
    def load(cls, stem: str | Path) -> RecordedDomain:
        """Read ``STEM.csv`` and ``STEM.json`` (a stem ending in either suffix is fine).

        Raises:
            LibraryFileError: a missing or malformed file, naming it and what is wrong.
        """
        stem = Path(stem)
        if stem.suffix in (".csv", ".json"):
            stem = stem.with_suffix("")
        csv_path, json_path = stem.with_suffix(".csv"), stem.with_suffix(".json")
        try:
            model = json.loads(json_path.read_text())
            rows = list(csv.reader(csv_path.open(newline="")))
        except FileNotFoundError as exc:
            raise LibraryFileError(f"{exc.filename}: no such dataset file") from None
        except (OSError, ValueError) as exc:
            raise LibraryFileError(f"{stem}: not a readable dataset ({exc})") from None
        if not isinstance(model, dict) or model.get("format") != FORMAT:
            raise LibraryFileError(f"{json_path}: not a {FORMAT} file (key 'format')")
        if model.get("version") != VERSION:
            raise LibraryFileError(f"{json_path}: version {model.get('version')!r}, not {VERSION}")
        try:
            return cls._from(model, rows)
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise LibraryFileError(f"{stem}: malformed dataset ({exc!r})") from None

    @classmethod
    def _from(cls, model: dict[str, Any], rows: list[list[str]]) -> RecordedDomain:
        features = [
            Feature(
                name=d["name"],
                kind=Kind(d["kind"]),
                cost=float(d["cost"]),
                group=d["group"],
                error=float(d["error"]),
                low=float(d["low"]),
                high=float(d["high"]),
            )
            for d in model["features"]
        ]
        header = rows[0]
        if header[:2] != ["object", "classes"] or header[2:] != [f.name for f in features]:
            raise ValueError("the CSV's columns are not object, classes and the features")
        objects = []
        for row in rows[1:]:
            name, classes, cells = row[0], row[1], row[2:]
            entry = model["objects"][name]
            objects.append(
                RecordedObject(
                    name=name,
                    values={f.name: _value(f, c) for f, c in zip(features, cells, strict=True)},
                    worked=frozenset(c for c in classes.split(";") if c),
                    feature_costs={
                        k: tuple(map(float, v)) for k, v in entry["feature_costs"].items()
                    },
                    moves={k: tuple(map(float, v)) for k, v in entry["moves"].items()},
                )
            )
        positions = {d["name"]: d["position"] for d in model["features"]}
        return cls(
            features, model["positions"], positions, model["starts"], model["labels"], objects
        )


def _cell(v: Value | None) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _value(f: Feature, cell: str) -> Value | None:
    if cell == "":
        return None
    if f.kind is Kind.BOOLEAN:
        if cell not in ("true", "false"):
            raise ValueError(f"feature {f.name}: {cell!r} is not true or false")
        return cell == "true"
    if f.kind is Kind.NUMERIC:
        return float(cell)
    return cell


class RecordedProbe:
    """One recorded object in front of the learner, the robot at a start (a table-driven
    :class:`~cslearn.probe.Probe` with moving costs and ``cost_after``)."""

    def __init__(self, domain: RecordedDomain, obj: RecordedObject, start: str):
        self.domain = domain
        self.obj = obj
        self.name = obj.name
        self.at = start
        self._index = {f.name: j for j, f in enumerate(domain.features)}
        self._paid: set[str] = set()

    @property
    def features(self) -> Sequence[Feature]:
        return self.domain.features

    @property
    def labels(self) -> Sequence[str]:
        return self.domain.labels

    def _feature(self, name: str) -> Feature:
        j = self._index.get(name)
        if j is None:
            raise UnknownNameError("feature", name, self._index)
        return self.domain.features[j]

    def cost(self, feature: str) -> float:
        f = self._feature(feature)
        if f.group_key in self._paid:
            return 0.0
        return self.obj.feature_costs[self.at][self._index[feature]]

    def cost_after(self, feature: str, tested: Sequence[str]) -> float:
        """What ``feature`` would cost after measuring ``tested`` (in order) from here."""
        f = self._feature(feature)
        if f.group_key in self._paid or any(
            self._feature(t).group_key == f.group_key for t in tested
        ):
            return 0.0
        here = self.domain.feature_positions[tested[-1]] if tested else self.at
        return self.obj.feature_costs[here][self._index[feature]]

    def measure(self, feature: str) -> Measurement:
        f = self._feature(feature)
        if f.group_key in self._paid:
            return Measurement(values={}, cost=0.0)
        cost = self.cost(feature)
        self._paid.add(f.group_key)
        self.at = self.domain.feature_positions[feature]
        values = {
            g.name: self.obj.values.get(g.name)
            for g in self.domain.features
            if g.group_key == f.group_key
        }
        return Measurement(values=values, cost=cost, details={"procedure": f.group_key})

    def works(self, label: str) -> bool:
        """Whether class ``label`` works on this object (see the module doc)."""
        worked = self.obj.worked
        if label == NOTHING_WORKS:
            return not worked
        if label.endswith("*"):
            return any(w.startswith(label[:-1]) for w in worked)
        return label in worked

    def attempt(self, label: str) -> Attempt:
        ok = self.works(label)
        return Attempt(label=label, success=ok, cause="" if ok else "did not work")
