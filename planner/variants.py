"""The planner variants of the paper's evaluation, behind one factory (`make_planner`, which
also makes the peers of planner.peers).

    proposed     proposed action selection + h_all
    proposed-h0  proposed action selection + h_0
    passive      passive selection (Lenz 2016: every applicable action) + h_0
    baseline     Hubmann 2016 / Speidel 2019 branching (accelerations, lane changes) + h_0

`GraphPlanner.plan(obs)` never raises: it builds the Frenet frame and the scene (predictions),
runs A* until the deadline, converts the optimal node chain to BehaviorStates, interpolates
them with quintics (planner/trajectory.py) and fills the figures of PlanResult. No plan, the
deadline or any exception gives the fallback (planner/fallback.py) with the reason.
"""

from __future__ import annotations

import math
import time
import traceback
from typing import Any

import numpy as np

from planner.costs import sum_terms
from planner.fallback import fallback_trajectory, stop_distance
from planner.frenet import MIN_STRETCH, FrenetFrame
from planner.names import BUILTIN_PLANNERS, PAPER_VARIANTS, PEERS
from planner.params import PlannerParams
from planner.prediction import Scene, build_scene
from planner.search import (
    BASELINE,
    PASSIVE,
    PROPOSED,
    ActionSelection,
    Heuristic,
    Node,
    SearchResult,
    astar,
    h_all,
    h_zero,
)
from planner.trajectory import plan_trajectory, previous_jerk
from planner.types import (
    BehaviorState,
    CostTerms,
    Observation,
    PlanResult,
    ScenarioInfo,
    Trajectory,
    search_stats,
)
from planner.warm import warm_up

__all__ = ["VARIANTS", "GraphPlanner", "make_planner", "behavior_of"]

# a new plan continues the previous plan's jerk while the ego is this close to that plan's
# state now (position [m], speed [m/s]); the closed loop executes plans exactly
STITCH_TOLERANCE_M = 0.3
STITCH_TOLERANCE_MPS = 0.3

VARIANTS = PAPER_VARIANTS

_SPEC: dict[str, tuple[ActionSelection, Heuristic]] = {
    "proposed": (PROPOSED, h_all),
    "proposed-h0": (PROPOSED, h_zero),
    "passive": (PASSIVE, h_zero),
    "baseline": (BASELINE, h_zero),
}


def behavior_of(path: list[Node], sc: Scene) -> tuple[BehaviorState, ...]:
    """BehaviorStates of a node chain (theta relative to the path, kappa the ego's curvature:
    a lane-keeping state's is that of the frame's offset curve at its d, kappa_m / (1 - kappa_m d)
    with kappa_m = frame.metric_curvature(s), so its d'' in plan_trajectory is 0; lane_offset
    the band whose centre is nearest to d)."""
    out = []
    for n in path:
        if n.lc or n.k == 0:
            kappa = n.kappa
        else:  # lane keeping at constant d: the curvature of the frame's offset curve
            km = sc.frame.metric_curvature(n.s)
            kappa = km / max(1.0 - km * n.d, MIN_STRETCH)
        out.append(
            BehaviorState(
                t_s=sc.node_time(n.k),
                s_m=n.s,
                d_m=n.d,
                theta_rad=n.theta,
                kappa_1pm=kappa,
                v_mps=n.v,
                a_mps2=n.a,
                lane_offset=_lane_of(sc, n.s, n.d),
                action=n.action,
            )
        )
    return tuple(out)


def _lane_of(sc: Scene, s: float, d: float) -> int:
    best, best_d = sc.lane0, math.inf
    for o, segs in sc.bands.items():
        for seg in segs:
            if seg[0] - 1.0 <= s <= seg[1] + 1.0 and abs(d - seg[2]) < best_d:
                best, best_d = o, abs(d - seg[2])
    return best


