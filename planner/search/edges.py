"""Node expansion: the actions of the paper, the action selection of each variant, forward
simulation with kinematic and collision checks at the fine step (compiled; `expand_node`; the
occupancy queries and checks it calls: planner.search.checks).

Actions (planner/params.py has the numbers):
- acceleration targets a_i, constant jerk (a_i - a_k)/dt, only where |a_i - a_k| <= 1.9 m/s^2
  (a root beyond [min a_i - 1.9, max a_i + 1.9], after emergency braking, selects from the
  nearest end of that range; its edges still start from its own a_k);
  a step that would drive v below 0 stops there and stands;
- IDM target a_idm (leader in the node's band closer than max(follow_range, follow_time v)),
  clipped to [max(idm_min, a_k - 1.9), a_k + 1.9];
- velocity targets v_d (desired speed at s) and v_0 = 0, jerk-limited profile, only where
  reached within dt (and without exceeding the jerk limit);
- lane changes to the band left / right (Pure Pursuit, models.pure_pursuit.rollout) combined
  with the acceleration targets (1.9 rule), started only at v >= lane_change_min_speed (Pure
  Pursuit makes no lateral progress when standing); a started change continues (with any
  acceleration target) until |d - d_target| < lane_change_done_m. A root off its lane centre
  (a change started in an earlier cycle) may return to the centre or go on to the neighbour
  band on that side.

Selection (`Sel`, nodes.ActionSelection): proposed = IDM while following with the 0.5 m/s^2
exclusion of nearby a_i, velocity targets, lane changes only where MOBIL says change (safe and
incentive, on the scene predicted PlannerParams.mobil_anticipation_s ahead); passive (Lenz
2016) = every applicable action, no exclusion, no MOBIL; baseline (Hubmann 2016 / Speidel 2019)
= acceleration targets and lane changes only.

A child is generated only if every fine sample (t_k + m h, m = 1..n) passes: band exists,
lateral acceleration v^2 |kappa| <= lat_accel_max (lane keeping; Pure Pursuit checks its own
limits), and no prediction entry's worst case overlaps the ego box [s - L - gap_rear,
s + gap_front + gap_front_time v] in the bands it occupies (during a lane change: a band whose
centre is closer than W_ego/2 + lat_margin + 1 m, about an agent's half width). Rear traffic
(agent_prediction's `rear` flag) counts only once it is ahead of the ego, except in the target band
of a lane change. At the child node the ego must be able to stop behind its leader's worst
case (`can_stop`, terminal_decel), so the horizon never ends in an unavoidable collision.
Following cost, IDM and MOBIL use the leaders' nominal (constant-velocity) predictions.

Layout (planner.search.pack): entries of band b at fine index j are the occupancy columns
occ.E[:, ptr[b * n_fine + j] : ptr[b * n_fine + j + 1]] in rear order: E = (rear, front, v_lo,
rear_nom, front_nom, v_nom), Ei = (rear-traffic flag, kind, agent id). A child's state (s, d,
theta, kappa, v, a), weighted terms, cost and (lane, target, lc, action code) go to the work
buffers w.cst, w.cterm, w.cg, w.cint; action code = kind * 16 + index of the acceleration target.
"""

from __future__ import annotations

import math

import numpy as np

from planner.costs import consistency_term, edge_terms_into, following_cost
from planner.frenet import to_reference_s
from planner.jit import leaf
from planner.models.idm import idm_accel
from planner.models.pure_pursuit import rollout
from planner.models.transitions import const_jerk_sample, profile_phases, profile_sample, stop_time
from planner.search.checks import (
    _COLLIDE,
    _NONE,
    _can_stop,
    _check,
    _courtesy,
    _ends_no_later,
    _in_zone,
    _mobil_ok,
    _must_leave,
    band_at,
    grid_at,
    leader,
    leave_urgency,
    node_j,
    snap,
    step_samples,
)

__all__ = ["ACTION_KINDS", "A_ROOT", "expand_node"]

