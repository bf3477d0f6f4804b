"""What the ego touches and how close it is, each simulation step: the box check against every
vehicle near it (`geometric_hits`, filtered by shared junction nodes and a margin:
docs/design/box-check.md), whether a stop has a reason (`wait_excused`), and the time to
collision with its leader (`ttc_to_leader`). Through `runner.sim.sumo.SumoSim` only."""

from __future__ import annotations

import math

import numpy as np

from runner.eval.metrics import STAND_SPEED_MPS
from runner.sim.collisions import Box, box_from_front, boxes_overlap, can_meet
from runner.sim.sumo import EGO_ID, SumoError, SumoSim, VehicleState

__all__ = [
    "EXCUSE_RANGE_M",
    "GEOMETRIC_MARGIN_M",
    "LEADER_RANGE_M",
    "geometric_hits",
    "ttc_to_leader",
    "vehicle_junctions",
    "wait_excused",
]

LEADER_RANGE_M = 150.0  # ttc_to_leader looks this far ahead [m]
# The oriented-box check ignores overlaps shallower than this on each side (see geometric_hits).
GEOMETRIC_MARGIN_M = 0.1


def _box(v: VehicleState, margin_m: float) -> Box:
    b = box_from_front(v.x_m, v.y_m, v.heading_rad, v.length_m, v.width_m)
    return Box(
        b.cx, b.cy, b.heading_rad, max(0.1, b.length_m - 2 * margin_m), max(0.1, b.width_m - 2 * margin_m)
    )


def vehicle_junctions(sim: SumoSim, v: VehicleState) -> frozenset[str] | None:
    """The junction nodes a vehicle's box touches (None if unknown: the check then counts it).

    The nodes of its current edge ({from, to}, or {junction} on an internal lane) plus, when its
    rear reaches back past the start of its lane (lane position < length), the nodes of the
    normal route edge before (short edges inside junction clusters).
    """
    if not v.road_id:
        return None
    try:
        nodes = sim.edge_junctions(v.road_id)
        if v.lane_pos_m < v.length_m:
            route = sim.route(v.id)
            # on an internal lane the route index is still the edge just left
            prev = v.route_index if v.road_id.startswith(":") else v.route_index - 1
            if 0 <= prev < len(route) and route[prev] != v.road_id:
                nodes = nodes | sim.edge_junctions(route[prev])
    except SumoError:
        return None
    return nodes


def geometric_hits(sim: SumoSim, ego: VehicleState, margin_m: float = GEOMETRIC_MARGIN_M) -> list[str]:
    """Vehicles whose oriented box overlaps the ego's (front bumper -> box centre), all of them.

    Two filters keep drawing artefacts out (the measurements: docs/design/box-check.md):
    - topology (runner.sim.collisions.can_meet): an overlap counts only if the two positions share a
      junction node (`vehicle_junctions`): roads crossing at different levels share none, and
      overlap in plan view where one passes over the other.
    - margin: each box is shrunk by `margin_m` on every side first (an overlap must be about
      2 * margin_m deep): vehicles side by side on adjacent lanes are drawn a few cm into each
      other where the lane shape kinks, and a real crash penetrates far more within one 0.1 s
      step. A real conflict shallower than that is left to SUMO's check.
    """
    ids, xy = sim.positions()
    if not ids:
        return []
    reach = ego.length_m + 20.0  # longer than any passenger car / truck half-diagonal sum
    near = np.nonzero((xy[:, 0] - ego.x_m) ** 2 + (xy[:, 1] - ego.y_m) ** 2 <= reach * reach)[0]
    eb = _box(ego, margin_m)
    ego_nodes: list[frozenset[str] | None] = []  # computed on the first overlap only
    hits = []
    for j in near:
        vid = ids[int(j)]
        if vid == EGO_ID:
            continue
        other = sim.vehicle(vid)
        if not boxes_overlap(eb, _box(other, margin_m)):
            continue
        if not ego_nodes:
            ego_nodes.append(vehicle_junctions(sim, ego))
        if can_meet(ego_nodes[0], vehicle_junctions(sim, other)):
            hits.append(vid)
    return hits


# wait_excused: how far ahead a standing leader, a red / amber light or a stop sign excuses a stop [m]
EXCUSE_RANGE_M = 30.0


def wait_excused(sim: SumoSim, ego: VehicleState) -> int:
    """1 if the ego stands (v < STAND_SPEED_MPS) and has a reason to: a standing leader within
    EXCUSE_RANGE_M in its lane, or a red / amber light or a stop sign that close ahead (the
    trace column wait_excused; stand_s counts the stops without one). 0 when it moves."""
    if ego.v_mps >= STAND_SPEED_MPS:
        return 0
    lead = sim.leader(EGO_ID, EXCUSE_RANGE_M)
    if lead is not None and sim.has_vehicle(lead.id) and sim.vehicle(lead.id).v_mps < STAND_SPEED_MPS:
        return 1
    tls = sim.next_tls(EGO_ID)
    if tls and tls[0].distance_m <= EXCUSE_RANGE_M and tls[0].state in "rRyYu":
        return 1
    links = sim.next_links(EGO_ID)
    if links and links[0].state == "s" and not ego.lane_id.startswith(":"):
        return int(sim.lane_length(ego.lane_id) - ego.lane_pos_m <= EXCUSE_RANGE_M)
    return 0


def ttc_to_leader(sim: SumoSim, ego: VehicleState) -> float:
    lead = sim.leader(EGO_ID, LEADER_RANGE_M)
    if lead is None or not sim.has_vehicle(lead.id):
        return math.inf
    closing = ego.v_mps - sim.vehicle(lead.id).v_mps
    if lead.gap_m <= 0.0:
        return 0.0
    return lead.gap_m / closing if closing > 1e-6 else math.inf
