"""Node expansion: the actions of the paper, the action selection of each variant, forward
simulation with kinematic and collision checks at the fine step.

Actions (planner/params.py has the numbers):
- acceleration targets a_i, constant jerk (a_i - a_k)/dt, only where |a_i - a_k| <= 1.9 m/s^2
  (a root beyond [min a_i - 1.9, max a_i + 1.9], after emergency braking, selects from the
  nearest end of that range; its edges still start from its own a_k);
  a step that would drive v below 0 stops there and stands (const_jerk_step_clamped);
- IDM target a_idm (leader in the node's band closer than max(follow_range, follow_time v)),
  clipped to [max(idm_min, a_k - 1.9), a_k + 1.9];
- velocity targets v_d (desired speed at s) and v_0 = 0, jerk-limited profile, only where
  reached within dt (and without exceeding the jerk limit);
- lane changes to the band left / right (Pure Pursuit, simulate_lateral) combined with the
  acceleration targets (1.9 rule), started only at v >= lane_change_min_speed (Pure Pursuit
  makes no lateral progress when standing); a started change continues (with any acceleration target)
  until |d - d_target| < lane_change_done_m. A root off its lane centre (a change started in an
  earlier cycle) may return to the centre or go on to the neighbour band on that side.

Selection (`ActionSelection`): proposed = IDM while following with the 0.5 m/s^2 exclusion of
nearby a_i, velocity targets, lane changes only where MOBIL says change (safe and incentive, on
the scene predicted PlannerParams.mobil_anticipation_s ahead);
passive (Lenz 2016) = every applicable action, no exclusion, no MOBIL; baseline (Hubmann 2016 /
Speidel 2019) = acceleration targets and lane changes only.

A child is generated only if every fine sample (t_k + m h, m = 1..n) passes: band exists,
lateral acceleration v^2 |kappa| <= lat_accel_max (lane keeping; Pure Pursuit checks its own
limits), and no prediction entry's worst case overlaps the ego box [s - L - gap_rear,
s + gap_front] in the bands it occupies (during a lane change: a band whose centre is closer
than W_ego/2 + lat_margin + 1 m, about an agent's half width). Rear traffic
(Entry.rear, module prediction) counts only once it is ahead of the ego, except in the target
band of a lane change. At the child node the ego must be able to stop behind its leader's worst
case (`_can_stop`, terminal_decel), so the horizon never ends in an unavoidable collision.
Following cost, IDM and MOBIL use the leaders' nominal (constant-velocity) predictions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.costs import (
    consistency_cost,
    courtesy_cost,
    edge_terms,
    follower_deceleration,
    following_cost,
)
from planner.frenet import MIN_STRETCH
from planner.models.idm import idm_acceleration
from planner.models.mobil import mobil_lane_change
from planner.models.pure_pursuit import simulate_lateral
from planner.models.transitions import const_jerk_sample, stops_within, velocity_profile
from planner.prediction import VEHICLE, Entry, Scene, lateral_manoeuvre_running

__all__ = ["ActionSelection", "BASELINE", "PASSIVE", "PROPOSED", "Node", "expand", "make_root", "neighbors"]

_INF = math.inf


@dataclass(frozen=True)
class ActionSelection:
    """Which actions a variant expands where (module docstring)."""

    name: str
    use_idm: bool
    idm_exclusion: bool
    velocity_targets: bool
    mobil_gating: bool
    lane_changes: bool = True


PROPOSED = ActionSelection(
    "proposed", use_idm=True, idm_exclusion=True, velocity_targets=True, mobil_gating=True
)
PASSIVE = ActionSelection(
    "passive", use_idm=True, idm_exclusion=False, velocity_targets=True, mobil_gating=False
)
BASELINE = ActionSelection(
    "baseline", use_idm=False, idm_exclusion=False, velocity_targets=False, mobil_gating=False
)


def _snap(x: float) -> float:
    """x rounded to a multiple of 1e-9 (half up); the same arithmetic as planner.kernel._snap."""
    return math.floor(x * 1e9 + 0.5) / 1e9


class Node:
    """x_k = [s, d, theta, kappa, v, a] at step k, plus lane bookkeeping and search data.

    theta: heading relative to the path [rad]; lane: band the manoeuvre started in; target: band
    aimed at; lc: a lateral manoeuvre (Pure Pursuit) is running; terms: weighted edge terms.
    """

    __slots__ = (
        "k",
        "s",
        "d",
        "theta",
        "kappa",
        "v",
        "a",
        "lane",
        "target",
        "lc",
        "parent",
        "action",
        "g",
        "terms",
    )

    def __init__(self, k, s, d, theta, kappa, v, a, lane, target, lc, parent, action, g, terms):
        # states are snapped to 1e-9 so that identical states compare equal exactly: the merge
        # of duplicates (key) then depends on the state only, never on which copy came first
        self.k = k
        self.s = _snap(s)
        self.d = _snap(d)
        self.theta = _snap(theta)
        self.kappa = _snap(kappa)
        self.v = _snap(v)
        self.a = _snap(a)
        self.lane = lane
        self.target = target
        self.lc = lc
        self.parent = parent
        self.action = action
        self.g = g
        self.terms = terms

    def key(self) -> tuple:
        """Identity of the state for duplicate detection (identical states only)."""
        if self.lc:
            return (self.k, self.lane, self.target, self.s, self.v, self.a, self.d, self.theta, self.kappa)
        return (self.k, self.lane, self.s, self.v, self.a)

    def __repr__(self) -> str:
        return (
            f"Node(k={self.k} s={self.s:.2f} d={self.d:.2f} v={self.v:.2f} a={self.a:.2f} lane={self.lane}"
            f"{'->' + str(self.target) if self.lc else ''} {self.action} g={self.g:.3f})"
        )


_ZERO = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def make_root(sc: Scene) -> Node:
    """Root node from the scene's ego state; off-centre by more than lane_center_snap_m means a
    running lateral manoeuvre towards the centre of the band the ego is in. Sets
    sc.terminal_check (below); call it before searching the scene."""
    seg = sc.band_at(sc.lane0, sc.s0_m)
    dc = seg[2] if seg is not None else 0.0
    lc = lateral_manoeuvre_running(sc.d0_m, dc, sc.theta0_rad, sc.params)
    # An ego that already cannot stop behind its leader (a cut-in, a late light) could only be
    # given the emergency fallback; instead the terminal check is off for this cycle and the
    # collision checks against the predictions over the horizon remain (h_all follows the flag).
    sc.terminal_check = True
    lst = sc.occ.now(sc.lane0)
    e0 = _leader(lst, sc.s0_m) if lst else None
    sc.terminal_check = _can_stop(e0, sc.s0_m, sc.v0_mps, sc)
    # The root keeps the ego's acceleration even beyond the range where the acceleration targets
    # pass the 1.9 rule (after the fallback's emergency braking at -8 m/s^2): its children are
    # selected as from the nearest acceleration inside it (`_selection_accel`), but every edge
    # starts from the true value. Clamping the root instead (the plan starting with a jump into
    # the range) gave jerk spikes of 25-29 m/s^3 when a plan took over from emergency braking.
    # It is clamped to what the ego can physically do: from the fallback's emergency braking
    # (-max_decel) to the largest acceleration the 1.9 rule can reach. A root beyond it is a
    # glitch of the measured state (an acceleration of 216 m/s^2 after a reference-lane switch,
    # drt_onramp_5 x1.5 seed 2), and keeping it made the plan's trajectory explode.
    a0 = _physical_accel(sc.a0_mps2, sc.params)
    if sc.v0_mps <= 0.0 and a0 < 0.0:  # at rest braking ends
        a0 = 0.0
    return Node(
        0,
        sc.s0_m,
        sc.d0_m,
        sc.theta0_rad,
        sc.kappa0_1pm,
        sc.v0_mps,
        a0,
        sc.lane0,
        sc.lane0,
        lc,
        None,
        "root",
        0.0,
        _ZERO,
    )


def _leader(lst: list[Entry], s: float) -> Entry | None:
    for e in lst:
        if e.rear_m >= s:
            return e
    return None


def neighbors(lst: list[Entry], s: float, length: float):
    """(leader (gap, v), follower (gap, v), overlap) of an ego box [s - length, s] in one band's
    entry list, nominal predictions; gaps bumper to bumper [m]. overlap: some entry's worst case
    intersects the box."""
    lead = None
    fol = None
    fol_front = -_INF
    over = False
    rear = s - length
    for e in lst:
        if e.rear_m >= s:
            lead = (e.rear_nom_m - s, e.v_nom_mps)
            break
        if e.front_m <= rear:
            if e.kind == VEHICLE and e.front_nom_m > fol_front:
                fol_front = e.front_nom_m
                fol = (rear - e.front_nom_m, e.v_nom_mps)
        elif not e.rear:
            over = True
    return lead, fol, over


_COLLIDE = object()


def _check(lst: list[Entry], s: float, rear_lim: float, front_lim: float, skip_rear: bool):
    """The leader Entry (None if none) or _COLLIDE if an entry's worst case overlaps
    [rear_lim, front_lim]; entries flagged rear are skipped while behind the ego's front."""
    for e in lst:
        if e.rear_m >= s:
            return _COLLIDE if e.rear_m < front_lim else e
        if e.front_m > rear_lim:
            if skip_rear and e.rear:
                continue
            return _COLLIDE
    return None