_INF = math.inf

# action codes: kind * 16 + index of the acceleration target
A_ACCEL, A_IDM, A_VD, A_V0, A_LC, A_LCL, A_LCR, A_ROOT = 0, 1, 2, 3, 4, 5, 6, 7
ACTION_KINDS = ("accel", "idm", "v_d", "v_0", "lc", "lc_left", "lc_right", "root")

@leaf
def _terms(prm, out, dt, mean_f, jc, mean_v, mean_a, mean_jerk, started, g0):
    """The weighted terms of an edge of dt seconds into out (costs.edge_terms); returns g0 + J_edge."""
    edge_terms_into(prm.weights, dt, mean_f, jc, mean_v, mean_a, mean_jerk, started, out)
    return g0 + out[0] + out[1] + out[2] + out[3] + out[4] + out[5]


@leaf
def _at_rest(cfg, s, v):
    """A sample at rest where the ego is now (the root's s), with PlannerParams.at_rest_overlap_only:
    standing still cannot be made safer,
    so there only an overlap with an entry's worst case is a collision, not the safety gaps
    or the stopping check. A crossing car predicted to pass 0.9 m in front of an ego waiting at a
    junction's entry, or a prediction that moved a few centimetres closer than the gap the
    ego had stopped at, made every plan from rest infeasible: no_solution, and the fallback
    stood there as well (bs3d_junction_2 s1: 80 such cycles in 18 s). It holds for the
    Pure-Pursuit samples as well: an off-centre root has those children only, and one at rest
    1.33 m off its lane's centre inside a junction found no plan for 649 cycles (drt_junction_2
    x1.5 s1, the rule for lane keeping alone)."""
    return cfg.rest_overlap == 1 and v <= 1e-9 and s <= cfg.s_root + 1e-6


@leaf
def _box_limits(prm, cfg, s, v):
    """[rear_lim, front_lim] of a sample's check (lane keeping and Pure Pursuit): the ego's box
    with the safety gaps, or without them at rest where the ego is now (`_at_rest`)."""
    L = cfg.ego_length
    if _at_rest(cfg, s, v):
        return s - L, s
    return s - L - prm.gap_rear_m, s + prm.gap_front_m + prm.gap_front_time_s * v


