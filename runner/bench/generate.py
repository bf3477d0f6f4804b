"""A seeded generator of planning problems for `gbmp bench` (planner-only benchmark).

Seven categories, each a family of realistic single planning cycles:

    car_following   a leader in the ego lane at various gaps and speeds (platoons, followers)
    free_road       nothing ahead in the ego lane; ego below or at its desired speed
    overtake        a slow leader with a free lane to the left (2-3 lane road)
    merge           ego on an on-ramp whose lane ends beside main-road traffic, or ego on the
                    main road with an agent merging in from the ramp
    intersection    agents whose paths cross the ego path in a junction (ego_must_yield True/False)
    roundabout      ego approaching a roundabout entry, circulating agents (ego must yield)
    red_light       a red StopLine ahead, ego approaching or already stopped (maybe queued)

Geometry: every road is a heading-continuous chain of straights and arcs (`_Course`); paths are
sampled at 1 m vertex spacing, coordinates rounded to 1 mm (so the file stays small; the
serialisation is exact for the rounded values), lanes are 3.2 m wide. The reference path starts
15-30 m behind the ego and reaches past the 10 s horizon; agent paths start at the agent's front
bumper and are long enough for 10 s at their speed plus a margin. Initial states are collision
free (oriented boxes checked) and, where the ego follows someone, it can match the leader's speed
braking at <= 3 m/s^2.

Problem i of category c is drawn from `numpy.random.default_rng([seed, c, i])`, so a larger
`n_per_category` only appends problems.

    python -m runner.bench.generate --seed 0 --n-per-category 30 -o runner/bench/data/bench_problems.jsonl.gz

`record_problems` (`--record SCENARIO ...`) instead keeps the observations of closed-loop SUMO
runs (libsumo, imported only there):

    python -m runner.bench.generate --record a10kw_onramp_1 drt_onramp_1 a10kw_lanechange_1 drt_lanechange_1
        a10kw_roundabout_1 helsinki_roundabout_1 a10kw_junction_1 helsinki_junction_1 --every 2
        -o runner/bench/data/recorded_problems.jsonl.gz

(one command line; this wrote the committed recorded set, used with `gbmp bench --problems`;
appended on 2026-12-20: hl5x1.5s1-t64.2, helsinki_lanechange_5 x1.5 seed 1 at t = 64.2 s, the
cycle where h_all exceeded the cost-to-go on the outer side of a curve)
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from planner.models.idm import idm_acceleration
from planner.serialize import Problem, dump_problems
from planner.types import Agent, EgoState, JunctionInfo, LaneBand, Observation, Polyline, StopLine

__all__ = ["CATEGORIES", "DEFAULT_PATH", "generate_problems", "main"]

CATEGORIES = (
    "car_following",
    "free_road",
    "overtake",
    "merge",
    "intersection",
    "roundabout",
    "red_light",
)
DEFAULT_PATH = Path(__file__).resolve().parent / "data" / "bench_problems.jsonl.gz"

LANE_W = 3.2  # [m]
HORIZON = 10.0  # [s]
URBAN_LIMITS = (13.89, 16.67)  # [m/s] 50, 60 km/h
HIGHWAY_LIMITS = (22.22, 27.78, 33.33)  # [m/s] 80, 100, 120 km/h
V_MAX = 30.0  # [m/s] no speed above this anywhere
B_MATCH = 3.0  # [m/s^2] braking the ego may need to match a leader's speed
Rng = np.random.Generator


# ---------------------------------------------------------------- geometry


@dataclass(frozen=True)
class _Seg:
    length_m: float
    kappa_1pm: float  # > 0 turns left


class _Course:
    """A heading-continuous chain of straights and arcs from (x0, y0, h0); extended straight
    backwards before s = 0 and along the last segment after its end."""

    def __init__(self, x0: float, y0: float, h0: float, segs: Sequence[_Seg]) -> None:
        self.segs = tuple(segs)
        starts = [(0.0, x0, y0, h0)]
        for seg in self.segs[:-1]:
            s, x, y, h = starts[-1]
            xe, ye, he = self._advance(x, y, h, seg.kappa_1pm, np.array([seg.length_m]))
            starts.append((s + seg.length_m, float(xe[0]), float(ye[0]), float(he[0])))
        self.starts = starts
        self.length_m = starts[-1][0] + self.segs[-1].length_m

    @staticmethod
    def _advance(x: float, y: float, h: float, k: float, u: np.ndarray) -> tuple[np.ndarray, ...]:
        if abs(k) < 1e-12:
            return x + u * math.cos(h), y + u * math.sin(h), h + 0.0 * u
        he = h + k * u
        return x + (np.sin(he) - math.sin(h)) / k, y - (np.cos(he) - math.cos(h)) / k, he

    def pose(self, s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        x, y, h = np.empty_like(s), np.empty_like(s), np.empty_like(s)
        bounds = [st[0] for st in self.starts]
        idx = np.clip(np.searchsorted(bounds, s, side="right") - 1, 0, len(self.segs) - 1)
        for i, (s0, x0, y0, h0) in enumerate(self.starts):
            m = idx == i
            if not m.any():
                continue
            u = s[m] - s0
            k = self.segs[i].kappa_1pm
            if i == 0:  # before the start: straight backwards
                back = u < 0
                xs, ys, hs = self._advance(x0, y0, h0, k, np.maximum(u, 0.0))
                xs = np.where(back, x0 + u * math.cos(h0), xs)
                ys = np.where(back, y0 + u * math.sin(h0), ys)
                hs = np.where(back, h0, hs)
            else:
                xs, ys, hs = self._advance(x0, y0, h0, k, u)
            x[m], y[m], h[m] = xs, ys, hs
        return x, y, h

    def point(self, s: float, d: float = 0.0) -> tuple[float, float, float]:
        x, y, h = self.pose(s)
        return float(x[0] - d * math.sin(h[0])), float(y[0] + d * math.cos(h[0])), _wrap(float(h[0]))

    def polyline(self, s0: float, s1: float, d: float | Callable[[np.ndarray], np.ndarray] = 0.0) -> Polyline:
        """The line at lateral offset d (constant or a function of s) from s0 to s1, 1 m vertices."""
        s = np.arange(s0, s1, 1.0 if isinstance(d, float) and d == 0.0 else 0.25)
        s = np.append(s, s1) if s1 - s[-1] > 1e-6 else s
        x, y, h = self.pose(s)
        dd = d(s) if callable(d) else np.full_like(s, d)
        x, y = x - dd * np.sin(h), y + dd * np.cos(h)
        if not (isinstance(d, float) and d == 0.0):
            x, y = _resample(x, y, 1.0)
        return Polyline(x=np.round(x, 3), y=np.round(y, 3))


def _resample(x: np.ndarray, y: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    t = np.arange(0.0, cum[-1], step)
    t = np.append(t, cum[-1]) if cum[-1] - t[-1] > 1e-6 else t
    return np.interp(t, cum, x), np.interp(t, cum, y)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _box(x: float, y: float, h: float, length: float, width: float) -> np.ndarray:
    """Corners of a vehicle box whose front bumper centre is (x, y)."""
    c, s = math.cos(h), math.sin(h)
    fwd, left = np.array([c, s]), np.array([-s, c])
    front = np.array([x, y])
    return np.array(
        [
            front + left * width / 2,
            front - left * width / 2,
            front - fwd * length - left * width / 2,
            front - fwd * length + left * width / 2,
        ]
    )


def _overlap(a: np.ndarray, b: np.ndarray, margin: float = 0.5) -> bool:
    """Separating-axis test of two convex quadrilaterals grown by `margin` [m]."""
    for poly in (a, b):
        for i in range(4):
            e = poly[(i + 1) % 4] - poly[i]
            n = np.array([-e[1], e[0]]) / (np.hypot(*e) or 1.0)
            pa, pb = a @ n, b @ n
            if pa.max() + margin < pb.min() or pb.max() + margin < pa.min():
                return False
    return True


def _road(rng: Rng, total_m: float, urban: bool) -> _Course:
    """Straight (half the time) or straight-arc-straight with realistic radii."""
    x0, y0, h0 = (float(v) for v in np.round(rng.uniform([-500, -500, -math.pi], [500, 500, math.pi]), 3))
    if rng.random() < 0.5:
        return _Course(x0, y0, h0, [_Seg(total_m + 200.0, 0.0)])
    radius = rng.uniform(40.0, 250.0) if urban else rng.uniform(200.0, 900.0)
    lead = rng.uniform(0.0, 60.0)
    arc = rng.uniform(0.2, 0.8) * total_m
    arc = min(arc, 0.6 * math.pi * radius)  # at most a ~110 degree bend
    sign = rng.choice([-1.0, 1.0])
    return _Course(x0, y0, h0, [_Seg(lead, 0.0), _Seg(arc, sign / radius), _Seg(total_m + 200.0, 0.0)])


# ---------------------------------------------------------------- scene building


class _Scene:
    """Accumulates agents of one problem and checks they do not overlap anything."""

    def __init__(self, rng: Rng, ego_box: np.ndarray) -> None:
        self.rng = rng
        self.boxes = [ego_box]
        self.agents: list[Agent] = []

    def vehicle_size(self, truck_p: float = 0.1) -> tuple[float, float]:
        if self.rng.random() < truck_p:
            return round(float(self.rng.uniform(10.0, 16.0)), 2), 2.5
        return round(float(self.rng.uniform(4.2, 5.0)), 2), round(float(self.rng.uniform(1.7, 2.0)), 2)

    def add(
        self,
        path: Polyline,
        heading: float,
        v: float,
        a: float,
        size: tuple[float, float],
        must_yield: bool = False,
        lane_id: str = "",
    ) -> bool:
        """Add an agent at the start of `path`; False (nothing added) if it would overlap."""
        x, y = float(path.x[0]), float(path.y[0])
        box = _box(x, y, heading, *size)
        if any(_overlap(box, b) for b in self.boxes):
            return False
        self.boxes.append(box)
        v = float(np.clip(v, 0.0, V_MAX))
        a = 0.0 if v == 0.0 else a
        self.agents.append(
            Agent(
                id=f"veh{len(self.agents)}",
                x_m=x,
                y_m=y,
                heading_rad=heading,
                v_mps=round(v, 3),
                a_mps2=round(a, 3),
                length_m=size[0],
                width_m=size[1],
                path=path,
                ego_must_yield=must_yield,
                lane_id=lane_id,
            )
        )
        return True


def _agent_path_len(v: float) -> float:
    return v * HORIZON + 0.5 * 1.0 * HORIZON**2 + 40.0  # 10 s at +1 m/s^2 plus a margin


def _on_course(
    sc: _Scene,
    course: _Course,
    s: float,
    d: float | Callable[[np.ndarray], np.ndarray],
    v: float,
    a: float,
    size: tuple[float, float] | None = None,
    must_yield: bool = False,
    lane_id: str = "",
) -> bool:
    """An agent with its front bumper at s on `course`, driving along it at lateral offset d."""
    path = course.polyline(s, s + _agent_path_len(v), d)
    dx, dy = float(path.x[1] - path.x[0]), float(path.y[1] - path.y[0])
    return sc.add(path, math.atan2(dy, dx), v, a, size or sc.vehicle_size(), must_yield, lane_id)


def _lane_traffic(
    sc: _Scene,
    course: _Course,
    offset: int,
    s_lo: float,
    s_hi: float,
    v_lo: float,
    v_hi: float,
    n: int,
    lane_id: str,
    must_yield: bool = False,
) -> None:
    """Up to n vehicles in the lane at `offset`, placed front to back with realistic gaps."""
    rng = sc.rng
    s = rng.uniform(s_lo, s_hi)
    v_stream = rng.uniform(v_lo, v_hi)
    for _ in range(n):
        if s < s_lo:
            break
        size = sc.vehicle_size()
        v = float(np.clip(v_stream + rng.uniform(-1.5, 1.5), 0.0, v_hi))
        _on_course(sc, course, s, offset * LANE_W, v, float(rng.uniform(-1, 1)), size, must_yield, lane_id)
        s -= size[0] + 2.0 + v * rng.uniform(0.8, 2.5) + rng.uniform(0.0, 30.0)


def _follow_gap(rng: Rng, v_e: float, v_l: float, a_l: float = 0.0) -> float:
    """A bumper gap at which following is realistic and feasible (braking <= B_MATCH)."""
    need = 2.5 + max(0.0, v_e**2 - v_l**2) / (2.0 * B_MATCH) + (max(0.0, -a_l) * 2.0 if v_l > 0 else 0.0)
    if rng.random() < 0.25:
        gap = rng.uniform(40.0, 120.0)
    else:
        gap = 2.0 + v_e * rng.uniform(0.8, 3.0)
    return float(max(gap, need) + rng.uniform(0.0, 1.0))


def _bands(offsets: Sequence[int], s_end: float, ids: str = "lane") -> tuple[LaneBand, ...]:
    return tuple(LaneBand(o, 0.0, round(s_end, 3), o * LANE_W, LANE_W, True, f"{ids}_{o}") for o in offsets)


def _speeds(rng: Rng, urban: bool) -> tuple[float, float]:
    limit = float(rng.choice(URBAN_LIMITS if urban else HIGHWAY_LIMITS))
    desired = float(np.clip(limit * rng.uniform(0.8, 1.0), 8.0, 30.0))
    return round(desired, 2), limit


@dataclass(frozen=True)
class _Ego:
    course: _Course
    s_m: float
    v_mps: float
    a_mps2: float
    ahead_m: float  # reference path length ahead of the ego


def _observation(
    rng: Rng,
    ego: _Ego,
    lanes: tuple[LaneBand, ...],
    agents: Sequence[Agent],
    desired: float,
    limit: float,
    stop_lines: tuple[StopLine, ...] = (),
    junctions: tuple[JunctionInfo, ...] = (),
) -> Observation:
    ref = ego.course.polyline(0.0, ego.s_m + ego.ahead_m)
    x, y, h = ego.course.point(ego.s_m)
    return Observation(
        time_s=round(float(rng.uniform(0.0, 120.0)), 1),
        ego=EgoState(
            x_m=round(x, 3),
            y_m=round(y, 3),
            heading_rad=h,
            v_mps=round(min(ego.v_mps, V_MAX), 3),
            a_mps2=round(ego.a_mps2, 3),
        ),
        reference_path=ref,
        lanes=lanes,
        agents=tuple(agents),
        desired_speed_mps=desired,
        speed_limit_mps=limit,
        stop_lines=stop_lines,
        junctions=junctions,
    )


def _ego_box(ego: _Ego) -> np.ndarray:
    x, y, h = ego.course.point(ego.s_m)
    return _box(x, y, h, 5.0, 1.8)


def _ahead(v_max: float) -> float:
    return float(max(250.0, v_max * HORIZON * 1.2 + 120.0))


def _ego_a(
    rng: Rng, v: float, v_desired: float, gap_m: float = math.inf, v_leader: float | None = None
) -> float:
    """What a human-like driver would be doing now: IDM towards the leader / stop point, +-0.4."""
    a = idm_acceleration(v, v_desired, gap_m, v_leader) + float(rng.uniform(-0.4, 0.4))
    a = float(np.clip(a, -2.5, 1.0))
    return max(a, 0.0) if v == 0.0 else a


def _follower(sc: _Scene, course: _Course, s_e: float, v_e: float, limit: float, lane_id: str) -> None:
    """A vehicle behind the ego in its lane, keeping a plausible headway (SUMO-like)."""
    rng = sc.rng
    v_f = float(np.clip(v_e + rng.uniform(-3.0, 1.0), 0.0, limit))
    gap = 2.5 + v_f * float(rng.uniform(1.0, 2.5)) + float(rng.uniform(0.0, 10.0))
    _on_course(sc, course, s_e - 5.0 - gap, 0.0, v_f, float(rng.uniform(-0.5, 0.3)), lane_id=lane_id)


# ---------------------------------------------------------------- categories


def _car_following(rng: Rng) -> tuple[str, Observation]:
    urban = rng.random() < 0.5
    desired, limit = _speeds(rng, urban)
    v_l = float(rng.uniform(0.0, desired)) if rng.random() > 0.1 else 0.0
    v_e = float(np.clip(v_l + rng.uniform(-5.0, 8.0), 0.0, limit))
    a_l = 0.0 if v_l == 0.0 else float(rng.uniform(-1.0, 1.0))
    gap = _follow_gap(rng, v_e, v_l, a_l)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    ahead = _ahead(max(v_e, v_l, desired))
    ego = _Ego(_road(rng, s_e + ahead + 200.0, urban), s_e, v_e, _ego_a(rng, v_e, desired, gap, v_l), ahead)
    sc = _Scene(rng, _ego_box(ego))
    size = sc.vehicle_size(0.15)
    s_l = s_e + gap + size[0]
    _on_course(sc, ego.course, s_l, 0.0, v_l, a_l, size, lane_id="lane_0")
    extra = []
    if rng.random() < 0.3:  # a platoon: someone ahead of the leader
        v2 = float(np.clip(v_l + rng.uniform(-2.0, 2.0), 0.0, limit))
        s2 = s_l + _follow_gap(rng, v_l, v2) + 5.0
        _on_course(sc, ego.course, s2, 0.0, v2, float(rng.uniform(-1, 1)), lane_id="lane_0")
        extra.append("platoon")
    if rng.random() < 0.4:
        _follower(sc, ego.course, s_e, v_e, limit, "lane_0")
        extra.append("follower")
    offsets = [0]
    if rng.random() < 0.4:
        offsets.append(1)
        _lane_traffic(
            sc,
            ego.course,
            1,
            s_e - 40.0,
            s_e + 60.0,
            max(0.0, v_l - 3.0),
            max(v_l + 3.0, 5.0),
            int(rng.integers(1, 4)),
            "lane_1",
        )
        extra.append("left lane busy")
    desc = f"leader {gap:.1f} m ahead at {v_l:.1f} m/s, ego {v_e:.1f} m/s, desired {desired:.1f} m/s" + (
        f" ({', '.join(extra)})" if extra else ""
    )
    return desc, _observation(rng, ego, _bands(offsets, s_e + ahead), sc.agents, desired, limit)


def _free_road(rng: Rng) -> tuple[str, Observation]:
    urban = rng.random() < 0.4
    desired, limit = _speeds(rng, urban)
    at_desired = rng.random() < 0.4
    if at_desired:
        v_e = float(np.clip(desired + rng.uniform(-0.3, 0.3), 0.0, limit))
    else:
        v_e = 0.0 if rng.random() < 0.1 else float(rng.uniform(0.0, 0.95) * desired)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    ahead = _ahead(max(v_e, desired))
    ego = _Ego(_road(rng, s_e + ahead + 200.0, urban), s_e, v_e, _ego_a(rng, v_e, desired), ahead)
    sc = _Scene(rng, _ego_box(ego))
    n_lanes = int(rng.integers(1, 4))
    offsets = list(range(n_lanes)) if rng.random() < 0.7 else list(range(-(n_lanes - 1), 1))
    extra = []
    if rng.random() < 0.3:
        _follower(sc, ego.course, s_e, v_e, limit, "lane_0")
        extra.append("follower")
    for o in offsets:
        if o != 0 and rng.random() < 0.5:
            _lane_traffic(
                sc,
                ego.course,
                o,
                s_e - 50.0,
                s_e + 80.0,
                0.5 * desired,
                limit,
                int(rng.integers(1, 4)),
                f"lane_{o}",
            )
            extra.append(f"traffic in lane {o:+d}")
    desc = (
        f"free road, {n_lanes} lane(s), ego {v_e:.1f} m/s "
        f"({'at' if at_desired else 'below'} desired {desired:.1f} m/s)"
        + (f", {', '.join(extra)}" if extra else "")
    )
    return desc, _observation(rng, ego, _bands(offsets, s_e + ahead), sc.agents, desired, limit)


def _overtake(rng: Rng) -> tuple[str, Observation]:
    urban = rng.random() < 0.25
    desired, limit = _speeds(rng, urban)
    v_l = float(desired * rng.uniform(0.3, 0.7))
    v_e = float(np.clip(v_l + rng.uniform(0.0, 0.4 * desired), 0.0, limit))
    a_l = float(rng.uniform(-0.5, 0.5))
    gap = _follow_gap(rng, v_e, v_l, a_l)
    gap = min(gap, 90.0)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    ahead = _ahead(max(v_e, desired))
    ego = _Ego(_road(rng, s_e + ahead + 200.0, urban), s_e, v_e, _ego_a(rng, v_e, desired, gap, v_l), ahead)
    sc = _Scene(rng, _ego_box(ego))
    offsets = [[0, 1], [0, 1, 2], [-1, 0, 1]][int(rng.integers(0, 3))]
    size = sc.vehicle_size(0.3)
    _on_course(sc, ego.course, s_e + gap + size[0], 0.0, v_l, a_l, size, lane_id="lane_0")
    extra = []
    r = rng.random()
    if r < 0.3:  # someone far behind in the left lane, not faster than the ego by much
        _on_course(
            sc,
            ego.course,
            s_e - rng.uniform(60.0, 120.0),
            LANE_W,
            float(np.clip(v_e + rng.uniform(-2, 3), 0, limit)),
            float(rng.uniform(-1, 1)),
            lane_id="lane_1",
        )
        extra.append("left lane: vehicle far behind")
    elif r < 0.55:  # someone far ahead in the left lane, faster
        _on_course(
            sc,
            ego.course,
            s_e + rng.uniform(100.0, 160.0),
            LANE_W,
            float(np.clip(desired + rng.uniform(-1, 2), 0, limit)),
            float(rng.uniform(-1, 1)),
            lane_id="lane_1",
        )
        extra.append("left lane: vehicle far ahead")
    if -1 in offsets and rng.random() < 0.6:
        _lane_traffic(
            sc,
            ego.course,
            -1,
            s_e - 30.0,
            s_e + 60.0,
            0.5 * v_l,
            v_l + 2.0,
            int(rng.integers(1, 3)),
            "lane_-1",
        )
        extra.append("right lane busy")
    if 2 in offsets and rng.random() < 0.5:
        _lane_traffic(
            sc, ego.course, 2, s_e - 60.0, s_e + 80.0, desired, limit, int(rng.integers(1, 3)), "lane_2"
        )
        extra.append("lane +2 busy")
    desc = (
        f"slow leader {gap:.1f} m ahead at {v_l:.1f} m/s, ego {v_e:.1f} m/s, desired {desired:.1f} m/s, "
        f"lanes {offsets}, left lane free" + (f" ({', '.join(extra)})" if extra else "")
    )
    return desc, _observation(rng, ego, _bands(offsets, s_e + ahead), sc.agents, desired, limit)


def _merge(rng: Rng) -> tuple[str, Observation]:
    desired, limit = _speeds(rng, urban=False)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    ahead = _ahead(desired)
    if rng.random() < 0.6:  # ego on the ramp, its lane ends; main road to its left
        v_e = float(rng.uniform(8.0, min(25.0, limit)))
        ramp_leader = rng.random() < 0.2
        v_r = float(np.clip(v_e + rng.uniform(-4, 2), 0, limit))
        gap_r = _follow_gap(rng, v_e, v_r) if ramp_leader else math.inf
        ego = _Ego(
            _road(rng, s_e + ahead + 200.0, urban=False),
            s_e,
            v_e,
            _ego_a(rng, v_e, desired, gap_r, v_r if ramp_leader else None),
            ahead,
        )
        sc = _Scene(rng, _ego_box(ego))
        # acceleration lanes are 150-300 m; never shorter than a comfortable stop (2 m/s^2) + 20 m
        ramp_end = s_e + max(float(rng.uniform(60.0, 250.0)), v_e**2 / (2 * 2.0) + 20.0)
        main_start = max(0.0, s_e + float(rng.uniform(-20.0, 20.0)))
        lanes = [
            LaneBand(0, 0.0, round(ramp_end, 3), 0.0, LANE_W, False, "ramp_0"),
            LaneBand(1, round(main_start, 3), round(s_e + ahead, 3), LANE_W, LANE_W, True, "main_0"),
        ]
        if rng.random() < 0.4:
            lanes.append(
                LaneBand(2, round(main_start, 3), round(s_e + ahead, 3), 2 * LANE_W, LANE_W, True, "main_1")
            )
        congested = rng.random() < 0.2
        v_lo, v_hi = (5.0, 15.0) if congested else (0.6 * limit, limit)
        n_main = int(rng.integers(0, 5))
        _lane_traffic(
            sc, ego.course, 1, s_e - 80.0, s_e + 120.0, v_lo, v_hi, n_main, "main_0", must_yield=True
        )
        if len(lanes) == 3:
            _lane_traffic(
                sc,
                ego.course,
                2,
                s_e - 80.0,
                s_e + 120.0,
                v_lo,
                v_hi,
                int(rng.integers(0, 3)),
                "main_1",
                must_yield=True,
            )
        if ramp_leader:  # a vehicle ahead on the ramp
            _on_course(
                sc, ego.course, s_e + gap_r + 5.0, 0.0, v_r, float(rng.uniform(-1, 1)), lane_id="ramp_0"
            )
        desc = (
            f"ego on on-ramp at {v_e:.1f} m/s, lane ends {ramp_end - s_e:.0f} m ahead, main lane from "
            f"s={main_start:.0f} m, {len(sc.agents)} agents{' (congested)' if congested else ''}"
        )
    else:  # ego on the main road, an agent merges in from the ramp on the right
        v_e = float(rng.uniform(0.6, 1.0) * desired)
        main_leader = rng.random() < 0.5
        v_l = float(np.clip(v_e + rng.uniform(-5, 2), 0, limit))
        gap_l = _follow_gap(rng, v_e, v_l) if main_leader else math.inf
        ego = _Ego(
            _road(rng, s_e + ahead + 200.0, urban=False),
            s_e,
            v_e,
            _ego_a(rng, v_e, desired, gap_l, v_l if main_leader else None),
            ahead,
        )
        sc = _Scene(rng, _ego_box(ego))
        ramp_end = s_e + float(rng.uniform(60.0, 180.0))
        lanes = [
            LaneBand(0, 0.0, round(s_e + ahead, 3), 0.0, LANE_W, True, "main_0"),
            LaneBand(-1, 0.0, round(ramp_end, 3), -LANE_W, LANE_W, False, "ramp_0"),
        ]
        if rng.random() < 0.5:
            lanes.append(LaneBand(1, 0.0, round(s_e + ahead, 3), LANE_W, LANE_W, True, "main_1"))
        v_m = float(rng.uniform(8.0, min(22.0, limit)))
        if rng.random() < 0.5:  # ahead of the ego, far enough to merge in front of it
            gap_m = 3.0 + 0.8 * v_e + max(0.0, v_e**2 - v_m**2) / (2.0 * 2.5) + float(rng.uniform(0.0, 20.0))
            s_m = s_e + gap_m + 4.6
        else:  # behind the ego (its front beside or behind the ego's rear)
            s_m = s_e - 5.0 - float(rng.uniform(0.0, 25.0))
            v_m = min(v_m, v_e + 2.0)
        lc_end = ramp_end - float(rng.uniform(5.0, 20.0))
        lc_start = max(s_m + 5.0, lc_end - float(rng.uniform(30.0, 60.0)))
        lc_end = max(lc_end, lc_start + 20.0)

        def offset(s: np.ndarray, a: float = lc_start, b: float = lc_end) -> np.ndarray:
            u = np.clip((s - a) / (b - a), 0.0, 1.0)
            return -LANE_W * (1.0 - (3 * u**2 - 2 * u**3))

        _on_course(
            sc,
            ego.course,
            s_m,
            offset,
            v_m,
            float(rng.uniform(-0.5, 1.0)),
            must_yield=False,
            lane_id="ramp_0",
        )
        if main_leader:
            _on_course(
                sc, ego.course, s_e + gap_l + 5.0, 0.0, v_l, float(rng.uniform(-1, 1)), lane_id="main_0"
            )
        if len(lanes) == 3 and rng.random() < 0.5:
            _lane_traffic(sc, ego.course, 1, s_e - 40.0, s_e + 60.0, 0.6 * limit, limit, 2, "main_1")
        desc = (
            f"ego on main road at {v_e:.1f} m/s, agent merging from the ramp {s_m - s_e:+.0f} m at "
            f"{v_m:.1f} m/s (ramp ends {ramp_end - s_e:.0f} m ahead)"
        )
    return desc, _observation(rng, ego, tuple(lanes), sc.agents, desired, limit)


def _crossing_agents(
    sc: _Scene,
    ego: _Ego,
    s_c: float,
    t_arrive: float,
    n: int,
    must_yield: bool,
    v_lo: float,
    v_hi: float,
    direction: float,
    tag: str,
) -> int:
    """Agents driving straight across the ego path at s_c (direction +-pi/2 relative to it),
    timed to reach the conflict point around t_arrive; returns how many were placed."""
    rng = sc.rng
    xc, yc, hc = ego.course.point(s_c)
    h = hc + direction
    v = float(rng.uniform(v_lo, v_hi))
    t = max(0.5, t_arrive + float(rng.uniform(-3.0, 3.0)))
    dist = max(6.0, v * t)
    placed = 0
    for _ in range(n):
        line = _Course(xc - dist * math.cos(h), yc - dist * math.sin(h), h, [_Seg(dist + 400.0, 0.0)])
        a = float(rng.uniform(-1.5, 0.0)) if not must_yield else float(rng.uniform(-1.0, 1.0))
        placed += _on_course(sc, line, 0.0, 0.0, v, a, must_yield=must_yield, lane_id=f"{tag}_0")
        dist += 6.0 + 2.0 + v * float(rng.uniform(1.0, 2.5))
    return placed


def _intersection(rng: Rng) -> tuple[str, Observation]:
    desired, limit = _speeds(rng, urban=True)
    desired = round(float(rng.uniform(8.0, limit)), 2)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    v_e = float(rng.uniform(3.0, desired))
    s_in = s_e + float(rng.uniform(15.0, 80.0))
    move = str(rng.choice(["straight", "straight", "straight", "left", "right"]))
    x0, y0, h0 = (float(v) for v in np.round(rng.uniform([-500, -500, -math.pi], [500, 500, math.pi]), 3))
    ahead = _ahead(desired)
    if move == "straight":
        width = float(rng.uniform(14.0, 24.0))
        segs = [_Seg(s_in, 0.0), _Seg(width, 0.0), _Seg(ahead + 200.0, 0.0)]
    else:
        r = float(rng.uniform(11.0, 18.0)) if move == "left" else float(rng.uniform(7.0, 12.0))
        width = r * math.pi / 2
        # a driver about to turn is slow enough to reach the turn speed (2 m/s^2 lateral) at 1.5 m/s^2
        v_e = min(v_e, math.sqrt(2.0 * r + 2 * 1.5 * (s_in - s_e)) - 1.0)
        segs = [_Seg(s_in, 0.0), _Seg(width, (1.0 if move == "left" else -1.0) / r), _Seg(ahead + 200.0, 0.0)]
    course = _Course(x0, y0, h0, segs)
    leader = rng.random() < 0.2
    v_l = float(np.clip(v_e + rng.uniform(-3, 3), 0, limit))
    gap = _follow_gap(rng, v_e, v_l) if leader else math.inf
    ego = _Ego(course, s_e, v_e, _ego_a(rng, v_e, desired, gap, v_l if leader else None), ahead)
    s_out = s_in + width
    must_yield = bool(rng.random() < 0.5)
    sc = _Scene(rng, _ego_box(ego))
    s_c = s_in + float(rng.uniform(0.25, 0.75)) * width
    t_e = (s_c - s_e) / max(v_e, 3.0)
    n = _crossing_agents(
        sc,
        ego,
        s_c,
        t_e,
        int(rng.integers(1, 4)),
        must_yield,
        5.0,
        limit,
        float(rng.choice([math.pi / 2, -math.pi / 2])),
        "cross",
    )
    if move == "left" and rng.random() < 0.6:  # oncoming straight traffic in the opposite lane
        xa, ya, ha = course.point(s_in + 40.0, LANE_W)  # 40 m beyond the junction entry, opposite lane
        v_o = float(rng.uniform(6.0, limit))
        back = ha + math.pi
        line = _Course(xa, ya, back, [_Seg(800.0, 0.0)])
        s0 = 40.0 - v_o * max(0.5, t_e + float(rng.uniform(-2.0, 2.0)))  # reaches the entry line around t_e
        n += _on_course(
            sc, line, max(0.0, s0), 0.0, v_o, float(rng.uniform(-1, 1)), must_yield=True, lane_id="oncoming_0"
        )
    if leader:
        _on_course(sc, course, s_e + gap + 5.0, 0.0, v_l, float(rng.uniform(-1, 1)), lane_id="lane_0")
    junction = JunctionInfo(round(s_in, 3), round(s_out, 3), not must_yield, "priority")
    desc = (
        f"intersection {s_in - s_e:.0f} m ahead, ego goes {move} at {v_e:.1f} m/s, {n} crossing agent(s), "
        f"ego {'must yield' if must_yield else 'has priority'}"
    )
    return desc, _observation(
        rng, ego, _bands([0], s_e + ahead), sc.agents, desired, limit, junctions=(junction,)
    )


def _roundabout(rng: Rng) -> tuple[str, Observation]:
    limit = 13.89
    desired = round(float(rng.uniform(8.0, limit)), 2)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    v_e = float(rng.uniform(2.0, 12.0))
    approach = s_e + float(rng.uniform(15.0, 60.0))
    r_in, th_in = float(rng.uniform(10.0, 20.0)), float(rng.uniform(0.5, 0.9))
    r_c, phi = float(rng.uniform(12.0, 25.0)), float(rng.uniform(1.0, 4.7))
    r_out, th_out = float(rng.uniform(12.0, 20.0)), float(rng.uniform(0.5, 0.9))
    ahead = _ahead(desired)
    x0, y0, h0 = (float(v) for v in np.round(rng.uniform([-500, -500, -math.pi], [500, 500, math.pi]), 3))
    course = _Course(
        x0,
        y0,
        h0,
        [
            _Seg(approach, 0.0),
            _Seg(r_in * th_in, -1.0 / r_in),
            _Seg(r_c * phi, 1.0 / r_c),
            _Seg(r_out * th_out, -1.0 / r_out),
            _Seg(ahead + 200.0, 0.0),
        ],
    )
    s_ring_in = approach + r_in * th_in
    s_ring_out = s_ring_in + r_c * phi
    xr, yr, hr = course.point(s_ring_in)
    cx, cy = xr - r_c * math.sin(hr), yr + r_c * math.cos(hr)
    alpha_in = math.atan2(yr - cy, xr - cx)
    ego = _Ego(course, s_e, v_e, float(np.clip(_ego_a(rng, v_e, desired), -1.5, 0.5)), ahead)
    sc = _Scene(rng, _ego_box(ego))

    def circulating(alpha: float, v: float, exit_after: float) -> bool:
        ring = _Course(
            cx + r_c * math.cos(alpha),
            cy + r_c * math.sin(alpha),
            alpha + math.pi / 2,
            [_Seg(r_c * exit_after, 1.0 / r_c), _Seg(15.0 * 0.7, -1.0 / 15.0), _Seg(600.0, 0.0)],
        )
        return _on_course(
            sc,
            ring,
            0.0,
            0.0,
            v,
            float(rng.uniform(-1, 1)),
            sc.vehicle_size(0.03),
            must_yield=True,
            lane_id="ring_0",
        )

    n_up = int(rng.integers(1, 4))
    alpha = alpha_in - float(rng.uniform(0.3, 1.5))
    placed = 0
    for _ in range(n_up):  # upstream of the entry: they pass it before exiting
        v = float(rng.uniform(4.0, 10.0))
        placed += circulating(alpha, v, (alpha_in - alpha) + float(rng.uniform(0.5, 3.0)))
        alpha -= (8.0 + v * float(rng.uniform(0.8, 2.0))) / r_c
    if rng.random() < 0.3:  # one already past the entry, ahead of the ego in the ring
        placed += circulating(
            alpha_in + float(rng.uniform(0.4, 1.5)),
            float(rng.uniform(4.0, 10.0)),
            float(rng.uniform(0.5, 3.0)),
        )
    junction = JunctionInfo(round(s_ring_in, 3), round(s_ring_out, 3), False, "roundabout")
    desc = (
        f"roundabout entry {s_ring_in - s_e:.0f} m ahead (ring radius {r_c:.0f} m, ego drives "
        f"{math.degrees(phi):.0f} deg), ego {v_e:.1f} m/s, {placed} circulating agent(s), ego must yield"
    )
    return desc, _observation(
        rng, ego, _bands([0], s_e + ahead), sc.agents, desired, limit, junctions=(junction,)
    )


def _red_light(rng: Rng) -> tuple[str, Observation]:
    desired, limit = _speeds(rng, urban=True)
    desired = round(float(rng.uniform(8.0, limit)), 2)
    s_e = round(float(rng.uniform(15.0, 30.0)), 1)
    stopped = rng.random() < 0.4
    n_queue = int(rng.choice([0, 0, 1, 2, 3]))
    v_e = 0.0 if stopped else float(rng.uniform(3.0, min(16.0, limit)))
    # the queue, front to back, from the stop line; then the ego behind it
    sizes = [(round(float(rng.uniform(4.2, 5.0)), 2), 1.8) for _ in range(n_queue)]
    fronts, s = [], 0.0
    for length, _ in sizes:
        s -= float(rng.uniform(0.5, 1.5)) if not fronts else float(rng.uniform(1.5, 3.0))
        fronts.append(s)
        s -= length
    if stopped:
        # SUMO stops about 1 m before the line and minGap 2.5 m behind a stopped leader
        gap_to_stop = float(rng.uniform(1.5, 5.0)) if n_queue == 0 else float(rng.uniform(2.5, 4.0))
    else:
        gap_to_stop = max(v_e**2 / (2 * 2.0) + 3.0, float(rng.uniform(10.0, 120.0)))
    d_stop = -s + gap_to_stop  # ego front bumper to stop line
    s_line = s_e + d_stop
    ahead = _ahead(desired)
    course = _road(rng, s_e + ahead + 200.0, urban=True)
    ego = _Ego(course, s_e, v_e, 0.0 if stopped else _ego_a(rng, v_e, desired, gap_to_stop, 0.0), ahead)
    sc = _Scene(rng, _ego_box(ego))
    for f, size in zip(fronts, sizes, strict=True):
        _on_course(sc, course, s_line + f, 0.0, 0.0, 0.0, size, lane_id="lane_0")
    s_out = s_line + float(rng.uniform(15.0, 25.0))
    n_cross = 0
    if rng.random() < 0.3:  # cross traffic with green through the junction
        n_cross = _crossing_agents(
            sc,
            ego,
            (s_line + s_out) / 2,
            float(rng.uniform(0.0, 4.0)),
            int(rng.integers(1, 3)),
            True,
            6.0,
            limit,
            float(rng.choice([math.pi / 2, -math.pi / 2])),
            "cross",
        )
    stop = StopLine(round(s_line, 3), "r", "traffic_light")
    junction = JunctionInfo(round(s_line + 0.5, 3), round(s_out, 3), False, "traffic_light")
    state = "stopped" if stopped else f"approaching at {v_e:.1f} m/s"
    desc = (
        f"red light {d_stop:.1f} m ahead, ego {state}, {n_queue} queued vehicle(s), "
        f"{n_cross} crossing agent(s)"
    )
    return desc, _observation(
        rng,
        ego,
        _bands([0], s_e + ahead),
        sc.agents,
        desired,
        limit,
        stop_lines=(stop,),
        junctions=(junction,),
    )


_MAKERS: dict[str, Callable[[Rng], tuple[str, Observation]]] = {
    "car_following": _car_following,
    "free_road": _free_road,
    "overtake": _overtake,
    "merge": _merge,
    "intersection": _intersection,
    "roundabout": _roundabout,
    "red_light": _red_light,
}


def generate_problems(
    seed: int, n_per_category: int, categories: Sequence[str] = CATEGORIES
) -> list[Problem]:
    """`n_per_category` problems of each category, deterministic in `seed`."""
    unknown = [c for c in categories if c not in _MAKERS]
    if unknown:
        raise ValueError(f"unknown categories {unknown}, expected some of {list(CATEGORIES)}")
    out = []
    for c in categories:
        ci = CATEGORIES.index(c)
        for i in range(n_per_category):
            desc, obs = _MAKERS[c](np.random.default_rng([seed, ci, i]))
            out.append(Problem(id=f"{c}-{i:03d}", category=c, description=desc, observation=obs))
    return out


class _Recorder:
    """Wraps a planner and keeps the observations of planning cycles at least `every_s` apart."""

    def __init__(self, planner: Any, every_s: float) -> None:
        self.planner = planner
        self.name = getattr(planner, "name", "recorder")
        self.every_s = every_s
        self.observations: list[Observation] = []
        self._last = -math.inf

    def plan(self, obs: Observation) -> Any:
        if obs.time_s - self._last >= self.every_s - 1e-9:
            self.observations.append(obs)
            self._last = obs.time_s
        return self.planner.plan(obs)


def record_problems(
    scenarios: Sequence[str | Path], seed: int | None = None, variant: str = "proposed", every_s: float = 2.0
) -> list[Problem]:
    """Planning problems recorded from closed-loop SUMO runs (the observations the runner builds).

    Each scenario (folder, scenario.toml or name) runs once with `variant` driving the ego and
    `seed` (default: the manifest's); every `every_s` seconds of simulated time the observation
    is kept. The problem's category is the scenario's (lane_change, on_ramp, roundabout,
    intersection); observations carry the previous plan. Needs SUMO (libsumo), imported here only.
    """
    import tempfile

    from planner.variants import make_planner
    from runner.sim.loop import run_scenario
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import find_scenario

    out: list[Problem] = []
    for name in scenarios:
        sc = load_manifest(find_scenario(name))
        sd = sc.seed if seed is None else seed
        rec = _Recorder(make_planner(variant), every_s)
        with tempfile.TemporaryDirectory(prefix="gbmp-record-") as tmp:
            res = run_scenario(sc, variant, sd, Path(tmp), planner=rec)
        for obs in rec.observations:
            out.append(
                Problem(
                    id=f"{sc.name}-s{sd}-t{obs.time_s:05.1f}",
                    category=sc.category,
                    description=(
                        f"recorded from {sc.name} (seed {sd}, {variant} driving, run {res.status}) at "
                        f"t={obs.time_s:.1f} s: ego {obs.ego.v_mps:.1f} m/s, {len(obs.agents)} agent(s)"
                    ),
                    observation=obs,
                )
            )
        print(
            f"  {sc.name}: {len(rec.observations)} observations ({res.status}: {res.reason})", file=sys.stderr
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m runner.bench.generate", description=__doc__.split("\n")[0])
    p.add_argument(
        "--seed", type=int, default=None, help="generator seed (0), or the SUMO seed with --record"
    )
    p.add_argument("--n-per-category", type=int, default=30)
    p.add_argument(
        "-o", "--out", default=None, help=f"default {DEFAULT_PATH} (generated) / required with --record"
    )
    p.add_argument(
        "--record", nargs="+", metavar="SCENARIO", help="record observations from SUMO runs instead"
    )
    p.add_argument(
        "--every", type=float, default=2.0, help="with --record: seconds between kept observations"
    )
    p.add_argument("--variant", default="proposed", help="with --record: the planner driving the ego")
    a = p.parse_args(argv)
    if a.record:
        if a.out is None:
            p.error("--record needs -o FILE")
        problems = record_problems(a.record, a.seed, a.variant, a.every)
        what = f"recorded from {len(a.record)} scenario(s)"
    else:
        problems = generate_problems(0 if a.seed is None else a.seed, a.n_per_category)
        what = f"{len(CATEGORIES)} categories x {a.n_per_category}"
    out = a.out or str(DEFAULT_PATH)
    dump_problems(out, problems)
    size = Path(out).stat().st_size
    print(f"wrote {len(problems)} problems ({what}) to {out} ({size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
