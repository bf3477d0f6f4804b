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


def test_no_place_is_cheaper_to_be_slow_in_than_a_straight_road():
    # the best rate at a place, (v_ref - v_d)^2, is >= 0, a straight road's best
    assert velocity_cost(6.0, 6.0, 20.0) == 14.0**2
    assert velocity_cost(8.0, 20.0, 20.0) == 12.0**2  # the paper's form where v_d = v_ref
    # never below (v - v_ref)^2 / 2, the bound h_all uses
    for v in (0.0, 3.0, 6.0, 9.0, 13.0, 20.0, 25.0):
        for v_d in (4.0, 6.0, 12.0, 20.0):
            assert velocity_cost(v, v_d, 20.0) >= 0.5 * (v - 20.0) ** 2 - 1e-12
