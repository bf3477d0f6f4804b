"""runner.sim.smoothing: the lane polygons turned into a curve the ego can drive."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runner.sim.smoothing import smooth_path


def _turn_curvature(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """|turn angle| at each inner vertex over the mean length of its two segments [1/m]."""
    ax, ay, bx, by = np.diff(x)[:-1], np.diff(y)[:-1], np.diff(x)[1:], np.diff(y)[1:]
    turn = np.arctan2(ax * by - ay * bx, ax * bx + ay * by)
    return np.abs(turn) / (0.5 * (np.hypot(ax, ay) + np.hypot(bx, by)))


def _distance_to_polygon(px: np.ndarray, py: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    best = np.full(len(px), np.inf)
    for i in range(len(x) - 1):
        dx, dy = x[i + 1] - x[i], y[i + 1] - y[i]
        u = np.clip(((px - x[i]) * dx + (py - y[i]) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
        best = np.minimum(best, np.hypot(px - x[i] - u * dx, py - y[i] - u * dy))
    return best


def test_a_kink_is_turned_into_a_curve_close_to_the_lane() -> None:
    # a joint of 0.34 rad between two long segments (OSM shapes, edges meeting at an angle)
    x, y = np.array([0.0, 150.0, 290.0]), np.array([0.0, 0.0, 50.0])
    sx, sy, lab = smooth_path(x, y)
    # spread over ~10 m: at 12 m/s within nuPlan's 4.89 m/s^2 (v^2 kappa = 4.5)
    assert _turn_curvature(sx, sy).max() < 0.032
    dev = _distance_to_polygon(sx, sy, x, y)
    assert dev.max() < 0.75  # the apex is cut by less than the room beside a car in a 3.2 m lane
    far = np.abs(lab - 150.0) > 15.0
    assert dev[far].max() < 0.01  # and the lane away from the joint is kept
    assert lab[0] == 0.0 and lab[-1] == pytest.approx(150.0 + math.hypot(140.0, 50.0))
    assert np.all(np.diff(lab) > 0.0)
    # each point carries the polygon s of where it was made from (within its deviation)
    s_poly = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    at = np.interp(lab, s_poly, x), np.interp(lab, s_poly, y)
    assert np.hypot(at[0] - sx, at[1] - sy).max() < 1.0


def test_chords_of_a_ramp_become_the_arc_through_them() -> None:
    # 15 m chords of a circle of radius 50 m: a joint of 0.3 rad every 15 m
    th = np.arange(0.0, 1.6, 0.3)
    r = 50.0
    x, y = r * np.sin(th), r * (1.0 - np.cos(th))
    sx, sy, _ = smooth_path(x, y)
    inner = _turn_curvature(sx, sy)[5:-5]
    assert inner.max() == pytest.approx(1.0 / r, rel=0.2)  # 1 / R, not 0.3 rad at every joint
    # inside the arc by about the chords' sagitta (0.56 m), never outside it
    radial = np.hypot(sx, sy - r)
    assert radial.max() <= r + 0.05 and radial.min() >= r - 0.7


def test_a_straight_lane_stays_straight_with_its_end_points_only() -> None:
    x, y = np.linspace(0.0, 200.0, 41), np.linspace(0.0, 100.0, 41)
    sx, sy, lab = smooth_path(x, y)
    assert len(sx) == 2
    assert (sx[0], sy[0], sx[-1], sy[-1]) == pytest.approx((0.0, 0.0, 200.0, 100.0), abs=1e-6)
    assert lab[-1] == pytest.approx(math.hypot(200.0, 100.0))


def test_a_path_shorter_than_four_spacings_is_kept() -> None:
    x, y = np.array([0.0, 1.0, 2.5]), np.array([0.0, 0.2, 0.0])
    sx, sy, lab = smooth_path(x, y)
    assert sx.tolist() == x.tolist() and sy.tolist() == y.tolist() and lab[0] == 0.0
