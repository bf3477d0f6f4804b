"""What the peers share with the graph planner: its scene (planner.prediction: the worst-case and
nominal predictions, stop lines, conflict zones and lane ends as entries per lane band and fine
time), its trajectory generation (planner.trajectory) and its fallback (planner.fallback).

- `collides`: a sampled ego trajectory against the scene, with the rule the search applies to
  its edges (planner/search/edges.py): at every fine time the ego box [s - L - gap_rear,
  s + gap_front + gap_front_time v] must not overlap the worst case of any entry in a band the
  ego occupies (a band whose centre is closer than W/2 + lat_margin + 1 m); rear traffic counts
  only once ahead of the ego, except in a band the ego is entering.
- `neighbours`: the nominal leader and follower of the ego box in a band now (IDM, MOBIL).
- `blocked_ahead`: the first conflict zone or static obstacle ahead in a band that the ego,
  driving on freely, would meet while it is blocked (yield / stop there).
- `behavior_state`: a BehaviorState from Frenet rates (s, s', s'', d, d', d''), the inverse of
  planner.trajectory's boundary conditions, so a peer's states interpolate like the search's.
"""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Sequence

import numpy as np

from planner.fallback import fallback_trajectory, stop_distance
from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.jit import to_record
from planner.models.idm import idm_accel
from planner.occupancy import CONFLICT, STATIC, Entry
from planner.params import PlannerParams
from planner.prediction import Scene, build_scene
from planner.types import BehaviorState, CostTerms, Observation, PlanResult, search_stats

__all__ = [
    "ScenePeer",
    "band_centre",
    "behavior_state",
    "blocked_ahead",
    "collides",
    "fallback_result",
    "free_profile",
    "in_no_lane_change",
    "neighbours",
]


def band_centre(sc: Scene, offset: int, s: float) -> float | None:
    """d of the centre of band `offset` at s, None where the band does not exist."""
    seg = sc.band_at(offset, s)
    return None if seg is None else seg[2]


def in_no_lane_change(obs: Observation, s: float) -> bool:
    return any(a <= s <= b for a, b in obs.no_lane_change)


def _fine_index(sc: Scene, t: float) -> int:
    return int(round(t / sc.fine_dt_s))


def collides(
    sc: Scene, t: np.ndarray, s: np.ndarray, d: np.ndarray, v: np.ndarray, settled_m: float | None = None
) -> str | None:
    """The first collision of a sampled ego trajectory with the scene (module docstring), as
    "<agent> at t=..", "off the lanes at t=.." where the ego is in no band, or None. Samples are
    checked at the scene's fine times up to the end of the trajectory or the scene's horizon.
    settled_m: rear traffic is also skipped in a band whose centre the ego's centre is within
    settled_m of (a lane change into it has ended: as after the search's lane-change edge, the
    vehicles behind follow the ego there); None: only in the ego's own band."""
    p = sc.params
    L = sc.ego_length_m
    thr = 0.5 * sc.ego_width_m + p.lat_margin_m + 1.0
    n_fine = sc.n_steps * sc.n_sub + 1
    j_end = min(n_fine - 1, _fine_index(sc, float(t[-1])))
    c0 = band_centre(sc, sc.lane0, sc.s0_m)
    for j in range(1, j_end + 1):
        tj = j * sc.fine_dt_s
        sj, dj, vj = (float(np.interp(tj, t, x)) for x in (s, d, v))
        lo, hi = sj - L - p.gap_rear_m, sj + p.gap_front_m + p.gap_front_time_s * vj
        inside = False
        for o in sc.bands:
            c = band_centre(sc, o, sj)
            if c is None or abs(dj - c) >= thr:
                continue
            inside = True
            # rear traffic follows the ego in its own lane; in a lane it enters the ego must not cut in
            own = o == sc.lane0 and c0 is not None and abs(dj - c0) < 0.5 * _width(sc, o, sj)
            own = own or (settled_m is not None and abs(dj - c) < settled_m)
            hit = _first_overlap(sc.occ[o][j], sj, lo, hi, skip_rear=own)
            if hit is not None:
                return f"{hit.agent} at t={tj:.1f} s"
        if not inside:
            return f"off the lanes at t={tj:.1f} s"
    return None


def _width(sc: Scene, offset: int, s: float) -> float:
    seg = sc.band_at(offset, s)
    return 3.5 if seg is None else seg[3]


def _first_overlap(entries: Sequence[Entry], s: float, lo: float, hi: float, skip_rear: bool) -> Entry | None:
    """The entry whose worst case overlaps [lo, hi] (entries sorted by rear; checks._check)."""
    for e in entries:
        if e.rear_m >= s:
            return e if e.rear_m < hi else None
        if e.front_m > lo:
            if skip_rear and e.rear:
                continue
            return e
    return None


