"""The seven problem categories of the bench generator (runner.bench.generate): one maker per
category, each drawing one planning problem (a description and an Observation) from its
generator, on the roads and scenes of runner.bench.builder.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from planner.types import JunctionInfo, LaneBand, Observation, StopLine
from runner.bench.builder import (
    LANE_W,
    Rng,
    _ahead,
    _bands,
    _Course,
    _Ego,
    _ego_a,
    _ego_box,
    _follow_gap,
    _follower,
    _lane_traffic,
    _observation,
    _on_course,
    _road,
    _Scene,
    _Seg,
    _speeds,
)

__all__ = ["_MAKERS"]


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
    merge = _merge_from_ramp if rng.random() < 0.6 else _merge_beside_ramp
    desc, ego, lanes, sc = merge(rng, desired, limit, s_e, ahead)
    return desc, _observation(rng, ego, tuple(lanes), sc.agents, desired, limit)


def _merge_ego(
    rng: Rng,
    v_e: float,
    p_leader: float,
    dv_lo: float,
    desired: float,
    limit: float,
    s_e: float,
    ahead: float,
) -> tuple[bool, float, float, _Ego, _Scene]:
    """The ego of a merge at v_e and whether a leader drives ahead of it in its lane (with
    probability p_leader, at v_e + U[dv_lo, 2] m/s): (leader, its speed, its gap, ego, scene).
    The draws are made in this order by both merge kinds."""
    leader = rng.random() < p_leader
    v_lead = float(np.clip(v_e + rng.uniform(dv_lo, 2), 0, limit))
    gap = _follow_gap(rng, v_e, v_lead) if leader else math.inf
    ego = _Ego(
        _road(rng, s_e + ahead + 200.0, urban=False),
        s_e,
        v_e,
        _ego_a(rng, v_e, desired, gap, v_lead if leader else None),
        ahead,
    )
    return leader, v_lead, gap, ego, _Scene(rng, _ego_box(ego))


def _merge_from_ramp(
    rng: Rng, desired: float, limit: float, s_e: float, ahead: float
) -> tuple[str, _Ego, list[LaneBand], _Scene]:
    """Merge: the ego on the ramp, its lane ends; the main road to its left."""
    v_e = float(rng.uniform(8.0, min(25.0, limit)))
    ramp_leader, v_r, gap_r, ego, sc = _merge_ego(rng, v_e, 0.2, -4.0, desired, limit, s_e, ahead)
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
    _lane_traffic(sc, ego.course, 1, s_e - 80.0, s_e + 120.0, v_lo, v_hi, n_main, "main_0", must_yield=True)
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
        _on_course(sc, ego.course, s_e + gap_r + 5.0, 0.0, v_r, float(rng.uniform(-1, 1)), lane_id="ramp_0")
    desc = (
        f"ego on on-ramp at {v_e:.1f} m/s, lane ends {ramp_end - s_e:.0f} m ahead, main lane from "
        f"s={main_start:.0f} m, {len(sc.agents)} agents{' (congested)' if congested else ''}"
    )
    return desc, ego, lanes, sc


def _merge_beside_ramp(
    rng: Rng, desired: float, limit: float, s_e: float, ahead: float
) -> tuple[str, _Ego, list[LaneBand], _Scene]:
    """Merge: the ego on the main road, an agent merges in from the ramp on the right."""
    v_e = float(rng.uniform(0.6, 1.0) * desired)
    main_leader, v_l, gap_l, ego, sc = _merge_ego(rng, v_e, 0.5, -5.0, desired, limit, s_e, ahead)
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
        _on_course(sc, ego.course, s_e + gap_l + 5.0, 0.0, v_l, float(rng.uniform(-1, 1)), lane_id="main_0")
    if len(lanes) == 3 and rng.random() < 0.5:
        _lane_traffic(sc, ego.course, 1, s_e - 40.0, s_e + 60.0, 0.6 * limit, limit, 2, "main_1")
    desc = (
        f"ego on main road at {v_e:.1f} m/s, agent merging from the ramp {s_m - s_e:+.0f} m at "
        f"{v_m:.1f} m/s (ramp ends {ramp_end - s_e:.0f} m ahead)"
    )
    return desc, ego, lanes, sc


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
