"""Cost terms: formulas, signs, monotonicity the heuristic relies on."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.costs import (
    acceleration_cost,
    consistency_cost,
    courtesy_cost,
    edge_terms,
    follower_deceleration,
    following_cost,
    jerk_cost,
    lane_change_cost,
    sum_terms,
    velocity_cost,
)
from planner.models.idm import IDMParams
from planner.params import CostWeights


def test_following_cost_values():
    # desired gap s0 + tau v = 4 + 1.8 * 10 = 22 m
    assert following_cost(22.0, 10.0, 4.0, 1.8) == 0.0
    assert following_cost(40.0, 10.0, 4.0, 1.8) == 0.0
    assert following_cost(0.0, 10.0, 4.0, 1.8) == pytest.approx(1.0)
    assert following_cost(11.0, 10.0, 4.0, 1.8) == pytest.approx(0.25)


@given(st.floats(0, 200), st.floats(0, 40), st.floats(0, 40))
@settings(max_examples=200, deadline=None)
def test_following_cost_monotone(g, v1, v2):
    lo, hi = min(v1, v2), max(v1, v2)
    assert 0.0 <= following_cost(g, lo, 4.0, 1.8) <= following_cost(g, hi, 4.0, 1.8) + 1e-15
    assert following_cost(g + 1.0, hi, 4.0, 1.8) <= following_cost(g, hi, 4.0, 1.8) + 1e-15


def test_simple_terms():
    assert velocity_cost(12.0, 15.0) == 9.0
    assert acceleration_cost(-2.0) == 4.0
    assert jerk_cost(1.5) == 2.25
    assert lane_change_cost(True) == 1.0 and lane_change_cost(False) == 0.0
    assert courtesy_cost(0.0, -2.0) == 4.0
    assert courtesy_cost(-1.0, 0.5) == 0.0
    assert consistency_cost(0.5, -1.0) == 2.25
    assert consistency_cost(0.5, None) == 0.0  # no previous plan


def test_courtesy_cut_in_close_costs_far_does_not():
    idm = IDMParams()
    a_ref, a_ego = follower_deceleration(15.0, 5.0, 10.0, 15.0, None, idm)
    assert courtesy_cost(a_ref, a_ego) > 4.0  # cutting in 5 m in front of a faster car: hard braking
    a_ref, a_ego = follower_deceleration(15.0, 300.0, 15.0, 15.0, None, idm)
    assert courtesy_cost(a_ref, a_ego) < 1e-3


def test_edge_terms_weighted_and_summed():
    w = CostWeights(w_f=1, w_c=2, w_v=3, w_a=4, w_jerk=5, w_lc=6)
    e = edge_terms(w, 1.0, 0.5, 1.0, 2.0, 0.25, 0.1, True)
    assert e == pytest.approx((0.5, 2.0, 6.0, 1.0, 0.5, 6.0))
    ct = sum_terms([e, e])
    assert ct.total == pytest.approx(2 * sum(e))
    assert ct.lane_change == 12.0 and math.isclose(ct.velocity, 12.0)