def _can_stop(e: Entry | None, s: float, v: float, sc) -> bool:
    """Terminal safety at a node: the ego can stop with terminal_decel behind the worst case of
    its leader, which keeps braking at accel_uncertainty (static obstacles stand):
    rear - s - gap_front >= v^2 / (2 b) - v_l^2 / (2 b_l). Off for the whole cycle when the
    root already violates it (Scene.terminal_check, see make_root)."""
    p = sc.params
    if e is None or not sc.terminal_check:
        return True
    room = e.rear_m - s - p.gap_front_m - p.gap_front_time_s * v
    need = v * v / (2.0 * p.terminal_decel_mps2)
    if e.kind == VEHICLE and p.accel_uncertainty_mps2 > 0.0:
        vl = e.v_lo_mps if e.v_lo_mps > 0.0 else 0.0
        need -= vl * vl / (2.0 * p.accel_uncertainty_mps2)
    return room >= need


def _courtesy(sc: Scene, band: int, j: int, s: float, v: float, lead_gap: float, lead_v: float) -> float:
    """Courtesy cost j_c at fine index j for the follower of the ego in `band` (costs)."""
    p = sc.params
    L = sc.ego_length_m
    rear = s - L
    fol = None
    best = -_INF
    for e in sc.occ[band][j]:
        if e.rear_m >= rear:
            break
        if e.kind == VEHICLE and e.front_m <= rear and e.front_nom_m > best:
            if e.rear and band == sc.lane0:
                continue  # its own follower from the start: the ego did not pull in front of it
            best = e.front_nom_m
            fol = e
    if fol is None or rear - fol.front_nom_m > 80.0:
        return 0.0
    gap_f = rear - fol.front_nom_m
    ahead = None if lead_gap == _INF else (gap_f + L + lead_gap, lead_v)
    vdes = fol.v_nom_mps if fol.v_nom_mps > 1.0 else 1.0
    a_ref, a_ego = follower_deceleration(fol.v_nom_mps, gap_f, v, vdes, ahead, p.idm)
    return courtesy_cost(a_ref, a_ego)


