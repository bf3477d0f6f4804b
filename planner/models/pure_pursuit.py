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
max(a_abs_max, |a| + a_abs_over_start) at any internal step (a: at the start of the step), the
vehicle would stop during the step (no lane changes while coming to rest), its heading
relative to the path (at a step's midpoint or end) beyond max(heading_max, |theta_rel at the
start|), or the midpoint's |d| beyond d_abs_max. The last two bind on no committed planning
problem (the searches there are unchanged by them; their lane changes stay below ~0.42 rad and
inside the search's corridor), but they are what the search's heuristic needs to bound the
distance driven by the progress in s (planner/search/heuristics.py, docs/design/h-all-stretch.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.frenet import MIN_STRETCH, FrenetFrame, _bisect_right, frame_xy, lerp_from
from planner.jit import leaf, to_record
from planner.models.transitions import const_jerk_sample

__all__ = [
    "LateralLimits",
    "LateralRollout",
    "PurePursuitParams",
    "lookahead_m",
    "pure_pursuit_curvature",
    "rollout",
    "simulate_lateral",
]


@dataclass(frozen=True)
class PurePursuitParams:
    """lookahead_gain_s [s]: lookahead distance per speed; lookahead_min_m / _max_m [m]: its
    bounds; wheelbase_m [m]: for steering angle conversions (delta = atan(wheelbase kappa));
    step_s [s]: internal simulation step.

    lookahead_gain_s = 2.0 s: with 1 s the lane change at 15 m/s takes ~2 s and needs ~5 m/s^2
    lateral acceleration (infeasible with a_abs_max 3 m/s^2); 2 s gives ~4-5 s lane changes
    with ~1.5 m/s^2 peak. lookahead_min_m = 5 m: at 1-3 m/s a change by 3.2 m (to within
    0.25 m) takes 11.5-14.6 m of travel, against 16.7-17.7 m with 8 m; with 8 m an ego at rest
    9 m before a junction, where no lane change may go on, could not leave a lane that ends
    beyond it (it stood 66 s).
    """

    lookahead_gain_s: float = 2.0
    lookahead_min_m: float = 5.0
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
    to a stop across two lanes, where traffic from behind hit it.)
    heading_max_rad [rad]: largest heading relative to the path while changing lanes (or
    the heading a manoeuvre starts with, if larger: a rollout may turn back from there)."""

    kappa_max_1pm: float = 0.2
    kappa_dot_max_1pms: float = 0.1
    a_abs_max_mps2: float = 3.0
    a_abs_over_start_mps2: float = 1.0
    heading_max_rad: float = 0.5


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


@leaf
def lookahead(v, p):
    """L_look = clamp(k_v v, L_min, L_max) [m]; p: PurePursuitParams's record."""
    L = p.lookahead_gain_s * v
    return p.lookahead_min_m if L < p.lookahead_min_m else (p.lookahead_max_m if L > p.lookahead_max_m else L)


@leaf
def _curvature_command(x, y, heading, tx, ty):
    """kappa = 2 sin(alpha) / L_d [1/m], alpha = angle of (tx - x, ty - y) minus heading
    (sin(alpha) L_d = cross(heading unit, target direction))."""
    ex, ey = tx - x, ty - y
    ld2 = ex * ex + ey * ey
    return 2.0 * (math.cos(heading) * ey - math.sin(heading) * ex) / ld2 if ld2 > 1e-18 else 0.0


@leaf
def rollout(fa, s, d, theta_rel, kappa, v, a, a_target, d_target, dt, pp, lim, d_abs_max, ro, end):
    """Pure Pursuit towards lateral offset d_target for dt [s] (module docstring) on the frame's
    arrays fa (FrenetFrame.arrays); pp, lim: the records (planner.jit.to_record) of
    PurePursuitParams, LateralLimits; d_abs_max [m]: the bound of |d| (inf: none).

    The internal steps' end states go into ro[i] = (s, d, v, a, kappa, theta_rel, t) (at least
    ceil(dt / step) rows), the end state into end = (s, d, theta_rel, kappa, v, a); returns the
    step count, 0 if infeasible."""
    h = pp.step_s
    n = max(1, int(math.ceil(dt / h - 1e-9)))
    j = (a_target - a) / dt
    dk_max = lim.kappa_dot_max_1pms
    # a root beyond the curvature limit (lane keeping's offset curve in a tight junction turn,
    # off its centre) may steer back towards it: the limit is the larger of the two, as for
    # the heading. At rest 1.66 m off-centre in a right turn (kappa 0.31 1/m) no rollout was
    # feasible and the ego stood with no_solution until a car drove into it (drt_junction_2 s1)
    k_max = max(lim.kappa_max_1pm, abs(kappa))
    a_lim = max(lim.a_abs_max_mps2, abs(a) + lim.a_abs_over_start_mps2)
    a2_max = a_lim * a_lim
    th_max = max(lim.heading_max_rad, abs(theta_rel))
    seg, s_v, ends = fa.seg, fa.s_v, fa.ends
    t = 0.0
    s_lon = 0.0
    v_cur = v
    v1 = v
    a1 = a
    # index hints of the five table lookups per step (the rollout moves forward: O(1) each)
    q0 = _bisect_right(fa.s_v, s) - 1
    q1 = _bisect_right(fa.s_v, s + pp.lookahead_min_m) - 1
    q2 = _bisect_right(fa.ks, s) - 1
    q3 = _bisect_right(fa.ms, s) - 1
    q4 = q3
    for i in range(1, n + 1):
        t1 = dt if i == n else i * h
        step = t1 - t
        # Pure Pursuit command at the start of the step
        L = lookahead(v_cur, pp)
        x, y, q0 = frame_xy(seg, s_v, ends, s, d, q0)
        tx, ty, q1 = frame_xy(seg, s_v, ends, s + L, d_target, q1)
        psi, q2 = lerp_from(fa.ks, fa.kh, s, q2)
        k_cmd = _curvature_command(x, y, psi + theta_rel, tx, ty)
        dk = dk_max * step
        diff = k_cmd - kappa
        k_new = kappa + (dk if diff > dk else (-dk if diff < -dk else diff))
        # longitudinal constant jerk (exact): the distance travelled in this step
        s1_lon, v1, a1 = const_jerk_sample(0.0, v, a, j, t1)
        if v1 < 0.0:
            return 0
        sigma = s1_lon - s_lon
        k_mid = 0.5 * (kappa + k_new)
        # midpoint rule in arc length, the metric curvature at the start, then at the midpoint
        kr, q3 = lerp_from(fa.ms, fa.mv, s, q3)
        f = 1.0 - kr * d
        ds1 = math.cos(theta_rel) / (f if f > MIN_STRETCH else MIN_STRETCH)
        sm = s + 0.5 * sigma * ds1
        dm = d + 0.5 * sigma * math.sin(theta_rel)
        thm = theta_rel + 0.5 * sigma * (k_mid - kr * ds1)
        if abs(thm) > th_max or abs(dm) > d_abs_max:
            return 0
        kr, q4 = lerp_from(fa.ms, fa.mv, sm, q4)
        f = 1.0 - kr * dm
        ds2 = math.cos(thm) / (f if f > MIN_STRETCH else MIN_STRETCH)
        s += sigma * ds2
        d += sigma * math.sin(thm)
        theta_rel += sigma * (k_mid - kr * ds2)
        kappa = k_new
        if abs(kappa) > k_max or abs(theta_rel) > th_max:
            return 0
        lat = v1 * v1 * kappa
        a2 = a1 * a1 + lat * lat
        if a2 > a2_max:
            return 0
        r = i - 1
        ro[r, 0], ro[r, 1], ro[r, 2], ro[r, 3] = s, d, v1, a1
        ro[r, 4], ro[r, 5], ro[r, 6] = kappa, theta_rel, t1
        t, s_lon, v_cur = t1, s1_lon, v1
    end[0], end[1], end[2], end[3], end[4], end[5] = s, d, theta_rel, kappa, v1, a1
    return n


def lookahead_m(v: float, p: PurePursuitParams) -> float:
    """L_look = clamp(k_v v, L_min, L_max) [m] (`lookahead`)."""
    return float(lookahead(float(v), to_record(p)))


def pure_pursuit_curvature(x: float, y: float, heading: float, tx: float, ty: float) -> float:
    """kappa = 2 sin(alpha) / L_d [1/m], alpha = angle of (tx - x, ty - y) minus heading."""
    return float(_curvature_command(float(x), float(y), float(heading), float(tx), float(ty)))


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
    d_abs_max: float = math.inf,
) -> LateralRollout | None:
    """Forward-simulate Pure Pursuit towards lateral offset d_target for dt [s] (`rollout`).

    Inputs: path coordinates s [m], d [m], heading relative to the path theta_rel [rad],
    vehicle curvature kappa [1/m], speed v [m/s], acceleration a [m/s^2], acceleration target
    a_target [m/s^2] reached with constant jerk over dt. Returns None if infeasible.
    """
    n_max = max(1, int(math.ceil(dt / p.step_s - 1e-9)))
    ro = np.empty((n_max, 7))
    end = np.empty(6)
    n = rollout(
        frame.arrays,
        float(s),
        float(d),
        float(theta_rel),
        float(kappa),
        float(v),
        float(a),
        float(a_target),
        float(d_target),
        float(dt),
        to_record(p),
        to_record(lim),
        float(d_abs_max),
        ro,
        end,
    )
    if n == 0:
        return None
    r = ro[:n]
    lat = r[:, 2] * r[:, 2] * r[:, 4]
    a_abs = math.sqrt(max(0.0, float(np.max(r[:, 3] * r[:, 3] + lat * lat))))
    s1, d1, th1, k1, v1, a1 = end.tolist()
    return LateralRollout(
        s1,
        d1,
        th1,
        k1,
        v1,
        a1,
        r[:, 6].tolist(),
        r[:, 0].tolist(),
        r[:, 1].tolist(),
        r[:, 2].tolist(),
        r[:, 3].tolist(),
        r[:, 4].tolist(),
        r[:, 5].tolist(),
        a_abs,
    )
