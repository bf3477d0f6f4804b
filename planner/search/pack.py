"""A Scene as the arrays the compiled search reads (`pack`), and the search's work buffers.

Records (what compiled functions take):
- `SceneArrays` = (cfg: the scalars, a `CFG` structured scalar; bands: `Bands`, occ: `Occ`,
  grid: `Grid`, vdt: `VdTables`, frame: frenet.FrameArrays), namedtuples of arrays;
- the parameters: PlannerParams as a structured scalar (planner.jit.to_record;
  `prm.idm.a_max_mps2`);
- the variant's action selection: `Sel`;
- `Work`: the buffers one expansion and one h_all evaluation (`HBuf`) write (`make_work`).

Scalars travel by reference (structured scalars) and the hot functions take only the arrays
they read: numba passes a namedtuple by value, every array as 7-9 words, so a function given
the whole scene and work records copied ~400 words per call (the search ran 1.5x slower).

Layout: bands are numbered bi = 0..nb-1 in the order of Scene.bands (`Packed.offsets`,
`Packed.band_index`); entries of band bi at fine index j are the occupancy columns
ptr[bi * n_fine + j] : ptr[bi * n_fine + j + 1] in rear order (Scene.occupancy); blockers (the
non-rear entries: front + L + gap_rear, rear - gap_front) likewise with bptr; agents and static
obstacles have integer ids in order of first appearance.

`pack(scene)` is cached per scene (a weak-key map owned by this module; the scene itself is
not touched).
"""

from __future__ import annotations

import math
import weakref
from typing import NamedTuple

import numpy as np

from planner.frenet import MIN_STRETCH, FrameArrays, _bisect_right, lerp
from planner.jit import njit, to_record
from planner.prediction import Scene, band_arrays, lane_end_s
from planner.search.checks import can_stop_behind, leader
from planner.search.heuristics import envelope

__all__ = [
    "CFG",
    "Bands",
    "Grid",
    "HBuf",
    "Occ",
    "Packed",
    "SceneArrays",
    "Sel",
    "VdTables",
    "Work",
    "make_work",
    "pack",
    "terminal_check",
]


# The scene's scalars, as a numpy structured scalar (compiled code reads it by reference).
CFG = np.dtype(
    [
        ("n_steps", np.int64),
        ("n_sub", np.int64),
        ("n_sub0", np.int64),  # the root's edges (Scene.root_sub; checks.step_samples)
        ("n_fine", np.int64),
        ("n_bands", np.int64),
        ("lane0", np.int64),  # band index of the ego's band
        ("single_lane", np.int64),  # one band, the reference lane itself (Scene.single_lane)
        ("terminal_check", np.int64),  # nodes must be able to stop behind their leader (`terminal_check`)
        ("fine_dt", np.float64),  # [s]
        ("ego_length", np.float64),  # [m]
        ("ego_width", np.float64),  # [m]
        ("v_lat_min", np.float64),  # below this speed v^2 |kappa| <= lat_accel_max everywhere [m/s]
        ("vd_const", np.float64),  # the desired speed where it is the same everywhere on the grid
        ("has_vd_const", np.int64),
        ("mobil_ahead", np.int64),  # PlannerParams.mobil_anticipation_s in fine steps
        ("w_consistency", np.float64),  # 0: off, or no previous plan
        ("a_previous", np.float64),  # the previous plan's acceleration at t = dt [m/s^2]
        ("s_root", np.float64),  # the root's s [m]: an ego at rest there may stay (edges._at_rest)
        ("rest_overlap", np.int64),  # PlannerParams.at_rest_overlap_only
        ("goal_s", np.float64),  # inf: none
        ("s_gain", np.float64),  # bound of ds / (distance driven) on any path (heuristics: G1)
        ("d_abs_max", np.float64),  # Pure Pursuit's bound of |d| [m] (inf: no corridor)
        ("cos_heading", np.float64),  # cos of the bound of |theta_rel| on any path (0: none below pi / 2)
        ("a_sel_lo", np.float64),  # the 1.9 rule selects from a clamped to [a_sel_lo, a_sel_hi] (edges)
        ("a_sel_hi", np.float64),
        ("a_hi", np.float64),  # the action set's envelope (heuristics.envelope)
        ("a_lo", np.float64),
        ("j_hi", np.float64),
    ]
)


