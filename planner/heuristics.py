"""Admissible heuristics: h_0 = 0 and h_all (the paper's sum of per-term minimal costs).

    h_all(x_k) = sum_{i=k+1}^{T} w_f j_f,i^min + w_c j_c,i^min + w_v j_v,i^min + w_a j_a,i^min
                 + w_jerk j_jerk,i^min

Every j^min is a lower bound of that term's cost on step i of ANY path from x_k, so h_all is
a lower bound of the optimal cost-to-go (all terms of J are >= 0; sums of lower bounds are lower
bounds). The edge costs are means over the fine samples tau_m = m h (costs.py), so the bounds
are evaluated at the same samples.

Reachability envelope. Over every action of every variant the acceleration stays in
[a_lo, a_hi] (a_lo = min(accel targets, idm_min, -d_max), a_hi = max(accel targets, IDM
a_max, velocity a_max)) once the first edge is done, changes continuously with |jerk| <= j_hi =
max(max_accel_change / dt, velocity j_max) (constant-jerk targets with the 1.9 rule, the clipped
IDM target, jerk-limited profiles, Pure Pursuit with constant jerk), except that at standstill
a negative a may jump up to 0. Hence, from (v_k, a_k), with a+ = max(a_k, 0):

    a(tau) <= a_up(tau) = min(max(a_hi, a+), a+ + j_hi tau)        (jumps are only up to 0)
    a(tau) >= a_dn(tau) = max(min(a_lo, a_k), a_k - j_hi tau)     (jumps only go up)
    v_up(tau) = v_k + int a_up,   v_lo(tau) = max(0, v_k + int a_dn)   (v >= 0)

- velocity: v(tau) in [v_lo, v_up], v_d(s) in [vd_min, vd_max] over the reachable s-range, so
  (v - v_d)^2 >= dist([v_lo, v_up], [vd_min, vd_max])^2 ("accelerating at the limit to v_d").
- acceleration: for a_k > 0, a(tau) >= a_k - j_hi tau, so a^2 >= max(0, a_k - j_hi tau)^2; for
  a_k < 0 the same mirrored, but 0 once v_lo(tau) = 0 (a stop may end the braking at once).
- jerk: j_jerk >= 0 (bound 0: no constraint of this relaxation forces a change of a).
- following (single-lane roads, lane keeping; the leader's worst-case prediction is fixed):
  with s in [s_lo, s_up] (integrals of v_lo, v_up, scaled by 0.75 / 1.25 for the Frenet
  progress of lane changes on curves), if no entry's rear lies in [s_lo, s_up] the gap is at
  most R - s_lo (R: first rear >= s_lo), the desired gap at least s0 + tau v_lo, and j_f is
  decreasing in gap and increasing in v: j_f >= following_cost(R - s_lo, v_lo). Evaluated
  only at the last sample of each step (the others count 0); 0 if an entry lies in the range.
- courtesy, lane change: bound 0 (keeping the lane behind the same vehicles costs none).
Goal: step i only counts if the goal may not have been reached at step i - 1 (s_up < goal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.costs import following_cost
from planner.expansion import Node
from planner.params import PlannerParams
from planner.prediction import Scene

__all__ = ["HeuristicBounds", "h_zero", "h_all", "make_bounds"]


@dataclass(frozen=True)
class HeuristicBounds:
    """Action-set envelope used by h_all (module docstring), [m/s^2] and [m/s^3]."""

    a_hi: float
    a_lo: float
    j_hi: float


def make_bounds(p: PlannerParams) -> HeuristicBounds:
    a_hi = max(max(p.accel_targets_mps2), p.idm.a_max_mps2, p.velocity.a_max_mps2)
    a_lo = min(min(p.accel_targets_mps2), p.idm_min_accel_mps2, -p.velocity.d_max_mps2)
    j_hi = max(p.max_accel_change_mps2 / p.dt_s, p.velocity.j_max_mps3) * (1.0 + 1e-9)
    return HeuristicBounds(a_hi, a_lo, j_hi)


def h_zero(node: Node, sc: Scene, hb: HeuristicBounds) -> float:
    """h_0 = 0."""
    return 0.0


def h_all(node: Node, sc: Scene, hb: HeuristicBounds) -> float:
    """Lower bound of the optimal cost-to-go from `node` (module docstring)."""
    T, n = sc.n_steps, sc.n_sub
    k = node.k
    if k >= T:
        return 0.0
    p = sc.params
    w = p.weights
    h = sc.fine_dt_s
    v, a = node.v, node.a
    j_hi = hb.j_hi
    a_pl = a if a > 0.0 else 0.0
    a_cap = hb.a_hi if hb.a_hi > a_pl else a_pl
    a_fl = hb.a_lo if hb.a_lo < a else a
    # vd range over the reachable s-range (v_up <= v + a_cap tau)
    rem = (T - k) * p.dt_s
    s_far = node.s + 1.25 * (v * rem + 0.5 * a_cap * rem * rem) + 1.0
    i0 = int((node.s - sc.vd_s0) / sc.vd_ds)
    i1 = int((s_far - sc.vd_s0) / sc.vd_ds) + 1
    nv = len(sc.vd_list)
    i0 = 0 if i0 < 0 else (nv - 1 if i0 >= nv else i0)
    i1 = nv if i1 > nv else i1
    if sc.vd_suffix_min[i0] == sc.vd_suffix_max[i0]:
        vd_lo = vd_hi = sc.vd_suffix_min[i0]
    else:
        sl = sc.vd_list[i0:i1] or [sc.vd_list[i0]]
        vd_lo, vd_hi = min(sl), max(sl)
    goal = sc.goal_s_m
    use_goal = goal != math.inf
    follow = sc.single_lane and not node.lc and w.w_f > 0.0
    lists = sc.occ[node.lane] if follow else None
    s0f, tau_h = p.follow_gap_s0_m, p.follow_headway_s
    # closed-form envelope pieces
    t_up = (a_cap - a_pl) / j_hi  # a_up reaches a_cap
    t_dn = (a - a_fl) / j_hi  # a_dn reaches a_fl
    t_zero_dn = a / j_hi if a > 0.0 else 0.0  # a_dn <= 0 from here on
    t_acc0 = abs(a) / j_hi  # the acceleration bound is 0 from here on
    wv, wa, wf = w.w_v * p.dt_s / n, w.w_a * p.dt_s / n, w.w_f * p.dt_s / n
    total = 0.0
    s_up = s_lo = node.s
    v_up_prev = v_lo_prev = v
    stopped = False
    m_total = (T - k) * n
    for m in range(1, m_total + 1):
        tau = m * h
        if use_goal and (m - 1) % n == 0 and s_up >= goal:
            break  # the path may have ended at the previous node
        if tau <= t_up:
            v_up = v + a_pl * tau + 0.5 * j_hi * tau * tau
        else:
            v_up = v + a_pl * t_up + 0.5 * j_hi * t_up * t_up + a_cap * (tau - t_up)
        if stopped:
            v_lo = 0.0
        else:
            if tau <= t_dn:
                v_lo = v + a * tau - 0.5 * j_hi * tau * tau
            else:
                v_lo = v + a * t_dn - 0.5 * j_hi * t_dn * t_dn + a_fl * (tau - t_dn)
            if v_lo <= 0.0:
                v_lo = 0.0
                stopped = True
        s_up += 1.25 * h * v_up  # v_up is nondecreasing: right endpoint
        s_lo += 0.75 * h * (v_lo if v_lo < v_lo_prev else v_lo_prev)  # unimodal: min of endpoints
        v_up_prev, v_lo_prev = v_up, v_lo
        # velocity
        if v_up < vd_lo:
            x = vd_lo - v_up
            total += wv * x * x
        elif v_lo > vd_hi:
            x = v_lo - vd_hi
            total += wv * x * x
        # acceleration
        acc_zero = tau >= t_acc0
        if not acc_zero:
            if a > 0.0:
                x = a - j_hi * tau
                total += wa * x * x
            elif v_lo > 0.0:
                x = -a - j_hi * tau
                total += wa * x * x
        # following, at the last sample of each step
        if follow and m % n == 0:
            lst = lists[k * n + m]
            R = math.inf
            for e in lst:
                if e.rear_m >= s_lo:
                    R = e.rear_m
                    break
            if R != math.inf and R > s_up:
                total += wf * following_cost(R - s_lo, v_lo, s0f, tau_h)
        elif not follow and acc_zero and tau >= t_zero_dn and v_up >= vd_lo and v_lo <= vd_hi:
            break  # all later bounds are 0: v_up nondecreasing, v_lo nonincreasing
    return total
