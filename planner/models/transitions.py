"""Longitudinal state transitions: constant jerk (the paper's transition matrix) and the
jerk-limited time-optimal velocity transition (velocity targets v_d and v_0 = 0, Knierim 2012).

Constant jerk over a step dt [s], jerk j = (a_target - a) / dt [m/s^3] (paper, eq. caTransition):

    s1 = s + v dt + a dt^2 / 2 + j dt^3 / 6     [m]
    v1 = v + a dt + j dt^2 / 2                  [m/s]
    a1 = a + j dt = a_target                    [m/s^2]

Standstill: a constant-jerk step may drive v below 0. `const_jerk_step` does NOT clamp (it is the
exact transition); `stops_within` gives the time the velocity crosses 0 so a caller can reject
the action or clamp it with `const_jerk_step_clamped` (stop at that time, then v = a = 0).

Velocity profile (`velocity_profile`): from (v0, a0) to (v_target, a = 0) in minimal time with
|jerk| <= j_max and -d_max <= a <= a_max, at most three phases of constant jerk
(ramp-up, hold, ramp-down: trapezoid, or triangle when the acceleration limit is not reached;
if |a0| exceeds its limit the first phase brings it back inside with jerk j_max). This is the
same profile ruckig computes for a 1-DoF velocity interface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "VelocityLimits",
    "VelocityProfile",
    "const_jerk_sample",
    "const_jerk_samples",
    "const_jerk_step",
    "const_jerk_step_clamped",
    "reachable_within",
    "stops_within",
    "velocity_profile",
    "velocity_transition_time",
]


def const_jerk_step(
    s: float, v: float, a: float, a_target: float, dt: float
) -> tuple[float, float, float, float]:
    """One constant-jerk step: returns (s1 [m], v1 [m/s], a1 [m/s^2], jerk [m/s^3]).

    jerk = (a_target - a) / dt, integrated exactly (see module docstring). No clamping at v = 0.
    """
    j = (a_target - a) / dt
    dt2 = dt * dt
    return (s + v * dt + 0.5 * a * dt2 + j * dt2 * dt / 6.0, v + a * dt + 0.5 * j * dt2, a_target, j)


def const_jerk_sample(s: float, v: float, a: float, jerk: float, t: float) -> tuple[float, float, float]:
    """State (s [m], v [m/s], a [m/s^2]) at time t [s] after (s, v, a) under constant jerk."""
    t2 = t * t
    return (s + v * t + 0.5 * a * t2 + jerk * t2 * t / 6.0, v + a * t + 0.5 * jerk * t2, a + jerk * t)


def const_jerk_samples(
    s: float, v: float, a: float, a_target: float, dt: float, step: float, include_start: bool = False
) -> tuple[list[float], list[float], list[float], list[float]]:
    """Fine samples (t, s, v, a) of a constant-jerk step at t = step, 2 step, ..., dt.

    The end time dt is always included (also when dt is not a multiple of step); t = 0 only with
    include_start (the parent node was already checked). Plain lists: cheap for short steps.
    """
    j = (a_target - a) / dt
    n = max(1, int(math.ceil(dt / step - 1e-9)))
    ts: list[float] = [0.0] if include_start else []
    for i in range(1, n):
        ts.append(i * step)
    ts.append(dt)
    ss, vs, as_ = [], [], []
    for t in ts:
        t2 = t * t
        ss.append(s + v * t + 0.5 * a * t2 + j * t2 * t / 6.0)
        vs.append(v + a * t + 0.5 * j * t2)
        as_.append(a + j * t)
    return ts, ss, vs, as_


def stops_within(v: float, a: float, jerk: float, dt: float) -> float | None:
    """First time t in [0, dt] [s] at which v(t) = v + a t + jerk t^2 / 2 crosses to below 0.

    Returns None if the velocity stays >= 0 over the step (touching 0 tangentially, or standing
    still with a = jerk = 0, does not count). With v <= 0 and a decreasing velocity returns 0.
    """
    eps = 1e-12
    if v <= eps:
        # Already (about) stopped: negative if velocity decreases right now.
        if a < -eps or (abs(a) <= eps and jerk < -eps):
            return 0.0
        if v < -eps:
            return 0.0
    if abs(jerk) < eps:
        if a >= 0.0:
            return None
        t = -v / a
        return t if t <= dt else None
    disc = a * a - 2.0 * jerk * v
    if disc < 0.0:
        return None
    sq = math.sqrt(disc)
    best = None
    for t in ((-a - sq) / jerk, (-a + sq) / jerk):
        if -1e-12 <= t <= dt and a + jerk * t < -1e-12:
            t = max(t, 0.0)
            if best is None or t < best:
                best = t
    return best


def const_jerk_step_clamped(
    s: float, v: float, a: float, a_target: float, dt: float
) -> tuple[float, float, float, float, float | None]:
    """`const_jerk_step` that stops at standstill: (s1, v1, a1, jerk, t_stop).

    If the velocity would cross 0 at t_stop <= dt, the vehicle is held at the stop position from
    then on: returns (s(t_stop), 0, 0, jerk, t_stop). Otherwise t_stop is None and the result is
    the exact step.
    """
    j = (a_target - a) / dt
    t_stop = stops_within(v, a, j, dt)
    if t_stop is None:
        s1, v1, a1, _ = const_jerk_step(s, v, a, a_target, dt)
        return s1, v1, a1, j, None
    s1, _, _ = const_jerk_sample(s, v, a, j, t_stop)
    return s1, 0.0, 0.0, j, t_stop


@dataclass(frozen=True)
class VelocityLimits:
    """Limits of the jerk-limited velocity transition.

    a_max_mps2: largest acceleration [m/s^2] (2.0: the largest acceleration target of the paper).
    d_max_mps2: largest braking deceleration, positive [m/s^2] (2.0: the paper's -2 target).
    j_max_mps3: largest |jerk| [m/s^3] (1.5: comfortable; the paper's acceleration targets use
        up to 1.9 m/s^3 over dt = 1 s).
    """

    a_max_mps2: float = 2.0
    d_max_mps2: float = 2.0
    j_max_mps3: float = 1.5


class VelocityProfile:
    """Piecewise constant-jerk velocity transition starting at s = 0, t = 0.

    Attributes: duration_s [s] (time until v = v_target and a = 0), v_target [m/s],
    phases: tuple of (t_start [s], s [m], v [m/s], a [m/s^2], jerk [m/s^3]),
    jerk_limit_exceeded: True when stopping (v_target = 0) needed more than j_max to avoid
    undershooting below 0 m/s (see `velocity_profile`), clamped: True when the ego is already
    at standstill with a < 0 and the profile just holds it there.
    """

    __slots__ = ("duration_s", "v_target", "phases", "jerk_limit_exceeded", "clamped", "_s_end")

    def __init__(
        self,
        phases: tuple[tuple[float, float, float, float, float], ...],
        duration_s: float,
        v_target: float,
        s_end: float,
        jerk_limit_exceeded: bool = False,
        clamped: bool = False,
    ) -> None:
        self.phases = phases
        self.duration_s = duration_s
        self.v_target = v_target
        self._s_end = s_end
        self.jerk_limit_exceeded = jerk_limit_exceeded
        self.clamped = clamped

    def sample(self, t: float) -> tuple[float, float, float]:
        """(s_offset [m], v [m/s], a [m/s^2]) at time t [s]; constant v_target after duration_s."""
        if t >= self.duration_s:
            return self._s_end + self.v_target * (t - self.duration_s), self.v_target, 0.0
        if t < 0.0:
            t = 0.0
        ph = self.phases[0]
        for p in self.phases:
            if p[0] <= t:
                ph = p
            else:
                break
        t0, s, v, a, j = ph
        return const_jerk_sample(s, v, a, j, t - t0)

    def max_abs_jerk(self) -> float:
        return max((abs(p[4]) for p in self.phases), default=0.0)

    def __repr__(self) -> str:
        return f"VelocityProfile(duration_s={self.duration_s:.4f}, v_target={self.v_target}, {self.phases})"


def reachable_within(profile: VelocityProfile, dt: float) -> bool:
    """True if the velocity target is reached (v = v_target, a = 0) within dt [s]."""
    return profile.duration_s <= dt + 1e-9


def _build(
    v0: float, a0: float, segs: list[tuple[float, float]], v_target: float, **flags: bool
) -> VelocityProfile:
    """Integrate (duration, jerk) segments from (0, v0, a0) into phases."""
    phases = []
    t = s = 0.0
    v, a = v0, a0
    for dur, j in segs:
        if dur <= 1e-12:
            continue
        phases.append((t, s, v, a, j))
        s, v, a = const_jerk_sample(s, v, a, j, dur)
        t += dur
    if not phases:
        phases.append((0.0, 0.0, v0, a0, 0.0))
    return VelocityProfile(tuple(phases), t, v_target, s, **flags)


def _up_segments(dv: float, a0: float, a_lim: float, j: float) -> list[tuple[float, float]]:
    """Segments (duration, jerk) for a velocity increase dv > a0|a0|/(2j) ending at a = 0."""
    a_peak = math.sqrt(max(0.0, (2.0 * j * dv + a0 * a0) * 0.5))
    if a_peak <= a_lim:
        return [((a_peak - a0) / j, j), (a_peak / j, -j)]
    if a0 <= a_lim:
        t1, j1, dv1 = (a_lim - a0) / j, j, (a_lim * a_lim - a0 * a0) / (2.0 * j)
    else:  # a0 beyond the limit: bring it back inside first
        t1, j1, dv1 = (a0 - a_lim) / j, -j, (a0 * a0 - a_lim * a_lim) / (2.0 * j)
    dv3 = a_lim * a_lim / (2.0 * j)
    t2 = max(0.0, (dv - dv1 - dv3) / a_lim)
    return [(t1, j1), (t2, 0.0), (a_lim / j, -j)]


def _up_duration(dv: float, a0: float, a_lim: float, j: float) -> float:
    """Duration [s] of `_up_segments` (same cases, no allocation)."""
    a_peak = math.sqrt(max(0.0, (2.0 * j * dv + a0 * a0) * 0.5))
    if a_peak <= a_lim:
        return (2.0 * a_peak - a0) / j
    if a0 <= a_lim:
        t1, dv1 = (a_lim - a0) / j, (a_lim * a_lim - a0 * a0) / (2.0 * j)
    else:
        t1, dv1 = (a0 - a_lim) / j, (a0 * a0 - a_lim * a_lim) / (2.0 * j)
    t2 = (dv - dv1 - a_lim * a_lim / (2.0 * j)) / a_lim
    return t1 + (t2 if t2 > 0.0 else 0.0) + a_lim / j


def velocity_transition_time(
    v0: float, a0: float, v_target: float, lim: VelocityLimits = VelocityLimits()
) -> float:
    """duration_s of `velocity_profile(v0, a0, v_target, lim)` [s], computed without building
    the profile (cheap reachability test: expand a velocity target only if this <= dt)."""
    j = lim.j_max_mps3
    if v_target < 0.0:
        v_target = 0.0
    if v_target == 0.0 and v0 <= 0.0:
        return 0.0
    v_stop = v0 + a0 * abs(a0) / (2.0 * j)
    if v_target > v_stop + 1e-12:
        if v_target == 0.0:
            return 2.0 * v0 / -a0
        return _up_duration(v_target - v0, a0, lim.a_max_mps2, j)
    if v_target < v_stop - 1e-12:
        return _up_duration(v0 - v_target, -a0, lim.d_max_mps2, j)
    return abs(a0) / j


def velocity_profile(
    v0: float, a0: float, v_target: float, lim: VelocityLimits = VelocityLimits()
) -> VelocityProfile:
    """Time-optimal jerk-limited transition from (v0 [m/s], a0 [m/s^2]) to (v_target, 0).

    Let v_stop = v0 + a0 |a0| / (2 j_max), the velocity reached by ramping a0 to 0 at once.
    If v_target > v_stop the profile accelerates: jerk +j_max up to the peak acceleration
    a_p = sqrt((2 j_max (v_target - v0) + a0^2) / 2), capped at a_max with a constant phase
    in between (trapezoid), then -j_max down to 0. v_target < v_stop mirrors this with d_max.
    v_target = v_stop only ramps a0 to 0.

    Standstill (v_target = 0 <= v_stop would never undershoot; the undershoot case is
    v_stop < 0, i.e. braking so hard that ramping out at j_max crosses 0 m/s): the ramp-out jerk
    is raised to j = a0^2 / (2 v0) so that v and a reach 0 together (jerk_limit_exceeded = True;
    callers may reject such profiles). With v0 <= 0 the profile holds standstill (clamped = True
    if that meant dropping a0 != 0 at once). Negative v_target is treated as 0.
    """
    j = lim.j_max_mps3
    v_target = max(v_target, 0.0)
    if v_target == 0.0 and v0 <= 0.0:
        return VelocityProfile(((0.0, 0.0, 0.0, 0.0, 0.0),), 0.0, 0.0, 0.0, clamped=v0 < 0.0 or a0 != 0.0)
    v_stop = v0 + a0 * abs(a0) / (2.0 * j)
    dv = v_target - v0
    tol = 1e-12
    if v_target > v_stop + tol:
        if v_target == 0.0:
            # Undershoot case: stop exactly at v = 0 with a stronger ramp-out jerk.
            j_stop = a0 * a0 / (2.0 * v0)
            return _build(v0, a0, [(-a0 / j_stop, j_stop)], 0.0, jerk_limit_exceeded=j_stop > j * (1 + 1e-9))
        segs = _up_segments(dv, a0, lim.a_max_mps2, j)
    elif v_target < v_stop - tol:
        segs = [(d, -jj) for d, jj in _up_segments(-dv, -a0, lim.d_max_mps2, j)]
    else:
        segs = [(abs(a0) / j, -math.copysign(j, a0))]
    return _build(v0, a0, segs, v_target)
