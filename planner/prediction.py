"""The scene of one planning cycle (`Scene`, `build_scene`), in the ego's path coordinates:
the agents' predictions (planner.agent_prediction, whose docstring has the rules: uncertainty,
right of way, merging, rear traffic), the virtual static obstacles, the lane bands and the
desired-speed grid.

Virtual static obstacles (kind STATIC, in their band for all j): must-stop lines (all bands,
rear at s_stop - stop_line_margin + gap_front so the ego's front stays stop_line_margin before
the line; a stop sign only until the ego has come within stop_sign_release_m of its stop
point at < 2 m/s: the planner has no memory, and a permanent obstacle kept it there forever),
and the end of every band that ends before the path does. The route goal is not an
obstacle: bands reaching the path end continue beyond it (`_open_path_end`).

Layout: all Entries are rows of one columnar table (planner.occupancy.Occupancy), which the search packs
without a Python loop (planner.search.pack); Scene.occ lists them as plain Python lists of Entry
per band and fine time (built on first access). The per-agent geometry is compiled
(planner/scene_kernel.py: agent_bands).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from planner.agent_prediction import add_agent, junction_chains
from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.occupancy import STATIC, Entry, OccBuilder, Occupancy, OccView
from planner.params import PlannerParams
from planner.types import LaneBand, Observation, Trajectory

__all__ = ["Scene", "band_arrays", "build_scene", "lane_end_s", "lateral_manoeuvre_running"]

_INF = math.inf


@dataclass(eq=False)
class Scene:
    """Everything the search needs for one plan() call, precomputed.

    occ[offset][j]: Entries in band `offset` at fine time j * fine_dt_s, sorted by rear_m
    (materialised from `occupancy` on first access; the compiled search reads `occupancy`).
    bands[offset]: (s_start, s_end, d_center, width) segments of that band.
    vd_grid[i]: desired speed at s = vd_s0 + i * vd_ds (min of desired, speed limit and the
    curvature limit sqrt(lat_accel_comfort / |kappa|), and before a must-stop line the speed of
    a stop there at stop_line_desired_decel, or at the deceleration the ego needs from where it
    is if that is more); kappa_grid on the same grid;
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
    root_sub: int  # fine samples of the root's edges (PlannerParams.root_samples); later edges n_sub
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
    # the previous cycle's planned acceleration at the end of the root's edges
    # (costs.consistency_cost); None: none
    a_previous_mps2: float | None = None
    no_lane_change: tuple[tuple[float, float], ...] = ()  # Observation.no_lane_change

    def node_time(self, k: int) -> float:
        """Time of the graph nodes at depth k [s, from the observation]."""
        if k <= 0:
            return 0.0
        return (self.root_sub + (k - 1) * self.n_sub) * self.fine_dt_s

    @property
    def occ(self) -> Mapping[int, list[list[Entry]]]:
        """occ[offset][j]: the Entries of band `offset` at fine time j, sorted by rear_m (a
        read-only view of `occupancy`, built per band on first access)."""
        view = self.__dict__.get("_occ_view")
        if view is None:
            view = self._occ_view = OccView(self.occupancy, self.bands)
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


def _band_table(lanes: tuple[LaneBand, ...]) -> dict[int, list[tuple[float, float, float, float]]]:
    bands: dict[int, list[tuple[float, float, float, float]]] = {}
    for b in lanes:
        bands.setdefault(b.offset, []).append((b.s_start_m, b.s_end_m, b.d_center_m, b.width_m))
    for v in bands.values():
        v.sort()
    return bands


def _ramp_up(vd: np.ndarray, i0: int, ds: float, a_mps2: float) -> np.ndarray:
    """The desired speed from grid index i0 on rises along the path at most as fast as
    accelerating at a_mps2 allows: v[i]^2 = min(vd[i]^2, v[i-1]^2 + 2 a ds), v[i0] = vd[i0]
    (before i0 unchanged). Why: with the pointwise v_d(s) a slow ego was priced by where it is,
    and standing in a turn (v_d 6 m/s) cost less than driving slowly on to where v_d jumps to
    19 m/s: an ego stood 88 s in the turn of an empty scene (a10kw_onramp_5 s2, 2026-12-20).
    After a slow stretch the ramp asks for what can comfortably be reached instead."""
    if a_mps2 == math.inf or i0 >= len(vd) - 1:
        return vd
    i0 = max(i0, 0)
    u = vd[i0:] ** 2
    c = 2.0 * a_mps2 * ds
    k = c * np.arange(len(u))
    out = vd.copy()
    out[i0:] = np.sqrt(np.minimum(u, k + np.minimum.accumulate(u - k)))
    return out


