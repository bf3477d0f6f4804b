"""Find scenario locations in a SUMO network and the background traffic that meets the ego there.

Four finders, one per scenario category, each returning `Location`s:

- `find_on_ramps(net)`: merges where a ramp or minor road joins a multi-lane road (an edge with
  two incoming car edges and no crossing; motorway links from `--ramps.guess` included).
  Two locations per merge: the ego merges from the ramp (main-road platoon timed to arrive with
  it), and the ego drives on the main road (ramp vehicles timed to merge in front of it).
- `find_roundabouts(net)`: every entry of `net.getRoundabouts()`; circulating vehicles enter one
  entry upstream and pass the ego's entry when the ego arrives.
- `find_intersections(net)`: junctions with >= 3 incoming and >= 3 outgoing car edges, classified
  `priority`, `right_before_left`, `traffic_light`; the ego movement is one it must yield in
  (a minor link, a left turn without right of way where there is one); foe streams are the
  connections that `forbid` the ego's connection, timed to reach the junction with the ego.
- `find_multilane_segments(net, min_length_m=300)`: chains of edges with >= 2 car lanes; slow
  leaders on the ego's lane ahead of it (low maxSpeed) and a faster vehicle on the lane next to it.

Every location's ego route has >= `APPROACH_M` of driving before the point of interest and
>= `EXIT_M` after it, all edges connected for passenger cars. `write_routes` turns a location
into a SUMO `.rou.xml` (vTypes + vehicles), deterministic from its seed.

Only sumolib is used (no libsumo). Read networks with `read_net` (internal lanes and signal
programs); with a network read without programs the signal checks are skipped.
"""

from __future__ import annotations

import math
import random
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import sumolib

from sumo_scenarios.network import PASSENGER

APPROACH_M = 220.0  # driving before the point of interest (>= 200 m by contract)
EXIT_M = 120.0  # driving after it
MAX_ROUTE_M = 800.0  # longer routes make slow-planner runs unreasonably long
FOE_APPROACH_M = 300.0
MAX_PHASE_S = 120.0
DEPART_ROOM_M = 40.0  # minimum distance from a depart position to the end of its edge


@dataclass(frozen=True)
class Stream:
    """Background vehicles on one route, timed to reach `conflict_offset_m` (from the start of
    route[0]) when the ego reaches its point of interest.

    role: main_road | ramp | crossing | circulating | slow_leader | adjacent | target_lane | oncoming
    count / headway_s: a platoon centred on the meeting time (slow leaders: spaced ahead).
    """

    role: str
    route: tuple[str, ...]
    conflict_offset_m: float
    lane: int
    speed_mps: float
    count: int = 3
    headway_s: float = 2.5
    shift_s: float = 0.0  # the platoon's centre passes the conflict point this much after the ego


@dataclass(frozen=True)
class Location:
    category: str
    network: str
    description: str
    ego_route: tuple[str, ...]
    ego_depart_pos_m: float
    ego_depart_lane: int
    poi_offset_m: float  # point of interest, metres from the start of ego_route[0]
    route_length_m: float  # length of all route edges (from the start of route[0])
    desired_speed_mps: float
    kind: str  # e.g. motorway_ramp_ego, priority_minor_left, rb_entry, multilane
    node: str = ""
    streams: tuple[Stream, ...] = field(default=())

    @property
    def key(self) -> str:
        return f"{self.network}:{self.category}:{self.kind}:{self.node or self.ego_route[0]}:{self.ego_route[-1]}"

    @property
    def driving_length_m(self) -> float:
        return self.route_length_m - self.ego_depart_pos_m

    @property
    def approach_m(self) -> float:
        return self.poi_offset_m - self.ego_depart_pos_m

    @property
    def exit_m(self) -> float:
        return self.route_length_m - self.poi_offset_m


# ---------------------------------------------------------------- network helpers


def read_net(path: str | Path) -> sumolib.net.Net:
    """sumolib network with internal lanes and traffic-light programs (InputError if unreadable)."""
    from sumo_scenarios.network import load_network

    load_network(path)  # validates the file, raises InputError naming it
    return sumolib.net.readNet(str(path), withInternal=True, withPrograms=True)


def car_lanes(edge: sumolib.net.edge.Edge) -> list[int]:
    return [lane.getIndex() for lane in edge.getLanes() if lane.allows(PASSENGER)]


def _is_car_edge(edge: sumolib.net.edge.Edge) -> bool:
    return edge.getFunction() == "" and edge.allows(PASSENGER)


def _is_reverse(a: sumolib.net.edge.Edge, b: sumolib.net.edge.Edge) -> bool:
    return a.getFromNode() is b.getToNode() and a.getToNode() is b.getFromNode()


