"""The closed loop: SUMO steps the world, the planner drives the ego, the trace is recorded.

One run = one scenario, one variant, one seed:
- SUMO runs at 0.1 s; every `planning_period_s` the runner builds an Observation
  (runner.sim.observe), calls `planner.plan(obs)` (wall clock measured here) and then executes that
  trajectory, sampled by time and linearly interpolated, until the next cycle: each step the ego
  is moved to the trajectory's pose at the end of the step (moveToXY keepRoute=2 + setSpeed).
  The trajectory is that of the front bumper; its heading is the bumper's direction of motion,
  and that is the angle SUMO gets (moveToXY weighs the angle when it maps the ego onto a lane).
  The box check poses the ego's body as SUMO poses its own vehicles: front bumper there, angle
  from the back position to the front, the back position being the point of the bumper's own
  driven trace one vehicle length behind (`BodyTrace`); with the bumper's tangent the rear swung
  1-2 m out of the lane on short, sharp internal lanes (docs/design/ego-body-pose.md).
  A lane change needs no special handling: once the executed trajectory puts the ego on the
  neighbour lane, SUMO maps it there and the next observation is built from that lane.
- variant `sumo`: SUMO's own models drive the ego; the same trace is recorded.
- background vehicles get the paper's random acceleration each step (runner.sim.sumo).
- the run ends at the goal (within `GOAL_TOLERANCE_M` of the route end, or SUMO removed the
  ego on arrival), at `duration_s` (status ok, goal not reached), or at the first collision of the
  ego: SUMO's getCollisions OR the oriented-box check (runner.sim.collisions) against every vehicle
  whose position shares a junction node with the ego's (`geometric_hits`). On that step the trace
  records the other vehicle's state (other_* columns, runner.eval.metrics).
- per planning cycle the trace records the plan's cost terms and fallback reason; two sidecar
  tables (runner.sim.recording: the vehicles around the ego, the plans) feed replays and the
  report's Figure 3; `write_steps` writes all three (runner.eval.traces).
- SUMO's ssm device watches the ego (runner.sim.ssm); its extremes are `RunOutcome.ssm`.
- `gui=True` runs sumo-gui through TraCI (libsumo has no GUI), `traci=True` the plain sumo
  binary through TraCI: the same commands, the same trajectory.
  A planner/observer/SUMO failure ends the run with status `error` and the reason.
"""

from __future__ import annotations

import contextlib
import gc
import math
import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from planner.api import check_plan_result
from planner.types import ScenarioInfo, Trajectory
from runner.eval.metrics import COST_TERM_COLUMNS, OTHER_COLUMNS, TRACE_COLUMNS
from runner.eval.traces import run_meta, write_trace
from runner.sim.body import BodyTrace
from runner.sim.contact import geometric_hits, ttc_to_leader, wait_excused
from runner.sim.observe import Observer, ObserverParams, OffRouteError
from runner.sim.planners import CLOSED_LOOP_MAX_EXPANSIONS, PlannerError, load_planner, planner_variants
from runner.sim.recording import (
    OTHERS_COLUMNS,
    PLANS_COLUMNS,
    PLANS_PERIOD_S,
    record_others,
    record_plan,
    thin_others,
)
from runner.sim.ssm import read_ssm, ssm_options
from runner.sim.sumo import EGO_ID, CollisionEvent, SumoConfig, SumoError, SumoSim, VehicleState
from runner.sim.traffic import write_traffic_routes

__all__ = [
    "CLOSED_LOOP_MAX_EXPANSIONS",
    "RunOutcome",
    "load_planner",
    "planner_variants",
    "run_scenario",
    "sample_trajectory",
    "write_steps",
]

SUMO_VARIANT = "sumo"
GOAL_TOLERANCE_M = 3.0
STEP_LENGTH_S = 0.1
# Background rule: a = min(a_max, gain * (v_allowed - v)) + U[-x, x] (runner.sim.sumo explains the
# tracking term; 0 gives the literal rule, under which stopped vehicles never get going again).
BACKGROUND_TRACKING_GAIN_1PS = 0.5