def _keep_child(node: Node, sc: Scene, ss, vs, as_, jerk_sq: float, label: str) -> Node | None:
    """Check and cost a lane-keeping edge given its fine samples (m = 1..n)."""
    p = sc.params
    band = node.lane
    lists = sc.occ[band]
    L = sc.ego_length_m
    g_front, g_rear = p.gap_front_m, p.gap_rear_m
    n = len(ss)
    j0 = node.k * sc.n_sub
    # the end sample first: most rejections happen there
    s, v = ss[-1], vs[-1]
    lst = lists[j0 + n]
    g_tv = p.gap_front_time_s
    e_end = _check(lst, s, s - L - g_rear, s + g_front + g_tv * v, True) if lst else None
    if e_end is _COLLIDE or not _can_stop(e_end, s, v, sc):
        return None
    seg = sc.band_at(band, s)
    if seg is None:
        return None
    s0f, tau = p.follow_gap_s0_m, p.follow_headway_s
    lat_max = p.lat_accel_max_mps2
    curvy = max(vs) > sc.v_lat_min_mps  # else v^2 |kappa| <= lat_accel_max at every sample
    vd_c = sc.vd_const
    sum_f = sum_v = sum_a = 0.0
    j = j0
    for m in range(n):
        s, v, a = ss[m], vs[m], as_[m]
        j += 1
        if curvy and v * v * abs(sc.kappa_at(s)) > lat_max:
            return None
        lst = lists[j]
        if lst:
            e = e_end if m == n - 1 else _check(lst, s, s - L - g_rear, s + g_front + g_tv * v, True)
            if e is _COLLIDE:
                return None
            if e is not None:
                sum_f += following_cost(e.rear_nom_m - s, v, s0f, tau)
        x = v - (vd_c if vd_c is not None else sc.vd_at(s))
        sum_v += x * x
        sum_a += a * a
    s, v, a = ss[-1], vs[-1], as_[-1]
    e = e_end
    jc = _courtesy(sc, band, j, s, v, *((e.rear_nom_m - s, e.v_nom_mps) if e is not None else (_INF, 0.0)))
    terms = edge_terms(p.weights, p.dt_s, sum_f / n, jc, sum_v / n, sum_a / n, jerk_sq, False)
    g = node.g + terms[0] + terms[1] + terms[2] + terms[3] + terms[4] + terms[5]
    return Node(node.k + 1, s, seg[2], 0.0, sc.kappa_at(s), v, a, band, band, False, node, label, g, terms)