@leaf
def _keep_child(prm, cfg, occ, bands, g, k, band, g0, ss, vs, as_, n, jerk_sq, out_state, out_terms):
    """Check and cost a lane-keeping edge given its fine samples ss, vs, as_ (m = 1..n) on the
    grid g; fills out_state (s, d, theta, kappa, v, a) and out_terms; returns g0 + its cost, or
    -1.0 if rejected."""
    ptr = occ.ptr
    n_fine = cfg.n_fine
    j0 = node_j(cfg, k)
    base = band * n_fine
    # the end sample first: most rejections happen there
    s, v = ss[n - 1], vs[n - 1]
    idx = base + j0 + n
    e_end = _NONE
    if ptr[idx + 1] > ptr[idx]:
        lo, hi = _box_limits(prm, cfg, s, v)
        e_end = _check(occ, idx, s, lo, hi, True)
    if e_end == _COLLIDE or (not _at_rest(cfg, s, v) and not _can_stop(prm, cfg, occ, e_end, s, v)):
        return -1.0
    qseg = band_at(bands, band, s)
    if qseg < 0:
        return -1.0
    leave = bands.leave[qseg]
    if s > leave - prm.leave_room_m and s > ss[0] - vs[0] * cfg.fine_dt + 0.5:
        # beyond this point a band that must be left is left by a lane change only: lane keeping
        # keeps the room a change from standstill needs (creeping at most 0.5 m per edge)
        return -1.0
    s0f, tau = prm.follow_gap_s0_m, prm.follow_headway_s
    lat_max = prm.lat_accel_max_mps2
    vmax = vs[0]
    for m in range(1, n):
        if vs[m] > vmax:
            vmax = vs[m]
    curvy = vmax > cfg.v_lat_min  # else v^2 |kappa| <= lat_accel_max at every sample
    has_vdc = cfg.has_vd_const == 1
    vd_c = cfg.vd_const
    sum_f = sum_v = sum_a = sum_l = 0.0
    j = j0
    for m in range(n):
        s, v, a = ss[m], vs[m], as_[m]
        j += 1
        if curvy and v * v * abs(grid_at(g, g.kap, s)) > lat_max:
            return -1.0
        if leave < _INF:
            sum_l += leave_urgency(prm, leave - s, v)
        idx = base + j
        if ptr[idx + 1] > ptr[idx]:
            if m == n - 1:
                e = e_end
            else:
                lo, hi = _box_limits(prm, cfg, s, v)
                e = _check(occ, idx, s, lo, hi, True)
            if e == _COLLIDE:
                return -1.0
            if e >= 0:
                sum_f += following_cost(occ.E[3, e] - s, v, s0f, tau)
        x = v - (vd_c if has_vdc else grid_at(g, g.vd, s))
        sum_v += x * x
        sum_a += a * a
    s, v, a = ss[n - 1], vs[n - 1], as_[n - 1]
    if e_end >= 0:
        jc = _courtesy(prm, cfg, occ, band, j, s, v, occ.E[3, e_end] - s, occ.E[5, e_end])
    else:
        jc = _courtesy(prm, cfg, occ, band, j, s, v, _INF, 0.0)
    dt = n * cfg.fine_dt
    gc = _terms(prm, out_terms, dt, sum_f / n, jc, sum_v / n, sum_a / n, jerk_sq, False, g0)
    if sum_l > 0.0:
        x = dt * prm.weights.w_leave * sum_l / n
        out_terms[5] += x
        gc += x
    out_state[0] = s
    out_state[1] = bands.segs[qseg, 2]
    out_state[2] = 0.0
    out_state[3] = grid_at(g, g.kap, s)
    out_state[4] = v
    out_state[5] = a
    return gc


@leaf
def _mean_sq_jerk(a0, as_, n, h):
    """j_jerk of an edge from its fine samples: the mean squared finite-difference jerk of the
    accelerations as_[:n] (every h from a0); the velocity profiles' edges and edges that come to
    rest."""
    jsq = 0.0
    prev = a0
    for m in range(n):
        x = (as_[m] - prev) / h
        jsq += x * x
        prev = as_[m]
    return jsq / n


@leaf
def _accel_samples(prm, cfg, n, s, v, a, a_t, ss, vs, as_):
    """The n fine samples (ss, vs, as_) of the constant-jerk edge to a_t, standing still from
    the first v = 0 on; returns its j_jerk: the squared jerk, or for an edge that comes to rest
    the mean squared finite-difference jerk (`_mean_sq_jerk`): the step of its acceleration to 0
    at standstill counts (the constant jerk alone left it free, so stopping at -2.8 m/s^2 and
    jumping to 0 looked as cheap as ramping the braking out)."""
    h = cfg.fine_dt
    dt = n * h
    jerk = (a_t - a) / dt
    t_stop = stop_time(v, a, jerk, dt)
    s_stop = 0.0
    if t_stop >= 0.0:
        s_stop = const_jerk_sample(s, v, a, jerk, t_stop)[0]
    for m in range(1, n + 1):
        t = m * h if m < n else dt
        if t_stop >= 0.0 and t >= t_stop:
            ss[m - 1] = s_stop
            vs[m - 1] = 0.0
            as_[m - 1] = 0.0
        else:
            ss[m - 1], vs[m - 1], as_[m - 1] = const_jerk_sample(s, v, a, jerk, t)
    if t_stop < 0.0:
        return jerk * jerk
    return _mean_sq_jerk(a, as_, n, h)


