"""Fallback braking: stops in time when possible, never reverses, stays in its lane."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from planner.fallback import FallbackParams, fallback_trajectory, stopping_distance_m
from planner.frenet import FrenetFrame
from planner.types import EgoState, LaneBand, Observation, Polyline

P = FallbackParams()


def _obs(path: Polyline, x: float, y: float, heading: float, v: float, a: float = 0.0) -> Observation:
    lanes = (LaneBand(0, 0.0, 1e4, 0.0, 3.2), LaneBand(1, 0.0, 1e4, 3.2, 3.2))
    return Observation(
        time_s=0.0,
        ego=EgoState(x, y, heading, v, a),
        reference_path=path,
        lanes=lanes,
        agents=(),
        desired_speed_mps=30.0,
        speed_limit_mps=30.0,
    )


def _straight_path() -> Polyline:
    x = np.arange(0.0, 1000.0, 5.0)
    return Polyline(x, np.zeros_like(x))


def test_comfortable_braking_without_obstacle():
    path = _straight_path()
    r = fallback_trajectory(_obs(path, 20.0, 0.0, 0.0, 12.0), FrenetFrame(path), "no plan")
    tr = r.trajectory
    assert r.fallback and r.reason == "no plan" and math.isinf(r.cost) and r.nodes_expanded == 0
    assert tr.v_mps.min() >= 0.0 and tr.a_mps2.min() >= -P.comfort_decel_mps2 - 1e-9
    stopped = tr.t_s >= 6.0  # 12 m/s at <= 3 m/s^2 with jerk ramps stops within 6 s
    assert np.all(tr.v_mps[stopped] == 0.0) and np.all(tr.a_mps2[stopped] == 0.0)
    assert np.all(np.diff(tr.s_m) >= 0.0)
    assert r.behavior[0].t_s == 0.0 and r.behavior[1].t_s == pytest.approx(1.0)
    assert all(b.action == "fallback_comfort" for b in r.behavior)
    assert tr.t_s[-1] == pytest.approx(P.horizon_s)


@pytest.mark.parametrize("v0,a0", [(8.0, 0.0), (20.0, 0.0), (30.0, 1.5), (15.0, -2.0)])
def test_stops_within_distance_when_physically_possible(v0, a0):
    path = _straight_path()
    # The stop distance for a0 = 0: jerk ramp, full braking, release at the jerk limit.
    b, J = P.max_decel_mps2, P.jerk_mps3
    tj = b / J
    v1, v2 = v0 - b * b / (2 * J), b * b / (2 * J)
    analytic = v0 * tj - J * tj**3 / 6 + (v1**2 - v2**2) / (2 * b) + v2 * tj - b * tj**2 / 2 + J * tj**3 / 6
    if a0 == 0.0:
        assert stopping_distance_m(v0, 0.0, b, J) == pytest.approx(analytic)
    need = stopping_distance_m(v0, a0, b, J)
    obs = _obs(path, 50.0, 0.0, 0.0, v0, a0)
    r = fallback_trajectory(obs, FrenetFrame(path), "blocked", stop_distance_m=need + 0.5)
    tr = r.trajectory
    assert r.extras["fallback_max_braking"] == 1.0
    assert tr.s_m[-1] - tr.s_m[0] <= need + 0.5
    assert tr.v_mps.min() >= 0.0 and tr.v_mps[-1] == 0.0
    assert tr.a_mps2.min() >= -b - 1e-9
    # jerk-limited throughout, also where it comes to rest (no step of a to 0 at standstill)
    assert np.abs(np.diff(tr.a_mps2)).max() <= J * P.step_s + 1e-9
    assert tr.a_mps2[tr.v_mps == 0.0].tolist() == [0.0] * int((tr.v_mps == 0.0).sum())
    # With plenty of room the same situation brakes comfortably.
    far = fallback_trajectory(obs, FrenetFrame(path), "blocked", stop_distance_m=1e3)
    assert far.extras["fallback_max_braking"] == 0.0
    assert far.trajectory.a_mps2.min() >= -P.comfort_decel_mps2 - 1e-9


def test_trajectory_lies_on_lane_centre_plus_offset_on_a_curve():
    R = 60.0
    phi = np.arange(0.0, 1.5 * math.pi, 1.0 / R)
    path = Polyline(R * np.sin(phi), R - R * np.cos(phi))
    f = FrenetFrame(path)
    d0 = 1.2
    ex, ey = f.to_cartesian(30.0, d0)
    obs = _obs(path, ex, ey, f.heading(30.0), 14.0, 0.5)
    tr = fallback_trajectory(obs, f, "x").trajectory
    assert np.allclose(tr.d_m, d0)
    r_c = np.hypot(tr.x_m - 0.0, tr.y_m - R)
    assert np.abs(r_c - (R - d0)).max() < 0.01
    ss, dd = f.to_frenet_many(tr.x_m, tr.y_m)
    assert np.abs(dd - d0).max() < 1e-6 and np.abs(ss - tr.s_m).max() < 1e-6
    assert np.all(tr.lane_offset == 0)
    assert np.allclose(tr.kappa_1pm, 1.0 / (R - d0), rtol=0.02)


def test_standing_ego_stays():
    path = _straight_path()
    r = fallback_trajectory(
        _obs(path, 20.0, 0.0, 0.0, 0.0, -1.0), FrenetFrame(path), "x", stop_distance_m=0.5
    )
    assert np.all(r.trajectory.v_mps == 0.0) and np.allclose(r.trajectory.x_m, 20.0)


def test_speed_is_the_speed_of_the_positions_off_centre():
    """At d0 = 3.2 on a polygonal curve (15 deg joints every 6 m) the braking profile's v is the
    speed of the positions (the distance is measured along the offset curve)."""
    a = np.cumsum(np.full(30, math.radians(15.0))) * np.where(np.arange(30) < 15, 1.0, -1.0)
    x = np.concatenate(([-50.0, 0.0], np.cumsum(6.0 * np.cos(a))))
    y = np.concatenate(([0.0, 0.0], np.cumsum(6.0 * np.sin(a))))
    path = Polyline(x, y)
    f = FrenetFrame(path)
    d0 = 3.2
    ex, ey = f.to_cartesian(45.0, d0)
    obs = _obs(path, ex, ey, f.heading(45.0), 14.0)
    tr = fallback_trajectory(obs, f, "x", p=FallbackParams(step_s=0.01)).trajectory
    moving = tr.v_mps[1:-1] > 1.0
    vp = np.hypot(tr.x_m[2:] - tr.x_m[:-2], tr.y_m[2:] - tr.y_m[:-2]) / 0.02
    seg = np.searchsorted(f.s_vertices, tr.s_m, side="right")
    ok = moving & (seg[2:] == seg[:-2])
    assert ok.sum() > 100
    assert np.abs(tr.v_mps[1:-1][ok] / vp[ok] - 1.0).max() < 2e-3
    assert np.allclose(tr.d_m, d0)


def test_a_lane_change_under_way_goes_on_along_the_previous_plan_while_braking():
    """The previous plan moved the ego from lane 0 to lane 1 (d 0 -> 3.2 m over ~40 m); the
    search found nothing this cycle. The fallback follows that plan's path while it brakes: the
    ego ends nearer the target lane's centre than where it started, never reverses, and its
    heading at t = 0 is the plan's (no snap to the path's heading)."""
    from planner.types import Trajectory

    path = _straight_path()
    frame = FrenetFrame(path)
    v0 = 8.0
    t = np.arange(0.0, 10.01, 0.1)
    xs = 40.0 + v0 * t
    ys = 3.2 * 0.5 * (1.0 - np.cos(np.pi * np.clip((xs - 40.0) / 40.0, 0.0, 1.0)))
    hd = np.arctan2(np.gradient(ys), np.gradient(xs))
    prev = Trajectory(t - 0.3, xs, ys, hd, np.full(t.size, v0), np.zeros(t.size), np.zeros(t.size), xs, ys,
                      np.zeros(t.size, dtype=int))
    x0, y0, h0 = (float(np.interp(0.0, t - 0.3, q)) for q in (xs, ys, hd))
    obs = dataclasses.replace(_obs(path, x0, y0, h0, v0), previous=prev)
    r = fallback_trajectory(obs, frame, "no_solution")
    tr = r.trajectory
    assert tr.heading_rad[0] == pytest.approx(h0, abs=0.02) and h0 > 0.01
    assert tr.d_m[-1] > y0 + 0.5  # it went on towards lane 1
    assert np.all(np.diff(tr.s_m) >= -1e-9) and tr.v_mps[-1] == 0.0
    # without the previous plan it keeps its offset (lane keeping along the path)
    plain = fallback_trajectory(_obs(path, x0, y0, h0, v0), frame, "no_solution").trajectory
    assert np.allclose(plain.d_m, plain.d_m[0])


def test_along_the_previous_plan_the_heading_is_the_plans_not_its_segments():
    """A previous plan whose positions follow a polyline with a 0.5 rad joint (as plans at d = 0
    follow the reference polyline) while its heading turns smoothly over 4 m around the joint.
    The fallback along it keeps the plan's heading: at every sample within 0.02 rad of the
    plan's at the same distance. Taking each segment's heading instead put the ego 0.05-0.1 rad
    off the path right before the joint and turned it by the whole 0.5 rad in one step."""
    from planner.types import Trajectory

    v0 = 5.0
    t = np.arange(0.0, 10.01, 0.1)
    u = v0 * t  # distance along the plan; the joint at u = 3 m
    turn = 0.5
    xs = np.where(u < 3.0, u, 3.0 + (u - 3.0) * math.cos(turn))
    ys = np.where(u < 3.0, 0.0, (u - 3.0) * math.sin(turn))
    hd = turn * np.clip((u - 1.0) / 4.0, 0.0, 1.0)  # the frame's blended heading
    path = Polyline(np.array([0.0, 3.0, 3.0 + 300.0 * math.cos(turn)]), np.array([0.0, 0.0, 300.0 * math.sin(turn)]))
    prev = Trajectory(t, xs, ys, hd, np.full(t.size, v0), np.zeros(t.size), np.zeros(t.size), u, np.zeros(t.size),
                      np.zeros(t.size, dtype=int))
    obs = dataclasses.replace(_obs(path, 0.0, 0.0, 0.0, v0), previous=prev)
    tr = fallback_trajectory(obs, FrenetFrame(path), "no_solution").trajectory
    moved = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(tr.x_m), np.diff(tr.y_m)))))
    assert moved[-1] > 4.0  # it drove through the joint (comfortable stop from 5 m/s)
    want = np.interp(moved, u, hd)
    assert np.max(np.abs(tr.heading_rad - want)) < 0.02
    assert np.max(np.abs(np.diff(tr.heading_rad))) < 0.1  # no step by the joint's angle


def test_beyond_the_previous_plans_end_it_follows_the_lane_not_a_straight_line():
    """In a ring of radius 20 m the previous plan (a fallback that stopped) ends 1 m ahead of the
    ego at the lane's centre, but this cycle's comfortable stop from 5 m/s needs about 5 m.
    Beyond the plan's end the fallback follows the lane at the offset where the plan ended:
    straight on, the ego ended 0.5 m off the centre of the curving lane."""
    from planner.types import Trajectory

    R = 20.0
    phi = np.arange(0.0, 1.5 * math.pi, 0.5 / R)
    path = Polyline(R * np.sin(phi), R - R * np.cos(phi))
    frame = FrenetFrame(path)
    s0 = 30.0
    t = np.arange(0.0, 10.01, 0.1)
    u = s0 + np.minimum(2.0 * t, 1.0)  # 1 m more, then standing
    xs, ys = frame.to_cartesian_many(u, 0.0)
    prev = Trajectory(t, xs, ys, frame.heading_many(u), np.where(2.0 * t < 1.0, 2.0, 0.0), np.zeros(t.size),
                      np.zeros(t.size), u, np.zeros(t.size), np.zeros(t.size, dtype=int))
    obs = dataclasses.replace(_obs(path, float(xs[0]), float(ys[0]), frame.heading(s0), 5.0), previous=prev)
    tr = fallback_trajectory(obs, frame, "no_solution").trajectory
    assert tr.s_m[-1] - s0 > 3.0  # it braked past the previous plan's end
    assert np.max(np.abs(tr.d_m)) < 0.05
    h_lane = frame.heading_many(tr.s_m)
    assert np.max(np.abs(np.angle(np.exp(1j * (tr.heading_rad - h_lane))))) < 0.05
