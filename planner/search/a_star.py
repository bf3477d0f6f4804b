"""A* over the behavior graph (heapq, deterministic tie-breaks (f, g, counter)), compiled.

Goal: any node at the horizon (k = T) or with s >= the route goal. Duplicate detection merges
only identical states (the snapped state, `_key`) and keeps the lowest g; a node popped with a g
worse than the best known for its key is skipped. With an admissible heuristic the first goal
popped is optimal.

Incumbent: the cheapest goal generated so far (cost g_inc, an upper bound of the optimum; it is
in the open list with f = g_inc, since h = 0 at a goal). A child with g >= g_inc, or with
g + h >= g_inc, would be popped only after the incumbent (ties: the incumbent has the lower
counter, or an equal-cost goal is returned instead), so it is neither evaluated nor pushed:
the optimal cost is unchanged, fewer heuristic calls and heap pushes. The heuristic gets the
room g_inc - g and may stop early once its bound reaches it (heuristics.h_all, cap).

Nodes live in growing arrays (ints: k, lane, target, lc, parent, action; state: s, d, theta,
kappa, v, a; g; terms); the duplicate table maps the state key to the best g.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from planner.jit import JIT, njit, now
from planner.prediction import Scene
from planner.search.checks import snap
from planner.search.edges import A_ROOT, expand_node
from planner.search.heuristics import h_all as _h_all
from planner.search.nodes import ActionSelection, Node, action_label, make_root
from planner.search.pack import Packed, pack

__all__ = ["Heuristic", "SearchResult", "astar", "expand", "h_all", "h_zero", "is_goal", "path_of"]

_INF = math.inf
# search status
S_FOUND, S_EXHAUSTED, S_DEADLINE, S_BUDGET = 0, 1, 2, 3

if JIT:
    from numba import types
    from numba.typed import Dict

    _KEY_T = types.Tuple((types.int64,) * 7)

    def _key_table():
        return Dict.empty(key_type=_KEY_T, value_type=types.float64)

else:  # the same code as Python: a dict

    def _key_table():
        return {}


_key_table = njit(cache=True)(_key_table) if JIT else _key_table


@dataclass
class SearchResult:
    """goal: the optimal goal node (None if none was found); path: root..goal;
    timed_out: the deadline or the expansion budget stopped the search."""

    goal: Node | None
    path: list[Node]
    nodes_expanded: int
    nodes_generated: int
    timed_out: bool


Heuristic = Callable[..., float]


def h_zero(node: Node, sc: Scene, cap: float = _INF) -> float:
    """h_0 = 0."""
    return 0.0


def h_all(node: Node, sc: Scene, cap: float = _INF) -> float:
    """The paper's h_all at a node (planner.search.heuristics); cap as there."""
    pk = pack(sc)
    sa = pk.arrays
    return float(
        _h_all(
            pk.params,
            sa.cfg,
            sa.occ,
            sa.grid,
            sa.vdt,
            sa.bands,
            pk.work().hb,
            int(node.k),
            pk.band_index[node.lane],
            bool(node.lc),
            float(node.s),
            float(node.d),
            float(node.v),
            float(node.a),
            float(cap),
        )
    )


def is_goal(node: Node, sc: Scene) -> bool:
    return node.k >= sc.n_steps or node.s >= sc.goal_s_m


def path_of(node: Node | None) -> list[Node]:
    out = []
    while node is not None:
        out.append(node)
        node = node.parent
    return out[::-1]


def _node_arrays(node: Node, pk: Packed) -> tuple[np.ndarray, np.ndarray]:
    bi = pk.band_index
    st = np.array([node.s, node.d, node.theta, node.kappa, node.v, node.a], dtype=np.float64)
    ints = np.array([bi[node.lane], bi[node.target], 1 if node.lc else 0], dtype=np.int64)
    return st, ints