def _accel_child(node: Node, sc: Scene, a_t: float, label: str) -> Node | None:
    """Constant-jerk edge to a_t, standing still from the first v = 0 on."""
    dt = sc.params.dt_s
    h = sc.fine_dt_s
    n = sc.n_sub
    s, v, a = node.s, node.v, node.a
    jerk = (a_t - a) / dt
    t_stop = stops_within(v, a, jerk, dt)
    if t_stop is not None:
        s_stop, _, _ = const_jerk_sample(s, v, a, jerk, t_stop)
    ss, vs, as_ = [], [], []
    for m in range(1, n + 1):
        t = m * h if m < n else dt
        if t_stop is not None and t >= t_stop:
            ss.append(s_stop)
            vs.append(0.0)
            as_.append(0.0)
        else:
            t2 = t * t
            ss.append(s + v * t + 0.5 * a * t2 + jerk * t2 * t / 6.0)
            vs.append(v + a * t + 0.5 * jerk * t2)
            as_.append(a + jerk * t)
    # an edge that comes to rest: the step of its acceleration to 0 at standstill counts (the
    # constant jerk alone left it free, so stopping at -2.8 m/s^2 and jumping to 0 looked as
    # cheap as ramping the braking out)
    jsq = _mean_sq_jerk(a, as_, h) if t_stop is not None else jerk * jerk
    return _keep_child(node, sc, _to_reference_s(sc, s, node.d, ss), vs, as_, jsq, label)


def _to_reference_s(sc: Scene, s0: float, d: float, us: list[float]) -> list[float]:
    """Reference-path s of lane-keeping samples at offset d whose distance driven along the
    lane is us[m] - s0: ds = du / (1 - kappa_m(s) d) with the frame's metric curvature at the
    previous sample (FrenetFrame.metric_curvature; the stretch of its offset mapping), so that
    the edge's speeds are the speeds of the positions, as in the trajectory's Frenet rates.
    Unchanged at d = 0. (Counting s as the distance driven at any d made the trajectory's
    boundary rates s' = v / (1 - kappa d) disagree with the states' s: on a 60 m circle at
    d = 3.2 the acceleration oscillated by +-3.7 m/s^2 within every step.)"""
    if d == 0.0:
        return us
    km = sc.frame.metric_curvature
    out = []
    s = u_prev = s0
    for u in us:
        f = 1.0 - km(s) * d
        s = s + (u - u_prev) / (f if f > MIN_STRETCH else MIN_STRETCH)
        u_prev = u
        out.append(s)
    return out


def _mean_sq_jerk(a0: float, as_: list[float], h: float) -> float:
    """j_jerk of an edge from its fine samples: the mean squared finite-difference jerk of the
    accelerations as_ (every h from a0); the velocity profiles' edges and edges that come to rest."""
    jsq = 0.0
    prev = a0
    for x in as_:
        d = (x - prev) / h
        jsq += d * d
        prev = x
    return jsq / len(as_)


