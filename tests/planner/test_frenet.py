"""Frenet frame against analytic curves: line, circle, clothoid, sharp joint."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import fresnel

from planner.frenet import FrenetFrame
from planner.types import Polyline


def _circle(R: float, arc_len: float, ds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = np.concatenate(([0.0], np.cumsum(ds)))
    s = s[s <= arc_len]
    phi = s / R  # centre at (0, R): start at origin heading +x, turning left
    return R * np.sin(phi), R - R * np.cos(phi)


def _spacings(kind: str, n: int, rng: np.random.Generator) -> np.ndarray:
    return np.ones(n) if kind == "regular" else rng.uniform(0.3, 2.5, n)


def test_straight_line_exact():
    f = FrenetFrame(Polyline(np.array([0.0, 10.0, 25.0, 100.0]), np.array([5.0, 5.0, 5.0, 5.0])))
    assert f.length == pytest.approx(100.0)
    assert f.to_frenet(40.0, 7.0) == pytest.approx((40.0, 2.0))
    assert f.to_frenet(40.0, 2.0, s_hint=38.0) == pytest.approx((40.0, -3.0))
    assert f.to_cartesian(12.5, -1.0) == pytest.approx((12.5, 4.0))
    # Linear extrapolation beyond both ends.
    assert f.to_frenet(-5.0, 6.0) == pytest.approx((-5.0, 1.0))
    assert f.to_frenet(110.0, 4.0) == pytest.approx((110.0, -1.0))
    assert f.to_cartesian(-5.0, 1.0) == pytest.approx((-5.0, 6.0))
    assert f.to_cartesian(110.0, -1.0) == pytest.approx((110.0, 4.0))
    assert f.heading(50.0) == pytest.approx(0.0) and f.curvature(50.0) == pytest.approx(0.0)


@pytest.mark.parametrize("spacing", ["regular", "irregular"])
@pytest.mark.parametrize("R", [20.0, 80.0])
def test_circle_curvature_heading_and_round_trip(spacing, R):
    rng = np.random.default_rng(11)
    x, y = _circle(R, 0.9 * math.pi * R, _spacings(spacing, 400, rng))
    f = FrenetFrame(x=x, y=y)
    s = np.linspace(5.0, f.length - 5.0, 200)
    kap = f.curvature_many(s)
    assert np.all(np.abs(kap - 1.0 / R) < 0.01 / R)
    assert all(abs(f.curvature(float(si)) - 1.0 / R) < 0.01 / R for si in s[::10])
    assert np.allclose(f.heading_many(s), s / R, atol=2e-3)
    # Round trip (x, y) -> (s, d) -> (x, y) for points within +-5 m of the path.
    phi = rng.uniform(0.05, 0.85 * math.pi, 300)
    r = R - rng.uniform(-5.0, 5.0, 300)  # d > 0 is towards the centre (left)
    qx, qy = r * np.sin(phi), R - r * np.cos(phi)
    ss, dd = f.to_frenet_many(qx, qy)
    bx, by = f.to_cartesian_many(ss, dd)
    assert np.hypot(bx - qx, by - qy).max() < 0.01
    # s is the arc length (chord polyline is slightly shorter than the arc) and d the offset.
    assert np.abs(ss - phi * R).max() < 0.05
    assert np.abs(dd - (R - r)).max() < 0.05
    # Scalar versions agree with the array versions.
    for k in range(0, 300, 37):
        sk, dk = f.to_frenet(float(qx[k]), float(qy[k]), s_hint=float(ss[k]) + 3.0)
        assert (sk, dk) == pytest.approx((ss[k], dd[k]), abs=1e-9)
        assert f.to_cartesian(sk, dk) == pytest.approx((bx[k], by[k]), abs=1e-9)


@pytest.mark.parametrize("spacing", ["regular", "irregular"])
def test_clothoid_curvature_follows_linear_change(spacing):
    A = 60.0  # clothoid parameter: kappa(s) = s / A^2
    rng = np.random.default_rng(5)
    s_v = np.concatenate(([0.0], np.cumsum(_spacings(spacing, 200, rng))))
    s_v = s_v[s_v <= 120.0]
    fs, fc = fresnel(s_v / (A * math.sqrt(math.pi)))
    x, y = A * math.sqrt(math.pi) * fc, A * math.sqrt(math.pi) * fs
    f = FrenetFrame(x=x, y=y)
    s = np.linspace(10.0, 110.0, 101)
    kap = f.curvature_many(s)
    assert np.abs(kap - s / A**2).max() < 0.01 * (120.0 / A**2)
    assert np.allclose(f.heading_many(s), s**2 / (2 * A**2), atol=5e-3)
    # Round trip off the path.
    qs, qd = rng.uniform(5, 115, 200), rng.uniform(-5, 5, 200)
    qx, qy = f.to_cartesian_many(qs, qd)
    ss, dd = f.to_frenet_many(qx, qy)
    assert np.abs(ss - qs).max() < 1e-6 and np.abs(dd - qd).max() < 1e-6


def test_sharp_joint_is_continuous():
    # Two long straight segments meeting at 60 degrees.
    ang = math.radians(60.0)
    x = np.array([0.0, 50.0, 50.0 + 50.0 * math.cos(ang)])
    y = np.array([0.0, 0.0, 50.0 * math.sin(ang)])
    f = FrenetFrame(x=x, y=y)
    for d in (-3.5, -1.0, 0.0, 2.0, 4.0):
        s_in = np.linspace(40.0, 60.0, 2001)
        px, py = f.to_cartesian_many(s_in, d)
        assert np.hypot(np.diff(px), np.diff(py)).max() < 0.05  # no gaps in Cartesian
        # Points moving smoothly along the offset curve: s moves smoothly, no jumps.
        ss, dd = f.to_frenet_many(px, py)
        assert np.abs(np.diff(ss)).max() < 0.011 + 0.01
        assert np.abs(ss - s_in).max() < 1e-6 and np.abs(dd - d).max() < 1e-6
        # A straight walk across the joint region.
    wx = np.linspace(45.0, 52.0, 701)
    ss, _ = f.to_frenet_many(wx, np.full_like(wx, 1.5))
    assert np.abs(np.diff(ss)).max() < 0.05
    # Heading blends over +-heading_blend_m; curvature finite and integrates to the angle.
    sg = np.linspace(0.0, f.length, 20001)
    kap = f.curvature_many(sg)
    assert np.trapezoid(kap, sg) == pytest.approx(ang, rel=1e-3)
    assert kap.max() < ang / 2.0  # spread over >= 2 m
    assert f.heading(20.0) == pytest.approx(0.0) and f.heading(80.0) == pytest.approx(ang)


def test_scalar_and_array_inverse_agree_without_hint():
    rng = np.random.default_rng(2)
    x, y = _circle(30.0, 0.8 * math.pi * 30.0, _spacings("irregular", 200, rng))
    f = FrenetFrame(x=x, y=y)
    qs, qd = rng.uniform(-10, f.length + 10, 100), rng.uniform(-5, 5, 100)
    qx, qy = f.to_cartesian_many(qs, qd)
    ss, dd = f.to_frenet_many(qx, qy)
    assert np.abs(ss - qs).max() < 1e-6 and np.abs(dd - qd).max() < 1e-6
    for k in range(0, 100, 9):
        assert f.to_frenet(float(qx[k]), float(qy[k])) == pytest.approx((ss[k], dd[k]), abs=1e-9)
        assert f.to_cartesian(float(qs[k]), float(qd[k])) == pytest.approx((qx[k], qy[k]), abs=1e-9)


def test_tabulated_curvature_equals_window_average():
    rng = np.random.default_rng(9)
    s_v = np.concatenate(([0.0], np.cumsum(rng.uniform(0.2, 6.0, 120))))
    h = np.cumsum(rng.normal(0.0, 0.08, len(s_v)))
    x = np.concatenate(([0.0], np.cumsum(np.diff(s_v) * np.cos(h[:-1]))))
    y = np.concatenate(([0.0], np.cumsum(np.diff(s_v) * np.sin(h[:-1]))))
    f = FrenetFrame(x=x, y=y)
    s = rng.uniform(-5.0, f.length + 5.0, 2000)
    exact = f._curvature_exact(s)
    inner = (s > f._ks[0] + f._w) & (s < f._ks[-1] - f._w)  # away from the clipped ends
    assert np.abs(f.curvature_many(s)[inner] - exact[inner]).max() < 1e-9
    on = (s >= f._ks[0]) & (s <= f._ks[-1])  # beyond the knots the end value is kept
    assert np.abs(f.curvature_many(s)[on] - exact[on]).max() < 0.05 * np.abs(exact).max()
    assert all(f.curvature(float(si)) == pytest.approx(f.curvature_many(si), abs=1e-12) for si in s[:50])


@pytest.mark.parametrize("seed", range(6))
def test_random_polylines_round_trip(seed):
    rng = np.random.default_rng(seed)
    s_v = np.concatenate(([0.0], np.cumsum(rng.uniform(0.2, 8.0, 100))))
    for sigma, exact_sd in ((0.05, True), (0.4, False)):
        h = np.cumsum(rng.normal(0.0, sigma, len(s_v)))
        x = np.concatenate(([0.0], np.cumsum(np.diff(s_v) * np.cos(h[:-1]))))
        y = np.concatenate(([0.0], np.cumsum(np.diff(s_v) * np.sin(h[:-1]))))
        f = FrenetFrame(x=x, y=y)
        qs, qd = rng.uniform(-5.0, f.length + 5.0, 300), rng.uniform(-3.0, 3.0, 300)
        qx, qy = f.to_cartesian_many(qs, qd)
        ss, dd = f.to_frenet_many(qx, qy)
        bx, by = f.to_cartesian_many(ss, dd)
        assert np.hypot(bx - qx, by - qy).max() < 1e-6  # always the same point
        if exact_sd:  # gently curved: (s, d) is unique and recovered
            assert np.abs(ss - qs).max() < 1e-6 and np.abs(dd - qd).max() < 1e-6
            for k in range(0, 300, 30):
                hint = float(qs[k]) + rng.uniform(-5.0, 5.0)
                assert f.to_frenet(float(qx[k]), float(qy[k]), hint) == pytest.approx(
                    (qs[k], qd[k]), abs=1e-6
                )


@pytest.mark.parametrize("seed", range(4))
def test_metric_curvature_is_the_tangential_stretch_of_the_mapping(seed):
    """t_i . dX/ds = 1 - kappa_m(s) d for every d (the frame's own offset mapping), kappa_m
    tabulated within 1e-3 of its exact value; 0 beyond the ends; scalar = array lookup."""
    rng = np.random.default_rng(seed)
    n = 25
    h = np.cumsum(rng.uniform(-0.35, 0.35, n))  # joints up to 20 deg, segments 1.5-12 m
    L = rng.uniform(1.5, 12.0, n)
    x = np.concatenate(([0.0], np.cumsum(L * np.cos(h))))
    f = FrenetFrame(x=x, y=np.concatenate(([0.0], np.cumsum(L * np.sin(h)))))
    sv = f.s_vertices
    s = rng.uniform(0.0, f.length, 400)
    seg = np.clip(np.searchsorted(sv, s, side="right") - 1, 0, len(L) - 1)
    eps = 1e-5
    s = np.clip(s, sv[seg] + 2 * eps, sv[seg + 1] - 2 * eps)  # the difference within one segment
    km = f.metric_curvature_many(s)
    for d in (-3.2, 1.6, 3.2):
        x1, y1 = f.to_cartesian_many(s + eps, d)
        x0, y0 = f.to_cartesian_many(s - eps, d)
        stretch = ((x1 - x0) * f._ux[seg] + (y1 - y0) * f._uy[seg]) / (2 * eps)
        assert np.abs(stretch - (1.0 - km * d)).max() < 2e-3 * max(1.0, np.abs(km).max() * 3.2)
    assert f.metric_curvature(-5.0) == 0.0 and f.metric_curvature(f.length + 5.0) == 0.0
    for si in s[:50]:
        assert f.metric_curvature(float(si)) == pytest.approx(float(f.metric_curvature_many(si)), abs=1e-12)
    # the turn of the path: kappa_m integrates over each segment to the change of sin(phi),
    # phi the angle between the interpolated normal and the segment normal; in total about the
    # path's heading change for small joints
    sg = np.sort(np.concatenate((np.linspace(0.0, f.length, 200001), f._ms)))
    assert np.trapezoid(f.metric_curvature_many(sg), sg) == pytest.approx(h[-1] - h[0], abs=0.05)


def test_metric_curvature_of_a_circle():
    x, y = _circle(50.0, 150.0, np.ones(150))
    f = FrenetFrame(x=x, y=y)
    s = np.linspace(5.0, 140.0, 500)
    assert np.allclose(f.metric_curvature_many(s), 1.0 / 50.0, rtol=1e-3)


def test_frame_arrays_of_random_polylines():
    """Random polylines with repeated vertices and full reversals (the fallback normal): unit
    vertex normals, arc length the sum of the distinct segments, strictly increasing tables;
    fewer than 2 distinct vertices is an error."""
    rng = np.random.default_rng(3)
    reversals = errors = 0
    for _ in range(300):
        n = int(rng.integers(1, 60))
        x = np.cumsum(rng.normal(size=n) * rng.uniform(0.01, 5.0))
        y = np.cumsum(rng.normal(size=n) * 3.0)
        if rng.random() < 0.3:
            k = int(rng.integers(0, n))
            x[k : k + 2], y[k : k + 2] = x[k], y[k]
        if rng.random() < 0.2 and n >= 4:  # back along the last segments
            x, y = np.concatenate((x, x[::-1][1:4])), np.concatenate((y, y[::-1][1:4]))
            reversals += 1
        seg = np.hypot(np.diff(x), np.diff(y))
        if int(np.sum(seg > 1e-6)) < 1:
            with pytest.raises(ValueError):
                FrenetFrame(x=x, y=y)
            errors += 1
            continue
        f = FrenetFrame(x=x, y=y)
        assert f.length == pytest.approx(float(np.sum(seg[seg > 1e-6])), rel=1e-12)
        assert np.allclose(np.hypot(f._nx, f._ny), 1.0, atol=1e-12)
        for tab in (f.s_vertices, f._ks, f._ms):
            assert np.all(np.diff(tab) > 0.0)
    assert reversals > 20 and errors > 0


def test_to_cartesian_many_is_the_scalar_mapping():
    """The vectorised mapping (any shape of s, d broadcast) and the scalar one (`frame_xy`,
    what Pure Pursuit reads) give the same points, also beyond both ends."""
    rng = np.random.default_rng(4)
    for _ in range(100):
        n = int(rng.integers(2, 40))
        x, y = np.cumsum(rng.uniform(0.1, 4.0, n)), np.cumsum(rng.normal(size=n))
        fr = FrenetFrame(Polyline(x, y))
        s = rng.uniform(-10.0, fr.length + 10.0, int(rng.integers(1, 120)))
        for d in (float(rng.normal()), rng.normal(size=len(s)) * 3.0):
            px, py = fr.to_cartesian_many(s, d)
            dd = np.broadcast_to(d, s.shape)
            ref = np.array([fr.to_cartesian(si, di) for si, di in zip(s, dd, strict=True)])
            assert np.allclose(px, ref[:, 0], rtol=0, atol=1e-9) and np.allclose(py, ref[:, 1], rtol=0, atol=1e-9)
            qx, qy = fr.to_cartesian_many(s[None, :], np.asarray(d)[None, ...] if np.ndim(d) else d)
            assert qx.shape == (1, len(s)) and np.array_equal(qx[0], px) and np.array_equal(qy[0], py)
