"""Trajectory planning: quintic polynomials between behavior states (paper, Sec. II; Speidel 2019).

Between consecutive behavior states k, k+1 (duration T = t_{k+1} - t_k) one quintic in s(t)
and one in d(t), each matching position, first and second time derivative at both ends:

    p(tau) = c0 + c1 tau + ... + c5 tau^5,  c0 = p0, c1 = p0', c2 = p0''/2,
    c3 = (20 dp - (8 p1' + 12 p0') T - (3 p0'' - p1'') T^2) / (2 T^3)
    c4 = (-30 dp + (14 p1' + 16 p0') T + (3 p0'' - 2 p1'') T^2) / (2 T^4)
    c5 = (12 dp - 6 (p1' + p0') T - (p0'' - p1'') T^2) / (2 T^5),  dp = p1 - p0

Knot accelerations (`min_jerk=True`, the default): the positions and velocities of the
behavior states are kept, and so is the first state's acceleration (the ego's: continuity from
cycle to cycle) and a standing state's (0); the other states' s'' are replaced by the values that
minimise the integral of the squared jerk of the whole s-spline (`min_jerk_knot_accelerations`).
The paper's trajectory planning has acceleration and jerk in its cost; here the behavior's
constant-jerk edges end in the discrete targets a_i, and replanning every 0.1 s flips the first
edge between neighbouring targets where their order is nearly cost-neutral (0, -1, 0 vs -1, 0,
0): the executed jerk was (a_1 - a_0) / 1 s of whichever won. Through the same (s, v) the
minimum-jerk spline spreads the change over the horizon. The lateral d-spline is unchanged.

Boundary derivatives from a behavior state (theta = heading relative to the path [rad],
kappa = the vehicle's own path curvature [1/m], as `simulate_lateral` returns them; a
lane-keeping state should carry kappa = kappa_r / (1 - kappa_r d)), with kappa_r the frame's
metric curvature `frame.metric_curvature(s)` (the stretch 1 - kappa_r d of its own offset
mapping, so that v below is the speed of the positions x, y; planner/frenet.py):
    s' = v cos(theta) / (1 - kappa_r d),   s'' = a cos(theta) / (1 - kappa_r d)
    d' = v sin(theta),                     d'' = a sin(theta) + v cos(theta) (v kappa - kappa_r s')
(s'' neglects the theta-rate term: exact on straight lanes and in lane keeping).
Samples: x, y = frame.to_cartesian(s, d); with u = s' (1 - kappa_r d) (tangential speed),
    v = sqrt(u^2 + d'^2),  heading = heading_ref(s) + atan2(d', u),
    a = (u u' + d' d'') / v,  kappa = (kappa_r s' + d/dt atan2(d', u)) / v  (kappa_r below 0.3 m/s).
Standstill: if the s-quintic dips below s' = 0 near a stop, s' is clamped to 0 and s is held
at its running maximum (the vehicle never drives backwards; v >= 0 always; the clamped samples
are then not exactly the quintic).

The quintic fit and the samples of s, d and their rates are compiled (`_samples`, one loop;
planner.jit).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.jit import njit
from planner.types import BehaviorState, Trajectory

__all__ = ["min_jerk_knot_accelerations", "plan_trajectory", "quintic_coefficients"]


# below this speed along the path the trajectory keeps its last heading instead of taking the
# direction of motion [m/s]
HEADING_MIN_SPEED_MPS = 0.3
# a behavior state whose s' is at most this stands; its acceleration stays 0 [m/s]
STANDING_RATE = 1e-3
# plan_trajectory(initial_jerk=...) moves the second knot's acceleration at most this far from
# the minimum-jerk spline's [m/s^2]: a plan that must change course still does within its first
# second
INITIAL_JERK_MAX_ACCEL_CHANGE_MPS2 = 1.0


def previous_jerk(previous, step_s: float = 0.1) -> float | None:
    """The jerk of the previous cycle's plan now [m/s^3]: the slope of its acceleration from
    t = 0 to t = step_s (the Trajectory is timed from this observation); None without a previous
    plan covering that span."""
    if previous is None or len(previous) < 2:
        return None
    t = np.asarray(previous.t_s, dtype=float)
    if t[0] > 1e-9 or t[-1] < step_s - 1e-9:
        return None
    a = np.asarray(previous.a_mps2, dtype=float)
    return float((np.interp(step_s, t, a) - np.interp(0.0, t, a)) / step_s)


def quintic_coefficients(
    p0: np.ndarray,
    v0: np.ndarray,
    a0: np.ndarray,
    p1: np.ndarray,
    v1: np.ndarray,
    a1: np.ndarray,
    T: np.ndarray,
) -> np.ndarray:
    """Coefficients c0..c5 (shape (n, 6)) of the quintics matching (p, p', p'') at 0 and T."""
    args = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (p0, v0, a0, p1, v1, a1, T)))
    return _quintic_rows(*(np.ascontiguousarray(x.ravel()) for x in args))


