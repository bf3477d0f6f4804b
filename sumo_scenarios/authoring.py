"""`gbmp scenarios new DIR --net X.net.xml [--from EDGE --to EDGE] [--category C]`.

Writes `DIR/scenario.toml`, a valid format-1 manifest template with a comment on every key:
the network path relative to DIR, and an ego route that is either the shortest passenger-car
route from --from to --to, or (without them) a route of about `AUTO_ROUTE_M` found in the network
automatically. A `*.rou.xml` already in DIR becomes the `routes` key. The walk-through is in
sumo_scenarios/README.md.
"""

from __future__ import annotations

import argparse
import heapq
import math
import os
import re
from pathlib import Path

import sumolib

from sumo_scenarios.errors import InputError
from sumo_scenarios.manifest import CATEGORIES, MANIFEST_NAME, validate_manifest
from sumo_scenarios.network import PASSENGER, edge_problem, load_network, route_length_m, shortest_route

AUTO_ROUTE_M = 500.0  # long enough for an interaction, short enough for a slow planner
MIN_AUTO_SPEED_MPS = 8.3


def _car_succs(edge: sumolib.net.edge.Edge) -> list[sumolib.net.edge.Edge]:
    return sorted(
        (
            e
            for e in edge.getAllowedOutgoing(PASSENGER)
            if e.getFunction() == ""
            and not (e.getToNode() is edge.getFromNode() and e.getFromNode() is edge.getToNode())
        ),
        key=lambda e: e.getID(),
    )


def auto_route(net: sumolib.net.Net, target_m: float = AUTO_ROUTE_M) -> tuple[str, ...] | None:
    """A deterministic car route of about `target_m` (or the longest found if the network is smaller).

    Dijkstra (by length, ties by edge id) over car edges with a speed limit >= 30 km/h (all car
    edges if there are none), from each edge without a predecessor there (all if none), at most
    40 starts; the route whose length is closest to target_m wins, ties by the smaller start id.
    """
    edges = sorted(
        (e for e in net.getEdges() if e.getFunction() == "" and e.allows(PASSENGER)), key=lambda e: e.getID()
    )
    if not edges:
        return None
    # prefer real roads over tracks and living streets (>= 30 km/h) where the network has them
    fast = {e.getID() for e in edges if e.getSpeed() >= MIN_AUTO_SPEED_MPS}
    if fast:
        edges = [e for e in edges if e.getID() in fast]
    allowed = {e.getID() for e in edges}
    has_pred = {s.getID() for e in edges for s in _car_succs(e) if s.getID() in allowed}
    starts = [e for e in edges if e.getID() not in has_pred] or edges
    best: tuple[float, str, tuple[str, ...]] | None = None
    for start in starts[:40]:
        dist = {start.getID(): start.getLength()}
        prev: dict[str, str] = {}
        heap = [(start.getLength(), start.getID(), start)]
        while heap:
            d, eid, e = heapq.heappop(heap)
            if d > dist.get(eid, math.inf) or d > 2 * target_m:
                continue
            for s in _car_succs(e):
                if s.getID() not in allowed:
                    continue
                nd = d + s.getLength()
                if nd < dist.get(s.getID(), math.inf):
                    dist[s.getID()] = nd
                    prev[s.getID()] = eid
                    heapq.heappush(heap, (nd, s.getID(), s))
        end = min(dist, key=lambda k: (abs(dist[k] - target_m), k))
        path = [end]
        while path[-1] in prev:
            path.append(prev[path[-1]])
        route = tuple(reversed(path))
        cand = (abs(dist[end] - target_m), start.getID(), route)
        if best is None or cand[:2] < best[:2]:
            best = cand
    return best[2] if best else None


