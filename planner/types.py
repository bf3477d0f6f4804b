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
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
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
    # internal lanes included, starting some metres behind the ego and reaching past the horizon;
    # the runner smooths the lane polygons' joints (docs/design/reference-path-smoothing.md).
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


# The keys of PlanResult.stats a graph search fills (planner.variants); other planners may set
# any of them, or none (the runner records NaN for a missing figure).
SEARCH_STATS: tuple[str, ...] = (
    "nodes_expanded",
    "nodes_generated",
    "cost",
    *(f"cost_{f}" for f in ("following", "courtesy", "velocity", "acceleration", "jerk", "lane_change")),
    "runtime_ms",
)


def search_stats(
    cost: float,
    terms: CostTerms,
    nodes_expanded: int,
    nodes_generated: int,
    runtime_ms: float,
    extras: Mapping[str, float] | None = None,
) -> dict[str, float]:
    """PlanResult.stats of a search: the keys of SEARCH_STATS (cost terms as cost_<term>), then
    `extras`."""
    out = {"nodes_expanded": float(nodes_expanded), "nodes_generated": float(nodes_generated), "cost": float(cost)}
    out.update({f"cost_{f.name}": float(getattr(terms, f.name)) for f in fields(CostTerms)})
    out["runtime_ms"] = float(runtime_ms)
    out.update(extras or {})
    return out


@dataclass(frozen=True, eq=False)
class PlanResult:
    """What `Planner.plan` returns: the trajectory to drive, whether it is a fallback (and why),
    and `stats`, the figures a report shows (every key optional; planner.api documents them).

    The properties below read the search's figures from `stats` (NaN where a planner did not
    set them); `cost_terms` rebuilds the CostTerms (0 for a missing term)."""

    trajectory: Trajectory
    fallback: bool = False
    reason: str = ""  # why a fallback was used, or "" when the planner succeeded
    stats: Mapping[str, float] = field(default_factory=dict)
    behavior: tuple[BehaviorState, ...] = ()  # the behaviour states of a graph search, if any

    def _stat(self, key: str) -> float:
        return float(self.stats.get(key, math.nan))

    @property
    def cost(self) -> float:
        return self._stat("cost")

    @property
    def nodes_expanded(self) -> float:
        return self._stat("nodes_expanded")

    @property
    def nodes_generated(self) -> float:
        return self._stat("nodes_generated")

    @property
    def runtime_ms(self) -> float:
        return self._stat("runtime_ms")

    @property
    def cost_terms(self) -> CostTerms:
        return CostTerms(**{f.name: float(self.stats.get(f"cost_{f.name}", 0.0)) for f in fields(CostTerms)})

    @property
    def extras(self) -> dict[str, float]:
        """The stats beyond SEARCH_STATS (e.g. the fallback's figures)."""
        return {k: float(v) for k, v in self.stats.items() if k not in SEARCH_STATS}


@dataclass(frozen=True)
class ScenarioInfo:
    """The static data of one run, given to `Planner.reset` before its first cycle."""

    scenario: str  # the run's name (runs.csv `scenario`)
    route: tuple[str, ...]  # the ego's route: SUMO edge ids in driving order
    desired_speed_mps: float
    planning_period_s: float  # time between two plan() calls [s]
    # wall-clock budget of one plan() call [ms]; the runner measures plan() but does not cut it
    # off (closed-loop runs must not depend on the machine's load)
    time_budget_ms: float
    network: str = ""  # the SUMO .net.xml(.gz) file, for planners that read the map themselves
    seed: int = 0  # the run's seed: a planner that draws random numbers seeds them from it
    duration_s: float = math.inf  # the run ends at the latest after this long [s]


class Planner(Protocol):
    """What the runner drives the ego with (planner.api): `reset` once per run, then `plan`
    every planning period. `plan` should not raise: a planner that cannot plan returns a
    fallback trajectory with fallback=True and the reason."""

    def reset(self, info: ScenarioInfo) -> None: ...

    def plan(self, obs: Observation) -> PlanResult: ...
