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

import numpy as np

from planner.jit import leaf, to_record

__all__ = [
    "VelocityLimits",
    "VelocityProfile",
    "const_jerk_sample",
    "const_jerk_samples",
    "const_jerk_step",
    "const_jerk_step_clamped",
    "profile_phases",
    "profile_sample",
    "reachable_within",
    "stop_time",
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
    s1, v1, _ = const_jerk_sample(s, v, a, j, dt)
    return s1, v1, a_target, j


@leaf
def const_jerk_sample(s, v, a, jerk, t):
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
        s1, v1, a1 = const_jerk_sample(s, v, a, j, t)
        ss.append(s1)
        vs.append(v1)
        as_.append(a1)
    return ts, ss, vs, as_


@leaf
def stop_time(v, a, jerk, dt):
    """First time t in [0, dt] [s] at which v(t) = v + a t + jerk t^2 / 2 crosses to below 0,
    -1.0 if the velocity stays >= 0 over the step (touching 0 tangentially, or standing still
    with a = jerk = 0, does not count). With v <= 0 and a decreasing velocity 0."""
    eps = 1e-12
    if v <= eps:
        # Already (about) stopped: negative if velocity decreases right now.
        if a < -eps or (abs(a) <= eps and jerk < -eps):
            return 0.0
        if v < -eps:
            return 0.0
    if abs(jerk) < eps:
        if a >= 0.0:
            return -1.0
        t = -v / a
        return t if t <= dt else -1.0
    disc = a * a - 2.0 * jerk * v
    if disc < 0.0:
        return -1.0
    sq = math.sqrt(disc)
    best = -1.0
    for r in range(2):
        t = (-a - sq) / jerk if r == 0 else (-a + sq) / jerk
        if -1e-12 <= t <= dt and a + jerk * t < -1e-12:
            t = max(t, 0.0)
            if best < 0.0 or t < best:
                best = t
    return best


def stops_within(v: float, a: float, jerk: float, dt: float) -> float | None:
    """`stop_time` with None for "does not stop within dt"."""
    t = stop_time(float(v), float(a), float(jerk), float(dt))
    return None if t < 0.0 else float(t)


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


@leaf
def _up_segments(dv, a0, a_lim, j, out, sign):
    """Segments (duration, jerk) into out for a velocity increase dv > a0|a0|/(2j) ending at
    a = 0, the jerks times sign (-1: the mirrored decrease); returns their count."""
    x = (2.0 * j * dv + a0 * a0) * 0.5
    a_peak = math.sqrt(x if x > 0.0 else 0.0)
    if a_peak <= a_lim:
        out[0, 0], out[0, 1] = (a_peak - a0) / j, sign * j
        out[1, 0], out[1, 1] = a_peak / j, sign * -j
        return 2
    if a0 <= a_lim:
        t1, j1, dv1 = (a_lim - a0) / j, j, (a_lim * a_lim - a0 * a0) / (2.0 * j)
    else:  # a0 beyond the limit: bring it back inside first
        t1, j1, dv1 = (a0 - a_lim) / j, -j, (a0 * a0 - a_lim * a_lim) / (2.0 * j)
    dv3 = a_lim * a_lim / (2.0 * j)
    t2 = (dv - dv1 - dv3) / a_lim
    out[0, 0], out[0, 1] = t1, sign * j1
    out[1, 0], out[1, 1] = (t2 if t2 > 0.0 else 0.0), sign * 0.0
    out[2, 0], out[2, 1] = a_lim / j, sign * -j
    return 3


@leaf
def profile_phases(v0, a0, v_target, lim, ph, segbuf):
    """The time-optimal jerk-limited transition of `velocity_profile` (lim: VelocityLimits's record):
    its phases into ph[i] = (t_start, s, v, a, jerk) (at least 4 rows; segbuf: 3 x 2 scratch);
    returns (phase count, duration, s at the end, v_target clamped at 0, jerk_limit_exceeded)."""
    j = lim.j_max_mps3
    if v_target < 0.0:
        v_target = 0.0
    if v_target == 0.0 and v0 <= 0.0:
        ph[0, 0] = ph[0, 1] = ph[0, 2] = ph[0, 3] = ph[0, 4] = 0.0
        return 1, 0.0, 0.0, 0.0, False
    v_stop = v0 + a0 * abs(a0) / (2.0 * j)
    dv = v_target - v0
    tol = 1e-12
    exceeded = False
    if v_target > v_stop + tol:
        if v_target == 0.0:
            # Undershoot case: stop exactly at v = 0 with a stronger ramp-out jerk.
            j_stop = a0 * a0 / (2.0 * v0)
            segbuf[0, 0], segbuf[0, 1] = -a0 / j_stop, j_stop
            nseg = 1
            exceeded = j_stop > j * (1 + 1e-9)
        else:
            nseg = _up_segments(dv, a0, lim.a_max_mps2, j, segbuf, 1.0)
    elif v_target < v_stop - tol:
        nseg = _up_segments(-dv, -a0, lim.d_max_mps2, j, segbuf, -1.0)
    else:
        segbuf[0, 0], segbuf[0, 1] = abs(a0) / j, -math.copysign(j, a0)
        nseg = 1
    n = 0
    t = s = 0.0
    v, a = v0, a0
    for q in range(nseg):
        dur, jj = segbuf[q, 0], segbuf[q, 1]
        if dur <= 1e-12:
            continue
        ph[n, 0], ph[n, 1], ph[n, 2], ph[n, 3], ph[n, 4] = t, s, v, a, jj
        n += 1
        s, v, a = const_jerk_sample(s, v, a, jj, dur)
        t += dur
    if n == 0:
        ph[0, 0], ph[0, 1], ph[0, 2], ph[0, 3], ph[0, 4] = 0.0, 0.0, v0, a0, 0.0
        n = 1
    return n, t, s, v_target, exceeded


@leaf
def profile_sample(ph, n, duration, s_end, v_target, t):
    """(s offset [m], v [m/s], a [m/s^2]) of a profile (`profile_phases`: ph[:n], duration,
    s_end, v_target) at time t [s]; constant v_target after the duration."""
    if t >= duration:
        return s_end + v_target * (t - duration), v_target, 0.0
    tq = t if t >= 0.0 else 0.0
    q = 0
    for r in range(n):
        if ph[r, 0] <= tq:
            q = r
        else:
            break
    return const_jerk_sample(ph[q, 1], ph[q, 2], ph[q, 3], ph[q, 4], tq - ph[q, 0])


class VelocityProfile:
    """Piecewise constant-jerk velocity transition starting at s = 0, t = 0 (`velocity_profile`).

    Attributes: duration_s [s] (time until v = v_target and a = 0), v_target [m/s],
    phases: tuple of (t_start [s], s [m], v [m/s], a [m/s^2], jerk [m/s^3]),
    jerk_limit_exceeded: True when stopping (v_target = 0) needed more than j_max to avoid
    undershooting below 0 m/s (see `velocity_profile`), clamped: True when the ego is already
    at standstill with a < 0 and the profile just holds it there.
    """

    __slots__ = ("duration_s", "v_target", "jerk_limit_exceeded", "clamped", "_ph", "_n", "_s_end")

    def __init__(self, ph: np.ndarray, n: int, duration_s: float, v_target: float, s_end: float,
                 jerk_limit_exceeded: bool = False, clamped: bool = False) -> None:
        self._ph, self._n = ph, n
        self.duration_s = duration_s
        self.v_target = v_target
        self._s_end = s_end
        self.jerk_limit_exceeded = jerk_limit_exceeded
        self.clamped = clamped

    @property
    def phases(self) -> tuple[tuple[float, float, float, float, float], ...]:
        return tuple(tuple(row) for row in self._ph[: self._n].tolist())

    def sample(self, t: float) -> tuple[float, float, float]:
        """(s_offset [m], v [m/s], a [m/s^2]) at time t [s]; constant v_target after duration_s."""
        s, v, a = profile_sample(self._ph, self._n, self.duration_s, self._s_end, self.v_target, float(t))
        return float(s), float(v), float(a)

    def max_abs_jerk(self) -> float:
        return max((abs(p[4]) for p in self.phases), default=0.0)

    def __repr__(self) -> str:
        return f"VelocityProfile(duration_s={self.duration_s:.4f}, v_target={self.v_target}, {self.phases})"


def reachable_within(profile: VelocityProfile, dt: float) -> bool:
    """True if the velocity target is reached (v = v_target, a = 0) within dt [s]."""
    return profile.duration_s <= dt + 1e-9


def velocity_transition_time(
    v0: float, a0: float, v_target: float, lim: VelocityLimits = VelocityLimits()
) -> float:
    """duration_s of `velocity_profile(v0, a0, v_target, lim)` [s]."""
    return velocity_profile(v0, a0, v_target, lim).duration_s


def velocity_profile(
    v0: float, a0: float, v_target: float, lim: VelocityLimits = VelocityLimits()
) -> VelocityProfile:
    """Time-optimal jerk-limited transition from (v0 [m/s], a0 [m/s^2]) to (v_target, 0)
    (`profile_phases`).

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
    ph = np.empty((4, 5))
    n, dur, s_end, vt, exceeded = profile_phases(
        float(v0), float(a0), float(v_target), to_record(lim), ph, np.empty((3, 2))
    )
    clamped = vt == 0.0 and v0 <= 0.0 and (v0 < 0.0 or a0 != 0.0)
    return VelocityProfile(ph, int(n), float(dur), float(vt), float(s_end), bool(exceeded), bool(clamped))

