"""Run the catalogue of bad inputs (``tests/bad_inputs/``) through the ``cshero`` command
line and count the outcomes per class of problem.

Usage::

    python tools/check_bad_inputs.py              # the counts, and every case that is not clean
    python tools/check_bad_inputs.py --verbose    # every case with its message
    python tools/check_bad_inputs.py --only flag  # the classes whose name starts so

What a case is and how to add one: ``tests/bad_inputs/__init__.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))  # the catalogue lives in the checkout's tests/

from tests.bad_inputs import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
