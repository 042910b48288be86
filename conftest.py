"""Repository-level pytest configuration.

``--doctest-modules`` (pyproject) imports every module under ``hero_sim/``; the modules of
an optional extra import it at the top, so without the extra they are left out of
collection instead of failing it (their tests under ``tests/`` skip on their own).
"""

import importlib.util

# First, before any test module loads numpy: hero_sim's start-up settings pin numpy's and
# OpenBLAS's kernels (hero_sim/startup.py), so tests compute what `cshero` computes.
import hero_sim  # noqa: F401

collect_ignore_glob = []
if importlib.util.find_spec("gymnasium") is None:  # the "gym" extra
    collect_ignore_glob.append("hero_sim/envs/*")
