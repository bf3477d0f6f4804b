"""Constructed Observations for planner tests (no SUMO): roads, vehicles, lights, crossings.

Public and kept stable for other tests:
    Road                                              reference path + lane bands (+ frame)
    straight_road(length_m=800, lanes_left=0, lanes_right=0, lane_width_m=3.5, start_m=-50)
    curved_road(radius_m=100, arc_deg=180, lanes_left=0, lanes_right=0, lane_width_m=3.5, lead_m=50,
                tail_m=300, right=False)
    vehicle(road, id, s_m, lane=0, v_mps=10, a_mps2=0, length_m=5, width_m=1.8, ego_must_yield=False)
    crossing_vehicle(road, id, s_cross_m, dist_m, v_mps, from_right=True, ego_must_yield=True, ...)
    red_light(road, s_m, state="r")                  a StopLine at the factory s_m
    observation(road, ego_s_m=0, ego_v_mps=10, ego_a_mps2=0, ego_lane=0, agents=(), desired_speed_mps=15,
                speed_limit_mps=None, stop_lines=(), goal_s_m=None, ego_length_m=5, ego_width_m=1.8)
Positions are the FRONT bumper at path coordinate s_m (types.py convention); lane offsets
count from the reference lane (0), +1 to the left. The factory's s = 0 lies -start_m (straight)
or lead_m (curved) metres after the path's first vertex (the path starts behind the ego);
Road.s(s_m) converts to path coordinates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.frenet import FrenetFrame
from planner.types import Agent, EgoState, LaneBand, Observation, Polyline, StopLine

__all__ = ["Road", "crossing_vehicle", "curved_road", "observation", "red_light", "straight_road", "vehicle"]


@dataclass(frozen=True, eq=False)
class Road:
    path: Polyline
    lanes: tuple[LaneBand, ...]
    frame: FrenetFrame
    lane_width_m: float
    s_offset_m: float  # path coordinate of the factory's s = 0

    def s(self, s_m: float) -> float:
        return s_m + self.s_offset_m


def _bands(lanes_left: int, lanes_right: int, w: float, length: float) -> tuple[LaneBand, ...]:
    return tuple(
        LaneBand(offset=o, s_start_m=0.0, s_end_m=length, d_center_m=o * w, width_m=w, lane_id=f"lane{o}")
        for o in range(-lanes_right, lanes_left + 1)
    )


def straight_road(
    length_m: float = 800.0,
    lanes_left: int = 0,
    lanes_right: int = 0,
    lane_width_m: float = 3.5,
    start_m: float = -50.0,
) -> Road:
    """Straight road along +x; the reference lane's centre is y = 0; s = 0 at x = 0."""
    x = np.linspace(start_m, length_m, int((length_m - start_m) / 10.0) + 1)
    path = Polyline(x, np.zeros_like(x))
    frame = FrenetFrame(path)
    return Road(
        path, _bands(lanes_left, lanes_right, lane_width_m, frame.length), frame, lane_width_m, -start_m
    )


def curved_road(
    radius_m: float = 100.0,
    arc_deg: float = 180.0,
    lanes_left: int = 0,
    lanes_right: int = 0,
    lane_width_m: float = 3.5,
    lead_m: float = 50.0,
    tail_m: float = 300.0,
    right: bool = False,
) -> Road:
    """A straight lead-in of lead_m, a left (right: a right) arc of radius_m over arc_deg, a
    straight tail."""
    xs = list(np.linspace(-lead_m, 0.0, int(lead_m / 5.0) + 1))
    ys = [0.0] * len(xs)
    n = max(8, int(radius_m * math.radians(arc_deg) / 2.0))
    for i in range(1, n + 1):
        ph = math.radians(arc_deg) * i / n
        xs.append(radius_m * math.sin(ph))
        ys.append(radius_m * (1.0 - math.cos(ph)))
    ph = math.radians(arc_deg)
    for _ in range(int(tail_m / 10.0)):
        xs.append(xs[-1] + 10.0 * math.cos(ph))
        ys.append(ys[-1] + 10.0 * math.sin(ph))
    path = Polyline(np.array(xs), -np.array(ys) if right else np.array(ys))
    frame = FrenetFrame(path)
    return Road(
        path, _bands(lanes_left, lanes_right, lane_width_m, frame.length), frame, lane_width_m, lead_m
    )


