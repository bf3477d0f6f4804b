"""MOBIL decisions in typical highway situations."""

from __future__ import annotations

import pytest

from planner.models.idm import IDMParams
from planner.models.mobil import MOBILParams, mobil_decision, mobil_lane_change

IDM = IDMParams()


def test_slow_leader_and_free_target_lane_changes():
    d = mobil_lane_change(25.0, 30.0, (30.0, 15.0), None, None, None, IDM, MOBILParams())
    assert d.safe and d.change and d.incentive_mps2 > 1.0
    # Same ego, no leader: nothing to gain, no change.
    d0 = mobil_lane_change(25.0, 30.0, None, None, None, None, IDM, MOBILParams())
    assert d0.safe and not d0.change and d0.incentive_mps2 == pytest.approx(0.0)


def test_close_fast_follower_in_target_lane_is_unsafe():
    d = mobil_lane_change(20.0, 30.0, (25.0, 12.0), None, None, (3.0, 30.0), IDM, MOBILParams())
    assert not d.safe and not d.change
    # The same follower far behind is fine.
    d_far = mobil_lane_change(20.0, 30.0, (25.0, 12.0), None, None, (120.0, 30.0), IDM, MOBILParams())
    assert d_far.safe and d_far.change


def test_politeness_suppresses_changes_that_cost_the_new_follower():
    # Ego gains moderately; the new follower has to brake moderately (but safely).
    args = (22.0, 30.0, (60.0, 20.0), None, None, (30.0, 22.0))
    selfish = mobil_lane_change(*args, IDM, MOBILParams(politeness=0.0))
    polite = mobil_lane_change(*args, IDM, MOBILParams(politeness=1.0))
    assert selfish.safe and polite.safe
    assert selfish.change and not polite.change
    assert polite.incentive_mps2 < selfish.incentive_mps2


def test_leaving_helps_old_follower_and_bias_is_directional():
    # The ego's current follower is tailgating: leaving raises its acceleration.
    base = dict(
        v_ego=25.0, v_desired=25.0, leader_now=None, leader_target=None, follower_target=None, idm=IDM
    )
    lone = mobil_lane_change(follower_now=None, p=MOBILParams(politeness=0.5), **base)
    helped = mobil_lane_change(follower_now=(8.0, 27.0), p=MOBILParams(politeness=0.5), **base)
    assert helped.incentive_mps2 > lone.incentive_mps2 + 0.5
    p = MOBILParams(threshold_mps2=0.2, keep_right_bias_mps2=0.3)
    assert mobil_decision(0.0, 0.3, 0, 0, 0, 0, p, direction=-1).change
    assert not mobil_decision(0.0, 0.3, 0, 0, 0, 0, p, direction=+1).change
    # Kesting's safety limit on the new follower's deceleration.
    assert not mobil_decision(0.0, 2.0, 0.0, -4.5, 0, 0, MOBILParams()).safe