def _conn_ok(c) -> bool:  # type: ignore[no-untyped-def]
    """A connection a car may use: the connection and both of its lanes allow passenger cars."""
    return bool(c.allows(PASSENGER) and c.getFromLane().allows(PASSENGER) and c.getToLane().allows(PASSENGER))


def _conns(a: sumolib.net.edge.Edge, b: sumolib.net.edge.Edge) -> list:
    return [c for c in a.getOutgoing().get(b, []) if _conn_ok(c)]


def _succs(edge: sumolib.net.edge.Edge) -> list[sumolib.net.edge.Edge]:
    """Car successors, straight ahead first, then by priority, lanes, id (deterministic)."""
    out = []
    for nxt in edge.getOutgoing():
        if not _is_car_edge(nxt) or _is_reverse(edge, nxt):
            continue
        cs = _conns(edge, nxt)
        if not cs:
            continue
        straight = any(c.getDirection() == "s" for c in cs)
        out.append((not straight, -nxt.getPriority(), -len(car_lanes(nxt)), nxt.getID(), nxt))
    return [t[-1] for t in sorted(out, key=lambda t: t[:4])]


def _preds(edge: sumolib.net.edge.Edge) -> list[sumolib.net.edge.Edge]:
    out = []
    for prv in edge.getIncoming():
        if not _is_car_edge(prv) or _is_reverse(prv, edge):
            continue
        cs = _conns(prv, edge)
        if not cs:
            continue
        straight = any(c.getDirection() == "s" for c in cs)
        out.append((not straight, -prv.getPriority(), -len(car_lanes(prv)), prv.getID(), prv))
    return [t[-1] for t in sorted(out, key=lambda t: t[:4])]


def _junction_len(net: sumolib.net.Net, a: str, b: str) -> float:
    cs = _conns(net.getEdge(a), net.getEdge(b))
    length, via, seen = 0.0, cs[0].getViaLaneID() if cs else "", set()
    while via and via not in seen:
        seen.add(via)
        try:
            lane = net.getLane(via)
        except KeyError:
            break
        length += lane.getLength()
        outs = lane.getOutgoing()
        via = outs[0].getViaLaneID() if outs else ""
    return length


def offsets(net: sumolib.net.Net, route: Sequence[str]) -> list[float]:
    """Distance from the start of route[0] to the start of each route edge (internal lanes included)."""
    out, s = [], 0.0
    for i, eid in enumerate(route):
        out.append(s)
        s += net.getEdge(eid).getLength()
        if i + 1 < len(route):
            s += _junction_len(net, eid, route[i + 1])
    return out


def total_length(net: sumolib.net.Net, route: Sequence[str]) -> float:
    return offsets(net, route)[-1] + net.getEdge(route[-1]).getLength()


SIGNAL_NODE_TYPES = ("traffic_light", "traffic_light_right_on_red", "traffic_light_unregulated")


def first_signal_m(net: sumolib.net.Net, route: Sequence[str], depart_pos_m: float) -> float | None:
    """Distance [m] from depart_pos_m on route[0] to the end of the first route edge that ends at
    a traffic light (None if the route passes none)."""
    for eid, off in zip(route, offsets(net, route), strict=True):
        edge = net.getEdge(eid)
        if edge.getToNode().getType() in SIGNAL_NODE_TYPES:
            return off + edge.getLength() - depart_pos_m
    return None


def extend_back(net: sumolib.net.Net, route: list[str], need_m: float) -> list[str]:
    """Prepend predecessors until the first edge's start is >= need_m before route[0]'s end...

    precisely: until the length of the prepended edges plus route[0] reaches need_m.
    """
    route = list(route)
    have = net.getEdge(route[0]).getLength()
    while have < need_m:
        cands = [
            p
            for p in _preds(net.getEdge(route[0]))
            if p.getID() not in route and route_signals_ok(net, [p.getID(), route[0]])
        ]
        if not cands:
            break
        route.insert(0, cands[0].getID())
        have += cands[0].getLength()
    return route


def extend_forward(
    net: sumolib.net.Net, route: list[str], need_m: float, avoid: Iterable[str] = ()
) -> list[str]:
    """Append successors until the appended length (after the original last edge's start) >= need_m."""
    route = list(route)
    bad = set(avoid)
    have = net.getEdge(route[-1]).getLength()
    while have < need_m:
        cands = [
            s
            for s in _succs(net.getEdge(route[-1]))
            if s.getID() not in route
            and s.getID() not in bad
            and route_signals_ok(net, [route[-1], s.getID()])
        ]
        if not cands:
            break
        route.append(cands[0].getID())
        have += cands[0].getLength()
    return route


