"""The cost terms of J = w_f j_f + w_c j_c + w_v j_v + w_a j_a + w_jerk j_jerk + w_lc j_lc.

Costs belong to edges (graph step k -> k+1 of length dt). Terms sampled along the edge are the
mean over its fine samples m = 1..n (t_k + m h, h = collision_check_step_s; the start sample
belongs to the previous edge), and the edge cost is

    J_edge = dt * (w_f mean(j_f) + w_v mean(j_v) + w_a mean(j_a) + w_jerk mean(j_jerk))
             + dt * w_c j_c(t_{k+1}) + w_lc j_lc

(courtesy is evaluated at the edge's end node; the lane-change term once per started change).
The root's edges also pay w_consistency j_cons (`consistency_cost`), booked in the jerk term.
Every term is >= 0, so the cost-to-go is >= 0 and h_0 = 0 is admissible; j_cons belongs to the
root's edges only, so no node's cost-to-go contains it and every heuristic stays admissible.
"""

from __future__ import annotations

import math

import numpy as np

from planner.jit import leaf, to_record
from planner.models.idm import IDMParams, idm_accel
from planner.params import CostWeights
from planner.types import CostTerms

__all__ = [
    "acceleration_cost",
    "consistency_cost",
    "consistency_term",
    "courtesy_cost",
    "edge_terms",
    "edge_terms_into",
    "following_cost",
    "follower_accelerations",
    "follower_deceleration",
    "jerk_cost",
    "lane_change_cost",
    "sum_terms",
    "velocity_cost",
]


@leaf
def following_cost(gap_m, v_mps, s0_m, headway_s):
    """j_f = max(0, 1 - g / (s0 + tau v))^2  [-], in [0, 1] for g >= 0.

    g: bumper gap to the leader's worst-case (slowest) prediction [m]; the desired space-time
    distance s0 + tau v grows with the ego's speed v. Zero at or beyond the desired gap, 1 at
    contact. Decreasing in g, increasing in v (used by the heuristic's lower bound).
    """
    des = s0_m + headway_s * (v_mps if v_mps > 0.0 else 0.0)
    x = 1.0 - gap_m / des
    return x * x if x > 0.0 else 0.0


def follower_deceleration(
    v_f_mps: float,
    gap_f_m: float,
    v_ego_mps: float,
    v_des_f_mps: float,
    ahead: tuple[float, float] | None,
    idm: IDMParams,
) -> tuple[float, float]:
    """(a_ref, a_ego) [m/s^2] of the vehicle behind the ego (Speidel 2019).

    a_ego = IDM(v_f, gap_f, v_ego): its response with the ego as leader; a_ref = its response
    without the ego: to `ahead` = (gap [m], speed [m/s]) of the next vehicle beyond the ego, or
    free road. The courtesy cost is the deceleration the ego adds, see `courtesy_cost`.
    """
    gap, v = (math.inf, 0.0) if ahead is None else (float(ahead[0]), float(ahead[1]))
    a_ref, a_ego = follower_accelerations(
        float(v_f_mps), float(gap_f_m), float(v_ego_mps), float(v_des_f_mps), gap, v, to_record(idm)
    )
    return float(a_ref), float(a_ego)


@leaf
def follower_accelerations(v_f, gap_f, v_ego, v_des_f, ahead_gap, ahead_v, idm):
    """(a_ref, a_ego) of `follower_deceleration`; ahead_gap = inf: free road; idm: IDMParams's record."""
    return idm_accel(v_f, v_des_f, ahead_gap, ahead_v, idm), idm_accel(v_f, v_des_f, gap_f, v_ego, idm)


@leaf
def courtesy_cost(a_ref_mps2, a_ego_mps2):
    """j_c = max(0, a_ref - a_ego)^2  [(m/s^2)^2]: the square of the deceleration the ego imposes
    on its follower (its IDM response to the ego, relative to its response without the ego)."""
    x = a_ref_mps2 - a_ego_mps2
    return x * x if x > 0.0 else 0.0