@dataclass(frozen=True, eq=False)
class RunOutcome:
    scenario: str
    variant: str
    seed: int
    steps: pd.DataFrame  # columns runner.eval.metrics.TRACE_COLUMNS, one row per simulation step
    status: str  # ok | collision | error  (timeouts are the batch's wall-clock limit)
    reason: str
    goal_reached: bool
    sim_time_s: float
    progress_m: float
    route_length_m: float
    desired_speed_mps: float
    wall_s: float
    collision_events: list[CollisionEvent] = field(default_factory=list)
    background_collisions: int = 0  # SUMO collisions not involving the ego (distinct pairs; should stay 0)
    others: pd.DataFrame | None = None  # runner.sim.recording.OTHERS_COLUMNS: vehicles near the ego
    plans: pd.DataFrame | None = None  # PLANS_COLUMNS: t_plan = cycle start, t absolute [s]
    ssm: dict[str, float] = field(default_factory=dict)  # runner.sim.ssm.SSM_COLUMNS
    # where the run happened (the trace's metadata: a replay draws this network's lanes)
    network: str = ""
    route: tuple[str, ...] = ()
    manifest: str = ""
    scenario_name: str = ""


def sample_trajectory(traj: Trajectory, t_s: float) -> tuple[float, float, float, float, float]:
    """(x, y, heading, v, a) at time t (relative to the plan), linear interpolation.

    Past the last sample the ego continues at the last speed along the last heading (a = 0).
    """
    t = np.asarray(traj.t_s, dtype=float)
    if len(t) == 0:
        raise ValueError("empty trajectory")
    h = _unwrap(np.asarray(traj.heading_rad, dtype=float))
    if t_s <= t[-1] or len(t) == 1:
        tt = min(max(t_s, t[0]), t[-1])
        return (
            float(np.interp(tt, t, traj.x_m)),
            float(np.interp(tt, t, traj.y_m)),
            float(np.interp(tt, t, h)),
            float(np.interp(tt, t, traj.v_mps)),
            float(np.interp(tt, t, traj.a_mps2)),
        )
    dt = t_s - t[-1]
    v = max(0.0, float(traj.v_mps[-1]))
    return (
        float(traj.x_m[-1] + v * dt * math.cos(h[-1])),
        float(traj.y_m[-1] + v * dt * math.sin(h[-1])),
        float(h[-1]),
        v,
        0.0,
    )


def _unwrap(p: np.ndarray) -> np.ndarray:
    """np.unwrap(p) for a 1-D array, without its ~20 us of overhead when it would correct nothing.

    np.unwrap zeroes the correction of every step with |diff| < pi; if that is every step, its
    result is p[0], then p[1:] + 0.0 (the cumulative sum of zero corrections): built here."""
    if len(p) > 1 and bool((np.abs(p[1:] - p[:-1]) < math.pi).all()):
        out = p + 0.0
        out[0] = p[0]
        return out
    return np.unwrap(p)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _traffic_scales(scenario: Any, traffic_scale: float) -> tuple[float, float]:
    """(factor for the generated vehicles_per_hour, SUMO --scale for the routes file).

    sumo_scenarios.suite.scenario_with already applies its scale to [traffic] and records it in
    `scenario.traffic_scale`; a plain loaded scenario has 1.0 there and gets `traffic_scale`.
    """
    applied = float(getattr(scenario, "traffic_scale", 1.0))
    if applied != 1.0:
        if traffic_scale not in (1.0, applied):
            raise ValueError(f"traffic_scale {traffic_scale} conflicts with the scenario's applied {applied}")
        return 1.0, applied
    return float(traffic_scale), float(traffic_scale)