def _reachable(v: float, a: float, v_t: float, dt: float, lim) -> bool:
    """Necessary condition for a jerk-limited profile (v, a) -> (v_t, 0) within dt: the largest
    velocity change that ends at a = 0 after time dt with |jerk| <= j_max, acceleration
    limits ignored (so this is a superset): peak a_p = (j dt + a) / 2, dv = a_p^2 / j - a^2 / (2 j)."""
    jm = lim.j_max_mps3
    ap = 0.5 * (jm * dt + a)
    up = (ap * ap / jm - a * a / (2.0 * jm)) if ap > 0.0 else -_INF
    an = 0.5 * (jm * dt - a)
    dn = (an * an / jm - a * a / (2.0 * jm)) if an > 0.0 else -_INF
    return v - dn - 1e-9 <= v_t <= v + up + 1e-9


def _profile_child(node: Node, sc: Scene, v_t: float, label: str) -> Node | None:
    p = sc.params
    if not _reachable(node.v, node.a, v_t, p.dt_s, p.velocity):
        return None
    prof = velocity_profile(node.v, node.a, v_t, p.velocity)
    if prof.duration_s > p.dt_s + 1e-9 or prof.jerk_limit_exceeded:
        return None
    h = sc.fine_dt_s
    n = sc.n_sub
    ss, vs, as_ = [], [], []
    for m in range(1, n + 1):
        t = m * h if m < n else p.dt_s
        so, v, a = prof.sample(t)
        if v < -1e-9:
            return None
        ss.append(node.s + so)
        vs.append(v if v > 0.0 else 0.0)
        as_.append(a)
    jsq = _mean_sq_jerk(node.a, as_, h)
    return _keep_child(node, sc, _to_reference_s(sc, node.s, node.d, ss), vs, as_, jsq, label)


