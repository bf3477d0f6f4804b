"""The compiled search: A*, node expansion and h_all over flat arrays (numba).

This module is the fast engine behind `planner.search.astar`. The readable reference is the
pure-Python code it mirrors statement by statement:

    expansion.py   expand, _accel_child, _profile_child, _keep_child, _lc_child, _mobil_ok,
                   _check, _can_stop, _courtesy, neighbors
    heuristics.py  h_all
    search.py      astar (incumbent pruning, duplicate merging, tie-breaks (f, g, counter))
    models/        idm_acceleration, mobil_lane_change, velocity_profile, stops_within,
                   simulate_lateral (Pure Pursuit)

Every rule, bound and check is documented there; here only the data layout is. A change of
the planner's behaviour goes into both (tests/planner/test_kernel.py runs both engines on the
committed benchmark problems and requires the same optimal cost, path and node counts).

Layout (`pack_scene`): bands are numbered bi = 0..nb-1 in the order of Scene.bands;
entries of band bi at fine index j are E_*[ptr[bi * n_fine + j] : ptr[bi * n_fine + j + 1]]
in rear order (Scene.occ); blockers (non-rear entries: front + L + gap_rear, rear - gap_front)
likewise; agents and static obstacles have integer ids. Scalars travel in one float array P
(indices below). Nodes live in growing arrays; the duplicate table maps the state key to
the best g.
"""

from __future__ import annotations

import heapq
import math
import os
import time

import numpy as np

try:  # numba is a dependency; without it (or with GBMP_NO_JIT=1) the Python engine is used
    if os.environ.get("GBMP_NO_JIT"):
        raise ImportError("GBMP_NO_JIT set")
    import numba
    from numba import njit, types
    from numba.typed import Dict

    _KEY_T = types.Tuple((types.int64,) * 7)
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None
    HAVE_NUMBA = False

    def njit(*args, **kwargs):
        if args and callable(args[0]):
            return args[0]
        return lambda f: f


def _leaf(f):
    """njit for the search's helpers, without numba's reference counting (its `_nrt=False`).

    A compiled function increfs and decrefs every array argument it binds, with atomic
    instructions; numba's refcount pruning removes few of those pairs in functions with early
    returns, so the search spent ~16 % of its time in NRT_incref / NRT_decref (perf, session 8)
    and h_all ~30 % of its own. The helpers only read and write arrays their caller owns and
    allocate nothing, so they need no counts; only `_search` and `_grow`, which allocate, keep
    them. Without the option (a numba that drops it) this is plain njit."""
    return _njit_leaf(f)


if HAVE_NUMBA:
    try:
        njit(_nrt=False)(lambda: 0)()
        _njit_leaf = njit(cache=True, _nrt=False)
    except Exception:  # pragma: no cover - a numba without the private option
        _njit_leaf = njit(cache=True)
else:  # pragma: no cover
    _njit_leaf = njit

__all__ = ["HAVE_NUMBA", "KernelResult", "pack_scene", "run_search", "ACTION_KINDS"]

_INF = math.inf
_VEHICLE = 0

# ---- scalar parameter indices (P) -------------------------------------------------------------
P_DT, P_H, P_L, P_W = 0, 1, 2, 3
P_GFRONT, P_GREAR, P_GTV = 4, 5, 6
P_S0F, P_TAU = 7, 8
P_LATMAX, P_VLATMIN, P_VDC, P_HAS_VDC = 9, 10, 11, 12
P_WF, P_WC, P_WV, P_WA, P_WJ, P_WLC = 13, 14, 15, 16, 17, 18
P_TERM_DECEL, P_AUNC = 19, 20
P_DA = 21  # max_accel_change
P_IDM_AMAX, P_IDM_B, P_IDM_T, P_IDM_S0, P_IDM_DELTA, P_IDM_FLOOR = 22, 23, 24, 25, 26, 27
P_IDM_MIN, P_FOLLOW_RANGE, P_FOLLOW_TIME, P_IDM_EXCL = 28, 29, 30, 31
P_VL_AMAX, P_VL_DMAX, P_VL_JMAX = 32, 33, 34
P_LC_MIN_V, P_LC_DONE, P_LAT_MARGIN = 35, 36, 37
P_PP_GAIN, P_PP_LMIN, P_PP_LMAX, P_PP_STEP = 38, 39, 40, 41
P_KMAX, P_KDOTMAX, P_AABS = 42, 43, 44
P_MOB_POL, P_MOB_THR, P_MOB_BSAFE, P_MOB_BIAS = 45, 46, 47, 48
P_VD_S0, P_VD_DS = 49, 50
P_GOAL, P_SGAIN = 51, 52
P_HB_AHI, P_HB_ALO, P_HB_JHI = 53, 54, 55
P_LC_CORR = 56
P_AABS_OVER = 57
P_MOB_AHEAD = 58  # mobil_anticipation_s in fine steps
P_WCONS, P_APREV = 59, 60  # w_consistency (0: off or no previous plan), a_previous_mps2
N_P = 61

# ---- flags (I) ------------------------------------------------------------------------------
I_NSTEPS, I_NSUB, I_LANE0, I_SINGLE, I_TERM, I_NB = 0, 1, 2, 3, 4, 5
I_USE_IDM, I_IDM_EXCL, I_VT, I_MOBIL, I_LC, I_HALL = 6, 7, 8, 9, 10, 11
I_NTARGETS = 12
N_I = 13

# action codes: kind * 16 + index of the acceleration target
A_ACCEL, A_IDM, A_VD, A_V0, A_LC, A_LCL, A_LCR, A_ROOT = 0, 1, 2, 3, 4, 5, 6, 7
ACTION_KINDS = ("accel", "idm", "v_d", "v_0", "lc", "lc_left", "lc_right", "root")

# search status
S_FOUND, S_EXHAUSTED, S_DEADLINE, S_BUDGET = 0, 1, 2, 3

_COLLIDE = -2
_NONE = -1
# the stretch 1 - kappa_m d is kept >= this (planner.frenet.MIN_STRETCH, repeated here as a
# compile-time constant of the cached kernels)
_MIN_STRETCH = 0.5


class KernelResult:
    """Output of `run_search`: status (S_*), goal index (-1 none), counters and the node
    arrays (k, lane, target, lc, parent, action, state (s, d, theta, kappa, v, a), g, terms)."""

    __slots__ = ("status", "goal", "expanded", "generated", "ints", "state", "g", "terms")

    def __init__(self, status, goal, expanded, generated, ints, state, g, terms):
        self.status = status
        self.goal = goal
        self.expanded = expanded
        self.generated = generated
        self.ints = ints
        self.state = state
        self.g = g
        self.terms = terms


# =============================================================================================
# packing (Python)
# =============================================================================================


def pack_scene(sc, sel, use_h_all: bool):
    """Flat arrays of a Scene for the kernel (module docstring). Cached on the scene."""
    cache = sc.__dict__.get("_kernel_pack")
    if cache is None:
        cache = sc._kernel_pack = _pack_static(sc)
    arrays, P = cache
    p = sc.params
    I = np.zeros(N_I, dtype=np.int64)
    I[I_NSTEPS] = sc.n_steps
    I[I_NSUB] = sc.n_sub
    I[I_LANE0] = arrays["band_index"][sc.lane0]
    I[I_SINGLE] = 1 if sc.single_lane else 0
    I[I_TERM] = 1 if sc.terminal_check else 0
    I[I_NB] = len(sc.bands)
    I[I_USE_IDM] = sel.use_idm
    I[I_IDM_EXCL] = sel.idm_exclusion
    I[I_VT] = sel.velocity_targets
    I[I_MOBIL] = sel.mobil_gating
    I[I_LC] = sel.lane_changes
    I[I_HALL] = 1 if use_h_all else 0
    I[I_NTARGETS] = len(p.accel_targets_mps2)
    return arrays, P, I


