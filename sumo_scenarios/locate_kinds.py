"""Finders for the kinds of the generalization suite (sumo_scenarios/build_suite.py, plan
GENERALIZATION), beside the four category finders of `sumo_scenarios.locate`.

- `find_lane_ends(net)`: a short edge (<= `LANE_END_EDGE_M`) with >= 2 car lanes that the ego
  enters on a lane which does not lead on to the next route edge (a lane drop, or a lane that
  only leads to a turn the route does not take), so it must change lanes on that edge. A
  platoon on the lane it must change into arrives there with it. "Strict" places, where every
  lane the approach feeds is such a lane (the change cannot be done before the short edge),
  come first.
- `find_acceleration_lanes(net)`: an on-ramp whose lane joins a lane of the next edge that has
  no successor (an acceleration lane, e.g. netconvert's `-AddedOnRampEdge`); the ego comes from
  the ramp and its route goes on past the end of the acceleration lane; a main-road platoon on
  the lane next to it arrives with the ego.
- `find_unprotected_lefts(net)`: left turns from a road that has right of way going straight,
  where the turn yields to the oncoming straight traffic (link state 'm' at a priority junction,
  or a permissive 'g' phase at a signal); an oncoming platoon arrives with the ego.

Each returns `locate.Location`s in a deterministic order, with the ego route rules of
`locate_net._ego` (>= 200 m of approach, an exit after the point of interest).
"""

from __future__ import annotations

import math

import sumolib

from sumo_scenarios import locate, locate_net
from sumo_scenarios.locate import Location, Stream

LANE_END_EDGE_M = 50.0  # the change must be made within this many metres
LANE_END_MIN_EDGE_M = 20.0  # shorter edges leave SUMO's own driver no room either
ACCEL_EXIT_M = 80.0  # driving after the end of the acceleration lane
# a merge's route reaches past the acceleration lane onto the whole next motorway edge; at
# motorway speeds 1200 m take under a minute
ACCEL_MAX_ROUTE_M = 1200.0
PLATOON_SPEED = 0.85  # background platoons drive at this share of the speed limit


def _lane_map(a: sumolib.net.edge.Edge, b: sumolib.net.edge.Edge) -> dict[int, set[int]]:
    """Lane index of a -> the lane indices of b its car connections reach."""
    out: dict[int, set[int]] = {}
    for c in locate_net._conns(a, b):
        out.setdefault(c.getFromLane().getIndex(), set()).add(c.getToLane().getIndex())
    return out


def _platoon_source(
    b: sumolib.net.edge.Edge, target: set[int], near: int, prefer: sumolib.net.edge.Edge
) -> tuple[sumolib.net.edge.Edge, int] | None:
    """A predecessor of b (prefer first) and its lane that feeds the lane of b's `target` lanes
    nearest lane `near` (the lane the ego must change into)."""
    preds = [prefer] + [p for p in locate_net._preds(b) if p is not prefer]
    for t in sorted(target, key=lambda t: (abs(t - near), t)):
        for p in preds:
            lanes = sorted(la for la, to in _lane_map(p, b).items() if t in to)
            if lanes:
                return p, lanes[0]
    return None


def find_lane_ends(
    net: sumolib.net.Net, network: str = "", max_edge_m: float = LANE_END_EDGE_M
) -> list[Location]:
    _rb_nodes, rb_edges = locate._roundabout_sets(net)
    found: list[tuple[bool, str, Location]] = []
    for b in sorted(net.getEdges(), key=lambda e: e.getID()):
        if (
            not locate_net._is_car_edge(b)
            or b.getID() in rb_edges
            or len(locate_net.car_lanes(b)) < 2
            or not LANE_END_MIN_EDGE_M <= b.getLength() <= max_edge_m
        ):
            continue
        for a in locate_net._preds(b):
            into = _lane_map(a, b)
            fed = set().union(*into.values())
            for c in locate_net._succs(b):
                ok = set(_lane_map(b, c))
                bad = fed - ok
                ego_lanes = sorted(la for la, to in into.items() if to <= bad)
                if not ok or not ego_lanes:
                    continue
                strict = not fed & ok
                loc = _lane_end_location(net, network, a, b, c, ego_lanes[0], ok, strict)
                if loc is not None:
                    found.append((not strict, b.getID(), loc))
    found.sort(key=lambda t: t[:2])  # stable: the finders' order within a short edge
    out: list[Location] = []
    seen: set[str] = set()  # one location per short edge, a strict one where there is one
    for _loose, b_id, loc in found:
        if b_id not in seen:
            seen.add(b_id)
            out.append(loc)
    return locate._clean(net, out)


