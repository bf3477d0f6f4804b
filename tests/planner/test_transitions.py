"""Constant-jerk transition and jerk-limited velocity profile, checked against physics and ruckig."""

from __future__ import annotations

import numpy as np
import pytest
from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

from planner.models.transitions import (
    VelocityLimits,
    const_jerk_sample,
    const_jerk_samples,
    const_jerk_step,
    const_jerk_step_clamped,
    reachable_within,
    stops_within,
    velocity_profile,
    velocity_transition_time,
)


def test_const_jerk_step_matches_paper_matrix_and_numerical_integration():
    s, v, a, a_t, dt = 3.0, 12.0, -0.5, 1.5, 1.0
    s1, v1, a1, j = const_jerk_step(s, v, a, a_t, dt)
    assert j == pytest.approx(2.0)
    assert a1 == pytest.approx(1.5)
    # Transition matrix of the paper.
    A = np.array([[1, dt, dt**2 / 2], [0, 1, dt], [0, 0, 1]])
    B = np.array([dt**3 / 6, dt**2 / 2, dt])
    ref = A @ np.array([s, v, a]) + B * j
    assert (s1, v1, a1) == pytest.approx(tuple(ref), abs=1e-12)
    # Fine Euler integration of the jerk converges to the same state.
    n = 100000
    h = dt / n
    ss, vv, aa = s, v, a
    for _ in range(n):
        ss += vv * h + 0.5 * aa * h * h
        vv += aa * h
        aa += j * h
    assert ss == pytest.approx(s1, abs=1e-3)
    assert vv == pytest.approx(v1, abs=1e-3)


def test_const_jerk_samples_end_at_step_end_and_are_consistent():
    ts, ss, vs, as_ = const_jerk_samples(0.0, 10.0, 1.0, -1.0, 1.0, 0.1)
    assert len(ts) == 10 and ts[-1] == pytest.approx(1.0)
    end = const_jerk_step(0.0, 10.0, 1.0, -1.0, 1.0)
    assert (ss[-1], vs[-1], as_[-1]) == pytest.approx(end[:3])
    mid = const_jerk_sample(0.0, 10.0, 1.0, end[3], ts[4])
    assert (ss[4], vs[4], as_[4]) == pytest.approx(mid)
    ts2, *_ = const_jerk_samples(0.0, 10.0, 1.0, -1.0, 1.0, 0.3, include_start=True)
    assert ts2[0] == 0.0 and ts2[-1] == pytest.approx(1.0)


def test_stops_within_finds_zero_crossing_and_clamp_holds_standstill():
    # v = 1, a = -2 constant: stops at t = 0.5.
    assert stops_within(1.0, -2.0, 0.0, 1.0) == pytest.approx(0.5)
    assert stops_within(5.0, -2.0, 0.0, 1.0) is None
    # Positive jerk braking that touches zero tangentially is not a crossing: v = 1 - 2t + t^2.
    assert stops_within(1.0, -2.0, 2.0, 1.0) is None
    assert stops_within(0.0, 0.0, 0.0, 1.0) is None
    assert stops_within(0.0, -1.0, 0.0, 1.0) == 0.0
    rng = np.random.default_rng(3)
    for _ in range(500):
        v, a, a_t = rng.uniform(0, 4), rng.uniform(-3, 1), rng.uniform(-3, 2)
        s1, v1, a1, j, t_stop = const_jerk_step_clamped(0.0, v, a, a_t, 1.0)
        ts = np.linspace(0, 1, 2001)
        vt = v + a * ts + 0.5 * j * ts**2
        if t_stop is None:
            assert vt.min() >= -1e-9
        else:
            assert v1 == 0.0 and a1 == 0.0
            assert abs(v + a * t_stop + 0.5 * j * t_stop**2) < 1e-9
            assert np.all(vt[ts < t_stop - 1e-6] > -1e-9)
            assert s1 >= -1e-12


def _ruckig(v0, a0, vt, lim):
    otg = Ruckig(1)
    inp = InputParameter(1)
    inp.control_interface = ControlInterface.Velocity
    inp.current_position = [0.0]
    inp.current_velocity = [v0]
    inp.current_acceleration = [a0]
    inp.target_velocity = [vt]
    inp.target_acceleration = [0.0]
    inp.max_velocity = [1e3]
    inp.max_acceleration = [lim.a_max_mps2]
    inp.min_acceleration = [-lim.d_max_mps2]
    inp.max_jerk = [lim.j_max_mps3]
    tr = Trajectory(1)
    assert otg.calculate(inp, tr) in (Result.Working, Result.Finished)
    return tr


