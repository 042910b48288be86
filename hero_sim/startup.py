"""Numerical settings applied when ``hero_sim`` is imported, so that one commit gives the
same numbers on every x86-64 machine (docs/how-it-works.md, "Reproducibility").

The libraries under the simulation choose their floating-point kernels by CPU when they
load, and a 1-ulp difference in a ray distance or a matrix product is enough to change a
grasp's contacts, and from there a learning run. ``tools/check_reproducibility.py``
shows which choices change results. This module pins the ones a process can pin before
numpy loads, through the variables the libraries read at load time:

* ``OPENBLAS_CORETYPE=Haswell``: numpy's OpenBLAS otherwise picks Sandybridge kernels
  (no FMA) on older CPUs and SkylakeX/Cooperlake/SapphireRapids (AVX-512) kernels on
  newer Intel ones; every numpy ``@``/``dot`` goes through them. Only set on an x86-64
  Linux CPU that lists ``avx2`` and ``fma`` (forcing it on a CPU without them would stop
  the process with an illegal instruction);
* ``OPENBLAS_NUM_THREADS=1``: a threaded BLAS splits large products by the core count;
  the simulation parallelises over processes instead;
* ``NPY_DISABLE_CPU_FEATURES`` naming the AVX-512 levels (numpy >= 2.4): numpy's AVX-512
  loops for ``arctan2``, ``power``, ``arcsin``... are not those of the AVX2 and baseline
  levels.

A variable already set is left as it is (the user's choice). Nothing here can act once
numpy has been imported: import ``hero_sim`` first, or export the variables
(:data:`PINNED` lists what this process set). What cannot be pinned from inside a
process (glibc's FMA variants of ``exp``, ``sin``...; Embree's ISA, which ``embreex``
does not expose) is listed in the docs.
"""

from __future__ import annotations

import os
import re
import sys
from importlib.util import find_spec
from pathlib import Path

#: The numpy SIMD levels turned off (the names numpy >= 2.4 dispatches on).
NUMPY_DISABLED = "X86_V4 AVX512_ICL AVX512_SPR"
#: The OpenBLAS kernels every AVX2 + FMA machine can run.
BLAS_CORE = "Haswell"

#: name -> value of each variable this process set at import (empty when numpy was
#: already loaded, or the variables were already set).
PINNED: dict[str, str] = {}


def cpu_flags() -> set[str]:
    """The CPU's feature flags from /proc/cpuinfo (empty where there is none)."""
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("flags"):
                    return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def _numpy_at_least(major: int, minor: int) -> bool:
    """Whether the installed numpy is at least ``major.minor``, read from the name of its
    ``.dist-info`` folder beside the package (importlib.metadata would cost more than the
    rest of ``cshero --help``)."""
    spec = find_spec("numpy")
    if spec is None or not spec.origin:
        return False
    for info in Path(spec.origin).parent.parent.glob("numpy-*.dist-info"):
        found = re.match(r"numpy-(\d+)\.(\d+)", info.name)
        if found:
            return (int(found[1]), int(found[2])) >= (major, minor)
    return False


def settings() -> dict[str, str]:
    """The variables to pin on this machine (see the module docstring)."""
    out = {"OPENBLAS_NUM_THREADS": "1"}
    if os.uname().machine.lower() in ("x86_64", "amd64"):
        if {"avx2", "fma"} <= cpu_flags():
            out["OPENBLAS_CORETYPE"] = BLAS_CORE
        if _numpy_at_least(2, 4):
            out["NPY_DISABLE_CPU_FEATURES"] = NUMPY_DISABLED
    return out


def pin() -> dict[str, str]:
    """Set :func:`settings` in ``os.environ`` where unset, if numpy is not loaded yet;
    returns (and records in :data:`PINNED`) what it set."""
    if "numpy" in sys.modules:
        return {}
    for name, value in settings().items():
        if name not in os.environ:
            os.environ[name] = value
            PINNED[name] = value
    return dict(PINNED)


pin()
