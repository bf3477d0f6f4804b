"""MOBIL lane-change decision (Kesting, Treiber, Helbing 2007), on IDM accelerations.

    safe:      a_new_follower_after >= -b_safe     (and a_ego_after >= -b_safe, see below)
    incentive: (a_ego_after - a_ego_now)
               + politeness [(a_new_follower_after - a_new_follower_now)
                             + (a_old_follower_after - a_old_follower_now)]          [m/s^2]
    change:    safe and incentive > threshold + bias(direction)

"now" is the situation with the ego in its current lane, "after" the one with the ego in the
target lane. new follower: the vehicle behind the ego in the target lane; old follower: the
one behind the ego in its current lane (its situation improves when the ego leaves).
The keep-right bias (Kesting's asymmetric rule): a change to the left (direction = +1) needs
threshold + bias, one to the right (direction = -1) threshold - bias, direction 0 threshold.
In addition to Kesting's criterion `safe` requires that the ego itself need not brake harder
than b_safe behind its new leader.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.models.idm import IDMParams, idm_acceleration

__all__ = ["MOBILParams", "MobilDecision", "mobil_decision", "mobil_lane_change"]


@dataclass(frozen=True)
class MOBILParams:
    """politeness [-] (0 egoistic .. 1 altruistic), threshold_mps2 [m/s^2]: minimal advantage,
    b_safe_mps2 [m/s^2]: largest deceleration a change may impose (positive),
    keep_right_bias_mps2 [m/s^2]: extra threshold for left changes, less for right ones."""

    politeness: float = 0.3
    threshold_mps2: float = 0.2
    b_safe_mps2: float = 4.0
    keep_right_bias_mps2: float = 0.0


@dataclass(frozen=True)
class MobilDecision:
    safe: bool
    incentive_mps2: float
    change: bool


_DEFAULT = MOBILParams()
_DEFAULT_IDM = IDMParams()


def mobil_decision(
    a_ego_now: float,
    a_ego_after: float,
    a_new_follower_now: float,
    a_new_follower_after: float,
    a_old_follower_now: float,
    a_old_follower_after: float,
    p: MOBILParams = _DEFAULT,
    direction: int = 0,
) -> MobilDecision:
    """MOBIL criterion on given accelerations [m/s^2] (module docstring). Pass 0 for absent
    followers (both now and after)."""
    safe = a_new_follower_after >= -p.b_safe_mps2 and a_ego_after >= -p.b_safe_mps2
    incentive = (a_ego_after - a_ego_now) + p.politeness * (
        (a_new_follower_after - a_new_follower_now) + (a_old_follower_after - a_old_follower_now)
    )
    bias = p.keep_right_bias_mps2 * (1 if direction > 0 else (-1 if direction < 0 else 0))
    return MobilDecision(safe, incentive, safe and incentive > p.threshold_mps2 + bias)


def _idm(v: float, v_des: float, leader: tuple[float, float] | None, idm: IDMParams) -> float:
    if leader is None:
        return idm_acceleration(v, v_des, math.inf, None, idm)
    return idm_acceleration(v, v_des, leader[0], leader[1], idm)


def mobil_lane_change(
    v_ego: float,
    v_desired: float,
    leader_now: tuple[float, float] | None,
    leader_target: tuple[float, float] | None,
    follower_now: tuple[float, float] | None,
    follower_target: tuple[float, float] | None,
    idm: IDMParams = _DEFAULT_IDM,
    p: MOBILParams = _DEFAULT,
    ego_length_m: float = 5.0,
    follower_v_desired_mps: float | None = None,
    direction: int = 0,
) -> MobilDecision:
    """MOBIL with IDM accelerations from gaps.

    leader_now / leader_target: (gap [m] ego front -> leader rear, leader speed [m/s]) in the
    current / target lane; follower_now / follower_target: (gap [m] follower front -> ego rear,
    follower speed [m/s]) in the current / target lane; None = no such vehicle.
    Followers' desired speed: follower_v_desired_mps, default their current speed (cruising).
    Old follower after the change follows the ego's current leader at
    gap_f + ego_length_m + gap_leader (free road without one); the new follower now follows the
    target-lane leader at gap_f + ego_length_m + gap_leader_target.
    """
    a_ego_now = _idm(v_ego, v_desired, leader_now, idm)
    a_ego_after = _idm(v_ego, v_desired, leader_target, idm)
    a_nf_now = a_nf_after = a_of_now = a_of_after = 0.0
    if follower_target is not None:
        gap_f, v_f = follower_target
        vd = v_f if follower_v_desired_mps is None else follower_v_desired_mps
        ahead = None if leader_target is None else (gap_f + ego_length_m + leader_target[0], leader_target[1])
        a_nf_now = _idm(v_f, vd, ahead, idm)
        a_nf_after = _idm(v_f, vd, (gap_f, v_ego), idm)
    if follower_now is not None:
        gap_f, v_f = follower_now
        vd = v_f if follower_v_desired_mps is None else follower_v_desired_mps
        ahead = None if leader_now is None else (gap_f + ego_length_m + leader_now[0], leader_now[1])
        a_of_now = _idm(v_f, vd, (gap_f, v_ego), idm)
        a_of_after = _idm(v_f, vd, ahead, idm)
    return mobil_decision(a_ego_now, a_ego_after, a_nf_now, a_nf_after, a_of_now, a_of_after, p, direction)
