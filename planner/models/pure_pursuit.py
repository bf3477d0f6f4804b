"""Pure Pursuit lateral transition model (Coulter 1992) on a kinematic bicycle in Frenet form.

Controller: target point on the target lane centre line at arc length s + L_look,
    L_look = clamp(k_v v, L_min, L_max)                                      [m]
    kappa_cmd = 2 sin(alpha) / L_d                                           [1/m]
with alpha the angle between the vehicle heading and the line to the target point and L_d its
length (both evaluated in Cartesian coordinates, so path curvature is taken into account).
The commanded curvature is rate limited: |d kappa / dt| <= kappa_dot_max (steering-rate
saturation, so kappa-dot never exceeds its limit).

Vehicle: kinematic bicycle with path curvature kappa, integrated in Frenet coordinates along
the reference path (curvature kappa_ref(s): the frame's metric curvature
`FrenetFrame.metric_curvature`, the stretch of its offset mapping), arc length sigma travelled
as the independent variable (midpoint rule per internal step):
    ds/dsigma = cos(theta_rel) / (1 - kappa_ref d),  dd/dsigma = sin(theta_rel),
    dtheta_rel/dsigma = kappa - kappa_ref ds/dsigma
Longitudinal: constant jerk from (v, a) to a_target over dt (transitions.const_jerk_step).
Infeasible (None): |kappa| > kappa_max, total acceleration sqrt(a_lon^2 + (v^2 kappa)^2) >
max(a_abs_max, |a| + a_abs_over_start) at any internal step (a: at the start of the step), or
the vehicle would stop during the step (no lane changes while coming to rest).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

from planner.frenet import MIN_STRETCH, FrenetFrame

__all__ = [
    "LateralLimits",
    "LateralRollout",
    "PurePursuitParams",
    "lookahead_m",
    "pure_pursuit_curvature",
    "simulate_lateral",
]


@dataclass(frozen=True)
class PurePursuitParams:
    """lookahead_gain_s [s]: lookahead distance per speed; lookahead_min_m / _max_m [m]: its
    bounds; wheelbase_m [m]: for steering angle conversions (delta = atan(wheelbase kappa));
    step_s [s]: internal simulation step.

    lookahead_gain_s = 2.0 s: with 1 s the lane change at 15 m/s takes ~2 s and needs ~5 m/s^2
    lateral acceleration (infeasible with a_abs_max 3 m/s^2); 2 s gives ~4-5 s lane changes
    with ~1.5 m/s^2 peak.
    """

    lookahead_gain_s: float = 2.0
    lookahead_min_m: float = 8.0
    lookahead_max_m: float = 60.0
    wheelbase_m: float = 2.8
    step_s: float = 0.1


@dataclass(frozen=True)
class LateralLimits:
    """kappa_max_1pm [1/m]: largest path curvature (0.2: radius 5 m, about a car's minimal
    turning radius); kappa_dot_max_1pms [1/(m s)]: largest curvature rate (0.1: full lock in 2 s);
    a_abs_max_mps2 [m/s^2]: largest total acceleration sqrt(a_lon^2 + a_lat^2), but at least
    |a| + a_abs_over_start_mps2 with a the acceleration at the start of the step: a manoeuvre
    under way goes on while the ego brakes harder than the comfort limit. (Without it an
    off-centre root braking at 3.9 m/s^2 had no child at all, so the fallback braked the ego
    to a stop across two lanes, where traffic from behind hit it.)"""

    kappa_max_1pm: float = 0.2
    kappa_dot_max_1pms: float = 0.1
    a_abs_max_mps2: float = 3.0
    a_abs_over_start_mps2: float = 1.0


@dataclass(frozen=True, slots=True)
class LateralRollout:
    """End state after dt and the internal samples (t [s] from the start of the step; sample
    0 is the end of the first internal step, the last one the end of the step).
    kappa is the vehicle's path curvature [1/m], theta_rel its heading relative to the path."""

    s: float
    d: float
    theta_rel: float
    kappa: float
    v: float
    a: float
    t_samples: list[float]
    s_samples: list[float]
    d_samples: list[float]
    v_samples: list[float]
    a_samples: list[float]
    kappa_samples: list[float]
    theta_rel_samples: list[float]
    a_abs_max_mps2: float  # largest total acceleration met [m/s^2]


