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

import numpy as np

from planner.jit import leaf, to_record
from planner.models.idm import IDMParams, idm_accel

__all__ = [
    "MOBILParams", "MobilDecision", "mobil_accelerations", "mobil_decide", "mobil_decision",
    "mobil_lane_change",
]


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


@leaf
def mobil_decide(a_ego_now, a_ego_after, a_nf_now, a_nf_after, a_of_now, a_of_after, p, direction):
    """(safe, incentive [m/s^2], change) of the MOBIL criterion (module docstring) on given
    accelerations [m/s^2] (0 for absent followers, now and after); p is MOBILParams's record (planner.jit.to_record)."""
    safe = a_nf_after >= -p.b_safe_mps2 and a_ego_after >= -p.b_safe_mps2
    incentive = (a_ego_after - a_ego_now) + p.politeness * (
        (a_nf_after - a_nf_now) + (a_of_after - a_of_now)
    )
    bias = p.keep_right_bias_mps2 * (1 if direction > 0 else (-1 if direction < 0 else 0))
    return safe, incentive, safe and incentive > p.threshold_mps2 + bias


@leaf
def mobil_accelerations(v_ego, v_desired, now, tgt, idm, ego_length_m, v_desired_f):
    """The six IDM accelerations of `mobil_decide` from the neighbours of the ego box:
    now / tgt = (has leader, leader gap [m], leader speed, has follower, follower gap [m],
    follower speed) in the current / target lane (gaps bumper to bumper). The old follower
    after the change follows the ego's current leader at gap_f + ego_length_m + gap_leader
    (free road without one); the new follower now follows the target-lane leader likewise.
    Followers' desired speed v_desired_f, or their own speed where it is < 0. idm: IDMParams's record."""
    inf = math.inf
    a_ego_now = idm_accel(v_ego, v_desired, now[1] if now[0] > 0 else inf, now[2], idm)
    a_ego_after = idm_accel(v_ego, v_desired, tgt[1] if tgt[0] > 0 else inf, tgt[2], idm)
    a_nf_now = a_nf_after = a_of_now = a_of_after = 0.0
    if tgt[3] > 0:
        gap_f, v_f = tgt[4], tgt[5]
        vd = v_f if v_desired_f < 0.0 else v_desired_f
        if tgt[0] > 0:
            a_nf_now = idm_accel(v_f, vd, gap_f + ego_length_m + tgt[1], tgt[2], idm)
        else:
            a_nf_now = idm_accel(v_f, vd, inf, 0.0, idm)
        a_nf_after = idm_accel(v_f, vd, gap_f, v_ego, idm)
    if now[3] > 0:
        gap_f, v_f = now[4], now[5]
        vd = v_f if v_desired_f < 0.0 else v_desired_f
        a_of_now = idm_accel(v_f, vd, gap_f, v_ego, idm)
        if now[0] > 0:
            a_of_after = idm_accel(v_f, vd, gap_f + ego_length_m + now[1], now[2], idm)
        else:
            a_of_after = idm_accel(v_f, vd, inf, 0.0, idm)
    return a_ego_now, a_ego_after, a_nf_now, a_nf_after, a_of_now, a_of_after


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
    """MOBIL criterion on given accelerations [m/s^2] (`mobil_decide`). Pass 0 for absent
    followers (both now and after)."""
    safe, incentive, change = mobil_decide(
        float(a_ego_now), float(a_ego_after), float(a_new_follower_now), float(a_new_follower_after),
        float(a_old_follower_now), float(a_old_follower_after), to_record(p), int(direction),
    )
    return MobilDecision(bool(safe), float(incentive), bool(change))


def _neighbours(leader: tuple[float, float] | None, follower: tuple[float, float] | None) -> np.ndarray:
    out = np.zeros(6)
    if leader is not None:
        out[0], out[1], out[2] = 1.0, leader[0], leader[1]
    if follower is not None:
        out[3], out[4], out[5] = 1.0, follower[0], follower[1]
    return out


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
    """MOBIL with IDM accelerations from gaps (`mobil_accelerations`).

    leader_now / leader_target: (gap [m] ego front -> leader rear, leader speed [m/s]) in the
    current / target lane; follower_now / follower_target: (gap [m] follower front -> ego rear,
    follower speed [m/s]) in the current / target lane; None = no such vehicle.
    Followers' desired speed: follower_v_desired_mps, default their current speed (cruising).
    """
    acc = mobil_accelerations(
        float(v_ego), float(v_desired), _neighbours(leader_now, follower_now),
        _neighbours(leader_target, follower_target), to_record(idm), float(ego_length_m),
        -1.0 if follower_v_desired_mps is None else float(follower_v_desired_mps),
    )
    return mobil_decision(*acc, p, direction)