@leaf
def _reachable(prm, dt, v, a, v_t):
    """Necessary condition for a jerk-limited profile (v, a) -> (v_t, 0) within dt: the largest
    velocity change that ends at a = 0 after time dt with |jerk| <= j_max, acceleration limits
    ignored (so this is a superset): peak a_p = (j dt + a) / 2, dv = a_p^2 / j - a^2 / (2 j)."""
    jm = prm.velocity.j_max_mps3
    ap = 0.5 * (jm * dt + a)
    up = (ap * ap / jm - a * a / (2.0 * jm)) if ap > 0.0 else -_INF
    an = 0.5 * (jm * dt - a)
    dn = (an * an / jm - a * a / (2.0 * jm)) if an > 0.0 else -_INF
    return v - dn - 1e-9 <= v_t <= v + up + 1e-9


@leaf
def _profile_samples(prm, cfg, n, s0, v0, a0, v_t, ss, vs, as_, ph, segbuf):
    """The n fine samples of the velocity-target edge to v_t (ss, vs, as_); returns its mean
    squared jerk, or -1.0 where the profile does not end within the edge (or exceeds the jerk
    limit) or would undershoot below 0 m/s."""
    h = cfg.fine_dt
    dt = n * h
    if not _reachable(prm, dt, v0, a0, v_t):
        return -1.0
    nph, dur, s_end, vt, exceeded = profile_phases(v0, a0, v_t, prm.velocity, ph, segbuf)
    if dur > dt + 1e-9 or exceeded:
        return -1.0
    for m in range(1, n + 1):
        t = m * h if m < n else dt
        so, v, a = profile_sample(ph, nph, dur, s_end, vt, t)
        if v < -1e-9:
            return -1.0
        ss[m - 1] = s0 + so
        vs[m - 1] = v if v > 0.0 else 0.0
        as_[m - 1] = a
    return _mean_sq_jerk(a0, as_, n, h)


@leaf
def _body_gap(d, d_b, th, L, w):
    """Lateral distance [m] from a band's centre line (at d_b) to the nearest point of the ego's
    body: its front bumper's centre at d, heading th relative to the path, length L behind the
    bumper, width w. Heading away from the band, the rear trails towards it by L sin |th|: at
    1.5 m/s in a lane change at 0.3 rad the rear corner stayed 1.45 m nearer the lane being left
    than the bumper, and a car arriving there at 10 m/s hit it while only the bumper's distance
    was checked (drt_lanechange_7 x1.5 s2)."""
    sep = d - d_b
    trail = L * math.sin(th) if sep > 0.0 else -L * math.sin(th)
    return abs(sep) - 0.5 * w * math.cos(th) - (trail if trail > 0.0 else 0.0)


@leaf
def _trailing_hit(occ, idx, rear, front, v):
    """Whether a vehicle of list idx closing in on the ego (nominal speed above the ego's v by
    more than 1 m/s) overlaps [rear, front] in its worst case: the check of a band that only the
    ego's trailing body is over (`_body_gap`). A car standing or queueing behind the ego there
    is not counted: it does not drive into the rear swinging out of its lane (the ego left a
    queue at a lane end with its follower 2 m behind: a10kw_roundabout_2 x1.5 s1)."""
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if occ.E[5, q] > v + 1.0 and occ.E[1, q] > rear and occ.E[0, q] < front:
            return True
    return False


