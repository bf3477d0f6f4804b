"""Graph steps on the observation clock (PlannerParams.clock_steps): the nodes of consecutive
cycles lie at the same instants, so a start the previous plan put at a node can be kept by the
next cycle instead of drifting one cycle later each time (docs/design/clock-steps.md)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from planner.params import PlannerParams
from planner.variants import make_planner
from tests.planner.obs_factory import crossing_vehicle, observation, straight_road, vehicle
from tests.planner.test_closed_loop_lateral import PERIOD_S, _driven


@pytest.mark.parametrize("min_root_s", [0.0, 0.8])
@pytest.mark.parametrize("time_s", [0.0, 0.3, 0.4, 0.7, 0.9, 12.5])
def test_the_nodes_after_the_root_lie_on_the_clock(time_s, min_root_s):
    """The behaviour's node times from the root's first child on: one instant of the clock's
    grid (whole seconds at even tenths, 0.1 s before them at odd ones), the root's edges at
    least min_root_s long, every later edge dt long, and as many edges as without the clock."""
    road = straight_road()
    params = PlannerParams(deadline_ms=math.inf, clock_steps=True, root_step_min_s=min_root_s)
    obs = observation(road, ego_v_mps=10.0, agents=[vehicle(road, "L", 45.0, v_mps=8.0)])
    res = make_planner("proposed", params).plan(dataclasses.replace(obs, time_s=time_s))
    assert not res.fallback
    t = np.array([b.t_s for b in res.behavior])
    tenth = round((t[1] + time_s) * 10) % 10  # the first node's tenth of a second on the clock
    odd = round(time_s * 10) % 2 == 1
    assert tenth == (9 if odd else 0), t[:3]
    assert t[1] >= max(min_root_s, 0.2) - 1e-9
    assert np.allclose(np.diff(t[1:]), params.dt_s)
    assert len(t) == params.n_steps + 1


def _start_from_rest(clock: bool) -> tuple[float, float]:
    """An ego at rest 12 m before the path of a car crossing from the right (20 m away at
    6 m/s), desired speed 8 m/s, driven in closed loop along its own plans (0.1 s cycle, the
    previous plan in each observation, as runner.sim.loop does): (the first plan's start, the
    executed start) [s], a start being the first v > 0.2 m/s."""
    road = straight_road()
    pl = make_planner("proposed", PlannerParams(deadline_ms=math.inf, clock_steps=clock, root_step_min_s=0.8))

    def obs_at(t, ego, previous):
        o = observation(
            road,
            ego_v_mps=0.0,
            desired_speed_mps=8.0,
            agents=[crossing_vehicle(road, "C", 12.0, 20.0 - 6.0 * t, 6.0)],
        )
        o = dataclasses.replace(o, time_s=t, previous=previous)
        return o if ego is None else dataclasses.replace(o, ego=ego)

    res = pl.plan(obs_at(0.0, None, None))
    tr = res.trajectory
    planned = float(tr.t_s[np.flatnonzero(np.asarray(tr.v_mps) > 0.2)[0]])
    ego, t = obs_at(0.0, None, None).ego, 0.0
    while t < 6.0:
        ego = _driven(res.trajectory, PERIOD_S, ego)
        t = round(t + PERIOD_S, 6)
        if ego.v_mps > 0.2:
            return planned, t
        prev = dataclasses.replace(res.trajectory, t_s=res.trajectory.t_s - PERIOD_S)
        res = pl.plan(obs_at(t, ego, prev))
        assert not res.fallback, f"no plan at t = {t:.1f} s"
    return planned, math.inf


def test_a_start_from_rest_is_kept_at_the_instant_the_first_plan_put_it():
    """The first plan starts at 0.7 s, ahead of the crossing car. On the clock the ego starts
    within 0.4 s of that; with steps relative to each observation the consistency cost made
    every cycle's plan stand for one more step (the previous plan's acceleration 1 s ahead is
    that of a plan still standing), and the ego started at 2.3 s."""
    planned, started = _start_from_rest(clock=True)
    assert started <= planned + 0.4, (planned, started)
