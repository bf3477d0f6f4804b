"""`frenetix`: TUM's Werling-style sampling planner (the `frenetix` package, C++ with Python
bindings; pip install gbmp[peers]) through the planner API, on the graph planner's scene.

Every cycle (planner.api):
- a `CoordinateSystemWrapper` of the observation's reference path (the ego's lane, resampled
  every path_step_m over the part the horizon can reach) and the ego's curvilinear state
  (`ComputeInitialState`);
- a sampling matrix in Frenetix's form (13 columns: t0, t1, s0, s0', s0'', s1', s1'', d0, d0',
  d0'', d1, d1', d1''): end times of its `TimeSampling` at sampling_level from t_min_s to the
  horizon, end speeds of its `VelocitySampling` over its interval [max(0.01, v - a_max T / 2),
  min(v + a_max T / 7, v_limit, v_max)] plus the current speed, and end offsets at the centres
  of the ego's lane and its neighbours (instead of Frenetix's [-3, 3] m around a reference that
  its behaviour planner switches between lanes; here the lane change is the planner's) plus the
  current offset;
- its `TrajectoryHandler` with `FillCoordinates`, its feasibility checks (yaw rate,
  acceleration, curvature, curvature rate; CommonRoad's vehicle 2, the BMW 320i Frenetix
  defaults to) and its cost functions with the weights of Frenetix-Motion-Planner's
  configurations/frenetix_motion_planner/cost.yaml (lateral and longitudinal jerk 1, velocity
  offset 1, distance to the reference path 3, prediction 200: the collision probability against
  the agents' predictions as its `PredictedObject`s);
- the desired speed of the velocity-offset cost from a velocity planner after Frenetix-Motion-
  Planner's behavior_planner/utils/velocity_planner.py: the curvature limits ahead (the speed
  envelope of the scene's desired speed), a TTC speed behind the leader, and stops before
  must-stop lines and blocked conflict zones (common.blocked_ahead);
- the cheapest feasible trajectory that does not collide with the graph planner's worst-case
  predictions (common.collides), else the graph planner's fallback.
Parameters Frenetix publishes are its defaults (FrenetixParams cites them); the others are
chosen here and documented in docs/design/frenetix-peer.md.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.agent_prediction import predict_along_path
from planner.fallback import along_polyline
from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.peers.common import (
    ScenePeer,
    band_centre,
    blocked_ahead,
    collides,
    fallback_result,
    free_profile,
    in_no_lane_change,
)
from planner.peers.idm_mobil import speed_envelope
from planner.prediction import Scene
from planner.types import Observation, PlanResult, ScenarioInfo, Trajectory

try:
    import frenetix
    import frenetix.trajectory_functions as _tf
    import frenetix.trajectory_functions.cost_functions as _cf
    import frenetix.trajectory_functions.feasability_functions as _ff
except ImportError as _e:  # optional: the peer says so when it is made
    frenetix = None
    _IMPORT_ERROR: ImportError | None = _e
else:
    _IMPORT_ERROR = None

__all__ = ["FrenetixParams", "FrenetixPlanner", "make"]


@dataclass(frozen=True)
class FrenetixParams:
    """Frenetix's published defaults (configurations/frenetix_motion_planner/planning.yaml and
    cost.yaml of Frenetix-Motion-Planner; the vehicle is CommonRoad's vehicle parameter set 2,
    the BMW 320i of configurations/defaults/vehicle.yaml), then the values chosen here."""

    # planning.yaml
    dt_s: float = 0.1
    horizon_s: float = 3.0
    t_min_s: float = 1.1
    low_velocity_threshold_mps: float = 2.0
    sampling_level: int = 2  # sampling_min = 2 (the first level it samples; sampling_max = 3)
    # cost.yaml (weights > 0)
    w_lateral_jerk: float = 1.0
    w_longitudinal_jerk: float = 1.0
    w_velocity_offset: float = 1.0
    w_distance_to_reference_path: float = 3.0
    w_prediction: float = 200.0
    # CommonRoad vehicle 2 (BMW 320i)
    wheelbase_m: float = 2.578
    delta_max_rad: float = 1.066
    v_switch_mps: float = 7.319
    a_max_mps2: float = 11.5
    v_delta_max_radps: float = 0.4
    v_max_mps: float = 50.8
    v_limit_mps: float = 36.0  # Planner.set_desired_velocity's default v_limit
    # velocity planner (velocity_planner.py): reaction time 0.3 s and the 2 s buffer of its
    # safety distance are its values; ttc_norm_s (its configured TTC normalisation) chosen here
    reaction_time_s: float = 0.3
    buffer_time_s: float = 2.0
    ttc_norm_s: float = 2.0
    # chosen here (docs/design/frenetix-peer.md)
    stop_decel_mps2: float = 2.0  # the desired speed lets the ego stop before a stop point at this
    position_sigma_m: float = 0.3  # the predictions' position standard deviation at t = 0
    path_step_m: float = 1.0  # the reference path given to CoordinateSystemWrapper is resampled at this
    path_behind_m: float = 10.0  # ... from this far behind the ego


class FrenetixPlanner(ScenePeer):
    """Frenetix through the planner API (module docstring)."""

    def __init__(self, params: PlannerParams | None = None, own: FrenetixParams | None = None) -> None:
        if frenetix is None:
            raise ImportError(
                f"the frenetix peer needs the frenetix package ({_IMPORT_ERROR}); pip install 'gbmp[peers]'"
            )
        from planner.warm import warm_up

        warm_up()  # the scene's compiled functions, before the first cycle is timed
        self.name = "frenetix"
        self.params = params if params is not None else PlannerParams()
        self.own = own if own is not None else FrenetixParams()

    def reset(self, info: ScenarioInfo | None) -> None:
        """Nothing to keep between runs: every cycle starts from the observation."""

    def _plan(self, obs: Observation, frame: FrenetFrame, sc: Scene, t0: float) -> PlanResult:
        f = self.own
        cosy = frenetix.CoordinateSystemWrapper(self._path_window(frame, sc))
        low = sc.v0_mps < f.low_velocity_threshold_mps
        x0 = _initial_state(obs, cosy, f, sc, low)
        v_goal = self._desired_speed(obs, sc)
        handler = self._handler(cosy, obs, sc, v_goal, low)
        handler.reset_Trajectories()
        handler.generate_trajectories(self._sampling_matrix(obs, sc, x0), low)
        handler.evaluate_all_current_functions(True)
        n, feasible, checked = 0, 0, 0
        for cand in handler.get_sorted_trajectories():
            n += 1
            if not cand.feasible:
                continue
            feasible += 1
            traj = self._trajectory(frame, sc, cand)
            checked += 1
            if collides(sc, traj.t_s, traj.s_m, traj.d_m, traj.v_mps) is None:
                stats = {
                    "runtime_ms": (time.perf_counter() - t0) * 1e3,
                    "samples": float(handler.get_feasible_count() + handler.get_infeasible_count()),
                    "feasible": float(handler.get_feasible_count()),
                    "collision_checked": float(checked),
                    "frenetix_cost": float(cand.cost),
                    "v_goal_mps": float(v_goal),
                }
                return PlanResult(traj, fallback=False, reason="", stats=stats)
        reason = "no_feasible_sample" if feasible == 0 else "all_samples_collide"
        return fallback_result(obs, frame, sc, reason, (time.perf_counter() - t0) * 1e3, self.params)

    # ---------------------------------------------------------------- Frenetix's pieces

    def _path_window(self, frame: FrenetFrame, sc: Scene) -> np.ndarray:
        """The reference path around the ego, resampled (CoordinateSystemWrapper's cost grows
        with the vertex count: 24 ms for a 390-vertex path, 6.5 ms for 120)."""
        f = self.own
        reach = (sc.v0_mps + f.a_max_mps2 / 7.0 * f.horizon_s) * f.horizon_s + 40.0
        lo = max(0.0, sc.s0_m - f.path_behind_m)
        hi = min(frame.length, sc.s0_m + max(reach, 60.0))
        s = np.arange(lo, hi, f.path_step_m)
        x, y = frame.to_cartesian_many(s, np.zeros_like(s))
        return np.column_stack([x, y])

    def _handler(self, cosy: Any, obs: Observation, sc: Scene, v_goal: float, low: bool) -> Any:
        f = self.own
        h = frenetix.TrajectoryHandler(dt=f.dt_s)
        h.add_feasability_function(_ff.CheckYawRateConstraint(f.delta_max_rad, f.wheelbase_m, False))
        h.add_feasability_function(_ff.CheckAccelerationConstraint(f.v_switch_mps, f.a_max_mps2, False))
        h.add_feasability_function(_ff.CheckCurvatureConstraint(f.delta_max_rad, f.wheelbase_m, False))
        h.add_feasability_function(
            _ff.CheckCurvatureRateConstraint(f.wheelbase_m, f.v_delta_max_radps, False)
        )
        h.add_cost_function(_cf.CalculateLateralJerkCost("lateral_jerk", f.w_lateral_jerk))
        h.add_cost_function(_cf.CalculateLongitudinalJerkCost("longitudinal_jerk", f.w_longitudinal_jerk))
        h.add_cost_function(
            _cf.CalculateDistanceToReferencePathCost(
                "distance_to_reference_path", f.w_distance_to_reference_path
            )
        )
        h.add_function(_tf.FillCoordinates(low, obs.ego.heading_rad, cosy, f.horizon_s))
        h.add_cost_function(
            _cf.CalculateCollisionProbabilityFast(
                "prediction", f.w_prediction, self._predictions(obs, sc), obs.ego.length_m, obs.ego.width_m
            )
        )
        h.add_cost_function(
            _cf.CalculateVelocityOffsetCost(
                "velocity_offset", f.w_velocity_offset, v_goal, f.dt_s, f.t_min_s, False, 2
            )
        )
        return h

    def _sampling_matrix(self, obs: Observation, sc: Scene, x0: tuple[float, ...]) -> np.ndarray:
        f = self.own
        s, sd, sdd, d, dd, ddd = x0
        step = int((1.0 / (f.sampling_level + 1)) / f.dt_s)  # Frenetix's TimeSampling at that level
        t1 = set(np.round(np.arange(f.t_min_s, f.horizon_s + f.dt_s, step * f.dt_s), 2)) | {f.horizon_s}
        t1 = {t for t in t1 if t <= round(f.horizon_s + f.dt_s, 2)}
        v = sc.v0_mps
        v_lo = max(0.01, v - 0.5 * f.a_max_mps2 * f.horizon_s)
        v_hi = min(v + f.a_max_mps2 / 7.0 * f.horizon_s, f.v_limit_mps, f.v_max_mps)
        n_v = 3
        for _ in range(f.sampling_level):  # VelocitySampling: 3, 5, 9, ... speeds
            n_v = 2 * n_v - 1
        v1 = set(np.linspace(v_lo, max(v_lo, v_hi), n_v)) | {sd}
        d1 = {d}
        lanes = [sc.lane0]
        if not in_no_lane_change(obs, sc.s0_m) and sc.v0_mps >= self.params.lane_change_min_speed_mps:
            lanes += [sc.lane0 - 1, sc.lane0 + 1]
        ahead = sc.s0_m + max(10.0, v * f.horizon_s)
        for o in lanes:
            c = band_centre(sc, o, sc.s0_m)
            if c is not None and band_centre(sc, o, ahead) is not None:
                d1.add(c)
        rows = itertools.product(
            [0.0], sorted(t1), [s], [sd], [sdd], sorted(v1), [0.0], [d], [dd], [ddd], sorted(d1), [0.0], [0.0]
        )
        return np.array(list(rows), dtype=np.float64)

    def _predictions(self, obs: Observation, sc: Scene) -> dict[int, Any]:
        """The agents' nominal predictions (planner.agent_prediction's constant-speed motion along their
        paths) as Frenetix's PredictedObjects; the position covariance grows with the spread of
        the +-accel_uncertainty predictions."""
        f, p = self.own, self.params
        n = int(round(f.horizon_s / f.dt_s)) + 1
        t = np.arange(n) * f.dt_s
        t_a = np.minimum(t, p.accel_uncertainty_duration_s)
        spread = 0.5 * p.accel_uncertainty_mps2 * t_a * t_a + p.accel_uncertainty_mps2 * t_a * (t - t_a)
        out: dict[int, Any] = {}
        keep = set(sc.agent_ids)
        for k, ag in enumerate(obs.agents):
            if ag.id not in keep:
                continue
            u, _ = predict_along_path(0.0, ag.v_mps, (0.0,), t)
            x, y, h = along_polyline(
                np.asarray(ag.path.x, dtype=float), np.asarray(ag.path.y, dtype=float), u[0]
            )
            poses = []
            for i in range(n):
                c, s_ = math.cos(h[i]), math.sin(h[i])
                sl, sw = f.position_sigma_m + spread[i], f.position_sigma_m
                cov = np.zeros((6, 6))
                cov[0, 0] = (c * sl) ** 2 + (s_ * sw) ** 2
                cov[1, 1] = (s_ * sl) ** 2 + (c * sw) ** 2
                cov[0, 1] = cov[1, 0] = c * s_ * (sl * sl - sw * sw)
                quat = np.array([0.0, 0.0, math.sin(h[i] / 2.0), math.cos(h[i] / 2.0)])
                poses.append(
                    frenetix.PoseWithCovariance(np.array([x[i], y[i], 0.0]), quat, np.asfortranarray(cov))
                )
            out[k] = frenetix.PredictedObject(k, poses, float(ag.length_m), float(ag.width_m))
        return out

    def _desired_speed(self, obs: Observation, sc: Scene) -> float:
        """The velocity planner (module docstring)."""
        f, p = self.own, self.params
        env = speed_envelope(sc.vd_grid, sc.vd_ds, p.idm.b_comf_mps2)
        i = min(max(int((sc.s0_m - sc.vd_s0) / sc.vd_ds), 0), len(env) - 1)
        v_goal = float(env[i])
        v = sc.v0_mps
        go = free_profile(sc, v_goal, p.idm, sc.n_steps * sc.n_sub + 1)
        stops = blocked_ahead(sc, sc.lane0, go)
        if stops:
            room = min(stops.values()) - sc.s0_m - p.gap_front_m - p.stop_line_margin_m
            v_goal = min(v_goal, math.sqrt(2.0 * f.stop_decel_mps2 * max(0.0, room)))
        lead = _leader(sc)
        if lead is not None:
            gap, v_l = lead
            b = f.a_max_mps2
            safety = (
                f.reaction_time_s * v
                + v * v / (2.0 * b)
                - max(v_l, 0.0) ** 2 / (2.0 * b)
                + f.buffer_time_s * v
            )
            v_goal = min(v_goal, max(0.0, v_l + (gap - safety) / f.ttc_norm_s))
        if v > 8.333:  # velocity_planner.py: no jumps beyond a third of the current speed
            v_goal = min(max(v_goal, 0.67 * v), 1.33 * v)
        return max(0.0, v_goal)

    def _trajectory(self, frame: FrenetFrame, sc: Scene, cand: Any) -> Trajectory:
        # copies: the binding's arrays are views into the sample, freed with its Python object
        c = cand.cartesian
        x, y, th, v, a, k = (
            np.array(getattr(c, n), dtype=float, copy=True) for n in ("x", "y", "theta", "v", "a", "kappa")
        )
        t = np.arange(len(x)) * self.own.dt_s
        s, d = frame.to_frenet_many(x, y)
        offs = np.array(list(sc.bands))
        centres = np.array([segs[0][2] for segs in sc.bands.values()])
        lane = offs[np.argmin(np.abs(np.asarray(d)[:, None] - centres[None, :]), axis=1)]
        return Trajectory(
            t_s=t,
            x_m=x,
            y_m=y,
            heading_rad=th,
            v_mps=np.maximum(v, 0.0),
            a_mps2=a,
            kappa_1pm=k,
            s_m=np.asarray(s, dtype=float),
            d_m=np.asarray(d, dtype=float),
            lane_offset=lane.astype(int),
        )


def _initial_state(obs: Observation, cosy: Any, f: FrenetixParams, sc: Scene, low: bool) -> tuple[float, ...]:
    """(s, s', s'', d, d', d'') of the ego in Frenetix's curvilinear frame (ComputeInitialState,
    with the steering angle of the ego's curvature)."""
    e = obs.ego
    sample = frenetix.TrajectorySample(
        x0=float(e.x_m),
        y0=float(e.y_m),
        orientation0=float(e.heading_rad),
        acceleration0=float(sc.a0_mps2),
        velocity0=float(sc.v0_mps),
    )
    steer = math.atan(f.wheelbase_m * sc.kappa0_1pm)
    _tf.ComputeInitialState(cosy, f.wheelbase_m, steer, low).evaluate_trajectory(sample)
    c = sample.curvilinear
    return tuple(
        float(np.asarray(v).reshape(-1)[0]) for v in (c.s, c.s_dot, c.s_ddot, c.d, c.d_dot, c.d_ddot)
    )


def _leader(sc: Scene) -> tuple[float, float] | None:
    """(gap, speed) of the nearest vehicle ahead in the ego's band now (nominal prediction)."""
    best = None
    for e in sc.occ[sc.lane0][0]:
        if e.kind == 0 and e.rear_nom_m >= sc.s0_m and (best is None or e.rear_nom_m - sc.s0_m < best[0]):
            best = (e.rear_nom_m - sc.s0_m, e.v_nom_mps)
    return best


def make(params: dict) -> FrenetixPlanner:
    """Factory for `--planner planner.peers.frenetix_peer:make` (params: FrenetixParams' fields)."""
    return FrenetixPlanner(None, FrenetixParams(**params))