def test_velocity_profile_equals_ruckig_on_random_inputs():
    rng = np.random.default_rng(20240607)
    checked = 0
    for _ in range(400):
        lim = VelocityLimits(rng.uniform(0.5, 3.0), rng.uniform(0.5, 4.0), rng.uniform(0.5, 3.0))
        v0 = rng.uniform(0, 30)
        a0 = rng.uniform(-1.3, 1.3) * (lim.a_max_mps2 if rng.random() < 0.5 else lim.d_max_mps2)
        vt = 0.0 if rng.random() < 0.2 else rng.uniform(0, 30)
        prof = velocity_profile(v0, a0, vt, lim)
        if prof.jerk_limit_exceeded:
            continue  # ruckig would undershoot below 0 there; checked separately
        tr = _ruckig(v0, a0, vt, lim)
        assert prof.duration_s == pytest.approx(tr.duration, abs=1e-3)
        for t in np.linspace(0, tr.duration + 1.0, 23):
            pos, vel, acc = tr.at_time(float(t))
            s, v, a = prof.sample(float(t))
            assert v == pytest.approx(vel[0], abs=1e-6)
            assert a == pytest.approx(acc[0], abs=1e-6)
            assert s == pytest.approx(pos[0], abs=1e-5)
        checked += 1
    assert checked > 300


def test_velocity_profile_respects_limits_and_ends_at_target():
    lim = VelocityLimits()
    prof = velocity_profile(5.0, 0.0, 20.0, lim)
    ts = np.linspace(0, prof.duration_s, 500)
    a = np.array([prof.sample(t)[2] for t in ts])
    assert a.max() <= lim.a_max_mps2 + 1e-9
    assert prof.max_abs_jerk() <= lim.j_max_mps3 + 1e-12
    s, v, a_end = prof.sample(prof.duration_s)
    assert v == pytest.approx(20.0) and a_end == pytest.approx(0.0, abs=1e-12)
    # After the profile: constant v_target.
    s2, v2, _ = prof.sample(prof.duration_s + 2.0)
    assert v2 == 20.0 and s2 == pytest.approx(s + 40.0)
    assert not reachable_within(prof, 1.0) and reachable_within(velocity_profile(20.0, 0.3, 20.2, lim), 1.0)


def test_standstill_profile_never_goes_negative():
    rng = np.random.default_rng(7)
    lim = VelocityLimits()
    exceeded = 0
    for _ in range(1000):
        v0, a0 = rng.uniform(0, 6), rng.uniform(-4, 2)
        prof = velocity_profile(v0, a0, 0.0, lim)
        ts = np.linspace(0, prof.duration_s + 1.0, 300)
        vs = np.array([prof.sample(t)[1] for t in ts])
        assert vs.min() >= -1e-9
        assert prof.sample(prof.duration_s + 1.0)[1:] == (0.0, 0.0)
        exceeded += prof.jerk_limit_exceeded
        if prof.jerk_limit_exceeded:
            # Strong braking close to standstill: jerk raised just enough to stop at v = a = 0.
            assert prof.max_abs_jerk() > lim.j_max_mps3
    assert exceeded > 0
    # Standing still with a < 0 is clamped to rest.
    held = velocity_profile(0.0, -1.0, 0.0, lim)
    assert held.clamped and held.duration_s == 0.0 and held.sample(0.5) == (0.0, 0.0, 0.0)


def test_profile_sampling_is_continuous():
    prof = velocity_profile(12.0, 2.5, 3.0, VelocityLimits())
    ts = np.linspace(0, prof.duration_s + 0.5, 4001)
    st = np.array([prof.sample(t) for t in ts])
    assert np.abs(np.diff(st[:, 1])).max() < 0.01
    assert np.abs(np.diff(st[:, 2])).max() < 0.01


def test_transition_time_equals_profile_duration():
    rng = np.random.default_rng(99)
    for _ in range(2000):
        lim = VelocityLimits(rng.uniform(0.5, 3.0), rng.uniform(0.5, 4.0), rng.uniform(0.5, 3.0))
        v0, a0 = rng.uniform(0, 30), rng.uniform(-4, 4)
        vt = 0.0 if rng.random() < 0.3 else rng.uniform(0, 30)
        assert velocity_transition_time(v0, a0, vt, lim) == pytest.approx(
            velocity_profile(v0, a0, vt, lim).duration_s, abs=1e-9
        )
    assert velocity_transition_time(0.0, -1.0, 0.0) == 0.0
