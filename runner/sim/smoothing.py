"""The reference path the planner is given: the lane centre lines, smoothed to a drivable curve.

SUMO lane shapes are polygons. Junction-internal lanes turn through their whole angle in a few
short segments (a right turn of 1.9 rad within 4 m, a radius of 1-2 m), ramps are chords of 15 m
with joints of 0.3 rad. The planner drives its reference path exactly where it keeps its lane
(d = 0 maps onto the polygon), so the executed heading turned at every joint: at 8.5 m/s the
nuPlan lateral-acceleration bound (4.89 m/s^2) failed in 73 % of the reference runs of
2026-12-21 and the yaw-rate bound (0.95 rad/s) in 55 %, with the planned speeds within the
planner's own curvature limits. `smooth_path` turns the polygon into a curve with continuous
curvature close to it:

1. **Corner cutting** (Chaikin, `CHAIKIN_ITERATIONS` rounds, ends kept): every segment is
   replaced by the points 1/4 and 3/4 along it, at most `CHAIKIN_CUT_M` from its ends. The limit
   curve passes through the segment midpoints tangent to the segments, so a polygon of chords
   becomes the arc through them (curvature = joint angle / chord length: 1/R on a ramp of
   radius R, not a spike at every joint), and the cut on a long straight segment stays short.
2. **Resampling** at `SPACING_M` along the cut polygon.
3. **Discrete smoothing**: the points p minimising sum |p_i - r_i|^2 + mu sum |p_{i-1} - 2 p_i
   + p_{i+1}|^2 (r the resampled points), one banded linear system per coordinate; mu =
   (SMOOTH_LENGTH_M / SPACING_M)^4 sets the length over which a remaining kink is spread. The
   system is linear: a straight line stays straight, a circle of radius R shrinks by about
   SMOOTH_LENGTH_M^4 / R^3 (2 mm at R = 20 m).

Every output point carries the arc length along the input polygon of the point it was made
from (the same linear combination of the input's arc lengths as of its coordinates), so an s
measured along the polygon (band ends, stop lines, junctions, the goal) maps onto the smoothed
path by linear interpolation (`runner.sim.observe`).

`runner.sim.observe` smooths each chain of lanes once, whole, and cuts every cycle's path from
it: a path smoothed after the cut changed its corners as the cut moved (Chaikin's first cut
depends on the first segment's length), and the ego drifted off each new path by 0.2 m.

Deviation from the polygon and largest curvature (`tests/runner/sim/test_smoothing.py`): a joint
of 0.34 rad between long segments is cut by 0.69 m and turns at 0.029 1/m (12 m/s: 4.2 m/s^2);
15 m chords of a 50 m radius become the arc through them (0.022 1/m, 0.55 m inside the vertices,
where the polygon lies inside the arc itself); a right angle of two 10 m segments is cut by
1.35 m. Straight stretches keep their end points only (`SIMPLIFY_TOL_M`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import solveh_banded

from planner.jit import njit
from runner.sim.lanegraph import cum_length

CHAIKIN_ITERATIONS = 3
CHAIKIN_CUT_M = 4.0
SPACING_M = 1.0
SMOOTH_LENGTH_M = 2.0
# Points of the smoothed path within this of the chord between their kept neighbours are dropped
# (Douglas-Peucker) [m]: straight stretches keep their end points only, curves a vertex every
# 1-3 m. Vertices cost the search (its rollouts walk the frame's tables vertex by vertex): at
# 2 mm (a vertex every metre of a curve, 2.4 times as many as at 1 cm) the search took 1.3-1.5
# times as long per node as on the lanes' polygons (default suite, not interleaved).
SIMPLIFY_TOL_M = 0.01


def _chaikin(P: np.ndarray, iterations: int, cut_m: float) -> np.ndarray:
    """Rows (x, y, label) after `iterations` rounds of corner cutting, first and last row kept."""
    for _ in range(iterations):
        if len(P) < 3:
            return P
        a, b = P[:-1], P[1:]
        seg = np.hypot(b[:, 0] - a[:, 0], b[:, 1] - a[:, 1])
        f = np.where(seg > 0.0, np.minimum(0.25, cut_m / np.maximum(seg, 1e-12)), 0.25)[:, None]
        q = a + f * (b - a)
        r = b - f * (b - a)
        out = np.empty((2 * len(a), 3))
        out[0::2] = q
        out[1::2] = r
        P = np.vstack((P[:1], out[1:-1], P[-1:]))
    return P


def _second_difference_system(n: int, mu: float) -> np.ndarray:
    """I + mu D^T D in solveh_banded's upper form (D: the (n-2) x n second-difference matrix)."""
    d0 = np.full(n, 6.0)
    d0[[0, -1]] = 1.0
    d0[[1, -2]] = 5.0
    d1 = np.full(n - 1, -4.0)
    d1[[0, -1]] = -2.0
    ab = np.zeros((3, n))
    ab[2] = 1.0 + mu * d0
    ab[1, 1:] = mu * d1
    ab[0, 2:] = mu
    return ab


@njit(cache=True)
def _simplify(x: np.ndarray, y: np.ndarray, tol: float) -> np.ndarray:
    """Indices kept by Douglas-Peucker with tolerance tol (first and last always)."""
    n = len(x)
    keep = np.zeros(n, dtype=np.bool_)
    keep[0] = True
    keep[n - 1] = True
    stack = [(0, n - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        dx, dy = x[j] - x[i], y[j] - y[i]
        L = math.hypot(dx, dy)
        best, k = -1.0, -1
        for m in range(i + 1, j):
            if L > 1e-12:
                e = abs(dx * (y[m] - y[i]) - dy * (x[m] - x[i])) / L
            else:
                e = math.hypot(x[m] - x[i], y[m] - y[i])
            if e > best:
                best, k = e, m
        if best > tol:
            keep[k] = True
            stack.append((i, k))
            stack.append((k, j))
    return np.flatnonzero(keep)


def smooth_path(
    x: np.ndarray,
    y: np.ndarray,
    *,
    iterations: int = CHAIKIN_ITERATIONS,
    cut_m: float = CHAIKIN_CUT_M,
    spacing_m: float = SPACING_M,
    length_m: float = SMOOTH_LENGTH_M,
    tol_m: float = SIMPLIFY_TOL_M,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, y, s along the input) of the smoothed path (module docstring); its first and last
    labels are 0 and the input's length. A path shorter than 4 spacings is returned as it is."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    s_in = cum_length(x, y)
    total = float(s_in[-1])
    n = int(round(total / spacing_m))
    if n < 4:
        return x, y, s_in
    P = _chaikin(np.column_stack((x, y, s_in)), iterations, cut_m)
    c = cum_length(P[:, 0], P[:, 1])
    u = np.linspace(0.0, float(c[-1]), n + 1)
    rx, ry, lab = (np.interp(u, c, P[:, k]) for k in range(3))
    lab[0], lab[-1] = 0.0, total
    if length_m > 0.0:
        ab = _second_difference_system(n + 1, (length_m * n / float(c[-1])) ** 4)
        rx = solveh_banded(ab, rx, check_finite=False)
        ry = solveh_banded(ab, ry, check_finite=False)
    if tol_m > 0.0:
        keep = _simplify(rx, ry, tol_m)
        rx, ry, lab = rx[keep], ry[keep], lab[keep]
    return rx, ry, lab
