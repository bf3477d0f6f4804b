"""Predictions of the other vehicles, mapped into the ego's path coordinates once per cycle.

Every agent drives along its own path (`Agent.path`) with one of a set of accelerations:
a = 0 (constant velocity) and a = +-accel_uncertainty (the bounds of the simulation's uniform
random acceleration), held for accel_uncertainty_duration_s and then constant speed, clamped
at v >= 0:

    u_p(t) = u_0 + v t + a_p t^2 / 2   (t <= t_a = min(duration, stop time); later constant speed)

Why a duration: a leader braking at -1 m/s^2 for the whole 10 s horizon (about 17 standard
deviations of the simulation's i.i.d. random acceleration) forces the ego down to a crawl
behind every car. Safety beyond that time comes from the terminal check of every node
(expansion._can_stop: the ego can still stop if the leader keeps braking at accel_uncertainty).

Each predicted box (length, width, heading) is mapped to the ego's Frenet frame: centre (s, d),
relative heading phi, projected half extents

    sh = L/2 |cos phi| + W/2 |sin phi|,   dh = L/2 |sin phi| + W/2 |cos phi|.

The agent occupies lane band b at fine time index j when |d - d_b| < dh + W_ego/2 + lat_margin.
One `Entry` per (band, j, agent) holds the union over its predictions: the smallest rear
(worst case for the ego behind it: rear_m, v_lo_mps) and the largest front (worst case for the
ego ahead of it: front_m, v_hi_mps).

Right of way (`Agent.ego_must_yield`):
- agent yields (False): samples that cross the ego's lanes non-aligned, and that the agent was
  not already in at t = 0, are dropped (the agent waits before the conflict); aligned samples
  (it drives in one of the ego's lanes) are kept as obstacles, except for an agent that waits
  (v < waiting_speed_mps, not in the ego's lanes at t = 0): its a = +accel_uncertainty
  prediction merging into the lane ahead of the ego made the ego wait "a few seconds" in every
  cycle for a car that itself waited for the ego (stalls inside junctions).
- ego yields (True): in addition to the physical boxes the conflict zone [s_in, s_out] (the
  part of the ego path its boxes cover where it enters the ego's lanes) is blocked in every
  band it enters, from yield_buffer_s before its earliest predicted entry until yield_buffer_s after its
  latest predicted exit (or the horizon). Not applied if the ego's front is already past s_in.
- agent yields (False) and merges into the ego's band (lane0; it overlaps it later, not at t = 0,
  and is not rear traffic): it changes lanes only into a gap MOBIL calls safe for its new
  follower, the ego (the IDM deceleration of the ego behind it at t = 0, from the agent's rear,
  within mobil.b_safe; `_merge_unsafe`); otherwise its samples in that band are dropped (it waits
  for the ego to pass). The ego's own lane changes pass the same test. Without it a car at the
  end of an on-ramp's acceleration lane, braking to wait there, was predicted (at +1 m/s^2) to
  cut in 7 m ahead of the ego at 27 m/s: no plan, emergency braking on the main road
  (a10kw_onramp_3/4); one beside the ego, standing, blocked it for good.
Rear traffic: an agent in a band behind the ego at t = 0 (aligned, front behind the ego's rear,
not one the ego must yield to) is flagged `rear` in that band: it is that vehicle's duty to keep
its distance, so it only counts as an obstacle once it is ahead of the ego (see expansion),
except in the target band of a lane change (the ego must not cut in).

Virtual static obstacles (kind STATIC, in their band for all j): must-stop lines (all bands,
rear at s_stop - stop_line_margin + gap_front so the ego's front stays stop_line_margin before
the line; a stop sign only until the ego has come within stop_sign_release_m of its stop
point at < 2 m/s: the planner has no memory, and a permanent obstacle kept it there forever), and the end of every band that ends before the path does. The route goal is not an
obstacle: bands reaching the path end continue beyond it (`_open_path_end`).

Layout: all Entries are rows of one columnar table (`Occupancy`), which the search packs
without a Python loop (planner.search.pack); Scene.occ lists them as plain Python lists of Entry
per band and fine time (built on first access). The per-agent geometry is compiled
(planner/scene_kernel.py: agent_bands).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from planner import scene_kernel as _sk
from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.models.idm import idm_acceleration
from planner.params import PlannerParams
from planner.types import LaneBand, Observation, Trajectory

__all__ = [
    "VEHICLE", "STATIC", "CONFLICT", "Entry", "Occupancy", "Scene", "band_arrays", "build_scene",
    "lane_end_s", "predict_along_path",
]

VEHICLE, STATIC, CONFLICT = 0, 1, 2
_INF = math.inf


class Entry:
    """Occupied s-interval of one obstacle in one band at one fine time (see module docstring).

    rear_m / v_lo_mps: the worst case for a vehicle behind it (smallest rear over the predictions
    in the band, its speed along the ego path); front_m / v_hi_mps: the worst case for one ahead
    of it; *_nom: the nominal (constant-velocity) prediction, or the worst case where the nominal
    one is not in this band. Collision checks use the worst cases, the following cost, IDM and
    MOBIL the nominal values.
    """

    __slots__ = (
        "rear_m",
        "front_m",
        "v_lo_mps",
        "v_hi_mps",
        "rear_nom_m",
        "front_nom_m",
        "v_nom_mps",
        "rear",
        "kind",
        "agent",
    )

    def __init__(
        self,
        rear_m,
        front_m,
        v_lo_mps,
        v_hi_mps,
        rear,
        kind,
        agent,
        rear_nom_m=None,
        front_nom_m=None,
        v_nom_mps=None,
    ):
        self.rear_m = rear_m
        self.front_m = front_m
        self.v_lo_mps = v_lo_mps
        self.v_hi_mps = v_hi_mps
        self.rear_nom_m = rear_m if rear_nom_m is None else rear_nom_m
        self.front_nom_m = front_m if front_nom_m is None else front_nom_m
        self.v_nom_mps = v_lo_mps if v_nom_mps is None else v_nom_mps
        self.rear = rear
        self.kind = kind
        self.agent = agent

    def __repr__(self) -> str:
        return (
            f"Entry({self.agent} kind={self.kind} [{self.rear_m:.2f}, {self.front_m:.2f}] "
            f"nom [{self.rear_nom_m:.2f}, {self.front_nom_m:.2f}] v={self.v_lo_mps:.2f}..{self.v_hi_mps:.2f})"
        )


class Occupancy:
    """All Entries of a scene as columns, one row per (band, fine time, entry), rows sorted by
    (band index, j, rear_m, insertion order): the order of Scene.occ (a stable sort by rear_m of
    each list in insertion order). Band index bi = position of the band in Scene.bands; the rows
    of (bi, j) are ptr[bi * n_fine + j] : ptr[bi * n_fine + j + 1].

    vals[0..6]: rear_m, front_m, v_lo_mps, v_hi_mps, rear_nom_m, front_nom_m, v_nom_mps;
    rear (bool), kind, name (index into names, the Entry.agent strings, deduplicated);
    uid: the Entry a row belongs to (a static obstacle or conflict zone is one Entry in many
    lists; uids increase in insertion order, which is the tie-break of equal rear_m).
    """

    __slots__ = ("n_bands", "n_fine", "ptr", "cell", "vals", "rear", "kind", "name", "names", "uid")

    def __init__(self, n_bands, n_fine, ptr, cell, vals, rear, kind, name, names, uid):
        self.n_bands, self.n_fine = n_bands, n_fine
        self.ptr, self.cell, self.vals = ptr, cell, vals
        self.rear, self.kind, self.name, self.names, self.uid = rear, kind, name, names, uid

    def band_lists(self, bi: int, entry_of) -> list[list[Entry]]:
        """The n_fine Entry lists of band index bi; entry_of(row) gives the (shared) Entry."""
        return [self.cell_list(bi, j, entry_of) for j in range(self.n_fine)]

    def cell_list(self, bi: int, j: int, entry_of) -> list[Entry]:
        """The Entry list of band index bi at fine index j."""
        base = bi * self.n_fine + j
        return [entry_of(r) for r in range(self.ptr[base], self.ptr[base + 1])]


class _OccBuilder:
    """Collects the rows of an Occupancy in insertion order (build_scene)."""

    def __init__(self, n_bands: int, n_fine: int) -> None:
        self.n_bands, self.n_fine = n_bands, n_fine
        self.chunks: list[tuple] = []  # (bi, j, vals (7, k), rear, kind, name, uid) arrays
        self.names: dict[str, int] = {}
        self.n_uid = 0

    def add_shared(self, bis, js, vals, rear: bool, kind: int, name: str) -> None:
        """Rows at band indices bis x fine indices js (every combination), all one Entry (one
        uid) with the 7 numbers vals (static obstacles, conflict zones)."""
        bis = np.asarray(bis, dtype=np.int64)
        js = np.asarray(js, dtype=np.int64)
        nj = len(js)
        if len(bis) == 0 or nj == 0:
            return
        k = len(bis) * nj
        bb = np.repeat(bis, nj)
        jj = np.empty((len(bis), nj), dtype=np.int64)  # np.tile(js, len(bis)), without its overhead
        jj[:] = js
        jj = jj.reshape(k)
        uid = np.empty(k, dtype=np.int64)
        uid.fill(self.n_uid)
        self.n_uid += 1
        v = np.empty((7, k))
        v[:] = np.asarray(vals, dtype=np.float64)[:, None]
        nm = self.names.setdefault(name, len(self.names))
        self.chunks.append((bb, jj, v, rear, kind, nm, uid))

    def add_rows(self, bb, jj, vals, rear: bool, kind: int, name: str) -> None:
        """One Entry (uid) per row: band index bb[i], fine index jj[i], the values vals[:, i]
        (int64 arrays and a (7, len(bb)) array; an agent's boxes)."""
        k = len(bb)
        if k == 0:
            return
        uid = self.n_uid + np.arange(k, dtype=np.int64)
        self.n_uid += k
        nm = self.names.setdefault(name, len(self.names))
        self.chunks.append((bb, jj, vals, rear, kind, nm, uid))

    def finish(self) -> Occupancy:
        nb, n = self.n_bands, self.n_fine
        if self.chunks:
            bb = np.concatenate([c[0] for c in self.chunks])
            jj = np.concatenate([c[1] for c in self.chunks])
            vals = np.concatenate([c[2] for c in self.chunks], axis=1)
            uid = np.concatenate([c[6] for c in self.chunks])
            lens = [len(c[0]) for c in self.chunks]
            rear = np.repeat(np.array([c[3] for c in self.chunks], dtype=bool), lens)
            kind = np.repeat(np.array([c[4] for c in self.chunks], dtype=np.int64), lens)
            name = np.repeat(np.array([c[5] for c in self.chunks], dtype=np.int64), lens)
        else:
            bb = jj = uid = kind = name = np.zeros(0, dtype=np.int64)
            vals = np.zeros((7, 0))
            rear = np.zeros(0, dtype=bool)
        cell = bb * n + jj
        order, ptr = occupancy_order(cell, vals[0], uid, nb * n)
        cell = cell[order]
        return Occupancy(
            nb, n, ptr, cell, np.ascontiguousarray(vals[:, order]), rear[order], kind[order],
            name[order], list(self.names), uid[order],
        )


def occupancy_order(cell, rear_m, uid, n_cells: int) -> tuple[np.ndarray, np.ndarray]:
    """The rows' order np.lexsort((uid, rear_m, cell)) and the pointers ptr of the sorted cells
    (Occupancy; scene_kernel.occupancy_order)."""
    return _sk.occupancy_order(cell, np.ascontiguousarray(rear_m, dtype=np.float64), uid, n_cells)


class _OccView(Mapping):
    """Scene.occ: {offset: [Entry list per fine index]} built per band on first access; rows of
    one uid share one Entry object (as the lists of the reference code did)."""

    def __init__(self, occ: Occupancy, bands) -> None:
        self._o = occ
        self._index = {o: i for i, o in enumerate(bands)}
        self._lists: dict[int, list[list[Entry]]] = {}
        self._entries: dict[int, Entry] = {}
        self._vals = None

    def _entry(self, r: int) -> Entry:
        o = self._o
        u = int(o.uid[r])
        e = self._entries.get(u)
        if e is None:
            if self._vals is None:  # one row (now(): the few entries at t = 0)
                rr, ff, vlo, vhi, rn, fn, vn = o.vals[:, r].tolist()
                rear, kind, name = bool(o.rear[r]), int(o.kind[r]), int(o.name[r])
            else:
                v, rears, kinds, names = self._vals
                rr, ff, vlo, vhi, rn, fn, vn = v[r]
                rear, kind, name = rears[r], kinds[r], names[r]
            e = Entry(rr, ff, vlo, vhi, rear, kind, o.names[name], rn, fn, vn)
            self._entries[u] = e
        return e

    def __getitem__(self, offset: int) -> list[list[Entry]]:
        lists = self._lists.get(offset)
        if lists is None:
            if self._vals is None:  # whole bands (tests, inspection): convert all rows at once
                o = self._o
                self._vals = o.vals.T.tolist(), o.rear.tolist(), o.kind.tolist(), o.name.tolist()
            lists = self._lists[offset] = self._o.band_lists(self._index[offset], self._entry)
        return lists

    def now(self, offset: int) -> list[Entry]:
        """self[offset][0] without building the band's other lists (make_root, the fallback:
        all the compiled search's callers read)."""
        lists = self._lists.get(offset)
        if lists is not None:
            return lists[0]
        return self._o.cell_list(self._index[offset], 0, self._entry)

    def __iter__(self):
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)


