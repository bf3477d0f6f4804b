"""Admissible heuristics: h_0 = 0 and h_all (the paper's sum of per-term minimal costs).

    h_all(x_k) = sum_{i=k+1}^{T} w_f j_f,i^min + w_c j_c,i^min + w_v j_v,i^min + w_a j_a,i^min
                 + w_jerk j_jerk,i^min

Every j^min is a lower bound of that term's cost on step i of ANY path from x_k, so h_all is a
lower bound of the optimal cost-to-go (all terms of J are >= 0; sums of lower bounds are lower
bounds). The edge costs are means over the fine samples tau_m = m h (costs.py), so the bounds
are evaluated at the same samples. Each bound below comes with its proof.

Reachability envelope (`envelope`). Over every action of every variant the acceleration stays
in [a_lo, a_hi] (a_lo = min(accel targets, idm_min, -d_max), a_hi = max(accel targets, IDM
a_max, velocity a_max)) once the first edge is done, changes continuously with |jerk| <= j_hi
= max(max_accel_change / dt, velocity j_max) (constant-jerk targets with the 1.9 rule, the
clipped IDM target, jerk-limited profiles, Pure Pursuit with constant jerk), except that at
standstill a negative a may jump up to 0. Hence, from (v_k, a_k), with a+ = max(a_k, 0):

    a(tau) <= a_up(tau) = min(max(a_hi, a+), a+ + j_hi tau)        (jumps are only up to 0)
    a(tau) >= a_dn(tau) = max(min(a_lo, a_k), a_k - j_hi tau)     (jumps only go up)
    v_up(tau) = v_k + int a_up,   v_lo(tau) = max(0, v_k + int a_dn)   (v >= 0)

v is the speed, the rate of the distance sigma driven; its bounds hold on any path.

Geometry: distance driven against progress in s (the stretch works both ways). With the metric
curvature kappa_m of the frame and the stretch F = max(1 - kappa_m d, MIN_STRETCH) of the
conversions (frenet.to_reference_s, models.pure_pursuit.rollout):
- lane keeping (every edge but Pure Pursuit) drives at the constant d of its start node with
  theta = 0: each fine sample advances s by ds = dsigma / F, F at the previous sample;
- Pure Pursuit advances s by ds = dsigma cos(theta_m) / F(s_m, d_m) per internal step (midpoint
  values), and its rollouts keep |theta_m| <= theta_lim = max(heading_max, |theta_root|) and
  |d_m| <= D = max |band centre or root d| + lane_change_corridor_m (both checked at every
  step; by induction over the edges a manoeuvre never starts beyond theta_lim), so ds > 0.
Let km >= |kappa_m| over the reachable s-range [s_k, s_far] (a sparse range-max table of the
grid cells) and D' >= |d| on the path. Since 1 - km D' <= F <= 1 + km D':
  (G1) ds <= g dsigma,    g = 1 / max(MIN_STRETCH, 1 - km D')       (cos <= 1)
  (G2) dsigma <= phi ds,  phi = (1 + km D') / cos(theta_lim) on any path (D' = D), and
       phi = 1 + km D_b for lane keeping in band b (theta = 0, D_b = max(|d_k|, band centres)).
On the reference line of a single-lane road (one band at d = 0, a node with d = 0, no
manoeuvre: "follow") F = 1 and ds = dsigma exactly (g = phi = 1). The global s_gain (G1 with
the whole frame's km and D) gives s_far = s_k + s_gain (v_k rem + a_cap rem^2 / 2) + 1.
(An earlier version took s as the distance driven in (G2): on the outer side of a curve, where
1 - kappa_m d > 1, the ego drives farther than its progress in s (6.06 m for 4.93 m of s at
d = 3.2 m, the saved problem hl5x1.5s1-t64.2), and h_all exceeded the cost-to-go.)

- velocity: v(tau) in [v_lo, v_up], v_d(s) in [vd_min(tau), vd_max(tau)], the range of v_d over
  the sample's own s-interval [s_lo(tau), s_up(tau)] (follow) or [s_k, s_up(tau)], where
  s_up(tau) = s_k + g sum_m h v_up(tau_m) >= s(tau) (G1; v_up nondecreasing: right endpoints)
  and, in follow mode, s_lo(tau) = s_k + sum_m h min(v_lo(tau_{m-1}), v_lo(tau_m)) <= s(tau)
  (ds = dsigma; v_lo is concave, then 0: its integral over a sample interval is at least h
  times the smaller endpoint). So (v - v_d)^2 >= dist([v_lo, v_up], [vd_min, vd_max])^2
  ("accelerating at the limit to v_d"), a sparse-table query per sample on the v_d grid.
- acceleration: for a_k > 0, a(tau) >= a_k - j_hi tau, so a^2 >= max(0, a_k - j_hi tau)^2; for
  a_k < 0 the same mirrored, but 0 once v_lo(tau) = 0 (a stop may end the braking at once).
- velocity behind the obstacles. A position bound U_m >= s(tau_m) at every sample m:
  U_0 = s_k, U_m = min(U_{m-1} + g h v_up(tau_m), max over bands b of B_b) (G1: the progress
  since the last sample), where B_b is the smallest rear - gap_front - gap_front_time v_lo(tau_m)
  of the entries X of band b (not rear traffic) at sample m with front_X + L + gap_rear >
  U_{m-1} + g h v_up (the checked front gap is gap_front + gap_front_time v, and v >= v_lo).
  Such an X cannot be behind the ego (that needs s >= front_X + L + gap_rear) and overlapping
  it is a collision, so an ego in band b is behind it; the ego is always checked in at least
  one band (lane keeping: its band; lane changes: every band closer than W/2 + lat_margin + 1 m,
  and the corridor keeps the nearest centre that close for lanes up to 4.4 m wide). A band
  without such an entry ends the bound. Track 0 takes all bands (any path: g, phi of D and
  theta_lim; none if phi is unbounded); on multi-lane roads track 1 takes the node's band only,
  valid if the ego never changes lanes (lane keeping in it: g, phi of D_b); otherwise the path
  pays w_lc at least, so the velocity part is min(bound_track1, w_lc + bound_track0).
  From U to speeds: s is nondecreasing, so by (G2) sigma(tau_M) - sigma_k <= phi (U_M - s_k);
  the right sum of sampled speeds exceeds the integral by
  sum_m int (sigma' - tau_{m-1}) a dsigma' <= h^2 / 2 sum_m a_up(tau_m) (a <= a_up, nondecreasing),
  so sum_{m<=M} v_m <= Q_M = (phi (U_M - s_k) + h^2 / 2 sum_m a_up(tau_m)) / h.
  With vd_min the minimum of v_d over [s_k, max U] (the samples' positions), the minimum of
  sum_m max(0, vd_min - v_m)^2 (convex, nonincreasing; v >= 0 dropped: a relaxation) under the
  prefix-sum bounds at the step ends M_1 < M_2 < ... is reached at the slopes of the greatest
  convex minorant of (0, 0), (M_1, Q_1), ... (Jensen per segment). The velocity bound is the
  largest, over the step ends M_i, of this bound for the prefix up to M_i plus the pointwise
  bounds of the samples after it, and the pointwise bounds alone.
- stopping cap (follow mode: ds = dsigma): every node k' checks that the ego can stop behind
  its leader's worst case, C - s_k' >= v_k'^2 / (2 b_t) - v_l^2 / (2 b_l) with
  C = rear - gap_front - gap_front_time v_lo(t_k') (only while the scene checks it,
  pack.terminal_check; the node's front gap is gap_front + gap_front_time v_k', v_k' >=
  v_lo(t_k')). With B = max(b_t, -min(a_lo, a_k)) >= b_t this gives v_k'^2 <= 2 B (C - s_k') + B v_l^2 / b_l
  (the right side is B / b_t times the check's, which is >= v_k'^2 >= 0), and braking at most at
  B from the sample tau to k', v_k'^2 >= v(tau)^2 - 2 B (s_k' - s(tau)); so
  v(tau)^2 <= 2 B (C - s_lo(tau)) + B v_l^2 / b_l (no v_l term for static obstacles), used with
  the node ending the sample's step when E is that node's leader: no other entry between the
  ego and E, and E's worst-case rear at or ahead of s_up at that node, the farthest the ego can
  be (else the ego may have passed E: an agent joining the lane behind the ego is no leader).
  v_up is capped by it and stays an upper bound of v. (Without the second condition, a car
  predicted to join the ego's lane 13 m ahead of the node but 35 m behind where the ego would
  be 5 s later capped the ego's speed there: h_all = 11.2 against a cost-to-go of 8.3, and
  proposed returned 41.83 instead of h_0's 20.09; a10kw_junction_1 seed 2 at t = 38.0 s, the
  saved problem aj1s2-t38.0.)
- jerk: j_jerk >= 0 (bound 0: no constraint of this relaxation forces a change of a).
- following (follow mode; the leader's worst-case prediction is fixed): with s in
  [s_lo, s_up], if no entry's rear lies in [s_lo, s_up] the gap is at most R_nom - s_lo (R: first
  worst-case rear >= s_lo, the leader of every s in the range; R_nom its nominal rear, which the
  cost uses), the desired gap at least s0 + tau v_lo, and j_f is decreasing in gap and increasing
  in v: j_f >= following_cost(R_nom - s_lo, v_lo). Evaluated only at the last sample of each step
  (the others count 0); 0 if an entry lies in the range.
- courtesy, lane change: bound 0 (keeping the lane behind the same vehicles costs none).
Goal: step i only counts if the goal may not have been reached at step i - 1 (s_up < goal).
"""

