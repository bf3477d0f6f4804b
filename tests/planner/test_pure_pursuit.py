"""Pure Pursuit lateral transition: lane change quality, limits, curved lane keeping."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from planner.frenet import FrenetFrame
from planner.models.pure_pursuit import (
    LateralLimits,
    PurePursuitParams,
    lookahead_m,
    pure_pursuit_curvature,
    simulate_lateral,
)

P = PurePursuitParams()
LIM = LateralLimits()


def _straight() -> FrenetFrame:
    x = np.arange(0.0, 600.0, 1.0)
    return FrenetFrame(x=x, y=np.zeros_like(x))


def test_lookahead_and_curvature_formula():
    assert lookahead_m(1.0, P) == P.lookahead_min_m
    assert lookahead_m(15.0, P) == pytest.approx(15.0 * P.lookahead_gain_s)
    assert lookahead_m(100.0, P) == P.lookahead_max_m
    # Target on a circle of radius R through the vehicle, tangent to its heading: kappa = 1/R.
    R, phi = 25.0, 0.6
    tx, ty = R * math.sin(phi), R - R * math.cos(phi)
    assert pure_pursuit_curvature(0.0, 0.0, 0.0, tx, ty) == pytest.approx(1.0 / R)
    assert pure_pursuit_curvature(0.0, 0.0, 0.0, tx, -ty) == pytest.approx(-1.0 / R)


def test_lane_change_reaches_target_lane_without_large_overshoot():
    f = _straight()
    # Chain 1 s graph steps, as the search does.
    s, d, th, k, v, a = 10.0, 0.0, 0.0, 0.0, 15.0, 0.0
    ts, ds = [], []
    for step in range(8):
        r = simulate_lateral(f, s, d, th, k, v, a, 0.0, 3.5, 1.0, P, LIM)
        assert r is not None
        ts += [step + t for t in r.t_samples]
        ds += r.d_samples
        s, d, th, k, v, a = r.s, r.d, r.theta_rel, r.kappa, r.v, r.a
    ts, ds = np.array(ts), np.array(ds)
    assert np.all(np.abs(ds[ts >= 6.0] - 3.5) < 0.2)
    assert ds.max() - 3.5 < 0.3
    assert abs(d - 3.5) < 0.1 and abs(th) < 0.02
    # Chaining equals one long rollout (the state carries everything).
    r8 = simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 3.5, 8.0, P, LIM)
    assert r8 is not None and r8.d == pytest.approx(d, abs=1e-9) and r8.s == pytest.approx(s, abs=1e-9)
    # Total acceleration stays within the limit.
    assert r8.a_abs_max_mps2 <= LIM.a_abs_max_mps2


def test_kappa_and_kappa_rate_limits_respected_with_acceleration():
    f = _straight()
    lim = LateralLimits(kappa_max_1pm=0.2, kappa_dot_max_1pms=0.01, a_abs_max_mps2=3.0)
    r = simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 8.0, 0.0, 1.0, 3.5, 3.0, P, lim)
    assert r is not None
    k = np.array([0.0] + r.kappa_samples)
    t = np.array([0.0] + r.t_samples)
    assert np.all(np.abs(np.diff(k) / np.diff(t)) <= lim.kappa_dot_max_1pms + 1e-12)
    assert np.abs(k).max() <= lim.kappa_max_1pm
    assert np.abs(k).max() == pytest.approx(lim.kappa_dot_max_1pms * np.argmax(np.abs(k)) * P.step_s, rel=0.2)
    # Longitudinal part is the constant-jerk transition to a_target.
    assert r.a == pytest.approx(1.0) and r.v == pytest.approx(8.0 + 0.5 * 3.0)


def test_aggressive_lane_change_is_infeasible():
    f = _straight()
    fast = PurePursuitParams(lookahead_gain_s=0.5, lookahead_min_m=5.0)
    assert simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 3.5, 1.0, fast, LIM) is None
    # Curvature bound: slow but a tight turn demanded.
    tight = LateralLimits(kappa_max_1pm=0.02, kappa_dot_max_1pms=1.0, a_abs_max_mps2=10.0)
    assert simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 3.5, 2.0, P, tight) is None
    # Braking to standstill during a lane change is rejected.
    assert simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 1.0, -2.0, -2.0, 3.5, 1.0, P, LIM) is None
    # And the same lane change with the default gain is fine.
    assert simulate_lateral(f, 10.0, 0.0, 0.0, 0.0, 25.0, 0.0, 0.0, 3.5, 1.0, P, LIM) is not None


def test_lane_keeping_on_circle_stays_on_centre_line():
    R = 100.0
    phi = np.arange(0.0, 1.6 * math.pi, 1.0 / R)
    f = FrenetFrame(x=R * np.sin(phi), y=R - R * np.cos(phi))
    r = simulate_lateral(f, 5.0, 0.0, 0.0, 1.0 / R, 12.0, 0.0, 0.0, 0.0, 10.0, P, LIM)
    assert r is not None
    assert np.abs(r.d_samples).max() < 0.05
    assert r.s == pytest.approx(5.0 + 120.0, abs=0.2)
    # Starting 1 m off-centre it converges back without leaving +-1.05 m.
    r2 = simulate_lateral(f, 5.0, 1.0, 0.0, 1.0 / R, 12.0, 0.0, 0.0, 0.0, 10.0, P, LIM)
    assert r2 is not None and abs(r2.d) < 0.1 and np.abs(r2.d_samples).max() < 1.05


def test_lane_change_under_way_goes_on_while_braking_harder_than_the_comfort_limit():
    """An off-centre ego braking at 3.9 m/s^2 (beyond a_abs_max = 3) may finish its lateral
    manoeuvre: the limit is at least |a| + a_abs_over_start. Without that the search had no
    child at all for such a root and the fallback braked the ego to a stop across two lanes."""
    f = _straight()
    state = (10.0, -1.5, 0.05, 0.002, 21.0, -3.9)  # half way into the lane at d = 0
    r = simulate_lateral(f, *state, -2.0, 0.0, 1.0, P, LIM)
    assert r is not None and r.d > -1.5 and r.v < 21.0
    comfort_only = dataclasses.replace(LIM, a_abs_over_start_mps2=-math.inf)  # the old rule
    assert simulate_lateral(f, *state, -2.0, 0.0, 1.0, P, comfort_only) is None
    # the raised limit still binds: the rollout stays within |a| + a_abs_over_start
    assert r.a_abs_max_mps2 <= 3.9 + LIM.a_abs_over_start_mps2


def test_from_rest_beyond_the_curvature_limit_it_steers_back_towards_it():
    """Off its lane's centre in a tight turn the root's curvature (the offset curve's) can lie
    beyond kappa_max: 1.66 m off-centre in a right turn of radius 5 m it is 0.31 1/m. The rollout
    may start there and steer back, as it may start beyond the heading limit; with kappa_max as a
    hard bound from the first step no rollout was feasible, and the ego stood at rest with no
    plan until a car drove into it (drt_junction_2 s1)."""
    f = _straight()
    k0 = -0.31
    for a_target in (0.0, 1.0):
        r = simulate_lateral(f, 10.0, -1.66, 0.0, k0, 0.0, 0.0, a_target, 0.0, 1.0, P, LIM)
        assert r is not None
        assert abs(r.kappa) <= abs(k0)  # never beyond where it started
    moving = simulate_lateral(f, 10.0, -1.66, 0.0, k0, 0.0, 0.0, 1.0, 0.0, 1.0, P, LIM)
    assert moving.kappa > k0  # steered back towards the limit