@contextlib.contextmanager
def _gc_frozen() -> Iterator[None]:
    """Keep the objects that exist before the closed loop out of the cyclic GC's full collections.

    The sumolib networks (load_network's cache, the LaneGraph) are some 10^5 objects or more, and
    every full collection traversed all of them: ~0.2 s each, about one per 1000 steps (0.19 ms
    per step in 4 helsinki/a10kw/drt runs). gc.freeze() moves them to the permanent generation
    for the run, gc.unfreeze() hands them back. Skipped when the caller froze objects itself
    (unfreeze would release those too). Results do not change: only when garbage is collected.
    """
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def run_scenario(
    scenario: Any,
    variant: str,
    seed: int,
    out_dir: Path,
    planning_period_s: float = 0.1,
    traffic_scale: float = 1.0,
    run_name: str | None = None,
    gui: bool = False,
    *,
    planner: Any | None = None,
    traci: bool = False,
    planner_params: Any | None = None,
    observer_params: ObserverParams | None = None,
) -> RunOutcome:
    """Run one scenario in closed loop and return its trace and outcome (see module docstring).

    `scenario` is a sumo_scenarios.manifest.Scenario (duck-typed: name, network, routes,
    duration_s, ego, traffic, random_accel_mps2, traffic_scale). Raises ValueError for an
    unknown / unavailable variant or bad arguments before SUMO starts; every later failure is
    returned as status "error". `planner` (keyword) overrides the variant's planner (a
    `--planner` factory's, tests, scripted replays); `variant` is then only the label.
    `planner_params` (PlannerParams) configure a built-in variant's planner, `observer_params`
    the observer (a `--params` file, runner.sim.params_file).
    """
    wall0 = time.perf_counter()
    if planner is None and variant != SUMO_VARIANT:
        planner = load_planner(variant, params=planner_params)
    if planning_period_s < STEP_LENGTH_S - 1e-9:
        raise ValueError(f"planning_period_s must be >= the step {STEP_LENGTH_S} s, got {planning_period_s}")
    name = run_name or scenario.name
    work = _work_dir(Path(out_dir), name, seed, variant)
    cfg = _sumo_config(scenario, work, seed, traffic_scale, gui, traci)
    ego_spec = scenario.ego
    accel_amp = float(getattr(scenario, "random_accel_mps2", 1.0))
    rng = np.random.default_rng([int(seed), 2])  # background accelerations; traffic uses [seed, 1]
    rec = _Record()
    observer = Observer(
        scenario.network,
        tuple(ego_spec.route),
        ego_spec.desired_speed_mps,
        observer_params or ObserverParams(),
    )
    try:
        with _gc_frozen(), SumoSim(cfg) as sim:
            _drive(
                sim, scenario, variant, name, seed, planner, planning_period_s, observer, rng, accel_amp, rec
            )
            sim_time = sim.time_s()
    except PlannerError as e:
        rec.status, rec.reason = "error", str(e)
        sim_time = rec.rows[-1]["t"] if rec.rows else 0.0
    except (SumoError, OffRouteError) as e:
        rec.status, rec.reason = "error", f"{type(e).__name__}: {e}"
        sim_time = rec.rows[-1]["t"] if rec.rows else 0.0
    except Exception as e:  # a bug in observe/loop: keep the partial trace, keep the traceback
        (work / "traceback.txt").write_text(traceback.format_exc())
        rec.status, rec.reason = "error", f"{type(e).__name__}: {e} (traceback in {work / 'traceback.txt'})"
        sim_time = rec.rows[-1]["t"] if rec.rows else 0.0
    return _outcome(scenario, name, variant, seed, rec, observer, sim_time, work, wall0)


@dataclass(eq=False)
class _Record:
    """What a run collects; the loop fills it in place, so an exception keeps the partial trace."""

    rows: list[dict[str, Any]] = field(default_factory=list)  # one per step, TRACE_COLUMNS
    events: list[CollisionEvent] = field(default_factory=list)
    background_pairs: set[tuple[str, str]] = field(default_factory=set)
    others_rows: list[tuple[Any, ...]] = field(default_factory=list)
    plans_rows: list[tuple[float, ...]] = field(default_factory=list)
    status: str = "ok"
    reason: str = "duration reached"
    goal: bool = False
    progress: float = 0.0  # along the ego's route [m]


@dataclass(eq=False)
class _Command:
    """The planner-driven ego between steps: the plan it executes and what that commands."""

    traj: Trajectory | None
    t_plan: float  # when traj was planned
    t_plan_recorded: float  # the last cycle whose plan went into the plans sidecar
    v: float
    a: float
    body: BodyTrace
    h_body: float  # the body angle of the ego (box check; before the first plan its heading at insertion)


