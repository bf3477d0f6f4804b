"""The occupancy queries and checks of an expansion (planner.search.edges; compiled leafs): band
and grid lookups, the overlap check of one occupancy list (`_check`), the leader, the terminal
check (`can_stop_behind`), the courtesy cost of the ego's follower, MOBIL's gate on the
anticipated scene, the urgency of leaving an ending band and the no-lane-change zones.

Layout (planner.search.pack): entries of band b at fine index j are the occupancy columns
occ.E[:, ptr[b * n_fine + j] : ptr[b * n_fine + j + 1]] in rear order: E = (rear, front, v_lo,
rear_nom, front_nom, v_nom), Ei = (rear-traffic flag, kind, agent id).
"""

from __future__ import annotations

import math

from planner.costs import courtesy_cost, follower_accelerations
from planner.jit import leaf
from planner.models.mobil import mobil_accelerations, mobil_decide
from planner.occupancy import STATIC, VEHICLE

__all__ = ["band_at", "can_stop_behind", "grid_at", "leader", "leave_urgency", "snap"]

_INF = math.inf
_COLLIDE = -2
_NONE = -1
# a change out of a lane that must be left: MOBIL's safety criterion at 1..this many times the
# anticipation time ahead (`_mobil_ok`)
_SAFETY_LOOKS = 3


@leaf
def step_samples(cfg, k):
    """Fine samples of the edges from depth k: the root's may differ (PlannerParams.clock_steps)."""
    return cfg.n_sub0 if k == 0 else cfg.n_sub


@leaf
def node_j(cfg, k):
    """Fine index of the nodes at depth k."""
    return 0 if k == 0 else cfg.n_sub0 + (k - 1) * cfg.n_sub


@leaf
def snap(x):
    """x rounded to a multiple of 1e-9 (half up): identical states compare equal exactly, so the
    merge of duplicates depends on the state only, never on which copy came first."""
    return math.floor(x * 1e9 + 0.5) / 1e9


# ---- scene lookups ----------------------------------------------------------------------------


@leaf
def band_at(bands, b, s):
    """Index of the segment of band b containing s, -1 if none (Scene.band_at)."""
    if b < 0:
        return -1
    for q in range(bands.seg_ptr[b], bands.seg_ptr[b + 1]):
        if bands.segs[q, 0] <= s <= bands.segs[q, 1]:
            return q
    return -1


@leaf
def grid_at(g, arr, s):
    """The value of a grid array (vd, kap) at s (Scene.vd_at: the cell, clamped to the grid)."""
    i = int((s - g.s0) / g.ds)
    n = arr.shape[0]
    return arr[0 if i < 0 else (n - 1 if i >= n else i)]


@leaf
def _check(occ, idx, s, rear_lim, front_lim, skip_rear, skip_static=False):
    """The leader entry (_NONE if none) of the list idx = b * n_fine + j, or _COLLIDE if an
    entry's worst case overlaps [rear_lim, front_lim]; rear traffic is skipped while behind the
    ego's front if skip_rear (the ego's followers in its band at t = 0, Ei[0] = 2, wherever
    they are predicted: they cannot pass the ego there), the band's virtual static obstacles
    (lane ends, stop lines) if skip_static (an ego whose centre has left the band is not
    stopped where the band ends)."""
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if skip_static and occ.Ei[1, q] == STATIC:
            continue
        if skip_rear and occ.Ei[0, q] == 2:
            continue
        if occ.E[0, q] >= s:
            return _COLLIDE if occ.E[0, q] < front_lim else q
        if occ.E[1, q] > rear_lim:
            if skip_rear and occ.Ei[0, q] == 1:
                continue
            return _COLLIDE
    return _NONE


@leaf
def leader(occ, idx, s):
    """The first entry of list idx whose worst-case rear is at or ahead of s, _NONE if none; the
    ego's followers in its band (Ei[0] = 2) are never its leader there."""
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if occ.E[0, q] >= s and occ.Ei[0, q] != 2:
            return q
    return _NONE


@leaf
def can_stop_behind(prm, occ, q, s, v):
    """Terminal safety at a node: the ego can stop with terminal_decel behind the worst case of
    its leader q, which keeps braking at accel_uncertainty (static obstacles stand):
    rear - s - gap_front - gap_front_time v >= v^2 / (2 b) - v_l^2 / (2 b_l)."""
    room = occ.E[0, q] - s - prm.gap_front_m - prm.gap_front_time_s * v
    need = v * v / (2.0 * prm.terminal_decel_mps2)
    b_l = prm.accel_uncertainty_mps2
    if occ.Ei[1, q] == VEHICLE and b_l > 0.0:
        vl = occ.E[2, q] if occ.E[2, q] > 0.0 else 0.0
        need -= vl * vl / (2.0 * b_l)
    return room >= need


@leaf
def _can_stop(prm, cfg, occ, q, s, v):
    """`can_stop_behind` where there is a leader and the scene checks it: off for the whole
    cycle when the root already violates it (pack.terminal_check)."""
    if q < 0 or cfg.terminal_check == 0:
        return True
    return can_stop_behind(prm, occ, q, s, v)


