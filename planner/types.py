"""The planner's inputs and outputs: frozen, typed, SUMO-free.

Conventions used everywhere in the project:
- Cartesian frame is the SUMO network frame: x east, y north, metres.
- Headings are radians, mathematical convention (0 = +x, counter-clockwise positive).
  The runner converts SUMO's navigational degrees (0 = north, clockwise) at the boundary.
- A vehicle's (x, y) is the centre of its FRONT BUMPER (SUMO's convention); its box extends
  `length_m` backwards along the heading.
- Path coordinates (s, d) are Frenet coordinates along `Observation.reference_path`:
  s along the polyline from its first vertex, d positive to the left.
- Lane offsets are relative to the ego's reference lane at planning time: 0 is the reference
  lane, +1 the first lane to its left, -1 the first lane to its right.
- Times are seconds relative to the observation (t = 0 is now).

The runner builds one `Observation` per planning cycle; `Planner.plan(obs)` returns one
`PlanResult`. Nothing here knows SUMO ids except as opaque strings for reporting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


@dataclass(frozen=True, eq=False)
class Polyline:
    """A 2-D polyline, vertices in driving order (metres)."""

    x: np.ndarray
    y: np.ndarray

    def __post_init__(self) -> None:
        if len(self.x) != len(self.y) or len(self.x) < 2:
            raise ValueError(f"Polyline needs >= 2 vertices with equal x/y length, got {len(self.x)}/{len(self.y)}")


@dataclass(frozen=True)
class EgoState:
    """Ego state at planning time (front-bumper reference point)."""

    x_m: float
    y_m: float
    heading_rad: float
    v_mps: float
    a_mps2: float
    length_m: float = 5.0
    width_m: float = 1.8


@dataclass(frozen=True)
class LaneBand:
    """A lane along the reference path, in path coordinates.

    The band exists for s in [s_start_m, s_end_m]; its centre line lies at lateral offset
    `d_center_m` from the reference path. `s_end_m` of the band with offset 0 is where the
    ego's own lane ends (a merge / lane drop): the ego must have left it by then.
    `continues_route` says whether driving in this lane keeps the ego on its route past s_end_m.
    """

    offset: int
    s_start_m: float
    s_end_m: float
    d_center_m: float
    width_m: float
    continues_route: bool = True
    lane_id: str = ""


@dataclass(frozen=True, eq=False)
class Agent:
    """Another vehicle, with the path it will drive along (its route ahead)."""

    id: str
    x_m: float
    y_m: float
    heading_rad: float
    v_mps: float
    a_mps2: float
    length_m: float
    width_m: float
    # Centre line of the lanes it will drive, starting at (about) its front bumper, in driving
    # order, through junction-internal lanes, long enough for the planning horizon.
    path: Polyline
    # True if, where its path crosses or merges into the ego's path, the ego must yield to it
    # (the ego's link is minor, or the agent is already circulating / on the main road).
    ego_must_yield: bool = False
    lane_id: str = ""
    # Distance along `path` from its front bumper to where it will stop: the stop line of a red
    # (or amber, where it can still stop) light it faces; inf if none is on its path.
    stop_m: float = math.inf


@dataclass(frozen=True)
class StopLine:
    """A place on the reference path where the ego must stop (red / amber light, stop sign)."""

    s_m: float
    state: str  # SUMO link state character: 'r', 'y', 'G', 'g', 's', ...
    kind: str = "traffic_light"  # traffic_light | stop_sign

    @property
    def must_stop(self) -> bool:
        return self.state in ("r", "y", "u", "s")


@dataclass(frozen=True)
class JunctionInfo:
    """The next junction on the ego's route in path coordinates and its right of way."""

    s_entry_m: float
    s_exit_m: float
    ego_has_priority: bool
    kind: str = "priority"  # priority | traffic_light | right_before_left | roundabout | ...


@dataclass(frozen=True, eq=False)
class Observation:
    """Everything the planner sees in one planning cycle. Frozen: the planner never mutates it."""

    time_s: float
    ego: EgoState
    # Centre line of the ego's current lane and its continuation along the route, junction-
    # internal lanes included, starting some metres behind the ego and reaching past the horizon.
    reference_path: Polyline
    lanes: tuple[LaneBand, ...]
    agents: tuple[Agent, ...]
    desired_speed_mps: float
    speed_limit_mps: float
    # s where the route ends (goal); None if the path is longer than the route remainder.
    goal_s_m: float | None = None
    stop_lines: tuple[StopLine, ...] = ()
    junctions: tuple[JunctionInfo, ...] = ()
    # The planned trajectory of the previous cycle (optional), timed like every Trajectory from
    # this observation: t = 0 is now, its start lies in the past. The planner prices a change of
    # its first step against it (costs.consistency_cost).
    previous: Trajectory | None = None
    # s intervals (start, end) of the path inside junctions (the internal lanes of every
    # connection, conflicts or not): no lane change may be started there
    no_lane_change: tuple[tuple[float, float], ...] = ()


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A sampled trajectory (front bumper), t relative to the observation time."""

    t_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    heading_rad: np.ndarray
    v_mps: np.ndarray
    a_mps2: np.ndarray
    kappa_1pm: np.ndarray
    s_m: np.ndarray
    d_m: np.ndarray
    lane_offset: np.ndarray  # int, relative lane index (see module docstring)

    def __len__(self) -> int:
        return len(self.t_s)


@dataclass(frozen=True)
class BehaviorState:
    """One node of the optimal behavior trajectory: x_k = [s, d, theta, kappa, v, a] at t."""

    t_s: float
    s_m: float
    d_m: float
    theta_rad: float
    kappa_1pm: float
    v_mps: float
    a_mps2: float
    lane_offset: int
    action: str  # e.g. "a=+1", "idm", "v_d", "v_0", "lc_left a=0"


@dataclass(frozen=True)
class CostTerms:
    """The six cost terms of J (already weighted), summed over the behavior trajectory."""

    following: float = 0.0
    courtesy: float = 0.0
    velocity: float = 0.0
    acceleration: float = 0.0
    jerk: float = 0.0
    lane_change: float = 0.0

    @property
    def total(self) -> float:
        return self.following + self.courtesy + self.velocity + self.acceleration + self.jerk + self.lane_change


@dataclass(frozen=True, eq=False)
class PlanResult:
    trajectory: Trajectory
    behavior: tuple[BehaviorState, ...]
    cost: float
    cost_terms: CostTerms
    nodes_expanded: int
    nodes_generated: int
    runtime_ms: float
    fallback: bool
    reason: str = ""  # why a fallback was used, or "" when the search succeeded
    extras: dict[str, float] = field(default_factory=dict)


class Planner(Protocol):
    name: str

    def plan(self, obs: Observation) -> PlanResult: ...