@njit(cache=True)
def min_jerk_knot_accelerations(
    t: np.ndarray, p: np.ndarray, v: np.ndarray, a: np.ndarray, fixed: np.ndarray
) -> np.ndarray:
    """Accelerations at the knots that minimise the integral of the squared jerk of the quintic
    spline through the knots' positions p and velocities v (times t strictly increasing); a[i]
    is kept where fixed[i].

    Per segment (T, dp = p1 - p0) the jerk is 6 c3 + 24 c4 tau + 60 c5 tau^2 with
    (c3, c4, c5) = b + M (a0, a1) (`quintic_coefficients`), and its squared integral is
    (b + M x)^T G (b + M x), G the Gram matrix of (6, 24 tau, 60 tau^2) over [0, T]. The sum over
    segments is a quadratic form in the knot accelerations with a tridiagonal Hessian; the free
    ones solve it (Thomas algorithm; a fixed knot's row is the identity). Leaving the knot
    velocities free as well changed the result by a few percent only: the positions decide."""
    n = len(t)
    lo = np.zeros(n)  # H[i, i - 1]
    di = np.zeros(n)  # H[i, i]
    up = np.zeros(n)  # H[i, i + 1]
    g = np.zeros(n)
    M = np.empty((3, 2))
    G = np.empty((3, 3))
    b = np.empty(3)
    for k in range(n - 1):
        T = t[k + 1] - t[k]
        T2 = T * T
        T3 = T2 * T
        dp = p[k + 1] - p[k]
        b[0] = (20.0 * dp - (8.0 * v[k + 1] + 12.0 * v[k]) * T) / (2.0 * T3)
        b[1] = (-30.0 * dp + (14.0 * v[k + 1] + 16.0 * v[k]) * T) / (2.0 * T2 * T2)
        b[2] = (12.0 * dp - 6.0 * (v[k + 1] + v[k]) * T) / (2.0 * T3 * T2)
        M[0, 0], M[0, 1] = -1.5 / T, 0.5 / T
        M[1, 0], M[1, 1] = 1.5 / T2, -1.0 / T2
        M[2, 0], M[2, 1] = -0.5 / T3, 0.5 / T3
        G[0, 0], G[0, 1], G[0, 2] = 36.0 * T, 72.0 * T2, 120.0 * T3
        G[1, 1], G[1, 2], G[2, 2] = 192.0 * T3, 360.0 * T2 * T2, 720.0 * T3 * T2
        G[1, 0], G[2, 0], G[2, 1] = G[0, 1], G[0, 2], G[1, 2]
        for i in range(2):
            for q in range(3):
                mg = 0.0  # (M^T G)[i, q]
                for r in range(3):
                    mg += M[r, i] * G[r, q]
                g[k + i] += mg * b[q]
                for j in range(2):
                    h = mg * M[q, j]
                    if i == j:
                        di[k + i] += h
                    elif i == 0:
                        up[k] += h
                    else:
                        lo[k + 1] += h
    rhs = np.empty(n)
    for i in range(n):
        if fixed[i]:
            lo[i] = 0.0
            up[i] = 0.0
            di[i] = 1.0
            rhs[i] = a[i]
        else:
            rhs[i] = -g[i]
    for i in range(1, n):  # forward elimination
        w = lo[i] / di[i - 1]
        di[i] -= w * up[i - 1]
        rhs[i] -= w * rhs[i - 1]
    out = np.empty(n)
    out[n - 1] = rhs[n - 1] / di[n - 1]
    for i in range(n - 2, -1, -1):
        out[i] = (rhs[i] - up[i] * out[i + 1]) / di[i]
    return out


@njit(cache=True)
def _quintic_row(p0, v0, a0, p1, v1, a1, T, out):
    """One row of `quintic_coefficients` into out[0:6]."""
    dp = p1 - p0
    T2 = T * T
    out[0] = p0
    out[1] = v0
    out[2] = 0.5 * a0
    out[3] = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T2 * T)
    out[4] = (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T2 * T2)
    out[5] = (12.0 * dp - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T2 * T2 * T)