def velocity_cost(v_mps: float, v_d_mps: float) -> float:
    """j_v = (v - v_d)^2  [(m/s)^2]; v_d is the desired speed at the ego's s (curvature-limited)."""
    x = v_mps - v_d_mps
    return x * x


def acceleration_cost(a_mps2: float) -> float:
    """j_a = a^2  [(m/s^2)^2]."""
    return a_mps2 * a_mps2


def jerk_cost(jerk_mps3: float) -> float:
    """j_jerk = jerk^2  [(m/s^3)^2]. For a constant-jerk edge exact; otherwise the mean of the
    squared finite-difference jerk over the fine samples, which is >= ((a_{k+1} - a_k) / dt)^2
    (Jensen), the bound the heuristic uses."""
    return jerk_mps3 * jerk_mps3


def consistency_cost(a_end_mps2: float, a_previous_mps2: float | None) -> float:
    """j_cons = (a_1 - a_prev)^2  [(m/s^2)^2] for an edge from the root: a_1 its end
    acceleration, a_prev the previous cycle's planned acceleration at the same time (None: no
    previous plan, 0).

    Why: the ego executes only the first 0.1 s of each plan, moving towards the new first edge's
    end acceleration. Where several first edges cost nearly the same, the optimum flips between
    them from one cycle to the next, and each flip is a jerk the cost function never saw
    (docs/experiments/2026-12-17-jerk-sources.md). This term prices a change of plan like the
    jerk it causes; a plan that was right stays the cheaper one. Safety is untouched: it is a
    cost, never a constraint."""
    if a_previous_mps2 is None:
        return 0.0
    return float(consistency_term(float(a_end_mps2), float(a_previous_mps2)))


@leaf
def consistency_term(a_end_mps2, a_previous_mps2):
    """(a_1 - a_prev)^2 of `consistency_cost` (a previous plan exists)."""
    x = a_end_mps2 - a_previous_mps2
    return x * x


def lane_change_cost(started: bool) -> float:
    """j_lc = 1 for an edge that starts a lane change, else 0  [-]."""
    return 1.0 if started else 0.0


def edge_terms(
    w: CostWeights,
    dt_s: float,
    mean_f: float,
    j_c: float,
    mean_v: float,
    mean_a: float,
    mean_jerk: float,
    started_lc: bool,
) -> tuple[float, float, float, float, float, float]:
    """The weighted terms (following, courtesy, velocity, acceleration, jerk, lane change) of one
    edge (module docstring); their sum is J_edge."""
    out = np.empty(6)
    edge_terms_into(to_record(w), float(dt_s), float(mean_f), float(j_c), float(mean_v), float(mean_a),
                    float(mean_jerk), bool(started_lc), out)
    return tuple(out.tolist())


@leaf
def edge_terms_into(w, dt_s, mean_f, j_c, mean_v, mean_a, mean_jerk, started_lc, out):
    """`edge_terms` into out[0:6] (w: CostWeights's record)."""
    out[0] = dt_s * w.w_f * mean_f
    out[1] = dt_s * w.w_c * j_c
    out[2] = dt_s * w.w_v * mean_v
    out[3] = dt_s * w.w_a * mean_a
    out[4] = dt_s * w.w_jerk * mean_jerk
    out[5] = w.w_lc * (1.0 if started_lc else 0.0)


def sum_terms(edges: list[tuple[float, float, float, float, float, float]]) -> CostTerms:
    """CostTerms of a path from its edges' weighted terms."""
    f = c = v = a = j = lc = 0.0
    for e in edges:
        f += e[0]
        c += e[1]
        v += e[2]
        a += e[3]
        j += e[4]
        lc += e[5]
    return CostTerms(following=f, courtesy=c, velocity=v, acceleration=a, jerk=j, lane_change=lc)
