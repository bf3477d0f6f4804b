"""Fallback when the search finds no plan: braking to standstill (never an exception).

Where it goes: along the previous cycle's plan (`Observation.previous`) while the ego is on it
(within FOLLOW_PREVIOUS_M of its position now), so that a lane change the plan had under way
goes on while the ego brakes instead of stopping it across two lanes; beyond the previous plan's
end along the reference path at the offset where that plan ends. Without a previous plan (or off
it) the ego keeps its current lateral offset d (lane keeping along the reference path; the
braking distance is measured along the offset curve at d, through the frame's metric
curvature). How it brakes:
- comfortable: the jerk-limited velocity profile to v = 0 (transitions.velocity_profile with
  d_max = comfort_decel, j_max = comfort_jerk; it ends with a = 0 at standstill), used when
  there is no obstacle (stop_distance_m None) or when it stops within
  stop_distance_m - standstill_gap_m;
- otherwise maximal: the time-optimal jerk-limited stop with the emergency limits
  (transitions.velocity_profile with d_max = max_decel, j_max = jerk_mps3): the acceleration
  goes from a0 to -max_decel with jerk -jerk_mps3, stays there, and is released to 0 with
  +jerk_mps3 exactly as v reaches 0. Stopping distance from (v0, a0 = 0) with b = max_decel,
  J = jerk, t_j = b / J, if v0 >= b^2 / J:
      s = v0 t_j - J t_j^3 / 6 + (v_1^2 - v_2^2) / (2 b) + v_2 t_j - b t_j^2 / 2 + J t_j^3 / 6,
      v_1 = v0 - b^2 / (2 J),  v_2 = b^2 / (2 J)
  The release makes the stop about 0.2 m longer than holding -8 m/s^2 until v = 0 (J = 10) and
  removes the step of the acceleration to 0 at standstill (a jerk of 50-80 m/s^3 in one 0.1 s
  step: the largest single jerk events of the reference runs at d23859b,
  docs/design/standstill-jerk.md).
After the stop the ego stays at rest (v = a = 0). The speed is never below 0.
PlanResult: fallback=True, cost = inf (no optimal plan exists), nodes 0, behavior states every
1 s with action "fallback_comfort" or "fallback_max".
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.models.transitions import VelocityLimits, velocity_profile
from planner.types import BehaviorState, CostTerms, Observation, PlanResult, Trajectory, search_stats

__all__ = ["FallbackParams", "braking_phases", "fallback_trajectory", "stopping_distance_m"]


@dataclass(frozen=True)
class FallbackParams:
    """comfort_decel_mps2 [m/s^2] and comfort_jerk_mps3 [m/s^3]: comfortable braking;
    max_decel_mps2 [m/s^2]: emergency braking (about the tyre limit on dry asphalt);
    jerk_mps3 [m/s^3]: jerk to build up emergency braking (10: full braking within ~0.8 s,
    typical of brake-assist systems); horizon_s [s] and step_s [s]: the sampled trajectory;
    standstill_gap_m [m]: comfortable braking must stop this far before the obstacle (more than
    the planner's standstill gap PlannerParams.gap_front_m, so that the next cycle can plan from
    the stop instead of falling back again)."""

    comfort_decel_mps2: float = 3.0
    max_decel_mps2: float = 8.0
    jerk_mps3: float = 10.0
    horizon_s: float = 10.0
    step_s: float = 0.1
    comfort_jerk_mps3: float = 3.0
    standstill_gap_m: float = 1.5


def braking_phases(
    v0: float, a0: float, decel: float, jerk: float
) -> list[tuple[float, float, float, float, float]]:
    """Phases (t_start [s], s [m], v [m/s], a [m/s^2], jerk [m/s^3]) of emergency braking (the
    module docstring: ramp a0 -> -decel, hold, release to 0 at v = 0; last phase: rest, all
    zero rates)."""
    if v0 <= 0.0:
        return [(0.0, 0.0, 0.0, 0.0, 0.0)]
    prof = velocity_profile(v0, a0, 0.0, VelocityLimits(max(a0, 0.0) + 1.0, decel, jerk))
    return list(prof.phases) + [(prof.duration_s, prof.sample(prof.duration_s)[0], 0.0, 0.0, 0.0)]


def stopping_distance_m(v0: float, a0: float, decel: float, jerk: float) -> float:
    """Distance [m] to standstill with `braking_phases`."""
    return braking_phases(v0, a0, decel, jerk)[-1][1]


def _sample_phases(phases: list[tuple[float, float, float, float, float]], t: np.ndarray):
    t0 = np.array([p[0] for p in phases])
    i = np.clip(np.searchsorted(t0, t, side="right") - 1, 0, len(phases) - 1)
    P = np.array(phases)[i]
    tau = t - P[:, 0]
    s = P[:, 1] + P[:, 2] * tau + 0.5 * P[:, 3] * tau**2 + P[:, 4] * tau**3 / 6.0
    v = P[:, 2] + P[:, 3] * tau + 0.5 * P[:, 4] * tau**2
    a = P[:, 3] + P[:, 4] * tau
    return s, np.maximum(v, 0.0), a


def _s_along_offset(frame: FrenetFrame, s0: float, d0: float, dist: np.ndarray) -> np.ndarray:
    """Arc length s along the reference path at which the offset curve at d0, from s0, has the
    length dist (non-decreasing) [m]: s0 + dist scaled by the frame's metric 1 - kappa_m d0
    (FrenetFrame.metric_curvature), so that the braking profile's speed is the speed of the
    positions. The metric is piecewise linear between its table's breakpoints: the length is
    integrated exactly on a grid containing them (and every 0.25 m), then inverted linearly."""
    top = float(dist[-1]) if dist.size else 0.0
    if d0 == 0.0 or top <= 0.0:
        return s0 + dist
    span = 1.25 * top + 5.0
    while True:
        g = np.arange(s0, s0 + span + 0.25, 0.25)
        tab = frame._ms
        g = np.sort(np.concatenate((g, tab[(tab > s0) & (tab < g[-1])])))
        f = np.maximum(1.0 - frame.metric_curvature_many(g) * d0, MIN_STRETCH)
        sig = np.concatenate(([0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(g))))
        if sig[-1] >= top:
            return np.interp(dist, sig, g)
        span *= 2.0


def _lane_offset(obs: Observation, s: float, d: float) -> int:
    bands = [b for b in obs.lanes if b.s_start_m - 1e-6 <= s <= b.s_end_m + 1e-6] or list(obs.lanes)
    if not bands:
        return 0
    return min(bands, key=lambda b: abs(b.d_center_m - d)).offset


# the fallback follows the previous plan while the ego is this close to it [m]
FOLLOW_PREVIOUS_M = 0.5


def _previous_path(obs: Observation) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The previous plan's positions and headings from now on (x, y, heading), starting at the
    ego, if the ego is on it. The headings are the plan's own: its positions follow the
    reference polyline, whose joints the plan's heading (the frame's) spreads over a few metres,
    so the segments between its samples turn by a joint's whole angle at once (0.49 rad at a
    junction's approach): a fallback that took those segments' headings gave the ego 0.1 rad
    off the path in one step, the next root became a lateral manoeuvre, and Pure Pursuit drifted
    it 1.3 m off its lane's centre before a yield line (a10kw_junction_1 seed 1, 45 s standing)."""
    prev = obs.previous
    if prev is None or len(prev) < 2:
        return None
    t = np.asarray(prev.t_s, dtype=float)
    if t[-1] <= 0.0:
        return None
    x0 = float(np.interp(0.0, t, prev.x_m))
    y0 = float(np.interp(0.0, t, prev.y_m))
    if math.hypot(x0 - obs.ego.x_m, y0 - obs.ego.y_m) > FOLLOW_PREVIOUS_M:
        return None
    later = t > 0.0
    h_prev = np.unwrap(np.asarray(prev.heading_rad, dtype=float))
    xs = np.concatenate(([obs.ego.x_m], np.asarray(prev.x_m, dtype=float)[later]))
    ys = np.concatenate(([obs.ego.y_m], np.asarray(prev.y_m, dtype=float)[later]))
    hs = np.concatenate(([float(np.interp(0.0, t, h_prev))], h_prev[later]))
    step = np.hypot(np.diff(xs), np.diff(ys))
    keep = np.concatenate(([True], step > 1e-3))  # standing samples carry no direction
    xs, ys, hs = xs[keep], ys[keep], hs[keep]
    if len(xs) < 2:
        return None
    return xs, ys, hs


