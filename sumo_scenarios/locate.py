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
>= `EXIT_M` after it, all edges connected for passenger cars (the route building and the
network queries: sumo_scenarios.locate_net). `locate_traffic.write_routes` turns a location
into a SUMO `.rou.xml` (vTypes + vehicles), deterministic from its seed.

Only sumolib is used (no libsumo). Read networks with `locate_net.read_net` (internal lanes and
signal programs); with a network read without programs the signal checks are skipped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sumolib

from sumo_scenarios.locate_net import (
    EXIT_M,
    MAX_ROUTE_M,
    _conn_ok,
    _conns,
    _ego,
    _first_lane,
    _foe_route,
    _is_car_edge,
    _is_reverse,
    _lane_for,
    _preds,
    _speed,
    _succs,
    _tls_permissive,
    car_lanes,
    offsets,
    route_signals_ok,
    total_length,
)
from sumo_scenarios.network import PASSENGER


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
    _rb_nodes, rb_edges = _roundabout_sets(net)
    starts = _multilane_starts(net, rb_edges, min_speed_mps)
    segs = _multilane_chains(starts, rb_edges, min_length_m, min_speed_mps)
    out: list[Location] = []
    for _neg, chain in sorted(segs, key=lambda t: (t[0], t[1][0])):
        if len(out) >= limit:
            break
        out += _multilane_locations(net, network, chain, min_length_m)
    return _clean(net, out[: 2 * limit])


def _multilane_starts(
    net: sumolib.net.Net, rb_edges: set[str], min_speed_mps: float
) -> list[sumolib.net.edge.Edge]:
    """The edges where a multilane chain starts: >= 2 car lanes, fast enough, no roundabout, and
    no predecessor with >= 2 car lanes."""
    starts = []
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
    return starts


def _multilane_chains(
    starts: list[sumolib.net.edge.Edge], rb_edges: set[str], min_length_m: float, min_speed_mps: float
) -> list[tuple[float, list[str]]]:
    """(-length, edge ids) of the chains from `starts` (straight on through >= 2-lane edges, up to
    900 m), at least min_length_m long and sharing no edge with an earlier chain."""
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
    return segs


def _multilane_locations(
    net: sumolib.net.Net, network: str, chain: list[str], min_length_m: float
) -> list[Location]:
    """The two lane-change locations of one chain (module docstring), [] where it does not fit:
    signals on the route, too short once trimmed to MAX_ROUTE_M, fewer than 2 car lanes."""
    out: list[Location] = []
    route = list(chain)
    if not route_signals_ok(net, route):
        return []
    offs = offsets(net, route)
    total = total_length(net, route)
    # trim to at most ~MAX_ROUTE_M of driving
    while len(route) > 1 and total - offs[1] >= min_length_m and total > MAX_ROUTE_M:
        route = route[1:]
        offs = offsets(net, route)
        total = total_length(net, route)
    depart = max(0.0, min(net.getEdge(route[0]).getLength() - 1.0, total - MAX_ROUTE_M + 20.0))
    if total - depart < min_length_m:
        return []
    first = net.getEdge(route[0])
    lanes = car_lanes(first)
    ego_lane = _first_lane(net, route)
    if ego_lane not in lanes or len(lanes) < 2:
        return []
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
    return out


def find_all(net: sumolib.net.Net, network: str = "") -> list[Location]:
    return (
        find_on_ramps(net, network)
        + find_roundabouts(net, network)
        + find_intersections(net, network)
        + find_multilane_segments(net, network)
    )