def neighbours(
    sc: Scene, offset: int, s: float
) -> tuple[tuple[float, float] | None, tuple[float, float] | None, bool]:
    """(leader, follower, overlap) of the ego box [s - L, s] in band `offset` now, from the
    nominal predictions: leader (gap ego front -> its rear [m], its speed), follower (gap its
    front -> ego rear, its speed), None if none; overlap: a vehicle beside the ego box. Conflict
    zones are not vehicles here (`blocked_ahead`); static obstacles lead at speed 0."""
    L = sc.ego_length_m
    lead = fol = None
    overlap = False
    for e in sc.occ[offset][0]:
        if e.kind == CONFLICT:
            continue
        if e.rear_nom_m >= s:
            g = e.rear_nom_m - s
            if lead is None or g < lead[0]:
                lead = (g, 0.0 if e.kind == STATIC else e.v_nom_mps)
        elif e.front_nom_m <= s - L:
            g = s - L - e.front_nom_m
            if e.kind != STATIC and (fol is None or g < fol[0]):
                fol = (g, e.v_nom_mps)
        else:
            overlap = True
    return lead, fol, overlap


def blocked_ahead(
    sc: Scene, offset: int, s_go: np.ndarray, keep: frozenset[str] = frozenset()
) -> dict[str, float]:
    """The conflict zones and static obstacles in band `offset` that block the ego: those it
    meets while they are blocked, driving the profile s_go (s at fine time j, from j = 0), and
    those of the agents in `keep` (it yielded to them before: it waits until their zone is clear
    instead of deciding again every cycle) while they are in the scene; agent -> the smallest rear
    of its entries. A zone whose rear the ego's front has passed is ignored (it is in it: go on)."""
    p = sc.params
    L = sc.ego_length_m
    s0 = float(s_go[0])
    out: dict[str, float] = {}
    lists = sc.occ[offset]
    for j in range(len(lists)):
        front = float(s_go[min(j, len(s_go) - 1)])
        for e in lists[j]:
            if e.kind not in (CONFLICT, STATIC) or e.rear_m < s0 + 0.5:
                continue
            meets = (
                j < len(s_go) and front + p.gap_front_m > e.rear_m and front - L - p.gap_rear_m < e.front_m
            )
            if meets or e.agent in keep:
                out[e.agent] = min(out.get(e.agent, math.inf), e.rear_m)
    return out


def free_profile(sc: Scene, v_desired: float, idm_params: object, n: int) -> np.ndarray:
    """s of the ego at fine times 0..n-1 accelerating freely with IDM (no leader)."""
    rec = to_record(idm_params)
    h = sc.fine_dt_s
    s, v = sc.s0_m, sc.v0_mps
    out = np.empty(n)
    for j in range(n):
        out[j] = s
        a = idm_accel(v, v_desired, math.inf, 0.0, rec)
        s += max(0.0, v * h + 0.5 * a * h * h)
        v = max(0.0, v + a * h)
    return out


def behavior_state(
    frame: FrenetFrame,
    t: float,
    s: float,
    sd: float,
    sdd: float,
    d: float,
    dd: float,
    ddd: float,
    lane: int,
    action: str,
) -> BehaviorState:
    """The BehaviorState whose boundary conditions in planner.trajectory are (s, s', s'', d, d',
    d''): u = s' (1 - kappa_r d), v = hypot(u, d'), theta = atan2(d', u), a = s'' (1 - kappa_r d)
    / cos(theta), kappa = ((d'' - a sin(theta)) / (v cos(theta)) + kappa_r s') / v."""
    kr = frame.metric_curvature(s)
    f = max(1.0 - kr * d, MIN_STRETCH)
    u = sd * f
    v = math.hypot(u, dd)
    th = math.atan2(dd, u) if v > 1e-6 else 0.0
    c, sn = math.cos(th), math.sin(th)
    a = sdd * f / c if abs(c) > 1e-6 else sdd
    kappa = ((ddd - a * sn) / (v * c) + kr * sd) / v if v > 0.3 and abs(c) > 1e-6 else kr / f
    return BehaviorState(t, s, d, th, kappa, v, a, lane, action)


def fallback_result(
    obs: Observation, frame: FrenetFrame, sc: Scene | None, reason: str, rt_ms: float, params: PlannerParams
) -> PlanResult:
    """The graph planner's fallback (planner.fallback: comfortable, else maximal braking in lane
    before the nearest obstacle ahead in the ego's band)."""
    r = fallback_trajectory(obs, frame, reason, stop_distance(sc), params.fallback)
    stats = search_stats(math.inf, CostTerms(), 0, 0, rt_ms, r.extras)
    return PlanResult(r.trajectory, fallback=True, reason=reason, stats=stats, behavior=r.behavior)


class ScenePeer:
    """A peer's planning cycle: the observation's Frenet frame and scene (the graph planner's
    predictions and constraints), then the subclass's `_plan(obs, frame, sc, t0)`. An exception
    never reaches the runner: it becomes the fallback, its traceback kept in `last_error`."""

    params: PlannerParams
    last_error: str | None = None

    def plan(self, obs: Observation) -> PlanResult:
        t0 = time.perf_counter()
        frame = sc = None
        try:
            frame = FrenetFrame(obs.reference_path)
            sc = build_scene(obs, frame, self.params)
            return self._plan(obs, frame, sc, t0)
        except Exception as exc:  # never raise into the runner
            self.last_error = traceback.format_exc()
            if frame is None:
                frame = FrenetFrame(obs.reference_path)
            reason = f"error: {type(exc).__name__}: {exc}"
            return fallback_result(obs, frame, sc, reason, (time.perf_counter() - t0) * 1e3, self.params)

    def _plan(self, obs: Observation, frame: FrenetFrame, sc: Scene, t0: float) -> PlanResult:
        raise NotImplementedError
