"""`idm-mobil`: the ego driven by IDM and MOBIL (planner/models), the rule-based baseline of
nuPlan and interPlan, on the graph planner's scene and trajectory generation.

Every cycle (planner.api):
- the scene of planner.prediction (the same predictions, stop lines, conflict zones and lane ends
  the graph planner sees);
- lateral: MOBIL (PlannerParams.mobil, on IDM accelerations with PlannerParams.idm) decides a
  change to the band on the left or right from the nominal leaders and followers now; a change
  starts only at lane_change_min_speed_mps or faster, outside the path's no-lane-change
  intervals, into a band that exists over the change, does not end before the ego's own band
  (helsinki_lanechange_5 s2: a change into a lane ending 50 m ahead, the change back blocked by
  traffic, the ego stood at its end) and has no vehicle beside the ego, and
  only if the trajectory of the change does not collide with the scene's worst-case predictions
  (common.collides, the search's check of its lane-change edges: vehicles behind in the target
  band count until the change has ended, within lane_change_done_m of the centre): MOBIL sees
  the neighbours now, and a fast car farther behind than the path's start (20 m) is in none of
  the scene's entries at t = 0 (a10kw_lanechange_3 s1: a change to the left with a car 37 m
  behind closing at 13 m/s, hit 2.9 s later), and whose heading relative to the path stays
  within lane_change_max_heading_rad (no 3 m sideways at a crawl); if the best change fails
  these, the next MOBIL calls for; once
  started it goes on, along a quintic d(t) to the target centre in lane_change_duration_s
  (re-fitted from the current lateral state each cycle), until |d - d_target| <
  lane_change_done_m; keeping its lane, the same quintic brings it to the band's centre; a
  quintic that would swing past the centre (a lateral speed towards it) is shortened
  (`settle_quintic`);
- longitudinal: IDM behind the nominal leader in every band the ego occupies (both during a
  change), and behind the first conflict zone or stop / lane-end obstacle that the ego, driving
  on freely, would meet while it is blocked (common.blocked_ahead): the graph planner's yielding
  rule, read as a gap-acceptance decision, kept until that zone is clear (decided anew every
  cycle, go and stop alternated from one cycle to the next); IDM is rolled out over the horizon
  against the predicted leaders;
- the states every dt_s of that rollout are interpolated like the graph planner's behaviour
  states (planner.trajectory.plan_trajectory, minimum-jerk knot accelerations);
- the trajectory's first collision_check_s must not collide with the scene's worst-case
  predictions (common.collides, rear traffic of a band the ego has settled in following it),
  else the graph planner's fallback (braking in lane) with the reason: IDM sees only vehicles
  ahead of the ego's front, and where the reference path itself moves into the neighbour lane
  (a jump to the lane that leads on, e.g. on a two-lane ring: a10kw_roundabout_4 s2) it drove
  into a car circulating beside it. Over the whole horizon the worst cases hit in a third of the
  cycles (at 6-10 s), which the next cycles resolve.
An exception gives the graph planner's fallback with the reason.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.jit import to_record
from planner.models.idm import idm_accel
from planner.models.mobil import mobil_lane_change
from planner.occupancy import CONFLICT
from planner.params import PlannerParams
from planner.peers.common import (
    ScenePeer,
    band_centre,
    behavior_state,
    blocked_ahead,
    collides,
    fallback_result,
    free_profile,
    in_no_lane_change,
    neighbours,
)
from planner.prediction import Scene
from planner.trajectory import plan_trajectory, quintic_coefficients
from planner.types import BehaviorState, Observation, PlanResult, ScenarioInfo
from planner.warm import warm_up

__all__ = ["IdmMobilParams", "IdmMobilPlanner", "make"]


@dataclass(frozen=True)
class IdmMobilParams:
    """lane_change_duration_s: time of a lane change from its start to the target centre [s]
    (real lane changes take about 4-6 s; Toledo & Zohar 2007 report a mean of 4.6 s);
    rollout_step_s: integration step of the IDM rollout [s]; knot_step_s: the rollout's states
    that become behaviour states (the graph planner's dt; planner.trajectory interpolates them
    with minimum-jerk knot accelerations); curve_decel_mps2: IDM's desired speed is the highest
    speed from which the curvature limits ahead are reached braking at this (`speed_envelope`)
    [m/s^2]; mandatory_bias_mps2: MOBIL's threshold is lowered by this for a change out of a
    lane that ends before the target lane does (Kesting et al. 2007, the bias of mandatory
    changes) [m/s^2]; lateral_overshoot_m: the lateral quintic to the target centre is shortened
    (in 0.5 s steps, down to 1 s) until it swings no farther than this past the target or its
    start (`settle_quintic`) [m]; lane_change_max_heading_rad: a change starts only if its
    trajectory's heading relative to the path stays within this [rad] (20 degrees: 3.2 m over
    4 s needs about 4.5 m/s; at a crawl the quintic turned the ego across the lane, 1.2 rad
    off the path, its body in the neighbour lane's traffic: helsinki_lanechange_5 s2);
    collision_check_s: the part of the trajectory checked against the scene before it is
    returned (module docstring) [s]."""

    lane_change_duration_s: float = 4.0
    rollout_step_s: float = 0.1
    knot_step_s: float = 1.0
    curve_decel_mps2: float = 1.0
    mandatory_bias_mps2: float = 2.0
    lateral_overshoot_m: float = 0.5
    lane_change_max_heading_rad: float = 0.35
    collision_check_s: float = 3.0


class IdmMobilPlanner(ScenePeer):
    """IDM + MOBIL through the planner API (module docstring)."""

    def __init__(self, params: PlannerParams | None = None, own: IdmMobilParams | None = None) -> None:
        self.name = "idm-mobil"
        self.params = params if params is not None else PlannerParams()
        self.own = own if own is not None else IdmMobilParams()
        self._idm = to_record(self.params.idm)
        warm_up()  # the scene's compiled functions, before the first cycle is timed
        self.reset(None)

    def reset(self, info: ScenarioInfo | None) -> None:
        self._dir = 0  # lane change under way: +1 left, -1 right, 0 none
        self._lc_start_s = 0.0  # its start time [s, observation time]
        self._yielding: frozenset[str] = frozenset()  # the agents / obstacles it waits for
        # where it stops for each of them (x, y): the zones' rears jitter by a metre or more from
        # cycle to cycle (their agents' sampled motion), which IDM turned into oscillations
        self._stop_xy: dict[str, tuple[float, float]] = {}

    def _plan(self, obs: Observation, frame: FrenetFrame, sc: Scene, t0: float) -> PlanResult:
        centres = {o: segs[0][2] for o, segs in sc.bands.items()}
        kept = (self._stop_xy, self._yielding)
        for offset, new in self._lateral(obs, sc):
            self._stop_xy, self._yielding = kept
            if new:  # a change MOBIL calls for starts now, if its rollout is clear
                self._dir, self._lc_start_s = offset, obs.time_s
            behavior = self._rollout(obs, frame, sc, sc.lane0 + offset)
            traj = plan_trajectory(frame, behavior, step_s=0.1, lane_d_center_m=centres)
            settled = self.params.lane_change_done_m
            if not new or (
                _max_path_heading(traj) <= self.own.lane_change_max_heading_rad
                and collides(sc, traj.t_s, traj.s_m, traj.d_m, traj.v_mps, settled) is None
            ):
                break
            self._dir = 0
        near = np.asarray(traj.t_s) <= self.own.collision_check_s + 1e-9
        settled = self.params.lane_change_done_m
        hit = collides(sc, traj.t_s[near], traj.s_m[near], traj.d_m[near], traj.v_mps[near], settled)
        if hit is not None and not hit.startswith("off the lanes"):
            rt = (time.perf_counter() - t0) * 1e3
            return fallback_result(obs, frame, sc, f"idm-mobil plan collides: {hit}", rt, self.params)
        stats = {"runtime_ms": (time.perf_counter() - t0) * 1e3, "lane_change": float(self._dir)}
        return PlanResult(traj, fallback=False, reason="", stats=stats, behavior=behavior)

    # ---------------------------------------------------------------- lateral: MOBIL

    def _lateral(self, obs: Observation, sc: Scene) -> list[tuple[int, bool]]:
        """The lateral decisions of this cycle, to try in order, as (offset of the target band
        from the ego's own band, new): the band of a change under way (new False); else the
        changes MOBIL calls for, best incentive first (new True: `_plan` starts one only if its
        rollout does not collide with the scene), then keeping the lane (0, False)."""
        p, s0, d0 = self.params, sc.s0_m, sc.d0_m
        if self._dir != 0:
            ahead = [
                (abs(c - d0), o)
                for o in sc.bands
                if (c := band_centre(sc, o, s0)) is not None and (c - d0) * self._dir > -p.lane_change_done_m
            ]
            if ahead:
                dist, o = min(ahead)
                if dist >= p.lane_change_done_m:
                    return [(o - sc.lane0, False)]
            self._dir = 0
        lane = sc.lane0
        if sc.v0_mps < p.lane_change_min_speed_mps or in_no_lane_change(obs, s0):
            return [(0, False)]
        v_d = sc.vd_at(s0)
        lead_now, fol_now, _ = neighbours(sc, lane, s0)
        changes: list[tuple[float, int]] = []
        reach = s0 + sc.v0_mps * self.own.lane_change_duration_s
        own_end = lane_end(sc, lane, s0)
        for direction in (1, -1):
            o = lane + direction
            if band_centre(sc, o, s0) is None or band_centre(sc, o, reach) is None:
                continue
            lead_t, fol_t, beside = neighbours(sc, o, s0)
            if beside:
                continue
            if lane_end(sc, o, s0) < own_end:  # into a lane that ends first: it must be left again
                continue
            mobil = p.mobil
            if lane_end(sc, o, s0) > own_end:  # a mandatory change: the own lane ends first
                mobil = replace(mobil, threshold_mps2=mobil.threshold_mps2 - self.own.mandatory_bias_mps2)
            dec = mobil_lane_change(
                sc.v0_mps,
                v_d,
                lead_now,
                lead_t,
                fol_now,
                fol_t,
                p.idm,
                mobil,
                sc.ego_length_m,
                direction=direction,
            )
            if dec.change:
                changes.append((-dec.incentive_mps2, direction))
        return [(direction, True) for _, direction in sorted(changes, key=lambda c: c[0])] + [(0, False)]

    # ---------------------------------------------------------------- longitudinal: IDM

    def _rollout(
        self, obs: Observation, frame: FrenetFrame, sc: Scene, target: int
    ) -> tuple[BehaviorState, ...]:
        """Behaviour states every dt_s over the horizon: IDM in s, the lateral quintic in d."""
        p = self.params
        n_fine = sc.n_steps * sc.n_sub + 1
        bands = [sc.lane0] if target == sc.lane0 else [sc.lane0, target]
        self._envelope = speed_envelope(sc.vd_grid, sc.vd_ds, self.own.curve_decel_mps2)
        # vehicles the ego yields to at a conflict zone are the zone's business (gap acceptance):
        # as leaders, their boxes crossing the lane came and went from one cycle to the next
        self._zoned = {e.agent for o in bands for cell in sc.occ[o] for e in cell if e.kind == CONFLICT}
        go = free_profile(sc, self._vd_at(sc, sc.s0_m), p.idm, n_fine)
        blocked: dict[str, float] = {}
        for o in bands:
            for agent, rear in blocked_ahead(sc, o, go, self._yielding).items():
                blocked[agent] = min(blocked.get(agent, math.inf), rear)
        for agent, xy in self._stop_xy.items():  # a kept stop point only ever moves back
            if agent in blocked:
                blocked[agent] = min(blocked[agent], frame.to_frenet(*xy)[0])
        self._stop_xy = {agent: frame.to_cartesian(rear, 0.0) for agent, rear in blocked.items()}
        self._yielding = frozenset(blocked)
        self.last_blocked = {k: round(v - sc.s0_m, 1) for k, v in blocked.items()}
        stop_s = min(blocked.values(), default=math.inf)
        self.last_stop_m = stop_s - sc.s0_m  # for inspection: the yield / stop point ahead [m]
        lat = self._lateral_quintic(frame, sc, target, obs.time_s)
        h = self.own.rollout_step_s
        per_state = int(round(self.own.knot_step_s / h))
        s, v = sc.s0_m, sc.v0_mps
        states = [
            BehaviorState(0.0, s, sc.d0_m, sc.theta0_rad, sc.kappa0_1pm, v, sc.a0_mps2, sc.lane0, "root")
        ]
        for i in range(1, int(round(p.horizon_s / h)) + 1):
            t = (i - 1) * h
            a = self._idm_accel(sc, bands, s, v, t, stop_s)
            v1 = v + a * h
            if v1 < 0.0:  # stops within the step, and stands
                ds, v1, a = (v * v / (-2.0 * a) if a < 0.0 else 0.0), 0.0, 0.0
            else:
                ds = v * h + 0.5 * a * h * h
            s, v = s + ds / _stretch(frame, s, lat(t)[0]), v1
            if i % per_state == 0:
                tk = i * h
                d, dd, ddd = lat(tk)
                f = _stretch(frame, s, d)
                lane = min(sc.bands, key=lambda o, s=s, d=d: abs(d - (band_centre(sc, o, s) or math.inf)))
                states.append(behavior_state(frame, tk, s, v / f, a / f, d, dd, ddd, lane, "idm"))
        return tuple(states)

    def _idm_accel(self, sc: Scene, bands: list[int], s: float, v: float, t: float, stop_s: float) -> float:
        v_d = self._vd_at(sc, s)
        gap = stop_s - s if stop_s < math.inf else math.inf
        acc = idm_accel(v, v_d, gap, 0.0, self._idm)
        j = min(int(round(t / sc.fine_dt_s)), sc.n_steps * sc.n_sub)
        for o in bands:  # every vehicle ahead, not only the nearest: two at about the same gap,
            for e in sc.occ[o][j]:  # one oncoming, made the nearest switch (and IDM jump)
                if e.kind == CONFLICT or e.agent in self._zoned or e.rear_nom_m < s:
                    continue
                v_l = e.v_nom_mps if e.kind == 0 else 0.0
                acc = min(acc, idm_accel(v, v_d, e.rear_nom_m - s, v_l, self._idm))
        return max(acc, self.params.idm_min_accel_mps2 if v > 0.0 else 0.0)

    def _vd_at(self, sc: Scene, s: float) -> float:
        i = int((s - sc.vd_s0) / sc.vd_ds)
        env = self._envelope
        return float(env[min(max(i, 0), len(env) - 1)])

    def _lateral_quintic(self, frame: FrenetFrame, sc: Scene, target: int, now_s: float):
        """d(t), d'(t), d''(t): from the ego's lateral state to the target band's centre."""
        kr = frame.metric_curvature(sc.s0_m)
        th, v0, a0 = sc.theta0_rad, sc.v0_mps, sc.a0_mps2
        sd0 = v0 * math.cos(th) / max(1.0 - kr * sc.d0_m, MIN_STRETCH)
        d0, dd0 = sc.d0_m, v0 * math.sin(th)
        ddd0 = a0 * math.sin(th) + v0 * math.cos(th) * (v0 * sc.kappa0_1pm - kr * sd0)
        c = band_centre(sc, target, sc.s0_m)
        d1 = d0 if c is None else c
        elapsed = now_s - self._lc_start_s if self._dir != 0 else 0.0
        duration = max(self.own.lane_change_duration_s - elapsed, 1.0)
        T, coef = settle_quintic(d0, dd0, ddd0, d1, duration, self.own.lateral_overshoot_m)

        def at(t: float) -> tuple[float, float, float]:
            if t >= T:
                return d1, 0.0, 0.0
            pw = np.array([t**k for k in range(6)])
            d = float(coef @ pw)
            dd = float(sum(k * coef[k] * t ** (k - 1) for k in range(1, 6)))
            ddd = float(sum(k * (k - 1) * coef[k] * t ** (k - 2) for k in range(2, 6)))
            return d, dd, ddd

        return at


def settle_quintic(
    d0: float, dd0: float, ddd0: float, d1: float, t_max: float, overshoot_m: float, t_min: float = 1.0
) -> tuple[float, np.ndarray]:
    """(T, coefficients) of the quintic d(t) from (d0, d', d'') to (d1, 0, 0): the longest T in
    t_max, t_max - 0.5 s, ... down to t_min whose d(t) stays within overshoot_m of the interval
    between d0 and d1, else the T of the smallest excursion. With a lateral speed towards the
    target (the ego's heading off the path, e.g. where the reference path switched lanes), the
    quintic over the full t_max swung past the target: a10kw_roundabout_2, 1.45 m left of the new
    path at 5 m/s towards it, d went to -2.8 m over 4 s and the ego left the road."""
    lo, hi = min(d0, d1) - overshoot_m, max(d0, d1) + overshoot_m
    best: tuple[float, float, np.ndarray] | None = None
    n = max(int(math.floor((t_max - t_min) / 0.5 + 1e-9)), 0)
    for T in [t_max - 0.5 * k for k in range(n + 1)] + ([t_min] if t_max - 0.5 * n > t_min + 1e-9 else []):
        coef = quintic_coefficients(d0, dd0, ddd0, d1, 0.0, 0.0, T)[0]
        ts = np.linspace(0.0, T, 41)
        d = np.polynomial.polynomial.polyval(ts, coef)
        excess = max(float(d.max()) - hi, lo - float(d.min()), 0.0)
        if excess <= 0.0:
            return T, coef
        if best is None or excess < best[0]:
            best = (excess, T, coef)
    assert best is not None
    return best[1], best[2]


def _max_path_heading(traj) -> float:
    """The largest heading of a sampled trajectory relative to the path [rad] (from its s and d
    samples; pi / 2 where it moves sideways only)."""
    ds, dd = np.diff(np.asarray(traj.s_m, dtype=float)), np.diff(np.asarray(traj.d_m, dtype=float))
    if len(ds) == 0:
        return 0.0
    return float(np.abs(np.arctan2(dd, np.maximum(ds, 0.0))).max())


def speed_envelope(vd: np.ndarray, ds: float, decel_mps2: float) -> np.ndarray:
    """The highest speed on the grid from which the desired speed vd can be kept ahead braking at
    decel_mps2: env[i] = min(vd[i], sqrt(env[i + 1]^2 + 2 decel ds)). IDM's desired speed: the
    pointwise curvature limit stepped from cell to cell, and IDM's free-road term (exponent 4)
    turned each step into a jump of the acceleration."""
    env = np.array(vd, dtype=float)
    step = 2.0 * decel_mps2 * ds
    for i in range(len(env) - 2, -1, -1):
        env[i] = min(env[i], math.sqrt(env[i + 1] * env[i + 1] + step))
    return env


def lane_end(sc: Scene, offset: int, s: float) -> float:
    """Where band `offset` ends ahead of s (the end of its segment at s when no other segment
    continues it within 1 m, before the path's end); inf if it goes on to the path's end."""
    segs = sc.bands.get(offset, [])
    end = None
    for k, seg in enumerate(segs):
        if seg[0] - 1.0 <= s <= seg[1]:
            end = seg[1]
            for nxt in segs[k + 1 :]:
                if nxt[0] > end + 1.0:
                    break
                end = max(end, nxt[1])
            break
    if end is None:
        return -math.inf
    return math.inf if end >= sc.frame.length - 1.0 else end


def _stretch(frame: FrenetFrame, s: float, d: float) -> float:
    """1 - kappa_r d (clamped): metres driven per metre of path s at lateral offset d."""
    return max(1.0 - frame.metric_curvature(s) * d, MIN_STRETCH)


def make(params: dict) -> IdmMobilPlanner:
    """Factory for `--planner planner.peers.idm_mobil:make` (params: IdmMobilParams' fields)."""
    return IdmMobilPlanner(None, IdmMobilParams(**params))