from __future__ import annotations

import math

from planner.costs import following_cost
from planner.frenet import MIN_STRETCH
from planner.jit import leaf
from planner.occupancy import VEHICLE
from planner.search.checks import node_j

__all__ = ["envelope", "h_all"]

_INF = math.inf


def envelope(p) -> tuple[float, float, float]:
    """(a_hi, a_lo, j_hi) of the action set (module docstring) [m/s^2], [m/s^2], [m/s^3]."""
    a_hi = max(max(p.accel_targets_mps2), p.idm.a_max_mps2, p.velocity.a_max_mps2)
    a_lo = min(min(p.accel_targets_mps2), p.idm_min_accel_mps2, -p.velocity.d_max_mps2)
    j_hi = max(p.max_accel_change_mps2 / p.dt_s, p.velocity.j_max_mps3) * (1.0 + 1e-9)
    return a_hi, a_lo, j_hi


@leaf
def _vd_range(g, vdt, s_node, s_far):
    """(min, max) of v_d over the grid cells from s_node to s_far (the reachable s-range), and
    the cell of s_node."""
    vd = g.vd
    i0 = int((s_node - g.s0) / g.ds)
    i1 = int((s_far - g.s0) / g.ds) + 1
    nv = vd.shape[0]
    i0 = 0 if i0 < 0 else (nv - 1 if i0 >= nv else i0)
    i1 = nv if i1 > nv else i1
    if vdt.suf_min[i0] == vdt.suf_max[i0]:
        return vdt.suf_min[i0], vdt.suf_min[i0], i0
    vd_lo = vd_hi = vd[i0]
    for q in range(i0 + 1, i1):
        x = vd[q]
        if x < vd_lo:
            vd_lo = x
        if x > vd_hi:
            vd_hi = x
    return vd_lo, vd_hi, i0