def _toml_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def template(
    name: str,
    category: str,
    network_rel: str,
    routes_rel: str | None,
    route: tuple[str, ...],
    length_m: float,
    depart_lane: int,
    desired_mps: float,
) -> str:
    duration = max(30.0, 5.0 * math.ceil((length_m / max(0.5 * desired_mps, 1.0) + 10.0) / 5.0))
    routes_line = (
        f"routes = {_toml_str(routes_rel)}"
        if routes_rel
        else '# routes = "traffic.rou.xml"   # add once you saved traffic from netedit\'s demand mode'
    )
    edges = ",\n    ".join(_toml_str(e) for e in route)
    return f"""# Scenario manifest, format 1 (keys: docs/formats.md; authoring: sumo_scenarios/README.md).
# Written by `gbmp scenarios new`; edit it, then check it with `gbmp scenarios validate {name}`.
# Paths are relative to this file.

format = 1                     # manifest format version; must be 1
name = {_toml_str(name)}{" " * max(1, 24 - len(name))}# used in file names and runs.csv: letters, digits, _ . -
category = {_toml_str(category)}{" " * max(1, 20 - len(category))}# lane_change | on_ramp | roundabout | intersection
location = ""                  # free text shown by `gbmp scenarios list`, e.g. "B96 on-ramp, northbound"
network = {_toml_str(network_rel)}   # SUMO .net.xml or .net.xml.gz (netedit: File > Save Network)
{routes_line}
duration_s = {duration:.1f}            # the run ends at the goal (end of the ego route), a collision, or this time
seed = 1                       # default seed; suites and `gbmp run --seed` override it

[ego]
# SUMO edge ids in driving order (netedit shows an edge's id when you click it in inspect mode).
# Computed route: {length_m:.0f} m.
route = [
    {edges},
]
depart_lane = {depart_lane}                # lane index on route[0], 0 = rightmost
depart_pos_m = 0.0             # metres from the start of route[0] (<= its length)
depart_speed_mps = {min(10.0, desired_mps):.1f}        # speed at insertion
desired_speed_mps = {desired_mps:.1f}       # the planner's target speed (v_d)

[traffic]                      # optional: delete the table for traffic from `routes` only
vehicles_per_hour = 0          # generated background traffic over the scenario's edges
random_accel_mps2 = 1.0        # every other vehicle draws a uniform acceleration in [-x, x] each step
"""


def _name_from(folder: Path) -> str:
    name = re.sub(r"[^A-Za-z0-9_.\-]", "_", folder.resolve().name).lstrip("_.-")
    return name or "scenario"


def new_scenario(
    folder: str | Path,
    net_file: str | Path,
    from_edge: str | None = None,
    to_edge: str | None = None,
    category: str = "lane_change",
) -> Path:
    """Write `folder/scenario.toml`; returns its path. InputError for anything that cannot work."""
    folder = Path(folder)
    net_path = Path(net_file)
    if category not in CATEGORIES:
        raise InputError(None, "--category", f"expected one of {', '.join(CATEGORIES)}, got '{category}'")
    if (from_edge is None) != (to_edge is None):
        raise InputError(None, "--from" if from_edge is None else "--to", "give --from and --to together")
    net = load_network(net_path)  # InputError naming the file when missing / corrupt / empty
    if from_edge is not None and to_edge is not None:
        for key, eid in (("--from", from_edge), ("--to", to_edge)):
            msg = edge_problem(net, eid)
            if msg is not None:
                raise InputError(net_path, key, msg)
        route = shortest_route(net, from_edge, to_edge)
        if route is None:
            raise InputError(net_path, "--to", f"no passenger-car route from '{from_edge}' to '{to_edge}'")
    else:
        route = auto_route(net)
        if route is None:
            raise InputError(net_path, None, "the network has no edge that passenger cars may use")
    manifest = folder / MANIFEST_NAME
    if manifest.exists():
        raise InputError(manifest, None, "already exists; edit it, or remove it to write a new template")
    folder.mkdir(parents=True, exist_ok=True)
    routes = sorted(p.name for p in folder.glob("*.rou.xml"))
    first = net.getEdge(route[0])
    lanes = [ln.getIndex() for ln in first.getLanes() if ln.allows(PASSENGER)]
    speeds = sorted(net.getEdge(e).getSpeed() for e in route)
    desired = round(min(speeds[len(speeds) // 2], 33.0), 1)
    text = template(
        _name_from(folder),
        category,
        os.path.relpath(net_path.resolve(), folder.resolve()),
        routes[0] if routes else None,
        route,
        route_length_m(net, route),
        lanes[0],
        desired,
    )
    manifest.write_text(text, encoding="utf-8")
    problems = validate_manifest(manifest)
    if problems:  # a template we wrote must validate; say what is wrong rather than leave a bad file
        manifest.unlink()
        raise problems[0].to_error()
    return manifest


def cmd_new(args: argparse.Namespace) -> int:
    manifest = new_scenario(args.dir, args.net, args.from_edge, args.to_edge, args.category)
    print(f"wrote {manifest}; edit it, then: gbmp scenarios validate {manifest.parent}")
    return 0
