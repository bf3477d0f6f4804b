"""The exhaustive oracle: the optimal cost-to-go of every state reachable from a root, by full
enumeration over the one expansion (edges.expand_node), for checking A* and the heuristics on
small horizons.

The graph is layered (every edge goes from step k to k + 1), so the states are enumerated layer
by layer, identical states (the search's key: the snapped state) merged; the cost-to-go then
follows backwards: 0 at a goal (k = T or s >= the route goal; not expanded), else the minimum
over the node's edges of edge cost + the child's cost-to-go, inf at a dead end. The
cost-to-go depends on the state only, so this equals enumerating every path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.jit import njit
from planner.prediction import Scene
from planner.search.a_star import _key, _key_table, _node_arrays, _state_key
from planner.search.checks import snap
from planner.search.edges import expand_node
from planner.search.heuristics import h_all
from planner.search.nodes import ActionSelection, Node, make_root
from planner.search.pack import pack

__all__ = ["Exhaustive", "exhaustive", "exhaustive_cost_to_go"]


@dataclass(frozen=True)
class Exhaustive:
    """Every reachable state (row i: k, band offsets lane / target, lc, state s, d, theta, kappa,
    v, a), its optimal cost-to-go (inf: no goal reachable) and, if asked for, h_all there.
    Row 0 is the root; root_cost its cost-to-go."""

    k: np.ndarray
    lane: np.ndarray
    target: np.ndarray
    lc: np.ndarray
    state: np.ndarray
    cost_to_go: np.ndarray
    h_all: np.ndarray | None

    @property
    def root_cost(self) -> float:
        return float(self.cost_to_go[0])

    def __len__(self) -> int:
        return len(self.k)


def exhaustive(
    sc: Scene,
    sel: ActionSelection,
    root: Node | None = None,
    with_h_all: bool = False,
    max_states: int = 5_000_000,
) -> Exhaustive:
    """The oracle from the root (default make_root(sc)); ValueError beyond max_states states."""
    root = root if root is not None else make_root(sc)
    pk = pack(sc)
    st, ri = _node_arrays(root, pk)
    n, ints, state, ctg, h = _enumerate(
        pk.params, pk.arrays, sel.record(), pk.work(), st, ri, int(root.k), bool(with_h_all), int(max_states)
    )
    if n < 0:
        raise ValueError(f"more than {max_states} states reachable: the oracle is for small horizons")
    offs = np.asarray(pk.offsets, dtype=np.int64)
    return Exhaustive(
        ints[:n, 0].copy(),
        offs[ints[:n, 1]],
        offs[ints[:n, 2]],
        ints[:n, 3].astype(bool),
        state[:n].copy(),
        ctg[:n].copy(),
        h[:n].copy() if with_h_all else None,
    )


def exhaustive_cost_to_go(sc: Scene, sel: ActionSelection, root: Node | None = None) -> dict[tuple, float]:
    """{Node.key(): optimal cost-to-go} of every state reachable from the root (`exhaustive`)."""
    ex = exhaustive(sc, sel, root)
    out = {}
    for i in range(len(ex)):
        s, d, th, ka, v, a = ex.state[i].tolist()
        k, lane, tgt = int(ex.k[i]), int(ex.lane[i]), int(ex.target[i])
        key = (k, lane, tgt, s, v, a, d, th, ka) if ex.lc[i] else (k, lane, s, v, a)
        out[key] = float(ex.cost_to_go[i])
    return out


@njit(cache=True)
def _grow_nodes(ints, state, eptr):
    m = ints.shape[0]
    ints2 = np.empty((2 * m, 4), dtype=np.int64)
    state2 = np.empty((2 * m, 6))
    eptr2 = np.zeros(2 * m + 1, dtype=np.int64)
    ints2[:m] = ints
    state2[:m] = state
    eptr2[: m + 1] = eptr
    return ints2, state2, eptr2


@njit(cache=True)
def _grow_edges(e_child, e_cost):
    m = e_child.shape[0]
    c2 = np.empty(2 * m, dtype=np.int64)
    k2 = np.empty(2 * m)
    c2[:m] = e_child
    k2[:m] = e_cost
    return c2, k2


@njit(cache=True)
def _enumerate(prm, sa, sel, w, root_state, root_ints, k0, with_h, max_states):
    cfg = sa.cfg
    T = cfg.n_steps
    goal_s = cfg.goal_s
    cap = 1024
    ints = np.empty((cap, 4), dtype=np.int64)  # k, lane, target, lc
    state = np.empty((cap, 6))
    eptr = np.zeros(cap + 1, dtype=np.int64)  # node i's edges: eptr[i] : eptr[i + 1]
    e_child = np.empty(4 * cap, dtype=np.int64)
    e_cost = np.empty(4 * cap)
    ints[0, 0], ints[0, 1], ints[0, 2], ints[0, 3] = k0, root_ints[0], root_ints[1], root_ints[2]
    for q in range(6):
        state[0, q] = root_state[q]
    index = _key_table()
    index[_state_key(k0, root_ints, root_state)] = 0.0
    n = 1
    ne = 0
    st = w.st
    i = 0
    while i < n:
        k = ints[i, 0]
        eptr[i] = ne
        if not (k >= T or state[i, 0] >= goal_s):
            for q in range(6):
                st[q] = state[i, q]
            nc = expand_node(prm, sa, sel, w, k, ints[i, 1], ints[i, 2], ints[i, 3], st, 0.0)
            for c in range(nc):
                x = np.empty(6)
                for q in range(6):
                    x[q] = snap(w.cst[c, q])
                lcc = w.cint[c, 2]
                key = _key(k + 1, w.cint[c, 0], w.cint[c, 1], lcc, x[0], x[4], x[5], x[1], x[2], x[3])
                j = int(index.get(key, -1.0))
                if j < 0:
                    if n >= max_states:
                        return -1, ints, state, np.empty(0), np.empty(0)
                    if n >= ints.shape[0]:
                        ints, state, eptr = _grow_nodes(ints, state, eptr)
                    j = n
                    index[key] = float(j)
                    ints[j, 0], ints[j, 1], ints[j, 2], ints[j, 3] = k + 1, w.cint[c, 0], w.cint[c, 1], lcc
                    for q in range(6):
                        state[j, q] = x[q]
                    n += 1
                if ne >= e_child.shape[0]:
                    e_child, e_cost = _grow_edges(e_child, e_cost)
                e_child[ne] = j
                e_cost[ne] = w.cg[c]
                ne += 1
        i += 1
    eptr[n] = ne
    ctg = np.empty(n)
    for i in range(n - 1, -1, -1):  # children have larger indices than their parents
        k = ints[i, 0]
        if k >= T or state[i, 0] >= goal_s:
            ctg[i] = 0.0
            continue
        b = math.inf
        for e in range(eptr[i], eptr[i + 1]):
            x = e_cost[e] + ctg[e_child[e]]
            if x < b:
                b = x
        ctg[i] = b
    h = np.zeros(n)
    if with_h:
        for i in range(n):
            h[i] = h_all(
                prm,
                cfg,
                sa.occ,
                sa.grid,
                sa.vdt,
                sa.bands,
                w.hb,
                ints[i, 0],
                ints[i, 1],
                ints[i, 3] == 1,
                state[i, 0],
                state[i, 1],
                state[i, 4],
                state[i, 5],
                math.inf,
            )
    return n, ints, state, ctg, h