@leaf
def _cells(g, s_a, s_b):
    """A sparse-table query over the grid cells of [s_a, s_b] (clamped to the grid): the level
    lv and the two overlapping windows' first cells q0, r0 (the range's min / max is that of
    table[lv, q0] and table[lv, r0])."""
    nv = g.vd.shape[0]
    q0 = int((s_a - g.s0) / g.ds)
    q1 = int((s_b - g.s0) / g.ds)
    q0 = 0 if q0 < 0 else (nv - 1 if q0 >= nv else q0)
    q1 = 0 if q1 < 0 else (nv - 1 if q1 >= nv else q1)
    cnt = q1 - q0 + 1
    lv = -1
    while cnt > 0:
        cnt >>= 1
        lv += 1
    return lv, q0, q1 - (1 << lv) + 1


@leaf
def _km_range(g, vdt, s_a, s_b):
    """The largest |metric curvature| over [s_a, s_b] (grid cells, clamped to the grid: the
    metric curvature is 0 beyond the frame, which the grid passes by 400 m)."""
    lv, q0, r0 = _cells(g, s_a, s_b)
    x0, x1 = vdt.km[lv, q0], vdt.km[lv, r0]
    return x0 if x0 > x1 else x1


@leaf
def _stretch(km, d_max, cos_heading):
    """(g, phi): the bounds ds / dsigma <= g (G1) and dsigma / ds <= phi (G2) for |kappa_m| <= km,
    |d| <= d_max and cos(theta_rel) >= cos_heading (phi = inf where cos_heading = 0 or d_max is
    unbounded)."""
    kd = km * d_max if km > 0.0 else 0.0
    f_lo = 1.0 - kd
    g = 1.0 / (f_lo if f_lo > MIN_STRETCH else MIN_STRETCH)
    phi = (1.0 + kd) / cos_heading if cos_heading > 0.0 and kd < _INF else _INF
    return g, phi


