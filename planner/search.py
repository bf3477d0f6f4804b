"""A* over the behavior graph (heapq, deterministic tie-breaks (f, g, counter)) and an exhaustive
reference search for tests.

Goal: any node at the horizon (k = T) or with s >= the route goal. Duplicate detection merges
only identical states (Node.key) and keeps the lowest g; a node popped with a g worse than the
best known for its key is skipped. With an admissible heuristic the first goal popped is optimal.

Incumbent: the cheapest goal generated so far (cost g_inc, an upper bound of the optimum; it is
in the open list with f = g_inc, since h = 0 at a goal). A child with g >= g_inc, or with
g + h >= g_inc, would be popped only after the incumbent (ties: the incumbent has the lower
counter, or an equal-cost goal is returned instead), so it is neither evaluated nor pushed:
the optimal cost is unchanged, fewer heuristic calls and heap pushes. The heuristic gets the
room g_inc - g and may stop early once its bound reaches it (heuristics.h_all, cap).
"""

from __future__ import annotations

import heapq
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass

from planner import kernel
from planner.expansion import ActionSelection, Node, expand, make_root
from planner.heuristics import h_all, h_zero, make_bounds
from planner.prediction import Scene

__all__ = ["SearchResult", "astar", "exhaustive_cost_to_go", "is_goal", "path_of"]

Heuristic = Callable[..., float]  # (node, scene, bounds[, cap]) -> lower bound of the cost-to-go
_CAPPED = {h_all}  # heuristics taking the cap argument


@dataclass
class SearchResult:
    """goal: the optimal goal node (None if none was found); path: root..goal;
    timed_out: the deadline stopped the search."""

    goal: Node | None
    path: list[Node]
    nodes_expanded: int
    nodes_generated: int
    timed_out: bool


def is_goal(node: Node, sc: Scene) -> bool:
    return node.k >= sc.n_steps or node.s >= sc.goal_s_m


def path_of(node: Node | None) -> list[Node]:
    out = []
    while node is not None:
        out.append(node)
        node = node.parent
    return out[::-1]


def astar(
    sc: Scene,
    sel: ActionSelection,
    heuristic: Heuristic,
    deadline_s: float = math.inf,
    root: Node | None = None,
    max_expansions: int = 0,
    engine: str = "auto",
) -> SearchResult:
    """A* from the root; deadline_s is an absolute time.perf_counter() value; max_expansions > 0
    caps the expansions (deterministic budget). Either limit ends the search with timed_out.

    engine: "python" runs the code of this module (the reference); "kernel" the compiled copy in
    planner/kernel.py (same results, ~50x faster); "auto" the kernel for h_0 / h_all when numba
    is installed, unless the environment sets GBMP_ENGINE=python."""
    root = root if root is not None else make_root(sc)
    if engine == "auto":
        engine = os.environ.get("GBMP_ENGINE", "kernel")
        if engine == "kernel" and not (kernel.HAVE_NUMBA and heuristic in (h_all, h_zero)):
            engine = "python"
    if engine == "kernel":
        return _astar_kernel(sc, sel, heuristic, deadline_s, root, max_expansions)
    if engine != "python":
        raise ValueError(f"engine must be 'auto', 'python' or 'kernel', got {engine!r}")
    hb = make_bounds(sc.params)
    capped = heuristic in _CAPPED
    counter = 0
    open_: list = [(heuristic(root, sc, hb), 0.0, counter, root)]
    best: dict[tuple, float] = {root.key(): 0.0}
    expanded = generated = 0
    inc = math.inf  # cost of the cheapest goal generated so far (module docstring)
    push, pop = heapq.heappush, heapq.heappop
    n_steps, goal_s = sc.n_steps, sc.goal_s_m
    while open_:
        f, g, _, node = pop(open_)
        if g > best.get(node.key(), math.inf):
            continue  # superseded by a cheaper copy of the same state
        if node.k >= n_steps or node.s >= goal_s:  # is_goal
            return SearchResult(node, path_of(node), expanded, generated, False)
        if (expanded & 15) == 0 and time.perf_counter() > deadline_s:
            return SearchResult(None, [], expanded, generated, True)
        if max_expansions and expanded >= max_expansions:
            return SearchResult(None, [], expanded, generated, True)
        expanded += 1
        for c in expand(node, sc, sel):
            generated += 1
            cg = c.g
            if cg >= inc:
                continue  # cannot beat the incumbent goal (h >= 0)
            key = c.key()
            if cg >= best.get(key, math.inf):
                continue
            best[key] = cg
            fc = cg + (heuristic(c, sc, hb, inc - cg) if capped else heuristic(c, sc, hb))
            if fc >= inc:
                continue  # popped only after the incumbent: never needed
            if c.k >= n_steps or c.s >= goal_s:  # is_goal: h = 0, a new incumbent
                inc = cg
            counter += 1
            push(open_, (fc, cg, counter, c))
    return SearchResult(None, [], expanded, generated, False)


def _label(code: int, targets) -> str:
    kind, i = divmod(code, 16)
    name = kernel.ACTION_KINDS[kind]
    if name in ("idm", "v_d", "v_0", "root"):
        return name
    a = f"a={targets[i]:+g}"
    return a if name == "accel" else f"{name} {a}"


def _astar_kernel(sc, sel, heuristic, deadline_s, root, max_expansions) -> SearchResult:
    """astar on planner/kernel.py; the goal's node chain is rebuilt as Node objects."""
    r = kernel.run_search(sc, sel, heuristic is h_all, root, deadline_s, max_expansions)
    if r.goal < 0:
        timed_out = r.status in (kernel.S_DEADLINE, kernel.S_BUDGET)
        return SearchResult(None, [], r.expanded, r.generated, timed_out)
    offs = sc._kernel_pack[0]["offs"]
    targets = sc.params.accel_targets_mps2
    chain = []
    i = r.goal
    while i > 0:
        chain.append(i)
        i = int(r.ints[i, 4])
    node = root
    path = [root]
    chain.reverse()
    offs = offs.tolist()
    # the rows as Python numbers at once (tolist), not element by element
    for (k, lane, target, lc, _, action), st, g, terms in zip(
        r.ints[chain].tolist(), r.state[chain].tolist(), r.g[chain].tolist(), r.terms[chain].tolist()
    ):
        node = Node(
            k, st[0], st[1], st[2], st[3], st[4], st[5], offs[lane], offs[target], bool(lc), node,
            _label(action, targets), g, tuple(terms),
        )
        path.append(node)
    return SearchResult(node, path, r.expanded, r.generated, False)


def exhaustive_cost_to_go(sc: Scene, sel: ActionSelection, root: Node | None = None) -> dict[tuple, float]:
    """Optimal cost-to-go of every state reachable from the root, by full enumeration
    (depth-first with memoisation on Node.key: the cost-to-go depends on the state only, so
    this equals enumerating every path). Returns {Node.key(): cost-to-go}; inf for dead ends.
    The root's optimal cost is result[root.key()]. Intended for small horizons only.
    """
    root = root if root is not None else make_root(sc)
    memo: dict[tuple, float] = {}

    def ctg(node: Node) -> float:
        key = node.key()
        if key in memo:
            return memo[key]
        if is_goal(node, sc):
            memo[key] = 0.0
            return 0.0
        best = math.inf
        for c in expand(node, sc, sel):
            v = (c.g - node.g) + ctg(c)
            if v < best:
                best = v
        memo[key] = best
        return best

    ctg(root)
    return memo
