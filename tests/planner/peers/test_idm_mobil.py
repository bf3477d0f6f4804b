"""planner.peers.idm_mobil without SUMO: the lateral quintic and the planner on constructed roads."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from planner.frenet import FrenetFrame
from planner.peers.idm_mobil import IdmMobilPlanner, settle_quintic
from planner.types import EgoState
from tests.planner.obs_factory import observation, straight_road


def test_settle_quintic_keeps_the_full_time_when_it_does_not_swing_past_the_target() -> None:
    T, coef = settle_quintic(0.1, 0.05, 0.0, 0.0, 4.0, 0.5)
    assert T == 4.0
    T, _ = settle_quintic(0.0, 0.0, 0.0, 3.2, 4.0, 0.5)  # a lane change from rest: no overshoot
    assert T == 4.0


def test_settle_quintic_shortens_a_quintic_that_would_swing_past_the_target() -> None:
    # 1.45 m left of the centre, moving towards it at 5 m/s: over 4 s d reached -2.8 m
    T, coef = settle_quintic(1.45, -5.0, 0.0, 0.0, 4.0, 0.5)
    assert 1.0 <= T < 4.0
    d = np.polynomial.polynomial.polyval(np.linspace(0.0, T, 200), coef)
    assert d.min() >= -0.5 - 1e-9 and d.max() <= 1.45 + 0.5 + 1e-9
    assert abs(np.polynomial.polynomial.polyval(T, coef)) < 1e-9


def test_ego_heading_towards_its_lane_centre_does_not_leave_the_road() -> None:
    road = straight_road()  # one 3.5 m lane, no neighbours
    obs = observation(road, ego_s_m=0.0, ego_v_mps=7.6, desired_speed_mps=13.9)
    # 1.45 m left of the centre, heading 0.72 rad to the right of the lane (a10kw_roundabout_2)
    x, y = road.frame.to_cartesian(road.s(0.0), 1.45)
    ego = EgoState(x, y, -0.72, 7.6, 0.0, 5.0, 1.8)
    obs = dataclasses.replace(obs, ego=ego)
    res = IdmMobilPlanner().plan(obs)
    assert not res.fallback, res.reason
    frame = FrenetFrame(obs.reference_path)
    d = np.array([frame.to_frenet(float(px), float(py))[1] for px, py in zip(res.trajectory.x_m, res.trajectory.y_m)])
    # it swings no more than lateral_overshoot_m (0.5 m) past the centre: the ego's right side
    # (0.9 m from its centre) stays within 0.15 m of the lane's right edge (1.75 m)
    assert d.min() >= -0.5 - 0.05, d.min()
    assert math.isfinite(float(res.trajectory.x_m[-1]))