@dataclass(eq=False)
class Scene:
    """Everything the search needs for one plan() call, precomputed.

    occ[offset][j]: Entries in band `offset` at fine time j * fine_dt_s, sorted by rear_m
    (materialised from `occupancy` on first access; the compiled search reads `occupancy`).
    bands[offset]: (s_start, s_end, d_center, width) segments of that band.
    vd_grid[i]: desired speed at s = vd_s0 + i * vd_ds (min of desired, speed limit and the
    curvature limit sqrt(lat_accel_comfort / |kappa|)); kappa_grid on the same grid;
    vd_suffix_max / vd_suffix_min: max / min of vd_grid from index i to the end (arrays).
    """

    frame: FrenetFrame
    params: PlannerParams
    s0_m: float
    d0_m: float
    theta0_rad: float  # ego heading relative to the path at s0
    kappa0_1pm: float
    v0_mps: float
    a0_mps2: float
    lane0: int
    ego_length_m: float
    ego_width_m: float
    n_steps: int
    n_sub: int
    fine_dt_s: float
    bands: dict[int, list[tuple[float, float, float, float]]]
    occupancy: Occupancy  # all Entries as columns (read by the kernel); `occ` lists them
    vd_s0: float
    vd_ds: float
    vd_grid: np.ndarray
    kappa_grid: np.ndarray
    vd_suffix_max: np.ndarray
    vd_suffix_min: np.ndarray
    goal_s_m: float
    single_lane: bool
    desired_speed_mps: float
    speed_limit_mps: float
    agent_ids: list[str]
    v_lat_min_mps: float = 0.0  # below this speed v^2 |kappa| <= lat_accel_max everywhere on the grid
    vd_const: float | None = None  # the desired speed where it is the same everywhere on the grid
    # the previous cycle's planned acceleration at t = dt (costs.consistency_cost); None: none
    a_previous_mps2: float | None = None
    no_lane_change: tuple[tuple[float, float], ...] = ()  # Observation.no_lane_change

    @property
    def occ(self) -> Mapping[int, list[list[Entry]]]:
        """occ[offset][j]: the Entries of band `offset` at fine time j, sorted by rear_m (a
        read-only view of `occupancy`, built per band on first access)."""
        view = self.__dict__.get("_occ_view")
        if view is None:
            view = self._occ_view = _OccView(self.occupancy, self.bands)
        return view

    def band_at(self, offset: int, s: float) -> tuple[float, float, float, float] | None:
        for seg in self.bands.get(offset, ()):
            if seg[0] <= s <= seg[1]:
                return seg
        return None

    def vd_at(self, s: float) -> float:
        i = int((s - self.vd_s0) / self.vd_ds)
        n = len(self.vd_grid)
        return float(self.vd_grid[0 if i < 0 else (n - 1 if i >= n else i)])

    def kappa_at(self, s: float) -> float:
        i = int((s - self.vd_s0) / self.vd_ds)
        n = len(self.kappa_grid)
        return float(self.kappa_grid[0 if i < 0 else (n - 1 if i >= n else i)])

    def vd_range_from(self, s: float) -> tuple[float, float]:
        """(min, max) desired speed over [s, end of grid]."""
        i = int((s - self.vd_s0) / self.vd_ds)
        n = len(self.vd_grid)
        i = 0 if i < 0 else (n - 1 if i >= n else i)
        return float(self.vd_suffix_min[i]), float(self.vd_suffix_max[i])