def _lc_child(node: Node, sc: Scene, a_t: float, target: int, started: bool, label: str) -> Node | None:
    """A Pure-Pursuit step towards band `target`, checked in the origin and target bands."""
    p = sc.params
    seg_t = sc.band_at(target, node.s)
    if seg_t is None:
        return None
    ro = simulate_lateral(
        sc.frame,
        node.s,
        node.d,
        node.theta,
        node.kappa,
        node.v,
        node.a,
        a_t,
        seg_t[2],
        p.dt_s,
        p.pure_pursuit,
        p.lateral,
    )
    if ro is None:
        return None
    w = p.weights
    L = sc.ego_length_m
    g_front, g_rear = p.gap_front_m, p.gap_rear_m
    s0f, tau = p.follow_gap_s0_m, p.follow_headway_s
    lists_o, lists_t = sc.occ[node.lane], sc.occ[target]
    same = node.lane == target
    seg_o = sc.band_at(node.lane, node.s) or seg_t
    d_o, d_t = seg_o[2], seg_t[2]
    thr = 0.5 * sc.ego_width_m + p.lat_margin_m + 1.0  # ego overlaps a band's vehicles (~0.9 m half width)
    half = 0.5 * abs(d_t - d_o)  # the ego's centre is in the origin lane while within this
    # Settling on the centre of the band it is in (an off-centre root and its continuation), the
    # ego may still overlap the neighbour band on the side of d, the one it came from: checked,
    # its vehicles behind the ego included (for them the ego is in another lane). Without it the
    # car being overtaken was not checked once the reference lane had switched to the target
    # lane mid-change (a box collision, a10kw_lanechange_3 x1.5).
    lists_s = None
    if same:
        side = node.lane + (1 if node.d > d_o else -1)
        seg_s = sc.band_at(side, node.s) if side in sc.bands else None
        if seg_s is not None:
            lists_s, d_s = sc.occ[side], seg_s[2]
    ratio = max(1, int(round(sc.fine_dt_s / p.pure_pursuit.step_s)))
    idx = list(range(ratio - 1, len(ro.t_samples), ratio))
    if idx[-1] != len(ro.t_samples) - 1:
        idx.append(len(ro.t_samples) - 1)
    idx = idx[: sc.n_sub]
    j = node.k * sc.n_sub
    sum_f = sum_v = sum_a = 0.0
    e1 = e2 = None
    corr = p.lane_change_corridor_m
    bounded = corr < _INF
    d_lo = min(d_o, d_t, node.d) - corr
    d_hi = max(d_o, d_t, node.d) + corr
    s_prev = node.s
    for i in idx:
        s, v, a, d = ro.s_samples[i], ro.v_samples[i], ro.a_samples[i], ro.d_samples[i]
        j += 1
        if sc.band_at(target, s) is None:
            return None
        if bounded and (d < d_lo or d > d_hi or s < s_prev):
            return None
        s_prev = s
        lo, hi = s - L - g_rear, s + g_front + p.gap_front_time_s * v
        in_o = same or abs(d - d_o) < thr
        in_t = (not same) and abs(d - d_t) < thr
        # a vehicle behind the ego in the origin band follows it while the ego's centre is in
        # that lane; once past the lane boundary (and in a neighbour band while settling) the
        # ego is in another lane for that vehicle, which drives on (results/experiments, s. 12)
        skip = same or abs(d - d_o) < half
        e1 = _check(lists_o[j], s, lo, hi, skip) if in_o and lists_o[j] else None
        if e1 is _COLLIDE:
            return None
        if lists_s is not None and abs(d - d_s) < thr and lists_s[j]:
            if _check(lists_s[j], s, lo, hi, False) is _COLLIDE:
                return None
        e2 = _check(lists_t[j], s, lo, hi, False) if in_t and lists_t[j] else None
        if e2 is _COLLIDE:
            return None
        e = e1 if e2 is None or (e1 is not None and e1.rear_nom_m < e2.rear_nom_m) else e2
        if e is not None:
            sum_f += following_cost(e.rear_nom_m - s, v, s0f, tau)
        x = v - sc.vd_at(s)
        sum_v += x * x
        sum_a += a * a
    n = len(idx)
    jerk = (a_t - node.a) / p.dt_s
    done = abs(ro.d - seg_t[2]) < p.lane_change_done_m
    s, v, a = ro.s, ro.v, ro.a
    if not _can_stop(e1, s, v, sc) or not _can_stop(e2, s, v, sc):
        return None
    band_now = (
        target if abs(ro.d - seg_t[2]) < abs(ro.d - (sc.band_at(node.lane, s) or seg_t)[2]) else node.lane
    )
    el = _leader(sc.occ[band_now][j], s)
    jc = _courtesy(
        sc, band_now, j, s, v, *((el.rear_nom_m - s, el.v_nom_mps) if el is not None else (_INF, 0.0))
    )
    terms = edge_terms(w, p.dt_s, sum_f / n, jc, sum_v / n, sum_a / n, jerk * jerk, started)
    g = node.g + terms[0] + terms[1] + terms[2] + terms[3] + terms[4] + terms[5]
    if done:
        seg = sc.band_at(target, s)
        return Node(
            node.k + 1, s, seg[2], 0.0, sc.kappa_at(s), v, a, target, target, False, node, label, g, terms
        )
    return Node(
        node.k + 1, s, ro.d, ro.theta_rel, ro.kappa, v, a, node.lane, target, True, node, label, g, terms
    )


def _physical_accel(a: float, p) -> float:
    """a clamped to [-fallback.max_decel, max a_i + 1.9] (make_root)."""
    a_lo = -p.fallback.max_decel_mps2
    a_hi = max(p.accel_targets_mps2) + p.max_accel_change_mps2
    return a_lo if a < a_lo else (a_hi if a > a_hi else a)


def _selection_accel(a: float, p) -> float:
    """The acceleration the 1.9 rule selects targets from: a itself, or for a root outside
    [min a_i - 1.9, max a_i + 1.9] the nearest end of that range (make_root)."""
    targets = p.accel_targets_mps2
    da = p.max_accel_change_mps2 - 1e-6
    a_lo, a_hi = min(targets) - da, max(targets) + da
    return a_lo if a < a_lo else (a_hi if a > a_hi else a)


def _fmt(a: float) -> str:
    return f"a={a:+g}"


def _mobil_ok(node: Node, sc: Scene, target: int, direction: int) -> bool:
    """MOBIL on the scene mobil_anticipation_s ahead (PlannerParams): the others at their nominal
    predictions, the ego at constant speed (clamped to the last fine index)."""
    p = sc.params
    j0 = node.k * sc.n_sub
    j = min(j0 + mobil_anticipation_steps(sc), len(sc.occ[node.lane]) - 1)
    s = node.s + node.v * (j - j0) * sc.fine_dt_s
    L = sc.ego_length_m
    lead_now, fol_now, _ = neighbors(sc.occ[node.lane][j], s, L)
    lead_t, fol_t, over = neighbors(sc.occ[target][j], s, L)
    if over:
        return False
    dec = mobil_lane_change(
        node.v,
        sc.vd_at(s),
        lead_now,
        lead_t,
        fol_now,
        fol_t,
        p.idm,
        p.mobil,
        ego_length_m=L,
        direction=direction,
    )
    return dec.change and dec.safe