def _work_dir(out_dir: Path, name: str, seed: int, variant: str) -> Path:
    """The run's SUMO folder under out_dir, created, without an earlier run's ssm.xml."""
    # SUMO reads "host:port" in an output file name as a socket: a `--planner mod:make` label's
    # colon must not reach its paths
    work = out_dir / "sumo" / f"{name}__{seed}__{variant}".replace(":", "-")
    work.mkdir(parents=True, exist_ok=True)
    (work / "ssm.xml").unlink(missing_ok=True)  # a file left by an earlier run of this key
    return work


def _sumo_config(
    scenario: Any, work: Path, seed: int, traffic_scale: float, gui: bool, traci: bool
) -> SumoConfig:
    """SUMO's configuration of a run: the network, the manifest's routes and the generated
    background traffic (written into `work`) at the run's traffic scale, the ssm device on the ego."""
    vph_factor, routes_scale = _traffic_scales(scenario, traffic_scale)
    route_files: list[Path] = []
    if scenario.routes is not None:
        route_files.append(Path(scenario.routes))
    if scenario.traffic is not None:
        route_files.append(write_traffic_routes(scenario, work / "traffic.rou.xml", seed, scale=vph_factor))
    if scenario.routes is None:
        routes_scale = 1.0
    return SumoConfig(
        Path(scenario.network),
        tuple(route_files),
        seed=int(seed),
        step_length_s=STEP_LENGTH_S,
        error_log=work / "sumo-errors.log",
        demand_scale=routes_scale,
        gui=gui,
        traci=traci,
        extra_args=ssm_options(EGO_ID, work / "ssm.xml"),
    )


def _drive(
    sim: SumoSim,
    scenario: Any,
    variant: str,
    name: str,
    seed: int,
    planner: Any | None,
    planning_period_s: float,
    observer: Observer,
    rng: np.random.Generator,
    accel_amp: float,
    rec: _Record,
) -> None:
    """The closed loop from the ego's departure to the end of the run (module docstring); how it
    ended is in rec (status, reason, goal)."""
    ego_spec = scenario.ego
    ego = sim.add_ego(
        ego_spec.route,
        ego_spec.depart_lane,
        ego_spec.depart_pos_m,
        ego_spec.depart_speed_mps,
        controlled=planner is not None,
        desired_speed_mps=ego_spec.desired_speed_mps,
    )
    if planner is not None:
        # SUMO's angle of a vehicle inserted at a lane's start can be far off the lane
        # (runner.sim.observe: insertion_heading); the first cycle plans from the lane's direction
        ego = replace(ego, heading_rad=observer.insertion_heading(ego))
        reset_planner(planner, variant, _scenario_info(scenario, name, seed, planning_period_s))
    cmd = _Command(
        traj=None,
        t_plan=-math.inf,
        t_plan_recorded=-math.inf,
        v=ego.v_mps,
        a=ego.a_mps2 if planner is None else 0.0,
        body=BodyTrace(ego.x_m, ego.y_m, ego.heading_rad, ego.length_m),
        h_body=ego.heading_rad,
    )
    prev_a, prev_h = cmd.a, ego.heading_rad
    rec.progress = observer.progress_m(*observer.locate(ego))
    rec.rows.append(_row(sim, ego, cmd.a, 0.0, rec.progress, 0.0, [], []))
    record_others(sim, ego, rec.others_rows)
    while True:
        now = sim.time_s()
        if now >= scenario.duration_s - 1e-9:
            break
        plan_fig: dict[str, Any] = {}
        if planner is not None:
            planned = _command_step(sim, planner, variant, observer, cmd, now, planning_period_s, rec)
            if planned is None:
                break
            plan_fig = planned
        sim.apply_random_acceleration(rng, accel_amp, BACKGROUND_TRACKING_GAIN_1PS)
        sim.step()
        if not sim.has_vehicle(EGO_ID):
            _ego_left(sim, observer, rec)
            break
        if planner is not None:
            sim.keep_ego_route()
        ego = sim.vehicle(EGO_ID)
        if planner is not None and ego.v_mps != cmd.v:
            # the commanded speed is the ego's (SUMO reports 0 for a step when moveToXY
            # takes the ego over the end of a lane whose connections leave its route)
            ego = replace(ego, v_mps=max(0.0, cmd.v))
        a = cmd.a if planner is not None else ego.a_mps2
        try:
            rec.progress = observer.progress_m(*observer.locate(ego))
        except OffRouteError as e:
            rec.status, rec.reason = "error", str(e)
            break
        jerk = (a - prev_a) / STEP_LENGTH_S
        yaw_rate = _wrap(ego.heading_rad - prev_h) / STEP_LENGTH_S
        prev_a, prev_h = a, ego.heading_rad
        box_ego = ego if planner is None else replace(ego, heading_rad=cmd.h_body)
        if _record_step(sim, ego, box_ego, a, jerk, yaw_rate, plan_fig, rec):
            break
        if rec.progress >= observer.route_length_m - GOAL_TOLERANCE_M:
            rec.goal, rec.reason = True, "goal"
            break