def along_polyline(xs: np.ndarray, ys: np.ndarray, dist: np.ndarray, hs: np.ndarray | None = None):
    """Positions and headings at arc lengths `dist` along the polyline, straight on beyond its end.
    hs: headings at the vertices (unwrapped), interpolated along the arc length and kept beyond
    the end; None: each segment's own heading."""
    sig = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(ys)))))
    h_seg = np.arctan2(np.diff(ys), np.diff(xs))
    x = np.interp(dist, sig, xs)
    y = np.interp(dist, sig, ys)
    beyond = dist > sig[-1]
    x = np.where(beyond, xs[-1] + (dist - sig[-1]) * math.cos(h_seg[-1]), x)
    y = np.where(beyond, ys[-1] + (dist - sig[-1]) * math.sin(h_seg[-1]), y)
    if hs is not None:
        return x, y, np.interp(dist, sig, hs)
    i = np.clip(np.searchsorted(sig, dist, side="right") - 1, 0, len(h_seg) - 1)
    return x, y, np.unwrap(h_seg)[i]


def stop_distance(sc: Any | None) -> float | None:
    """Distance from the ego front to the nearest obstacle ahead in its band now (a
    planner.prediction.Scene's entries), for `fallback_trajectory`; None without a scene or an
    obstacle."""
    if sc is None:
        return None
    for e in sc.occ.now(sc.lane0):
        if e.rear_m >= sc.s0_m:
            return e.rear_m - sc.s0_m
    return None