def _pack_static(sc):
    from planner.expansion import mobil_anticipation_steps

    p = sc.params
    offs = list(sc.bands)
    band_index = {o: i for i, o in enumerate(offs)}
    nb = len(offs)
    left = np.array([band_index.get(o + 1, -1) for o in offs], dtype=np.int64)
    right = np.array([band_index.get(o - 1, -1) for o in offs], dtype=np.int64)
    seg_ptr = [0]
    segs = []
    for o in offs:
        for seg in sc.bands[o]:
            segs.append((seg[0], seg[1], seg[2]))
        seg_ptr.append(len(segs))
    f64 = np.float64
    grids = sc.__dict__.get("_grid_arrays")  # build_scene's arrays of vd_list, kappa_list, ...
    if grids is None:
        grids = (sc.vd_list, sc.kappa_list, sc.vd_suffix_min, sc.vd_suffix_max)
    grids = tuple(np.ascontiguousarray(x, dtype=f64) for x in grids)
    vd = grids[0]
    # the columns of sc.occupancy (rows already in Scene.occ order), agent ids numbered in order
    # of first appearance, the blockers (non-rear entries) and vd's sparse min / max tables
    occ = sc.occupancy
    E, Ei, bptr, B, vd_mn, vd_mx = _pack_columns(
        occ.vals, occ.rear, occ.kind, occ.name, len(occ.names), occ.cell, len(occ.ptr) - 1,
        sc.ego_length_m + p.gap_rear_m, p.gap_front_m, vd,
    )
    fr = sc.frame
    arrays = {
        "band_index": band_index,
        "offs": np.array(offs, dtype=np.int64),
        "left": left,
        "right": right,
        "seg_ptr": np.array(seg_ptr, dtype=np.int64),
        "segs": np.array(segs, dtype=f64).reshape(-1, 3),
        "ptr": occ.ptr,
        "E": E,
        "Ei": Ei,
        "bptr": bptr,
        "B": B,
        "vd": vd,
        "kap": grids[1],
        "suf_min": grids[2],
        "suf_max": grids[3],
        "vd_mn": vd_mn,
        "vd_mx": vd_mx,
        "targets": np.asarray(p.accel_targets_mps2, dtype=f64),
        # FrenetFrame._segment_table as one row per segment
        "fseg": np.column_stack(
            (fr.s_vertices[:-1], fr._seg_len, fr.x[:-1], fr.y[:-1], fr._ux, fr._uy,
             fr._nx[:-1], fr._ny[:-1], fr._nx[1:], fr._ny[1:])
        ),
        "fls": fr.s_vertices,
        "fend": np.array([fr._nx[0], fr._ny[0], fr._nx[-1], fr._ny[-1]], dtype=f64),
        "fks": fr._ks,
        "fkh": fr._kh,
        # the metric curvature (FrenetFrame.metric_curvature) of the Frenet rates
        "fcs": fr._ms,
        "fcv": fr._mv,
        "nb": nb,
    }
    P = _params_vector(p).copy()
    P[P_H], P[P_L], P[P_W] = sc.fine_dt_s, sc.ego_length_m, sc.ego_width_m
    P[P_VLATMIN] = sc.v_lat_min_mps
    P[P_VDC] = sc.vd_const if sc.vd_const is not None else 0.0
    P[P_HAS_VDC] = 1.0 if sc.vd_const is not None else 0.0
    P[P_MOB_AHEAD] = float(mobil_anticipation_steps(sc))
    if sc.a_previous_mps2 is not None:
        P[P_WCONS], P[P_APREV] = p.weights.w_consistency, sc.a_previous_mps2
    P[P_VD_S0], P[P_VD_DS] = sc.vd_s0, sc.vd_ds
    P[P_GOAL], P[P_SGAIN] = sc.goal_s_m, sc.s_gain
    return arrays, P


# the parameter-only part of P per PlannerParams object: {id(params): (params, P)} (a planner
# keeps one params object for all its cycles; the object is kept so that its id stays unique)
_P_CACHE: dict[int, tuple] = {}


def _params_vector(p) -> np.ndarray:
    """P with every entry that depends on the PlannerParams only (the scene's are zero)."""
    hit = _P_CACHE.get(id(p))
    if hit is not None and hit[0] is p:
        return hit[1]
    from planner.heuristics import make_bounds

    hb = make_bounds(p)
    w_ = p.weights
    P = np.zeros(N_P, dtype=np.float64)
    P[P_DT] = p.dt_s
    P[P_GFRONT], P[P_GREAR], P[P_GTV] = p.gap_front_m, p.gap_rear_m, p.gap_front_time_s
    P[P_S0F], P[P_TAU] = p.follow_gap_s0_m, p.follow_headway_s
    P[P_LATMAX] = p.lat_accel_max_mps2
    P[P_WF], P[P_WC], P[P_WV], P[P_WA], P[P_WJ], P[P_WLC] = (
        w_.w_f, w_.w_c, w_.w_v, w_.w_a, w_.w_jerk, w_.w_lc
    )
    P[P_TERM_DECEL], P[P_AUNC] = p.terminal_decel_mps2, p.accel_uncertainty_mps2
    P[P_LC_CORR] = p.lane_change_corridor_m
    P[P_AABS_OVER] = p.lateral.a_abs_over_start_mps2
    P[P_DA] = p.max_accel_change_mps2
    i = p.idm
    P[P_IDM_AMAX], P[P_IDM_B], P[P_IDM_T], P[P_IDM_S0], P[P_IDM_DELTA], P[P_IDM_FLOOR] = (
        i.a_max_mps2, i.b_comf_mps2, i.time_headway_s, i.s0_m, i.delta, i.a_floor_mps2
    )
    P[P_IDM_MIN], P[P_FOLLOW_RANGE], P[P_FOLLOW_TIME] = p.idm_min_accel_mps2, p.follow_range_m, p.follow_time_s
    P[P_IDM_EXCL] = p.idm_exclusion_mps2
    P[P_VL_AMAX], P[P_VL_DMAX], P[P_VL_JMAX] = p.velocity.a_max_mps2, p.velocity.d_max_mps2, p.velocity.j_max_mps3
    P[P_LC_MIN_V], P[P_LC_DONE], P[P_LAT_MARGIN] = p.lane_change_min_speed_mps, p.lane_change_done_m, p.lat_margin_m
    pp = p.pure_pursuit
    P[P_PP_GAIN], P[P_PP_LMIN], P[P_PP_LMAX], P[P_PP_STEP] = (
        pp.lookahead_gain_s, pp.lookahead_min_m, pp.lookahead_max_m, pp.step_s
    )
    P[P_KMAX], P[P_KDOTMAX], P[P_AABS] = p.lateral.kappa_max_1pm, p.lateral.kappa_dot_max_1pms, p.lateral.a_abs_max_mps2
    m = p.mobil
    P[P_MOB_POL], P[P_MOB_THR], P[P_MOB_BSAFE], P[P_MOB_BIAS] = (
        m.politeness, m.threshold_mps2, m.b_safe_mps2, m.keep_right_bias_mps2
    )
    P[P_HB_AHI], P[P_HB_ALO], P[P_HB_JHI] = hb.a_hi, hb.a_lo, hb.j_hi
    P.flags.writeable = False
    if len(_P_CACHE) > 64:  # many short-lived params objects (tests, sweeps): start over
        _P_CACHE.clear()
    _P_CACHE[id(p)] = (p, P)
    return P


@njit(cache=True)
def _pack_columns(vals, rear, kind, name, n_names, cell, n_cells, lr, gf, vd):
    """The kernel's entry columns of an Occupancy (pack_scene): E (rear, front, v_lo, rear_nom,
    front_nom, v_nom), Ei (rear flag, kind, agent id numbered in order of first appearance),
    the blockers' pointers bptr and values B (front + L + gap_rear, rear - gap_front) of the
    non-rear rows, and the sparse tables vd_mn / vd_mx: row q holds the min / max of
    vd[i : i + 2^q] (inf / -inf where the window passes the end) while 2^q <= len(vd)."""
    n = vals.shape[1]
    E = np.empty((6, n))
    Ei = np.empty((3, n), dtype=np.int64)
    lut = np.full(n_names, -1, dtype=np.int64)
    n_ids = 0
    n_blk = 0
    bptr = np.zeros(n_cells + 1, dtype=np.int64)
    for r in range(n):
        for q, row in enumerate((0, 1, 2, 4, 5, 6)):
            E[q, r] = vals[row, r]
        nm = name[r]
        if lut[nm] < 0:
            lut[nm] = n_ids
            n_ids += 1
        Ei[0, r] = 1 if rear[r] else 0
        Ei[1, r] = kind[r]
        Ei[2, r] = lut[nm]
        if not rear[r]:
            n_blk += 1
            bptr[cell[r] + 1] += 1
    for c in range(n_cells):
        bptr[c + 1] += bptr[c]
    B = np.empty((2, n_blk))
    q = 0
    for r in range(n):  # rows are sorted by cell: the blockers of a cell stay contiguous
        if not rear[r]:
            B[0, q] = vals[1, r] + lr
            B[1, q] = vals[0, r] - gf
            q += 1
    nv = vd.shape[0]
    levels = 1
    w = 1
    while 2 * w <= nv:
        levels += 1
        w *= 2
    mn = np.empty((levels, nv))
    mx = np.empty((levels, nv))
    mn[0, :] = vd
    mx[0, :] = vd
    w = 1
    for lv in range(1, levels):
        for i in range(nv):
            if i < nv - w:
                a, b = mn[lv - 1, i], mn[lv - 1, i + w]
                mn[lv, i] = a if a <= b else b  # np.minimum (no NaN in vd)
                a, b = mx[lv - 1, i], mx[lv - 1, i + w]
                mx[lv, i] = a if a >= b else b
            else:
                mn[lv, i] = np.inf
                mx[lv, i] = -np.inf
        w *= 2
    return E, Ei, bptr, B, mn, mx