def _command_step(
    sim: SumoSim,
    planner: Any,
    variant: str,
    observer: Observer,
    cmd: _Command,
    now: float,
    planning_period_s: float,
    rec: _Record,
) -> dict[str, Any] | None:
    """Plan if a cycle is due, then move the ego to the plan's pose at the end of this step.

    Returns the trace's planner columns of this step ({} between cycles), None if the run ends
    here (a planner error or a trajectory that is not finite: rec says which)."""
    plan_fig: dict[str, Any] = {}
    if cmd.traj is None or now - cmd.t_plan >= planning_period_s - 1e-6:
        # the previous plan, timed from this observation like every Trajectory
        prev = None if cmd.traj is None else replace(cmd.traj, t_s=cmd.traj.t_s - (now - cmd.t_plan))
        obs = observer.observe(
            sim,
            ego_speed_mps=cmd.v,
            ego_accel_mps2=cmd.a,
            ego_heading_rad=cmd.h_body if cmd.traj is None else None,  # Observer.insertion_heading
            previous=prev,
        )
        try:
            res, plan_fig = plan_cycle(planner, obs, variant)
        except PlannerError as e:
            rec.status, rec.reason = "error", str(e)
            return None
        cmd.traj, cmd.t_plan = res.trajectory, now
        if now - cmd.t_plan_recorded >= PLANS_PERIOD_S - 1e-6:
            cmd.t_plan_recorded = now
            record_plan(now, cmd.traj, rec.plans_rows)
    x, y, h, cmd.v, cmd.a = sample_trajectory(cmd.traj, now + STEP_LENGTH_S - cmd.t_plan)
    if not all(math.isfinite(q) for q in (x, y, h, cmd.v, cmd.a)):
        rec.status, rec.reason = "error", f"planner trajectory not finite at t={now:.1f} s"
        return None
    sim.move_ego(x, y, h, cmd.v)
    cmd.h_body = cmd.body.heading_to(x, y)
    return plan_fig


def _ego_left(sim: SumoSim, observer: Observer, rec: _Record) -> None:
    """The ego is gone after a step: it arrived (the goal) or SUMO removed it early (an error)."""
    if EGO_ID in sim.arrived_ids() or rec.progress >= observer.route_length_m - 4 * GOAL_TOLERANCE_M:
        rec.goal, rec.reason = True, "goal"
    else:
        rec.status, rec.reason = "error", "SUMO removed the ego before its route end"


def _record_step(
    sim: SumoSim,
    ego: VehicleState,
    box_ego: VehicleState,
    a: float,
    jerk: float,
    yaw_rate: float,
    plan_fig: dict[str, Any],
    rec: _Record,
) -> bool:
    """Record the step: its trace row, the vehicles around the ego, and the ego's collisions
    (SUMO's, and the box check of `box_ego`; SUMO collisions of other pairs are counted apart).
    True if the ego collided: the run ends with status collision."""
    sumo_hits = []
    for c in sim.collisions():
        if EGO_ID in (c.collider, c.victim):
            sumo_hits.append(c)
        else:
            rec.background_pairs.add((c.collider, c.victim))
    geo = geometric_hits(sim, box_ego)
    row = _row(sim, ego, a, jerk, rec.progress, yaw_rate, sumo_hits, geo)
    row.update(plan_fig)
    if sumo_hits or geo:
        row.update(_other_state(sim, sumo_hits, geo))
    rec.rows.append(row)
    record_others(sim, ego, rec.others_rows)
    if not (sumo_hits or geo):
        return False
    rec.events.extend(sumo_hits)
    t = sim.time_s()
    rec.events.extend(
        CollisionEvent(t, EGO_ID, vid, "geometric", ego.lane_id, ego.lane_pos_m, "geometric") for vid in geo
    )
    others = sorted({c.victim if c.collider == EGO_ID else c.collider for c in sumo_hits} | set(geo))
    rec.status = "collision"
    rec.reason = (
        f"ego collided with {', '.join(others)} at t={t:.1f} s (sumo: {len(sumo_hits)}, boxes: {len(geo)})"
    )
    return True