def predict_along_path(
    u0: float, v0: float, accels: tuple[float, ...], t: np.ndarray, duration_s: float = math.inf
) -> tuple[np.ndarray, np.ndarray]:
    """Arc length u [m] and speed v [m/s] along the agent's path, shape (len(accels), len(t)):
    constant acceleration a_p for duration_s, then constant speed, clamped at standstill
    (scene_kernel.predict_along_path)."""
    return _sk.predict_along_path(
        float(u0), float(v0), np.asarray(accels, dtype=np.float64), np.ascontiguousarray(t, dtype=np.float64),
        float(duration_s),
    )


def _band_table(lanes: tuple[LaneBand, ...]) -> dict[int, list[tuple[float, float, float, float]]]:
    bands: dict[int, list[tuple[float, float, float, float]]] = {}
    for b in lanes:
        bands.setdefault(b.offset, []).append((b.s_start_m, b.s_end_m, b.d_center_m, b.width_m))
    for v in bands.values():
        v.sort()
    return bands


def build_scene(obs: Observation, frame: FrenetFrame, p: PlannerParams) -> Scene:
    """Precompute the predictions, occupancies and desired-speed grid for one planning cycle."""
    ego = obs.ego
    T, n_sub = p.n_steps, p.n_sub
    h = p.collision_check_step_s
    n_fine = T * n_sub + 1
    t = np.arange(n_fine) * h
    s0, d0 = frame.to_frenet(ego.x_m, ego.y_m)
    theta0 = math.remainder(ego.heading_rad - frame.heading(s0), 2.0 * math.pi)
    bands = _band_table(obs.lanes) if obs.lanes else {0: [(-_INF, _INF, 0.0, 3.5)]}
    bands = _open_path_end(bands, frame.length)
    lane0 = min(
        bands,
        key=lambda o: min((abs(d0 - seg[2]) if seg[0] - 1 <= s0 <= seg[1] + 1 else _INF) for seg in bands[o]),
    )
    band_index = {o: i for i, o in enumerate(bands)}
    table = _OccBuilder(len(bands), n_fine)
    all_j = np.arange(n_fine)
    half_ego = 0.5 * ego.width_m + p.lat_margin_m
    ego_rear0 = s0 - ego.length_m

    # --- virtual static obstacles -----------------------------------------------------------
    def add_static(offsets, rear_m: float, name: str) -> None:
        vals = (rear_m, rear_m + 1.0, 0.0, 0.0, rear_m, rear_m + 1.0, 0.0)
        table.add_shared([band_index[o] for o in offsets], all_j, vals, False, STATIC, name)

    for sl in obs.stop_lines:
        if not sl.must_stop or sl.s_m < s0 - 0.5:
            continue
        room = sl.s_m - p.stop_line_margin_m - s0
        if sl.state == "y" and (room <= 0 or ego.v_mps**2 / (2.0 * room) > 3.0):
            continue  # amber too late to stop comfortably: go on
        if sl.kind == "stop_sign" and room < p.stop_sign_release_m and ego.v_mps < 2.0:
            continue  # stopped (or crept) at the stop sign: proceed, yielding via the conflict zones
        # never within the ego's standstill gap (an ego that stopped past its stop point holds)
        rear = max(sl.s_m - p.stop_line_margin_m + p.gap_front_m, s0 + p.gap_front_m + 0.05)
        add_static(bands.keys(), rear, f"stop@{sl.s_m:.1f}")
    for o, segs in bands.items():
        for k, seg in enumerate(segs):
            if _ends_in_lane_end(segs, k, frame.length) and seg[1] > s0 - 1.0:
                add_static([o], seg[1], f"lane_end{o}@{seg[1]:.1f}")

    # --- agents -----------------------------------------------------------------------------
    accels = (0.0, p.accel_uncertainty_mps2, -p.accel_uncertainty_mps2)
    v_free = min(obs.desired_speed_mps, obs.speed_limit_mps)
    merge_ref = (band_index[lane0], max(ego.v_mps, 0.0), v_free)
    ids = []
    compiled_args = _compiled_scene_args(frame, bands, accels, p)
    for agent in obs.agents:
        if math.hypot(agent.x_m - ego.x_m, agent.y_m - ego.y_m) > p.relevance_radius_m:
            continue
        ids.append(agent.id)
        _add_agent(agent, p, t, table, s0, ego_rear0, half_ego, compiled_args, merge_ref)

    # --- desired speed grid -----------------------------------------------------------------
    ds = 1.0
    vd_s0 = s0 - 5.0
    s_grid = np.arange(vd_s0, max(frame.length, s0 + 1.0) + 400.0, ds)
    kap = _smooth_curvature(frame, s_grid, p.curvature_window_m)
    vd = np.minimum(v_free, np.sqrt(p.lat_accel_comfort_mps2 / np.maximum(np.abs(kap), 1e-9)))
    # speed grid depends on s only through curvature: the min over a window ahead so the ego
    # may still reach the limit comfortably is left to the cost; here the pointwise value.
    suf_max = np.maximum.accumulate(vd[::-1])[::-1]
    suf_min = np.minimum.accumulate(vd[::-1])[::-1]
    goal = obs.goal_s_m if obs.goal_s_m is not None else _INF
    # one band, the reference lane itself (lane keeping then drives s at the speed: h_all's
    # single-lane bounds use progress = distance driven)
    single = len(bands) == 1 and all(seg[2] == 0.0 for seg in next(iter(bands.values())))
    sc = Scene(
        frame=frame,
        params=p,
        s0_m=s0,
        d0_m=d0,
        theta0_rad=theta0,
        kappa0_1pm=_root_curvature(obs.previous, frame, s0, d0, theta0, bands.get(lane0, ()), p),
        v0_mps=max(0.0, ego.v_mps),
        a0_mps2=ego.a_mps2,
        lane0=lane0,
        ego_length_m=ego.length_m,
        ego_width_m=ego.width_m,
        n_steps=T,
        n_sub=n_sub,
        fine_dt_s=h,
        bands=bands,
        occupancy=table.finish(),
        vd_s0=vd_s0,
        vd_ds=ds,
        vd_grid=vd,
        kappa_grid=kap,
        vd_suffix_max=suf_max,
        vd_suffix_min=suf_min,
        goal_s_m=goal,
        single_lane=single,
        desired_speed_mps=obs.desired_speed_mps,
        speed_limit_mps=obs.speed_limit_mps,
        agent_ids=ids,
        v_lat_min_mps=float(np.sqrt(p.lat_accel_max_mps2 / max(float(np.max(np.abs(kap))), 1e-12))),
        vd_const=float(vd[0]) if float(vd.min()) == float(vd.max()) else None,
        a_previous_mps2=previous_acceleration(obs.previous, p.dt_s),
        no_lane_change=tuple(obs.no_lane_change),
    )
    return sc


