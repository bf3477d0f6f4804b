"""Lane geometry and connectivity of a SUMO network, for building reference paths.

`LaneGraph` caches lane shapes (sumolib, internal lanes included), the connections between
lanes and the junction link indices; `LaneGraph.chain` concatenates the centre lines of a lane
sequence along a route (through the internal lanes of each connection) into one polyline.
Nothing here reads the simulation state: runner.sim.observe turns it into observations.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.jit import njit
from planner.scene_kernel import _interp as _interp_compiled
from sumo_scenarios.network import load_network

PASSENGER = "passenger"
# Where the path has to jump to a neighbour lane's connection it joins that connection's first
# internal lane this fraction along it, leaving its own lane JUMP_LEAVE_M before the lane end
# (a diagonal instead of a sideways step).
JUMP_JOIN_FRACTION = 0.7
JUMP_LEAVE_M = 15.0
# Where the path enters a neighbour of the lane a connection leads to (RouteLanes.entry_lane) it
# follows the connection to its end and joins the neighbour lane ENTRY_JOIN_M (at most
# ENTRY_JOIN_FRACTION of that lane) after its start: a diagonal on the edge, where the ego is
# in the connection's lane (for the cars behind it in SUMO) until it is across.
ENTRY_JOIN_M = 8.0
ENTRY_JOIN_FRACTION = 0.75


# A lane that does not lead on along the route must be left this far before its end (its band
# ends there; RouteLanes.free_m counts to there) [m]
LANE_END_MARGIN_M = 1.0


def jump_leave_m(lane_length_m: float) -> float:
    """How far before its end the path leaves a lane it has to jump from (JUMP_LEAVE_M, at most
    half the lane); a side lane off the route ends there too (`Observer._bands`)."""
    return min(JUMP_LEAVE_M, 0.5 * lane_length_m)


@dataclass(frozen=True)
class _Step:
    """How a path continues from one lane onto the next route edge."""

    conn: Any  # sumolib Connection
    from_lane: str  # == the path lane unless the path had to jump to a neighbour lane
    internal: tuple[str, ...]
    to_lane: str


@dataclass
class Chain:
    lanes: list[str]
    starts: list[float]  # s of each lane's first vertex in the concatenated polyline
    x: np.ndarray
    y: np.ndarray
    cum: np.ndarray
    conns: list[tuple[Any, int]]  # (connection, index into `lanes` of the lane it leaves)
    ends_at_route_end: bool
    ends: list[float]  # s where each lane's piece ends (before the jump trim for a jumped lane)
    junction_ids: tuple[str, ...] | None = None  # of each of `conns` (filled on first use)
    # LaneGraph.chain returns this same chain for every need_m in (need_lo, need_hi]
    need_lo: float = -math.inf
    need_hi: float = math.inf
    bands_plan: tuple | None = None  # (route, Observer._bands_plan of it) (filled on first use)
    # (x, y, cum, s of the polygon) of the smoothed chain (Observer._smoothed_path, on first use)
    smoothed: tuple | None = None


@njit(cache=True)
def drop_short_segments(x: np.ndarray, y: np.ndarray, min_len: float) -> np.ndarray:
    """Indices of the vertices to keep so that no segment is shorter than min_len: a vertex
    closer than that to the last kept one is dropped (the first and the last vertex stay; the
    kept vertex before the last one goes instead if it is too close to the end)."""
    n = len(x)
    keep = np.empty(n, dtype=np.int64)
    keep[0] = 0
    m = 1
    for i in range(1, n - 1):
        if math.hypot(x[i] - x[keep[m - 1]], y[i] - y[keep[m - 1]]) >= min_len:
            keep[m] = i
            m += 1
    if n > 1:
        if m > 1 and math.hypot(x[n - 1] - x[keep[m - 1]], y[n - 1] - y[keep[m - 1]]) < min_len:
            m -= 1
        keep[m] = n - 1
        m += 1
    return keep[:m]



def cum_length(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))


def project(
    x: np.ndarray, y: np.ndarray, cum: np.ndarray, px: float, py: float
) -> tuple[float, float, float]:
    """(s, d, distance) of point p on the polyline; d positive to the left."""
    x0, y0 = x[:-1], y[:-1]
    dx, dy = np.diff(x), np.diff(y)
    seg2 = dx * dx + dy * dy
    seg2 = np.where(seg2 < 1e-12, 1e-12, seg2)
    u = np.clip(((px - x0) * dx + (py - y0) * dy) / seg2, 0.0, 1.0)
    qx, qy = x0 + u * dx, y0 + u * dy
    dist2 = (px - qx) ** 2 + (py - qy) ** 2
    i = int(np.argmin(dist2))
    seg = math.sqrt(seg2[i])
    s = float(cum[i] + u[i] * seg)
    cross = dx[i] * (py - y0[i]) - dy[i] * (px - x0[i])
    return (
        s,
        float(math.copysign(math.sqrt(dist2[i]), cross) if cross != 0 else 0.0),
        float(math.sqrt(dist2[i])),
    )


def cut(x: np.ndarray, y: np.ndarray, cum: np.ndarray, s0: float, s1: float) -> tuple[np.ndarray, np.ndarray]:
    """The part of a polyline between s0 and s1 (clamped), with interpolated end points.

    The inner vertices are those with s0 < cum < s1: cum is non-decreasing, so a slice."""
    s0, s1 = max(0.0, s0), min(float(cum[-1]), s1)
    return _cut(x, y, cum, float(s0), float(s1))


@njit(cache=True)
def _cut(x, y, cum, s0, s1):
    """`cut` after the clamp: the end points by np.interp (planner.scene_kernel's copy of its C
    loop), the inner vertices the slice between searchsorted(s0, right) and searchsorted(s1, left)."""
    ends = np.empty(2)
    ends[0], ends[1] = s0, s1
    ex, ey = np.empty(2), np.empty(2)
    _interp_compiled(ends, cum, x, x[0], x[-1], ex)
    _interp_compiled(ends, cum, y, y[0], y[-1], ey)
    i0 = np.searchsorted(cum, s0, side="right")
    i1 = np.searchsorted(cum, s1, side="left")
    n = max(0, i1 - i0)
    xs, ys = np.empty(n + 2), np.empty(n + 2)
    xs[0], ys[0] = ex[0], ey[0]
    for k in range(n):
        xs[k + 1], ys[k + 1] = x[i0 + k], y[i0 + k]
    xs[n + 1], ys[n + 1] = ex[1], ey[1]
    return xs, ys


@njit(cache=True)
def _project_s(x0, y0, dx, dy, seg2, s0, length, px, py):
    """s of the point's projection on the nearest segment (`LaneGraph.project_on_lane`): per
    segment u = clip(((p - x0) . d) / |d|^2, 0, 1) and the squared distance to x0 + u d; the
    first minimum wins (the first NaN distance, as np.argmin's)."""
    bi, best, bu = -1, 0.0, 0.0
    for i in range(len(x0)):
        u = ((px - x0[i]) * dx[i] + (py - y0[i]) * dy[i]) / seg2[i]
        if u < 0.0:
            u = 0.0
        elif u > 1.0:
            u = 1.0
        ex = x0[i] + u * dx[i] - px
        ey = y0[i] + u * dy[i] - py
        d2 = ex * ex + ey * ey
        if math.isnan(d2):
            return s0[i] + u * length[i]
        if bi < 0 or d2 < best:
            bi, best, bu = i, d2, u
    return s0[bi] + bu * length[bi]


class LaneGraph:
    """Cached lane geometry and connectivity of one network (sumolib, internal lanes included)."""

    def __init__(self, net: Any) -> None:
        self.net = net
        self._shape: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._segs: dict[str, tuple[np.ndarray, ...]] = {}
        self._chains: dict[tuple, Chain] = {}
        self._steps: dict[tuple[str, str, str | None], _Step | None] = {}
        self._link_index: dict[int, int] = {}
        self._internal_conn: dict[str, Any] = {}
        self._internal_chain: dict[int, tuple[str, ...]] = {}
        self._allowed_lanes: dict[str, list[Any]] = {}
        self._connects: dict[tuple[str, str], bool] = {}
        self._linked: dict[tuple[int, int], bool] = {}
        self.roundabout_nodes: set[str] = set()
        for r in net.getRoundabouts():
            self.roundabout_nodes.update(r.getNodes())
        for node in net.getNodes():
            self._index_node(node)

    def _index_node(self, node: Any) -> None:
        """Link indices as in the junction's <request> rows (sumolib's getLinkIndex, precomputed)."""
        idx = 0
        incoming = {e.getID(): e for e in node.getIncoming()}
        for lane_id in node._incLanes:
            eid, _, li = lane_id.rpartition("_")
            edge = incoming.get(eid)
            if edge is None:
                continue
            for c in edge.getLane(int(li)).getOutgoing():
                ff, tf = c.getFromLane().getEdge().getFunction(), c.getToLane().getEdge().getFunction()
                if tf == "walkingarea" or (ff == "walkingarea" and tf != "crossing"):
                    continue
                self._link_index[id(c)] = idx
                idx += 1
                for lane in self.via_chain(c):
                    self._internal_conn.setdefault(lane, c)

    # ---- geometry --------------------------------------------------------------------------------
    def shape(self, lane_id: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        g = self._shape.get(lane_id)
        if g is None:
            pts = np.asarray(self.net.getLane(lane_id).getShape(), dtype=float)
            x, y = pts[:, 0].copy(), pts[:, 1].copy()
            g = (x, y, cum_length(x, y))
            self._shape[lane_id] = g
        return g

    def project_on_lane(self, lane_id: str, px: float, py: float) -> float:
        """s (shape metres) of a point's projection on a lane (segment arrays cached per lane)."""
        seg = self._segs.get(lane_id)
        if seg is None:
            x, y, cum = self.shape(lane_id)
            dx, dy = np.diff(x), np.diff(y)
            seg2 = np.maximum(dx * dx + dy * dy, 1e-12)
            seg = (x[:-1], y[:-1], dx, dy, seg2, cum[:-1], np.sqrt(seg2))
            self._segs[lane_id] = seg
        return float(_project_s(*seg, float(px), float(py)))

    def chain_cached(self, lane_id: str, route: tuple[str, ...], k: int, need_m: float) -> Chain:
        """`chain` without lanes behind, cached per (lane, route ahead, need rounded up to 50 m)."""
        bucket = max(1, math.ceil(need_m / 50.0))
        key = (lane_id, route[k : k + 12], bucket)
        ch = self._chains.get(key)
        if ch is None:
            if len(self._chains) > 20000:
                self._chains.clear()
            ch = self.chain(lane_id, route, k, need_m=bucket * 50.0)
            self._chains[key] = ch
        return ch

    def lane(self, lane_id: str) -> Any:
        return self.net.getLane(lane_id)

    def via_chain(self, conn: Any) -> tuple[str, ...]:
        """The internal lanes a connection drives through, in order (they can chain)."""
        key = id(conn)
        chain = self._internal_chain.get(key)
        if chain is None:
            out: list[str] = []
            via = conn.getViaLaneID()
            target = conn.getToLane()
            while via and via not in out:
                out.append(via)
                nxt = ""
                for c in self.net.getLane(via).getOutgoing():
                    if c.getToLane() is target:
                        nxt = c.getViaLaneID() or ""
                        break
                via = nxt
            chain = tuple(out)
            self._internal_chain[key] = chain
        return chain

    def connection_of_internal(self, lane_id: str) -> Any | None:
        """The normal-lane connection whose internal chain contains this internal lane."""
        return self._internal_conn.get(lane_id)

    def link_index(self, conn: Any) -> int:
        return self._link_index.get(id(conn), -1)

    def passenger_lanes(self, edge_id: str) -> list[Any]:
        lanes = self._allowed_lanes.get(edge_id)
        if lanes is None:
            lanes = [ln for ln in self.net.getEdge(edge_id).getLanes() if ln.allows(PASSENGER)]
            self._allowed_lanes[edge_id] = lanes
        return lanes

    # ---- connectivity ----------------------------------------------------------------------------
    def step(self, lane_id: str, next_edge: str, after_edge: str | None = None) -> _Step | None:
        """Best way from `lane_id` onto `next_edge` (cached); None if the edge is not reachable.

        Among the connections onto `next_edge` the one whose target lane also continues to
        `after_edge` (the route edge after it) wins, then the smallest lateral jump: at a lane
        split the path takes the branch that stays on the route.
        """
        key = (lane_id, next_edge, after_edge)
        if key in self._steps:
            return self._steps[key]
        lane = self.net.getLane(lane_id)
        res = self._best_from(lane, next_edge, after_edge)
        if res is None:  # the path lane does not continue the route: nearest lane that does
            edge_lanes = self.passenger_lanes(lane.getEdge().getID())
            me = lane.getIndex()
            for other in sorted(edge_lanes, key=lambda ln: (abs(ln.getIndex() - me), ln.getIndex())):
                if other is not lane:
                    res = self._best_from(other, next_edge, after_edge)
                    if res is not None:
                        break
        self._steps[key] = res
        return res

    def _best_from(self, lane: Any, next_edge: str, after_edge: str | None) -> _Step | None:
        def rank(to: Any) -> float:
            return 0.0 if after_edge is None or self.connects_to_edge(to, after_edge) else 1.0

        return self.best_connection(lane, next_edge, rank)

    def best_connection(self, lane: Any, next_edge: str, rank: Callable[[Any], float]) -> _Step | None:
        """The connection from `lane` onto a passenger lane of `next_edge` with the lowest
        (rank(target lane), lateral jump between the lane ends); None if there is none."""
        best = None
        end = np.asarray(lane.getShape()[-1])
        for c in lane.getOutgoing():
            to = c.getToLane()
            if to.getEdge().getID() != next_edge or not to.allows(PASSENGER):
                continue
            jump = float(np.hypot(*(np.asarray(to.getShape()[0]) - end)))
            key = (rank(to), jump)
            if best is None or key < best[0]:
                best = (key, c)
        if best is None:
            return None
        c = best[1]
        return _Step(c, c.getFromLane().getID(), self.via_chain(c), c.getToLane().getID())

    def internal_successor(self, lane_id: str) -> str | None:
        outs = self.net.getLane(lane_id).getOutgoing()
        if not outs:
            return None
        c = outs[0]
        return c.getViaLaneID() or c.getToLane().getID()

    def predecessor(self, lane_id: str, prev_edge: str) -> _Step | None:
        """A connection from `prev_edge` into `lane_id` (the one leaving the laterally nearest lane)."""
        key = ("<" + lane_id, prev_edge, None)
        if key in self._steps:
            return self._steps[key]
        target = self.net.getLane(lane_id)
        best = None
        for ln in self.passenger_lanes(prev_edge):
            for c in ln.getOutgoing():
                if c.getToLane() is target:
                    jump = float(
                        np.hypot(*(np.asarray(ln.getShape()[-1]) - np.asarray(target.getShape()[0])))
                    )
                    if best is None or jump < best[0]:
                        best = (jump, c)
        res = (
            None
            if best is None
            else _Step(best[1], best[1].getFromLane().getID(), self.via_chain(best[1]), lane_id)
        )
        self._steps[key] = res
        return res

    def connects_to_edge(self, lane: Any, edge_id: str) -> bool:
        """Whether a connection leads from the lane onto the edge (cached)."""
        key = (lane.getID(), edge_id)
        r = self._connects.get(key)
        if r is None:
            r = self._connects[key] = any(
                c.getToLane().getEdge().getID() == edge_id for c in lane.getOutgoing()
            )
        return r

    def lanes_linked(self, a: Any, b: Any) -> bool:
        """Whether lane `a` is lane `b` or has a connection onto it (cached)."""
        key = (id(a), id(b))  # sumolib lanes live as long as the network (as in _link_index)
        r = self._linked.get(key)
        if r is None:
            r = self._linked[key] = any(c.getToLane() is b for c in a.getOutgoing()) or a is b
        return r

    # ---- chains ----------------------------------------------------------------------------------
    def chain(
        self,
        lane_id: str,
        route: tuple[str, ...],
        k: int,
        need_m: float,
        behind_m: float = 0.0,
        lane_s_m: float = 0.0,
        step: Callable[[str, int], _Step | None] | None = None,
        enter: Callable[[str, int], str] | None = None,
    ) -> Chain:
        """Lanes from `lane_id` (on route edge k, or inside the junction after it) along the route.

        Reaches at least `need_m` beyond the start of `lane_id` (or the route end). With
        behind_m > lane_s_m, lanes before `lane_id` are prepended (the previous route edge).
        `step(lane, k)` chooses the way from a lane on route edge k onto edge k + 1 (default:
        `LaneGraph.step` with one edge of look-ahead; the ego's path uses RouteLanes.step).
        `enter(lane, k)`: the lane of route edge k the path enters where a connection (with
        internal lanes) leads onto `lane`; where it is another lane, the path crosses over to it
        diagonally (ENTRY_JOIN_M). Default: the connection's own lane; the ego's path uses
        RouteLanes.entry_lane.
        """
        lanes: list[str] = []
        conns: list[tuple[Any, int]] = []
        skip: dict[int, float] = {}
        trim: dict[int, float] = {}

        def join_diagonally(alt: str) -> None:
            # the next lane, `alt`, is entered from the connection's end, ENTRY_JOIN_M into it
            skip[len(lanes)] = min(ENTRY_JOIN_M, ENTRY_JOIN_FRACTION * float(self.shape(alt)[2][-1]))

        def entered(to_lane: str, k_to: int) -> str:
            # the lane the path enters after the internal lane lanes[-1]
            alt = to_lane if enter is None or not lanes[-1].startswith(":") else enter(to_lane, k_to)
            if alt != to_lane:
                join_diagonally(alt)
            return alt

        if behind_m > lane_s_m:
            lanes, conns = self._backward(lane_id, route, k)
            if not lanes and enter is not None and not lane_id.startswith(":"):
                lanes, conns = self._backward_entered(lane_id, route, k, enter)
                if lanes:  # behind the ego: the diagonal from the connection's own lane
                    join_diagonally(lane_id)
        lanes.append(lane_id)
        length = self.shape(lane_id)[2][-1]
        cur = lane_id
        while cur.startswith(":"):
            nxt = self.internal_successor(cur)
            if nxt is None:
                break
            if not nxt.startswith(":"):
                k = k + 1
                nxt = entered(nxt, k)
            lanes.append(nxt)
            length += self.shape(nxt)[2][-1]
            cur = nxt
        ends = False
        # the loop stops at the first length >= need_m, or at the route's end: the same lanes for
        # every need_m in (need_lo, need_hi] (Observer._ego_chain reuses the chain within that)
        need_lo, need_hi = -math.inf, math.inf
        while length < need_m:
            if k + 1 >= len(route):
                ends = True
                need_lo = float(length)
                break
            if step is None:
                st = self.step(cur, route[k + 1], route[k + 2] if k + 2 < len(route) else None)
            else:
                st = step(cur, k)
            if st is None:
                need_lo = float(length)
                break
            need_lo = float(length)
            conns.append((st.conn, len(lanes) - 1))
            if st.from_lane != cur and st.internal:
                # the path jumps to a neighbour lane's connection: leave this lane JUMP_LEAVE_M
                # before its end and join that connection's internal lane diagonally, instead of
                # a sideways step (the ego has to change lanes before here)
                cur_len = float(self.shape(cur)[2][-1])
                trim[len(lanes) - 1] = jump_leave_m(cur_len)
                skip[len(lanes)] = JUMP_JOIN_FRACTION * float(self.shape(st.internal[0])[2][-1])
            for ln in st.internal:
                lanes.append(ln)
                length += self.shape(ln)[2][-1]
            to_lane = entered(st.to_lane, k + 1)
            lanes.append(to_lane)
            length += self.shape(to_lane)[2][-1]
            cur, k = to_lane, k + 1
        else:
            need_hi = float(length)
        xs: list[np.ndarray] = []
        ys: list[np.ndarray] = []
        starts: list[float] = []
        s_acc = 0.0
        piece_ends: list[float] = []
        for i, ln in enumerate(lanes):
            x, y, cum = self.shape(ln)
            cut0, cut1 = skip.get(i, 0.0), trim.get(i, 0.0)
            if cut0 > 0.0 or cut1 > 0.0:
                x, y = cut(x, y, cum, cut0, float(cum[-1]) - cut1)
            if xs and math.hypot(x[0] - xs[-1][-1], y[0] - ys[-1][-1]) < 1e-6:
                x, y = x[1:], y[1:]
            elif xs:
                s_acc += math.hypot(x[0] - xs[-1][-1], y[0] - ys[-1][-1])
            starts.append(s_acc - cut0)  # s of the lane's (possibly skipped) first vertex
            xs.append(x)
            ys.append(y)
            s_acc += float(cum[-1]) - cut0 - cut1
            piece_ends.append(s_acc)
        X, Y = np.concatenate(xs), np.concatenate(ys)
        return Chain(lanes, starts, X, Y, cum_length(X, Y), conns, ends, piece_ends, None, need_lo, need_hi)

    def _backward_entered(
        self, lane_id: str, route: tuple[str, ...], k: int, enter: Callable[[str, int], str]
    ) -> tuple[list[str], list[tuple[Any, int]]]:
        """The lanes behind `lane_id` where no connection from route edge k - 1 leads onto it
        but the path enters it from a neighbour lane's connection (`chain`'s `enter`): that
        connection's lanes, so that the path behind the ego is the diagonal it came by."""
        if k <= 0:
            return [], []
        me = self.lane(lane_id).getIndex()
        for ln in self.passenger_lanes(route[k]):
            if abs(ln.getIndex() - me) != 1:
                continue
            st = self.predecessor(ln.getID(), route[k - 1])
            if st is not None and st.internal and enter(ln.getID(), k) == lane_id:
                return [st.from_lane, *st.internal], [(st.conn, 0)]
        return [], []

    def _backward(
        self, lane_id: str, route: tuple[str, ...], k: int
    ) -> tuple[list[str], list[tuple[Any, int]]]:
        if lane_id.startswith(":"):
            c = self.connection_of_internal(lane_id)
            if c is None:
                return [], []
            chain = self.via_chain(c)
            before = list(chain[: chain.index(lane_id)]) if lane_id in chain else []
            return [c.getFromLane().getID(), *before], [(c, 0)]
        if k <= 0:
            return [], []
        st = self.predecessor(lane_id, route[k - 1])
        if st is None:
            return [], []
        return [st.from_lane, *st.internal], [(st.conn, 0)]


@functools.lru_cache(maxsize=4)
def lane_graph(net_file: str) -> LaneGraph:
    """The cached LaneGraph of a network file (one per process and file)."""
    return LaneGraph(load_network(net_file, with_internal=True))



# A lane change needs at least this much of both lanes: a lane of the route that must be left
# sooner is not left by a change but by the path's jump at its end (RouteLanes.path_lane), and
# a side lane that must be left sooner is not entered across a junction (observe._bands) [m]
MIN_CHANGE_WINDOW_M = 10.0
# RouteLanes compares free distances only up to this far: beyond it two lanes count as equally
# good and the smaller lateral jump (or the ego's own lane) wins [m]
FREE_CAP_M = 500.0
# A lane a connection leads onto that must be left within this far of its start (and not sooner
# than MIN_CHANGE_WINDOW_M) leaves too little room for a change once the ego is on it: the path
# enters the neighbour lane that leads on farther instead (RouteLanes.entry_lane) [m]
ENTRY_CHANGE_MAX_M = 40.0


class RouteLanes:
    """The lane-level route of one vehicle: which lanes of its route lead on, and how far.

    free_m(lane, k) is how far one can drive from the start of `lane` (a passenger lane of route
    edge k) along the route without changing lanes: the lane's length plus, over its best
    connection onto route edge k + 1, the connection's internal lanes and that lane's free_m;
    a lane without a connection onto the next route edge must be left LANE_END_MARGIN_M before
    its end; a lane of the last route edge leads to the goal (inf). The latest point to leave a lane is therefore
    free_m from its start, and the window of a change into a neighbour lane is where both exist.

    `step` chooses among the connections onto the next route edge the one whose target lane
    leads farthest (capped at FREE_CAP_M), then the smallest lateral jump; `path_lane` chooses
    the lane the ego's reference path follows: its own lane while that leads on as far as the
    path reaches (or ends too soon for a change: MIN_CHANGE_WINDOW_M), else the lane of its
    edge that leads farthest (nearest first). The ego's
    lane is then a side band that ends where it must be left, and the path does not jump to a
    neighbour lane's connection at a lane end (`LaneGraph.chain`) where the change can be made
    on the ego's own edge. `entry_lane` looks one edge ahead: where a connection leads onto a
    lane that leaves too little room to change out of it, the path enters the neighbour lane.
    """

    def __init__(self, graph: LaneGraph, route: tuple[str, ...]) -> None:
        self.graph = graph
        self.route = tuple(route)
        self._free: dict[tuple[str, int], float] = {}
        self._steps: dict[tuple[str, int], _Step | None] = {}
        self._entries: dict[tuple[str, int], str] = {}

    def _length(self, lane_id: str) -> float:
        return float(self.graph.shape(lane_id)[2][-1])

    def free_m(self, lane_id: str, k: int) -> float:
        key = (lane_id, k)
        hit = self._free.get(key)
        if hit is not None:
            return hit
        g = self.graph
        if k + 1 >= len(self.route):
            out = math.inf
        else:
            on = -math.inf
            for c in g.lane(lane_id).getOutgoing():
                to = c.getToLane()
                if to.getEdge().getID() == self.route[k + 1] and to.allows(PASSENGER):
                    via = sum(self._length(v) for v in g.via_chain(c))
                    on = max(on, via + self.free_m(to.getID(), k + 1))
            length = self._length(lane_id)
            out = length + on if on > -math.inf else max(0.0, length - LANE_END_MARGIN_M)
        self._free[key] = out
        return out

    def step(self, lane_id: str, k: int) -> _Step | None:
        """The way from `lane_id` (on route edge k) onto route edge k + 1 (cached): the
        connection whose target leads farthest, then the smallest jump; if the lane has none,
        the nearest lane of the same edge that has one (the path jumps there, LaneGraph.chain)."""
        key = (lane_id, k)
        if key in self._steps:
            return self._steps[key]
        g = self.graph
        nxt = self.route[k + 1]

        def rank(to: Any) -> float:
            return -min(self.free_m(to.getID(), k + 1), FREE_CAP_M)

        lane = g.lane(lane_id)
        res = g.best_connection(lane, nxt, rank)
        if res is None:
            me = lane.getIndex()
            others = sorted(
                g.passenger_lanes(lane.getEdge().getID()), key=lambda ln: (abs(ln.getIndex() - me), ln.getIndex())
            )
            for other in others:
                if other is not lane:
                    res = g.best_connection(other, nxt, rank)
                    if res is not None:
                        break
        self._steps[key] = res
        return res

    def entry_lane(self, lane_id: str, k: int) -> str:
        """The lane of route edge k the path enters where a connection leads onto `lane_id`:
        that lane, unless it must be left within ENTRY_CHANGE_MAX_M of its start (but not within
        MIN_CHANGE_WINDOW_M: such a lane is left by the path's jump at its end) and a lane next
        to it leads on farther; then that lane (the farther of the two), which the path enters
        diagonally at the edge's start (`LaneGraph.chain`). So the ego knows before the junction
        that it has to be in that lane, instead of learning it on the edge with a few metres
        left for the change (cached)."""
        key = (lane_id, k)
        if key in self._entries:
            return self._entries[key]
        out = lane_id
        free = self.free_m(lane_id, k)
        if MIN_CHANGE_WINDOW_M <= free < ENTRY_CHANGE_MAX_M:
            me = self.graph.lane(lane_id).getIndex()
            best = free
            for ln in self.graph.passenger_lanes(self.route[k]):
                f = min(self.free_m(ln.getID(), k), FREE_CAP_M)
                if abs(ln.getIndex() - me) == 1 and f > best:
                    out, best = ln.getID(), f
        self._entries[key] = out
        return out

    def path_lane(self, lane_id: str, k: int, s_lane_m: float, need_m: float, previous: str | None = None) -> str:
        """The lane of route edge k the ego's path follows, for an ego at s_lane_m on `lane_id`
        whose path reaches need_m ahead (class docstring). `previous`: the path lane of the
        previous cycle on this edge; while it leads on farther than the ego's lane it is kept,
        so that the path does not switch back under a lane change that is under way."""
        want = min(need_m, FREE_CAP_M)
        rem = self.free_m(lane_id, k) - s_lane_m
        if rem >= want:
            return lane_id
        if previous is not None and previous != lane_id and self.free_m(previous, k) - s_lane_m > rem:
            return previous
        if rem < MIN_CHANGE_WINDOW_M:
            # it ends too soon for a lane change: the path stays on it and jumps to the
            # connection that leads on (`LaneGraph.chain`), as the ego must
            return lane_id
        g = self.graph
        me = g.lane(lane_id).getIndex()
        best = max(
            g.passenger_lanes(self.route[k]),
            key=lambda ln: (min(self.free_m(ln.getID(), k) - s_lane_m, want), -abs(ln.getIndex() - me)),
        )
        return best.getID()
