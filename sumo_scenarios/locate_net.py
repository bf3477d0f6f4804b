"""The network queries the location finders share (sumo_scenarios.locate, locate_kinds): car
lanes and connections, route offsets, extending a route back and forward, the ego route of a
location (`_ego`: >= `APPROACH_M` of driving before the point of interest, `EXIT_M` after it)
and a background stream's route (`_foe_route`), the rightmost lane leading on, and the signal
checks (`route_signals_ok`, `_tls_permissive`).

Only sumolib is used (no libsumo). Read networks with `read_net` (internal lanes and signal
programs); with a network read without programs the signal checks are skipped.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import sumolib

from sumo_scenarios.network import PASSENGER

APPROACH_M = 220.0  # driving before the point of interest (>= 200 m by contract)
EXIT_M = 120.0  # driving after it
MAX_ROUTE_M = 800.0  # longer routes make slow-planner runs unreasonably long
FOE_APPROACH_M = 300.0
MAX_PHASE_S = 120.0
DEPART_ROOM_M = 40.0  # minimum distance from a depart position to the end of its edge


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