def previous_acceleration(previous: Trajectory | None, t_s: float) -> float | None:
    """The previous plan's acceleration at t_s (relative to this observation; Observation.previous
    is timed like every Trajectory), or None without a previous plan or if it does not cover t_s."""
    if previous is None or len(previous) < 2:
        return None
    t = np.asarray(previous.t_s, dtype=float)
    if not t[0] - 1e-9 <= t_s <= t[-1] + 1e-9:
        return None
    a = float(np.interp(t_s, t, np.asarray(previous.a_mps2, dtype=float)))
    return a if math.isfinite(a) else None


# a previous plan whose d moves more than this over its first graph step was steering [m]
_LATERAL_PLAN_M = 0.05
# below this speed the previous plan's curvature is not carried over [m/s]: the quintic's
# curvature grows as 1 / v^2 for the same lateral acceleration; carried over down to 1 m/s, an
# ego settling at 1.5 m/s swung from 1.2 m left of its lane centre to 1.7 m right of it
# (helsinki_roundabout_1 s2, 2026-12-17)
_STEERING_MIN_SPEED_MPS = 3.0


def lateral_manoeuvre_running(d0: float, d_centre: float, theta0: float, p: PlannerParams) -> bool:
    """Whether the ego is in a lateral manoeuvre at planning time: more than lane_center_snap_m
    off the centre of the band it is in, or heading more than 0.05 rad off the path
    (expansion.make_root: such a root only has Pure Pursuit children)."""
    return abs(d0 - d_centre) >= p.lane_center_snap_m or abs(theta0) > 0.05