@leaf
def _v_up(v, a_pl, a_cap, j_hi, t_up, tau):
    """The envelope's upper speed v_up(tau) (module docstring): a rises from a+ = a_pl at j_hi
    until a_cap at t_up, then stays."""
    if tau <= t_up:
        return v + a_pl * tau + 0.5 * j_hi * tau * tau
    return v + a_pl * t_up + 0.5 * j_hi * t_up * t_up + a_cap * (tau - t_up)


@leaf
def _stop_caps(prm, cfg, occ, caps, k, lane, s_node, v, a, a_fl):
    """The stopping caps (module docstring) into caps[i - 1] = (C, B v_l^2 / b_l) for the
    remaining steps i while the node's leader now (single-lane road, lane keeping) is the
    leader at that step's node; returns (count, 2 B)."""
    n = cfg.n_sub
    T = cfg.n_steps
    base = lane * cfg.n_fine
    # the leader now: on a single-lane road it stays ahead while it is in the band
    agent = -1
    jk = node_j(cfg, k)
    idx = base + jk
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if occ.E[0, q] >= s_node:
            if occ.Ei[0, q] == 0:
                agent = occ.Ei[2, q]
            break
    if agent < 0 or cfg.terminal_check == 0:
        return 0, 0.0
    Bd = max(prm.terminal_decel_mps2, -a_fl)  # a >= a_fl on the whole path
    b_l = prm.accel_uncertainty_mps2
    g_front, g_tv = prm.gap_front_m, prm.gap_front_time_s
    dt = prm.dt_s
    j_hi = cfg.j_hi
    # s_up at the step ends (follow mode: ds = dsigma; v_up as in h_all, right endpoints)
    h = cfg.fine_dt
    a_pl = a if a > 0.0 else 0.0
    a_cap = cfg.a_hi if cfg.a_hi > a_pl else a_pl
    t_up = (a_cap - a_pl) / j_hi
    s_up = s_node
    m = 0
    n_caps = 0
    for i in range(1, T - k + 1):
        for _ in range(n):
            m += 1
            tau = m * h
            s_up += h * _v_up(v, a_pl, a_cap, j_hi, t_up, tau)
        Eq = -1
        ok = True
        idx = base + jk + i * n
        for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
            if occ.Ei[2, q] == agent:
                Eq = q
                break
            if occ.E[0, q] >= s_node:
                ok = False  # another obstacle may be between the ego and E
                break
        if Eq < 0 or not ok:
            break
        if occ.E[0, Eq] < s_up:  # the ego may be past E at this step's node: no cap here
            caps[n_caps, 0] = _INF
            caps[n_caps, 1] = 0.0
            n_caps += 1
            continue
        extra = 0.0
        if occ.Ei[1, Eq] == VEHICLE:
            if b_l <= 0.0:
                break
            vl = occ.E[2, Eq] if occ.E[2, Eq] > 0.0 else 0.0
            extra = Bd * vl * vl / b_l
        # the node's front gap includes g_tv v_k' >= g_tv v_lo(t_k') (v_lo closed form)
        tt = i * dt
        t_d = (a - a_fl) / j_hi
        if tt <= t_d:
            vl_n = v + a * tt - 0.5 * j_hi * tt * tt
        else:
            vl_n = v + a * t_d - 0.5 * j_hi * t_d * t_d + a_fl * (tt - t_d)
        cap = occ.E[0, Eq] - g_front - (g_tv * vl_n if vl_n > 0.0 else 0.0)
        # an ego at rest at the root's s may stay there closer (edges._at_rest)
        caps[n_caps, 0] = cfg.s_root if (cfg.rest_overlap == 1 and cap < cfg.s_root) else cap
        caps[n_caps, 1] = extra
        n_caps += 1
    return n_caps, 2.0 * Bd