def run_search(sc, sel, use_h_all: bool, root, deadline_s: float, max_expansions: int) -> KernelResult:
    """A* on the packed scene from `root` (an expansion.Node; make_root has set
    sc.terminal_check). deadline_s: absolute time.perf_counter() value (inf: none)."""
    arrays, P, I = pack_scene(sc, sel, use_h_all)
    bi = arrays["band_index"]
    r = np.array([root.s, root.d, root.theta, root.kappa, root.v, root.a], dtype=np.float64)
    ri = np.array([bi[root.lane], bi[root.target], 1 if root.lc else 0], dtype=np.int64)
    dl = deadline_s if deadline_s != math.inf else 1e300
    out = _search(
        P, I, r, ri, float(dl), int(max_expansions),
        arrays["left"], arrays["right"], arrays["seg_ptr"], arrays["segs"],
        arrays["ptr"], arrays["E"], arrays["Ei"], arrays["bptr"], arrays["B"],
        arrays["vd"], arrays["kap"], arrays["suf_min"], arrays["suf_max"], arrays["vd_mn"], arrays["vd_mx"],
        arrays["targets"], arrays["fseg"], arrays["fls"], arrays["fend"],
        arrays["fks"], arrays["fkh"], arrays["fcs"], arrays["fcv"],
    )
    status, goal, expanded, generated, n, ints, state, g, terms = out
    return KernelResult(int(status), int(goal), int(expanded), int(generated), ints[:n], state[:n], g[:n], terms[:n])


# =============================================================================================
# small models
# =============================================================================================


@_leaf
def _snap(x):
    """States snapped to 1e-9 (expansion.Node): identical states compare equal exactly."""
    return math.floor(x * 1e9 + 0.5) / 1e9


@_leaf
def _idm(P, v, v_desired, gap, has_leader, v_leader):
    if gap <= 0.0:
        return P[P_IDM_FLOOR]
    if v < 0.0:
        v = 0.0
    a_max = P[P_IDM_AMAX]
    if v_desired > 0.0:
        free = a_max * (1.0 - (v / v_desired) ** P[P_IDM_DELTA])
    else:
        free = -P[P_IDM_B] if v > 0.0 else 0.0
    if gap == _INF:
        acc = free
    else:
        vl = v_leader if has_leader else 0.0
        x = v * P[P_IDM_T] + v * (v - vl) / (2.0 * math.sqrt(a_max * P[P_IDM_B]))
        s_star = P[P_IDM_S0] + (x if x > 0.0 else 0.0)
        ratio = s_star / gap
        acc = free - a_max * ratio * ratio
    return acc if acc > P[P_IDM_FLOOR] else P[P_IDM_FLOOR]


@_leaf
def _following_cost(gap, v, s0, headway):
    des = s0 + headway * (v if v > 0.0 else 0.0)
    x = 1.0 - gap / des
    return x * x if x > 0.0 else 0.0


@_leaf
def _stops_within(v, a, jerk, dt):
    """transitions.stops_within; -1.0 for None."""
    eps = 1e-12
    if v <= eps:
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


@_leaf
def _up_segments(dv, a0, a_lim, j, out, sign):
    """transitions._up_segments into out[:, (dur, jerk)] with the jerk times sign; returns count."""
    x = (2.0 * j * dv + a0 * a0) * 0.5
    a_peak = math.sqrt(x if x > 0.0 else 0.0)
    if a_peak <= a_lim:
        out[0, 0], out[0, 1] = (a_peak - a0) / j, sign * j
        out[1, 0], out[1, 1] = a_peak / j, sign * -j
        return 2
    if a0 <= a_lim:
        t1, j1, dv1 = (a_lim - a0) / j, j, (a_lim * a_lim - a0 * a0) / (2.0 * j)
    else:
        t1, j1, dv1 = (a0 - a_lim) / j, -j, (a0 * a0 - a_lim * a_lim) / (2.0 * j)
    dv3 = a_lim * a_lim / (2.0 * j)
    t2 = (dv - dv1 - dv3) / a_lim
    out[0, 0], out[0, 1] = t1, sign * j1
    out[1, 0], out[1, 1] = (t2 if t2 > 0.0 else 0.0), sign * 0.0
    out[2, 0], out[2, 1] = a_lim / j, sign * -j
    return 3


@_leaf
def _velocity_profile(P, v0, a0, v_target, ph, segbuf):
    """transitions.velocity_profile: phases into ph[i] = (t0, s, v, a, jerk); returns
    (n_phases, duration, s_end, v_target, jerk_limit_exceeded)."""
    j = P[P_VL_JMAX]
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
            j_stop = a0 * a0 / (2.0 * v0)
            segbuf[0, 0], segbuf[0, 1] = -a0 / j_stop, j_stop
            nseg = 1
            exceeded = j_stop > j * (1 + 1e-9)
        else:
            nseg = _up_segments(dv, a0, P[P_VL_AMAX], j, segbuf, 1.0)
    elif v_target < v_stop - tol:
        nseg = _up_segments(-dv, -a0, P[P_VL_DMAX], j, segbuf, -1.0)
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
        d2 = dur * dur
        s, v, a = s + v * dur + 0.5 * a * d2 + jj * d2 * dur / 6.0, v + a * dur + 0.5 * jj * d2, a + jj * dur
        t += dur
    if n == 0:
        ph[0, 0], ph[0, 1], ph[0, 2], ph[0, 3], ph[0, 4] = 0.0, 0.0, v0, a0, 0.0
        n = 1
    return n, t, s, v_target, exceeded