def _root_curvature(previous: Trajectory | None, frame: FrenetFrame, s0: float, d0: float,
                    theta0: float, segs, p: PlannerParams) -> float:
    """The ego's curvature at planning time [1/m]: during a lateral manoeuvre (the previous plan
    moves d by more than _LATERAL_PLAN_M over its first graph step, or the ego is off its band's
    centre or heading, `lateral_manoeuvre_running`) the previous plan's at t = 0 (the curvature
    the ego is driving: its steering state); otherwise, and without a previous plan, that of the
    offset curve at d0 (lane keeping).

    Why: with the offset curve's curvature every cycle restarted a running lane change from
    lane-keeping curvature. The trajectory's d'' at the root (v cos(theta) (v kappa - kappa_r s'))
    was then ~0, the ego executed 0.1 s of a plan whose lateral motion had not built up yet,
    and the next cycle began again from there: in closed loop a lane change crossed the lane
    boundary 1.6x later than planned and overshot the target centre by 1 m
    (tests/planner/test_closed_loop_lateral.py); in SUMO it crept across the boundary for
    seconds and often ended standing across two lanes (docs/experiments/2026-12-18-lane-change-lag.md). In
    lane keeping the offset curve's curvature stays: the previous plan's includes the joints of
    the lane polygons that a quintic smooths differently each cycle (jerk spikes of 25 m/s^3 in
    junction turns when it was used there too). The previous plan's value is used only while
    that plan moves at least _STEERING_MIN_SPEED_MPS at t = 0 (a quintic's curvature at low
    speed is not a steering state) and is clipped to Pure Pursuit's kappa_max."""
    lane_keeping = _offset_curvature(frame, s0, d0)
    if previous is None or len(previous) < 2:
        return lane_keeping
    t = np.asarray(previous.t_s, dtype=float)
    if not t[0] - 1e-9 <= 0.0 <= t[-1] + 1e-9:
        return lane_keeping
    dp = np.asarray(previous.d_m, dtype=float)
    steering = abs(float(np.interp(p.dt_s, t, dp)) - float(np.interp(0.0, t, dp))) > _LATERAL_PLAN_M
    if not steering:
        seg = next((g for g in segs if g[0] <= s0 <= g[1]), None)
        steering = lateral_manoeuvre_running(d0, seg[2] if seg is not None else 0.0, theta0, p)
    if not steering:
        return lane_keeping
    v = float(np.interp(0.0, t, np.asarray(previous.v_mps, dtype=float)))
    k = float(np.interp(0.0, t, np.asarray(previous.kappa_1pm, dtype=float)))
    if v < _STEERING_MIN_SPEED_MPS or not math.isfinite(k):
        return lane_keeping
    k_max = p.lateral.kappa_max_1pm
    return k_max if k > k_max else (-k_max if k < -k_max else k)