def mobil_anticipation_steps(sc: Scene) -> int:
    """PlannerParams.mobil_anticipation_s in fine steps (both engines use this count)."""
    return int(round(sc.params.mobil_anticipation_s / sc.fine_dt_s))


def expand(node: Node, sc: Scene, sel: ActionSelection) -> list[Node]:
    """Children of `node` under the variant's action selection (module docstring). The root's
    children also pay the consistency cost against the previous plan (costs.consistency_cost),
    booked in their jerk term."""
    out = _expand(node, sc, sel)
    w = sc.params.weights.w_consistency
    if node.k == 0 and sc.a_previous_mps2 is not None and w > 0.0:
        for c in out:
            x = w * consistency_cost(c.a, sc.a_previous_mps2)
            c.g += x
            t = c.terms
            c.terms = (t[0], t[1], t[2], t[3], t[4] + x, t[5])
    return out


def _expand(node: Node, sc: Scene, sel: ActionSelection) -> list[Node]:
    p = sc.params
    out: list[Node] = []
    da = p.max_accel_change_mps2 + 1e-9
    a_k = _selection_accel(node.a, p)
    targets = [a_i for a_i in p.accel_targets_mps2 if abs(a_i - a_k) <= da]
    if node.lc:  # a running lane change continues with any acceleration target
        lat = [node.target]
        if node.k == 0:
            # an off-centre root (a change started by an earlier cycle): back to the centre, or
            # on to the neighbour band on that side (already paid for: no lane-change cost)
            seg = sc.band_at(node.lane, node.s)
            side = node.lane + (1 if seg is not None and node.d > seg[2] else -1)
            if side in sc.bands and sc.band_at(side, node.s) is not None:
                lat.append(side)
        for tgt in lat:
            for a_i in targets:
                c = _lc_child(node, sc, a_i, tgt, False, f"lc {_fmt(a_i)}")
                if c is not None:
                    out.append(c)
        return out
    j = node.k * sc.n_sub
    lst = sc.occ[node.lane][j]
    vd = sc.vd_at(node.s)
    a_idm = None
    if sel.use_idm and lst:
        e = _leader(lst, node.s)
        if e is not None:
            gap = e.rear_nom_m - node.s
            if gap < max(p.follow_range_m, p.follow_time_s * node.v):
                a_idm = idm_acceleration(node.v, vd, gap, e.v_nom_mps, p.idm)
                lo = max(p.idm_min_accel_mps2, a_k - p.max_accel_change_mps2)
                hi = a_k + p.max_accel_change_mps2
                a_idm = lo if a_idm < lo else (hi if a_idm > hi else a_idm)
    for a_i in targets:
        if sel.idm_exclusion and a_idm is not None and abs(a_i - a_idm) <= p.idm_exclusion_mps2:
            continue
        c = _accel_child(node, sc, a_i, _fmt(a_i))
        if c is not None:
            out.append(c)
    if a_idm is not None:
        c = _accel_child(node, sc, a_idm, "idm")
        if c is not None:
            out.append(c)
    if sel.velocity_targets:
        for v_t, label in ((vd, "v_d"), (0.0, "v_0")):
            c = _profile_child(node, sc, v_t, label)
            if c is not None:
                out.append(c)
    if sel.lane_changes and node.v >= p.lane_change_min_speed_mps:
        for direction in (1, -1):
            tgt = node.lane + direction
            if tgt not in sc.bands or sc.band_at(tgt, node.s) is None:
                continue
            if sel.mobil_gating and not _mobil_ok(node, sc, tgt, direction):
                continue
            name = "lc_left" if direction > 0 else "lc_right"
            for a_i in targets:
                c = _lc_child(node, sc, a_i, tgt, True, f"{name} {_fmt(a_i)}")
                if c is not None:
                    out.append(c)
    return out
