"""Checked reads of the values a user's file holds: numbers, names and the file itself.

Every number read from a scenario TOML (its keys, its ``[[objects]]``) and from an example
library goes through :func:`read_number` (or :func:`read_integer`): a value that is not a
number, not finite, too large for a float (a 400-digit integer) or outside its documented
bounds is refused with a :class:`~hero_sim.errors.ScenarioError` that names the file and
the key. Names a user gives (objects, features, classes) go through :func:`read_name`:
printable characters only, so nothing a file holds can move the terminal's cursor or
colour its text. :func:`read_text_file` refuses what is not a regular file (a FIFO would
block, a device never ends) and files above a size, before anything is parsed;
:func:`check_nesting` limits how deeply arrays and tables nest before a recursive parser
meets them.
"""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path
from typing import Any

from hero_sim.errors import ScenarioError

#: The largest scenario file read (bytes): the bundled ones are a few kilobytes.
MAX_FILE_BYTES = 4 * 1024 * 1024
#: How deeply arrays and inline tables may nest in a scenario file.
MAX_NESTING = 32
#: The longest name (characters) of an object, feature or class.
MAX_NAME_CHARS = 200


def read_number(
    value: Any,
    source: str,
    key: str,
    low: float | None = None,
    high: float | None = None,
    *,
    what: str = "a number",
) -> float:
    """``value`` as a finite float in ``[low, high]`` (either bound None: unbounded).

    Raises:
        ScenarioError: naming ``source`` and ``key``: not a number (a bool is none), not
            finite, too large for a float, or outside the bounds.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(source, key, f"must be {what}, not {_shown(value)}")
    try:
        x = float(value)
    except OverflowError:  # an integer with more digits than a float holds
        raise ScenarioError(
            source, key, f"must be {what}; {_shown(value)} is too large for a float"
        ) from None
    if not math.isfinite(x):
        raise ScenarioError(source, key, f"must be a finite number, not {_shown(value)}")
    _check_bounds(source, key, x, low, high, value)
    return x


def read_integer(
    value: Any,
    source: str,
    key: str,
    low: int | None = None,
    high: int | None = None,
    *,
    what: str = "an integer",
) -> int:
    """``value`` as an int in ``[low, high]``; a float (even ``2.0``) or a bool is refused."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ScenarioError(source, key, f"must be {what}, not {_shown(value)}")
    _check_bounds(source, key, value, low, high, value)
    return value


def _check_bounds(
    source: str, key: str, x: float, low: float | None, high: float | None, given: Any
) -> None:
    lo, hi = _bound(low), _bound(high)
    if low is not None and high is not None and not low <= x <= high:
        raise ScenarioError(source, key, f"must be in the range [{lo}, {hi}], not {_shown(given)}")
    if low is not None and x < low:
        raise ScenarioError(source, key, f"must be >= {lo}, not {_shown(given)}")
    if high is not None and x > high:
        raise ScenarioError(source, key, f"must be <= {hi}, not {_shown(given)}")


def _bound(b: float | None) -> str:
    return str(b) if isinstance(b, int) else f"{b:g}" if b is not None else ""


def _shown(value: Any) -> str:
    """A value for a message: short, and an integer too long to print is described."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"a {len(str(abs(value)))}-digit integer"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def read_name(value: Any, source: str, key: str, what: str = "a name") -> str:
    """``value`` as a name: a non-blank string of printable characters (no newline, tab,
    control character or terminal escape), at most :data:`MAX_NAME_CHARS` long.

    Raises:
        ScenarioError: naming ``source`` and ``key``.
    """
    if not isinstance(value, str):
        raise ScenarioError(source, key, f"must be {what} (a string), not {_shown(value)}")
    if not value.strip():
        raise ScenarioError(source, key, f"must be {what}, not an empty or blank string")
    if not value.isprintable():
        bad = next(c for c in value if not c.isprintable())
        raise ScenarioError(
            source,
            key,
            f"must be {what} of printable characters; {_shown(value)} holds {bad!r}",
        )
    if len(value) > MAX_NAME_CHARS:
        raise ScenarioError(
            source, key, f"is {len(value)} characters long; at most {MAX_NAME_CHARS} are allowed"
        )
    return value


def read_text_file(
    path: str | Path, what: str = "scenario file", limit: int = MAX_FILE_BYTES
) -> str:
    """The text of a regular file of at most ``limit`` bytes (UTF-8).

    A FIFO, a device, a socket or a directory is refused before it is opened (reading a
    FIFO blocks, ``/dev/zero`` never ends), and so is a larger file.

    Raises:
        ScenarioError: naming the file.
    """
    source = str(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ScenarioError(source, None, f"no such {what}") from None
    except OSError as exc:
        raise ScenarioError(source, None, f"cannot be read: {exc.strerror or exc}") from None
    if stat.S_ISDIR(info.st_mode):
        raise ScenarioError(source, None, f"is a directory, not a {what}")
    if not stat.S_ISREG(info.st_mode):
        raise ScenarioError(
            source, None, f"is not a regular file (a pipe or a device); give a {what}"
        )
    if info.st_size > limit:
        raise ScenarioError(
            source, None, f"is {info.st_size:,} bytes; a {what} may hold at most {limit:,}"
        )
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise ScenarioError(source, None, f"cannot be read: {exc.strerror or exc}") from None
    if len(data) > limit:  # it grew while we looked
        raise ScenarioError(source, None, f"holds more than {limit:,} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            source, None, f"is not UTF-8 text: {exc.reason} at byte {exc.start}"
        ) from None


def check_nesting(text: str, source: str, limit: int = MAX_NESTING) -> None:
    """Refuse TOML text whose arrays and inline tables nest deeper than ``limit``.

    Brackets and braces are counted outside strings and comments, before a parser that
    recurses once per level (and would run out of stack) sees the text. Table headers
    (``[a]``, ``[[a]]``) count as one or two levels, far below the limit.

    Raises:
        ScenarioError: naming the file and the line where the limit is passed.
    """
    depth, i, n = 0, 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        elif c in "\"'":
            i = _string_end(text, i)
            continue
        elif c in "[{":
            depth += 1
            if depth > limit:
                raise ScenarioError(
                    source,
                    None,
                    f"line {_line_of(text, i)}: arrays or tables nest more than {limit} deep",
                )
        elif c in "]}":
            depth = max(0, depth - 1)
        i += 1


def _line_of(text: str, i: int) -> int:
    return text.count("\n", 0, i) + 1


def _string_end(text: str, i: int) -> int:
    """The index just past the TOML string that starts at ``i``."""
    q = text[i]
    if text.startswith(q * 3, i):
        end = text.find(q * 3, i + 3)
        while end >= 0 and q == '"' and _escaped(text, end):
            end = text.find(q * 3, end + 1)
        return len(text) if end < 0 else end + 3
    j = i + 1
    while j < len(text) and text[j] != "\n":
        if q == '"' and text[j] == "\\":
            j += 2
            continue
        if text[j] == q:
            return j + 1
        j += 1
    return j


def _escaped(text: str, i: int) -> bool:
    """The character at ``i`` follows an odd number of backslashes."""
    k = i - 1
    while k >= 0 and text[k] == "\\":
        k -= 1
    return (i - 1 - k) % 2 == 1