def _ramp_down(vd: np.ndarray, ds: float, b_mps2: float) -> np.ndarray:
    """The desired speed falls along the path no faster than braking at b_mps2 allows before a
    lower one ahead: v[i]^2 = min(vd[i]^2, v[i+1]^2 + 2 b ds) (inf: unchanged), `_ramp_up`
    run backwards. The ego then slows before a bend instead of in it (the curvature limit is
    pointwise)."""
    return _ramp_up(vd[::-1], 0, ds, b_mps2)[::-1]


# ~100 lines on purpose: the scene is built in one readable sequence of sections (bands,
# static obstacles, agents, desired speed grid), each a few calls of the helpers above; the
# sections share the ego's frame values, which splitting would pass around in long lists.
def build_scene(obs: Observation, frame: FrenetFrame, p: PlannerParams) -> Scene:
    """Precompute the predictions, occupancies and desired-speed grid for one planning cycle."""
    ego = obs.ego
    T, n_sub = p.n_steps, p.n_sub
    n_sub0 = p.root_samples(obs.time_s)
    h = p.collision_check_step_s
    n_fine = max(T * n_sub, n_sub0 + (T - 1) * n_sub) + 1  # the graph's last nodes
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
    table = OccBuilder(len(bands), n_fine)
    all_j = np.arange(n_fine)
    half_ego = 0.5 * ego.width_m + p.lat_margin_m
    ego_rear0 = s0 - ego.length_m

    # --- virtual static obstacles -----------------------------------------------------------
    def add_static(offsets, rear_m: float, name: str) -> None:
        vals = (rear_m, rear_m + 1.0, 0.0, 0.0, rear_m, rear_m + 1.0, 0.0)
        table.add_shared([band_index[o] for o in offsets], all_j, vals, False, STATIC, name)

    stops_at: list[float] = []  # where the ego's front stops before each must-stop line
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
        stops_at.append(max(sl.s_m - p.stop_line_margin_m, s0))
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
    chains = junction_chains(obs.junctions, s0, ego.length_m + p.gap_front_m)
    for agent in obs.agents:
        if math.hypot(agent.x_m - ego.x_m, agent.y_m - ego.y_m) > p.relevance_radius_m:
            continue
        ids.append(agent.id)
        add_agent(agent, p, t, table, s0, ego_rear0, half_ego, compiled_args, merge_ref, chains)

    # --- desired speed grid -----------------------------------------------------------------
    ds = 1.0
    vd_s0 = s0 - 5.0
    s_grid = np.arange(vd_s0, max(frame.length, s0 + 1.0) + 400.0, ds)
    kap = _smooth_curvature(frame, s_grid, p.curvature_window_m)
    vd = np.minimum(v_free, np.sqrt(p.lat_accel_comfort_mps2 / np.maximum(np.abs(kap), 1e-9)))
    vd = _ramp_down(vd, ds, p.desired_speed_ramp_down_mps2)
    vd = _ramp_up(vd, int(round((s0 - vd_s0) / ds)), ds, p.desired_speed_ramp_mps2)
    if p.stop_line_desired_decel_mps2 > 0.0:
        for s_stop in stops_at:
            # a stop at that deceleration, or at the one the ego needs from where it is
            room = s_stop - s0
            b = p.stop_line_desired_decel_mps2
            if room > 0.0:
                b = max(b, ego.v_mps**2 / (2.0 * room))
            vd = np.minimum(vd, np.sqrt(2.0 * b * np.maximum(s_stop - s_grid, 0.0)))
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
        root_sub=n_sub0,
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
        a_previous_mps2=previous_acceleration(obs.previous, n_sub0 * h),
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
# below _STEERING_MIN_SPEED_MPS the steering state is the previous root's, moved at the rate
# limit; below this speed none (lane keeping) [m/s]
_STEERING_LOW_SPEED_MPS = 0.5


def lateral_manoeuvre_running(d0: float, d_centre: float, theta0: float, p: PlannerParams) -> bool:
    """Whether the ego is in a lateral manoeuvre at planning time: more than lane_center_snap_m
    off the centre of the band it is in, or heading more than lane_change_done_rad off the path
    (expansion.make_root: such a root only has Pure Pursuit children)."""
    return abs(d0 - d_centre) >= p.lane_center_snap_m or abs(theta0) > p.lane_change_done_rad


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
    if not math.isfinite(k) or v < _STEERING_LOW_SPEED_MPS:
        return lane_keeping
    if v < _STEERING_MIN_SPEED_MPS:
        # the quintic's curvature is no steering state here, but the previous plan's root
        # curvature is one: the steering moved from it towards the plan's by at most the rate
        # limit since (dropping it, every cycle restarted the turn from lane keeping)
        k_root = float(previous.kappa_1pm[0])
        if not math.isfinite(k_root):
            return lane_keeping
        step = p.lateral.kappa_dot_max_1pms * max(0.0, -float(t[0]))
        k = min(max(k, k_root - step), k_root + step)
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
        float(p.lat_margin_m),
    )