def _lane_end_location(net, network, a, b, c, ego_lane, ok, strict):  # type: ignore[no-untyped-def]
    ego = locate_net._ego(net, [a.getID(), b.getID(), c.getID()], 1, poi_at_end=False)
    if ego is None:
        return None
    route, depart, poi = ego
    if route[0] == a.getID():
        lane = ego_lane
    elif strict:  # every lane of a that reaches b reaches a lane that ends: any approach does
        lane = locate_net._first_lane(net, route)
    else:
        return None
    src = _platoon_source(b, ok, min(_lane_map(a, b)[ego_lane]), a)
    if src is None:
        return None
    p, p_lane = src
    foe, off = locate_net._foe_route(net, [p.getID(), b.getID(), c.getID()], p.getID())
    platoon = Stream(
        "target_lane", tuple(foe), off, p_lane, PLATOON_SPEED * b.getSpeed(), count=4, headway_s=2.0
    )
    turn = {"s": "straight on", "r": "right", "l": "left", "R": "right", "L": "left"}.get(
        locate_net._conns(b, c)[0].getDirection(), "on"
    )
    entered = min(_lane_map(a, b)[ego_lane]) if route[0] == a.getID() else "of the approach"
    return Location(
        "lane_change",
        network,
        f"lane end on {b.getID()} ({len(locate_net.car_lanes(b))} lanes, {b.getLength():.0f} m) "
        f"after {a.getID()}: entered on lane {entered}, only lane(s) {sorted(ok)} lead {turn} to {c.getID()}",
        tuple(route),
        depart,
        lane,
        poi,
        locate_net.total_length(net, route),
        min(locate_net._speed(net, route), 16.7),
        "lane_end_strict" if strict else "lane_end",
        b.getToNode().getID(),
        (platoon,),
    )


def find_acceleration_lanes(net: sumolib.net.Net, network: str = "") -> list[Location]:
    out: list[Location] = []
    for e in sorted(net.getEdges(), key=lambda x: x.getID()):
        if not locate_net._is_car_edge(e) or len(locate_net.car_lanes(e)) < 2:
            continue
        nexts = locate_net._succs(e)
        if not nexts:
            continue
        ends = {la.getIndex() for la in e.getLanes() if la.allows(locate.PASSENGER) and not la.getOutgoing()}
        feeders = [(p, _lane_map(p, e)) for p in locate_net._preds(e)]
        ramps = [(p, m) for p, m in feeders if set().union(*m.values()) <= ends and m]
        mains = [(p, m) for p, m in feeders if set().union(*m.values()).isdisjoint(ends) and m]
        if ends and ramps and mains:
            loc = _accel_location(net, network, e, ramps[0], mains[0], nexts[0])
            if loc is not None:
                out.append(loc)
    return locate._clean(net, out)


def _accel_location(net, network, e, ramp, main, nxt):  # type: ignore[no-untyped-def]
    r, r_map = ramp
    m, m_map = main
    ego = locate_net._ego(
        net,
        [r.getID(), e.getID(), nxt.getID()],
        0,
        exit_m=e.getLength() + ACCEL_EXIT_M,
        max_route_m=ACCEL_MAX_ROUTE_M,
    )
    if ego is None:
        return None
    route, depart, poi = ego
    acc = min(set().union(*r_map.values()))
    beside = min(set().union(*m_map.values()))  # the main-road lane the ego merges into
    m_lane = min(la for la, to in m_map.items() if beside in to)
    foe, off = locate_net._foe_route(net, [m.getID(), e.getID(), nxt.getID()], m.getID())
    platoon = Stream(
        "main_road", tuple(foe), off, m_lane, PLATOON_SPEED * m.getSpeed(), count=4, headway_s=2.2
    )
    motorway = "motorway" in e.getType() or "motorway" in r.getType()
    return Location(
        "on_ramp",
        network,
        f"{'motorway ' if motorway else ''}on-ramp {r.getID()} at {e.getFromNode().getID()}: "
        f"acceleration lane {acc} of {e.getID()} ({e.getLength():.0f} m) ends, main-road platoon "
        f"on lane {beside} arrives with the ego",
        tuple(route),
        depart,
        locate_net._first_lane(net, route),
        poi,
        locate_net.total_length(net, route),
        min(locate_net._speed(net, route), 33.0),
        "accel_lane_motorway" if motorway else "accel_lane",
        e.getFromNode().getID(),
        (platoon,),
    )