class Bands(NamedTuple):
    """left[bi] / right[bi]: index of the band to the left / right (-1: none); the segments of
    band bi are segs[seg_ptr[bi] : seg_ptr[bi + 1]] = (s_start, s_end, d_center); dmax[bi] the
    largest |d_center| of its segments; leave[q]: where segment q must be left (its end, where
    it ends in a lane end: prediction's lane_end obstacle; inf otherwise); nlc: the path's s
    intervals (start, end) where no lane change may start (Observation.no_lane_change)."""

    left: np.ndarray
    right: np.ndarray
    seg_ptr: np.ndarray
    segs: np.ndarray
    dmax: np.ndarray
    leave: np.ndarray
    nlc: np.ndarray


class Occ(NamedTuple):
    """E[:, r] = (rear, front, v_lo, rear_nom, front_nom, v_nom), Ei[:, r] = (rear-traffic flag,
    kind, agent id) of row r; ptr: rows per (band, fine index); B, bptr: the blockers."""

    ptr: np.ndarray
    E: np.ndarray
    Ei: np.ndarray
    bptr: np.ndarray
    B: np.ndarray


class Grid(NamedTuple):
    """The desired-speed grid: vd[i] at s = s0 + i ds, kap (curvature) on the same grid."""

    s0: float
    ds: float
    vd: np.ndarray
    kap: np.ndarray


class VdTables(NamedTuple):
    """Range tables on the grid (h_all): suf_min / suf_max the min / max of vd from i to the
    end, mn / mx the sparse min / max tables of vd (row q: over vd[i : i + 2^q]), km the sparse
    max table of the largest |metric curvature| in each grid cell [s0 + i ds, s0 + (i + 1) ds]."""

    suf_min: np.ndarray
    suf_max: np.ndarray
    mn: np.ndarray
    mx: np.ndarray
    km: np.ndarray


class SceneArrays(NamedTuple):
    """cfg: the scalars (CFG); the bands, the occupancy, the grid and its tables, the frame."""

    cfg: np.void
    bands: Bands
    occ: Occ
    grid: Grid
    vdt: VdTables
    frame: FrameArrays


class Sel(NamedTuple):
    """An ActionSelection as compiled code reads it (1 / 0)."""

    use_idm: int
    idm_exclusion: int
    velocity_targets: int
    mobil_gating: int
    lane_changes: int


class HBuf(NamedTuple):
    """Buffers of one h_all evaluation: the stopping caps, the pointwise velocity bounds and
    their suffix sums, the Jensen candidates per track and the convex hull."""

    caps: np.ndarray
    pv: np.ndarray
    suf: np.ndarray
    jen: np.ndarray
    hull: np.ndarray


class Work(NamedTuple):
    """Buffers of one expansion (ss, vs, as_: fine samples; ph, segbuf: a velocity profile; ro,
    end: a Pure Pursuit rollout; cst, cterm, cg, cint: the children; nb_now, nb_tgt: MOBIL's
    neighbours; st: a node's state) and of h_all (hb)."""

    ss: np.ndarray
    vs: np.ndarray
    as_: np.ndarray
    ph: np.ndarray
    segbuf: np.ndarray
    ro: np.ndarray
    end: np.ndarray
    cst: np.ndarray
    cterm: np.ndarray
    cg: np.ndarray
    cint: np.ndarray
    nb_now: np.ndarray
    nb_tgt: np.ndarray
    st: np.ndarray
    hb: HBuf


@njit(cache=True)
def make_work(n_steps, n_sub, n_children, n_rollout):
    """Work buffers for n_steps graph steps of n_sub fine samples, up to n_children children per
    node and n_rollout Pure Pursuit steps per edge."""
    T = n_steps
    return Work(
        np.empty(n_sub),
        np.empty(n_sub),
        np.empty(n_sub),
        np.empty((4, 5)),
        np.empty((3, 2)),
        np.empty((n_rollout, 7)),
        np.empty(6),
        np.empty((n_children, 6)),
        np.empty((n_children, 6)),
        np.empty(n_children),
        np.empty((n_children, 4), dtype=np.int64),
        np.empty(6),
        np.empty(6),
        np.empty(6),
        HBuf(
            np.empty((T + 1, 2)),
            np.empty(T + 4),
            np.empty(T + 5),
            np.empty((2, T + 1, 4)),
            np.empty((T + 2, 2)),
        ),
    )


