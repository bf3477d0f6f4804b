"""Generated background traffic for a scenario's `[traffic]` table, as a SUMO .rou.xml.

Deterministic for a seed (numpy Generator seeded with [seed, 1]; every loop runs over sorted
ids) and independent of SUMO (sumolib reads the network). What it writes:

1. The area: every passenger edge with a shape point within `area_radius_m` of the ego route.
2. Routes through the area: from each area entry edge (no incoming edge inside the area) a
   Dijkstra over the area's edges (length cost, ties broken by edge id) to every area exit edge
   (no outgoing edge inside the area). Routes that share an edge or a junction with the ego
   route are kept (at most `max_routes`, the shortest first); only if none does, all are.
   The ego route itself is one more route.
3. Demand: `vehicles_per_hour * scale` is the total inflow. Departures are a Poisson process
   over `duration_s`; each vehicle takes the ego route with probability `ego_route_share`,
   otherwise one of the other routes (uniformly). They enter at the start of their first edge.
4. An initial population at t = 0, so that traffic interacts with the ego from the start:
   along each lane of the area edges used by the routes, vehicles spaced by the density of the
   demand (3600 * v / q per lane, clamped to [min_spacing_m, max_spacing_m], jittered), on a
   route suffix that continues from that lane; none within `ego_clearance_m` of the ego's
   depart position on its lane (`side_clearance_m` on the other lanes of that edge).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from sumo_scenarios.network import load_network
from sumo_scenarios.routes import BACKGROUND_ROUTE_PREFIX, BACKGROUND_TYPE_ID, BACKGROUND_VEHICLE_PREFIX

PASSENGER = "passenger"
VTYPE_ID = BACKGROUND_TYPE_ID
INSERT_AFTER_EGO_S = 0.1


@dataclass(frozen=True)
class TrafficParams:
    area_radius_m: float = 300.0
    ego_route_share: float = 0.4
    max_routes: int = 40
    min_spacing_m: float = 25.0
    max_spacing_m: float = 250.0
    ego_clearance_m: float = 30.0
    side_clearance_m: float = 10.0
    length_m: float = 5.0
    width_m: float = 1.8
    sigma: float = 0.5  # Krauss driver imperfection
    speed_dev: float = 0.1


@dataclass(frozen=True)
class BackgroundVehicle:
    id: str
    depart_s: float
    route: tuple[str, ...]
    depart_lane: str  # "best" or a lane index
    depart_pos: str  # "base" or metres


@dataclass(frozen=True)
class TrafficPlan:
    area_edges: tuple[str, ...]
    routes: tuple[tuple[str, ...], ...]  # routes[0] is the ego route
    vehicles: tuple[BackgroundVehicle, ...]


def _passenger_edges(net: Any) -> list[Any]:
    return sorted(
        (e for e in net.getEdges() if e.getFunction() != "internal" and e.allows(PASSENGER)),
        key=lambda e: e.getID(),
    )


def _sample(shape: list[tuple[float, float]], step_m: float) -> np.ndarray:
    pts = np.asarray(shape, dtype=float)[:, :2]
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:], strict=False):
        n = max(1, int(math.ceil(float(np.hypot(*(b - a))) / step_m)))
        out.append(a + (b - a) * (np.arange(1, n + 1)[:, None] / n))
    return np.concatenate(out)


def area_edges(net: Any, ego_route: tuple[str, ...], radius_m: float) -> list[Any]:
    ego_pts = np.concatenate([_sample(net.getEdge(e).getShape(), 10.0) for e in ego_route])
    lo, hi = ego_pts.min(axis=0) - radius_m, ego_pts.max(axis=0) + radius_m
    out = []
    for e in _passenger_edges(net):
        shape = e.getShape()
        # the samples lie between the shape's points: an edge whose shape's bounding box is more
        # than 1 m (far above rounding) outside the box has none in it (skips most of a network)
        xy = np.asarray(shape, dtype=float)[:, :2]
        if (xy.min(axis=0) > hi + 1.0).any() or (xy.max(axis=0) < lo - 1.0).any():
            continue
        pts = _sample(shape, 20.0)
        box = (pts >= lo).all(axis=1) & (pts <= hi).all(axis=1)
        if not box.any():
            continue
        p = pts[box]
        d2 = ((p[:, None, :] - ego_pts[None, :, :]) ** 2).sum(axis=2)
        if float(d2.min()) <= radius_m * radius_m:
            out.append(e)
    return out


def _passenger_successors(edge: Any) -> list[Any]:
    """Edges reachable from `edge` by a connection whose both lanes allow passenger cars
    (an edge-level successor may be reachable only over a bicycle or bus lane)."""
    out = []
    for to_edge, conns in edge.getOutgoing().items():
        if any(c.getFromLane().allows(PASSENGER) and c.getToLane().allows(PASSENGER) for c in conns):
            out.append(to_edge)
    return out


def _routes_through(area: list[Any], ego_route: tuple[str, ...], max_routes: int) -> list[tuple[str, ...]]:
    ids = {e.getID() for e in area}
    succ = {e.getID(): sorted(o.getID() for o in _passenger_successors(e) if o.getID() in ids) for e in area}
    has_pred = {o for outs in succ.values() for o in outs}
    length = {e.getID(): float(e.getLength()) for e in area}
    entries = sorted(i for i in ids if i not in has_pred)
    exits = {i for i in ids if not succ[i]}
    ego_edges = set(ego_route)
    ego_nodes = {e.getToNode().getID() for e in area if e.getID() in ego_edges}
    ego_nodes |= {e.getFromNode().getID() for e in area if e.getID() in ego_edges}
    node_of = {e.getID(): (e.getFromNode().getID(), e.getToNode().getID()) for e in area}
    found: list[tuple[float, tuple[str, ...]]] = []
    for src in entries:
        dist = {src: length[src]}
        prev: dict[str, str] = {}
        heap = [(length[src], src)]
        while heap:
            d, u = heapq.heappop(heap)
            if d > dist[u]:
                continue
            for w in succ[u]:
                nd = d + length[w]
                if nd < dist.get(w, math.inf) - 1e-9:
                    dist[w], prev[w] = nd, u
                    heapq.heappush(heap, (nd, w))
        for dst in sorted(exits & dist.keys()):
            path = [dst]
            while path[-1] != src:
                path.append(prev[path[-1]])
            found.append((dist[dst], tuple(reversed(path))))

    def interacts(r: tuple[str, ...]) -> bool:
        return bool(ego_edges.intersection(r)) or any(n in ego_nodes for e in r for n in node_of[e])

    keep = [x for x in found if interacts(x[1]) and x[1] != tuple(ego_route)]
    if not keep:
        keep = found
    keep.sort(key=lambda x: (x[0], x[1]))
    return [r for _, r in keep[:max_routes]]


def plan_traffic(
    scenario: Any, seed: int, scale: float = 1.0, params: TrafficParams = TrafficParams()
) -> TrafficPlan:
    """The background vehicles for a scenario with `[traffic]` (see the module docstring)."""
    if scenario.traffic is None:
        return TrafficPlan((), (), ())
    net = load_network(scenario.network, with_internal=True)
    ego_route = tuple(scenario.ego.route)
    rng = np.random.default_rng([int(seed), 1])
    area = area_edges(net, ego_route, params.area_radius_m)
    others = _routes_through(area, ego_route, params.max_routes)
    routes = [ego_route, *others]
    q_vph = float(scenario.traffic.vehicles_per_hour) * float(scale)
    duration = float(scenario.duration_s)
    vehicles: list[tuple[float, tuple[str, ...], str, str]] = []
    # 3. inflow over the run
    n = int(rng.poisson(q_vph * duration / 3600.0)) if q_vph > 0 else 0
    departs = np.sort(rng.uniform(0.0, duration, size=n))
    for t in departs:
        if not others or rng.random() < params.ego_route_share:
            r = ego_route
        else:
            r = others[int(rng.integers(len(others)))]
        vehicles.append((round(float(t), 1), r, "best", "base"))
    # 4. initial population
    on_edge: dict[str, list[tuple[str, ...]]] = {}
    for r in routes:
        for i, e in enumerate(r):
            on_edge.setdefault(e, []).append(r[i:])
    ego_edge, ego_lane, ego_pos = (
        ego_route[0],
        int(scenario.ego.depart_lane),
        float(scenario.ego.depart_pos_m),
    )
    for eid in sorted(on_edge if q_vph > 0 else ()):  # no demand, no initial population
        edge = net.getEdge(eid)
        suffixes = sorted(set(on_edge[eid]))
        for lane in edge.getLanes():
            if not lane.allows(PASSENGER):
                continue
            fits = [
                r
                for r in suffixes
                if len(r) == 1
                or any(
                    c.getToLane().getEdge().getID() == r[1] and c.getToLane().allows(PASSENGER)
                    for c in lane.getOutgoing()
                )
            ]
            if not fits:
                continue
            q_lane = max(q_vph / max(1, len(edge.getLanes())), 1.0)
            v = 0.8 * float(lane.getSpeed())
            spacing = min(max(3600.0 * v / q_lane, params.min_spacing_m), params.max_spacing_m)
            pos = float(rng.uniform(0.0, spacing))
            end = float(lane.getLength()) - 10.0
            while pos < end:
                clear = True
                if eid == ego_edge:
                    gap = params.ego_clearance_m if lane.getIndex() == ego_lane else params.side_clearance_m
                    clear = abs(pos - ego_pos) >= gap
                if clear and pos > 5.0:
                    r = fits[int(rng.integers(len(fits)))]
                    vehicles.append((0.0, r, str(lane.getIndex()), f"{pos:.1f}"))
                pos += spacing * float(rng.uniform(0.7, 1.3))
    # depart no earlier than 0.1 s: SUMO inserts the ego (added at t = 0) first, so generated
    # vehicles never take its depart place
    vehicles = [(max(t, INSERT_AFTER_EGO_S), r, lane, pos) for t, r, lane, pos in vehicles]
    vehicles.sort(key=lambda v: v[0])  # stable: initial population first, in edge/lane order
    out = tuple(
        BackgroundVehicle(f"{BACKGROUND_VEHICLE_PREFIX}{i}", t, r, lane, pos)
        for i, (t, r, lane, pos) in enumerate(vehicles)
    )
    return TrafficPlan(tuple(e.getID() for e in area), tuple(routes), out)


def write_traffic_routes(
    scenario: Any, out_path: Path, seed: int, scale: float = 1.0, params: TrafficParams = TrafficParams()
) -> Path:
    """Write the generated traffic of `scenario` to `out_path` (.rou.xml) and return the path."""
    plan = plan_traffic(scenario, seed, scale, params)
    route_ids: dict[tuple[str, ...], str] = {}
    for r in (*plan.routes, *(v.route for v in plan.vehicles)):
        route_ids.setdefault(r, f"{BACKGROUND_ROUTE_PREFIX}{len(route_ids)}")
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f"<!-- gbmp generated background traffic: scenario {scenario.name}, seed {seed}, scale {scale:g} -->",
        "<routes>",
        f'    <vType id="{VTYPE_ID}" vClass="passenger" length="{params.length_m}" width="{params.width_m}" '
        f'sigma="{params.sigma}" speedDev="{params.speed_dev}"/>',
    ]
    for r, rid in route_ids.items():
        lines.append(f"    <route id={quoteattr(rid)} edges={quoteattr(' '.join(r))}/>")
    for v in plan.vehicles:
        lines.append(
            f'    <vehicle id="{v.id}" type="{VTYPE_ID}" route="{route_ids[v.route]}" '
            f'depart="{v.depart_s:.1f}" departLane="{v.depart_lane}" departPos="{v.depart_pos}" '
            f'departSpeed="max"/>'
        )
    lines.append("</routes>")
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text("\n".join(lines) + "\n")
    return out_path