def astar(
    sc: Scene,
    sel: ActionSelection,
    heuristic: Heuristic = h_zero,
    deadline_s: float = math.inf,
    root: Node | None = None,
    max_expansions: int = 0,
) -> SearchResult:
    """A* from the root (default: make_root(sc); another node of the scene's graph gives its
    cost-to-go) with heuristic h_zero or h_all; deadline_s is an absolute time.perf_counter()
    value; max_expansions > 0 caps the expansions (a deterministic budget). Either limit ends
    the search with timed_out."""
    if heuristic is not h_all and heuristic is not h_zero:
        raise ValueError("astar runs h_zero or h_all (planner.search), got another heuristic")
    root = root if root is not None else make_root(sc)
    pk = pack(sc)
    st, ri = _node_arrays(root, pk)
    dl = deadline_s if deadline_s != math.inf else 1e300
    status, goal, expanded, generated, nn, ints, state, g, terms = _search(
        pk.params,
        pk.arrays,
        sel.record(),
        pk.work(),
        heuristic is h_all,
        int(root.k),
        st,
        ri,
        float(dl),
        int(max_expansions),
    )
    if goal < 0:
        return SearchResult(None, [], int(expanded), int(generated), status in (S_DEADLINE, S_BUDGET))
    chain = []
    i = int(goal)
    while i > 0:
        chain.append(i)
        i = int(ints[i, 4])
    chain.reverse()
    path = [root]
    node = root
    offs = pk.offsets
    targets = sc.params.accel_targets_mps2
    # the rows as Python numbers at once (tolist), not element by element
    for (k, lane, target, lc, _, action), x, gc, tm in zip(
        ints[chain].tolist(), state[chain].tolist(), g[chain].tolist(), terms[chain].tolist(), strict=True
    ):
        node = Node(
            k, *x, offs[lane], offs[target], bool(lc), node, action_label(action, targets), gc, tuple(tm)
        )
        path.append(node)
    return SearchResult(node, path, int(expanded), int(generated), False)


def expand(node: Node, sc: Scene, sel: ActionSelection) -> list[Node]:
    """The children of a node (edges.expand_node) as Nodes."""
    pk = pack(sc)
    st, ri = _node_arrays(node, pk)
    w = pk.work()
    nc = expand_node(
        pk.params,
        pk.arrays,
        sel.record(),
        w,
        int(node.k),
        int(ri[0]),
        int(ri[1]),
        int(ri[2]),
        st,
        float(node.g),
    )
    offs = pk.offsets
    targets = sc.params.accel_targets_mps2
    out = []
    for c in range(nc):
        lane, target, lc, action = (int(x) for x in w.cint[c])
        x = w.cst[c].tolist()
        label = action_label(action, targets)
        terms = tuple(w.cterm[c].tolist())
        out.append(
            Node(node.k + 1, *x, offs[lane], offs[target], bool(lc), node, label, float(w.cg[c]), terms)
        )
    return out


@njit(cache=True)
def _q(x):
    """The integer n of a state value snapped to n * 1e-9 (`snap`): two values snap alike iff
    their n are equal (|n| < 2**53), and integers hash several times faster than floats."""
    return np.int64(math.floor(x * 1e9 + 0.5))


@njit(cache=True)
def _key(k, lane, target, lc, s, v, a, d, theta, kappa):
    """The identity of a state (Node.key) as one tuple type: (k, lane, target and lc packed into
    one integer; s, v, a, d, theta, kappa as `_q` integers), with target -1 and d = theta =
    kappa = 0 in lane keeping (where Node.key leaves them out)."""
    if lc == 1:
        head = ((k * 4096 + lane + 1) * 4096 + target + 1) * 2 + 1
        return (np.int64(head), _q(s), _q(v), _q(a), _q(d), _q(theta), _q(kappa))
    head = (k * 4096 + lane + 1) * 4096 * 2
    return (np.int64(head), _q(s), _q(v), _q(a), np.int64(0), np.int64(0), np.int64(0))


@njit(cache=True)
def _state_key(k, ints, state):
    """`_key` of the node (k, band ints = (lane, target, lc), state (s, d, theta, kappa, v, a))."""
    return _key(k, ints[0], ints[1], ints[2], state[0], state[4], state[5], state[1], state[2], state[3])


@njit(cache=True)
def _grow(ints, state, g, terms):
    n = ints.shape[0] * 2
    i2 = np.empty((n, ints.shape[1]), dtype=np.int64)
    s2 = np.empty((n, 6))
    g2 = np.empty(n)
    t2 = np.empty((n, 6))
    m = ints.shape[0]
    i2[:m] = ints
    s2[:m] = state
    g2[:m] = g
    t2[:m] = terms
    return i2, s2, g2, t2


