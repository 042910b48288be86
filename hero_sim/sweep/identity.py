"""A sweep's identity: what its stream's header records, so that resuming the stream of
another sweep (other settings, another library file) is refused with the first setting
that differs, in words."""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any


def sweep_identity(specs: Sequence[Any]) -> dict[str, Any]:
    """The header identity of a sweep: scenario and seed of its specs."""
    if not specs:
        return {}
    first = specs[0]
    return {k: getattr(first, k) for k in ("scenario", "seed") if hasattr(first, k)}


def canonical(value: Any) -> Any:
    """``value`` as plain JSON data (dataclasses as dicts, tuples as lists, enums as their
    values, non-finite floats as strings), so that equal settings give equal JSON."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return canonical(value.value)
    if isinstance(value, Mapping):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


def sweep_identity_of(settings: Mapping[str, Any]) -> dict[str, Any]:
    """The header identity of a sweep from everything that shapes its results.

    Returns ``{"digest": ..., "settings": ...}``: the settings as canonical JSON (kept in
    the header so a refusal can name the first key that differs) and their SHA-256.
    """
    data = canonical(dict(settings))
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return {"digest": hashlib.sha256(text.encode()).hexdigest()[:16], "settings": data}


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's content (a ``--library`` file in a sweep's identity)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()[:16]


# How a settings key is named in a refusal ("scenario.orders" -> the scenario key 'orders').
_SETTING_WORDS = {
    "seed": "the seed (--seed, else the scenario's seed)",
    "learners": "the learners (--learner, else the scenario's learners)",
    "library": "the content of the --library file",
    "version": "the cs-hero version",
    "noise": "the sonar noise (--no-noise)",
}


def _flatten(data: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(data, dict) and (prefix == "" or prefix == "scenario"):
        out: dict[str, Any] = {}
        for k, v in data.items():
            out.update(_flatten(v, f"{prefix}.{k}" if prefix else k))
        return out
    return {prefix: data}


def _setting_words(key: str) -> str:
    if key.startswith("scenario."):
        return f"the scenario key '{key.split('.', 1)[1]}'"
    return _SETTING_WORDS.get(key, f"'{key}'")


def first_difference(old: Mapping[str, Any], new: Mapping[str, Any]) -> str | None:
    """The first setting that differs between two identities' settings, in words."""
    a, b = _flatten(dict(old)), _flatten(dict(new))
    for key in list(b) + [k for k in a if k not in b]:
        if a.get(key, "(not set)") != b.get(key, "(not set)"):
            was, now = a.get(key, "(not set)"), b.get(key, "(not set)")
            return f"{_setting_words(key)} was {_short(was)} and is now {_short(now)}"
    return None


def _short(value: Any) -> str:
    if value is None:
        return "none"
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 80 else text[:77] + "..."
