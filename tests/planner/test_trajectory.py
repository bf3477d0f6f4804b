"""Quintic trajectory through behavior states: exactness, continuity, lane change, standstill."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner import trajectory
from planner.frenet import FrenetFrame
from planner.models.pure_pursuit import LateralLimits, PurePursuitParams, simulate_lateral
from planner.models.transitions import const_jerk_step, velocity_profile
from planner.trajectory import plan_trajectory
from planner.types import BehaviorState, Polyline


def _straight() -> FrenetFrame:
    x = np.arange(-10.0, 800.0, 2.0)
    return FrenetFrame(x=x, y=np.full_like(x, 3.0))


def _bs(t, s, v, a, d=0.0, th=0.0, k=0.0, lane=0):
    return BehaviorState(t, s, d, th, k, v, a, lane, "test")


def test_straight_constant_speed_is_exact():
    f = _straight()
    b = [_bs(float(t), 10.0 + 15.0 * t, 15.0, 0.0) for t in range(6)]
    tr = plan_trajectory(f, b, step_s=0.1)
    assert len(tr) == 51 and tr.t_s[-1] == pytest.approx(5.0)
    assert np.allclose(tr.x_m, -10.0 + 10.0 + 15.0 * tr.t_s, atol=1e-9)  # path starts at x = -10
    assert np.allclose(tr.y_m, 3.0, atol=1e-9)
    assert np.allclose(tr.v_mps, 15.0) and np.allclose(tr.a_mps2, 0.0, atol=1e-9)
    assert np.allclose(tr.heading_rad, 0.0) and np.allclose(tr.kappa_1pm, 0.0)
    assert np.all(tr.lane_offset == 0)


def test_joints_are_continuous_on_a_curve():
    R = 120.0
    phi = np.arange(0.0, 1.5 * math.pi, 1.5 / R)
    f = FrenetFrame(x=R * np.sin(phi), y=R - R * np.cos(phi))
    # Behavior states from constant-jerk steps with changing targets.
    s, v, a = 5.0, 10.0, 0.0
    b = [_bs(0.0, s, v, a, k=1 / R)]
    for i, a_t in enumerate([1.0, 2.0, 0.0, -1.0, -2.0, 0.0, 1.0]):
        s, v, a, _ = const_jerk_step(s, v, a, a_t, 1.0)
        b.append(_bs(i + 1.0, s, v, a, k=1 / R))
    tr = plan_trajectory(f, b, step_s=0.01, min_jerk=False)
    t = tr.t_s
    # The trajectory passes through the states with their v and a.
    for x in b:
        i = int(round(x.t_s / 0.01))
        assert tr.s_m[i] == pytest.approx(x.s_m, abs=1e-9)
        assert tr.v_mps[i] == pytest.approx(x.v_mps, abs=1e-6)
        assert tr.a_mps2[i] == pytest.approx(x.a_mps2, abs=1e-6)
    # Numerical velocity of x, y matches v; no jumps in v or a at joints (t integer).
    vx, vy = np.gradient(tr.x_m, t), np.gradient(tr.y_m, t)
    assert np.abs(np.hypot(vx, vy)[1:-1] - tr.v_mps[1:-1]).max() < 0.01
    assert np.abs(np.diff(tr.v_mps)).max() < 0.03  # |a| <= 2 -> 0.02 per 0.01 s
    assert np.abs(np.diff(tr.a_mps2)).max() < 0.05  # jerk bounded, no steps
    assert np.allclose(tr.d_m, 0.0, atol=1e-6)
    assert np.allclose(tr.kappa_1pm, 1.0 / R, rtol=0.02)


def _dither_states(first: float) -> list[BehaviorState]:
    """Behavior states of constant-jerk edges from a = -0.3 at 10 m/s: first target `first`,
    then -1 / 0 so that both plans lose the same speed (the flip between cycles)."""
    s, v, a = 0.0, 10.0, -0.3
    b = [_bs(0.0, s, v, a)]
    for i, a_t in enumerate([first, -1.0 - first, 0.0, 0.0, 0.0]):
        s, v, a, _ = const_jerk_step(s, v, a, a_t, 1.0)
        b.append(_bs(i + 1.0, s, v, a))
    return b


def _sq_jerk(tr) -> float:
    j = np.diff(tr.a_mps2) / np.diff(tr.t_s)
    return float(np.sum(j * j) * (tr.t_s[1] - tr.t_s[0]))


def test_min_jerk_keeps_positions_speeds_and_the_first_acceleration():
    f = _straight()
    for first in (0.0, -1.0):
        b = _dither_states(first)
        tr = plan_trajectory(f, b, step_s=0.01)
        plain = plan_trajectory(f, b, step_s=0.01, min_jerk=False)
        for x in b:
            i = int(round(x.t_s / 0.01))
            assert tr.s_m[i] - tr.s_m[0] == pytest.approx(x.s_m, abs=1e-9)
            assert tr.v_mps[i] == pytest.approx(x.v_mps, abs=1e-9)
        assert tr.a_mps2[0] == pytest.approx(-0.3, abs=1e-12)
        assert np.abs(np.diff(tr.a_mps2)).max() < 0.02  # C2: no steps of a
        assert _sq_jerk(tr) < 0.9 * _sq_jerk(plain)  # 1.79 vs 2.09 and 1.30 vs 1.49
    # the two orders of the same speed loss start more alike: a smaller jerk step when the plan flips
    j0 = [(plan_trajectory(f, _dither_states(x), step_s=0.1).a_mps2[1] + 0.3) / 0.1 for x in (0.0, -1.0)]
    jp = [
        (plan_trajectory(f, _dither_states(x), step_s=0.1, min_jerk=False).a_mps2[1] + 0.3) / 0.1
        for x in (0.0, -1.0)
    ]
    assert abs(jp[0] - jp[1]) > 0.9  # interpolating the targets: +0.3 vs -0.7 m/s^3
    assert abs(j0[0] - j0[1]) < 0.8 * abs(jp[0] - jp[1])  # 0.19 vs -0.53 m/s^3


def test_min_jerk_knot_accelerations_are_the_minimum():
    """Against a numerical minimisation of the sampled squared jerk over the free knots."""
    from scipy.optimize import minimize

    rng = np.random.default_rng(3)
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 4.6])
    v = rng.uniform(4.0, 12.0, len(t))
    p = np.concatenate(
        ([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t) + rng.normal(0, 0.3, len(t) - 1)))
    )
    a = rng.uniform(-1.0, 1.0, len(t))
    fixed = np.array([True, False, False, True, False, False])
    got = trajectory.min_jerk_knot_accelerations(t, p, v, a, fixed)
    assert np.all(got[fixed] == a[fixed])

    xg, wg = np.polynomial.legendre.leggauss(4)  # exact for the quartic jerk^2
    tau, w = 0.5 * (xg + 1.0), 0.5 * wg

    def cost(x):
        aa = a.copy()
        aa[~fixed] = x
        c = trajectory.quintic_coefficients(p[:-1], v[:-1], aa[:-1], p[1:], v[1:], aa[1:], np.diff(t))
        total = 0.0
        for k, T in enumerate(np.diff(t)):
            tt = tau * T
            jk = 6.0 * c[k, 3] + tt * (24.0 * c[k, 4] + tt * 60.0 * c[k, 5])  # the third derivative
            total += T * float(np.sum(w * jk * jk))
        return total

    best = minimize(cost, a[~fixed], method="BFGS", options={"gtol": 1e-10})
    assert got[~fixed] == pytest.approx(best.x, abs=1e-5)
    assert cost(got[~fixed]) <= best.fun * (1.0 + 1e-9)


def test_min_jerk_reproduces_constant_acceleration_and_keeps_a_stop_at_rest():
    f = _straight()
    b = [_bs(float(t), 5.0 + 8.0 * t + 0.25 * t * t, 8.0 + 0.5 * t, 0.5) for t in range(6)]
    tr = plan_trajectory(f, b, step_s=0.1)
    assert np.allclose(tr.a_mps2, 0.5, atol=1e-9)  # the only zero-jerk spline through them
    # braking to rest at t = 2 and standing: the standing states keep a = 0, never backwards
    s, v, a = 0.0, 4.0, -2.0
    b = [_bs(0.0, s, v, a)]
    for i in range(4):
        if v > 0.0:
            s, v, a = s + 0.5 * v, max(v - 2.0, 0.0), (-2.0 if v > 2.0 else 0.0)
        b.append(_bs(i + 1.0, s, v, a))
    tr = plan_trajectory(f, b, step_s=0.1)
    rest = tr.t_s >= 2.0 - 1e-9
    assert np.all(tr.v_mps >= 0.0) and np.all(np.diff(tr.s_m) >= -1e-12)
    assert np.allclose(tr.v_mps[rest], 0.0, atol=1e-9) and np.allclose(tr.a_mps2[rest], 0.0, atol=1e-9)


def test_lane_change_lateral_acceleration_within_bounds():
    f = _straight()
    lim, p = LateralLimits(), PurePursuitParams()
    s, d, th, k, v, a = 10.0, 0.0, 0.0, 0.0, 15.0, 0.0
    b = [_bs(0.0, s, v, a, lane=0)]
    rolled_t, rolled_d = [0.0], [0.0]
    for step in range(7):
        r = simulate_lateral(f, s, d, th, k, v, a, 0.0, 3.5, 1.0, p, lim)
        assert r is not None
        s, d, th, k, v, a = r.s, r.d, r.theta_rel, r.kappa, r.v, r.a
        b.append(_bs(step + 1.0, s, v, a, d=d, th=th, k=k, lane=1))
        rolled_t += [step + x for x in r.t_samples]
        rolled_d += r.d_samples
    tr = plan_trajectory(f, b, step_s=0.1, lane_width_m=3.5)
    a_lat = tr.v_mps**2 * tr.kappa_1pm
    assert np.abs(a_lat).max() <= lim.a_abs_max_mps2
    assert np.abs(a_lat).max() > 0.5  # it did change lanes
    assert np.interp(tr.t_s, rolled_t, rolled_d) == pytest.approx(tr.d_m, abs=0.1)
    # Heading agrees with the direction of motion.
    hx = np.arctan2(np.gradient(tr.y_m), np.gradient(tr.x_m))
    assert np.abs(hx[1:-1] - tr.heading_rad[1:-1]).max() < 0.01
    # Lane offset switches exactly once, near the lane boundary.
    sw = np.flatnonzero(np.diff(tr.lane_offset))
    assert len(sw) == 1 and abs(tr.d_m[sw[0] + 1] - 1.75) < 0.3
    tr2 = plan_trajectory(f, b, lane_d_center_m={0: 0.0, 1: 3.5})
    assert np.array_equal(tr2.lane_offset, tr.lane_offset)


def test_stop_never_reverses():
    f = _straight()
    prof = velocity_profile(6.0, -1.0, 0.0)
    b = []
    for t in range(9):
        ds, v, a = prof.sample(float(t))
        b.append(_bs(float(t), 20.0 + ds, v, a))
    tr = plan_trajectory(f, b, step_s=0.05)
    assert tr.v_mps.min() >= 0.0
    assert np.all(np.diff(tr.s_m) >= -1e-12)
    assert tr.v_mps[-1] == pytest.approx(0.0, abs=1e-9)
    assert tr.s_m[-1] == pytest.approx(20.0 + prof.sample(100.0)[0], abs=1e-6)
    # A coarse node spacing whose quintic would overshoot backwards is clamped.
    b2 = [_bs(0.0, 0.0, 2.0, -2.0), _bs(3.0, 1.0, 0.0, 0.0)]
    tr2 = plan_trajectory(f, b2, step_s=0.05)
    assert tr2.v_mps.min() >= 0.0 and np.all(np.diff(tr2.s_m) >= 0.0)


def test_invalid_inputs():
    f = _straight()
    with pytest.raises(ValueError):
        plan_trajectory(f, [])
    with pytest.raises(ValueError):
        plan_trajectory(f, [_bs(0.0, 0.0, 1.0, 0.0), _bs(0.0, 1.0, 1.0, 0.0)])
    one = plan_trajectory(f, [_bs(0.0, 5.0, 3.0, 0.0)])
    assert len(one) == 1 and one.x_m[0] == pytest.approx(-5.0)


def test_heading_holds_at_standstill():
    """A standing ego whose behavior states still differ slightly in d (the rest of a lane change
    at v = 0) keeps its heading: atan2 of two near-zero rates swung it by 90 deg in closed loop
    (the ego's box then reached into the next lane)."""
    f = _straight()
    for d0 in (0.002, 0.3):  # a few mm of settling, and the lane-centre snap (0.3 m)
        b = [
            _bs(0.0, 50.0, 0.0, 0.0, d=d0, th=0.05),
            _bs(1.0, 50.0, 0.0, 0.0, d=0.0),
            _bs(2.0, 50.0, 0.0, 0.0),
        ]
        tr = plan_trajectory(f, b, step_s=0.1)
        assert np.allclose(tr.heading_rad, 0.05, atol=1e-12)
    # moving, the heading follows the direction of motion as before
    mv = plan_trajectory(f, [_bs(0.0, 0.0, 10.0, 0.0, d=0.0), _bs(1.0, 10.0, 10.0, 0.0, d=0.5)], step_s=0.1)
    assert np.max(np.abs(mv.heading_rad)) > 0.02


def _joint_frame(deg: float = 20.0, seg_m: float = 30.0) -> FrenetFrame:
    """Straight, one joint of deg degrees, straight (segments of seg_m)."""
    a = math.radians(deg)
    c = seg_m * math.cos(a)
    x = np.array([0.0, seg_m, 2 * seg_m, 2 * seg_m + c, 2 * seg_m + 2 * c])
    y = np.array([0.0, 0.0, 0.0, seg_m * math.sin(a), 2 * seg_m * math.sin(a)])
    return FrenetFrame(x=x, y=y)


def _position_speed(f: FrenetFrame, tr) -> tuple[np.ndarray, np.ndarray]:
    """Central-difference speed of the trajectory's positions and its v_mps at the same samples,
    without the samples whose difference spans a vertex (the position's corner there)."""
    dt = np.diff(tr.t_s)
    assert np.allclose(dt, dt[0])
    vp = np.hypot(tr.x_m[2:] - tr.x_m[:-2], tr.y_m[2:] - tr.y_m[:-2]) / (2.0 * dt[0])
    seg = np.searchsorted(f.s_vertices, tr.s_m, side="right")
    ok = seg[2:] == seg[:-2]
    return vp[ok], tr.v_mps[1:-1][ok]


@pytest.mark.parametrize("d", [3.2, -3.2, 1.6])
def test_speed_is_the_speed_of_the_positions_off_centre(d):
    """Lane keeping at d != 0 across a 20 deg joint: v_mps is the speed of the positions x, y
    (with the smoothed curvature as the metric it was off by ~20 % near the joint)."""
    f = _joint_frame()
    b = []
    for k in range(7):
        s = 35.0 + 14.0 * k
        km = f.metric_curvature(s)
        b.append(_bs(float(k), s, 14.0 * (1.0 - km * d), 0.0, d=d, k=km / (1.0 - km * d)))
    tr = plan_trajectory(f, b, step_s=0.01)
    vp, v = _position_speed(f, tr)
    assert np.abs(v / vp - 1.0).max() < 1e-3
    assert np.allclose(tr.d_m, d)


def test_speed_is_the_speed_of_the_positions_in_a_lane_change():
    """A lane change 0 -> 3.2 m across a 20 deg joint with short segments: v_mps matches the
    positions' speed up to the frame's non-orthogonality (-d' sin(phi), about 1-2 % here;
    with the smoothed curvature as the metric ~15-20 %)."""
    f = _joint_frame(seg_m=8.0)
    v0, T = 12.0, 4.0
    b = [_bs(0.0, 2.0, v0, 0.0), _bs(T, 2.0 + v0 * T, v0, 0.0, d=3.2, k=0.0)]
    km = f.metric_curvature(b[1].s_m)
    b[1] = _bs(T, 2.0 + v0 * T, v0 * (1.0 - km * 3.2), 0.0, d=3.2, k=km / (1.0 - km * 3.2))
    tr = plan_trajectory(f, b, step_s=0.01)
    vp, v = _position_speed(f, tr)
    assert np.abs(v / vp - 1.0).max() < 0.025


def test_a_state_where_the_frame_is_singular_gives_a_bounded_trajectory():
    """1.5 m inside a 75 deg joint made of three 0.6 m segments the frame's stretch
    1 - kappa_m d is -0.11 (d beyond the local radius): s' = v / stretch exploded (679 m/s,
    4033 m/s^2 from 11.6 m/s, as in drt_onramp_5 x1.5 s2 after a reference-lane switch). With
    the stretch kept >= MIN_STRETCH the samples stay bounded."""
    pts = [(-40.0, 0.0), (0.0, 0.0)]
    h = 0.0
    for _ in range(3):
        h -= math.radians(25.0)
        pts.append((pts[-1][0] + 0.6 * math.cos(h), pts[-1][1] + 0.6 * math.sin(h)))
    for _ in range(4):
        pts.append((pts[-1][0] + 10.0 * math.cos(h), pts[-1][1] + 10.0 * math.sin(h)))
    x, y = (np.array(c) for c in zip(*pts, strict=True))
    fr = FrenetFrame(Polyline(x, y))
    s = np.linspace(39.0, 43.0, 4001)
    stretch = 1.0 - fr.metric_curvature_many(s) * -1.5
    s0 = float(s[np.argmin(stretch)])
    assert stretch.min() < 0.0
    b = [
        BehaviorState(0.0, s0, -1.5, 0.0, 0.0, 11.6, 0.0, 0, ""),
        BehaviorState(1.0, s0 + 11.6, -1.5, 0.0, 0.0, 11.6, 0.0, 0, ""),
    ]
    tr = plan_trajectory(fr, b)
    assert np.all(np.isfinite(tr.v_mps)) and tr.v_mps.max() <= 3.0 * 11.6
    assert np.abs(tr.a_mps2).max() <= 100.0