def _speed(net: sumolib.net.Net, route: Sequence[str]) -> float:
    """Typical speed limit along a route (median of edge limits), m/s."""
    speeds = sorted(net.getEdge(e).getSpeed() for e in route)
    return speeds[len(speeds) // 2]


def _ego(
    net: sumolib.net.Net,
    core: list[str],
    poi_edge_index: int,
    poi_at_end: bool = True,
    approach_m: float = APPROACH_M,
    exit_m: float = EXIT_M,
    max_route_m: float = MAX_ROUTE_M,
) -> tuple[list[str], float, float] | None:
    """Ego route around `core`: (route, depart_pos_m, poi_offset_m), or None if too short.

    The point of interest is the end (or start) of core[poi_edge_index]. The ego departs
    `approach_m` before it (on route[0], trimmed from the front); `exit_m` remain after it.
    """
    poi_edge = core[poi_edge_index]
    before = core[: poi_edge_index + 1]
    after = core[poi_edge_index + 1 :]
    head = extend_back(net, before, approach_m + 20.0 if poi_at_end else approach_m + 20.0)
    route = head + after
    offs = offsets(net, route)
    i_poi = route.index(poi_edge)
    poi = offs[i_poi] + (net.getEdge(poi_edge).getLength() if poi_at_end else 0.0)
    tail_need = exit_m - (total_length(net, route) - poi)
    if tail_need > 0:
        route = extend_forward(net, route, net.getEdge(route[-1]).getLength() + tail_need)
    # drop leading edges entirely before the start point
    start = poi - approach_m
    while len(route) > 1 and route[0] != poi_edge and offsets(net, route)[1] <= start:
        start -= offsets(net, route)[1]
        route = route[1:]
    offs = offsets(net, route)
    poi = offs[route.index(poi_edge)] + (net.getEdge(poi_edge).getLength() if poi_at_end else 0.0)
    depart = max(0.0, poi - approach_m)
    # SUMO refuses to insert a vehicle that cannot brake for the junction ahead: keep
    # DEPART_ROOM_M to the end of the first edge (prepend an edge if the first one is short)
    if net.getEdge(route[0]).getLength() - depart < DEPART_ROOM_M:
        for _ in range(4):
            if net.getEdge(route[0]).getLength() >= DEPART_ROOM_M + 5.0:
                break
            preds = [p for p in _preds(net.getEdge(route[0])) if p.getID() not in route]
            if not preds:
                break
            route = [preds[0].getID()] + route
            poi += offsets(net, route)[1]
        depart = max(0.0, net.getEdge(route[0]).getLength() - DEPART_ROOM_M)
    total = total_length(net, route)
    if not route_signals_ok(net, route):
        return None
    if poi - depart < 200.0 or total - poi < min(exit_m, 60.0) or total - depart > max_route_m:
        return None
    return route, round(depart, 1), poi


def _foe_route(
    net: sumolib.net.Net,
    core: list[str],
    conflict_edge: str,
    at_end: bool = True,
    approach_m: float = FOE_APPROACH_M,
    exit_m: float = 80.0,
) -> tuple[list[str], float]:
    """A background route whose conflict point is the end (or start) of `conflict_edge`."""
    i = core.index(conflict_edge)
    route = extend_back(net, core[: i + 1], approach_m) + core[i + 1 :]
    route = extend_forward(net, route, net.getEdge(route[-1]).getLength() + exit_m)
    offs = offsets(net, route)
    j = route.index(conflict_edge)
    return route, offs[j] + (net.getEdge(conflict_edge).getLength() if at_end else 0.0)


def _rightmost_car_lane(edge: sumolib.net.edge.Edge) -> int:
    lanes = car_lanes(edge)
    return lanes[0] if lanes else 0


def _lane_for(edge: sumolib.net.edge.Edge, nxt: sumolib.net.edge.Edge | None) -> int:
    """Rightmost car lane of `edge` with a connection to `nxt` (or the rightmost car lane)."""
    if nxt is not None:
        lanes = sorted({c.getFromLane().getIndex() for c in _conns(edge, nxt)})
        if lanes:
            return lanes[0]
    return _rightmost_car_lane(edge)


def _first_lane(net: sumolib.net.Net, route: Sequence[str]) -> int:
    nxt = net.getEdge(route[1]) if len(route) > 1 else None
    return _lane_for(net.getEdge(route[0]), nxt)


# ---------------------------------------------------------------- finders


def _clean(net: sumolib.net.Net, locs: list[Location]) -> list[Location]:
    """Drop streams whose route crosses a signal that never lets them through (they would stop in
    the middle of a roundabout or junction and block the ego for good)."""
    import dataclasses

    return [
        dataclasses.replace(loc, streams=tuple(s for s in loc.streams if route_signals_ok(net, s.route)))
        for loc in locs
    ]


def find_on_ramps(net: sumolib.net.Net, network: str = "") -> list[Location]:
    out: list[Location] = []
    for node in sorted(net.getNodes(), key=lambda n: n.getID()):
        if node.getType() in ("traffic_light", "dead_end") or _in_roundabout(net, node.getID()):
            continue
        inc = [e for e in node.getIncoming() if _is_car_edge(e)]
        outs = [e for e in node.getOutgoing() if _is_car_edge(e)]
        if len(inc) != 2 or len(outs) != 1:
            continue
        merged = outs[0]
        if len(car_lanes(merged)) < 2 or merged.getSpeed() < 8.0 or any(_is_reverse(i, merged) for i in inc):
            continue
        ramp, main = _ramp_and_main(inc, merged)
        if ramp is None or main is None:
            continue
        motorway = "motorway" in merged.getType()
        kind_base = "motorway" if motorway else "merge"
        label = f"{'motorway on-ramp' if motorway else 'minor road merging into a multi-lane road'} at {node.getID()}"
        # the ego merges from the ramp; main-road platoon on the rightmost lane, centred on the
        # ego's arrival or 4 s later (the ego can merge ahead of it); and the ego on the main road
        # with ramp vehicles merging in front of it (at its arrival, or 4 s earlier)
        for ego_from, other, role, kind, v_other, count, headway in (
            (ramp, main, "main_road", "ramp_ego", 0.85 * main.getSpeed(), 4, 2.2),
            (main, ramp, "ramp", "main_ego", 0.9 * ramp.getSpeed(), 3, 2.0),
        ):
            ego = _ego(net, [ego_from.getID(), merged.getID()], 0)
            if ego is None:
                continue
            route, depart, poi = ego
            foe, off = _foe_route(net, [other.getID(), merged.getID()], other.getID())
            # the rightmost lane of route[0] that leads into route[1]: for the main-road ego that
            # is the lane the ramp merges into, not an exit lane (a10kw_onramp_7/8 departed on
            # one, 71 m before it turned off the route, and every variant stopped there)
            lane = _first_lane(net, route)
            what = (
                f"ego merges from {ramp.getID()} into {merged.getID()}"
                if kind == "ramp_ego"
                else f"ego on {main.getID()}, vehicles merge from {ramp.getID()}"
            )
            for shift, when in (
                (0.0, "with the ego"),
                (
                    4.0 if kind == "ramp_ego" else -4.0,
                    "4 s after it" if kind == "ramp_ego" else "4 s before it",
                ),
            ):
                out.append(
                    Location(
                        "on_ramp",
                        network,
                        f"{label}: {what}; {role.replace('_', '-')} platoon arrives {when}",
                        tuple(route),
                        depart,
                        lane,
                        poi,
                        total_length(net, route),
                        min(_speed(net, route), 33.0),
                        f"{kind_base}_{kind}{'_shift' if shift else ''}",
                        node.getID(),
                        (
                            Stream(
                                role,
                                tuple(foe),
                                off,
                                _lane_for(other, merged),
                                v_other,
                                count=count,
                                headway_s=headway,
                                shift_s=shift,
                            ),
                        ),
                    )
                )
    return _clean(net, out)


def _ramp_and_main(inc: list, merged) -> tuple:  # type: ignore[no-untyped-def]
    """Which incoming edge is the ramp: a *_link type, else the one whose link is minor ('m'),
    else the one with fewer car lanes."""

    def score(e):  # type: ignore[no-untyped-def]
        cs = _conns(e, merged)
        minor = any(c.getState() in ("m", "s", "w") for c in cs)
        return ("_link" in e.getType(), minor, -len(car_lanes(e)), e.getID())

    ranked = sorted(inc, key=score, reverse=True)
    ramp, main = ranked
    if not _conns(ramp, merged) or not _conns(main, merged):
        return None, None
    if not ("_link" in ramp.getType() or score(ramp)[1] or len(car_lanes(ramp)) < len(car_lanes(main))):
        return None, None
    return ramp, main


def _roundabout_sets(net: sumolib.net.Net) -> tuple[set[str], set[str]]:
    nodes: set[str] = set()
    edges: set[str] = set()
    for rb in net.getRoundabouts():
        nodes.update(rb.getNodes())
        edges.update(rb.getEdges())
    return nodes, edges


def _in_roundabout(net: sumolib.net.Net, node_id: str) -> bool:
    return node_id in _roundabout_sets(net)[0]


def find_roundabouts(net: sumolib.net.Net, network: str = "", exits_per_entry: int = 2) -> list[Location]:
    out: list[Location] = []
    rb_nodes, rb_edges = _roundabout_sets(net)
    for rb in net.getRoundabouts():
        entries, exits = [], []
        for nid in sorted(rb.getNodes()):
            node = net.getNode(nid)
            entries += [e for e in node.getIncoming() if _is_car_edge(e) and e.getID() not in rb_edges]
            exits += [e for e in node.getOutgoing() if _is_car_edge(e) and e.getID() not in rb_edges]
        for entry in sorted(entries, key=lambda e: e.getID()):
            # leave at the second exit reachable (through the ring, not a U-turn)
            cands = []
            for ex in exits:
                if _is_reverse(entry, ex):
                    continue
                path, _ = net.getShortestPath(entry, ex, vClass=PASSENGER)
                if path is None:
                    continue
                path = [e.getID() for e in path if e.getFunction() != "internal"]
                inner = [e for e in path[1:-1] if e in rb_edges]
                if not inner or any(e not in rb_edges for e in path[1:-1]):
                    continue
                cands.append((abs(len(inner) - 2), len(inner), ex.getID(), path))
            cands.sort(key=lambda c: c[:3])
            for core in [c[3] for c in cands[:exits_per_entry]]:
                loc = _rb_location(net, network, entry, core, rb_edges)
                if loc is not None:
                    out.append(loc)
    return _clean(net, out)


def _rb_location(net, network, entry, core, rb_edges):  # type: ignore[no-untyped-def]
    ego = _ego(net, core, 0, exit_m=EXIT_M)
    if ego is None:
        return None
    route, depart, poi = ego
    streams = []
    circ = _circulating(net, entry.getToNode(), rb_edges)
    if circ is not None:
        foe, off, v_ring = circ
        streams.append(
            Stream("circulating", tuple(foe), off, _first_lane(net, foe), v_ring, count=4, headway_s=2.5)
        )
    entry_node = entry.getToNode()
    n_ring = len([e for e in core[1:-1] if e in rb_edges])
    return Location(
        "roundabout",
        network,
        f"roundabout entry {entry.getID()} at {entry_node.getID()} (through {n_ring} ring edges, exit {core[-1]})",
        tuple(route),
        depart,
        _first_lane(net, route),
        poi,
        total_length(net, route),
        min(_speed(net, route), 16.7),
        f"rb_entry_{n_ring}",
        entry_node.getID(),
        tuple(streams),
    )


def _circulating(net: sumolib.net.Net, entry_node, rb_edges: set[str]):  # type: ignore[no-untyped-def]
    """A route that enters the ring upstream of `entry_node` and passes it: (route, offset of the
    point where it passes the ego's entry, speed), or None."""
    ring_out = [e for e in entry_node.getOutgoing() if e.getID() in rb_edges]
    ring_in = [e for e in entry_node.getIncoming() if e.getID() in rb_edges]
    if not ring_out or not ring_in:
        return None
    up = ring_in[0]
    for _ in range(len(rb_edges)):
        node = up.getFromNode()
        feeders = sorted(
            (e for e in node.getIncoming() if _is_car_edge(e) and e.getID() not in rb_edges),
            key=lambda e: e.getID(),
        )
        for feeder in feeders:
            path, _cost = net.getShortestPath(feeder, ring_out[0], vClass=PASSENGER)
            if path is None:
                continue
            ids = [e.getID() for e in path if e.getFunction() != "internal"]
            if ring_in[0].getID() in ids and all(e in rb_edges for e in ids[1:]):
                foe, off = _foe_route(net, ids, ring_in[0].getID())
                return foe, off, 0.6 * ring_in[0].getSpeed() + 2.0
        nxt = [e for e in node.getIncoming() if e.getID() in rb_edges]
        if not nxt:
            return None
        up = nxt[0]
    return None


def route_signals_ok(net: sumolib.net.Net, route: Sequence[str]) -> bool:
    """False when no connection between two route edges ever turns green. The A10KW and bs3d game
    signals hold a phase for 1000-10000 s until a player switches; for them only the first phase
    longer than MAX_PHASE_S counts. Otherwise SUMO's driver would wait there until the run ends."""
    for a, b in zip(route, route[1:]):
        greens = []
        for c in _conns(net.getEdge(a), net.getEdge(b)):
            if not c.getTLSID():
                continue
            idx = c.getTLLinkIndex()
            try:
                programs = net.getTLS(c.getTLSID()).getPrograms()
            except KeyError:
                continue
            if not programs:  # network read without withPrograms=True: cannot tell
                continue
            phases = active_program(programs).getPhases()

            def green(ph, idx: int = idx) -> bool:  # type: ignore[no-untyped-def]
                return 0 <= idx < len(ph.state) and ph.state[idx] in "Gg"

            long = [ph for ph in phases if ph.duration > MAX_PHASE_S]
            # a game signal holds its first long phase until a player switches: only that counts
            greens.append(green(long[0]) if long else any(green(ph) for ph in phases))
        if greens and not any(greens):
            return False
    return True


def active_program(programs: dict):  # type: ignore[no-untyped-def,type-arg]
    """The program SUMO runs by default: the last one in the file."""
    return list(programs.values())[-1]


def _tls_permissive(net: sumolib.net.Net, conn) -> bool:  # type: ignore[no-untyped-def]
    """True when a signalised connection gets minor green 'g' (yield to oncoming) in some phase."""
    tls_id = conn.getTLSID()
    if not tls_id:
        return False
    idx = conn.getTLLinkIndex()
    try:
        programs = net.getTLS(tls_id).getPrograms()
    except KeyError:
        return False
    for prog in programs.values():
        for ph in prog.getPhases():
            if 0 <= idx < len(ph.state) and ph.state[idx] == "g":
                return True
    return False


def find_intersections(net: sumolib.net.Net, network: str = "", per_type: int = 6) -> list[Location]:
    """Junctions the ego must negotiate, classified priority / right_before_left / traffic_light.

    For each junction the movement chosen for the ego is, in this order: a left turn without right
    of way, a straight crossing of a minor link, any other yielding movement. `per_type` caps the
    number of junctions per class (the most connected first, deterministic).
    """
    rb_nodes, _ = _roundabout_sets(net)
    by_type: dict[str, list[Location]] = {"priority": [], "right_before_left": [], "traffic_light": []}
    nodes = [n for n in net.getNodes() if n.getType() in by_type and n.getID() not in rb_nodes]
    nodes.sort(key=lambda n: (-len(n.getIncoming()) - len(n.getOutgoing()), n.getID()))
    for node in nodes:
        jtype = node.getType()
        if len(by_type[jtype]) >= per_type:
            continue
        inc = [e for e in node.getIncoming() if _is_car_edge(e)]
        outs = [e for e in node.getOutgoing() if _is_car_edge(e)]
        if len(inc) < 3 or len(outs) < 3:
            continue
        loc = _intersection_location(net, network, node, inc)
        if loc is not None:
            by_type[jtype].append(loc)
    return _clean(net, [loc for t in by_type for loc in by_type[t]])


def _intersection_location(net, network, node, inc):  # type: ignore[no-untyped-def]
    cands = []
    all_conns = [c for e in inc for cs in e.getOutgoing().values() for c in cs if _conn_ok(c)]
    for c in all_conns:
        if c.getDirection() not in ("s", "l", "r") or not _is_car_edge(c.getTo()):
            continue
        foes = [
            f
            for f in all_conns
            if f.getFrom() is not c.getFrom() and node.forbids(f, c) and _is_car_edge(f.getTo())
        ]
        if not foes:
            continue
        left_minor = c.getDirection() == "l" and (c.getState() in ("m", "=") or _tls_permissive(net, c))
        rank = (
            0 if left_minor else 1 if c.getDirection() == "s" else 2,
            c.getFrom().getID(),
            c.getTo().getID(),
        )
        cands.append((rank, c, foes))
    for rank, c, foes in sorted(cands, key=lambda t: t[0]):
        ego = _ego(net, [c.getFrom().getID(), c.getTo().getID()], 0)
        if ego is None:
            continue
        route, depart, poi = ego
        if _first_lane(net, route) is None:
            continue
        streams = []
        seen: set[str] = set()
        for f in sorted(
            foes, key=lambda f: (f.getDirection() != "s", f.getFrom().getID(), f.getTo().getID())
        ):
            if f.getFrom().getID() in seen or len(streams) >= 2:
                continue
            seen.add(f.getFrom().getID())
            foe, off = _foe_route(net, [f.getFrom().getID(), f.getTo().getID()], f.getFrom().getID())
            streams.append(
                Stream(
                    "crossing",
                    tuple(foe),
                    off,
                    f.getFromLane().getIndex(),
                    0.8 * f.getFrom().getSpeed(),
                    count=3,
                    headway_s=3.0,
                )
            )
        turn = {"s": "straight", "l": "left", "r": "right"}[c.getDirection()]
        how = "left turn without right of way" if rank[0] == 0 else f"{turn}, yielding"
        jtype = node.getType()
        return Location(
            "intersection",
            network,
            f"{jtype} junction {node.getID()}: {how} from {c.getFrom().getID()} to {c.getTo().getID()}",
            tuple(route),
            depart,
            c.getFromLane().getIndex() if route[0] == c.getFrom().getID() else _first_lane(net, route),
            poi,
            total_length(net, route),
            min(_speed(net, route), 16.7),
            f"{jtype}_{turn}",
            node.getID(),
            tuple(streams),
        )
    return None


def find_multilane_segments(
    net: sumolib.net.Net,
    network: str = "",
    min_length_m: float = 300.0,
    limit: int = 12,
    min_speed_mps: float = 8.0,
) -> list[Location]:
    """Chains of edges with >= 2 car lanes, >= min_length_m long, speed limit >= min_speed_mps.

    Two locations per chain: the ego on the rightmost lane that leads on (slow leaders there,
    a faster vehicle on the lane to its left), and the ego on that left lane (slow leaders there,
    the faster vehicle on the right lane: the ego may overtake on neither side without a gap).
    """
    starts = []
    _rb_nodes, rb_edges = _roundabout_sets(net)
    for e in net.getEdges():
        if (
            not _is_car_edge(e)
            or len(car_lanes(e)) < 2
            or e.getSpeed() < min_speed_mps
            or e.getID() in rb_edges
        ):
            continue
        preds = [p for p in _preds(e) if len(car_lanes(p)) >= 2]
        if not preds:  # a chain starts here
            starts.append(e)
    segs = []
    used: set[str] = set()
    for e in sorted(starts, key=lambda e: e.getID()):
        chain = [e.getID()]
        length = e.getLength()
        cur = e
        while length < 900.0:
            nxt = [
                s
                for s in _succs(cur)
                if len(car_lanes(s)) >= 2
                and s.getID() not in chain
                and s.getID() not in rb_edges
                and s.getSpeed() >= min_speed_mps
                and any(c.getDirection() == "s" for c in _conns(cur, s))
            ]
            if not nxt:
                break
            cur = nxt[0]
            chain.append(cur.getID())
            length += cur.getLength()
        if length >= min_length_m and not used.intersection(chain):
            used.update(chain)
            segs.append((-length, chain))
    out: list[Location] = []
    for _neg, chain in sorted(segs, key=lambda t: (t[0], t[1][0])):
        if len(out) >= limit:
            break
        route = list(chain)
        if not route_signals_ok(net, route):
            continue
        offs = offsets(net, route)
        total = total_length(net, route)
        # trim to at most ~MAX_ROUTE_M of driving
        while len(route) > 1 and total - offs[1] >= min_length_m and total > MAX_ROUTE_M:
            route = route[1:]
            offs = offsets(net, route)
            total = total_length(net, route)
        depart = max(0.0, min(net.getEdge(route[0]).getLength() - 1.0, total - MAX_ROUTE_M + 20.0))
        if total - depart < min_length_m:
            continue
        first = net.getEdge(route[0])
        lanes = car_lanes(first)
        ego_lane = _first_lane(net, route)
        if ego_lane not in lanes or len(lanes) < 2:
            continue
        other = lanes[lanes.index(ego_lane) + 1] if lanes.index(ego_lane) + 1 < len(lanes) else lanes[0]
        v = min(_speed(net, route), 33.0)
        for kind, lane, beside in (("multilane", ego_lane, other), ("multilane_left", other, ego_lane)):
            slow = Stream(
                "slow_leader",
                tuple(route),
                depart + 45.0,
                lane,
                round(max(5.0, 0.55 * v), 1),
                count=2,
                headway_s=0.0,
            )
            adj = Stream(
                "adjacent", tuple(route), depart - 30.0, beside, round(0.95 * v, 1), count=1, headway_s=0.0
            )
            side = "left" if kind == "multilane_left" else "right"
            out.append(
                Location(
                    "lane_change",
                    network,
                    f"{len(lanes)}-lane road {route[0]} .. {route[-1]} ({total - depart:.0f} m): "
                    f"slow leaders on the ego's lane ({side} lane)",
                    tuple(route),
                    round(depart, 1),
                    lane,
                    depart + 45.0,
                    total,
                    v,
                    kind,
                    "",
                    (slow, adj),
                )
            )
    return _clean(net, out[: 2 * limit])


def find_all(net: sumolib.net.Net, network: str = "") -> list[Location]:
    return (
        find_on_ramps(net, network)
        + find_roundabouts(net, network)
        + find_intersections(net, network)
        + find_multilane_segments(net, network)
    )


# ---------------------------------------------------------------- traffic


def ego_time_to(loc: Location, offset_m: float, depart_speed_mps: float) -> float:
    """Rough time for the ego to drive from its depart position to `offset_m` (accelerating at
    1.5 m/s^2 from the depart speed to 90 % of its desired speed)."""
    d = max(0.0, offset_m - loc.ego_depart_pos_m)
    v0, v1, a = depart_speed_mps, 0.9 * loc.desired_speed_mps, 1.5
    if v1 <= v0:
        return d / max(v0, 1.0)
    d_acc = (v1 * v1 - v0 * v0) / (2 * a)
    if d <= d_acc:
        return (-v0 + math.sqrt(v0 * v0 + 2 * a * d)) / a
    return (v1 - v0) / a + (d - d_acc) / v1


def _place(net: sumolib.net.Net, route: Sequence[str], s: float) -> tuple[list[str], float]:
    """Trim `route` so that it starts on the edge containing route-offset `s`; departPos there."""
    offs = offsets(net, route)
    i = 0
    while i + 1 < len(route) and offs[i + 1] <= s:
        i += 1
    pos = min(max(0.0, s - offs[i]), net.getEdge(route[i]).getLength() - 0.5)
    return list(route[i:]), max(0.0, pos)


def build_vehicles(
    net: sumolib.net.Net, loc: Location, seed: int, depart_speed_mps: float, duration_s: float
) -> list[dict[str, str]]:
    """Vehicle attribute dicts (sorted by depart) for the location's streams, from `seed`."""
    rng = random.Random(f"{loc.key}:{seed}")
    t_meet = ego_time_to(loc, loc.poi_offset_m, depart_speed_mps)
    vehicles: list[dict[str, str]] = []
    for si, st in enumerate(loc.streams):
        for k in range(st.count):
            speed = st.speed_mps * rng.uniform(0.92, 1.05)
            vtype = "slow" if st.role == "slow_leader" else "bg"
            if st.role in ("slow_leader", "adjacent"):
                # placed relative to the ego at t=0: leaders ahead on the ego's lane, spaced 35-60 m
                s = st.conflict_offset_m + k * rng.uniform(35.0, 60.0) + rng.uniform(-5.0, 5.0)
                t_dep = 0.0
            else:
                # platoon centred on the ego's arrival: k-th vehicle meets at t_meet + shift
                shift = (k - (st.count - 1) / 2.0) * st.headway_s * rng.uniform(0.8, 1.25) + rng.uniform(
                    -1.0, 1.0
                )
                t_at = t_meet + shift + st.shift_s
                s = st.conflict_offset_m - speed * t_at
                t_dep = 0.0
                if s < 0.0:
                    t_dep, s = -s / speed, 0.0
            if s < 0.0 or t_dep > duration_s:
                continue
            route, pos = _place(net, st.route, s)
            if len(route) == 1 and net.getEdge(route[0]).getLength() - pos < 20.0:
                continue
            vehicles.append(
                {
                    "id": f"{st.role}{si}_{k}",
                    "type": vtype,
                    "depart": f"{t_dep:.1f}",
                    # lane-change streams keep their lane (the ego's / the one next to it / the one
                    # it must change into); the others start on the rightmost lane that leads on
                    "departLane": str(
                        st.lane
                        if st.role in ("slow_leader", "adjacent", "target_lane") and route[0] == st.route[0]
                        else _first_lane(net, route)
                    ),
                    "departPos": f"{pos:.1f}",
                    "departSpeed": "max",  # a numeric speed may be refused near junctions
                    "speedFactor": f"{speed / max(net.getEdge(route[0]).getSpeed(), 1.0):.3f}"
                    if st.role != "slow_leader"
                    else "1.0",
                    "maxSpeed": f"{speed:.1f}" if st.role == "slow_leader" else "",
                    "route": " ".join(route),
                }
            )
    vehicles.sort(key=lambda v: (float(v["depart"]), v["id"]))
    return vehicles


def write_routes(
    net: sumolib.net.Net,
    loc: Location,
    path: str | Path,
    seed: int,
    depart_speed_mps: float,
    duration_s: float,
) -> Path:
    """Write the location's background traffic as a SUMO routes file (vTypes + vehicles)."""
    root = ET.Element("routes")
    root.append(ET.Comment(f" {loc.description}; generated by sumo_scenarios/build_suite.py, seed {seed} "))
    ET.SubElement(
        root,
        "vType",
        id="bg",
        vClass="passenger",
        accel="2.6",
        decel="4.5",
        sigma="0.5",
        length="4.5",
        minGap="2.5",
        tau="1.0",
        speedDev="0.05",
    )
    ET.SubElement(
        root,
        "vType",
        id="slow",
        vClass="passenger",
        accel="1.5",
        decel="4.5",
        sigma="0.2",
        length="4.5",
        minGap="2.5",
        tau="1.2",
        speedDev="0.0",
        color="1,0.5,0",
    )
    for v in build_vehicles(net, loc, seed, depart_speed_mps, duration_s):
        attrs = {k: v[k] for k in ("id", "type", "depart", "departLane", "departPos", "departSpeed")}
        if v["maxSpeed"]:
            # a vehicle-level max speed is not a SUMO attribute: a per-vehicle vType does it
            tid = f"slow_{v['id']}"
            ET.SubElement(
                root,
                "vType",
                id=tid,
                vClass="passenger",
                accel="1.5",
                decel="4.5",
                sigma="0.2",
                length="4.5",
                minGap="2.5",
                tau="1.2",
                maxSpeed=v["maxSpeed"],
                speedDev="0.0",
                color="1,0.5,0",
            )
            attrs["type"] = tid
        else:
            attrs["speedFactor"] = v["speedFactor"]
        veh = ET.SubElement(root, "vehicle", attrs)
        ET.SubElement(veh, "route", edges=v["route"])
    ET.indent(root, space="    ")
    p = Path(path)
    p.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n",
        encoding="utf-8",
    )
    return p