def _outcome(
    scenario: Any,
    name: str,
    variant: str,
    seed: int,
    rec: _Record,
    observer: Observer,
    sim_time: float,
    work: Path,
    wall0: float,
) -> RunOutcome:
    """The run's RunOutcome from what it recorded (the trace's integer and text columns typed)."""
    steps = pd.DataFrame(rec.rows, columns=list(TRACE_COLUMNS))
    ssm = read_ssm(work / "ssm.xml", EGO_ID)  # written when SUMO closed
    for col in ("planned", "fallback", "collisions", "collisions_geometric", "wait_excused"):
        steps[col] = steps[col].fillna(0).astype(int)
    for col in ("fallback_reason", "other_id", "other_lane"):
        steps[col] = steps[col].fillna("").astype(str)
    ego_spec = scenario.ego
    return RunOutcome(
        scenario=name,
        variant=variant,
        seed=int(seed),
        steps=steps,
        status=rec.status,
        reason=rec.reason,
        goal_reached=rec.goal,
        sim_time_s=float(sim_time),
        progress_m=float(rec.progress - (steps["s"].iloc[0] if len(steps) else 0.0)),
        route_length_m=float(observer.route_length_m),
        desired_speed_mps=float(ego_spec.desired_speed_mps),
        wall_s=time.perf_counter() - wall0,
        collision_events=rec.events,
        background_collisions=len(rec.background_pairs),
        others=thin_others(rec.others_rows, steps["t"].to_numpy(dtype=float)),
        plans=pd.DataFrame(rec.plans_rows, columns=list(PLANS_COLUMNS)),
        ssm=ssm,
        network=str(scenario.network),
        route=tuple(ego_spec.route),
        manifest=str(getattr(scenario, "manifest_path", "") or ""),
        scenario_name=str(scenario.name),
    )


def _row(
    sim: SumoSim,
    ego: VehicleState,
    a: float,
    jerk: float,
    s: float,
    yaw_rate: float,
    sumo_hits: list[CollisionEvent],
    geo: list[str],
) -> dict[str, Any]:
    row = dict(
        t=round(sim.time_s(), 6),
        x=ego.x_m,
        y=ego.y_m,
        heading=ego.heading_rad,
        v=ego.v_mps,
        a=a,
        jerk=jerk,
        lane=ego.lane_id,
        s=s,
        d=ego.lateral_offset_m,
        a_lat=ego.v_mps * yaw_rate,
        yaw_rate=yaw_rate,
        ttc_s=ttc_to_leader(sim, ego),
        collisions=len(sumo_hits),
        collisions_geometric=len(geo),
    )
    row.update(_ROW_DEFAULTS)
    row["wait_excused"] = wait_excused(sim, ego)
    return row


# The columns of a step row that planning cycles and collision steps fill in (built once)
_ROW_DEFAULTS: dict[str, Any] = dict(
    planned=0,
    plan_runtime_ms=math.nan,
    nodes_expanded=math.nan,
    nodes_generated=math.nan,
    fallback=0,
    plan_cost=math.nan,
    fallback_reason="",
    **dict.fromkeys(COST_TERM_COLUMNS, math.nan),
    **{c: ("" if c in ("other_id", "other_lane") else math.nan) for c in OTHER_COLUMNS},
)


def _scenario_info(scenario: Any, name: str, seed: int, planning_period_s: float) -> ScenarioInfo:
    return ScenarioInfo(
        scenario=name,
        route=tuple(scenario.ego.route),
        desired_speed_mps=float(scenario.ego.desired_speed_mps),
        planning_period_s=float(planning_period_s),
        time_budget_ms=float(planning_period_s) * 1e3,
        network=str(scenario.network),
        seed=int(seed),
        duration_s=float(scenario.duration_s),
    )


