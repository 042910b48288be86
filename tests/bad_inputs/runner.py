"""Running a case: the command runs in this process through ``hero_sim.cli.main``, with
the work behind it (the physics, the learners' runs) replaced by raising
:class:`~tests.bad_inputs.case.Reached`, so a case not refused before the work counts as
a *silent accept* instead of running for hours. A case is *clean* when the exit status
is 2 and stderr holds one ``cshero: error:`` line (argparse's own usage errors count too)
that names the case's key, and no traceback.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import tempfile
import traceback
from dataclasses import dataclass
from pathlib import Path

import hero_sim.cli.grasp_matrix as gm
import hero_sim.cli.plot as plot_command
import hero_sim.scenarios.robot as robot
import hero_sim.scenarios.simple as simple
import hero_sim.scenarios.synthetic as synthetic
import hero_sim.senses.survey as survey
import hero_sim.sweep.executors as sweep
from hero_sim.cli import main as cshero
from hero_sim.cli.outputs import lock_outputs
from tests.bad_inputs.case import Case, Reached


@contextlib.contextmanager
def work_replaced():
    """Replace the work of every command by raising :class:`Reached`."""

    def reached(*args, **kwargs):
        raise Reached()

    saved = [
        (robot, "prepare_knowledge"),  # the robot's physics starts here
        (sweep.SerialExecutor, "run"),  # any sweep's runs (synthetic grid cells, ...)
        (sweep.ProcessExecutor, "run"),
        (simple, "run_runs"),
        (synthetic, "_synthetic_runs"),
        (survey, "World"),  # cshero sense, after the object was looked up
        (gm, "Referee"),  # cshero grasp-matrix, after the objects were looked up
        (plot_command, "plot_document"),  # cshero plot, once the document was read
    ]
    old = [(m, n, getattr(m, n)) for m, n in saved]
    for m, n in saved:
        setattr(m, n, reached)
    try:
        yield
    finally:
        for m, n, v in old:
            setattr(m, n, v)


#: A case that has not answered after this long (s) counts as a hang.
HANG_SECONDS = 30


class Hang(BaseException):
    """Raised by the alarm when a case does not answer."""


def _alarm(signum: int, frame: object) -> None:
    raise Hang()


@dataclass
class Outcome:
    case: Case
    status: str  # clean | traceback | silent | unclear | hang | overwritten | ok | bad
    code: object
    message: str


def run_case(case: Case) -> Outcome:
    with tempfile.TemporaryDirectory() as tmp, work_replaced():
        work = Path(tmp)
        cwd = os.getcwd()
        os.chdir(work)  # default outputs (runs/) land in the scratch folder
        err, out = io.StringIO(), io.StringIO()
        code: object = None
        crashed = None
        kept: dict[str, bytes] = {}
        changed: list[str] = []
        previous = signal.signal(signal.SIGALRM, _alarm)
        try:
            argv = case.make(work)
            kept = {name: (work / name).read_bytes() for name in case.keep}
            lock = (
                lock_outputs([work / case.hold_lock])
                if case.hold_lock
                else contextlib.nullcontext()
            )
            signal.alarm(HANG_SECONDS)
            with lock, contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
                try:
                    code = cshero(argv)
                except SystemExit as exc:
                    code = exc.code
                except Reached:
                    code = "reached"
        except Hang:
            code = "hang"
        except Exception:  # noqa: BLE001  (what the checker counts)
            crashed = traceback.format_exc()
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
            changed = [n for n, data in kept.items() if not _same(work / n, data)]
            os.chdir(cwd)
    if code == "hang":
        return Outcome(case, "hang", code, f"no answer within {HANG_SECONDS} s")
    if changed:
        return Outcome(case, "overwritten", code, f"changed: {', '.join(changed)}")
    text = err.getvalue()
    if crashed or "Traceback" in text:
        return Outcome(case, "traceback", code, (crashed or text).strip().splitlines()[-1])
    lines = [ln for ln in text.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ": error:" in ln]
    notes = [ln for ln in lines if ln.startswith("cshero: note:")]
    message = errors[-1] if errors else (notes[-1] if notes else "")
    if case.expect == "accept":
        return Outcome(case, "ok" if code in ("reached", 0) else "bad", code, message)
    if case.expect == "note":
        good = code in ("reached", 0) and any("--workers" in n for n in notes)
        return Outcome(case, "ok" if good else "bad", code, message)
    if code in ("reached", 0):
        return Outcome(case, "silent", code, message or "(accepted)")
    if code != 2 or len(errors) != 1:
        return Outcome(case, "unclear", code, message or text.strip()[:200])
    # argparse's own errors print its usage first (the line "usage: ..." and its
    # continuation lines), then one "cshero ...: error:" line
    argparse_error = not errors[0].startswith("cshero: error:") or lines[0].startswith("usage:")
    if not argparse_error and [ln for ln in lines if not ln.startswith("cshero: error:")]:
        return Outcome(case, "unclear", code, "more than one line: " + " | ".join(lines))
    if case.key and case.key not in errors[0]:
        return Outcome(case, "unclear", code, f"does not name {case.key!r}: {errors[0]}")
    return Outcome(case, "clean", code, errors[0])


def _same(path: Path, data: bytes) -> bool:
    try:
        return path.read_bytes() == data
    except OSError:
        return False
