"""The reference path in closed loop: the ego drives the smoothed lane, not its polygon."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runner.eval.checks import check_trace
from runner.sim.loop import run_scenario
from runner.sim.planners import load_planner
from tests.runner.conftest import make_scenario

pytestmark = pytest.mark.sumo


def test_a_kink_in_the_lane_shape_is_driven_within_the_comfort_bounds(kink_net: Path, tmp_path: Path) -> None:
    # at 12 m/s through a 0.34 rad joint of the lane's polygon: driving the polygon turned the
    # heading within ~2 m (filtered lateral acceleration 10.6 m/s^2, nuPlan's bound 4.89)
    sc = make_scenario(kink_net, ("AB",), pos=20.0, speed=12.0, desired=12.0, duration=30.0)
    out = run_scenario(sc, "proposed", 1, tmp_path, planner=load_planner("proposed"))
    assert out.status == "ok" and out.goal_reached
    checks = check_trace(out.steps)
    assert abs(checks.accel_lat.worst) < 4.89
    assert abs(checks.yaw_rate.worst) < 0.5
    # at the speed it was asked to keep: the path's s is the distance driven
    assert np.abs(out.steps["v"] - 12.0).max() < 0.05
    # and within its lane: the apex is cut by less than the room beside the car
    assert out.steps["d"].abs().max() < 0.75