@leaf
def _courtesy(prm, cfg, occ, band, j, s, v, lead_gap, lead_v):
    """Courtesy cost j_c at fine index j for the follower of the ego in `band` (costs): the
    nearest vehicle whose front is behind the ego's rear, within 80 m; lead_gap = inf: no
    vehicle beyond the ego."""
    L = cfg.ego_length
    rear = s - L
    fol = -1
    best = -_INF
    idx = band * cfg.n_fine + j
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if occ.E[0, q] >= rear:
            break
        if occ.Ei[1, q] == VEHICLE and occ.E[1, q] <= rear and occ.E[4, q] > best:
            if occ.Ei[0, q] != 0 and band == cfg.lane0:
                continue  # its own follower from the start: the ego did not pull in front of it
            best = occ.E[4, q]
            fol = q
    if fol < 0 or rear - occ.E[4, fol] > 80.0:
        return 0.0
    gap_f = rear - occ.E[4, fol]
    vf = occ.E[5, fol]
    vdes = vf if vf > 1.0 else 1.0
    ahead = _INF if lead_gap == _INF else gap_f + L + lead_gap
    a_ref, a_ego = follower_accelerations(vf, gap_f, v, vdes, ahead, lead_v, prm.idm)
    return courtesy_cost(a_ref, a_ego)


@leaf
def _neighbours(occ, idx, s, length, out):
    """(leader, follower) of an ego box [s - length, s] in one list, nominal predictions, into
    out = (has leader, leader gap, leader speed, has follower, follower gap, follower speed),
    gaps bumper to bumper [m]; returns whether some non-rear entry's worst case overlaps the box."""
    occ_E, occ_Ei = occ.E, occ.Ei
    out[0] = 0.0
    out[3] = 0.0
    fol_front = -_INF
    over = False
    rear = s - length
    for q in range(occ.ptr[idx], occ.ptr[idx + 1]):
        if occ_E[0, q] >= s:
            if occ_Ei[0, q] == 2:
                continue  # the ego's follower in its band is never ahead of it there
            out[0], out[1], out[2] = 1.0, occ_E[3, q] - s, occ_E[5, q]
            break
        if occ_E[1, q] <= rear:
            if occ_Ei[1, q] == VEHICLE and occ_E[4, q] > fol_front:
                fol_front = occ_E[4, q]
                out[3], out[4], out[5] = 1.0, rear - occ_E[4, q], occ_E[5, q]
        elif occ_Ei[0, q] == 0:
            over = True
    return over


@leaf
def _mobil_ok(prm, cfg, occ, grid, k, lane, s, v, target, direction, nb_now, nb_tgt, safety_only):
    """MOBIL on the scene mobil_anticipation_s ahead (PlannerParams): the others at their nominal
    predictions, the ego at constant speed (clamped to the last fine index). safety_only: its
    safety criterion alone (a lane that must be left: the incentive does not see its end), at
    1, 2 and 3 times the anticipation ahead, over the change: a car arriving from behind at
    15 m/s more than the ego entered the reference path's 20 m behind the ego only 2 s ahead,
    unseen at 1 s (kotka_merge_2 s1: the ego merged in front of it and was hit)."""
    n_fine = cfg.n_fine
    j0 = node_j(cfg, k)
    L = cfg.ego_length
    for m in range(1, _SAFETY_LOOKS + 1 if safety_only else 2):
        j = min(j0 + m * cfg.mobil_ahead, n_fine - 1)
        s_j = s + v * (j - j0) * cfg.fine_dt
        _neighbours(occ, lane * n_fine + j, s_j, L, nb_now)
        if _neighbours(occ, target * n_fine + j, s_j, L, nb_tgt) and m == 1:
            return False  # a worst case overlapping the ego there (later: their spread grows)
        acc = mobil_accelerations(v, grid_at(grid, grid.vd, s_j), nb_now, nb_tgt, prm.idm, L, -1.0)
        safe, _, change = mobil_decide(acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], prm.mobil, direction)
        if not safe:
            return False
        if not safety_only:
            return change
    return True


@leaf
def leave_urgency(prm, dist, v):
    """j_leave of a sample dist before the end of a band that must be left: 0 beyond the ramp
    max(leave_ramp_min_m, leave_ramp_s v), rising as (1 - dist / ramp)^2 to 1 at the end."""
    ramp = max(prm.leave_ramp_min_m, prm.leave_ramp_s * v)
    if dist >= ramp:
        return 0.0
    x = 1.0 - max(dist, 0.0) / ramp
    return x * x


@leaf
def _in_zone(nlc, s):
    """s lies in one of the intervals nlc (Bands.nlc)."""
    for q in range(nlc.shape[0]):
        if nlc[q, 0] <= s <= nlc[q, 1]:
            return True
    return False


@leaf
def _must_leave(prm, bands, lane, s, v):
    """The ego is within the urgency ramp of the end of a band it must leave: MOBIL's incentive
    does not veto leaving it (it does not see a lane end far ahead); its safety criterion does."""
    q = band_at(bands, lane, s)
    return q >= 0 and bands.leave[q] < _INF and leave_urgency(prm, bands.leave[q] - s, v) > 0.0


@leaf
def _ends_no_later(prm, bands, lane, tgt, s, v):
    """Band tgt must be left within its urgency ramp (leave_urgency > 0 at s) and no later than
    the ego's band `lane`: no lane change is started into it (edges.expand_node). Behind a car
    waiting at a red light the ego changed into a lane that ended 25 m ahead at that light's
    junction (no following cost there) and then could not get back at a crawl (drt_junction_5:
    it stood there for good)."""
    if not _must_leave(prm, bands, tgt, s, v):
        return False
    qo = band_at(bands, lane, s)
    return qo < 0 or bands.leave[band_at(bands, tgt, s)] <= bands.leave[qo]