def reset_planner(planner: Any, label: str, info: ScenarioInfo) -> None:
    """Call the planner's `reset(info)` (planner.api) if it has one; PlannerError if it raises."""
    reset = getattr(planner, "reset", None)
    if reset is None:
        return
    try:
        reset(info)
    except Exception as e:
        raise PlannerError(f"planner {label!r} raised in reset(): {type(e).__name__}: {e}") from e


def plan_cycle(planner: Any, obs: Any, label: str) -> tuple[Any, dict[str, Any]]:
    """One planning cycle: plan(obs) timed here, checked (planner.api.check_plan_result), and the
    trace's planner columns from its stats (NaN for what the planner does not report).
    PlannerError (naming the planner and the time) if plan() raises or returns garbage."""
    t0 = time.perf_counter()
    try:
        res = planner.plan(obs)
    except Exception as e:  # the contract says never; a bug must not lose the run
        raise PlannerError(f"planner {label!r} raised {type(e).__name__}: {e} at t={obs.time_s:.1f} s") from e
    runtime_ms = (time.perf_counter() - t0) * 1e3
    why = check_plan_result(res)
    if why is not None:
        raise PlannerError(f"planner {label!r} returned an unusable plan at t={obs.time_s:.1f} s: {why}")
    stats = res.stats
    cost = float(stats.get("cost", math.nan))
    return res, dict(
        planned=1,
        plan_runtime_ms=runtime_ms,
        nodes_expanded=float(stats.get("nodes_expanded", math.nan)),
        nodes_generated=float(stats.get("nodes_generated", math.nan)),
        fallback=int(bool(res.fallback)),
        plan_cost=cost,
        fallback_reason=str(res.reason or ""),
        **_cost_terms(stats, cost),
    )


def _cost_terms(stats: Any, cost: float) -> dict[str, float]:
    """The plan's cost terms as trace columns cost_<term> (PlanResult.stats has them so named).

    NaN when the cycle has no optimal plan (non-finite cost: the fallback's terms are zeros that
    would drag the report's per-term means down) or the planner reports no such term."""
    if not math.isfinite(cost):
        return dict.fromkeys(COST_TERM_COLUMNS, math.nan)
    return {c: float(stats.get(c, math.nan)) for c in COST_TERM_COLUMNS}


def _other_state(sim: SumoSim, sumo_hits: list[CollisionEvent], geo: list[str]) -> dict[str, Any]:
    """other_* columns of a collision step: SUMO's first collider/victim, else the first box partner."""
    oid = next((c.victim if c.collider == EGO_ID else c.collider for c in sumo_hits), geo[0] if geo else "")
    out: dict[str, Any] = {"other_id": oid}
    if oid and sim.has_vehicle(oid):
        o = sim.vehicle(oid)
        out.update(
            other_x=o.x_m,
            other_y=o.y_m,
            other_heading=o.heading_rad,
            other_v=o.v_mps,
            other_length=o.length_m,
            other_width=o.width_m,
            other_lane=o.lane_id,
        )
    return out


def write_steps(outcome: RunOutcome, path: Path) -> Path:
    """Write the step trace and its sidecars (runner.eval.traces: parquet, or CSV by the suffix of
    `path`); the parquet metadata names the run, its network and route (a replay needs them)."""
    meta = run_meta(
        scenario=outcome.scenario,
        scenario_name=outcome.scenario_name or outcome.scenario,
        seed=outcome.seed,
        variant=outcome.variant,
        network=outcome.network,
        route=outcome.route,
        manifest=outcome.manifest,
        step_length_s=STEP_LENGTH_S,
        status=outcome.status,
        reason=outcome.reason,
    )
    empty = {"others": OTHERS_COLUMNS, "plans": PLANS_COLUMNS}
    sidecars = {
        name: df if df is not None else pd.DataFrame(columns=list(empty[name]))
        for name, df in (("others", outcome.others), ("plans", outcome.plans))
    }
    return write_trace(path, outcome.steps, sidecars, meta)