def find_unprotected_lefts(net: sumolib.net.Net, network: str = "") -> list[Location]:
    rb_nodes, _ = locate._roundabout_sets(net)
    out: list[Location] = []
    nodes = [
        n
        for n in net.getNodes()
        if n.getType() in ("priority", *locate_net.SIGNAL_NODE_TYPES) and n.getID() not in rb_nodes
    ]
    for node in sorted(nodes, key=lambda n: n.getID()):
        conns = [
            c
            for e in node.getIncoming()
            if locate_net._is_car_edge(e)
            for cs in e.getOutgoing().values()
            for c in cs
            if locate_net._conn_ok(c) and locate_net._is_car_edge(c.getTo())
        ]
        for c in sorted(conns, key=lambda c: (c.getFrom().getID(), c.getTo().getID())):
            loc = _left_location(net, network, node, c, conns)
            if loc is not None:
                out.append(loc)
                break  # one left turn per junction
    return locate._clean(net, out)


def _left_location(net, network, node, c, conns):  # type: ignore[no-untyped-def]
    if c.getDirection() != "l":
        return None
    yields = c.getState() in ("m", "=") or locate_net._tls_permissive(net, c)
    major = any(
        s.getFrom() is c.getFrom() and s.getDirection() == "s" and s.getState() in ("M", "O", "o")
        for s in conns
    ) or bool(c.getTLSID())
    oncoming = [
        f
        for f in conns
        if f.getDirection() == "s"
        and f.getFrom() is not c.getFrom()
        and node.forbids(f, c)
        and _opposite(f, c)
    ]
    if not (yields and major and oncoming):
        return None
    ego = locate_net._ego(net, [c.getFrom().getID(), c.getTo().getID()], 0)
    if ego is None:
        return None
    route, depart, poi = ego
    f = sorted(oncoming, key=lambda f: (f.getFrom().getID(), f.getFromLane().getIndex()))[0]
    foe, off = locate_net._foe_route(net, [f.getFrom().getID(), f.getTo().getID()], f.getFrom().getID())
    platoon = Stream(
        "oncoming",
        tuple(foe),
        off,
        f.getFromLane().getIndex(),
        PLATOON_SPEED * f.getFrom().getSpeed(),
        count=4,
        headway_s=3.0,
    )
    return Location(
        "intersection",
        network,
        f"{node.getType()} junction {node.getID()}: unprotected left turn from {c.getFrom().getID()} to "
        f"{c.getTo().getID()} across oncoming traffic from {f.getFrom().getID()}",
        tuple(route),
        depart,
        c.getFromLane().getIndex() if route[0] == c.getFrom().getID() else locate_net._first_lane(net, route),
        poi,
        locate_net.total_length(net, route),
        min(locate_net._speed(net, route), 16.7),
        f"{node.getType()}_unprotected_left",
        node.getID(),
        (platoon,),
    )


def _opposite(f, c) -> bool:  # type: ignore[no-untyped-def]
    """f's approach is opposite c's: their last segments point at each other within 45 degrees."""

    def heading(edge) -> float:  # type: ignore[no-untyped-def]
        shape = edge.getShape()
        (x0, y0), (x1, y1) = shape[-2][:2], shape[-1][:2]
        return math.atan2(y1 - y0, x1 - x0)

    d = abs((heading(f.getFrom()) - heading(c.getFrom()) + math.pi) % (2 * math.pi) - math.pi)
    return d > math.radians(135)
