"""Intelligent Driver Model (Treiber, Hennecke, Helbing 2000).

    a = a_max [1 - (v / v0)^delta - (s* / s)^2]                       [m/s^2]
    s* = s0 + max(0, v T + v (v - v_l) / (2 sqrt(a_max b)))           [m]

v: own speed [m/s], v0: desired speed [m/s], s: bumper-to-bumper gap to the leader [m],
v_l: leader speed [m/s], T: time headway [s], s0: standstill gap [m], b: comfortable braking
[m/s^2]. Without a leader (gap = inf) only the free-road term remains.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.jit import leaf, to_record

__all__ = ["IDMParams", "idm_accel", "idm_acceleration", "idm_equilibrium_gap"]


@dataclass(frozen=True)
class IDMParams:
    """IDM parameters (Treiber 2000).

    a_max_mps2: maximal acceleration [m/s^2]; b_comf_mps2: comfortable deceleration [m/s^2];
    time_headway_s: desired time gap T [s]; s0_m: standstill gap [m]; delta: free-road exponent [-];
    a_floor_mps2: the result is never below this [m/s^2] (IDM's interaction term is unbounded
    as the gap goes to 0; a real vehicle cannot brake harder than about 9 m/s^2). Also the
    value returned for a gap <= 0 (overlap: brake as hard as possible).
    """

    a_max_mps2: float = 1.5
    b_comf_mps2: float = 2.0
    time_headway_s: float = 1.5
    s0_m: float = 2.0
    delta: float = 4.0
    a_floor_mps2: float = -9.0


_DEFAULT = IDMParams()


@leaf
def idm_accel(v, v_desired, gap_m, v_leader, p):
    """IDM acceleration [m/s^2] (module docstring), clipped below at p.a_floor_mps2; p is an
    IDMParams's record (planner.jit.to_record), v_leader the leader's speed (unused without a leader, gap_m = inf).

    gap_m <= 0 returns p.a_floor_mps2. v_desired <= 0 means "stop": the free-road term becomes
    -b_comf while moving (0 at standstill), so the vehicle brakes comfortably to rest. Negative
    v is treated as 0."""
    if gap_m <= 0.0:
        return p.a_floor_mps2
    if v < 0.0:
        v = 0.0
    a_max = p.a_max_mps2
    if v_desired > 0.0:
        free = a_max * (1.0 - (v / v_desired) ** p.delta)
    else:
        free = -p.b_comf_mps2 if v > 0.0 else 0.0
    if gap_m == math.inf:
        acc = free
    else:
        x = v * p.time_headway_s + v * (v - v_leader) / (2.0 * math.sqrt(a_max * p.b_comf_mps2))
        s_star = p.s0_m + (x if x > 0.0 else 0.0)
        ratio = s_star / gap_m
        acc = free - a_max * ratio * ratio
    return acc if acc > p.a_floor_mps2 else p.a_floor_mps2


def idm_acceleration(
    v: float,
    v_desired: float,
    gap_m: float = math.inf,
    v_leader: float | None = None,
    p: IDMParams = _DEFAULT,
) -> float:
    """`idm_accel` with IDMParams; v_leader None with a finite gap means a standing obstacle
    (v_l = 0)."""
    vl = 0.0 if v_leader is None else float(v_leader)
    return float(idm_accel(float(v), float(v_desired), float(gap_m), vl, to_record(p)))


def idm_equilibrium_gap(v: float, v_desired: float, p: IDMParams = _DEFAULT) -> float:
    """Steady-following gap [m] at speed v behind a leader at the same speed:
    s_e = (s0 + v T) / sqrt(1 - (v / v0)^delta); inf for v >= v0.
    """
    x = 1.0 - (v / v_desired) ** p.delta if v_desired > 0 else 0.0
    return (p.s0_m + v * p.time_headway_s) / math.sqrt(x) if x > 0 else math.inf