def _offset_curvature(frame: FrenetFrame, s: float, d: float) -> float:
    """Curvature of the frame's offset curve at (s, d) [1/m]: kappa_m / (1 - kappa_m d) with the
    metric curvature kappa_m (FrenetFrame.metric_curvature): the ego's curvature when it keeps d,
    consistent with the Frenet rates of the trajectory and Pure Pursuit."""
    km = frame.metric_curvature(s)
    return km / max(1.0 - km * d, MIN_STRETCH)


def _smooth_curvature(frame: FrenetFrame, s: np.ndarray, window_m: float) -> np.ndarray:
    """Path curvature for the speed limits: the heading change over a window of window_m,

        kappa(s) = (theta(s + w/2) - theta(s - w/2)) / w   (window clipped to the path),

    0 beyond the path end. SUMO lane shapes are polygons (junction-internal lanes with
    10-20 cm segments, ramps with 15 m chords) whose curvature is concentrated at the joints;
    the frame's 3 m window then reports spikes of ~0.1 1/m on a ramp of radius ~50 m, the hard
    lateral-acceleration check v^2 |kappa| <= lat_accel_max forbade any speed above ~7 m/s
    and the search had no solution from the first cycle. The ego (Pure Pursuit, the quintic
    trajectory) drives the smooth line through the joints, whose curvature this estimates;
    exact for circles longer than the window."""
    h = 0.5 * window_m
    lo = np.clip(s - h, 0.0, frame.length)
    hi = np.clip(s + h, 0.0, frame.length)
    span = hi - lo
    th = frame.heading_many(hi) - frame.heading_many(lo)
    kap = np.where(span > 1e-6, th / np.maximum(span, 1e-6), 0.0)
    return np.where(s > frame.length, 0.0, kap)