@leaf
def _jensen(hb, tr, nj, suffix0, wv):
    """The velocity bound of track tr: the pointwise bounds alone (suffix0), or the largest over
    the step ends M_i of the prefix bound up to M_i (the greatest convex minorant of (0, 0),
    (M_1, Q_1), ...: the prefix-sum bounds' optimum) plus the pointwise bounds after it."""
    jen, hull, suf = hb.jen, hb.hull, hb.suf
    vel = suffix0
    nh = 1
    hull[0, 0] = 0.0
    hull[0, 1] = 0.0
    for r in range(nj):
        i_step = int(jen[tr, r, 0])
        M = jen[tr, r, 1]
        Q = jen[tr, r, 2]
        vdm = jen[tr, r, 3]
        while nh >= 2:
            x1, y1 = hull[nh - 2, 0], hull[nh - 2, 1]
            x2, y2 = hull[nh - 1, 0], hull[nh - 1, 1]
            if (y2 - y1) * (M - x1) >= (Q - y1) * (x2 - x1):
                nh -= 1
            else:
                break
        hull[nh, 0] = M
        hull[nh, 1] = Q
        nh += 1
        c = 0.0
        for q in range(nh - 1):
            x1, y1 = hull[q, 0], hull[q, 1]
            x2, y2 = hull[q + 1, 0], hull[q + 1, 1]
            x = vdm - (y2 - y1) / (x2 - x1)
            if x > 0.0:
                c += (x2 - x1) * x * x
        c = wv * c + suf[i_step]
        if c > vel:
            vel = c
    return vel