@njit(cache=True)
def _quintic_rows(p0, v0, a0, p1, v1, a1, T):
    out = np.empty((len(p0), 6))
    for i in range(len(p0)):
        _quintic_row(p0[i], v0[i], a0[i], p1[i], v1[i], a1[i], T[i], out[i])
    return out


@njit(cache=True)
def _eval_row(c, tau, out, r, i):
    """p, p', p'' of the quintic c at tau into out[r:r + 3, i]."""
    c0, c1, c2, c3, c4, c5 = c[0], c[1], c[2], c[3], c[4], c[5]
    out[r, i] = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
    out[r + 1, i] = c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
    out[r + 2, i] = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))


@njit(cache=True)
def _samples(t_k, s_k, sd_k, sdd_k, d_k, dd_k, ddd_k, step_s):
    """(t, s, s', s'', d, d', d'') (rows) every step_s through >= 2 behavior states (times
    strictly increasing), s' clamped at 0 and s held at its running maximum (module docstring)."""
    m = len(t_k) - 1
    cs = np.empty((m, 6))
    cd = np.empty((m, 6))
    for j in range(m):
        T = t_k[j + 1] - t_k[j]
        _quintic_row(s_k[j], sd_k[j], sdd_k[j], s_k[j + 1], sd_k[j + 1], sdd_k[j + 1], T, cs[j])
        _quintic_row(d_k[j], dd_k[j], ddd_k[j], d_k[j + 1], dd_k[j + 1], ddd_k[j + 1], T, cd[j])
    n = int(math.floor((t_k[m] - t_k[0]) / step_s + 1e-9))
    last = t_k[0] + step_s * n
    N = n + 2 if t_k[m] - last > 1e-9 else n + 1
    t = np.empty(N)
    for i in range(n + 1):
        t[i] = t_k[0] + step_s * i
    if N == n + 2:
        t[n + 1] = t_k[m]
    out = np.empty((7, N))
    out[0] = t
    acc = 0.0
    for i in range(N):
        ti = t[i]
        j = -1
        for q in range(m + 1):
            if t_k[q] <= ti:
                j = q
        j = 0 if j < 0 else (m - 1 if j > m - 1 else j)
        tau = ti - t_k[j]
        _eval_row(cs[j], tau, out, 1, i)
        _eval_row(cd[j], tau, out, 4, i)
        if out[2, i] < 0.0:  # standstill: never drive backwards
            out[2, i] = 0.0
            out[3, i] = 0.0
        v = out[1, i]
        if i == 0 or not (acc >= v or math.isnan(acc)):
            acc = v
        out[1, i] = acc
    return out


def _boundary(frame: FrenetFrame, b: Sequence[BehaviorState]) -> tuple[np.ndarray, ...]:
    """(t, s, s', s'', d, d', d'') at the behavior states (module docstring)."""
    n = len(b)
    t, s, d, th, kap, v, a = (np.empty(n) for _ in range(7))
    for i, x in enumerate(b):
        t[i], s[i], d[i], th[i], kap[i], v[i], a[i] = (
            x.t_s,
            x.s_m,
            x.d_m,
            x.theta_rad,
            x.kappa_1pm,
            x.v_mps,
            x.a_mps2,
        )
    kr = frame.metric_curvature_many(s)
    scale = 1.0 / np.maximum(1.0 - kr * d, MIN_STRETCH)
    c, sn = np.cos(th), np.sin(th)
    sd = v * c * scale
    sdd = a * c * scale
    dd = v * sn
    ddd = a * sn + v * c * (v * kap - kr * sd)
    return t, s, sd, sdd, d, dd, ddd


