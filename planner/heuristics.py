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

- velocity: v(tau) in [v_lo, v_up], v_d(s) in [vd_min(tau), vd_max(tau)], the range of v_d over
  the sample's own s-interval [s_lo(tau), s_up(tau)] (below; on roads with several lanes or
  during a lateral manoeuvre, where Frenet progress is not the distance driven, [s_k, s_up(tau)]),
  so (v - v_d)^2 >= dist([v_lo, v_up], [vd_min, vd_max])^2 ("accelerating at the limit to v_d").
  The range is a sparse-table query (O(1) per sample) on the scene's v_d grid.
- acceleration: for a_k > 0, a(tau) >= a_k - j_hi tau, so a^2 >= max(0, a_k - j_hi tau)^2; for
  a_k < 0 the same mirrored, but 0 once v_lo(tau) = 0 (a stop may end the braking at once).
- velocity behind the obstacles. A position bound U_m >= s(tau_m) at every sample m:
  U_0 = s_k, U_m = min(U_{m-1} + ds_m, max over bands b of B_b), where ds_m = g h v_up(tau_m)
  is the largest progress since the last sample (g = 1 on single-lane roads, else
  Scene.s_gain for the Frenet progress of lane changes on curves) and B_b is the smallest
  rear - gap_front - gap_front_time v_lo(tau_m) of the entries X of band b (not rear traffic)
  at sample m with front_X + L + gap_rear > U_{m-1} + ds_m (the checked front gap is
  gap_front + gap_front_time v, and v >= v_lo). Such an X cannot be behind the ego (that needs
  s >= front_X + L + gap_rear) and overlapping it is a collision, so an ego in band b is behind
  it; the ego is always checked in at least one band (lane keeping: its band; lane changes:
  every band closer than ~2.2 m, and the nearest centre is at most half a lane away). A band
  without such an entry ends the bound. On multi-lane roads a second bound uses the node's
  band only: valid if the ego never changes lanes; otherwise the path pays w_lc at least, so
  the velocity part is min(bound_own_band, w_lc + bound_all_bands).
  From U to speeds: the right sum of sampled speeds exceeds the integral by
  sum_m int (sigma - tau_{m-1}) a(sigma) dsigma <= h^2 / 2 sum_m a_up(tau_m) (a <= a_up,
  nondecreasing), so sum_{m<=M} v_m <= Q_M = (U_M - s_k + h^2 / 2 sum_m a_up(tau_m)) / h.
  With vd_min the minimum of v_d over [s_k, max U] (the samples' positions), the minimum of
  sum_m max(0, vd_min - v_m)^2 (convex, nonincreasing; v >= 0 dropped: a relaxation) under the
  prefix-sum bounds at the step ends M_1 < M_2 < ... is reached at the slopes of the greatest
  convex minorant of (0, 0), (M_1, Q_1), ... (Jensen per segment). The velocity bound is the
  largest, over the step ends M_i, of this bound for the prefix up to M_i plus the pointwise
  bounds of the samples after it, and the pointwise bounds alone.
- stopping cap (single-lane roads, lane keeping): every node k' checks that the ego can stop
  behind its leader's worst case, C - s_k' >= v_k'^2 / (2 b_t) - v_l^2 / (2 b_l) with
  C = rear - gap_front - gap_front_time v_lo(t_k') (only while Scene.terminal_check; the node's
  front gap is gap_front + gap_front_time v_k', and v_k' >= v_lo(t_k')). With B = max(b_t, -a_lo) and
  v_k'^2 >= v(tau)^2 - 2 B (s_k' - s(tau)) this gives, for every sample tau before k',
  v(tau)^2 <= 2 B (C - s_lo(tau)) + B v_l^2 / b_l (no v_l term for static obstacles), used with
  the node ending the sample's step when E is that node's leader (no other entry between the
  ego and E). v_up is capped by it and stays an upper bound of v.
- jerk: j_jerk >= 0 (bound 0: no constraint of this relaxation forces a change of a).
- following (single-lane roads, lane keeping; the leader's worst-case prediction is fixed):
  with s in [s_lo, s_up] (integrals of v_lo, v_up; s_lo scaled by 0.75, s_up by s_gain), if no
  entry's rear lies in [s_lo, s_up] the gap is at most R_nom - s_lo (R: first worst-case rear
  >= s_lo, the leader of every s in the range; R_nom its nominal rear, which the cost uses),
  the desired gap at least s0 + tau v_lo, and j_f is decreasing in gap and increasing in v:
  j_f >= following_cost(R_nom - s_lo, v_lo). Evaluated only at the last sample of each step
  (the others count 0); 0 if an entry lies in the range.
- courtesy, lane change: bound 0 (keeping the lane behind the same vehicles costs none).
Goal: step i only counts if the goal may not have been reached at step i - 1 (s_up < goal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.costs import following_cost
from planner.expansion import Node
from planner.params import PlannerParams
from planner.prediction import VEHICLE, Scene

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


class _PosBound:
    """The state of the recursion U_m of the module docstring over a set of bands (advanced
    inline in h_all), with the running minimum of v_d over [s_k, max U] and the Jensen
    candidates (step index, weighted bound)."""

    __slots__ = ("U", "on", "vl", "i", "blks", "jensen")

    def __init__(self, s: float, i0: int, blks: list) -> None:
        self.U = s
        self.on = True
        self.i = i0
        self.vl = math.inf
        self.blks = blks
        self.jensen: list[tuple[int, int, float, float]] = []  # (step, M, Q_M, vd_min) per step end


def _blockers(sc: Scene, band: int) -> list[list[tuple[float, float]]]:
    """Per fine index: (front + L + gap_rear, rear - gap_front) of the entries that are not rear
    traffic, in rear order (cached on the scene; the U_m recursion of h_all)."""
    cache = sc.__dict__.setdefault("_blockers", {})
    if band not in cache:
        lr = sc.ego_length_m + sc.params.gap_rear_m
        gf = sc.params.gap_front_m
        cache[band] = [[(e.front_m + lr, e.rear_m - gf) for e in lst if not e.rear] for lst in sc.occ[band]]
    return cache[band]


def _vd_tables(sc: Scene) -> tuple[list[list[float]], list[list[float]]]:
    """Sparse tables of vd_list: mn[q][i] / mx[q][i] = min / max of vd_list[i : i + 2^q]
    (range queries in O(1) for the per-sample desired-speed range of h_all; cached)."""
    t = sc.__dict__.get("_vd_tables")
    if t is None:
        mn, mx = [list(sc.vd_list)], [list(sc.vd_list)]
        w = 1
        while 2 * w <= len(sc.vd_list):
            a, b = mn[-1], mx[-1]
            mn.append([x if x < y else y for x, y in zip(a, a[w:], strict=False)])
            mx.append([x if x > y else y for x, y in zip(b, b[w:], strict=False)])
            w *= 2
        t = sc._vd_tables = (mn, mx)
    return t


def h_zero(node: Node, sc: Scene, hb: HeuristicBounds) -> float:
    """h_0 = 0."""
    return 0.0


def h_all(node: Node, sc: Scene, hb: HeuristicBounds, cap: float = math.inf) -> float:
    """Lower bound of the optimal cost-to-go from `node` (module docstring).

    cap: the caller only needs to know whether the bound reaches cap (A* with an incumbent
    goal of cost g_inc passes g_inc - g: a node with g + h >= g_inc is never needed). Once the
    terms summed so far (acceleration, following and the pointwise velocity bounds of the steps
    done, each part of the final value: the velocity part is at least the sum of the pointwise
    bounds) reach cap, that partial sum is returned: still a lower bound of the cost-to-go, and
    >= cap. Below cap the result is the full bound."""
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
    gain = sc.s_gain
    s_far = node.s + gain * (v * rem + 0.5 * a_cap * rem * rem) + 1.0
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
    follow = sc.single_lane and not node.lc
    lists = sc.occ[node.lane]
    s0f, tau_h = p.follow_gap_s0_m, p.follow_headway_s
    g_front = p.gap_front_m
    g_tv = getattr(p, "gap_front_time_s", 0.0)  # front gap gap_front + g_tv v (expansion._check)
    # the leader now: on a single-lane road it stays ahead while it is in the band
    leader = None
    if follow:
        for e in lists[k * n]:
            if e.rear_m >= node.s:
                if not e.rear:
                    leader = e.agent
                break

    # stopping caps per remaining step (the leader E at that step's node, module docstring)
    caps: list[tuple[float, float] | None] = []
    if leader is not None and sc.terminal_check:
        B = max(p.terminal_decel_mps2, -hb.a_lo)
        b_l = p.accel_uncertainty_mps2
        for i in range(1, T - k + 1):
            E = None
            ok = True
            for e in lists[(k + i) * n]:
                if e.agent == leader:
                    E = e
                    break
                if e.rear_m >= node.s:
                    ok = False  # another obstacle may be between the ego and E
                    break
            if E is None or not ok:
                break
            extra = 0.0
            if E.kind == VEHICLE:
                if b_l <= 0.0:
                    break
                vl = E.v_lo_mps if E.v_lo_mps > 0.0 else 0.0
                extra = B * vl * vl / b_l
            # the node's front gap includes g_tv v_k' >= g_tv v_lo(t_k') (v_lo closed form)
            tt = i * p.dt_s
            t_d = (a - a_fl) / j_hi
            if tt <= t_d:
                vl_n = v + a * tt - 0.5 * j_hi * tt * tt
            else:
                vl_n = v + a * t_d - 0.5 * j_hi * t_d * t_d + a_fl * (tt - t_d)
            caps.append((E.rear_m - g_front - (g_tv * vl_n if vl_n > 0.0 else 0.0), extra))
        n_caps = len(caps)
        two_b = 2.0 * B
    else:
        n_caps = 0
        two_b = 0.0
    hh2 = 0.5 * h * h
    aup_sum = 0.0  # sum of a_up at the samples so far (for the right-sum slack)
    # closed-form envelope pieces
    t_up = (a_cap - a_pl) / j_hi  # a_up reaches a_cap
    t_dn = (a - a_fl) / j_hi  # a_dn reaches a_fl
    t_zero_dn = a / j_hi if a > 0.0 else 0.0  # a_dn <= 0 from here on
    t_acc0 = abs(a) / j_hi  # the acceleration bound is 0 from here on
    wv, wa, wf = w.w_v * p.dt_s / n, w.w_a * p.dt_s / n, w.w_f * p.dt_s / n
    other = 0.0
    pv: list[float] = []  # pointwise velocity bounds (weighted), summed per step
    pv_acc = 0.0
    pv_sum = 0.0  # sum of pv
    # position bounds: over all bands, and (multi-lane, lane keeping) in the node's band only,
    # valid while the ego never changes lanes; a change costs at least w_lc (module docstring)
    blk_all = sc.__dict__.get("_blockers_all")
    if blk_all is None:
        blk_all = sc._blockers_all = [_blockers(sc, b) for b in sc.bands]
    tracks = [_PosBound(node.s, i0, blk_all)]
    if not sc.single_lane and not node.lc and w.w_lc > 0.0:
        tracks.append(_PosBound(node.s, i0, [_blockers(sc, node.lane)]))
    vd_list = sc.vd_list
    vd_s0, vd_ds = sc.vd_s0, sc.vd_ds
    vd_var = vd_lo != vd_hi
    s_k = node.s
    if vd_var:
        vd_mn, vd_mx = _vd_tables(sc)
    s_up = s_lo = node.s
    any_on = True
    # lane keeping only (single lane, no lateral manoeuvre): s advances by exactly the distance
    u_gain = 1.0 if follow else gain
    v_lo_prev = v
    stopped = False
    m_total = (T - k) * n
    j_base = k * n
    for m in range(1, m_total + 1):
        tau = m * h
        if use_goal and (m - 1) % n == 0 and s_up >= goal:
            break  # the path may have ended at the previous node
        aup_sum += a_cap if tau >= t_up else a_pl + j_hi * tau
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
        s_up += gain * h * v_up  # v_up is nondecreasing: right endpoint
        s_lo += 0.75 * h * (v_lo if v_lo < v_lo_prev else v_lo_prev)  # unimodal: min of endpoints
        v_lo_prev = v_lo
        if any_on:  # the position bound, every sample (_PosBound.advance, inlined)
            any_on = False
            jj = j_base + m
            ds_u = u_gain * h * v_up
            for tr in tracks:
                if not tr.on:
                    continue
                Uc = tr.U + ds_u
                best = -math.inf  # the ego is in some band, behind that band's blocker
                for blk in tr.blks:
                    cb = math.inf
                    for fl, c in blk[jj]:
                        if fl > Uc:
                            cb = c
                            break
                    if cb > best:
                        best = cb
                        if best == math.inf:
                            break
                if best == math.inf:
                    tr.on = False  # a free band: no bound from here on
                    continue
                best -= g_tv * v_lo  # the front gap grows with the speed (>= v_lo)
                U = Uc if Uc < best else best
                tr.U = U
                iu = int((U - vd_s0) / vd_ds)
                if iu >= nv:
                    iu = nv - 1
                ti = tr.i
                if tr.vl == math.inf:
                    if iu >= ti:
                        mv = min(vd_list[ti : iu + 1])
                        tr.vl = mv
                        tr.i = iu
                    else:
                        tr.vl = vd_list[ti]
                elif iu > ti:
                    mv = min(vd_list[ti + 1 : iu + 1])
                    if mv < tr.vl:
                        tr.vl = mv
                    tr.i = iu
                any_on = True
        i_step = (m - 1) // n
        if i_step < n_caps:
            C, extra = caps[i_step]
            cap2 = two_b * (C - s_lo) + extra
            if cap2 < v_up * v_up:
                v_up = math.sqrt(cap2) if cap2 > 0.0 else 0.0
        # velocity, pointwise: v_d over the sample's own s-range [s_lo, s_up]
        if vd_var:
            q0 = int(((s_lo if follow else s_k) - vd_s0) / vd_ds)
            q1 = int((s_up - vd_s0) / vd_ds)
            q0 = 0 if q0 < 0 else (nv - 1 if q0 >= nv else q0)
            q1 = 0 if q1 < 0 else (nv - 1 if q1 >= nv else q1)
            lv = (q1 - q0 + 1).bit_length() - 1
            r0, r1 = q1 - (1 << lv) + 1, vd_mn[lv]
            lo_m = r1[q0] if r1[q0] < r1[r0] else r1[r0]
            r1 = vd_mx[lv]
            hi_m = r1[q0] if r1[q0] > r1[r0] else r1[r0]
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
            pv.append(pv_acc)
            pv_sum += pv_acc
            pv_acc = 0.0
            if other + pv_sum >= cap:
                return other + pv_sum  # a lower bound of the full value, enough for the caller
        if follow and m % n == 0:
            lst = lists[k * n + m]
            # following, at the last sample of each step
            R = R_nom = math.inf
            for e in lst:
                if e.rear_m >= s_lo:
                    R, R_nom = e.rear_m, e.rear_nom_m
                    break
            if R != math.inf and R > s_up:
                other += wf * following_cost(R_nom - s_lo, v_lo, s0f, tau_h)
        if m % n == 0 and any_on:
            # velocity, prefix bound behind the obstacles (Jensen)
            for tr in tracks:
                if tr.on:
                    tr.jensen.append((m // n, m, (tr.U - node.s + hh2 * aup_sum) / h, tr.vl))
        elif not follow and not any_on and acc_zero and tau >= t_zero_dn:
            # all later bounds are 0 if v_up (nondecreasing) and v_lo (nonincreasing) lie on
            # either side of every v_d of the reachable s-range [vd_lo, vd_hi]
            if v_up >= vd_hi and v_lo <= vd_lo:
                break
    pv.append(pv_acc)
    suffix = [0.0] * (len(pv) + 1)
    for i in range(len(pv) - 1, -1, -1):
        suffix[i] = suffix[i + 1] + pv[i]
    vels = []
    for tr in tracks:
        vel = suffix[0]
        hull = [(0, 0.0)]
        for i_step, M, Q, vdm in tr.jensen:
            # greatest convex minorant of (0, 0), (M_i, Q_i): the prefix-sum bounds' optimum
            while len(hull) >= 2:
                (x1, y1), (x2, y2) = hull[-2], hull[-1]
                if (y2 - y1) * (M - x1) >= (Q - y1) * (x2 - x1):
                    hull.pop()
                else:
                    break
            hull.append((M, Q))
            c = 0.0
            for (x1, y1), (x2, y2) in zip(hull, hull[1:], strict=False):
                x = vdm - (y2 - y1) / (x2 - x1)
                if x > 0.0:
                    c += (x2 - x1) * x * x
            c = wv * c + suffix[i_step]
            if c > vel:
                vel = c
        vels.append(vel)
    if len(vels) == 2:
        return other + min(vels[1], w.w_lc + vels[0])
    return other + vels[0]
