"""A lane change stays in the corridor between its lanes (PlannerParams.lane_change_corridor_m).

Recorded in closed loop (a10kw_roundabout_2 seed 2, t = 25.1 s): with unconstrained Pure Pursuit
rollouts the h_0 optimum was a lane change in the roundabout that left both bands (|d| up to
18 m, where no band checks it) and ran backwards along the path, 31 % cheaper than anything on
the road; h_all, which assumes progress along the bands, overestimated it, so proposed and
proposed-h0 disagreed. With the corridor both heuristics agree on an on-road
optimum."""

import dataclasses
import math
from pathlib import Path

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import astar
from planner.serialize import load_problems
from planner.variants import _SPEC

PROBLEM = load_problems(Path(__file__).with_name("data") / "lc_corridor.jsonl.gz")[0]


def _solve(variant: str, params: PlannerParams):
    obs = PROBLEM.observation
    sc = build_scene(obs, FrenetFrame(obs.reference_path), params)
    sel, heur = _SPEC[variant]
    return sc, astar(sc, sel, heur)


def _max_off_band(sc, path) -> float:
    """Largest distance of a path node's d from the nearest band centre at its s."""
    worst = 0.0
    for n in path:
        centres = [seg[2] for segs in sc.bands.values() for seg in segs if seg[0] <= n.s <= seg[1]]
        worst = max(worst, min((abs(n.d - c) for c in centres), default=math.inf))
    return worst


def test_h_all_and_h0_agree_on_the_recorded_roundabout_lane_change():
    _, r0 = _solve("proposed-h0", PlannerParams())
    sc, r1 = _solve("proposed", PlannerParams())
    assert r0.goal is not None and r1.goal is not None
    assert math.isclose(r0.goal.g, r1.goal.g, rel_tol=1e-9)
    assert _max_off_band(sc, r0.path) < 2.0  # on the road: within a lane-change's reach of a centre


def test_without_the_corridor_the_recorded_optimum_stays_on_the_road():
    """The recorded bug needed the smoothed curvature as the Frenet metric: with it the rollout
    left the bands (|d| up to 18 m) and ran backwards, 31 % cheaper than anything on the road.
    With the frame's metric curvature (FrenetFrame.metric_curvature) the unbounded corridor gives
    the same on-road optimum as the bounded one (the corridor stays as the guard)."""
    loose = dataclasses.replace(PlannerParams(), lane_change_corridor_m=math.inf)
    sc, r = _solve("proposed-h0", loose)
    _, tight = _solve("proposed-h0", PlannerParams())
    assert math.isclose(r.goal.g, tight.goal.g, rel_tol=1e-9)
    assert _max_off_band(sc, r.path) < 2.0