def plan_trajectory(
    frame: FrenetFrame,
    behavior: Sequence[BehaviorState],
    step_s: float = 0.1,
    lane_width_m: float = 3.2,
    lane_d_center_m: Mapping[int, float] | None = None,
    min_jerk: bool = True,
    initial_jerk: float | None = None,
) -> Trajectory:
    """Sampled trajectory through the behavior states, every step_s [s] from the first state's
    time to the last one's (the last state is always a sample).

    initial_jerk: the third derivative of s at the first state [m/s^3] (the previous cycle's
    plan's, `previous_jerk`): the second knot's acceleration is then chosen so that the first
    s-quintic starts with this jerk (at most INITIAL_JERK_MAX_ACCEL_CHANGE_MPS2 from what the
    minimum-jerk spline would take), and the other free knots are optimised with it fixed:
    replanning every cycle then continues the executed jerk instead of restarting it (the
    trajectory is stitched to the previous one in s, v, a and jerk).

    lane_offset per sample: with lane_d_center_m (lane offset -> d of its centre [m]) the lane
    among the behavior states' lanes whose centre is nearest to d; otherwise
    round(d / lane_width_m) clipped to the range of the behavior states' lanes.
    min_jerk: the knot accelerations of minimal squared jerk (module docstring); False keeps
    the behavior states' own accelerations (the quintics then reproduce constant-jerk edges).
    """
    if len(behavior) == 0:
        raise ValueError("plan_trajectory needs at least one behavior state")
    t_k, s_k, sd_k, sdd_k, d_k, dd_k, ddd_k = _boundary(frame, behavior)
    if np.any(np.diff(t_k) <= 0.0):
        raise ValueError(f"behavior state times must increase strictly, got {t_k.tolist()}")
    if min_jerk and len(behavior) > 1:
        # the first state's acceleration is the ego's (continuity), a standing state's is 0
        fixed = sd_k <= STANDING_RATE
        fixed[0] = True
        own = sdd_k
        sdd_k = min_jerk_knot_accelerations(t_k, s_k, sd_k, sdd_k, fixed)
        if initial_jerk is not None and math.isfinite(initial_jerk) and not fixed[1]:
            T = t_k[1] - t_k[0]
            a1 = (
                initial_jerk * T**3 / 3.0 - 20.0 * (s_k[1] - s_k[0]) + (8.0 * sd_k[1] + 12.0 * sd_k[0]) * T
            ) / (T * T) + 3.0 * sdd_k[0]
            lim = INITIAL_JERK_MAX_ACCEL_CHANGE_MPS2
            fixed[1] = True
            given = own.copy()
            given[1] = min(max(a1, sdd_k[1] - lim), sdd_k[1] + lim)
            sdd_k = min_jerk_knot_accelerations(t_k, s_k, sd_k, given, fixed)
    off_k = np.array([b.lane_offset for b in behavior], dtype=int)
    if len(behavior) == 1:  # the one sample is the state itself
        t, s, sd, sdd, d, dd, ddd = (x.copy() for x in (t_k, s_k, sd_k, sdd_k, d_k, dd_k, ddd_k))
        if sd[0] < 0.0:  # standstill: never drive backwards
            sd[0] = sdd[0] = 0.0
    else:
        t, s, sd, sdd, d, dd, ddd = _samples(t_k, s_k, sd_k, sdd_k, d_k, dd_k, ddd_k, float(step_s))
    kr = frame.metric_curvature_many(s)
    f = 1.0 - kr * d
    free = f > MIN_STRETCH  # where the stretch is clamped, it is constant
    f = np.where(free, f, MIN_STRETCH)
    u = sd * f
    du = sdd * f - np.where(free, sd * kr * dd, 0.0)
    v = np.hypot(u, dd)
    moving = v > 1e-6
    vs = np.where(moving, v, 1.0)
    a = np.where(moving, (u * du + dd * ddd) / vs, sdd)
    # heading from the direction of motion only where the ego moves along the path
    # (u >= HEADING_MIN_SPEED_MPS); slower, it keeps the last such heading (the root's theta
    # before any): a vehicle cannot turn on the spot, and atan2 of the rates of a standing ego
    # whose d still settles by a few cm swung the heading by 90 deg (its box then rotated into
    # the next lane: box-check "collisions" while standing still)
    th_rel = np.arctan2(dd, u)
    fast = u >= HEADING_MIN_SPEED_MPS
    if not fast.all():
        last = np.maximum.accumulate(np.where(fast, np.arange(len(v)), -1))
        th_rel = np.where(last >= 0, th_rel[np.maximum(last, 0)], behavior[0].theta_rad)
    dth_rel = np.where(moving, (u * ddd - dd * du) / (vs * vs), 0.0)
    kappa = np.where(v > 0.3, (kr * sd + dth_rel) / vs, kr)
    heading = frame.heading_many(s) + th_rel
    heading = (heading + math.pi) % (2.0 * math.pi) - math.pi
    x, y = frame.to_cartesian_many(s, d)
    offs = np.unique(off_k)
    if lane_d_center_m is not None:
        centres = np.array([lane_d_center_m.get(int(o), o * lane_width_m) for o in offs])
        lane = offs[np.argmin(np.abs(d[:, None] - centres[None, :]), axis=1)]
    else:
        lane = np.clip(np.rint(d / lane_width_m).astype(int), offs[0], offs[-1])
    return Trajectory(
        t_s=t,
        x_m=x,
        y_m=y,
        heading_rad=heading,
        v_mps=v,
        a_mps2=a,
        kappa_1pm=kappa,
        s_m=s,
        d_m=d,
        lane_offset=lane.astype(int),
    )
