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
  Also (d): where the ego's path jumps from its lane into a connection of the neighbour lane
  (`LaneGraph.chain`), the agent gets ego_must_yield = True when its path arrives on that
  neighbour lane and takes any of that lane's connections at J (the ego changes into or
  across its lane; SUMO's request matrix has no conflict there, its lanes being separate).
  Also (e): not when the agent waits (slower than waiting_speed_mps) and its path ahead takes,
  at a junction without traffic lights that the ego's path passes too, a link that yields to the
  ego's there (its `response` bit for the ego's link): SUMO's driver waits for the ego, and does
  not stop on a link too short to stand on between two junctions. Where the ego turns left from
  a main road onto a 2.9 m link and left again across the side road's oncoming lane, it yields
  to that lane's cars at the second junction, and they, turning onto the main road, to the ego
  at the first: each waited for the other for 72 s (kotka_leftturn_2 s2).
- stop lines: every traffic-light link (state char of this step) and stop-sign link ('s') ahead
  on the path, at the end of the incoming lane; junctions: each junction with conflicts on the
  path ahead (and the one the ego is in), s of its internal lanes, ego_has_priority, kind.
- the ego's heading is SUMO's angle, except in the first observation of a planner-driven run
  (`insertion_heading`): SUMO computes a vehicle's angle from its back position, and a vehicle
  inserted at the very start of a lane has its back before the lane, so SUMO's angle there was
  up to 1.6 rad off the lane (a10kw 5067107#1_0 at position 0: 0.088 rad, the lane -1.139 rad;
  bs3d -5088373#4_0: -1.705 rad, the lane -0.082 rad). Where SUMO's angle differs from the lane's
  direction at the front bumper by more than HEADING_OFF_LANE_RAD, the first observation takes
  the lane's direction (the runner passes it as `ego_heading_rad`); from the first move on the
  angle is the one the runner commanded.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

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
from runner.sim.lanegraph import (
    JUMP_LEAVE_M,
    LANE_END_MARGIN_M,
    MIN_CHANGE_WINDOW_M,
    Chain,
    RouteLanes,
    cum_length,
    cut,
    drop_short_segments,
    lane_graph,
    project,
)
from runner.sim.smoothing import smooth_path
from runner.sim.sumo import EGO_ID, SumoSim, VehicleState

_PRIORITY_STATES = ("G", "M", "O")
# an agent stops at an amber light it can stop for at this deceleration (Agent.stop_m) [m/s^2]
AMBER_STOP_DECEL_MPS2 = 4.5
# An agent whose path (cut at its lane position) starts farther than this from its front bumper
# gets a path from its own position (`_from_position`) [m]
OFF_PATH_M = 1.0
# The reference path keeps no segment shorter than this (`drop_short_segments`) [m]. Where lane
# shapes meet, SUMO leaves segments of a few cm with a joint's turn; the Frenet frame spreads a
# vertex's turn over its adjacent segments, so on a 0.1 m segment a 3 degree joint was a metric
# curvature of ~0.3 1/m: at d = 1 m the speed of the mapped positions jumped by 30 % there, and
# the trajectory's acceleration with it (drt_onramp_5 x1.5 s2: +-10 m/s^3 during a lane change)
MIN_SEGMENT_M = 0.5
# SUMO's angle of the just-inserted ego is replaced by its lane's direction where the two differ by
# more than this (`Observer.insertion_heading`) [rad]. SUMO's angle is the chord from the back to
# the front, a few hundredths of a radian from the lane's tangent on curved lanes (0.17 rad at a
# radius of 15 m); the bogus angles at lane starts were 1.2-1.6 rad off.
HEADING_OFF_LANE_RAD = 0.3


def _from_position(path: Polyline, x0: float, y0: float, heading: float, ahead_m: float) -> Polyline:
    """`path` from (x0, y0): that point, then the path's vertices from the first one at least
    ahead_m ahead of it along `heading` (its last vertex if none is)."""
    px, py = np.asarray(path.x, dtype=float), np.asarray(path.y, dtype=float)
    ahead = (px - x0) * math.cos(heading) + (py - y0) * math.sin(heading)
    far = np.flatnonzero(ahead >= ahead_m)
    i = int(far[0]) if far.size else len(px) - 1
    return Polyline(np.concatenate(([x0], px[i:])), np.concatenate(([y0], py[i:])))


def _jumps(ch: Chain, conn: Any, i_from: int) -> bool:
    """The chain reaches conn (one of ch.conns, leaving ch.lanes[i_from]) by jumping to it from
    the neighbour of conn's own lane (LaneGraph.chain)."""
    return conn.getFromLane().getID() != ch.lanes[i_from]


class _EgoLink(NamedTuple):
    """The ego's link at a junction on its path ahead (Observer._right_of_way), what _yield_at
    judges an agent against."""

    node: Any  # sumolib Node
    conn: Any  # sumolib Connection the ego's path takes
    link_index: int  # its index in the junction's request matrix (-1: none)
    priority: bool  # the link has priority (_PRIORITY_STATES)
    inside: bool  # the ego's front is already in the junction
    jump: bool  # the path jumps into conn from the neighbour of conn's lane (LaneGraph.chain)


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




def _request_bit(table: dict[int, str], row: int, col: int) -> bool:
    """Bit `col` of request row `row` of a junction (sumolib Node._prohibits: the `response`
    rows, Node._foes: the `foes` rows; SUMO writes bit 0 last); False for a link index < 0."""
    bits = table.get(row, "") if row >= 0 and col >= 0 else ""
    return len(bits) > col and bits[-(col + 1)] == "1"


def _internal_intervals(
    ch: Chain, starts: list[float], ends: list[float], length: float
) -> tuple[tuple[float, float], ...]:
    """The path's s intervals on junction-internal lanes (consecutive ones merged), within
    [0, length]."""
    out: list[tuple[float, float]] = []
    for i, lane in enumerate(ch.lanes):
        if not lane.startswith(":"):
            continue
        a, b = max(0.0, starts[i]), min(length, ends[i])
        if b <= a:
            continue
        if out and a <= out[-1][1] + 1e-6:
            out[-1] = (out[-1][0], b)
        else:
            out.append((a, b))
    return tuple(out)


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


def _remap_all(f, lanes, stop_lines, junctions, inside, goal):
    """Every path s of an observation through the remap `f` (`_remap_s`), in one call: band
    starts and ends, stop lines, junction entries and exits, the no-lane-change intervals, the
    goal."""
    s_in = [s for b in lanes for s in (b.s_start_m, b.s_end_m)] + [sl.s_m for sl in stop_lines]
    s_in += [s for j in junctions for s in (j.s_entry_m, j.s_exit_m)]
    s_in += [s for iv in inside for s in iv]
    s_in += [] if goal is None else [goal]
    s_out = iter(f(s_in))
    lanes = tuple(_replace(b, s_start_m=next(s_out), s_end_m=next(s_out)) for b in lanes)
    stop_lines = tuple(_replace(sl, s_m=next(s_out)) for sl in stop_lines)
    junctions = tuple(_replace(j, s_entry_m=next(s_out), s_exit_m=next(s_out)) for j in junctions)
    inside = tuple((next(s_out), next(s_out)) for _ in inside)
    goal = None if goal is None else next(s_out)
    return lanes, stop_lines, junctions, inside, goal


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
        self._ego_chains: dict[tuple[str, int, bool], Chain] = {}  # see _ego_chain
        self.lanes = RouteLanes(self.graph, self.route)
        self._path_lane: tuple[int, str] | None = None  # (route index, lane) of the last path start
        self._last_chain: tuple[int, str, Chain] | None = None  # (k, path lane, chain) of the last path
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

    def lane_heading(self, ev: VehicleState) -> float:
        """The direction [rad, ENU] of the ego's route lane (`locate`) at its front bumper."""
        lane_id, _ = self.locate(ev)
        x, y, cum = self.graph.shape(lane_id)
        s = self.graph.project_on_lane(lane_id, ev.x_m, ev.y_m)
        i = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(x) - 2))
        while i < len(x) - 2 and cum[i + 1] - cum[i] < 1e-6:  # a zero-length segment has no direction
            i += 1
        return math.atan2(float(y[i + 1] - y[i]), float(x[i + 1] - x[i]))

    def insertion_heading(self, ev: VehicleState) -> float:
        """The ego's heading right after SUMO inserted it (module docstring): the lane's direction
        at the front bumper where SUMO's angle is more than HEADING_OFF_LANE_RAD off it, else
        SUMO's angle."""
        lane = self.lane_heading(ev)
        off = (ev.heading_rad - lane + math.pi) % (2.0 * math.pi) - math.pi
        return lane if abs(off) > HEADING_OFF_LANE_RAD else ev.heading_rad

    # ---- the observation -------------------------------------------------------------------------
    def observe(
        self,
        sim: SumoSim,
        *,
        ego_speed_mps: float | None = None,
        ego_accel_mps2: float | None = None,
        ego_heading_rad: float | None = None,
        previous: Trajectory | None = None,
    ) -> Observation:
        """The Observation of this step. ego_speed_mps / ego_accel_mps2 / ego_heading_rad: the
        ego's commanded speed and acceleration when the runner drives it (instead of SUMO's
        reading), and its heading in the first cycle (`insertion_heading`)."""
        p = self.params
        g = self.graph
        ev = sim.vehicle(EGO_ID)
        lane_id, _ = self.locate(ev)
        k = self.route_index(lane_id)
        self._k = k
        s_lane = g.project_on_lane(lane_id, ev.x_m, ev.y_m)
        # as far as the ego could get at the larger of its speed and the desired speed
        v = ev.v_mps if ego_speed_mps is None else max(0.0, ego_speed_mps)
        ahead = max(v, self.desired_speed_mps) * p.path_horizon_s + p.path_margin_m
        path_lane = lane_id
        kept = self._kept_chain(lane_id, k, s_lane)
        if kept is not None:
            path_lane, s_lane = kept
        elif not lane_id.startswith(":"):  # no lane changes inside junctions
            prev = self._path_lane[1] if self._path_lane is not None and self._path_lane[0] == k else None
            path_lane = self.lanes.path_lane(lane_id, k, s_lane, ahead, prev)
            self._path_lane = (k, path_lane)
            if path_lane != lane_id:
                s_lane = g.project_on_lane(path_lane, ev.x_m, ev.y_m)
        ch = self._ego_chain(path_lane, k, s_lane + ahead, s_lane)
        self._last_chain = (k, path_lane, ch)
        i_ego = ch.lanes.index(path_lane)
        s_ego = ch.starts[i_ego] + s_lane
        # not enough lane behind: the first segment's line extended backwards (_smoothed_path)
        shift = max(0.0, p.path_behind_m - s_ego)
        s_ego += shift
        chain_end = float(ch.cum[-1]) + shift
        origin = s_ego - p.path_behind_m  # concatenated s of path s = 0
        path_end = min(chain_end, s_ego + ahead)
        length = path_end - origin
        starts = [s + shift - origin for s in ch.starts]
        ends = [s + shift - origin for s in ch.ends]
        goal = None
        if ch.ends_at_route_end and chain_end <= s_ego + ahead + 1e-6:
            goal = chain_end - origin
        lanes = self._bands(ch, starts, ends, length)
        stop_lines, junctions, ego_junctions = self._right_of_way(
            sim, ch, starts, ends, s_ego - origin, lane_id, length
        )
        inside = _internal_intervals(ch, starts, ends, length)
        # the path the ego drives: the smoothed chain (runner.sim.smoothing) over the same span;
        # every s above was measured along the polygon
        px, py, f = self._smoothed_path(ch, origin - shift, path_end - shift)
        fields = _remap_all(f, lanes, stop_lines, junctions, inside, goal)
        keep = drop_short_segments(px, py, MIN_SEGMENT_M)
        if len(keep) < len(px):  # the cut's end points next to a vertex
            s_full = cum_length(px, py)
            px, py = px[keep], py[keep]
            fields = _remap_all(_remap_s(s_full[keep], cum_length(px, py)), *fields)
        lanes, stop_lines, junctions, inside, goal = fields
        agents = self._agents(sim, ev, ego_junctions)
        a = ev.a_mps2 if ego_accel_mps2 is None else ego_accel_mps2
        h = ev.heading_rad if ego_heading_rad is None else float(ego_heading_rad)
        ego = EgoState(ev.x_m, ev.y_m, h, v, a, ev.length_m, ev.width_m)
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
            no_lane_change=inside,
        )

    @staticmethod
    def _smoothed_path(ch: Chain, s0: float, s1: float):
        """(x, y, remap) of the smoothed chain between the chain's s0 and s1 (measured along its
        polygon; s0 < 0: the first segment's line extended backwards), and the map of a path s
        along the polygon (0 at s0) to the s along the returned path.

        The chain is smoothed once, whole (`Chain.smoothed`): a path cut from it at a moving
        start is the same curve in every cycle (smoothing each cycle's cut moved its corners with
        the cut: Chaikin's cut at the first vertex depends on the first segment's length)."""
        if ch.smoothed is None:
            sx, sy, lab = smooth_path(ch.x, ch.y)
            ch.smoothed = (sx, sy, cum_length(sx, sy), lab)
        sx, sy, sc, lab = ch.smoothed
        end_poly, end_smooth = float(lab[-1]), float(sc[-1])

        def along(u: np.ndarray) -> np.ndarray:  # polygon s of the chain -> smoothed s
            inner = np.interp(u, lab, sc)
            return np.where(u < 0.0, u, np.where(u > end_poly, u - end_poly + end_smooth, inner))

        a, b = (float(v) for v in along(np.array([s0, s1])))
        px, py = cut(sx, sy, sc, a, b)
        if a < -1e-6:  # before the chain: its first segment's line
            ux, uy = sx[1] - sx[0], sy[1] - sy[0]
            n = math.hypot(ux, uy) or 1.0
            px = np.concatenate(([sx[0] + a * ux / n], px))
            py = np.concatenate(([sy[0] + a * uy / n], py))

        def f(ss: list[float]) -> list[float]:
            return (along(np.asarray(ss, dtype=float) + s0) - a).tolist() if ss else []

        return px, py, f

    def _kept_chain(self, lane_id: str, k: int, s_lane_m: float) -> tuple[str, float] | None:
        """(path lane, s along it) that keeps the last cycle's chain while the ego is inside a
        junction on one of that chain's internal lanes: the path stays the one the ego entered
        the junction by. A chain that jumps diagonally into a neighbour lane's connection
        (`LaneGraph.chain`) passes over that connection's internal lane, and SUMO maps the ego
        onto whichever lane it is nearer; a chain rebuilt from that lane would start on its
        centre line, up to a lane width and a quarter of a radian off the ego, and Pure Pursuit
        would swing the ego across it. s is measured from the path lane's start along the chain
        (past that lane's end inside the junction)."""
        last = self._last_chain
        if last is None or not lane_id.startswith(":"):
            return None
        k0, path_lane, ch = last
        if k0 != k or lane_id == path_lane or lane_id not in ch.lanes:
            return None
        return path_lane, ch.starts[ch.lanes.index(lane_id)] - ch.starts[ch.lanes.index(path_lane)] + s_lane_m

    def _ego_chain(self, lane_id: str, k: int, need_m: float, lane_s_m: float) -> Chain:
        """`LaneGraph.chain` of the ego's path (with the lanes behind it when path_behind_m >
        lane_s_m), the previous step's chain while it is the same one: while need_m stays within
        its (need_lo, need_hi] (a chain is rebuilt only when the path reaches another lane)."""
        behind_m = self.params.path_behind_m
        key = (lane_id, k, behind_m > lane_s_m)
        ch = self._ego_chains.get(key)
        if ch is None or not ch.need_lo < need_m <= ch.need_hi:
            ch = self.graph.chain(
                lane_id,
                self.route,
                k,
                need_m=need_m,
                behind_m=behind_m,
                lane_s_m=lane_s_m,
                step=self.lanes.step,
                enter=self.lanes.entry_lane,
            )
            self._ego_chains[key] = ch
        return ch

    def _bands_plan(self, ch: Chain) -> list[tuple]:
        """The part of `_bands` that depends on the chain and the route only (cached on the chain):
        per normal lane of the chain (index in ch.lanes, whether it is the last, its shape length,
        per passenger lane of its edge (whether it is the path lane, offset, d_center, width,
        continues_route, lane id, lane), the offsets of those lanes, whether the path reaches the
        lane by a jump from a neighbour lane, and whether it leaves the lane by one).

        Offsets count from the path lane of each edge, also after a jump: the path is drivable
        by construction (it joins the connection the ego has to take), so band 0 follows it
        across the jump (`_bands`)."""
        if ch.bands_plan is not None and ch.bands_plan[0] is self.route:
            return ch.bands_plan[1]
        g = self.graph
        plan: list[list] = []
        prev_path_lane: Any = None
        normal = [(i, ln) for i, ln in enumerate(ch.lanes) if not ln.startswith(":")]
        for n, (i, lid) in enumerate(normal):
            lane = g.lane(lid)
            edge_id = lane.getEdge().getID()
            # reached by a jump: from a neighbour lane's connection, or into a neighbour of the
            # connection's own lane (RouteLanes.entry_lane)
            jump_in = prev_path_lane is not None and not g.lanes_linked(prev_path_lane, lane)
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
                if r >= me:
                    d = sum(widths[me : r + 1]) - 0.5 * (widths[me] + widths[r])
                else:
                    d = -(sum(widths[r : me + 1]) - 0.5 * (widths[me] + widths[r]))
                cont = True if next_edge is None else g.connects_to_edge(ln, next_edge)
                entries.append((r == me, r - me, d, widths[r], cont, ln.getID(), ln))
            offs = frozenset(e[1] for e in entries)
            plan.append([i, n == len(normal) - 1, float(g.shape(lid)[2][-1]), tuple(entries), offs, jump_in, False])
        for n in range(len(plan) - 1):
            plan[n][6] = plan[n + 1][5]
        out = [tuple(row) for row in plan]
        ch.bands_plan = (self.route, out)
        return out

    def _bands(
        self, ch: Chain, starts: list[float], ends: list[float], length: float
    ) -> tuple[LaneBand, ...]:
        g = self.graph
        tol = self.params.band_merge_tol_m
        done: list[LaneBand] = []
        open_: dict[int, tuple[LaneBand, Any]] = {}  # offset -> (band so far, its current lane)
        for i, last, lane_len, entries, offs, jump_in, jump_out in self._bands_plan(ch):
            a = 0.0 if not (open_ or done) else max(0.0, starts[i])
            b = length if last else min(length, ends[i])  # the path lane (left early on a jump)
            b_side = length if last else min(length, starts[i] + lane_len)
            # a side lane that does not lead on along the route ends where it must be left
            # (RouteLanes.free_m), whichever lane the path follows
            b_off_route = length if last else min(length, starts[i] + lane_len - LANE_END_MARGIN_M)
            if jump_out:  # beyond the jump's start the lanes are not parallel to the path
                b_side = b_off_route = b
            if b <= a:
                continue
            for is_path_lane, off, d, width, cont, lane_id, ln in entries:
                b_lane = b if is_path_lane else (b_side if cont else b_off_route)
                # a side lane that must be left before it is long enough for a lane change is
                # not entered across a junction: the change has to be done before the junction
                too_short = not is_path_lane and not cont and b_lane - max(a, starts[i]) < MIN_CHANGE_WINDOW_M
                prev = open_.get(off)
                if prev is not None:
                    band, prev_ln = prev
                    bridged = is_path_lane and jump_in and off == 0 and band.d_center_m == d
                    linked = g.lanes_linked(prev_ln, ln) and abs(band.d_center_m - d) <= tol and not too_short
                    if bridged or linked:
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
        ch: Chain,
        starts: list[float],
        ends: list[float],
        s_ego: float,
        ego_lane: str,
        path_len: float,
    ) -> tuple[tuple[StopLine, ...], tuple[JunctionInfo, ...], dict[str, _EgoLink]]:
        g = self.graph
        stops: list[StopLine] = []
        juncs: list[JunctionInfo] = []
        ego_junctions: dict[str, _EgoLink] = {}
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
            # the path jumps here from its lane to a neighbour lane's connection (LaneGraph.chain):
            # the ego changes into that lane, and yields to whoever comes along it (_yield_at)
            jump = _jumps(ch, conn, i_from)
            if s_entry >= s_ego:
                if conn.getTLSID():
                    stops.append(StopLine(s_entry, state, "traffic_light"))
                elif state == "s":
                    stops.append(StopLine(s_entry, state, "stop_sign"))
            foes = node._foes.get(li, "") if li >= 0 else ""
            inside = s_entry < s_ego or (ego_lane.startswith(":") and ego_lane in g.via_chain(conn))
            prio = state in _PRIORITY_STATES
            if "1" in foes:
                if node.getID() in g.roundabout_nodes:
                    kind = "roundabout"
                elif conn.getTLSID():
                    kind = "traffic_light"
                else:
                    kind = node.getType()
                juncs.append(JunctionInfo(s_entry, s_exit, prio, kind))
            elif not jump:
                continue  # no conflict here
            ego_junctions.setdefault(node.getID(), _EgoLink(node, conn, li, prio, inside, jump))
        return tuple(stops), tuple(juncs), ego_junctions

    def _agents(self, sim: SumoSim, ev: VehicleState, ego_junctions: dict[str, _EgoLink]) -> tuple[Agent, ...]:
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
            stop_m = self._agent_stop_m(sim, av, ch, s0, s1)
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
                    stop_m,
                )
            )
        return tuple(out)

    def _agent_stop_m(self, sim: SumoSim, av: VehicleState, ch: Chain, s0: float, s1: float) -> float:
        """Distance from the agent's front bumper (at s0 of its chain) to the first traffic light
        on its path up to s1 that is red for it, or amber where it can still stop at
        AMBER_STOP_DECEL_MPS2: SUMO's drivers stop there (Agent.stop_m); inf if there is none."""
        for conn, i_from in ch.conns:
            s_line = ch.ends[i_from]
            if s_line > s1:
                break
            if s_line < s0 or not conn.getTLSID():
                continue
            state = self._link_state(sim, conn)
            dist = s_line - s0
            if state in "ru" or (state in "yY" and av.v_mps**2 <= 2.0 * AMBER_STOP_DECEL_MPS2 * dist):
                return dist
        return math.inf

    def _must_yield(
        self, sim: SumoSim, av: VehicleState, ch: Chain, ego_junctions: dict[str, _EgoLink]
    ) -> bool:
        """The module docstring's rule, at every conflict junction the ego and the agent share."""
        if not ego_junctions:
            return False
        if ch.junction_ids is None:  # the chain is cached: its junctions once
            ch.junction_ids = tuple(c.getJunction().getID() for c, _ in ch.conns)
        if av.v_mps < self.params.waiting_speed_mps and self._yields_to_ego(ch, ego_junctions):
            return False  # (e): it waits, and on its path ahead it yields to the ego
        if av.lane_id.startswith(":"):  # inside a junction: its own link first
            c = self.graph.connection_of_internal(av.lane_id)
            if c is not None:
                j = c.getJunction().getID()
                if j in ego_junctions and self._yield_at(sim, c, True, ego_junctions[j], av.v_mps):
                    return True
        for (c, i_from), j in zip(ch.conns, ch.junction_ids, strict=True):
            if j in ego_junctions and self._yield_at(
                sim, c, False, ego_junctions[j], av.v_mps, not _jumps(ch, c, i_from)
            ):
                return True
        return False

    def _yields_to_ego(self, ch: Chain, ego_junctions: dict[str, _EgoLink]) -> bool:
        """At a junction without traffic lights that the agent's path ahead (ch) and the ego's
        share, the agent's link yields to the ego's (its `response` bit for the ego's link):
        rule (e) of the module docstring."""
        for (c, _), j in zip(ch.conns, ch.junction_ids, strict=True):
            e = ego_junctions.get(j)
            if e is None or c is e.conn or c.getTLSID():
                continue
            if _request_bit(e.node._prohibits, self.graph.link_index(c), e.link_index):
                return True
        return False

    def _yield_at(
        self,
        sim: SumoSim,
        a_conn: Any,
        inside: bool,
        ego_junction: _EgoLink,
        agent_v_mps: float = math.inf,
        a_on_from_lane: bool = True,
    ) -> bool:
        """Whether the ego yields to an agent whose path takes a_conn at the ego's junction
        (inside: the agent is on that connection's internal lanes; a_on_from_lane: it arrives
        on the connection's own lane, not jumping to it from a neighbour)."""
        e = ego_junction
        if e.inside and agent_v_mps < self.params.waiting_speed_mps:
            # (c) the ego is already inside J and the agent waits (before J, or at an internal
            # stop inside J): SUMO's drivers let a foe in the junction clear it, so without this
            # both waited for each other forever. Its box, where it stands on the ego's lanes,
            # stays an obstacle (planner.agent_prediction keeps the samples of agents in at t = 0).
            return False
        if e.jump and a_on_from_lane and a_conn.getFromLane() is e.conn.getFromLane():
            # the ego's path jumps from the next lane into a connection of the lane the agent
            # arrives on: the ego changes into (or across) the agent's lane
            return True
        if a_conn is e.conn:
            return False
        a_idx = self.graph.link_index(a_conn)
        if a_idx < 0 or e.link_index < 0:
            return False
        if inside and _request_bit(e.node._foes, e.link_index, a_idx):
            return True
        if e.priority:
            return False
        if a_conn.getTLSID() and self._link_state(sim, a_conn) in ("r", "u"):
            return False
        return _request_bit(e.node._prohibits, e.link_index, a_idx)