def _along_previous(frame: FrenetFrame, previous: tuple[np.ndarray, np.ndarray, np.ndarray], dist: np.ndarray):
    """Positions and headings at arc lengths `dist` along the previous plan's path (x, y,
    heading: `_previous_path`), and beyond its end along the reference path at the offset d
    where it ends. A plan that stands soon (a previous fallback's stop, a plan stopping at a
    yield line) ends within metres; straight on beyond it, a chain of fallbacks in a ring
    (radius about 20 m) drove the ego 1 m off its lane's centre while it braked, and creeping
    off-centre it was later mapped into the ring's other lane, in front of a circulating car
    (a10kw_roundabout_4 x1.5 s2)."""
    xs, ys, hs = previous
    x, y, heading = along_polyline(xs, ys, dist, hs)
    end = float(np.sum(np.hypot(np.diff(xs), np.diff(ys))))
    beyond = dist > end
    if beyond.any():
        s_end, d_end = frame.to_frenet(float(xs[-1]), float(ys[-1]))
        s_b = _s_along_offset(frame, s_end, d_end, dist[beyond] - end)
        x[beyond], y[beyond] = frame.to_cartesian_many(s_b, d_end)
        h_b = frame.heading_many(s_b)
        h_b = h_b + 2.0 * math.pi * np.round((float(hs[-1]) - float(h_b[0])) / (2.0 * math.pi))
        heading[beyond] = h_b
    return x, y, heading


def fallback_trajectory(
    obs: Observation,
    frame: FrenetFrame,
    reason: str,
    stop_distance_m: float | None = None,
    p: FallbackParams = FallbackParams(),
) -> PlanResult:
    """Braking plan (module docstring). stop_distance_m: from the ego front to the obstacle /
    stop point [m]; None = no obstacle (comfortable braking)."""
    t_start = time.perf_counter()
    ego = obs.ego
    s0, d0 = frame.to_frenet(ego.x_m, ego.y_m)
    v0 = max(ego.v_mps, 0.0)
    a0 = ego.a_mps2 if v0 > 0.0 else 0.0
    n = int(round(p.horizon_s / p.step_s))
    t = p.step_s * np.arange(n + 1)
    comfort = velocity_profile(
        v0, a0, 0.0, VelocityLimits(max(a0, 0.0) + 1.0, p.comfort_decel_mps2, p.comfort_jerk_mps3)
    )
    comfort_dist = comfort.sample(comfort.duration_s)[0]
    if stop_distance_m is None or comfort_dist <= stop_distance_m - p.standstill_gap_m:
        mode = "fallback_comfort"
        ph = list(comfort.phases) + [(comfort.duration_s, comfort_dist, 0.0, 0.0, 0.0)]
        dist = comfort_dist
    else:
        mode = "fallback_max"
        ph = braking_phases(v0, a0, p.max_decel_mps2, p.jerk_mps3)
        dist = ph[-1][1]
    ds, v, a = _sample_phases(ph, t)
    ds = np.maximum.accumulate(ds)
    previous = _previous_path(obs)
    if previous is not None:
        x, y, heading = _along_previous(frame, previous, ds)
        s, d = frame.to_frenet_many(x, y)
        dsig = np.diff(ds)
        kappa = np.concatenate((np.where(dsig > 1e-6, np.diff(heading) / np.maximum(dsig, 1e-6), 0.0), [0.0]))
        lane_offset = np.array([_lane_offset(obs, float(si), float(di)) for si, di in zip(s, d, strict=True)])
    else:
        s = _s_along_offset(frame, s0, d0, ds)
        x, y = frame.to_cartesian_many(s, d0)
        kr = frame.metric_curvature_many(s)
        kappa = kr / np.maximum(1.0 - kr * d0, MIN_STRETCH)
        heading = frame.heading_many(s)
        d = np.full(n + 1, d0)
        lane_offset = np.full(n + 1, _lane_offset(obs, s0, d0), dtype=int)
    heading = (heading + math.pi) % (2.0 * math.pi) - math.pi
    traj = Trajectory(
        t_s=t,
        x_m=x,
        y_m=y,
        heading_rad=heading,
        v_mps=v,
        a_mps2=a,
        kappa_1pm=kappa,
        s_m=s,
        d_m=d,
        lane_offset=lane_offset,
    )
    k_per_s = int(round(1.0 / p.step_s))
    behavior = tuple(
        BehaviorState(
            float(t[i]), float(s[i]), float(d[i]), 0.0, float(kappa[i]), float(v[i]), float(a[i]),
            int(lane_offset[i]), mode,
        )
        for i in range(0, n + 1, k_per_s)
    )
    extras = {"fallback_stop_distance_m": float(dist), "fallback_max_braking": float(mode == "fallback_max")}
    stats = search_stats(math.inf, CostTerms(), 0, 0, (time.perf_counter() - t_start) * 1e3, extras)
    return PlanResult(traj, fallback=True, reason=reason, stats=stats, behavior=behavior)