def _open_path_end(bands, path_length_m: float):
    """Bands that reach the end of the reference path (within 1 m) continue beyond it.

    The path ends at the route goal, or where the observation stopped looking ahead; neither is
    the end of a lane. A band ending there made every edge that crosses the goal fail the
    'band exists' check, so the only plans left were those that stop before the goal: the ego
    crawled to a halt a few metres short of its destination. (Lane ends before the path end
    stay: they are static obstacles.)"""
    out = {}
    for o, segs in bands.items():
        out[o] = [
            (a, _INF if b >= path_length_m - 1.0 else b, dc, w) for (a, b, dc, w) in segs
        ]
    return out


def _add_agent(agent, p, t, table, s0, ego_rear0, half_ego, compiled_args, merge_ref) -> None:
    """The rows of one agent: per band one VEHICLE Entry per fine index it occupies, and its
    conflict zone (module docstring; the geometry: scene_kernel.agent_bands). merge_ref:
    (index of the ego's band, ego speed, desired speed) for `_merge_unsafe`."""
    M, V, any_ov, hit, aligned, rear, front, in_at_start = _agent_bands(agent, t, half_ego, compiled_args)
    # behind the ego at t = 0 (aligned): rear traffic in every band, also one it merges
    # into behind the ego (its duty to keep the distance; a lane change into that band
    # still checks it). Only in the band it drove in at t = 0 made a car approaching in
    # the next lane, predicted at constant speed through the ego waiting at a red light,
    # a "collision" at rest: no_solution from 40 m before the light.
    is_rear = (not agent.ego_must_yield) and bool(aligned[0, 0]) and float(front[0, 0]) < ego_rear0
    merging = not agent.ego_must_yield and in_at_start and not is_rear
    if merging and _merge_unsafe(agent, M, rear, s0, merge_ref, p):
        M[merge_ref[0]] = False  # it waits for the ego to pass (module docstring)
    bb, jj = np.nonzero(M)  # band-major: uids in band order, then time
    table.add_rows(bb, jj, V[bb, :, jj].T, is_rear, VEHICLE, agent.id)
    if agent.ego_must_yield and not in_at_start and any_ov.any():
        zone = _conflict_zone(agent, p, any_ov, aligned, rear, front, s0, len(t))
        if zone is not None:
            z_lo, z_hi, j0, j1 = zone
            bands_hit = np.flatnonzero(hit)
            vals = (z_lo, z_hi, 0.0, 0.0, z_lo, z_hi, 0.0)
            table.add_shared(bands_hit, np.arange(j0, j1 + 1), vals, False, CONFLICT, agent.id)


def _merge_unsafe(agent, M, rear, s0, merge_ref, p) -> bool:
    """The agent enters the ego's band later (not at t = 0) into a gap MOBIL's safety criterion
    rejects for the ego as its new follower: IDM deceleration of the ego behind the agent's rear
    at t = 0 (nominal prediction) beyond mobil.b_safe_mps2 (module docstring)."""
    b0, v_ego, v_des = merge_ref
    if M[b0, 0] or not M[b0].any():
        return False
    gap = float(rear[0, 0]) - s0
    return idm_acceleration(v_ego, v_des, gap, max(agent.v_mps, 0.0), p.idm) < -p.mobil.b_safe_mps2


def _ends_in_lane_end(segs, k: int, path_length_m: float) -> bool:
    """Segment k of a band ends in a lane end: before the path does, and no segment of the band
    goes on within 1 m (the virtual static obstacle `lane_end` stands there)."""
    nxt = segs[k + 1][0] if k + 1 < len(segs) else _INF
    return segs[k][1] < path_length_m - 1.0 and nxt > segs[k][1] + 1.0


def lane_end_s(sc: Scene, offset: int, k: int) -> float:
    """Where segment k of band `offset` must be left: its end if it ends in a lane end
    (`_ends_in_lane_end`), else inf."""
    segs = sc.bands[offset]
    return float(segs[k][1]) if _ends_in_lane_end(segs, k, sc.frame.length) else _INF