class Packed:
    """The packed scene: `arrays` (SceneArrays) for compiled code, the parameters' record, the
    band offsets in band-index order and their index."""

    __slots__ = ("arrays", "params", "offsets", "band_index")

    def __init__(self, arrays: SceneArrays, params, offsets: list[int], band_index: dict[int, int]) -> None:
        self.arrays = arrays
        self.params = params
        self.offsets = offsets
        self.band_index = band_index

    def work(self) -> Work:
        """Fresh work buffers for this scene (`make_work`)."""
        cfg = self.arrays.cfg
        p = self.params
        n_children = 3 * len(p["accel_targets_mps2"]) + 3  # targets, IDM, v_d, v_0, both lane changes
        n_sub = max(int(cfg["n_sub"]), int(cfg["n_sub0"]))  # the root's edges may be longer
        dt = n_sub * float(cfg["fine_dt"])
        n_rollout = max(1, int(math.ceil(dt / p["pure_pursuit"]["step_s"] - 1e-9)))
        return make_work(int(cfg["n_steps"]), n_sub, n_children, n_rollout)


_PACKED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def pack(sc: Scene) -> Packed:
    """The packed form of a scene (module docstring), built once per scene."""
    hit = _PACKED.get(sc)
    if hit is None:
        hit = _PACKED[sc] = _pack(sc)
    return hit


def terminal_check(sc: Scene) -> bool:
    """Whether the nodes of this scene's graph must be able to stop behind their leader: an ego
    that already cannot stop behind its leader at planning time (a cut-in, a late light) could
    only be given the emergency fallback; instead the check is off for this cycle and the
    collision checks against the predictions over the horizon remain (h_all follows it)."""
    return bool(pack(sc).arrays.cfg["terminal_check"])


def _pack(sc: Scene) -> Packed:
    p = sc.params
    offs = list(sc.bands)
    band_index = {o: i for i, o in enumerate(offs)}
    f64 = np.float64
    seg_ptr, segs = band_arrays(sc.bands)
    dmax = np.array([max(abs(seg[2]) for seg in sc.bands[o]) for o in offs], dtype=f64)
    bands = Bands(
        np.array([band_index.get(o + 1, -1) for o in offs], dtype=np.int64),
        np.array([band_index.get(o - 1, -1) for o in offs], dtype=np.int64),
        seg_ptr,
        segs,
        dmax,
        np.array([lane_end_s(sc, o, q) for o in offs for q in range(len(sc.bands[o]))], dtype=f64),
        np.array(sc.no_lane_change, dtype=f64).reshape(-1, 2),
    )
    vd = np.ascontiguousarray(sc.vd_grid, dtype=f64)
    o = sc.occupancy
    E, Ei, bptr, B = _pack_columns(
        o.vals,
        o.rear,
        o.kind,
        o.name,
        len(o.names),
        o.cell,
        len(o.ptr) - 1,
        sc.ego_length_m + p.gap_rear_m,
        p.gap_front_m,
    )
    occ = Occ(o.ptr, E, Ei, bptr, B)
    vd_mn, vd_mx = _sparse_tables(vd)
    grid = Grid(float(sc.vd_s0), float(sc.vd_ds), vd, np.ascontiguousarray(sc.kappa_grid, dtype=f64))
    fa = sc.frame.arrays
    km_cells = _metric_cells(fa.ms, fa.mv, float(sc.vd_s0), float(sc.vd_ds), len(vd))
    vdt = VdTables(
        np.ascontiguousarray(sc.vd_suffix_min, dtype=f64),
        np.ascontiguousarray(sc.vd_suffix_max, dtype=f64),
        vd_mn,
        vd_mx,
        _sparse_tables(km_cells)[1],
    )
    # the lateral bounds of any path (heuristics: G1, G2): Pure Pursuit keeps |d| within the
    # bands and the root's offset plus the corridor, and |theta_rel| within heading_max or the
    # root's heading
    corr = p.lane_change_corridor_m
    d_abs_max = max(float(np.max(dmax)), abs(float(sc.d0_m))) + corr + 1e-9
    th_lim = max(p.lateral.heading_max_rad, abs(float(sc.theta0_rad))) + 1e-9
    cos_heading = math.cos(th_lim) if th_lim < 0.5 * math.pi - 1e-6 else 0.0
    kd = float(np.max(km_cells)) * d_abs_max if float(np.max(km_cells)) > 0.0 else 0.0
    s_gain = 1.0 / max(MIN_STRETCH, 1.0 - kd)
    prm = to_record(p)
    a_hi, a_lo, j_hi = envelope(p)
    da = p.max_accel_change_mps2 - 1e-6
    lane0 = band_index[sc.lane0]
    n_fine = sc.occupancy.n_fine
    has_prev = sc.a_previous_mps2 is not None
    # the root's terminal check (`terminal_check`): its leader now, at the scene's own s0, v0
    e0 = leader(occ, lane0 * n_fine, float(sc.s0_m))
    term = e0 < 0 or can_stop_behind(prm, occ, e0, float(sc.s0_m), float(sc.v0_mps))
    cfg = np.zeros(1, dtype=CFG).view(np.recarray)[0]  # np.record: fields as attributes
    values = dict(
        n_steps=int(sc.n_steps),
        n_sub=int(sc.n_sub),
        n_sub0=int(sc.root_sub),
        n_fine=int(n_fine),
        n_bands=len(offs),
        lane0=int(lane0),
        single_lane=int(bool(sc.single_lane)),
        terminal_check=int(bool(term)),
        fine_dt=float(sc.fine_dt_s),
        ego_length=float(sc.ego_length_m),
        ego_width=float(sc.ego_width_m),
        v_lat_min=float(sc.v_lat_min_mps),
        vd_const=float(sc.vd_const) if sc.vd_const is not None else 0.0,
        has_vd_const=int(sc.vd_const is not None),
        mobil_ahead=int(round(p.mobil_anticipation_s / sc.fine_dt_s)),
        w_consistency=float(p.weights.w_consistency) if has_prev else 0.0,
        a_previous=float(sc.a_previous_mps2) if has_prev else 0.0,
        s_root=float(sc.s0_m),
        rest_overlap=int(bool(p.at_rest_overlap_only)),
        goal_s=float(sc.goal_s_m),
        s_gain=s_gain,
        d_abs_max=d_abs_max,
        cos_heading=cos_heading,
        a_sel_lo=min(t - da for t in p.accel_targets_mps2),
        a_sel_hi=max(t + da for t in p.accel_targets_mps2),
        a_hi=float(a_hi),
        a_lo=float(a_lo),
        j_hi=float(j_hi),
    )
    for k, v in values.items():
        cfg[k] = v
    return Packed(SceneArrays(cfg, bands, occ, grid, vdt, sc.frame.arrays), prm, offs, band_index)


