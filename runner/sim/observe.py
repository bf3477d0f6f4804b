"""SUMO state -> `planner.types.Observation`, once per planning cycle.

Geometry comes from the sumolib network (internal lanes included) and is cached per lane and
per (lane, next route edge) step, so an observation is a few array concatenations and
projections. SUMO state comes from `runner.sim.sumo.SumoSim` (this module does not import libsumo).

What the observation contains (planner/types.py holds the conventions):
- reference path: centre line of the ego's lane and its continuation along the ego's route,
  through the junction-internal lanes of each connection (internal lanes can chain), starting
  `path_behind_m` behind the ego's front bumper and reaching `max(v, v_desired) *
  path_horizon_s + path_margin_m` ahead, or to the route end (then `goal_s_m` is set). On each
  next edge the path takes the connection from the current path lane to the next route edge with the smallest
  lateral jump; if the path lane has no such connection (the ego must change lanes first), the
  path jumps to the nearest lane of the same edge that has one (the band with offset 0 then
  ends there with `continues_route=False`).
- lane bands: one per (lane offset, stretch of s); offsets count passenger lanes from the path
  lane (+ left), d_center from the lane widths. A band is extended across a junction when its
  lane connects to the lane with the same offset on the next edge.
- agents: vehicles within `agent_radius_m` of the ego's front bumper, each with the centre line
  of its own route ahead (max(agent_path_min_m, v * path_horizon_s + agent_path_margin_m)).
  The path starts at the agent's front bumper: where its lane's centre line leaves the lane
  before the agent (the last JUMP_LEAVE_M of a lane that ends, the path joining the next lane
  diagonally), it is the agent's position, then the path from JUMP_LEAVE_M / 2 ahead of it
  (`_from_position`). Cut at the agent's lane position instead, that path began up to a lane
  width to the side of the agent: a car waiting at the end of an on-ramp's acceleration lane
  was predicted standing in the ego's lane beside it (a10kw_onramp_7/8 x1.5: both waited for
  80 s, 4 m before the ego's goal).
- right of way, the rule implemented (`ego_must_yield`): for every junction J with conflicts on
  the ego's path ahead (L_e the ego's link at J) that the agent's path also passes (or that
  it is inside), the agent gets ego_must_yield = True when
    (a) the agent is already inside J on a link that is a foe of L_e (request `foes` bit), or
    (b) the ego's link has no priority (dynamic TLS state or static link state not 'G'/'M':
        'g' minor green, 'm' minor road / roundabout entry / yielding turn, 's' stop, '=' all-way
        stop, 'w' zipper, ...) and the agent's path reaches J on a link that prohibits L_e in
        J's request matrix (SUMO's `response` bit: covers minor roads, roundabout entries and
        left turns yielding to oncoming traffic), unless the agent's own light is red,
    and (c) not when the ego's front is already inside J and the agent waits (slower than
        waiting_speed_mps, before J or at an internal stop in J): SUMO's drivers let a foe that is in the junction
        clear it, and an ego waiting for them in turn was a deadlock (runs stalled in the
        middle of intersections and roundabout entries).
- stop lines: every traffic-light link (state char of this step) and stop-sign link ('s') ahead
  on the path, at the end of the incoming lane; junctions: each junction with conflicts on the
  path ahead (and the one the ego is in), s of its internal lanes, ego_has_priority, kind.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from planner.jit import njit
from planner.scene_kernel import _interp as _interp_compiled
from planner.types import (
    Agent,
    EgoState,
    JunctionInfo,
    LaneBand,
    Observation,
    Polyline,
    StopLine,
    Trajectory,
)
from runner.sim.sumo import EGO_ID, SumoSim, VehicleState
from sumo_scenarios.network import load_network

PASSENGER = "passenger"
# Where the path has to jump to a neighbour lane's connection it joins that connection's first
# internal lane this fraction along it, leaving its own lane JUMP_LEAVE_M before the lane end
# (a diagonal instead of a sideways step).
JUMP_JOIN_FRACTION = 0.7
JUMP_LEAVE_M = 15.0


def jump_leave_m(lane_length_m: float) -> float:
    """How far before its end the path leaves a lane it has to jump from (JUMP_LEAVE_M, at most
    half the lane); a side lane off the route ends there too (`Observer._bands`)."""
    return min(JUMP_LEAVE_M, 0.5 * lane_length_m)
_PRIORITY_STATES = ("G", "M", "O")
# An agent whose path (cut at its lane position) starts farther than this from its front bumper
# gets a path from its own position (`_from_position`) [m]
OFF_PATH_M = 1.0
# The reference path keeps no segment shorter than this (`drop_short_segments`) [m]. Where lane
# shapes meet, SUMO leaves segments of a few cm with a joint's turn; the Frenet frame spreads a
# vertex's turn over its adjacent segments, so on a 0.1 m segment a 3 degree joint was a metric
# curvature of ~0.3 1/m: at d = 1 m the speed of the mapped positions jumped by 30 % there, and
# the trajectory's acceleration with it (drt_onramp_5 x1.5 s2: +-10 m/s^3 during a lane change)
MIN_SEGMENT_M = 0.5


def _from_position(path: Polyline, x0: float, y0: float, heading: float, ahead_m: float) -> Polyline:
    """`path` from (x0, y0): that point, then the path's vertices from the first one at least
    ahead_m ahead of it along `heading` (its last vertex if none is)."""
    px, py = np.asarray(path.x, dtype=float), np.asarray(path.y, dtype=float)
    ahead = (px - x0) * math.cos(heading) + (py - y0) * math.sin(heading)
    far = np.flatnonzero(ahead >= ahead_m)
    i = int(far[0]) if far.size else len(px) - 1
    return Polyline(np.concatenate(([x0], px[i:])), np.concatenate(([y0], py[i:])))


class OffRouteError(Exception):
    """The ego is on a lane that is not part of its route (it cannot be observed along it)."""


@dataclass(frozen=True)
class ObserverParams:
    path_behind_m: float = 20.0
    path_horizon_s: float = 10.0
    path_margin_m: float = 50.0
    agent_radius_m: float = 150.0
    agent_path_min_m: float = 30.0
    agent_path_margin_m: float = 30.0
    band_merge_tol_m: float = 0.5  # |d_center| change that still counts as the same band
    # an agent slower than this before a junction the ego is already in waits for the ego
    # (right-of-way rule (c) in the module docstring) [m/s]
    waiting_speed_mps: float = 1.0
    # when SUMO maps the ego onto a lane off its route (overlapping junction geometry, off-road
    # while changing lanes), the nearest route lane within this distance is used instead
    max_off_route_m: float = 3.0


@dataclass(frozen=True)
class _Step:
    """How a path continues from one lane onto the next route edge."""

    conn: Any  # sumolib Connection
    from_lane: str  # == the path lane unless the path had to jump to a neighbour lane
    internal: tuple[str, ...]
    to_lane: str


@dataclass
class _Chain:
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


def _remap_s(s_old: np.ndarray, s_new: np.ndarray):
    """Path s before -> after dropping vertices: linear between the kept vertices, shifted by
    the change of length beyond the end, unchanged before the start. The returned function maps
    a list of s at once (one np.interp call gives each element the value a call per s gives)."""
    end_old, end_new = float(s_old[-1]), float(s_new[-1])

    def f(ss: list[float]) -> list[float]:
        mid = np.interp(ss, s_old, s_new).tolist() if ss else []
        return [
            s - end_old + end_new if s >= end_old else (s if s <= 0.0 else m)
            for s, m in zip(ss, mid, strict=True)
        ]

    return f


@functools.cache
def _init_fields(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls) if f.init)


def _replace(obj: Any, **changes: Any) -> Any:
    """dataclasses.replace(obj, **changes), with the field names looked up once per class: the
    observation remaps ~15 bands, stop lines and junctions per cycle, and replace's per-call
    introspection cost about as much as the rest of that remap."""
    kwargs = {n: getattr(obj, n) for n in _init_fields(type(obj)) if n not in changes}
    kwargs.update(changes)
    return type(obj)(**kwargs)


def _cum(x: np.ndarray, y: np.ndarray) -> np.ndarray:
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
        self._chains: dict[tuple, _Chain] = {}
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
            g = (x, y, _cum(x, y))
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

    def chain_cached(self, lane_id: str, route: tuple[str, ...], k: int, need_m: float) -> _Chain:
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
        best = None
        end = np.asarray(lane.getShape()[-1])
        for c in lane.getOutgoing():
            to = c.getToLane()
            if to.getEdge().getID() != next_edge or not to.allows(PASSENGER):
                continue
            stays = after_edge is None or self.connects_to_edge(to, after_edge)
            jump = float(np.hypot(*(np.asarray(to.getShape()[0]) - end)))
            rank = (0 if stays else 1, jump)
            if best is None or rank < best[0]:
                best = (rank, c)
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
    ) -> _Chain:
        """Lanes from `lane_id` (on route edge k, or inside the junction after it) along the route.

        Reaches at least `need_m` beyond the start of `lane_id` (or the route end). With
        behind_m > lane_s_m, lanes before `lane_id` are prepended (the previous route edge).
        """
        lanes: list[str] = []
        conns: list[tuple[Any, int]] = []
        if behind_m > lane_s_m:
            lanes, conns = self._backward(lane_id, route, k)
        lanes.append(lane_id)
        length = self.shape(lane_id)[2][-1]
        cur = lane_id
        while cur.startswith(":"):
            nxt = self.internal_successor(cur)
            if nxt is None:
                break
            lanes.append(nxt)
            length += self.shape(nxt)[2][-1]
            cur = nxt
            if not cur.startswith(":"):
                k = k + 1
        ends = False
        skip: dict[int, float] = {}
        trim: dict[int, float] = {}
        # the loop stops at the first length >= need_m, or at the route's end: the same lanes for
        # every need_m in (need_lo, need_hi] (Observer._ego_chain reuses the chain within that)
        need_lo, need_hi = -math.inf, math.inf
        while length < need_m:
            if k + 1 >= len(route):
                ends = True
                need_lo = float(length)
                break
            st = self.step(cur, route[k + 1], route[k + 2] if k + 2 < len(route) else None)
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
            for ln in (*st.internal, st.to_lane):
                lanes.append(ln)
                length += self.shape(ln)[2][-1]
            cur, k = st.to_lane, k + 1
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
        return _Chain(lanes, starts, X, Y, _cum(X, Y), conns, ends, piece_ends, None, need_lo, need_hi)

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


class Observer:
    """Builds the ego's Observation from a running SumoSim, along the ego's planned route."""

    def __init__(
        self,
        net_file: str | Path,
        ego_route: tuple[str, ...],
        desired_speed_mps: float,
        params: ObserverParams = ObserverParams(),
    ) -> None:
        self.graph = lane_graph(str(Path(net_file).resolve()))
        self.route = tuple(ego_route)
        self.desired_speed_mps = float(desired_speed_mps)
        self.params = params
        self._k = 0  # ego's route index (monotonic)
        self._ego_chains: dict[tuple[str, int, bool], _Chain] = {}  # see _ego_chain
        self._candidates: list[tuple[int, str]] | None = None
        g = self.graph
        self._edge_len = [float(g.net.getEdge(e).getLength()) for e in self.route]
        offs = [0.0]
        for i in range(len(self.route) - 1):
            after = self.route[i + 2] if i + 2 < len(self.route) else None
            st = g.step(g.passenger_lanes(self.route[i])[0].getID(), self.route[i + 1], after)
            junction = sum(float(g.lane(ln).getLength()) for ln in st.internal) if st is not None else 0.0
            offs.append(offs[-1] + self._edge_len[i] + float(junction))
        self._offsets = offs
        self.route_length_m = offs[-1] + self._edge_len[-1]

    # ---- route bookkeeping -----------------------------------------------------------------------
    def route_index(self, lane_id: str) -> int:
        """Index in the ego route of the lane's edge (for internal lanes: the edge before, and
        the connection must lead to the next route edge)."""
        to_edge = None
        if lane_id.startswith(":"):
            c = self.graph.connection_of_internal(lane_id)
            if c is None:
                raise OffRouteError(f"ego on internal lane {lane_id} of no known connection")
            edge, to_edge = c.getFrom().getID(), c.getTo().getID()
        else:
            edge = lane_id.rpartition("_")[0]
        order = [*range(self._k, len(self.route)), *range(0, self._k)]
        for k in order:
            if self.route[k] == edge and (
                to_edge is None or (k + 1 < len(self.route) and self.route[k + 1] == to_edge)
            ):
                return k
        raise OffRouteError(f"ego on lane {lane_id}, which is not on its route")

    def _route_lanes(self) -> list[tuple[int, str]]:
        """(route index, lane id) of every passenger lane of the route and of the internal lanes
        of every connection between consecutive route edges (cached)."""
        if self._candidates is None:
            g = self.graph
            out: list[tuple[int, str]] = []
            for k, e in enumerate(self.route):
                for ln in g.passenger_lanes(e):
                    out.append((k, ln.getID()))
                    if k + 1 < len(self.route):
                        for c in ln.getOutgoing():
                            if c.getToLane().getEdge().getID() == self.route[k + 1]:
                                out.extend((k, v) for v in g.via_chain(c))
            self._candidates = out
        return self._candidates

    def locate(self, ev: VehicleState) -> tuple[str, float]:
        """The ego's (lane id, lane position) on its route.

        SUMO's own mapping when that lane is on the route; otherwise the geometrically nearest
        route lane (preferring route indices near the current one), OffRouteError beyond
        `max_off_route_m`.
        """
        if ev.lane_id:
            try:
                self.route_index(ev.lane_id)
                return ev.lane_id, ev.lane_pos_m
            except OffRouteError:
                pass
        g = self.graph
        best: tuple[float, int, str, float] | None = None
        for k, lane_id in self._route_lanes():
            x, y, cum = g.shape(lane_id)
            s, _, dist = project(x, y, cum, ev.x_m, ev.y_m)
            key = (round(dist, 1), abs(k - self._k))
            if best is None or key < best[:2]:
                best = (key[0], key[1], lane_id, s)
        if best is None or best[0] > self.params.max_off_route_m:
            where = ev.lane_id or "no lane (off the road)"
            raise OffRouteError(
                f"ego on {where} at ({ev.x_m:.1f}, {ev.y_m:.1f}), not within "
                f"{self.params.max_off_route_m} m of its route"
            )
        lane_id, s = best[2], best[3]
        cum_len = float(g.shape(lane_id)[2][-1]) or 1.0
        return lane_id, s * float(g.lane(lane_id).getLength()) / cum_len

    def progress_m(self, lane_id: str, lane_pos_m: float) -> float:
        """Distance along the route (SUMO lane-length units) of a lane position."""
        k = self.route_index(lane_id)
        if lane_id.startswith(":"):
            before = 0.0
            c = self.graph.connection_of_internal(lane_id)
            if c is not None:
                chain = self.graph.via_chain(c)
                before = sum(float(self.graph.lane(ln).getLength()) for ln in chain[: chain.index(lane_id)])
            return self._offsets[k] + self._edge_len[k] + before + lane_pos_m
        return self._offsets[k] + lane_pos_m

    # ---- the observation -------------------------------------------------------------------------
    def observe(
        self, sim: SumoSim, *, ego_accel_mps2: float | None = None, previous: Trajectory | None = None
    ) -> Observation:
        p = self.params
        g = self.graph
        ev = sim.vehicle(EGO_ID)
        lane_id, _ = self.locate(ev)
        k = self.route_index(lane_id)
        self._k = k
        s_lane = g.project_on_lane(lane_id, ev.x_m, ev.y_m)
        # as far as the ego could get at the larger of its speed and the desired speed
        ahead = max(ev.v_mps, self.desired_speed_mps) * p.path_horizon_s + p.path_margin_m
        ch = self._ego_chain(lane_id, k, s_lane + ahead, s_lane)
        i_ego = ch.lanes.index(lane_id)
        s_ego = ch.starts[i_ego] + s_lane
        X, Y, C = ch.x, ch.y, ch.cum
        if s_ego < p.path_behind_m:  # not enough lane behind: extend the first segment backwards
            ext = p.path_behind_m - s_ego
            ux, uy = X[1] - X[0], Y[1] - Y[0]
            n = math.hypot(ux, uy) or 1.0
            X = np.concatenate(([X[0] - ext * ux / n], X))
            Y = np.concatenate(([Y[0] - ext * uy / n], Y))
            C = _cum(X, Y)
            shift = ext
        else:
            shift = 0.0
        s_ego += shift
        origin = s_ego - p.path_behind_m  # concatenated s of path s = 0
        path_end = min(float(C[-1]), s_ego + ahead)
        px, py = cut(X, Y, C, origin, path_end)
        length = path_end - origin
        starts = [s + shift - origin for s in ch.starts]
        ends = [s + shift - origin for s in ch.ends]
        goal = None
        if ch.ends_at_route_end and float(C[-1]) <= s_ego + ahead + 1e-6:
            goal = float(C[-1]) - origin
        lanes = self._bands(ch, starts, ends, length)
        stop_lines, junctions, ego_junctions = self._right_of_way(
            sim, ch, starts, ends, s_ego - origin, lane_id, length
        )
        keep = drop_short_segments(px, py, MIN_SEGMENT_M)
        if len(keep) < len(px):  # every path s above was measured along the full path
            s_full = _cum(px, py)
            px, py = px[keep], py[keep]
            f = _remap_s(s_full[keep], _cum(px, py))
            # every s in one call, read back in the same order: band starts and ends, stop lines,
            # junction entries and exits, the goal
            s_in = [s for b in lanes for s in (b.s_start_m, b.s_end_m)] + [sl.s_m for sl in stop_lines]
            s_in += [s for j in junctions for s in (j.s_entry_m, j.s_exit_m)]
            s_in += [] if goal is None else [goal]
            s_out = iter(f(s_in))
            lanes = tuple(_replace(b, s_start_m=next(s_out), s_end_m=next(s_out)) for b in lanes)
            stop_lines = tuple(_replace(sl, s_m=next(s_out)) for sl in stop_lines)
            junctions = tuple(_replace(j, s_entry_m=next(s_out), s_exit_m=next(s_out)) for j in junctions)
            goal = None if goal is None else next(s_out)
        agents = self._agents(sim, ev, ego_junctions)
        a = ev.a_mps2 if ego_accel_mps2 is None else ego_accel_mps2
        ego = EgoState(ev.x_m, ev.y_m, ev.heading_rad, ev.v_mps, a, ev.length_m, ev.width_m)
        return Observation(
            time_s=sim.time_s(),
            ego=ego,
            reference_path=Polyline(px, py),
            lanes=lanes,
            agents=agents,
            desired_speed_mps=self.desired_speed_mps,
            speed_limit_mps=float(g.lane(lane_id).getSpeed()),
            goal_s_m=goal,
            stop_lines=stop_lines,
            junctions=junctions,
            previous=previous,
        )

    def _ego_chain(self, lane_id: str, k: int, need_m: float, lane_s_m: float) -> _Chain:
        """`LaneGraph.chain` of the ego's path (with the lanes behind it when path_behind_m >
        lane_s_m), the previous step's chain while it is the same one: while need_m stays within
        its (need_lo, need_hi] (a chain is rebuilt only when the path reaches another lane)."""
        behind_m = self.params.path_behind_m
        key = (lane_id, k, behind_m > lane_s_m)
        ch = self._ego_chains.get(key)
        if ch is None or not ch.need_lo < need_m <= ch.need_hi:
            ch = self.graph.chain(lane_id, self.route, k, need_m=need_m, behind_m=behind_m, lane_s_m=lane_s_m)
            self._ego_chains[key] = ch
        return ch

    def _bands_plan(self, ch: _Chain) -> list[tuple]:
        """The part of `_bands` that depends on the chain and the route only (cached on the chain):
        per normal lane of the chain (index in ch.lanes, whether it is the last, its shape length,
        the offsets of its edge's passenger lanes, and per such lane (whether it is the path
        lane, offset, d_center, width, continues_route, lane id, lane))."""
        if ch.bands_plan is not None and ch.bands_plan[0] is self.route:
            return ch.bands_plan[1]
        g = self.graph
        plan: list[tuple] = []
        shift = 0
        prev_path_lane: Any = None
        normal = [(i, ln) for i, ln in enumerate(ch.lanes) if not ln.startswith(":")]
        for n, (i, lid) in enumerate(normal):
            lane = g.lane(lid)
            edge_id = lane.getEdge().getID()
            if prev_path_lane is not None:  # a jump: the path did not follow the previous lane
                jumped = [
                    c for c, _ in ch.conns if c.getToLane() is lane and c.getFromLane() is not prev_path_lane
                ]
                if jumped:
                    prev_lanes = g.passenger_lanes(prev_path_lane.getEdge().getID())
                    rank = {ln.getID(): r for r, ln in enumerate(prev_lanes)}
                    shift += rank.get(jumped[0].getFromLane().getID(), 0) - rank.get(
                        prev_path_lane.getID(), 0
                    )
            prev_path_lane = lane
            try:
                k = self.route.index(edge_id)
                next_edge = self.route[k + 1] if k + 1 < len(self.route) else None
            except ValueError:
                next_edge = None
            lanes = g.passenger_lanes(edge_id)
            me = next((r for r, ln in enumerate(lanes) if ln is lane), 0)
            widths = [float(ln.getWidth()) for ln in lanes]
            entries = []
            for r, ln in enumerate(lanes):
                off = r - me + shift
                if r >= me:
                    d = sum(widths[me : r + 1]) - 0.5 * (widths[me] + widths[r])
                else:
                    d = -(sum(widths[r : me + 1]) - 0.5 * (widths[me] + widths[r]))
                cont = True if next_edge is None else g.connects_to_edge(ln, next_edge)
                entries.append((r == me, off, d, widths[r], cont, ln.getID(), ln))
            offs = frozenset(e[1] for e in entries)
            plan.append((i, n == len(normal) - 1, float(g.shape(lid)[2][-1]), tuple(entries), offs))
        ch.bands_plan = (self.route, plan)
        return plan

    def _bands(
        self, ch: _Chain, starts: list[float], ends: list[float], length: float
    ) -> tuple[LaneBand, ...]:
        g = self.graph
        tol = self.params.band_merge_tol_m
        done: list[LaneBand] = []
        open_: dict[int, tuple[LaneBand, Any]] = {}  # offset -> (band so far, its current lane)
        for i, last, lane_len, entries, offs in self._bands_plan(ch):
            a = 0.0 if not (open_ or done) else max(0.0, starts[i])
            b = length if last else min(length, ends[i])  # the path lane (left early on a jump)
            b_side = length if last else min(length, starts[i] + lane_len)
            # a side lane that does not lead on along the route ends where the path would leave
            # it if it were the path lane: the same lane ends at the same s whichever lane the
            # path follows
            b_off_route = length if last else min(length, starts[i] + lane_len - jump_leave_m(lane_len))
            if b <= a:
                continue
            for is_path_lane, off, d, width, cont, lane_id, ln in entries:
                b_lane = b if is_path_lane else (b_side if cont else b_off_route)
                prev = open_.get(off)
                if prev is not None:
                    band, prev_ln = prev
                    if g.lanes_linked(prev_ln, ln) and abs(band.d_center_m - d) <= tol:
                        open_[off] = (
                            LaneBand(
                                off, band.s_start_m, b_lane, band.d_center_m, band.width_m, cont, band.lane_id
                            ),
                            ln,
                        )
                        continue
                    done.append(band)
                open_[off] = (LaneBand(off, a, b_lane, d, width, cont, lane_id), ln)
            for off in [o for o in open_ if o not in offs]:
                done.append(open_.pop(off)[0])
        done.extend(band for band, _ in open_.values())
        return tuple(sorted(done, key=lambda bd: (bd.offset, bd.s_start_m)))

    def _link_state(self, sim: SumoSim, conn: Any) -> str:
        tls = conn.getTLSID()
        if tls:
            idx = conn.getTLLinkIndex()
            state = sim.tls_state(tls)
            if 0 <= idx < len(state):
                return state[idx]
        return conn.getState() or "M"

    def _right_of_way(
        self,
        sim: SumoSim,
        ch: _Chain,
        starts: list[float],
        ends: list[float],
        s_ego: float,
        ego_lane: str,
        path_len: float,
    ) -> tuple[tuple[StopLine, ...], tuple[JunctionInfo, ...], dict[str, tuple]]:
        g = self.graph
        stops: list[StopLine] = []
        juncs: list[JunctionInfo] = []
        ego_junctions: dict[str, tuple] = {}
        for conn, i_from in ch.conns:
            node = conn.getJunction()
            li = g.link_index(conn)
            s_entry = ends[i_from]
            n_int = len(g.via_chain(conn))
            i_to = min(i_from + 1 + n_int, len(starts) - 1)
            s_exit = starts[i_to] if i_to > i_from else s_entry
            if s_entry > path_len:
                break  # beyond the reference path
            if s_exit < s_ego and not (ego_lane.startswith(":") and ego_lane in g.via_chain(conn)):
                continue  # behind the ego
            state = self._link_state(sim, conn)
            if s_entry >= s_ego:
                if conn.getTLSID():
                    stops.append(StopLine(s_entry, state, "traffic_light"))
                elif state == "s":
                    stops.append(StopLine(s_entry, state, "stop_sign"))
            foes = node._foes.get(li, "") if li >= 0 else ""
            if "1" not in foes:
                continue
            prio = state in _PRIORITY_STATES
            if node.getID() in g.roundabout_nodes:
                kind = "roundabout"
            elif conn.getTLSID():
                kind = "traffic_light"
            else:
                kind = node.getType()
            juncs.append(JunctionInfo(s_entry, s_exit, prio, kind))
            inside = s_entry < s_ego or (ego_lane.startswith(":") and ego_lane in g.via_chain(conn))
            ego_junctions.setdefault(node.getID(), (node, conn, li, prio, inside))
        return tuple(stops), tuple(juncs), ego_junctions

    def _agents(self, sim: SumoSim, ev: VehicleState, ego_junctions: dict[str, tuple]) -> tuple[Agent, ...]:
        p = self.params
        g = self.graph
        ids, xy = sim.positions()
        if not ids:
            return ()
        d2 = (xy[:, 0] - ev.x_m) ** 2 + (xy[:, 1] - ev.y_m) ** 2
        out: list[Agent] = []
        for j in np.flatnonzero(d2 <= p.agent_radius_m**2).tolist():
            vid = ids[j]
            if vid == EGO_ID:
                continue
            av = sim.vehicle(vid)
            if not av.lane_id:
                continue
            route = sim.route(vid)
            k = av.route_index
            if not av.lane_id.startswith(":") and not (0 <= k < len(route) and route[k] == av.road_id):
                k = route.index(av.road_id) if av.road_id in route else 0
            need = max(p.agent_path_min_m, av.v_mps * p.path_horizon_s + p.agent_path_margin_m)
            s_lane = g.project_on_lane(av.lane_id, av.x_m, av.y_m)
            ch = g.chain_cached(av.lane_id, route, k, need_m=s_lane + need)
            s0 = s_lane
            s1 = min(float(ch.cum[-1]), s0 + need)
            if s1 - s0 < 0.5:  # at the end of its route: a short stub along its heading
                hx, hy = math.cos(av.heading_rad), math.sin(av.heading_rad)
                path = Polyline(
                    np.array([av.x_m, av.x_m + need * hx]), np.array([av.y_m, av.y_m + need * hy])
                )
            else:
                ax, ay = cut(ch.x, ch.y, ch.cum, s0, s1)
                short = p.agent_path_min_m - (s1 - s0)
                if short > 0.0:  # its route ends sooner: continue straight along the last segment
                    ux, uy = ax[-1] - ax[-2], ay[-1] - ay[-2]
                    n = math.hypot(ux, uy) or 1.0
                    ax = np.append(ax, ax[-1] + short * ux / n)
                    ay = np.append(ay, ay[-1] + short * uy / n)
                path = Polyline(ax, ay)
            if math.hypot(float(path.x[0]) - av.x_m, float(path.y[0]) - av.y_m) > OFF_PATH_M:
                path = _from_position(path, av.x_m, av.y_m, av.heading_rad, 0.5 * JUMP_LEAVE_M)
            must_yield = self._must_yield(sim, av, ch, ego_junctions)
            out.append(
                Agent(
                    vid,
                    av.x_m,
                    av.y_m,
                    av.heading_rad,
                    av.v_mps,
                    av.a_mps2,
                    av.length_m,
                    av.width_m,
                    path,
                    must_yield,
                    av.lane_id,
                )
            )
        return tuple(out)

    def _must_yield(
        self, sim: SumoSim, av: VehicleState, ch: _Chain, ego_junctions: dict[str, tuple]
    ) -> bool:
        """The module docstring's rule, at every conflict junction the ego and the agent share."""
        if not ego_junctions:
            return False
        if ch.junction_ids is None:  # the chain is cached: its junctions once
            ch.junction_ids = tuple(c.getJunction().getID() for c, _ in ch.conns)
        if av.lane_id.startswith(":"):  # inside a junction: its own link first
            c = self.graph.connection_of_internal(av.lane_id)
            if c is not None:
                j = c.getJunction().getID()
                if j in ego_junctions and self._yield_at(sim, c, True, ego_junctions[j], av.v_mps):
                    return True
        for (c, _), j in zip(ch.conns, ch.junction_ids, strict=True):
            if j in ego_junctions and self._yield_at(sim, c, False, ego_junctions[j], av.v_mps):
                return True
        return False

    def _yield_at(
        self, sim: SumoSim, a_conn: Any, inside: bool, ego_junction: tuple, agent_v_mps: float = math.inf
    ) -> bool:
        node, e_conn, e_idx, ego_prio, ego_inside = ego_junction
        if ego_inside and agent_v_mps < self.params.waiting_speed_mps:
            # (c) the ego is already inside J and the agent waits (before J, or at an internal
            # stop inside J): SUMO's drivers let a foe in the junction clear it, so without this
            # both waited for each other forever. Its box, where it stands on the ego's lanes,
            # stays an obstacle (planner.prediction keeps the samples of agents in at t = 0).
            return False
        if a_conn is e_conn:
            return False
        a_idx = self.graph.link_index(a_conn)
        if a_idx < 0 or e_idx < 0:
            return False
        if inside:
            foes = node._foes.get(e_idx, "")
            if len(foes) > a_idx and foes[-(a_idx + 1)] == "1":
                return True
        if ego_prio:
            return False
        if a_conn.getTLSID() and self._link_state(sim, a_conn) in ("r", "u"):
            return False
        resp = node._prohibits.get(e_idx, "")
        return len(resp) > a_idx and resp[-(a_idx + 1)] == "1"