def _lane_path(road: Road, s_from: float, d: float, length: float = 400.0) -> Polyline:
    ss = np.arange(s_from, min(s_from + length, road.frame.length + 100.0), 2.0)
    if len(ss) < 2:
        ss = np.array([s_from, s_from + 2.0])
    x, y = road.frame.to_cartesian_many(ss, d)
    return Polyline(np.asarray(x), np.asarray(y))


def vehicle(
    road: Road,
    id: str,
    s_m: float,
    lane: int = 0,
    v_mps: float = 10.0,
    a_mps2: float = 0.0,
    length_m: float = 5.0,
    width_m: float = 1.8,
    ego_must_yield: bool = False,
) -> Agent:
    """A vehicle driving along lane `lane`, front bumper at s_m."""
    s = road.s(s_m)
    d = lane * road.lane_width_m
    x, y = road.frame.to_cartesian(s, d)
    return Agent(
        id=id,
        x_m=x,
        y_m=y,
        heading_rad=road.frame.heading(s),
        v_mps=v_mps,
        a_mps2=a_mps2,
        length_m=length_m,
        width_m=width_m,
        path=_lane_path(road, s, d),
        ego_must_yield=ego_must_yield,
    )


def crossing_vehicle(
    road: Road,
    id: str,
    s_cross_m: float,
    dist_m: float,
    v_mps: float,
    from_right: bool = True,
    ego_must_yield: bool = True,
    length_m: float = 5.0,
    width_m: float = 1.8,
) -> Agent:
    """A vehicle crossing the reference path perpendicularly at s_cross_m, its front dist_m
    before the path's centre line, driving straight on."""
    s = road.s(s_cross_m)
    cx, cy = road.frame.to_cartesian(s, 0.0)
    hd = road.frame.heading(s) + (math.pi / 2.0 if from_right else -math.pi / 2.0)
    ux, uy = math.cos(hd), math.sin(hd)
    x0, y0 = cx - dist_m * ux, cy - dist_m * uy
    u = np.array([0.0, dist_m + 200.0])
    path = Polyline(x0 + u * ux, y0 + u * uy)
    return Agent(
        id=id,
        x_m=x0,
        y_m=y0,
        heading_rad=hd,
        v_mps=v_mps,
        a_mps2=0.0,
        length_m=length_m,
        width_m=width_m,
        path=path,
        ego_must_yield=ego_must_yield,
    )


def red_light(road: Road, s_m: float, state: str = "r") -> StopLine:
    return StopLine(s_m=road.s(s_m), state=state)


def observation(
    road: Road,
    ego_s_m: float = 0.0,
    ego_v_mps: float = 10.0,
    ego_a_mps2: float = 0.0,
    ego_lane: int = 0,
    agents=(),
    desired_speed_mps: float = 15.0,
    speed_limit_mps: float | None = None,
    stop_lines=(),
    goal_s_m: float | None = None,
    ego_length_m: float = 5.0,
    ego_width_m: float = 1.8,
) -> Observation:
    """An Observation on `road` with the ego at (ego_s_m, lane ego_lane)."""
    s = road.s(ego_s_m)
    x, y = road.frame.to_cartesian(s, ego_lane * road.lane_width_m)
    ego = EgoState(
        x_m=x,
        y_m=y,
        heading_rad=road.frame.heading(s),
        v_mps=ego_v_mps,
        a_mps2=ego_a_mps2,
        length_m=ego_length_m,
        width_m=ego_width_m,
    )
    return Observation(
        time_s=0.0,
        ego=ego,
        reference_path=road.path,
        lanes=road.lanes,
        agents=tuple(agents),
        desired_speed_mps=desired_speed_mps,
        speed_limit_mps=speed_limit_mps if speed_limit_mps is not None else max(desired_speed_mps, 1.0) + 5.0,
        goal_s_m=None if goal_s_m is None else road.s(goal_s_m),
        stop_lines=tuple(stop_lines),
    )