def band_arrays(bands) -> tuple[np.ndarray, np.ndarray]:
    """seg_ptr, segs (a, b, d_center) of the band table, in band order (for compiled code):
    the segments of the i-th band are segs[seg_ptr[i] : seg_ptr[i + 1]]."""
    seg_ptr, segs = [0], []
    for o_segs in bands.values():
        segs.extend((a_, b_, dc) for a_, b_, dc, _w in o_segs)
        seg_ptr.append(len(segs))
    return np.array(seg_ptr, dtype=np.int64), np.array(segs, dtype=np.float64).reshape(-1, 3)


def _compiled_scene_args(frame, bands, accels, p):
    """What every agent's mapping of one scene shares (built once per scene): the prediction
    accelerations and their duration, the ego frame's tables, the band table and the agent
    filter's parameters."""
    seg_ptr, segs = band_arrays(bands)
    return (
        np.asarray(accels, dtype=np.float64),
        float(p.accel_uncertainty_duration_s),
        (frame.x, frame.y, frame._seg_len, frame._ux, frame._uy, frame.s_vertices, frame._ks, frame._kh, seg_ptr, segs),
        float(p.aligned_heading_rad),
        float(p.waiting_speed_mps),
        (float(p.red_wait_speed_mps), float(p.red_wait_range_m)),
    )


def _agent_bands(agent, t, half_ego, compiled_args):
    """scene_kernel.agent_bands of one agent (its docstring has the outputs)."""
    x, y, u, dx, dy = _sk.path_prep(
        np.ascontiguousarray(agent.path.x, dtype=np.float64),
        np.ascontiguousarray(agent.path.y, dtype=np.float64),
    )
    if len(x) < 2:
        raise ValueError(f"agent {agent.id!r}: its path needs at least 2 distinct vertices")
    acc, duration, tables, aligned_rad, waiting_mps, red_wait = compiled_args  # once per scene
    return _sk.agent_bands(
        x, y, u, dx, dy, np.arctan2(dy, dx), float(agent.x_m), float(agent.y_m), float(max(agent.v_mps, 0.0)),
        float(agent.length_m), float(agent.width_m), acc, t, duration, *tables,
        float(half_ego), aligned_rad, bool(agent.ego_must_yield), bool(agent.v_mps < waiting_mps),
        _stop_at(agent, red_wait),
    )


def _stop_at(agent, red_wait) -> float:
    """How far ahead an agent is predicted to stop: at its red light (Agent.stop_m) when it
    creeps up to it, slower than red_wait[0] within red_wait[1] of the line (a car that waits
    there would otherwise be predicted at +accel_uncertainty into the junction, and an ego with
    the right of way waited for it); inf otherwise. Moving agents keep their predictions: the
    light may turn before they get there."""
    speed, dist = red_wait
    return float(agent.stop_m) if agent.v_mps < speed and agent.stop_m < dist else math.inf


def _conflict_zone(agent, p, any_ov, aligned, rear, front, s0, n_fine):
    """(z_lo, z_hi, j0, j1): the zone [z_lo, z_hi] the (right-of-way) agent enters, blocked from
    fine index j0 to j1 in the bands it enters (module docstring), or None."""
    P = any_ov.shape[0]
    j_in = [int(np.argmax(any_ov[k])) if any_ov[k].any() else None for k in range(P)]
    entered = [k for k in range(P) if j_in[k] is not None]
    if not entered:
        return None
    k_fast = min(entered, key=lambda k: j_in[k])
    jf = j_in[k_fast]
    if bool(aligned[k_fast, jf]):  # merging into the ego's lane: the first car length after entry
        z_lo = min(float(rear[k, j_in[k]]) for k in entered)
        z_hi = max(float(front[k, j_in[k]]) for k in entered) + agent.length_m
    else:  # crossing: what its boxes cover while crossing non-aligned, up to one car length past entry
        m = any_ov & ~aligned
        z_lo = float(rear[m].min())
        lim = max(float(front[k, j_in[k]]) for k in entered) + agent.length_m
        z_hi = min(float(front[m].max()), lim)
    if s0 > z_lo - 0.5:
        return None  # the ego is already at / in the zone: only the physical boxes count
    # the zone starts beyond the ego's standstill gap: an ego that has stopped close to it may
    # always keep standing (a zone within gap_front_m made standing still a "collision",
    # no_solution at rest, fallbacks in every cycle at roundabout entries)
    z_lo = max(z_lo, s0 + p.gap_front_m + 0.05)
    if z_hi <= z_lo:
        return None
    j_exit = 0
    for k in entered:
        inside = any_ov[k] & (rear[k] <= z_hi) & (front[k] >= z_lo)
        idx = np.nonzero(inside)[0]
        if len(idx) == 0:
            continue
        last = int(idx.max())
        j_exit = max(j_exit, n_fine - 1 if last >= n_fine - 1 else last)
    nb = int(round(p.yield_buffer_s / p.collision_check_step_s))
    j0 = max(0, jf - nb)
    j1 = min(n_fine - 1, j_exit + nb)
    return z_lo, z_hi, j0, j1