@njit(cache=True)
def _pack_columns(vals, rear, kind, name, n_names, cell, n_cells, lr, gf):
    """The entry columns of an Occupancy: E (rear, front, v_lo, rear_nom, front_nom, v_nom), Ei
    (rear flag, kind, agent id numbered in order of first appearance), the blockers' pointers
    bptr and values B (front + L + gap_rear, rear - gap_front) of the non-rear rows."""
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
        Ei[0, r] = rear[r]
        Ei[1, r] = kind[r]
        Ei[2, r] = lut[nm]
        if rear[r] == 0:
            n_blk += 1
            bptr[cell[r] + 1] += 1
    for c in range(n_cells):
        bptr[c + 1] += bptr[c]
    B = np.empty((2, n_blk))
    q = 0
    for r in range(n):  # rows are sorted by cell: the blockers of a cell stay contiguous
        if rear[r] == 0:
            B[0, q] = vals[1, r] + lr
            B[1, q] = vals[0, r] - gf
            q += 1
    return E, Ei, bptr, B


@njit(cache=True)
def _sparse_tables(vd):
    """The sparse min / max tables of an array: row q holds the min / max of vd[i : i + 2^q]
    (inf / -inf where the window passes the end) while 2^q <= len(vd)."""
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
    return mn, mx


@njit(cache=True)
def _metric_cells(ms, mv, s0, ds, n):
    """The largest |metric curvature| (the piecewise-linear table ms, mv; its end values beyond
    the ends) in each cell [s0 + i ds, s0 + (i + 1) ds] of a grid of n cells: at the cell's ends
    and at the table's breakpoints inside it."""
    out = np.empty(n)
    m = ms.shape[0]
    for i in range(n):
        a = s0 + i * ds
        b = a + ds
        x = max(abs(lerp(ms, mv, a)), abs(lerp(ms, mv, b)))
        j = _bisect_right(ms, a)
        while j < m and ms[j] < b:
            v = abs(mv[j])
            if v > x:
                x = v
            j += 1
        out[i] = x
    return out
