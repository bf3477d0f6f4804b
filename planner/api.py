"""The planner API: what a planner receives, what it returns, and when it is called.

Bring your own planner: a class with `reset(info)` and `plan(obs)` (the `Planner` protocol), and
a factory `make(params: Mapping) -> Planner` that `gbmp run/batch --planner MODULE:CALLABLE` (or a
suite's `[[planners]]` table) imports in every worker process. docs/planner-api.md is the guide.

Lifetime (one run): the factory is called once, `reset(ScenarioInfo)` once before the first
cycle, then `plan(Observation)` every `ScenarioInfo.planning_period_s` of simulated time. The
ego drives the returned trajectory (sampled by time, linearly interpolated) until the next cycle.

Input (frozen, SUMO-free; planner/types.py has every field with its unit):
- `ScenarioInfo`: scenario name, the ego's route (SUMO edge ids), desired speed, planning period,
  time budget, the network file, the run's seed, its duration.
- `Observation`: the ego state (front bumper), the reference path (the centre line of the ego's
  lane along its route, through junctions), the lane bands around it in path coordinates, the
  other vehicles with the paths they will drive and whether the ego must yield to them, stop
  lines (signals, stop signs), junctions with the ego's right of way, s intervals where no lane
  change may start, the goal, and the previous cycle's plan.

Output: `PlanResult(trajectory, fallback=False, reason="", stats={...})`.
- `trajectory`: a `Trajectory`, samples of (t, x, y, heading, v, a, kappa, s, d, lane_offset), t
  relative to the observation (t[0] = 0 or earlier, increasing), all arrays of one length >= 1,
  finite; it should cover at least the planning period (past its end the ego keeps its last
  speed and heading).
- `fallback` / `reason`: the planner could not plan normally, and why (runs.csv `fallbacks`).
- `stats`: any figures, str -> float. The runner records these when set (NaN otherwise):
  nodes_expanded, nodes_generated (search effort), cost (the plan's cost; inf: no plan),
  cost_<term> (the cost terms of types.CostTerms), runtime_ms (the planner's own clock;
  runs.csv's runtime is the wall clock the runner measures around plan()).

Time budget: `ScenarioInfo.time_budget_ms` is what one cycle may take in real time; closed-loop
runs do not cut plan() off (a run must not depend on the machine's load), the report shows the
runtimes per cycle.

`check_plan_result` is the runner's check of what plan() returned; a planner's tests can call it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from planner.types import (
    Agent,
    BehaviorState,
    CostTerms,
    EgoState,
    JunctionInfo,
    LaneBand,
    Observation,
    Planner,
    PlanResult,
    Polyline,
    ScenarioInfo,
    StopLine,
    Trajectory,
)

__all__ = [
    "Agent",
    "BehaviorState",
    "CostTerms",
    "EgoState",
    "JunctionInfo",
    "LaneBand",
    "Observation",
    "PlanResult",
    "Planner",
    "Polyline",
    "ScenarioInfo",
    "StopLine",
    "Trajectory",
    "check_plan_result",
    "trajectory_from_arrays",
]

_ARRAYS = ("t_s", "x_m", "y_m", "heading_rad", "v_mps", "a_mps2", "kappa_1pm", "s_m", "d_m", "lane_offset")
_MUST_BE_FINITE = ("t_s", "x_m", "y_m", "heading_rad", "v_mps", "a_mps2")


def check_plan_result(res: Any) -> str | None:
    """Why `res` is not a usable PlanResult (one line), or None if it is.

    Checked: the type, a Trajectory with equal-length arrays of at least one sample, finite
    time, position, heading, speed and acceleration, strictly increasing time, stats a mapping
    of numbers."""
    if not isinstance(res, PlanResult):
        return f"plan() returned {type(res).__name__}, expected a PlanResult"
    traj = res.trajectory
    if not isinstance(traj, Trajectory):
        return f"PlanResult.trajectory is {type(traj).__name__}, expected a Trajectory"
    lengths = {}
    for name in _ARRAYS:
        try:
            lengths[name] = len(np.asarray(getattr(traj, name)).reshape(-1))
        except TypeError:
            return f"Trajectory.{name} is not an array"
    if len(set(lengths.values())) != 1:
        return "Trajectory arrays of different lengths: " + ", ".join(f"{k} {v}" for k, v in lengths.items())
    if lengths["t_s"] == 0:
        return "Trajectory has no samples"
    for name in _MUST_BE_FINITE:
        try:
            x = np.asarray(getattr(traj, name), dtype=float)
        except (TypeError, ValueError):
            return f"Trajectory.{name} is not numeric"
        if not np.isfinite(x).all():
            i = int(np.argmin(np.isfinite(x)))
            return f"Trajectory.{name} is not finite at sample {i} ({x[i]})"
    t = np.asarray(traj.t_s, dtype=float)
    if t.size > 1 and not (np.diff(t) > 0).all():
        return "Trajectory.t_s is not strictly increasing"
    if not isinstance(res.stats, Mapping):
        return f"PlanResult.stats is {type(res.stats).__name__}, expected a mapping str -> float"
    for k, v in res.stats.items():
        if not isinstance(k, str) or isinstance(v, bool) or not isinstance(v, int | float | np.number):
            return f"PlanResult.stats[{k!r}] = {v!r}: expected str keys and float values"
    return None


def trajectory_from_arrays(
    t_s: np.ndarray,
    x_m: np.ndarray,
    y_m: np.ndarray,
    heading_rad: np.ndarray,
    v_mps: np.ndarray,
    a_mps2: np.ndarray | None = None,
    kappa_1pm: np.ndarray | None = None,
    s_m: np.ndarray | None = None,
    d_m: np.ndarray | None = None,
    lane_offset: np.ndarray | None = None,
) -> Trajectory:
    """A Trajectory from the arrays a planner has; the others are filled: a and kappa as finite
    differences of v and heading over the distance driven, s as that distance, d 0, lane 0."""
    t = np.asarray(t_s, dtype=float)
    v = np.asarray(v_mps, dtype=float)
    h = np.asarray(heading_rad, dtype=float)
    x, y = np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float)
    if a_mps2 is None:
        a_mps2 = np.gradient(v, t) if t.size > 1 else np.zeros_like(v)
    dist = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    if kappa_1pm is None:
        dh = np.diff(np.unwrap(h))
        ds = np.diff(dist)
        k = np.where(ds > 1e-6, dh / np.maximum(ds, 1e-6), 0.0)
        kappa_1pm = np.concatenate((k, k[-1:])) if k.size else np.zeros_like(v)
    n = t.size
    return Trajectory(
        t_s=t,
        x_m=x,
        y_m=y,
        heading_rad=h,
        v_mps=v,
        a_mps2=np.asarray(a_mps2, dtype=float),
        kappa_1pm=np.asarray(kappa_1pm, dtype=float),
        s_m=dist if s_m is None else np.asarray(s_m, dtype=float),
        d_m=np.zeros(n) if d_m is None else np.asarray(d_m, dtype=float),
        lane_offset=np.zeros(n, dtype=int) if lane_offset is None else np.asarray(lane_offset, dtype=int),
    )