class GraphPlanner:
    """A graph-search behavior planner with one variant's action selection and heuristic."""

    def __init__(self, name: str, selection: ActionSelection, heuristic: Heuristic, params: PlannerParams):
        warm_up()
        self.name = name
        self.selection = selection
        self.heuristic = heuristic
        self.params = params
        self.last_search: SearchResult | None = None
        self.last_scene: Scene | None = None

    def reset(self, info: ScenarioInfo) -> None:
        """Nothing to do: the graph planner keeps no state from cycle to cycle (the previous plan
        arrives in the Observation)."""

    def plan(self, obs: Observation) -> PlanResult:
        t0 = time.perf_counter()
        frame = sc = None
        try:
            frame = FrenetFrame(obs.reference_path)
            sc = build_scene(obs, frame, self.params)
            self.last_scene = sc
            res = astar(
                sc,
                self.selection,
                self.heuristic,
                t0 + self.params.deadline_ms * 1e-3,
                max_expansions=self.params.max_expansions,
            )
            self.last_search = res
            if res.goal is None:
                budget_hit = bool(self.params.max_expansions) and res.nodes_expanded >= self.params.max_expansions
                reason = ("budget" if budget_hit else "deadline") if res.timed_out else "no_solution"
                return self._fallback(obs, frame, sc, reason, t0, res)
            behavior = behavior_of(res.path, sc)
            centres = {o: segs[0][2] for o, segs in sc.bands.items()}
            traj = plan_trajectory(
                frame, behavior, step_s=0.1, lane_d_center_m=centres, initial_jerk=self._initial_jerk(obs, sc)
            )
            terms = sum_terms([n.terms for n in res.path[1:]])
            rt = (time.perf_counter() - t0) * 1e3
            stats = search_stats(res.goal.g, terms, res.nodes_expanded, res.nodes_generated, rt)
            return PlanResult(traj, fallback=False, reason="", stats=stats, behavior=behavior)
        except Exception as exc:  # never raise into the runner
            reason = f"error: {type(exc).__name__}: {exc}"
            self.last_error = traceback.format_exc()
            try:
                if frame is None:
                    frame = FrenetFrame(obs.reference_path)
                return self._fallback(obs, frame, sc, reason, t0, None)
            except Exception as exc2:  # the fallback itself failed: stand where the ego is
                return _standstill(obs, f"{reason}; fallback failed: {type(exc2).__name__}: {exc2}", t0)

    def _initial_jerk(self, obs: Observation, sc: Scene) -> float | None:
        """The previous plan's jerk now, as the third derivative of this frame's s, while the ego
        is on that plan (within STITCH_TOLERANCE_M and STITCH_TOLERANCE_MPS of its state now);
        None otherwise: the new plan then starts from the measured state alone."""
        prev = obs.previous
        if not self.params.stitch_jerk or prev is None or len(prev) < 2:
            return None
        t = np.asarray(prev.t_s, dtype=float)
        x0, y0 = float(np.interp(0.0, t, prev.x_m)), float(np.interp(0.0, t, prev.y_m))
        if math.hypot(x0 - obs.ego.x_m, y0 - obs.ego.y_m) > STITCH_TOLERANCE_M:
            return None
        if abs(float(np.interp(0.0, t, prev.v_mps)) - obs.ego.v_mps) > STITCH_TOLERANCE_MPS:
            return None
        j = previous_jerk(prev)
        if j is None:
            return None
        km = sc.frame.metric_curvature(sc.s0_m)
        return j * math.cos(sc.theta0_rad) / max(1.0 - km * sc.d0_m, MIN_STRETCH)

    def _fallback(self, obs, frame, sc, reason, t0, res) -> PlanResult:
        r = fallback_trajectory(obs, frame, reason, stop_distance(sc), self.params.fallback)
        stats = search_stats(
            r.cost,
            r.cost_terms,
            res.nodes_expanded if res else 0,
            res.nodes_generated if res else 0,
            (time.perf_counter() - t0) * 1e3,
            r.extras,
        )
        return PlanResult(r.trajectory, fallback=True, reason=reason, stats=stats, behavior=r.behavior)


def _standstill(obs: Observation, reason: str, t0: float) -> PlanResult:
    e = obs.ego
    z = np.zeros(1)
    traj = Trajectory(
        t_s=z,
        x_m=np.array([e.x_m]),
        y_m=np.array([e.y_m]),
        heading_rad=np.array([e.heading_rad]),
        v_mps=z,
        a_mps2=z,
        kappa_1pm=z,
        s_m=z,
        d_m=z,
        lane_offset=np.zeros(1, dtype=int),
    )
    stats = search_stats(math.inf, CostTerms(), 0, 0, (time.perf_counter() - t0) * 1e3)
    return PlanResult(traj, fallback=True, reason=reason, stats=stats)


def make_planner(name: str, params: PlannerParams | None = None) -> Any:
    """The built-in planner `name` (planner.names.BUILTIN_PLANNERS: a variant of VARIANTS, or a
    peer of planner.peers); ValueError names the valid ones. ImportError if a peer's optional
    package is not installed."""
    if name in PEERS:
        from planner.peers import make_peer

        return make_peer(name, params if params is not None else PlannerParams())
    if name not in _SPEC:
        raise ValueError(f"unknown planner variant {name!r}; valid: {', '.join(BUILTIN_PLANNERS)}")
    sel, heur = _SPEC[name]
    return GraphPlanner(name, sel, heur, params if params is not None else PlannerParams())
