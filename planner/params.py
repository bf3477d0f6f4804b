"""Parameters of the behavior planner: frozen dataclasses, units in the field names.

`PlannerParams` composes the parameters of the models (IDM, MOBIL, Pure Pursuit, the
jerk-limited velocity profile, the fallback) with the planner's own: graph step and horizon,
action set, safety margins, cost weights (`CostWeights`) and the search deadline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from planner.fallback import FallbackParams
from planner.models.idm import IDMParams
from planner.models.mobil import MOBILParams
from planner.models.pure_pursuit import LateralLimits, PurePursuitParams
from planner.models.transitions import VelocityLimits

__all__ = ["CostWeights", "PlannerParams"]


@dataclass(frozen=True)
class CostWeights:
    """Weights of J = w_f j_f + w_c j_c + w_v j_v + w_a j_a + w_jerk j_jerk + w_lc j_lc.

    The terms (planner/costs.py) are per-edge means over the edge's fine samples, in the units
    noted there: j_f [-] in [0, 1], j_c [(m/s^2)^2], j_v [(m/s)^2], j_a [(m/s^2)^2],
    j_jerk [(m/s^3)^2], j_lc [-] (1 per started lane change). Each edge lasts dt, so the
    weights are "per second of driving".

    w_consistency weighs the replanning jerk of the first edge (costs.consistency_cost): the
    change of its end acceleration against the previous cycle's plan at the same time. It is
    booked in the jerk term (CostTerms has the paper's six terms); 0 switches it off.
    w_leave (not in the paper, docs/deviations.md) makes a lane change out of a band that ends
    happen while there is room, not at the last feasible moment.
    """

    w_f: float = 4.0
    w_c: float = 2.0
    w_v: float = 0.3
    w_a: float = 0.5
    w_jerk: float = 0.5
    w_lc: float = 3.0
    w_consistency: float = 3.0
    # urgency of leaving a band that must be left (it ends before the path does: a lane that does
    # not lead on along the route): per second driven in it, times (1 - D / ramp)^2 with D the
    # distance to its end (PlannerParams.leave_ramp_*); booked in the lane-change term
    w_leave: float = 2.0


@dataclass(frozen=True)
class PlannerParams:
    """All parameters of one planner instance (defaults: the paper's values where it has them)."""

    # Graph.
    dt_s: float = 1.0  # graph step [s]
    horizon_s: float = 10.0  # planning horizon t_hor [s]
    collision_check_step_s: float = 0.2  # fine step of forward simulation and checks [s] (<= 0.2)
    # Graph nodes at fixed instants of the observation clock (Observation.time_s): the root's
    # edges last until the next multiple of dt_s (rounded down to the fine step), every later
    # edge dt_s, so that the next cycle can start a manoeuvre at the instant the previous plan
    # started it (docs/design/clock-steps.md). False: every edge dt_s.
    clock_steps: bool = True
    # with clock_steps, a root closer than this to the next such instant has edges up to the
    # one after (they last up to dt_s + this) [s]
    root_step_min_s: float = 0.8
    deadline_ms: float = 100.0  # search wall-clock budget [ms]; then the fallback is returned
    # Deterministic search budget: at most this many node expansions, then the fallback
    # (reason "budget"); 0 = unlimited. Closed-loop evaluation runs use it instead of the
    # wall-clock deadline so that a run reproduces whatever the machine load (runner/sim/loop.py).
    max_expansions: int = 0
    # Longitudinal actions.
    accel_targets_mps2: tuple[float, ...] = (-2.0, -1.0, 0.0, 1.0, 2.0)
    max_accel_change_mps2: float = 1.9  # |a_{k+1} - a_k| bound for acceleration targets [m/s^2]
    idm_exclusion_mps2: float = 0.5  # while following, expand a_i only if |a_i - a_idm| > this
    idm_min_accel_mps2: float = -3.0  # the IDM target is clipped to >= this [m/s^2]
    follow_range_m: float = 60.0  # a leader closer than max(this, follow_time_s v) => car-following
    follow_time_s: float = 5.0  # [s]
    # Lateral / kinematics.
    # along the path the desired speed rises at most as fast as accelerating at this allows
    # (prediction._ramp_up; inf: the pointwise limits) [m/s^2]
    desired_speed_ramp_mps2: float = 1.5
    # ... and falls before a lower one ahead at most as fast as braking at this (prediction.
    # _ramp_down; inf: the pointwise limits) [m/s^2]
    desired_speed_ramp_down_mps2: float = math.inf
    # the desired speed before a must-stop line falls as a stop there at this deceleration would
    # (v_d(s) <= sqrt(2 b (s_stop - s))); 0 = off [m/s^2]
    stop_line_desired_decel_mps2: float = 0.0
    lat_accel_comfort_mps2: float = 3.0  # curvature speed limit v_d <= sqrt(this / |kappa|) (~0.3 g, comfortable)
    lat_accel_max_mps2: float = 6.0  # hard limit v^2 |kappa| <= this on lane-keeping edges
    # kappa of both limits: heading change over this window (prediction._smooth_curvature) [m]
    curvature_window_m: float = 15.0
    lane_change_done_m: float = 0.25  # |d - d_target| below this ends a lane change [m]
    # ... and, for a root's child, with the heading off the path by at most this [rad] (a root
    # off by more is in a lateral manoeuvre, prediction.lateral_manoeuvre_running)
    lane_change_done_rad: float = 0.05
    # lane changes start only at least this fast [m/s]; 0: also from standstill (Pure Pursuit
    # needs 11-15 m of travel for a 3.2 m lane at 1-3 m/s, and its centre crosses the lane
    # boundary after 6-8 m: `leave_room_m` keeps that room before a lane end)
    lane_change_min_speed_mps: float = 0.0
    # a band that must be left (it ends before the path): its urgency (CostWeights.w_leave)
    # ramps up over max(leave_ramp_min_m, leave_ramp_s v) before its end, and lane keeping in it
    # stops leave_room_m before its end (beyond, only a lane change leaves it)
    leave_ramp_s: float = 20.0  # [s]
    leave_ramp_min_m: float = 100.0  # [m]
    leave_room_m: float = 10.0  # [m]
    # the trajectory of a new plan continues the previous plan's jerk (planner.trajectory,
    # initial_jerk) while the ego is on that plan. Off: on 20 paired runs of subset40
    # (2026-12-20) it raised the per-run squared jerk (median ratio on/off 1.17, mean 0.272
    # against 0.233; docs/experiments/2026-12-20-freezes.md)
    stitch_jerk: bool = False
    # At rest where the ego is now, only an overlap with an entry's worst case is a collision
    # (not the safety gaps, not the stopping check: standing still cannot be made safer), and
    # the heuristics' position bounds never lie behind the root's s (search/edges.py _at_rest).
    # A follower first seen in the ego's band behind its rear is never its leader there
    # (agent_prediction: rear flag 2). Both off: on the default suite (2026-12-21, proposed,
    # docs/experiments/2026-12-21-fallbacks-at-rest.md) they cut the runs with a fallback cycle
    # from 128 to 94 and the median squared jerk of goal runs from 0.199 to 0.167, but two runs
    # then stood off their lane's centre for good (goals 250 -> 248) and one was hit by a car
    # changing lanes into the creeping ego (collision runs 0 -> 1)
    at_rest_overlap_only: bool = False
    follower_never_leader: bool = False
    lane_center_snap_m: float = 0.3  # root |d - d_center| below this counts as lane keeping [m]
    # A lane-change edge stays between the origin and target centres (and its start d), this much
    # beyond, and never runs backwards along the path. Without it a Pure Pursuit rollout in a
    # roundabout left both bands (18 m off the path, where no band checks it) and went backwards:
    # a "cheaper" plan off the road, which h_all rightly does not foresee (it assumes progress
    # along the bands); math.inf switches the corridor (both parts) off [m]
    lane_change_corridor_m: float = 1.0
    # Safety margins (collision checks against every prediction).
    # Min. bumper gap to a vehicle / virtual obstacle ahead: gap_front_m + gap_front_time_s * v
    # (v the ego's speed at the checked sample). At standstill only gap_front_m: a speed-independent
    # 2 m made every cycle "no_solution" once the ego had come to rest (IDM, SUMO leader stopping,
    # fallback) closer than 2 m behind a standing leader -- standing still itself was a
    # "collision". The speed term keeps ~2 m at 10 m/s. h_all uses gap_front_m (a lower bound).
    gap_front_m: float = 1.0  # [m]
    gap_front_time_s: float = 0.1  # [s]
    gap_rear_m: float = 1.0  # min. gap behind the ego's rear to a vehicle it pulls in front of [m]
    lat_margin_m: float = 0.3  # lateral margin added to the half widths [m]
    terminal_decel_mps2: float = 3.0  # every node can stop behind its leader's worst case with this [m/s^2]
    stop_line_margin_m: float = 1.0  # the ego's front stays this far before a must-stop line [m]
    stop_sign_release_m: float = 1.0  # a stop sign is passed once the ego is this close to its stop point [m]
    # Predictions.
    accel_uncertainty_mps2: float = 1.0  # agents: predictions at a = 0 and a = +-this [m/s^2]
    accel_uncertainty_duration_s: float = 2.0  # ... held this long, then constant speed [s]
    waiting_speed_mps: float = 1.0  # a yielding agent slower than this stays out of the ego's lanes [m/s]
    # an agent slower than red_wait_speed_mps within red_wait_range_m of a red light it faces
    # (Agent.stop_m) is predicted to stop at its line (agent_prediction._stop_at)
    red_wait_speed_mps: float = 2.0  # [m/s]
    red_wait_range_m: float = 10.0  # [m]
    yield_buffer_s: float = 1.0  # conflict zone blocked this long before / after the agent [s]
    # An agent that should yield to the ego but, at its speed, would have to brake harder than
    # this to stay out of the ego's lanes (its first nominal sample there crosses them) keeps its
    # crossing samples as obstacles, where the ego can still stop before them at
    # terminal_decel_mps2 (agent_prediction.add_agent). Dropping them,
    # the ego accelerated into a junction in front of a car arriving at 11 m/s that never slowed
    # (SUMO's foes do not always see the moved ego): no plan 0.6 s before the collision
    # (drt_junction_3 x1.5 s2); inf: off [m/s^2]
    yield_decel_max_mps2: float = 4.0
    aligned_heading_rad: float = 0.6  # |heading difference| below this: driving along a band
    relevance_radius_m: float = 250.0  # agents farther from the ego than this are ignored [m]
    # Following cost: desired gap s0 + tau v.
    follow_gap_s0_m: float = 4.0  # [m]
    follow_headway_s: float = 1.8  # [s]
    # Models.
    idm: IDMParams = field(default_factory=IDMParams)
    mobil: MOBILParams = field(default_factory=MOBILParams)
    # MOBIL judges a lane change on the scene predicted this far ahead (ego at constant speed, the
    # others' nominal predictions), about when the ego enters the target lane: Pure Pursuit needs
    # ~2 s to reach the lane boundary. Judged on the present scene, a change behind a vehicle
    # passing in the target lane was vetoed until it had passed ("overlap"), and on a motorway the
    # ego then started its overtaking so late that it met the slow leader mid-change with no
    # plan left (a10kw_lanechange_3/4: emergency braking between two lanes). The search's collision
    # checks of every lane-change edge still decide whether the change is safe [s]
    mobil_anticipation_s: float = 1.0
    pure_pursuit: PurePursuitParams = field(default_factory=PurePursuitParams)
    lateral: LateralLimits = field(default_factory=LateralLimits)
    velocity: VelocityLimits = field(default_factory=VelocityLimits)
    fallback: FallbackParams = field(default_factory=FallbackParams)
    weights: CostWeights = field(default_factory=CostWeights)

    def __post_init__(self) -> None:
        if not 0.0 < self.collision_check_step_s <= 0.2 + 1e-12:
            raise ValueError(
                f"collision_check_step_s must be in (0, 0.2] s, got {self.collision_check_step_s}"
            )
        if self.dt_s <= 0 or self.horizon_s < self.dt_s:
            raise ValueError(f"need 0 < dt_s <= horizon_s, got dt_s={self.dt_s}, horizon_s={self.horizon_s}")
        n = self.dt_s / self.collision_check_step_s
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"dt_s ({self.dt_s}) must be a multiple of collision_check_step_s")
        k = self.horizon_s / self.dt_s
        if abs(k - round(k)) > 1e-9:
            raise ValueError(f"horizon_s ({self.horizon_s}) must be a multiple of dt_s ({self.dt_s})")

    @property
    def n_steps(self) -> int:
        """Graph steps T = horizon / dt."""
        return int(round(self.horizon_s / self.dt_s))

    @property
    def n_sub(self) -> int:
        """Fine samples per graph step."""
        return int(round(self.dt_s / self.collision_check_step_s))

    def root_samples(self, time_s: float) -> int:
        """Fine samples of the root's edges for an observation at time_s: n_sub, or with
        clock_steps the whole fine steps up to the next multiple of dt_s, or, where those are
        fewer than one fine step or root_step_min_s, up to the one after. With a 0.1 s cycle and
        0.2 s fine steps the nodes of even cycles lie at whole seconds, those of odd cycles
        0.1 s earlier."""
        n = self.n_sub
        if not self.clock_steps or not math.isfinite(time_s):
            return n
        h = self.collision_check_step_s
        left = self.dt_s - math.fmod(time_s, self.dt_s) % self.dt_s  # (0, dt]
        m = min(n, int(math.floor(left / h + 1e-6)))
        return m + n if (m < 1 or m * h < self.root_step_min_s - 1e-9) else m