# The A* loop is one function (~130 lines): its state (open list, node arrays, counters) is
# local; the expansion and the heuristic are the calls.
@njit(cache=True)
def _search(prm, sa, sel, w, use_h, k0, root_state, root_ints, deadline, max_exp):
    cfg = sa.cfg
    T = cfg.n_steps
    goal_s = cfg.goal_s
    cap_n = 4096
    ints = np.empty((cap_n, 6), dtype=np.int64)  # k, lane, target, lc, parent, action
    state = np.empty((cap_n, 6))
    g = np.empty(cap_n)
    terms = np.zeros((cap_n, 6))
    nn = 1
    ints[0, 0] = k0
    ints[0, 1] = root_ints[0]
    ints[0, 2] = root_ints[1]
    ints[0, 3] = root_ints[2]
    ints[0, 4] = -1
    ints[0, 5] = A_ROOT * 16
    for q in range(6):
        state[0, q] = root_state[q]
    g[0] = 0.0
    st = w.st
    cst, cg, cint, cterm = w.cst, w.cg, w.cint, w.cterm
    occ, grid, vdt, bands, hb = sa.occ, sa.grid, sa.vdt, sa.bands, w.hb
    best = _key_table()
    best[_state_key(k0, root_ints, root_state)] = 0.0
    h0 = 0.0
    if use_h:
        h0 = _h_all(
            prm,
            cfg,
            occ,
            grid,
            vdt,
            bands,
            hb,
            k0,
            root_ints[0],
            root_ints[2] == 1,
            root_state[0],
            root_state[1],
            root_state[4],
            root_state[5],
            _INF,
        )
    heap = [(h0, 0.0, 0, 0)]
    counter = 0
    expanded = 0
    generated = 0
    inc = _INF  # cost of the cheapest goal generated so far (module docstring)
    while len(heap) > 0:
        item = heapq.heappop(heap)
        gq = item[1]
        ni = item[3]
        kq = ints[ni, 0]
        lcq = ints[ni, 3]
        key = _key(
            kq,
            ints[ni, 1],
            ints[ni, 2],
            lcq,
            state[ni, 0],
            state[ni, 4],
            state[ni, 5],
            state[ni, 1],
            state[ni, 2],
            state[ni, 3],
        )
        if gq > best.get(key, _INF):
            continue  # superseded by a cheaper copy of the same state
        if kq >= T or state[ni, 0] >= goal_s:
            return S_FOUND, ni, expanded, generated, nn, ints, state, g, terms
        if (expanded & 15) == 0 and deadline < 1e299 and now() > deadline:
            return S_DEADLINE, -1, expanded, generated, nn, ints, state, g, terms
        if max_exp > 0 and expanded >= max_exp:
            return S_BUDGET, -1, expanded, generated, nn, ints, state, g, terms
        expanded += 1
        for q in range(6):
            st[q] = state[ni, q]
        nc = expand_node(prm, sa, sel, w, kq, ints[ni, 1], ints[ni, 2], lcq, st, g[ni])
        for c in range(nc):
            generated += 1
            gc = cg[c]
            if gc >= inc:
                continue  # cannot beat the incumbent goal (h >= 0)
            lcc = cint[c, 2]
            s_c = snap(cst[c, 0])
            d_c = snap(cst[c, 1])
            th_c = snap(cst[c, 2])
            ka_c = snap(cst[c, 3])
            v_c = snap(cst[c, 4])
            a_c = snap(cst[c, 5])
            key = _key(kq + 1, cint[c, 0], cint[c, 1], lcc, s_c, v_c, a_c, d_c, th_c, ka_c)
            if gc >= best.get(key, _INF):
                continue
            best[key] = gc
            hc = 0.0
            if use_h:
                hc = _h_all(
                    prm,
                    cfg,
                    occ,
                    grid,
                    vdt,
                    bands,
                    hb,
                    kq + 1,
                    cint[c, 0],
                    lcc == 1,
                    s_c,
                    d_c,
                    v_c,
                    a_c,
                    inc - gc,
                )
            fc = gc + hc
            if fc >= inc:
                continue  # popped only after the incumbent: never needed
            if nn >= ints.shape[0]:
                ints, state, g, terms = _grow(ints, state, g, terms)
            ints[nn, 0] = kq + 1
            ints[nn, 1] = cint[c, 0]
            ints[nn, 2] = cint[c, 1]
            ints[nn, 3] = lcc
            ints[nn, 4] = ni
            ints[nn, 5] = cint[c, 3]
            state[nn, 0], state[nn, 1], state[nn, 2] = s_c, d_c, th_c
            state[nn, 3], state[nn, 4], state[nn, 5] = ka_c, v_c, a_c
            g[nn] = gc
            for q in range(6):
                terms[nn, q] = cterm[c, q]
            if kq + 1 >= T or s_c >= goal_s:  # a goal: h = 0, a new incumbent
                inc = gc
            counter += 1
            heapq.heappush(heap, (fc, gc, counter, nn))
            nn += 1
    return S_EXHAUSTED, -1, expanded, generated, nn, ints, state, g, terms