@_leaf
def _bisect_right(arr, x):
    lo, hi = 0, arr.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if x < arr[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


# =============================================================================================
# scene lookups
# =============================================================================================


@_leaf
def _band_at(seg_ptr, segs, b, s):
    """Index of the segment of band b containing s, -1 if none (Scene.band_at)."""
    if b < 0:
        return -1
    for q in range(seg_ptr[b], seg_ptr[b + 1]):
        if segs[q, 0] <= s <= segs[q, 1]:
            return q
    return -1


@_leaf
def _grid(arr, P, s):
    i = int((s - P[P_VD_S0]) / P[P_VD_DS])
    n = arr.shape[0]
    return arr[0 if i < 0 else (n - 1 if i >= n else i)]


@_leaf
def _check(ptr, E, Ei, idx, s, rear_lim, front_lim, skip_rear):
    """expansion._check on the list `idx` = b * n_fine + j: entry index, _NONE or _COLLIDE."""
    for q in range(ptr[idx], ptr[idx + 1]):
        if E[0, q] >= s:
            return _COLLIDE if E[0, q] < front_lim else q
        if E[1, q] > rear_lim:
            if skip_rear and Ei[0, q] == 1:
                continue
            return _COLLIDE
    return _NONE


@_leaf
def _leader(ptr, E, idx, s):
    for q in range(ptr[idx], ptr[idx + 1]):
        if E[0, q] >= s:
            return q
    return _NONE


@_leaf
def _can_stop(P, I, E, Ei, q, s, v):
    if q < 0 or I[I_TERM] == 0:
        return True
    room = E[0, q] - s - P[P_GFRONT] - P[P_GTV] * v
    need = v * v / (2.0 * P[P_TERM_DECEL])
    b_l = P[P_AUNC]
    if Ei[1, q] == _VEHICLE and b_l > 0.0:
        vl = E[2, q] if E[2, q] > 0.0 else 0.0
        need -= vl * vl / (2.0 * b_l)
    return room >= need


@_leaf
def _courtesy(P, I, ptr, E, Ei, n_fine, band, j, s, v, lead_gap, lead_v):
    L = P[P_L]
    rear = s - L
    fol = -1
    best = -_INF
    idx = band * n_fine + j
    for q in range(ptr[idx], ptr[idx + 1]):
        if E[0, q] >= rear:
            break
        if Ei[1, q] == _VEHICLE and E[1, q] <= rear and E[4, q] > best:
            if Ei[0, q] == 1 and band == I[I_LANE0]:
                continue
            best = E[4, q]
            fol = q
    if fol < 0 or rear - E[4, fol] > 80.0:
        return 0.0
    gap_f = rear - E[4, fol]
    vf = E[5, fol]
    vdes = vf if vf > 1.0 else 1.0
    a_ego = _idm(P, vf, vdes, gap_f, True, v)
    if lead_gap == _INF:
        a_ref = _idm(P, vf, vdes, _INF, False, 0.0)
    else:
        a_ref = _idm(P, vf, vdes, gap_f + L + lead_gap, True, lead_v)
    x = a_ref - a_ego
    return x * x if x > 0.0 else 0.0


@_leaf
def _neighbors(ptr, E, Ei, idx, s, length, out):
    """expansion.neighbors into out = (has_lead, lead_gap, lead_v, has_fol, fol_gap, fol_v);
    returns overlap."""
    out[0] = 0.0
    out[3] = 0.0
    fol_front = -_INF
    over = False
    rear = s - length
    for q in range(ptr[idx], ptr[idx + 1]):
        if E[0, q] >= s:
            out[0], out[1], out[2] = 1.0, E[3, q] - s, E[5, q]
            break
        if E[1, q] <= rear:
            if Ei[1, q] == _VEHICLE and E[4, q] > fol_front:
                fol_front = E[4, q]
                out[3], out[4], out[5] = 1.0, rear - E[4, q], E[5, q]
        elif Ei[0, q] == 0:
            over = True
    return over


@_leaf
def _mobil_ok(P, I, ptr, E, Ei, n_fine, vd_arr, k, lane, s, v, target, direction, nb_buf):
    j0 = k * I[I_NSUB]
    j = min(j0 + int(P[P_MOB_AHEAD]), n_fine - 1)
    s = s + v * (j - j0) * P[P_H]
    L = P[P_L]
    now = nb_buf[0]
    tgt = nb_buf[1]
    _neighbors(ptr, E, Ei, lane * n_fine + j, s, L, now)
    over = _neighbors(ptr, E, Ei, target * n_fine + j, s, L, tgt)
    if over:
        return False
    vdes = _grid(vd_arr, P, s)
    a_ego_now = _idm(P, v, vdes, now[1] if now[0] > 0 else _INF, now[0] > 0, now[2])
    a_ego_after = _idm(P, v, vdes, tgt[1] if tgt[0] > 0 else _INF, tgt[0] > 0, tgt[2])
    a_nf_now = a_nf_after = a_of_now = a_of_after = 0.0
    if tgt[3] > 0:
        gap_f, v_f = tgt[4], tgt[5]
        if tgt[0] > 0:
            a_nf_now = _idm(P, v_f, v_f, gap_f + L + tgt[1], True, tgt[2])
        else:
            a_nf_now = _idm(P, v_f, v_f, _INF, False, 0.0)
        a_nf_after = _idm(P, v_f, v_f, gap_f, True, v)
    if now[3] > 0:
        gap_f, v_f = now[4], now[5]
        a_of_now = _idm(P, v_f, v_f, gap_f, True, v)
        if now[0] > 0:
            a_of_after = _idm(P, v_f, v_f, gap_f + L + now[1], True, now[2])
        else:
            a_of_after = _idm(P, v_f, v_f, _INF, False, 0.0)
    b_safe = P[P_MOB_BSAFE]
    safe = a_nf_after >= -b_safe and a_ego_after >= -b_safe
    incentive = (a_ego_after - a_ego_now) + P[P_MOB_POL] * (
        (a_nf_after - a_nf_now) + (a_of_after - a_of_now)
    )
    bias = P[P_MOB_BIAS] * (1 if direction > 0 else (-1 if direction < 0 else 0))
    change = safe and incentive > P[P_MOB_THR] + bias
    return change and safe


# =============================================================================================
# edges
# =============================================================================================


@_leaf
def _keep_child(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                k, band, g0, ss, vs, as_, n, jerk_sq, started, out_state, out_terms):
    """expansion._keep_child; fills out_state (s, d, theta, kappa, v, a), out_terms; returns g
    or -1.0 if rejected."""
    L = P[P_L]
    g_front, g_rear, g_tv = P[P_GFRONT], P[P_GREAR], P[P_GTV]
    j0 = k * I[I_NSUB]
    base = band * n_fine
    s, v = ss[n - 1], vs[n - 1]
    idx = base + j0 + n
    e_end = _NONE
    if ptr[idx + 1] > ptr[idx]:
        e_end = _check(ptr, E, Ei, idx, s, s - L - g_rear, s + g_front + g_tv * v, True)
    if e_end == _COLLIDE or not _can_stop(P, I, E, Ei, e_end, s, v):
        return -1.0
    qseg = _band_at(seg_ptr, segs, band, s)
    if qseg < 0:
        return -1.0
    s0f, tau = P[P_S0F], P[P_TAU]
    lat_max = P[P_LATMAX]
    vmax = vs[0]
    for m in range(1, n):
        if vs[m] > vmax:
            vmax = vs[m]
    curvy = vmax > P[P_VLATMIN]
    has_vdc = P[P_HAS_VDC] > 0.0
    vd_c = P[P_VDC]
    sum_f = sum_v = sum_a = 0.0
    j = j0
    for m in range(n):
        s, v, a = ss[m], vs[m], as_[m]
        j += 1
        if curvy and v * v * abs(_grid(kap_arr, P, s)) > lat_max:
            return -1.0
        idx = base + j
        if ptr[idx + 1] > ptr[idx]:
            if m == n - 1:
                e = e_end
            else:
                e = _check(ptr, E, Ei, idx, s, s - L - g_rear, s + g_front + g_tv * v, True)
            if e == _COLLIDE:
                return -1.0
            if e >= 0:
                sum_f += _following_cost(E[3, e] - s, v, s0f, tau)
        x = v - (vd_c if has_vdc else _grid(vd_arr, P, s))
        sum_v += x * x
        sum_a += a * a
    s, v, a = ss[n - 1], vs[n - 1], as_[n - 1]
    if e_end >= 0:
        jc = _courtesy(P, I, ptr, E, Ei, n_fine, band, j, s, v, E[3, e_end] - s, E[5, e_end])
    else:
        jc = _courtesy(P, I, ptr, E, Ei, n_fine, band, j, s, v, _INF, 0.0)
    g = _terms(P, out_terms, sum_f / n, jc, sum_v / n, sum_a / n, jerk_sq, started, g0)
    out_state[0] = s
    out_state[1] = segs[qseg, 2]
    out_state[2] = 0.0
    out_state[3] = _grid(kap_arr, P, s)
    out_state[4] = v
    out_state[5] = a
    return g


@_leaf
def _terms(P, out, mean_f, jc, mean_v, mean_a, mean_jerk, started, g0):
    dt = P[P_DT]
    out[0] = dt * P[P_WF] * mean_f
    out[1] = dt * P[P_WC] * jc
    out[2] = dt * P[P_WV] * mean_v
    out[3] = dt * P[P_WA] * mean_a
    out[4] = dt * P[P_WJ] * mean_jerk
    out[5] = P[P_WLC] * (1.0 if started else 0.0)
    return g0 + out[0] + out[1] + out[2] + out[3] + out[4] + out[5]


@_leaf
def _accel_samples(P, I, s, v, a, a_t, ss, vs, as_):
    """The fine samples of expansion._accel_child; returns its j_jerk (the squared jerk, or
    for an edge that comes to rest the mean squared finite-difference jerk, expansion._mean_sq_jerk)."""
    dt = P[P_DT]
    h = P[P_H]
    n = I[I_NSUB]
    jerk = (a_t - a) / dt
    t_stop = _stops_within(v, a, jerk, dt)
    s_stop = 0.0
    if t_stop >= 0.0:
        t2 = t_stop * t_stop
        s_stop = s + v * t_stop + 0.5 * a * t2 + jerk * t2 * t_stop / 6.0
    for m in range(1, n + 1):
        t = m * h if m < n else dt
        if t_stop >= 0.0 and t >= t_stop:
            ss[m - 1] = s_stop
            vs[m - 1] = 0.0
            as_[m - 1] = 0.0
        else:
            t2 = t * t
            ss[m - 1] = s + v * t + 0.5 * a * t2 + jerk * t2 * t / 6.0
            vs[m - 1] = v + a * t + 0.5 * jerk * t2
            as_[m - 1] = a + jerk * t
    if t_stop < 0.0:
        return jerk * jerk
    return _mean_sq_jerk(a, as_, n, h)


@_leaf
def _mean_sq_jerk(a0, as_, n, h):
    """expansion._mean_sq_jerk over as_[:n]."""
    jsq = 0.0
    prev = a0
    for m in range(n):
        x = (as_[m] - prev) / h
        jsq += x * x
        prev = as_[m]
    return jsq / n


@_leaf
def _to_reference_s(fcs, fcv, s0, d, ss, n):
    """expansion._to_reference_s in place on ss[:n] (fcs, fcv: the metric curvature's table)."""
    if d == 0.0:
        return
    q = _bisect_right(fcs, s0) - 1
    s = s0
    u_prev = s0
    for m in range(n):
        k, q = _interp_tab(fcs, fcv, s, q)
        f = 1.0 - k * d
        u = ss[m]
        s = s + (u - u_prev) / (f if f > _MIN_STRETCH else _MIN_STRETCH)
        u_prev = u
        ss[m] = s


@_leaf
def _reachable(P, v, a, v_t, dt):
    jm = P[P_VL_JMAX]
    ap = 0.5 * (jm * dt + a)
    up = (ap * ap / jm - a * a / (2.0 * jm)) if ap > 0.0 else -_INF
    an = 0.5 * (jm * dt - a)
    dn = (an * an / jm - a * a / (2.0 * jm)) if an > 0.0 else -_INF
    return v - dn - 1e-9 <= v_t <= v + up + 1e-9


@_leaf
def _profile_samples(P, I, s0, v0, a0, v_t, ss, vs, as_, ph, segbuf):
    """The fine samples of expansion._profile_child; returns mean squared jerk or -1.0."""
    dt = P[P_DT]
    if not _reachable(P, v0, a0, v_t, dt):
        return -1.0
    nph, dur, s_end, vt, exceeded = _velocity_profile(P, v0, a0, v_t, ph, segbuf)
    if dur > dt + 1e-9 or exceeded:
        return -1.0
    h = P[P_H]
    n = I[I_NSUB]
    for m in range(1, n + 1):
        t = m * h if m < n else dt
        if t >= dur:
            so, v, a = s_end + vt * (t - dur), vt, 0.0
        else:
            tq = t if t >= 0.0 else 0.0
            q = 0
            for r in range(nph):
                if ph[r, 0] <= tq:
                    q = r
                else:
                    break
            tt = tq - ph[q, 0]
            t2 = tt * tt
            so = ph[q, 1] + ph[q, 2] * tt + 0.5 * ph[q, 3] * t2 + ph[q, 4] * t2 * tt / 6.0
            v = ph[q, 2] + ph[q, 3] * tt + 0.5 * ph[q, 4] * t2
            a = ph[q, 3] + ph[q, 4] * tt
        if v < -1e-9:
            return -1.0
        ss[m - 1] = s0 + so
        vs[m - 1] = v if v > 0.0 else 0.0
        as_[m - 1] = a
    return _mean_sq_jerk(a0, as_, n, h)


@_leaf
def _walk(arr, x, q):
    """bisect_right(arr, x) - 1 (clamped at 0), walking from the index q of a nearby x: the
    rollouts query increasing s, so this is O(1) where a bisection costs log(n) on the long
    vertex tables of junction-internal lanes."""
    n = arr.shape[0]
    if q < 0:
        q = 0
    elif q > n - 1:
        q = n - 1
    while q + 1 < n and arr[q + 1] <= x:
        q += 1
    while q > 0 and arr[q] > x:
        q -= 1
    return q


@_leaf
def _to_xy(fseg, fls, fend, s, d, q):
    """FrenetFrame.to_cartesian (inlined in models.pure_pursuit); q: index hint; returns
    (x, y, segment index)."""
    last = fseg.shape[0] - 1
    q = _walk(fls, s, q)
    q = last if q > last else q
    s_i, Lq, x_i, y_i, ux_i, uy_i = fseg[q, 0], fseg[q, 1], fseg[q, 2], fseg[q, 3], fseg[q, 4], fseg[q, 5]
    tau = (s - s_i) / Lq
    x = x_i + tau * Lq * ux_i
    y = y_i + tau * Lq * uy_i
    if tau <= 0.0 and q == 0:
        x, y = x + d * fend[0], y + d * fend[1]
    elif tau >= 1.0 and q == last:
        x, y = x + d * fend[2], y + d * fend[3]
    else:
        nx = (1.0 - tau) * fseg[q, 6] + tau * fseg[q, 8]
        ny = (1.0 - tau) * fseg[q, 7] + tau * fseg[q, 9]
        kk = d / math.sqrt(nx * nx + ny * ny)
        x, y = x + kk * nx, y + kk * ny
    return x, y, q


@_leaf
def _interp_tab(xs, ys, s, q):
    """Piecewise-linear table lookup (FrenetFrame.heading / curvature); q: index hint;
    returns (value, index)."""
    if s <= xs[0]:
        return ys[0], q
    if s >= xs[xs.shape[0] - 1]:
        return ys[ys.shape[0] - 1], q
    q = _walk(xs, s, q)
    return ys[q] + (ys[q + 1] - ys[q]) * (s - xs[q]) / (xs[q + 1] - xs[q]), q


@_leaf
def _simulate_lateral(P, fseg, fls, fend, fks, fkh, fcs, fcv,
                      s, d, theta_rel, kappa, v, a, a_target, d_target, ro, end):
    """models.pure_pursuit.simulate_lateral; samples into ro[i] = (s, d, v, a), end state into
    end = (s, d, theta_rel, kappa, v, a); returns the sample count, 0 if infeasible."""
    dt = P[P_DT]
    h = P[P_PP_STEP]
    n = max(1, int(math.ceil(dt / h - 1e-9)))
    j = (a_target - a) / dt
    dk_max = P[P_KDOTMAX]
    k_max = P[P_KMAX]
    a_lim = max(P[P_AABS], abs(a) + P[P_AABS_OVER])
    a2_max = a_lim * a_lim
    gain, l_min, l_max = P[P_PP_GAIN], P[P_PP_LMIN], P[P_PP_LMAX]
    t = 0.0
    s_lon = 0.0
    v_cur = v
    v1 = v
    a1 = a
    q0 = _bisect_right(fls, s) - 1  # index hints of the five table lookups per step
    q1 = _bisect_right(fls, s + l_min) - 1
    q2 = _bisect_right(fks, s) - 1
    q3 = _bisect_right(fcs, s) - 1
    q4 = q3
    for i in range(1, n + 1):
        t1 = dt if i == n else i * h
        step = t1 - t
        L = gain * v_cur
        L = l_min if L < l_min else (l_max if L > l_max else L)
        x, y, q0 = _to_xy(fseg, fls, fend, s, d, q0)
        tx, ty, q1 = _to_xy(fseg, fls, fend, s + L, d_target, q1)
        psi, q2 = _interp_tab(fks, fkh, s, q2)
        psi += theta_rel
        ex, ey = tx - x, ty - y
        ld2 = ex * ex + ey * ey
        k_cmd = 2.0 * (math.cos(psi) * ey - math.sin(psi) * ex) / ld2 if ld2 > 1e-18 else 0.0
        dk = dk_max * step
        diff = k_cmd - kappa
        k_new = kappa + (dk if diff > dk else (-dk if diff < -dk else diff))
        tt = t1 * t1
        s1_lon = v * t1 + 0.5 * a * tt + j * tt * t1 / 6.0
        v1 = v + a * t1 + 0.5 * j * tt
        a1 = a + j * t1
        if v1 < 0.0:
            return 0
        sigma = s1_lon - s_lon
        k_mid = 0.5 * (kappa + k_new)
        kr, q3 = _interp_tab(fcs, fcv, s, q3)
        f = 1.0 - kr * d
        ds1 = math.cos(theta_rel) / (f if f > _MIN_STRETCH else _MIN_STRETCH)
        sm = s + 0.5 * sigma * ds1
        dm = d + 0.5 * sigma * math.sin(theta_rel)
        thm = theta_rel + 0.5 * sigma * (k_mid - kr * ds1)
        kr, q4 = _interp_tab(fcs, fcv, sm, q4)
        f = 1.0 - kr * dm
        ds2 = math.cos(thm) / (f if f > _MIN_STRETCH else _MIN_STRETCH)
        s += sigma * ds2
        d += sigma * math.sin(thm)
        theta_rel += sigma * (k_mid - kr * ds2)
        kappa = k_new
        if abs(kappa) > k_max:
            return 0
        lat = v1 * v1 * kappa
        a2 = a1 * a1 + lat * lat
        if a2 > a2_max:
            return 0
        ro[i - 1, 0], ro[i - 1, 1], ro[i - 1, 2], ro[i - 1, 3] = s, d, v1, a1
        t, s_lon, v_cur = t1, s1_lon, v1
    end[0], end[1], end[2], end[3], end[4], end[5] = s, d, theta_rel, kappa, v1, a1
    return n


@_leaf
def _lc_child(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
              fseg, fls, fend, fks, fkh, fcs, fcv, left, right,
              k, lane, st, g0, a_t, target, started, ro, end, out_state, out_terms):
    """expansion._lc_child; returns (g or -1.0, done)."""
    qt = _band_at(seg_ptr, segs, target, st[0])
    if qt < 0:
        return -1.0, False
    nro = _simulate_lateral(P, fseg, fls, fend, fks, fkh, fcs, fcv,
                            st[0], st[1], st[2], st[3], st[4], st[5], a_t, segs[qt, 2], ro, end)
    if nro == 0:
        return -1.0, False
    L = P[P_L]
    g_front, g_rear, g_tv = P[P_GFRONT], P[P_GREAR], P[P_GTV]
    s0f, tau = P[P_S0F], P[P_TAU]
    same = lane == target
    qo = _band_at(seg_ptr, segs, lane, st[0])
    d_o = segs[qo, 2] if qo >= 0 else segs[qt, 2]
    d_t = segs[qt, 2]
    thr = 0.5 * P[P_W] + P[P_LAT_MARGIN] + 1.0
    half = 0.5 * abs(d_t - d_o)  # the ego's centre is in the origin lane while within this
    # the neighbour band on the side of d while settling on the own band's centre
    sb = -1
    d_s = 0.0
    if same:
        sb = left[lane] if st[1] > d_o else right[lane]
        if sb >= 0:
            qs = _band_at(seg_ptr, segs, sb, st[0])
            if qs >= 0:
                d_s = segs[qs, 2]
            else:
                sb = -1
    ratio = max(1, int(np.rint(P[P_H] / P[P_PP_STEP])))
    nsub = I[I_NSUB]
    j = k * nsub
    sum_f = sum_v = sum_a = 0.0
    e1 = e2 = _NONE
    corr = P[P_LC_CORR]
    bounded = corr < _INF
    d_lo = min(d_o, d_t, st[1]) - corr
    d_hi = max(d_o, d_t, st[1]) + corr
    s_prev = st[0]
    # the samples of expansion._lc_child: every ratio-th rollout step, and the last one
    n = min(nsub, (nro + ratio - 1) // ratio)
    for q in range(n):
        i = min((q + 1) * ratio - 1, nro - 1)
        s, d, v, a = ro[i, 0], ro[i, 1], ro[i, 2], ro[i, 3]
        j += 1
        if _band_at(seg_ptr, segs, target, s) < 0:
            return -1.0, False
        if bounded and (d < d_lo or d > d_hi or s < s_prev):
            return -1.0, False
        s_prev = s
        lo, hi = s - L - g_rear, s + g_front + g_tv * v
        in_o = same or abs(d - d_o) < thr
        in_t = (not same) and abs(d - d_t) < thr
        e1 = _NONE
        io = lane * n_fine + j
        if in_o and ptr[io + 1] > ptr[io]:
            e1 = _check(ptr, E, Ei, io, s, lo, hi, same or abs(d - d_o) < half)
        if e1 == _COLLIDE:
            return -1.0, False
        if sb >= 0 and abs(d - d_s) < thr:
            isd = sb * n_fine + j
            if ptr[isd + 1] > ptr[isd] and _check(ptr, E, Ei, isd, s, lo, hi, False) == _COLLIDE:
                return -1.0, False
        e2 = _NONE
        it = target * n_fine + j
        if in_t and ptr[it + 1] > ptr[it]:
            e2 = _check(ptr, E, Ei, it, s, lo, hi, False)
        if e2 == _COLLIDE:
            return -1.0, False
        e = e1 if e2 < 0 or (e1 >= 0 and E[3, e1] < E[3, e2]) else e2
        if e >= 0:
            sum_f += _following_cost(E[3, e] - s, v, s0f, tau)
        x = v - _grid(vd_arr, P, s)
        sum_v += x * x
        sum_a += a * a
    jerk = (a_t - st[5]) / P[P_DT]
    d_end = end[1]
    done = abs(d_end - segs[qt, 2]) < P[P_LC_DONE]
    s, v, a = end[0], end[4], end[5]
    if not _can_stop(P, I, E, Ei, e1, s, v) or not _can_stop(P, I, E, Ei, e2, s, v):
        return -1.0, False
    qo2 = _band_at(seg_ptr, segs, lane, s)
    d_o2 = segs[qo2, 2] if qo2 >= 0 else segs[qt, 2]
    band_now = target if abs(d_end - segs[qt, 2]) < abs(d_end - d_o2) else lane
    el = _leader(ptr, E, band_now * n_fine + j, s)
    if el >= 0:
        jc = _courtesy(P, I, ptr, E, Ei, n_fine, band_now, j, s, v, E[3, el] - s, E[5, el])
    else:
        jc = _courtesy(P, I, ptr, E, Ei, n_fine, band_now, j, s, v, _INF, 0.0)
    g = _terms(P, out_terms, sum_f / n, jc, sum_v / n, sum_a / n, jerk * jerk, started, g0)
    if done:
        qd = _band_at(seg_ptr, segs, target, s)
        out_state[0], out_state[1], out_state[2] = s, segs[qd, 2], 0.0
        out_state[3], out_state[4], out_state[5] = _grid(kap_arr, P, s), v, a
    else:
        out_state[0], out_state[1], out_state[2] = s, end[1], end[2]
        out_state[3], out_state[4], out_state[5] = end[3], v, a
    return g, done


# =============================================================================================
# h_all
# =============================================================================================


@_leaf
def _h_all(P, I, ptr, E, Ei, bptr, B, n_fine, vd_arr, suf_min, suf_max, vd_mn, vd_mx,
           k, lane, lc, s_node, v, a, cap, caps_buf, pv_buf, suf_buf, jen, hull):
    """heuristics.h_all (its docstring has the bounds)."""
    T, n = I[I_NSTEPS], I[I_NSUB]
    if k >= T:
        return 0.0
    h = P[P_H]
    dt = P[P_DT]
    j_hi = P[P_HB_JHI]
    a_pl = a if a > 0.0 else 0.0
    a_cap = P[P_HB_AHI] if P[P_HB_AHI] > a_pl else a_pl
    a_fl = P[P_HB_ALO] if P[P_HB_ALO] < a else a
    rem = (T - k) * dt
    gain = P[P_SGAIN]
    s_far = s_node + gain * (v * rem + 0.5 * a_cap * rem * rem) + 1.0
    vd_s0, vd_ds = P[P_VD_S0], P[P_VD_DS]
    i0 = int((s_node - vd_s0) / vd_ds)
    i1 = int((s_far - vd_s0) / vd_ds) + 1
    nv = vd_arr.shape[0]
    i0 = 0 if i0 < 0 else (nv - 1 if i0 >= nv else i0)
    i1 = nv if i1 > nv else i1
    if suf_min[i0] == suf_max[i0]:
        vd_lo = vd_hi = suf_min[i0]
    else:
        if i1 > i0:
            vd_lo = vd_hi = vd_arr[i0]
            for q in range(i0 + 1, i1):
                x = vd_arr[q]
                if x < vd_lo:
                    vd_lo = x
                if x > vd_hi:
                    vd_hi = x
        else:
            vd_lo = vd_hi = vd_arr[i0]
    goal = P[P_GOAL]
    use_goal = goal != _INF
    follow = I[I_SINGLE] == 1 and not lc
    base = lane * n_fine
    s0f, tau_h = P[P_S0F], P[P_TAU]
    g_front = P[P_GFRONT]
    g_tv = P[P_GTV]
    leader = -1
    if follow:
        idx = base + k * n
        for q in range(ptr[idx], ptr[idx + 1]):
            if E[0, q] >= s_node:
                if Ei[0, q] == 0:
                    leader = Ei[2, q]
                break
    n_caps = 0
    two_b = 0.0
    if leader >= 0 and I[I_TERM] == 1:
        Bd = max(P[P_TERM_DECEL], -P[P_HB_ALO])
        b_l = P[P_AUNC]
        for i in range(1, T - k + 1):
            Eq = -1
            ok = True
            idx = base + (k + i) * n
            for q in range(ptr[idx], ptr[idx + 1]):
                if Ei[2, q] == leader:
                    Eq = q
                    break
                if E[0, q] >= s_node:
                    ok = False
                    break
            if Eq < 0 or not ok:
                break
            extra = 0.0
            if Ei[1, Eq] == _VEHICLE:
                if b_l <= 0.0:
                    break
                vl = E[2, Eq] if E[2, Eq] > 0.0 else 0.0
                extra = Bd * vl * vl / b_l
            tt = i * dt
            t_d = (a - a_fl) / j_hi
            if tt <= t_d:
                vl_n = v + a * tt - 0.5 * j_hi * tt * tt
            else:
                vl_n = v + a * t_d - 0.5 * j_hi * t_d * t_d + a_fl * (tt - t_d)
            caps_buf[n_caps, 0] = E[0, Eq] - g_front - (g_tv * vl_n if vl_n > 0.0 else 0.0)
            caps_buf[n_caps, 1] = extra
            n_caps += 1
        two_b = 2.0 * Bd
    hh2 = 0.5 * h * h
    aup_sum = 0.0
    t_up = (a_cap - a_pl) / j_hi
    t_dn = (a - a_fl) / j_hi
    t_zero_dn = a / j_hi if a > 0.0 else 0.0
    t_acc0 = abs(a) / j_hi
    wv, wa, wf = P[P_WV] * dt / n, P[P_WA] * dt / n, P[P_WF] * dt / n
    other = 0.0
    npv = 0
    pv_acc = 0.0
    pv_sum = 0.0
    # tracks: 0 = all bands, 1 = the node's band only (multi-lane, lane keeping)
    ntr = 1
    if I[I_SINGLE] == 0 and not lc and P[P_WLC] > 0.0:
        ntr = 2
    tU0 = s_node
    tU1 = s_node
    ton0 = True
    ton1 = True
    ti0 = i0
    ti1 = i0
    tvl0 = _INF
    tvl1 = _INF
    nj0 = 0
    nj1 = 0
    nb = I[I_NB]
    vd_var = vd_lo != vd_hi
    s_k = s_node
    s_up = s_lo = s_node
    any_on = True
    u_gain = 1.0 if follow else gain
    v_lo_prev = v
    stopped = False
    m_total = (T - k) * n
    j_base = k * n
    for m in range(1, m_total + 1):
        tau = m * h
        if use_goal and (m - 1) % n == 0 and s_up >= goal:
            break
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
        s_up += gain * h * v_up
        s_lo += 0.75 * h * (v_lo if v_lo < v_lo_prev else v_lo_prev)
        v_lo_prev = v_lo
        if any_on:
            any_on = False
            jj = j_base + m
            ds_u = u_gain * h * v_up
            for tr in range(ntr):
                if tr == 0:
                    on, U_prev = ton0, tU0
                else:
                    on, U_prev = ton1, tU1
                if not on:
                    continue
                Uc = U_prev + ds_u
                best = -_INF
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
                if best == _INF:
                    if tr == 0:
                        ton0 = False
                    else:
                        ton1 = False
                    continue
                best -= g_tv * v_lo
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
        if vd_var:
            q0 = int(((s_lo if follow else s_k) - vd_s0) / vd_ds)
            q1 = int((s_up - vd_s0) / vd_ds)
            q0 = 0 if q0 < 0 else (nv - 1 if q0 >= nv else q0)
            q1 = 0 if q1 < 0 else (nv - 1 if q1 >= nv else q1)
            cnt = q1 - q0 + 1
            lv = -1
            while cnt > 0:
                cnt >>= 1
                lv += 1
            r0 = q1 - (1 << lv) + 1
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
                return other + pv_sum
        if follow and m % n == 0:
            idx = base + k * n + m
            R = R_nom = _INF
            for q in range(ptr[idx], ptr[idx + 1]):
                if E[0, q] >= s_lo:
                    R, R_nom = E[0, q], E[3, q]
                    break
            if R != _INF and R > s_up:
                other += wf * _following_cost(R_nom - s_lo, v_lo, s0f, tau_h)
        if m % n == 0 and any_on:
            if ton0:
                jen[0, nj0, 0] = m // n
                jen[0, nj0, 1] = m
                jen[0, nj0, 2] = (tU0 - s_node + hh2 * aup_sum) / h
                jen[0, nj0, 3] = tvl0
                nj0 += 1
            if ntr == 2 and ton1:
                jen[1, nj1, 0] = m // n
                jen[1, nj1, 1] = m
                jen[1, nj1, 2] = (tU1 - s_node + hh2 * aup_sum) / h
                jen[1, nj1, 3] = tvl1
                nj1 += 1
        elif not follow and not any_on and acc_zero and tau >= t_zero_dn:
            if v_up >= vd_hi and v_lo <= vd_lo:
                break
    pv_buf[npv] = pv_acc
    npv += 1
    # suffix[i] = sum of pv[i:] (suf_buf, npv + 1 entries)
    suf_buf[npv] = 0.0
    for i in range(npv - 1, -1, -1):
        suf_buf[i] = suf_buf[i + 1] + pv_buf[i]
    suffix0 = suf_buf[0]
    vel0 = 0.0
    vel1 = 0.0
    for tr in range(ntr):
        nj = nj0 if tr == 0 else nj1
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
            c = wv * c + suf_buf[i_step]
            if c > vel:
                vel = c
        if tr == 0:
            vel0 = vel
        else:
            vel1 = vel
    if ntr == 2:
        alt = P[P_WLC] + vel0
        return other + (vel1 if vel1 < alt else alt)
    return other + vel0


@_leaf
def _lc_children(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                 fseg, fls, fend, fks, fkh, fcs, fcv, left, right, targets, da, a_sel,
                 k, lane, st, g0, tgt, started, kind, ro, end, cst, cterm, cg, cint, nc):
    """The Pure-Pursuit children towards band tgt, one per acceleration target within the 1.9
    rule of a_sel (expansion._selection_accel), appended to the child buffers from index nc;
    returns the new count."""
    for ti in range(targets.shape[0]):
        a_i = targets[ti]
        if abs(a_i - a_sel) > da:
            continue
        gc, done = _lc_child(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                             fseg, fls, fend, fks, fkh, fcs, fcv, left, right,
                             k, lane, st, g0, a_i, tgt, started, ro, end, cst[nc], cterm[nc])
        if gc >= 0.0:
            cg[nc] = gc
            if done:
                cint[nc, 0], cint[nc, 1], cint[nc, 2] = tgt, tgt, 0
            else:
                cint[nc, 0], cint[nc, 1], cint[nc, 2] = lane, tgt, 1
            cint[nc, 3] = kind * 16 + ti
            nc += 1
    return nc


@_leaf
def _q(x):
    """The integer n of a state value snapped to n * 1e-9 (`_snap`): two values snap alike iff
    their n are equal (|n| < 2**53), and integers hash several times faster than floats."""
    return np.int64(math.floor(x * 1e9 + 0.5))


@_leaf
def _key(k, lane, target, lc, s, v, a, d, theta, kappa):
    """expansion.Node.key as one tuple type: (k, lane, target and lc packed into one integer;
    s, v, a, d, theta, kappa as `_q` integers), with target -1 and d = theta = kappa = 0 in lane
    keeping (where Node.key leaves them out). Equal keys <=> equal Node.keys."""
    if lc == 1:
        head = ((k * 4096 + lane + 1) * 4096 + target + 1) * 2 + 1
        return (head, _q(s), _q(v), _q(a), _q(d), _q(theta), _q(kappa))
    head = (k * 4096 + lane + 1) * 4096 * 2
    return (head, _q(s), _q(v), _q(a), np.int64(0), np.int64(0), np.int64(0))


# =============================================================================================
# the search
# =============================================================================================


@njit(cache=True)
def _grow(ints, state, g, terms):
    n = ints.shape[0] * 2
    i2 = np.empty((n, ints.shape[1]), dtype=np.int64)
    s2 = np.empty((n, 6))
    g2 = np.empty(n)
    t2 = np.empty((n, 6))
    m = ints.shape[0]
    i2[:m] = ints
    s2[:m] = state
    g2[:m] = g
    t2[:m] = terms
    return i2, s2, g2, t2


@njit(cache=True)
def _now():
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t


@njit(cache=True)
def _search(P, I, root_state, root_ints, deadline, max_exp,
            left, right, seg_ptr, segs, ptr, E, Ei, bptr, B,
            vd_arr, kap_arr, suf_min, suf_max, vd_mn, vd_mx, targets,
            fseg, fls, fend, fks, fkh, fcs, fcv):
    T, nsub = I[I_NSTEPS], I[I_NSUB]
    n_fine = T * nsub + 1
    goal_s = P[P_GOAL]
    use_h = I[I_HALL] == 1
    cap_n = 4096
    # ints: k, lane, target, lc, parent, action
    ints = np.empty((cap_n, 6), dtype=np.int64)
    state = np.empty((cap_n, 6))
    g = np.empty(cap_n)
    terms = np.zeros((cap_n, 6))
    nn = 1
    ints[0, 0] = 0
    ints[0, 1] = root_ints[0]
    ints[0, 2] = root_ints[1]
    ints[0, 3] = root_ints[2]
    ints[0, 4] = -1
    ints[0, 5] = A_ROOT * 16
    for q in range(6):
        state[0, q] = root_state[q]
    g[0] = 0.0
    # work buffers
    ss = np.empty(nsub)
    vs = np.empty(nsub)
    as_ = np.empty(nsub)
    ph = np.empty((4, 5))
    segbuf = np.empty((4, 2))
    ro = np.empty((64, 4))
    end = np.empty(6)
    cst = np.empty((32, 6))  # child states
    cterm = np.empty((32, 6))
    cg = np.empty(32)
    cint = np.empty((32, 4), dtype=np.int64)  # lane, target, lc, action
    nb_buf = np.empty((2, 6))
    caps_buf = np.empty((T + 1, 2))
    pv_buf = np.empty(T + 4)
    suf_buf = np.empty(T + 5)
    jen = np.empty((2, T + 1, 4))
    hull = np.empty((T + 2, 2))
    st = np.empty(6)
    ntg = I[I_NTARGETS]
    da = P[P_DA] + 1e-9
    a_lo_sel = targets[0] - (P[P_DA] - 1e-6)
    a_hi_sel = targets[0] + (P[P_DA] - 1e-6)
    for ti in range(ntg):
        a_lo_sel = min(a_lo_sel, targets[ti] - (P[P_DA] - 1e-6))
        a_hi_sel = max(a_hi_sel, targets[ti] + (P[P_DA] - 1e-6))

    best = Dict.empty(key_type=_KEY_T, value_type=types.float64)
    best[_key(0, root_ints[0], root_ints[1], root_ints[2], root_state[0], root_state[4], root_state[5],
              root_state[1], root_state[2], root_state[3])] = 0.0
    if use_h:
        h0 = _h_all(P, I, ptr, E, Ei, bptr, B, n_fine, vd_arr, suf_min, suf_max, vd_mn, vd_mx,
                    0, root_ints[0], root_ints[2] == 1, root_state[0], root_state[4], root_state[5],
                    _INF, caps_buf, pv_buf, suf_buf, jen, hull)
    else:
        h0 = 0.0
    heap = [(h0, 0.0, 0, 0)]
    counter = 0
    expanded = 0
    generated = 0
    inc = _INF
    while len(heap) > 0:
        item = heapq.heappop(heap)
        gq = item[1]
        ni = item[3]
        kq = ints[ni, 0]
        lcq = ints[ni, 3]
        key = _key(kq, ints[ni, 1], ints[ni, 2], lcq, state[ni, 0], state[ni, 4], state[ni, 5],
                   state[ni, 1], state[ni, 2], state[ni, 3])
        if gq > best.get(key, _INF):
            continue
        if kq >= T or state[ni, 0] >= goal_s:
            return S_FOUND, ni, expanded, generated, nn, ints, state, g, terms
        if (expanded & 15) == 0 and deadline < 1e299 and _now() > deadline:
            return S_DEADLINE, -1, expanded, generated, nn, ints, state, g, terms
        if max_exp > 0 and expanded >= max_exp:
            return S_BUDGET, -1, expanded, generated, nn, ints, state, g, terms
        expanded += 1
        # ---- expand (expansion.expand) ----
        nc = 0
        lane = ints[ni, 1]
        for q in range(6):
            st[q] = state[ni, q]
        a_k = st[5]
        # the 1.9 rule selects from a_sel; edges start from a_k (expansion._selection_accel)
        a_sel = a_lo_sel if a_k < a_lo_sel else (a_hi_sel if a_k > a_hi_sel else a_k)
        g0 = g[ni]
        if lcq == 1:
            n_lat = 1
            lat0 = ints[ni, 2]
            lat1 = -1
            if kq == 0:
                qs = _band_at(seg_ptr, segs, lane, st[0])
                side = left[lane] if (qs >= 0 and st[1] > segs[qs, 2]) else right[lane]
                if side >= 0 and _band_at(seg_ptr, segs, side, st[0]) >= 0:
                    lat1 = side
                    n_lat = 2
            for li in range(n_lat):
                tgt = lat0 if li == 0 else lat1
                nc = _lc_children(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                                  fseg, fls, fend, fks, fkh, fcs, fcv, left, right, targets, da, a_sel,
                                  kq, lane, st, g0, tgt, False, A_LC, ro, end, cst, cterm, cg, cint, nc)
        else:
            j = kq * nsub
            vd = _grid(vd_arr, P, st[0])
            has_idm = False
            a_idm = 0.0
            idx = lane * n_fine + j
            if I[I_USE_IDM] == 1 and ptr[idx + 1] > ptr[idx]:
                e = _leader(ptr, E, idx, st[0])
                if e >= 0:
                    gap = E[3, e] - st[0]
                    if gap < max(P[P_FOLLOW_RANGE], P[P_FOLLOW_TIME] * st[4]):
                        a_idm = _idm(P, st[4], vd, gap, True, E[5, e])
                        lo = max(P[P_IDM_MIN], a_sel - P[P_DA])
                        hi = a_sel + P[P_DA]
                        a_idm = lo if a_idm < lo else (hi if a_idm > hi else a_idm)
                        has_idm = True
            for ti in range(ntg + 1):
                if ti < ntg:
                    a_i = targets[ti]
                    if abs(a_i - a_sel) > da:
                        continue
                    if I[I_IDM_EXCL] == 1 and has_idm and abs(a_i - a_idm) <= P[P_IDM_EXCL]:
                        continue
                    code = A_ACCEL * 16 + ti
                else:
                    if not has_idm:
                        continue
                    a_i = a_idm
                    code = A_IDM * 16
                jsq = _accel_samples(P, I, st[0], st[4], a_k, a_i, ss, vs, as_)
                _to_reference_s(fcs, fcv, st[0], st[1], ss, nsub)
                gc = _keep_child(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                                 kq, lane, g0, ss, vs, as_, nsub, jsq, False, cst[nc], cterm[nc])
                if gc >= 0.0:
                    cg[nc] = gc
                    cint[nc, 0], cint[nc, 1], cint[nc, 2], cint[nc, 3] = lane, lane, 0, code
                    nc += 1
            if I[I_VT] == 1:
                for r in range(2):
                    v_t = vd if r == 0 else 0.0
                    jm = _profile_samples(P, I, st[0], st[4], a_k, v_t, ss, vs, as_, ph, segbuf)
                    if jm < 0.0:
                        continue
                    _to_reference_s(fcs, fcv, st[0], st[1], ss, nsub)
                    gc = _keep_child(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                                     kq, lane, g0, ss, vs, as_, nsub, jm, False, cst[nc], cterm[nc])
                    if gc >= 0.0:
                        cg[nc] = gc
                        cint[nc, 0], cint[nc, 1], cint[nc, 2] = lane, lane, 0
                        cint[nc, 3] = (A_VD if r == 0 else A_V0) * 16
                        nc += 1
            if I[I_LC] == 1 and st[4] >= P[P_LC_MIN_V]:
                for r in range(2):
                    direction = 1 if r == 0 else -1
                    tgt = left[lane] if r == 0 else right[lane]
                    if tgt < 0 or _band_at(seg_ptr, segs, tgt, st[0]) < 0:
                        continue
                    if I[I_MOBIL] == 1 and not _mobil_ok(P, I, ptr, E, Ei, n_fine, vd_arr, kq, lane,
                                                         st[0], st[4], tgt, direction, nb_buf):
                        continue
                    kind = A_LCL if r == 0 else A_LCR
                    nc = _lc_children(P, I, ptr, E, Ei, n_fine, seg_ptr, segs, vd_arr, kap_arr,
                                      fseg, fls, fend, fks, fkh, fcs, fcv, left, right, targets, da, a_sel,
                                      kq, lane, st, g0, tgt, True, kind, ro, end, cst, cterm, cg, cint, nc)
        # ---- children into the open list (search.astar) ----
        if kq == 0 and P[P_WCONS] > 0.0:  # the root's children: costs.consistency_cost
            for c in range(nc):
                x = _snap(cst[c, 5]) - P[P_APREV]  # the snapped state, as expansion.Node
                x = P[P_WCONS] * (x * x)
                cg[c] += x
                cterm[c, 4] += x
        for c in range(nc):
            generated += 1
            gc = cg[c]
            if gc >= inc:
                continue
            lcc = cint[c, 2]
            s_c = _snap(cst[c, 0])
            d_c = _snap(cst[c, 1])
            th_c = _snap(cst[c, 2])
            ka_c = _snap(cst[c, 3])
            v_c = _snap(cst[c, 4])
            a_c = _snap(cst[c, 5])
            key = _key(kq + 1, cint[c, 0], cint[c, 1], lcc, s_c, v_c, a_c, d_c, th_c, ka_c)
            if gc >= best.get(key, _INF):
                continue
            best[key] = gc
            if use_h:
                hc = _h_all(P, I, ptr, E, Ei, bptr, B, n_fine, vd_arr, suf_min, suf_max, vd_mn, vd_mx,
                            kq + 1, cint[c, 0], lcc == 1, s_c, v_c, a_c, inc - gc, caps_buf, pv_buf, suf_buf, jen, hull)
            else:
                hc = 0.0
            fc = gc + hc
            if fc >= inc:
                continue
            if nn >= ints.shape[0]:
                ints, state, g, terms = _grow(ints, state, g, terms)
            ints[nn, 0] = kq + 1
            ints[nn, 1] = cint[c, 0]
            ints[nn, 2] = cint[c, 1]
            ints[nn, 3] = lcc
            ints[nn, 4] = ni
            ints[nn, 5] = cint[c, 3]
            state[nn, 0], state[nn, 1], state[nn, 2] = s_c, d_c, th_c
            state[nn, 3], state[nn, 4], state[nn, 5] = ka_c, v_c, a_c
            g[nn] = gc
            for q in range(6):
                terms[nn, q] = cterm[c, q]
            if kq + 1 >= T or s_c >= goal_s:
                inc = gc
            counter += 1
            heapq.heappush(heap, (fc, gc, counter, nn))
            nn += 1
    return S_EXHAUSTED, -1, expanded, generated, nn, ints, state, g, terms
