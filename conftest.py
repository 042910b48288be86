"""Repository-level pytest configuration.

``--doctest-modules`` (pyproject) imports every module under ``hero_sim/``; the modules of
an optional extra import it at the top, so without the extra they are left out of
collection instead of failing it (their tests under ``tests/`` skip on their own).
"""

import importlib.util

collect_ignore_glob = []
if importlib.util.find_spec("gymnasium") is None:  # the "gym" extra
    collect_ignore_glob.append("hero_sim/envs/*")
