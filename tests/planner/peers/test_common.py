"""planner.peers.common: the collision check of peer trajectories against the scene."""

from __future__ import annotations

import numpy as np

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.peers.common import collides
from planner.prediction import build_scene
from tests.planner.obs_factory import observation, straight_road, vehicle


def test_rear_traffic_of_a_lane_the_ego_has_settled_in_follows_it_when_asked() -> None:
    # the ego (lane 0, 15 m/s) is in lane 1's centre from t = 1 s on; a car 12 m behind in
    # lane 1 at 20 m/s reaches its rear 2.4 s later (3 s of trajectory: it is not past its front)
    road = straight_road(lanes_left=1)
    car = vehicle(road, "car", -17.0, lane=1, v_mps=20.0)
    obs = observation(road, ego_v_mps=15.0, agents=[car], desired_speed_mps=15.0)
    frame = FrenetFrame(obs.reference_path)
    sc = build_scene(obs, frame, PlannerParams())
    t = np.arange(0.0, 3.01, 0.1)
    s = sc.s0_m + 15.0 * t
    d = np.clip(t, 0.0, 1.0) * road.lane_width_m
    v = np.full_like(t, 15.0)
    hit = collides(sc, t, s, d, v)
    assert hit is not None and hit.startswith("car")  # a band it enters: the car counts
    assert collides(sc, t, s, d, v, settled_m=0.25) is None  # settled there: it follows the ego
    # still changing when the car arrives (within 0.25 m of the centre only at 2.8 s): it counts
    d_slow = np.clip(t / 3.0, 0.0, 1.0) * road.lane_width_m
    hit = collides(sc, t, s, d_slow, v, settled_m=0.25)
    assert hit is not None and hit.startswith("car")