@leaf
def _lc_samples(prm, cfg, occ, bands, g, ro, nro, k, lane, target, st, d_o, d_t, started):
    """The checks and sums of a lane-change edge at its fine samples (every ratio-th of the
    nro rollout steps in ro, and the last one), from band `lane` (centre d_o) towards band
    `target` (centre d_t): returns (passed, samples, sum of j_f, of j_v, of j_a, the last
    leader entries in the origin and target bands)."""
    ptr = occ.ptr
    segs = bands.segs
    n_fine = cfg.n_fine
    s0f, tau = prm.follow_gap_s0_m, prm.follow_headway_s
    same = lane == target
    # the ego's body overlaps a band's vehicles (~0.9 m half width) while _body_gap < this
    thr = prm.lat_margin_m + 1.0
    L, w = cfg.ego_length, cfg.ego_width
    half = 0.5 * abs(d_t - d_o)  # the ego's centre is in the origin lane while within this
    # Settling on the centre of the band it is in (an off-centre root and its continuation), the
    # ego may still overlap the neighbour band on the side of d, the one it came from: checked,
    # its vehicles behind the ego included (for them the ego is in another lane). Without it the
    # car being overtaken was not checked once the reference lane had switched to the target
    # lane mid-change (a box collision, a10kw_lanechange_3 x1.5).
    sb = -1
    d_s = 0.0
    half_s = 0.0
    if same:
        sb = bands.left[lane] if st[1] > d_o else bands.right[lane]
        if sb >= 0:
            qs = band_at(bands, sb, st[0])
            if qs >= 0:
                d_s = segs[qs, 2]
                half_s = 0.5 * abs(d_s - d_o)
            else:
                sb = -1
    ratio = max(1, int(np.rint(cfg.fine_dt / prm.pure_pursuit.step_s)))
    j = node_j(cfg, k)
    sum_f = sum_v = sum_a = 0.0
    e1 = e2 = _NONE
    # The edge stays between the origin and target centres (and its start d), lane_change_
    # corridor_m beyond, and never runs backwards along the path (PlannerParams).
    corr = prm.lane_change_corridor_m
    bounded = corr < _INF
    d_lo = min(d_o, d_t, st[1]) - corr
    d_hi = max(d_o, d_t, st[1]) + corr
    s_prev = st[0]
    # the checked samples: every ratio-th rollout step (the fine step), and the last one
    n = min(step_samples(cfg, k), (nro + ratio - 1) // ratio)
    for q in range(n):
        i = min((q + 1) * ratio - 1, nro - 1)
        s, d, v, a, th = ro[i, 0], ro[i, 1], ro[i, 2], ro[i, 3], ro[i, 5]
        j += 1
        if band_at(bands, target, s) < 0:
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        if bounded and (d < d_lo or d > d_hi or s < s_prev):
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        if not same and (started or k > 0) and _in_zone(bands.nlc, s) and (started or band_at(bands, lane, s) >= 0):
            # no lane change inside a junction (SUMO has none there): a change is not started
            # there and goes on there only in the first step of a change already under way, or
            # where the lane it leaves has ended (an ego at rest halfway out of an acceleration
            # lane that ended 5 m before the junction had only plans that crept short of it,
            # and stood 80 s with the main road free: kotka_merge_3 s1; going on everywhere,
            # the ego weaved across lanes through a chain of junctions and came to rest
            # between lanes, a10kw_roundabout_2 s2).
            # Moving back to the centre of the own band is no lane change: an ego that came to
            # rest off-centre before a junction otherwise could not enter it until centred, and
            # Pure Pursuit centres slowly from standstill (it stood 120 s, 1.15 m off-centre)
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        s_prev = s
        lo, hi = _box_limits(prm, cfg, s, v)
        # the bumper's side in the band: every vehicle there; only the trailing body: those
        # beside and behind it (no front gap)
        near_o = same or abs(d - d_o) - 0.5 * w < thr
        in_t = (not same) and abs(d - d_t) - 0.5 * w < thr
        # a vehicle behind the ego in the origin band follows it while the ego's centre is in
        # that lane; once past the lane boundary (and in a neighbour band while settling) the
        # ego is in another lane for that vehicle, which drives on
        e1 = _NONE
        io = lane * n_fine + j
        if near_o and ptr[io + 1] > ptr[io]:
            e1 = _check(occ, io, s, lo, hi, same or abs(d - d_o) < half, (not same) and abs(d - d_o) >= half)
        elif _body_gap(d, d_o, th, L, w) < thr and _trailing_hit(occ, io, s - L, s, v):
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        if e1 == _COLLIDE:
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        if sb >= 0 and abs(d - d_s) - 0.5 * w < thr:
            isd = sb * n_fine + j
            if ptr[isd + 1] > ptr[isd] and _check(occ, isd, s, lo, hi, False, abs(d - d_s) >= half_s) == _COLLIDE:
                return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        elif sb >= 0 and _body_gap(d, d_s, th, L, w) < thr and _trailing_hit(occ, sb * n_fine + j, s - L, s, v):
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        e2 = _NONE
        it = target * n_fine + j
        if in_t and ptr[it + 1] > ptr[it]:
            e2 = _check(occ, it, s, lo, hi, False)
        if e2 == _COLLIDE:
            return False, 0, 0.0, 0.0, 0.0, _NONE, _NONE
        e = e1 if e2 < 0 or (e1 >= 0 and occ.E[3, e1] < occ.E[3, e2]) else e2
        if e >= 0:
            sum_f += following_cost(occ.E[3, e] - s, v, s0f, tau)
        x = v - grid_at(g, g.vd, s)
        sum_v += x * x
        sum_a += a * a
    return True, n, sum_f, sum_v, sum_a, e1, e2


@leaf
def _lc_child(
    prm, cfg, occ, bands, g, fa, k, lane, st, g0, a_t, target, started, ro, end, out_state, out_terms
):
    """A Pure-Pursuit step towards band `target` (rollout buffers ro, end), checked in the origin
    and target bands; returns (g0 + its cost or -1.0, done)."""
    segs = bands.segs
    qt = band_at(bands, target, st[0])
    if qt < 0:
        return -1.0, False
    dt = step_samples(cfg, k) * cfg.fine_dt
    nro = rollout(
        fa,
        st[0],
        st[1],
        st[2],
        st[3],
        st[4],
        st[5],
        a_t,
        segs[qt, 2],
        dt,
        prm.pure_pursuit,
        prm.lateral,
        cfg.d_abs_max,
        ro,
        end,
    )
    if nro == 0:
        return -1.0, False
    qo = band_at(bands, lane, st[0])
    d_o = segs[qo, 2] if qo >= 0 else segs[qt, 2]
    ok, n, sum_f, sum_v, sum_a, e1, e2 = _lc_samples(
        prm, cfg, occ, bands, g, ro, nro, k, lane, target, st, d_o, segs[qt, 2], started
    )
    if not ok:
        return -1.0, False
    n_fine = cfg.n_fine
    j = node_j(cfg, k) + n  # the last sample's fine index
    jerk = (a_t - st[5]) / dt
    d_end = end[1]
    # done near the target centre; a root's child also aligned with the path: one snapped to
    # lane keeping while still turning made the trajectory take that turn out by the child's
    # instant, which with clock steps arrives (an ego at 2 m/s steered out of a 0.3 rad heading
    # error overshot to 0.68 m beyond the centre, tests/planner/test_closed_loop_lateral.py)
    done = abs(d_end - segs[qt, 2]) < prm.lane_change_done_m and (k > 0 or abs(end[2]) <= prm.lane_change_done_rad)
    s, v, a = end[0], end[4], end[5]
    stops = _can_stop(prm, cfg, occ, e1, s, v) and _can_stop(prm, cfg, occ, e2, s, v)
    if not stops and not _at_rest(cfg, s, v):
        return -1.0, False
    qo2 = band_at(bands, lane, s)
    d_o2 = segs[qo2, 2] if qo2 >= 0 else segs[qt, 2]
    band_now = target if abs(d_end - segs[qt, 2]) < abs(d_end - d_o2) else lane
    el = leader(occ, band_now * n_fine + j, s)
    if el >= 0:
        jc = _courtesy(prm, cfg, occ, band_now, j, s, v, occ.E[3, el] - s, occ.E[5, el])
    else:
        jc = _courtesy(prm, cfg, occ, band_now, j, s, v, _INF, 0.0)
    gc = _terms(prm, out_terms, dt, sum_f / n, jc, sum_v / n, sum_a / n, jerk * jerk, started, g0)
    if done:
        qd = band_at(bands, target, s)
        out_state[0], out_state[1], out_state[2] = s, segs[qd, 2], 0.0
        out_state[3], out_state[4], out_state[5] = grid_at(g, g.kap, s), v, a
    else:
        out_state[0], out_state[1], out_state[2] = s, end[1], end[2]
        out_state[3], out_state[4], out_state[5] = end[3], v, a
    return gc, done


@leaf
def _lc_children(prm, sa, w, a_sel, k, lane, st, g0, tgt, started, kind, nc):
    """The Pure-Pursuit children towards band tgt, one per acceleration target within the 1.9
    rule of a_sel, appended to the child buffers from index nc; returns the new count."""
    targets = prm.accel_targets_mps2
    da = prm.max_accel_change_mps2 + 1e-9
    for ti in range(len(targets)):
        a_i = targets[ti]
        if abs(a_i - a_sel) > da:
            continue
        gc, done = _lc_child(
            prm,
            sa.cfg,
            sa.occ,
            sa.bands,
            sa.grid,
            sa.frame,
            k,
            lane,
            st,
            g0,
            a_i,
            tgt,
            started,
            w.ro,
            w.end,
            w.cst[nc],
            w.cterm[nc],
        )
        if gc >= 0.0:
            w.cg[nc] = gc
            if done:
                w.cint[nc, 0], w.cint[nc, 1], w.cint[nc, 2] = tgt, tgt, 0
            else:
                w.cint[nc, 0], w.cint[nc, 1], w.cint[nc, 2] = lane, tgt, 1
            w.cint[nc, 3] = kind * 16 + ti
            nc += 1
    return nc


@leaf
def _keep_children(prm, sa, sel, w, a_sel, k, lane, st, g0, nc):
    """The lane-keeping children of a node in band `lane`: acceleration targets, IDM, velocity
    targets (as the selection has them); appended from index nc; returns the new count."""
    cfg = sa.cfg
    occ = sa.occ
    bands = sa.bands
    grid = sa.grid
    fa = sa.frame
    targets = prm.accel_targets_mps2
    ntg = len(targets)
    da = prm.max_accel_change_mps2 + 1e-9
    a_k = st[5]
    j = node_j(cfg, k)
    n = step_samples(cfg, k)
    vd = grid_at(grid, grid.vd, st[0])
    has_idm = False
    a_idm = 0.0
    idx = lane * cfg.n_fine + j
    if sel.use_idm == 1 and occ.ptr[idx + 1] > occ.ptr[idx]:
        e = leader(occ, idx, st[0])
        if e >= 0:
            gap = occ.E[3, e] - st[0]
            if gap < max(prm.follow_range_m, prm.follow_time_s * st[4]):
                a_idm = idm_accel(st[4], vd, gap, occ.E[5, e], prm.idm)
                lo = max(prm.idm_min_accel_mps2, a_sel - prm.max_accel_change_mps2)
                hi = a_sel + prm.max_accel_change_mps2
                a_idm = lo if a_idm < lo else (hi if a_idm > hi else a_idm)
                has_idm = True
    for ti in range(ntg + 1):
        if ti < ntg:
            a_i = targets[ti]
            if abs(a_i - a_sel) > da:
                continue
            if sel.idm_exclusion == 1 and has_idm and abs(a_i - a_idm) <= prm.idm_exclusion_mps2:
                continue
            code = A_ACCEL * 16 + ti
        else:
            if not has_idm:
                continue
            a_i = a_idm
            code = A_IDM * 16
        jsq = _accel_samples(prm, cfg, n, st[0], st[4], a_k, a_i, w.ss, w.vs, w.as_)
        to_reference_s(fa.ms, fa.mv, st[0], st[1], w.ss, n)
        gc = _keep_child(prm, cfg, occ, bands, grid, k, lane, g0, w.ss, w.vs, w.as_, n, jsq, w.cst[nc], w.cterm[nc])
        if gc >= 0.0:
            w.cg[nc] = gc
            w.cint[nc, 0], w.cint[nc, 1], w.cint[nc, 2], w.cint[nc, 3] = lane, lane, 0, code
            nc += 1
    if sel.velocity_targets == 1:
        for r in range(2):
            v_t = vd if r == 0 else 0.0
            jm = _profile_samples(prm, cfg, n, st[0], st[4], a_k, v_t, w.ss, w.vs, w.as_, w.ph, w.segbuf)
            if jm < 0.0:
                continue
            to_reference_s(fa.ms, fa.mv, st[0], st[1], w.ss, n)
            gc = _keep_child(
                prm,
                cfg,
                occ,
                bands,
                grid,
                k,
                lane,
                g0,
                w.ss,
                w.vs,
                w.as_,
                n,
                jm,
                w.cst[nc],
                w.cterm[nc],
            )
            if gc >= 0.0:
                w.cg[nc] = gc
                w.cint[nc, 0], w.cint[nc, 1], w.cint[nc, 2] = lane, lane, 0
                w.cint[nc, 3] = (A_VD if r == 0 else A_V0) * 16
                nc += 1
    return nc


@leaf
def expand_node(prm, sa, sel, w, k, lane, target, lc, st, g0):
    """The children of the node (k, band lane, band target, lc, state st, cost g0) under the
    selection `sel` (module docstring), into the work buffers; returns their count. The root's
    children (k = 0) also pay the consistency cost against the previous plan
    (costs.consistency_cost), booked in their jerk term."""
    cfg = sa.cfg
    bands = sa.bands
    a_k = st[5]
    # the 1.9 rule selects from a_sel; edges start from a_k (see the module docstring)
    a_sel = cfg.a_sel_lo if a_k < cfg.a_sel_lo else (cfg.a_sel_hi if a_k > cfg.a_sel_hi else a_k)
    nc = 0
    if lc == 1:  # a running lane change continues with any acceleration target
        nc = _lc_children(prm, sa, w, a_sel, k, lane, st, g0, target, False, A_LC, nc)
        if k == 0:
            # an off-centre root (a change started by an earlier cycle): back to the centre, or
            # on to the neighbour band on that side (already paid for: no lane-change cost)
            qs = band_at(bands, lane, st[0])
            side = bands.left[lane] if (qs >= 0 and st[1] > bands.segs[qs, 2]) else bands.right[lane]
            if side >= 0 and band_at(bands, side, st[0]) >= 0:
                nc = _lc_children(prm, sa, w, a_sel, k, lane, st, g0, side, False, A_LC, nc)
    else:
        nc = _keep_children(prm, sa, sel, w, a_sel, k, lane, st, g0, nc)
        if sel.lane_changes == 1 and st[4] >= prm.lane_change_min_speed_mps:
            for r in range(2):
                direction = 1 if r == 0 else -1
                tgt = bands.left[lane] if r == 0 else bands.right[lane]
                if tgt < 0 or band_at(bands, tgt, st[0]) < 0:
                    continue
                if _ends_no_later(prm, bands, lane, tgt, st[0], st[4]):
                    continue
                # MOBIL gates the change; in a lane that must be left its safety criterion alone:
                # bypassed there, the ego merged from an acceleration lane at 22 m/s in front of
                # a car arriving at 37 m/s, found no plan mid-change, braked in its lane and was
                # hit from behind (kotka_merge_2 s1)
                if sel.mobil_gating == 1 and not _mobil_ok(
                    prm, cfg, sa.occ, sa.grid, k, lane, st[0], st[4], tgt, direction, w.nb_now, w.nb_tgt,
                    _must_leave(prm, bands, lane, st[0], st[4]),
                ):
                    continue
                kind = A_LCL if r == 0 else A_LCR
                nc = _lc_children(prm, sa, w, a_sel, k, lane, st, g0, tgt, True, kind, nc)
    if k == 0 and cfg.w_consistency > 0.0:
        for c in range(nc):
            x = cfg.w_consistency * consistency_term(snap(w.cst[c, 5]), cfg.a_previous)  # the snapped state
            w.cg[c] += x
            w.cterm[c, 4] += x
    return nc