# One function for the per-sample recursion (~250 lines): the envelope, both position-bound
# tracks and the running sums live in registers across the samples; split into calls per
# sample, the state would go through memory and the search (which calls this per generated
# child) got slower.
@leaf
def h_all(prm, cfg, occ, g, vdt, bands, hb, k, lane, lc, s_node, d_node, v, a, cap):
    """Lower bound of the optimal cost-to-go from the node (k, band lane, running lateral
    manoeuvre lc, s, d, v, a) (module docstring) on the scene's cfg, occupancy, grid and its
    tables, bands (pack.SceneArrays); hb: the buffers (pack.HBuf).

    cap: the caller only needs to know whether the bound reaches cap (A* with an incumbent goal
    of cost g_inc passes g_inc - g: a node with g + h >= g_inc is never needed). Once the terms
    summed so far (acceleration, following and the pointwise velocity bounds of the steps done,
    each part of the final value: the velocity part is at least the sum of the pointwise
    bounds) reach cap, that partial sum is returned: still a lower bound of the cost-to-go, and
    >= cap. Below cap the result is the full bound."""
    T, n = cfg.n_steps, cfg.n_sub
    if k >= T or (k == 0 and cfg.n_sub0 != n):
        return 0.0  # a root step other than dt (PlannerParams.clock_steps): the bound below is per dt
    h = cfg.fine_dt
    dt = prm.dt_s
    j_hi = cfg.j_hi
    a_pl = a if a > 0.0 else 0.0
    a_cap = cfg.a_hi if cfg.a_hi > a_pl else a_pl
    a_fl = cfg.a_lo if cfg.a_lo < a else a
    # vd range over the reachable s-range (v_up <= v + a_cap tau; G1 with the scene's K)
    rem = (T - k) * dt
    s_far = s_node + cfg.s_gain * (v * rem + 0.5 * a_cap * rem * rem) + 1.0
    vd_lo, vd_hi, i0 = _vd_range(g, vdt, s_node, s_far)
    vd_arr, vd_mn, vd_mx = g.vd, vdt.mn, vdt.mx
    vd_s0, vd_ds = g.s0, g.ds
    nv = vd_arr.shape[0]
    goal = cfg.goal_s
    use_goal = goal != _INF
    # lane keeping on the reference line (one band at d = 0): s advances by the distance driven
    follow = cfg.single_lane == 1 and not lc and d_node == 0.0
    n_fine = cfg.n_fine
    base = lane * n_fine
    ptr, E, bptr, B = occ.ptr, occ.E, occ.bptr, occ.B
    s0f, tau_h = prm.follow_gap_s0_m, prm.follow_headway_s
    g_tv = prm.gap_front_time_s  # front gap gap_front + g_tv v (checks._check)
    # stopping caps per remaining step (the leader E at that step's node, module docstring)
    n_caps, two_b = 0, 0.0
    if follow:
        n_caps, two_b = _stop_caps(prm, cfg, occ, hb.caps, k, lane, s_node, v, a, a_fl)
    caps_buf, pv_buf, suf_buf, jen = hb.caps, hb.pv, hb.suf, hb.jen
    hh2 = 0.5 * h * h
    aup_sum = 0.0  # sum of a_up at the samples so far (for the right-sum slack)
    # closed-form envelope pieces
    t_up = (a_cap - a_pl) / j_hi  # a_up reaches a_cap
    t_dn = (a - a_fl) / j_hi  # a_dn reaches a_fl
    t_zero_dn = a / j_hi if a > 0.0 else 0.0  # a_dn <= 0 from here on
    t_acc0 = abs(a) / j_hi  # the acceleration bound is 0 from here on
    wts = prm.weights
    wv, wa, wf = wts.w_v * dt / n, wts.w_a * dt / n, wts.w_f * dt / n
    other = 0.0
    npv = 0  # pointwise velocity bounds (weighted), summed per step, in pv_buf
    pv_acc = 0.0
    pv_sum = 0.0  # sum of pv_buf
    # position bounds: track 0 over all bands, track 1 (multi-lane, lane keeping) in the node's
    # band only, valid while the ego never changes lanes; a change costs at least w_lc
    ntr = 1
    if cfg.single_lane == 0 and not lc and wts.w_lc > 0.0:
        ntr = 2
    # the stretch bounds (G1, G2) of each track over the reachable s-range
    if follow:
        g0, phi0, g1, phi1 = 1.0, 1.0, 1.0, 1.0
    else:
        km = _km_range(g, vdt, s_node, s_far)
        g0, phi0 = _stretch(km, cfg.d_abs_max, cfg.cos_heading)
        d1 = abs(d_node) if abs(d_node) > bands.dmax[lane] else bands.dmax[lane]
        g1, phi1 = _stretch(km, d1, 1.0)
    tU0 = tU1 = s_node
    ton0 = phi0 < _INF
    ton1 = True
    ti0 = ti1 = i0
    tvl0 = tvl1 = _INF  # running min of v_d over [s_k, max U]
    nj0 = nj1 = 0  # Jensen candidates (step index, M, Q_M, vd_min) per step end, in jen
    nb = cfg.n_bands
    vd_var = vd_lo != vd_hi
    s_k = s_node
    s_up = s_lo = s_node
    any_on = True
    v_lo_prev = v
    stopped = False
    m_total = (T - k) * n
    j_base = node_j(cfg, k)
    for m in range(1, m_total + 1):
        tau = m * h
        if use_goal and (m - 1) % n == 0 and s_up >= goal:
            break  # the path may have ended at the previous node
        aup_sum += a_cap if tau >= t_up else a_pl + j_hi * tau
        v_up = _v_up(v, a_pl, a_cap, j_hi, t_up, tau)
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
        s_up += g0 * h * v_up  # v_up is nondecreasing: right endpoint
        s_lo += h * (v_lo if v_lo < v_lo_prev else v_lo_prev)  # unimodal: min of endpoints (follow)
        v_lo_prev = v_lo
        if any_on:  # the position bound of each track, every sample
            any_on = False
            jj = j_base + m
            for tr in range(ntr):
                if tr == 0:
                    on, U_prev, ds_u = ton0, tU0, g0 * h * v_up
                else:
                    on, U_prev, ds_u = ton1, tU1, g1 * h * v_up
                if not on:
                    continue
                Uc = U_prev + ds_u
                best = -_INF  # the ego is in some band, behind that band's blocker
                for bb in range(nb):
                    b = bb if tr == 0 else lane
                    cb = _INF
                    idx = b * n_fine + jj
                    for q in range(bptr[idx], bptr[idx + 1]):
                        if B[0, q] > Uc:
                            cb = B[1, q]
                            break
                    if cb > best:
                        best = cb
                        if best == _INF:
                            break
                    if tr == 1:
                        break
                if best == _INF:  # a free band: no bound from here on
                    if tr == 0:
                        ton0 = False
                    else:
                        ton1 = False
                    continue
                best -= g_tv * v_lo  # the front gap grows with the speed (>= v_lo)
                if cfg.rest_overlap == 1 and best < cfg.s_root:  # at rest it may stay (edges._at_rest)
                    best = cfg.s_root
                U = Uc if Uc < best else best
                iu = int((U - vd_s0) / vd_ds)
                if iu >= nv:
                    iu = nv - 1
                if tr == 0:
                    tU0 = U
                    ti, tvl = ti0, tvl0
                else:
                    tU1 = U
                    ti, tvl = ti1, tvl1
                if tvl == _INF:
                    if iu >= ti:
                        mv = vd_arr[ti]
                        for q in range(ti + 1, iu + 1):
                            if vd_arr[q] < mv:
                                mv = vd_arr[q]
                        tvl = mv
                        ti = iu
                    else:
                        tvl = vd_arr[ti]
                elif iu > ti:
                    mv = vd_arr[ti + 1]
                    for q in range(ti + 2, iu + 1):
                        if vd_arr[q] < mv:
                            mv = vd_arr[q]
                    if mv < tvl:
                        tvl = mv
                    ti = iu
                if tr == 0:
                    ti0, tvl0 = ti, tvl
                else:
                    ti1, tvl1 = ti, tvl
                any_on = True
        i_step = (m - 1) // n
        if i_step < n_caps:
            C, extra = caps_buf[i_step, 0], caps_buf[i_step, 1]
            cap2 = two_b * (C - s_lo) + extra
            if cap2 < v_up * v_up:
                v_up = math.sqrt(cap2) if cap2 > 0.0 else 0.0
        # velocity, pointwise: v_d over the sample's own s-range [s_lo, s_up] (sparse tables)
        if vd_var:
            lv, q0, r0 = _cells(g, s_lo if follow else s_k, s_up)
            x0, x1 = vd_mn[lv, q0], vd_mn[lv, r0]
            lo_m = x0 if x0 < x1 else x1
            x0, x1 = vd_mx[lv, q0], vd_mx[lv, r0]
            hi_m = x0 if x0 > x1 else x1
        else:
            lo_m, hi_m = vd_lo, vd_hi
        if v_up < lo_m:
            x = lo_m - v_up
            pv_acc += wv * x * x
        elif v_lo > hi_m:
            x = v_lo - hi_m
            pv_acc += wv * x * x
        # acceleration
        acc_zero = tau >= t_acc0
        if not acc_zero:
            if a > 0.0:
                x = a - j_hi * tau
                other += wa * x * x
            elif v_lo > 0.0:
                x = -a - j_hi * tau
                other += wa * x * x
        if m % n == 0:
            pv_buf[npv] = pv_acc
            npv += 1
            pv_sum += pv_acc
            pv_acc = 0.0
            if other + pv_sum >= cap:
                return other + pv_sum  # a lower bound of the full value, enough for the caller
        if follow and m % n == 0:  # following, at the last sample of each step
            idx = base + j_base + m
            R = R_nom = _INF
            for q in range(ptr[idx], ptr[idx + 1]):
                if E[0, q] >= s_lo:
                    R, R_nom = E[0, q], E[3, q]
                    break
            if R != _INF and R > s_up:
                other += wf * following_cost(R_nom - s_lo, v_lo, s0f, tau_h)
        if m % n == 0 and any_on:  # velocity, prefix bound behind the obstacles (Jensen)
            if ton0:
                jen[0, nj0, 0] = m // n
                jen[0, nj0, 1] = m
                jen[0, nj0, 2] = (phi0 * (tU0 - s_node) + hh2 * aup_sum) / h
                jen[0, nj0, 3] = tvl0
                nj0 += 1
            if ntr == 2 and ton1:
                jen[1, nj1, 0] = m // n
                jen[1, nj1, 1] = m
                jen[1, nj1, 2] = (phi1 * (tU1 - s_node) + hh2 * aup_sum) / h
                jen[1, nj1, 3] = tvl1
                nj1 += 1
        elif not follow and not any_on and acc_zero and tau >= t_zero_dn:
            # all later bounds are 0 if v_up (nondecreasing) and v_lo (nonincreasing) lie on
            # either side of every v_d of the reachable s-range [vd_lo, vd_hi]
            if v_up >= vd_hi and v_lo <= vd_lo:
                break
    pv_buf[npv] = pv_acc
    npv += 1
    # suffix[i] = sum of pv[i:]
    suf_buf[npv] = 0.0
    for i in range(npv - 1, -1, -1):
        suf_buf[i] = suf_buf[i + 1] + pv_buf[i]
    vel0 = _jensen(hb, 0, nj0, suf_buf[0], wv)
    if ntr == 2:
        vel1 = _jensen(hb, 1, nj1, suf_buf[0], wv)
        alt = wts.w_lc + vel0
        return other + (vel1 if vel1 < alt else alt)
    return other + vel0
