"""The building blocks of the bench problem generator (runner.bench.generate; the category
makers: runner.bench.categories): road geometry and the scene of one problem.

Geometry: every road is a heading-continuous chain of straights and arcs (`_Course`); paths are
sampled at 1 m vertex spacing, coordinates rounded to 1 mm, lanes are `LANE_W` 3.2 m wide.
`_Scene` collects the agents of one problem and rejects any whose oriented box overlaps the ego
or another agent; `_observation` turns the ego, the agents and the lanes into an Observation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from planner.models.idm import idm_acceleration
from planner.types import Agent, EgoState, JunctionInfo, LaneBand, Observation, Polyline, StopLine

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