def lookahead_m(v: float, p: PurePursuitParams) -> float:
    """L_look = clamp(k_v v, L_min, L_max) [m]."""
    L = p.lookahead_gain_s * v
    return p.lookahead_min_m if L < p.lookahead_min_m else (p.lookahead_max_m if L > p.lookahead_max_m else L)


def pure_pursuit_curvature(x: float, y: float, heading: float, tx: float, ty: float) -> float:
    """kappa = 2 sin(alpha) / L_d [1/m], alpha = angle of (tx - x, ty - y) minus heading."""
    dx, dy = tx - x, ty - y
    ld = math.hypot(dx, dy)
    if ld < 1e-9:
        return 0.0
    # sin(alpha) = cross(heading unit, target direction) / L_d
    return 2.0 * (math.cos(heading) * dy - math.sin(heading) * dx) / (ld * ld)


def simulate_lateral(
    frame: FrenetFrame,
    s: float,
    d: float,
    theta_rel: float,
    kappa: float,
    v: float,
    a: float,
    a_target: float,
    d_target: float,
    dt: float,
    p: PurePursuitParams = PurePursuitParams(),
    lim: LateralLimits = LateralLimits(),
) -> LateralRollout | None:
    """Forward-simulate Pure Pursuit towards lateral offset d_target for dt [s] (module doc).

    Inputs: path coordinates s [m], d [m], heading relative to the path theta_rel [rad],
    vehicle curvature kappa [1/m], speed v [m/s], acceleration a [m/s^2], acceleration target
    a_target [m/s^2] reached with constant jerk over dt. Returns None if infeasible.
    """
    h = p.step_s
    n = max(1, int(math.ceil(dt / h - 1e-9)))
    j = (a_target - a) / dt
    dk_max = lim.kappa_dot_max_1pms
    k_max = lim.kappa_max_1pm
    a_lim = max(lim.a_abs_max_mps2, abs(a) + lim.a_abs_over_start_mps2)
    a2_max = a_lim * a_lim
    # the frame's lookups (to_cartesian, heading, curvature) inlined with the same arithmetic
    segs, ls, n_seg, end0, end1 = frame._segment_table()
    ks, kh = frame._l_ks, frame._l_kh
    cs, cv = frame._l_ms, frame._l_mv  # frame.metric_curvature's table
    ks0, ks1, kh0, kh1 = ks[0], ks[-1], kh[0], kh[-1]
    cs0, cs1, cv0, cv1 = cs[0], cs[-1], cv[0], cv[-1]
    last = n_seg - 1
    cos, sin, sqrt = math.cos, math.sin, math.sqrt
    gain, l_min, l_max = p.lookahead_gain_s, p.lookahead_min_m, p.lookahead_max_m
    ts: list[float] = []
    ss: list[float] = []
    ds: list[float] = []
    vs: list[float] = []
    as_: list[float] = []
    ks_out: list[float] = []
    ths: list[float] = []
    a2_seen = 0.0
    t = 0.0
    s_lon = 0.0
    v_cur = v
    for i in range(1, n + 1):
        t1 = dt if i == n else i * h
        step = t1 - t
        # Pure Pursuit command at the start of the step.
        L = gain * v_cur  # lookahead_m, inlined
        L = l_min if L < l_min else (l_max if L > l_max else L)
        # x, y = frame.to_cartesian(s, d)
        q = bisect_right(ls, s) - 1
        q = 0 if q < 0 else (last if q > last else q)
        s_i, Lq, x_i, y_i, ux_i, uy_i, nx0, ny0, nx1, ny1 = segs[q]
        tau = (s - s_i) / Lq
        x = x_i + tau * Lq * ux_i
        y = y_i + tau * Lq * uy_i
        if tau <= 0.0 and q == 0:
            x, y = x + d * end0[0], y + d * end0[1]
        elif tau >= 1.0 and q == last:
            x, y = x + d * end1[0], y + d * end1[1]
        else:
            nx = (1.0 - tau) * nx0 + tau * nx1
            ny = (1.0 - tau) * ny0 + tau * ny1
            kk = d / sqrt(nx * nx + ny * ny)
            x, y = x + kk * nx, y + kk * ny
        # tx, ty = frame.to_cartesian(s + L, d_target)
        st = s + L
        q = bisect_right(ls, st) - 1
        q = 0 if q < 0 else (last if q > last else q)
        s_i, Lq, x_i, y_i, ux_i, uy_i, nx0, ny0, nx1, ny1 = segs[q]
        tau = (st - s_i) / Lq
        tx = x_i + tau * Lq * ux_i
        ty = y_i + tau * Lq * uy_i
        if tau <= 0.0 and q == 0:
            tx, ty = tx + d_target * end0[0], ty + d_target * end0[1]
        elif tau >= 1.0 and q == last:
            tx, ty = tx + d_target * end1[0], ty + d_target * end1[1]
        else:
            nx = (1.0 - tau) * nx0 + tau * nx1
            ny = (1.0 - tau) * ny0 + tau * ny1
            kk = d_target / sqrt(nx * nx + ny * ny)
            tx, ty = tx + kk * nx, ty + kk * ny
        # psi = frame.heading(s) + theta_rel
        if s <= ks0:
            psi = kh0
        elif s >= ks1:
            psi = kh1
        else:
            q = bisect_right(ks, s) - 1
            psi = kh[q] + (kh[q + 1] - kh[q]) * (s - ks[q]) / (ks[q + 1] - ks[q])
        psi += theta_rel
        ex, ey = tx - x, ty - y  # pure_pursuit_curvature, inlined
        ld2 = ex * ex + ey * ey
        k_cmd = 2.0 * (cos(psi) * ey - sin(psi) * ex) / ld2 if ld2 > 1e-18 else 0.0
        dk = dk_max * step
        diff = k_cmd - kappa
        k_new = kappa + (dk if diff > dk else (-dk if diff < -dk else diff))
        # Longitudinal constant jerk (exact): distance travelled in this step.
        tt = t1 * t1
        s1_lon = v * t1 + 0.5 * a * tt + j * tt * t1 / 6.0
        v1 = v + a * t1 + 0.5 * j * tt
        a1 = a + j * t1
        if v1 < 0.0:
            return None
        sigma = s1_lon - s_lon
        k_mid = 0.5 * (kappa + k_new)
        # Midpoint rule in arc length; kr = frame.metric_curvature(s), then at the midpoint.
        if s <= cs0:
            kr = cv0
        elif s >= cs1:
            kr = cv1
        else:
            q = bisect_right(cs, s) - 1
            kr = cv[q] + (cv[q + 1] - cv[q]) * (s - cs[q]) / (cs[q + 1] - cs[q])
        f = 1.0 - kr * d
        ds1 = cos(theta_rel) / (f if f > MIN_STRETCH else MIN_STRETCH)
        sm = s + 0.5 * sigma * ds1
        dm = d + 0.5 * sigma * sin(theta_rel)
        thm = theta_rel + 0.5 * sigma * (k_mid - kr * ds1)
        if sm <= cs0:
            kr = cv0
        elif sm >= cs1:
            kr = cv1
        else:
            q = bisect_right(cs, sm) - 1
            kr = cv[q] + (cv[q + 1] - cv[q]) * (sm - cs[q]) / (cs[q + 1] - cs[q])
        f = 1.0 - kr * dm
        ds2 = cos(thm) / (f if f > MIN_STRETCH else MIN_STRETCH)
        s += sigma * ds2
        d += sigma * sin(thm)
        theta_rel += sigma * (k_mid - kr * ds2)
        kappa = k_new
        if abs(kappa) > k_max:
            return None
        lat = v1 * v1 * kappa
        a2 = a1 * a1 + lat * lat
        if a2 > a2_max:
            return None
        if a2 > a2_seen:
            a2_seen = a2
        ts.append(t1)
        ss.append(s)
        ds.append(d)
        vs.append(v1)
        as_.append(a1)
        ks_out.append(kappa)
        ths.append(theta_rel)
        t, s_lon, v_cur = t1, s1_lon, v1
    return LateralRollout(
        s, d, theta_rel, kappa, vs[-1], as_[-1], ts, ss, ds, vs, as_, ks_out, ths, sqrt(a2_seen)
    )
