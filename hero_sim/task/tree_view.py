"""The decision tree in use, as figure 12 draws it: tests, value ranges, moving costs.

Each internal node is a position-dependent sensing feature; each branch is labelled by the
value range it stands for (a value merged with its neighbours within the feature's expected
error, section 3) and by the moving cost, in seconds, of going from the node's sensing
position to the next test's; leaves are grasp classes.
"""

from __future__ import annotations

from collections.abc import Callable

from cslearn.features import Feature, Kind
from cslearn.tree import Node
from hero_sim import events as ev
from hero_sim.task.environment import parse_position


def _range(f: Feature, value) -> str:
    if f.kind is Kind.NUMERIC:
        lo, hi = float(value) - f.error, float(value) + f.error
        return f"[{lo:.3g}, {hi:.3g}]"
    return str(value)


def snapshot(
    node: Node | None,
    features: dict[str, Feature],
    object_index: int,
    move_seconds: Callable[[tuple[float, float] | None, tuple[float, float]], float],
    title: str = "",
) -> ev.TreeSnapshot:
    """A :class:`TreeSnapshot` of ``node`` (None: the learner keeps no tree).

    Args:
        features: the features by name (for kinds and expected errors).
        move_seconds: moving cost between two sensing positions ``(d, theta)`` (None: from
            where the robot stands when the object arrives).
    """
    if node is None:
        return ev.TreeSnapshot(object_index=object_index, text=title or "(no tree)")
    nodes: list[dict] = []
    edges: list[dict] = []
    lines: list[str] = [title] if title else []

    def walk(n: Node, where: tuple[float, float] | None, depth: int, branch: str) -> int:
        nid = len(nodes)
        if n.is_leaf:
            nodes.append({"id": nid, "label": str(n.label), "kind": "leaf"})
            lines.append("  " * depth + f"{branch}=> {n.label}")
            return nid
        assert n.feature is not None  # a test node names its feature
        pos = parse_position(n.feature)
        move = move_seconds(where, pos)
        nodes.append({"id": nid, "label": n.feature, "kind": "test"})
        lines.append(
            "  " * depth + f"{branch}{n.feature}" + ("" if depth else f"   (move {move:.0f} s)")
        )
        # (graph nodes carry the bare test or class; the recorder prefixes branch labels)
        f = features[n.feature]
        children = [
            (_range(f, value), child)
            for _, (value, child) in sorted(n.branches.items(), key=lambda kv: str(kv[1][0]))
        ]
        if n.unknown is not None:
            children.append(("other", n.unknown))
        for label, child in children:
            if child.feature is not None:  # figure 12: a branch is a motion with its cost
                label += f" ({move_seconds(pos, parse_position(child.feature)):.0f} s)"
            cid = walk(child, pos, depth + 1, f"{label}: ")
            edges.append({"source": nid, "target": cid, "label": label})
        return nid

    walk(node, None, 0, "")
    return ev.TreeSnapshot(
        object_index=object_index, text="\n".join(lines), nodes=nodes, edges=edges
    )
