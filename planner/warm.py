"""`warm_up`: the compiled search and trajectory sampler loaded once per process before the
first timed planning cycle (every built-in planner calls it; runner.batch.preload in the batch's
forkserver). A leaf beside planner.variants so that the peers need not import the variants."""

from __future__ import annotations

import numpy as np

from planner import jit
from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import PASSIVE, PROPOSED, astar, h_all, h_zero
from planner.trajectory import plan_trajectory
from planner.types import BehaviorState, Observation

__all__ = ["warm_up"]

_WARM = False


def warm_up() -> None:
    """Load (or compile) the compiled search and the trajectory sampler once per process on a
    tiny two-lane scene, so the first planning cycle of a run is not charged with it (~0.4 s
    from numba's cache, ~30 s without one). A no-op without compilation (planner.jit)."""
    global _WARM
    if _WARM:
        return
    _WARM = True
    from planner.types import Agent, EgoState, LaneBand, Polyline

    if not jit.JIT:
        return
    x = np.linspace(-50.0, 500.0, 56)
    path = Polyline(x, np.zeros_like(x))
    lanes = (LaneBand(0, -50.0, 500.0, 0.0, 3.5), LaneBand(1, -50.0, 500.0, 3.5, 3.5))
    lead = Agent("warm", 30.0, 0.0, 0.0, 5.0, 0.0, 5.0, 1.8, path)
    obs = Observation(0.0, EgoState(0.0, 0.0, 0.0, 10.0, 0.0), path, lanes, (lead,), 15.0, 15.0)
    p = PlannerParams()
    frame = FrenetFrame(path)
    for sel, heur in ((PROPOSED, h_all), (PASSIVE, h_zero)):
        astar(build_scene(obs, frame, p), sel, heur, max_expansions=50)
    # the compiled trajectory sampler (planner.trajectory._samples)
    b0 = BehaviorState(0.0, 0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 0, "")
    plan_trajectory(frame, (b0, BehaviorState(1.0, 10.0, 0.0, 0.0, 0.0, 10.0, 0.0, 0, "")))
