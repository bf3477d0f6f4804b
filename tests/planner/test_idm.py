"""IDM physics: free road, steady following, emergency stop behind a braking leader."""

from __future__ import annotations

import math

import pytest

from planner.models.idm import IDMParams, idm_acceleration, idm_equilibrium_gap

P = IDMParams()


def test_free_road_accelerates_to_desired_speed_and_not_beyond():
    v, dt = 0.0, 0.1
    vs = []
    for _ in range(int(120 / dt)):
        v += idm_acceleration(v, 20.0) * dt
        vs.append(v)
    assert max(vs) <= 20.0 + 1e-9
    assert v == pytest.approx(20.0, abs=0.05)
    assert idm_acceleration(0.0, 20.0) == pytest.approx(P.a_max_mps2)
    assert idm_acceleration(25.0, 20.0) < 0.0  # above desired speed: slows down


def test_equilibrium_gap_is_a_fixed_point_of_following():
    v0 = 30.0
    for v in (5.0, 15.0, 25.0):
        se = idm_equilibrium_gap(v, v0)
        assert se == pytest.approx((P.s0_m + v * P.time_headway_s) / math.sqrt(1 - (v / v0) ** 4))
        assert idm_acceleration(v, v0, se, v) == pytest.approx(0.0, abs=1e-9)
    # Simulated follower behind a constant-speed leader settles at the equilibrium gap.
    vl, v, gap, dt = 15.0, 10.0, 60.0, 0.05
    for _ in range(int(200 / dt)):
        a = idm_acceleration(v, v0, gap, vl)
        v = max(0.0, v + a * dt)
        gap += (vl - v) * dt
    assert v == pytest.approx(vl, abs=0.01)
    assert gap == pytest.approx(idm_equilibrium_gap(vl, v0), rel=0.01)


@pytest.mark.parametrize("b_leader", [2.0, 4.0, 6.0])
def test_follower_behind_braking_leader_stops_without_collision(b_leader):
    v0 = 25.0
    vl, v = 20.0, 20.0
    gap = idm_equilibrium_gap(20.0, v0) * 0.9  # slightly closer than equilibrium
    dt = 0.02
    min_gap = gap
    for _ in range(int(40 / dt)):
        a = idm_acceleration(v, v0, gap, vl)
        v = max(0.0, v + a * dt)
        vl = max(0.0, vl - b_leader * dt)
        gap += (vl - v) * dt
        min_gap = min(min_gap, gap)
    assert vl == 0.0 and v < 0.01
    assert min_gap >= P.s0_m - 0.5
    assert gap >= P.s0_m - 0.1


def test_edge_cases():
    assert idm_acceleration(10.0, 20.0, 0.0, 10.0) == P.a_floor_mps2
    assert idm_acceleration(10.0, 20.0, -1.0) == P.a_floor_mps2
    assert idm_acceleration(10.0, 0.0) == -P.b_comf_mps2
    assert idm_acceleration(0.0, 0.0) == 0.0
    # Standing obstacle (v_leader None) brakes harder than a leader at the same speed.
    assert idm_acceleration(10.0, 20.0, 30.0) < idm_acceleration(10.0, 20.0, 30.0, 10.0)
    assert idm_acceleration(30.0, 20.0, 0.1, 0.0) >= P.a_floor_mps2
