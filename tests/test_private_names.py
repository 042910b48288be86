"""No private name crosses a module boundary in the product code.

A leading underscore marks a name as its module's own business. This test holds the
product (``cslearn`` and ``hero_sim``) to that: no module imports another module's
private name, reads one through a module alias, or reads a private attribute that only
another module's classes define.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("cslearn", "hero_sim")


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _modules() -> dict[Path, ast.Module]:
    files = [p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))]
    return {p: ast.parse(p.read_text(), str(p)) for p in files}


def _own_attributes(tree: ast.Module) -> set[str]:
    """Private attributes a module's own code sets or defines (self._x = ..., def _x)."""
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in names if _private(n)}


def test_no_module_imports_another_modules_private_name():
    found = []
    for path, tree in _modules().items():
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (
                node.level > 0 or (node.module or "").split(".")[0] in PACKAGES
            ):
                found += [
                    f"{path.relative_to(ROOT)}:{node.lineno} imports {a.name}"
                    for a in node.names
                    if _private(a.name)
                ]
    assert not found, "\n".join(found)


def test_no_module_reads_a_private_attribute_only_other_modules_define():
    trees = _modules()
    owners: dict[str, set[Path]] = defaultdict(set)
    for path, tree in trees.items():
        for name in _own_attributes(tree):
            owners[name].add(path)
    found = []
    for path, tree in trees.items():
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and _private(node.attr)):
                continue
            if node.attr in owners and path not in owners[node.attr]:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} reads .{node.attr}")
    assert not found, "\n".join(found)
