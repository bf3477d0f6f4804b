"""Frenet frame (s, d) along a polyline reference path (d > 0 to the left).

Mapping (continuous across vertices, also for d != 0): on segment i from P_i to P_{i+1}
(length L_i, arc length s_i at P_i, tau = (s - s_i) / L_i in [0, 1])

    (x, y) = P_i + tau (P_{i+1} - P_i) + d * N(tau),   N(tau) = normalize((1 - tau) N_i + tau N_{i+1})

where N_i is the normalised sum L_i n_{i-1} + L_{i-1} n_i of the left normals n of the segments
meeting at vertex i, each weighted by the other segment's length (the segment normal at both
ends). Beyond the ends the first / last segment is extended linearly.
On a circle through the vertices these lines are exactly radial. `to_frenet` inverts this map
exactly: on a candidate segment, tau solves cross(Q - P(tau), N(tau)) = 0, a quadratic in tau;
among candidate segments the solution with the smallest |d| wins.

Heading theta(s) [rad] is piecewise linear in s through knots carrying the (unwrapped) segment
headings: at the segment midpoint for short segments, at min(L/2, heading_blend_m) from either
end for long ones (so long straight segments keep their exact heading and a joint's heading
change is spread over at most 2 heading_blend_m). For vertices on a circle this is the exact
heading. Curvature [1/m] is the window average of d theta / ds:

    kappa(s) = (theta(s + w) - theta(s - w)) / (2 w),   w = curvature_halfwidth_m

(clipped to the knot range at the ends), which is exact for circles and linear curvature and
robust at sharp polyline joints. Being the window average of a piecewise-constant function it
is piecewise linear with breakpoints at the knots +- w: it is tabulated there once, so a
scalar lookup is one bisection (beyond the knots the end value is kept).

Metric curvature (`metric_curvature`, what converts between Cartesian speed and Frenet rates):
the smoothed curvature above does not match the offset mapping, which spreads a joint's turn
over both adjacent segments (at d != 0 the speed of the mapped positions differed from
s' (1 - kappa d) by up to ~20 % at sharp joints). The mapping's own stretch is exact: on segment
i, with t_i its unit tangent and N(s) the interpolated unit normal,

    dX/ds = t_i + d dN/ds,   t_i . dX/ds = 1 - kappa_m(s) d,   kappa_m(s) = -t_i . dN/ds
    dN/ds = (dM - N (N . dM)) / (|M| L_i),   M = (1 - tau) N_i + tau N_{i+1},  dM = N_{i+1} - N_i

independent of d. kappa_m integrates to the segment's share of the turn of both its vertices
and jumps at vertices; beyond the ends (constant end normal) it is 0. It is tabulated at
tau = 0, 1/4, 1/2, 3/4 and just before 1 of every segment (the left value of a vertex 1e-6 m
before it, breakpoints strictly increasing), linear in between (within 2 % of the exact
kappa_m for joints up to 30 deg, 4 % at 45 deg: a speed error of that times kappa_m d).
The frame is not orthogonal (N(tau) is not perpendicular to t_i): with phi the angle between
N and the segment normal (up to about half a joint's turn), the speed has two more terms that
the conversions neglect, -d' sin(phi) along t_i (lateral motion across a joint, ~1-3 % of the
speed for d' ~ 1 m/s at 20 deg joints) and s' d |dN/ds| sin(phi) across it (second order in
the speed; only at joints of 45 deg and more on segments of a few metres, where 1 - kappa_m d
is small, does it reach ~15 %).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import NamedTuple

import numpy as np

from planner.jit import leaf, njit
from planner.types import Polyline

__all__ = ["MIN_STRETCH", "FrameArrays", "FrenetFrame", "frame_xy", "lerp", "lerp_from", "to_reference_s", "walk"]

# Python-list copies of the arrays for the scalar inverse (`to_frenet`: `_nearest_segment`,
# `_seg_of`), which indexes them per vertex: built on first access (`FrenetFrame.__getattr__`),
# as most frames of a planning cycle never read them.
_LISTS = {
    "_l_s": "s_vertices",
    "_l_x": "x",
    "_l_y": "y",
    "_l_len": "_seg_len",
    "_l_ux": "_ux",
    "_l_uy": "_uy",
}

# The stretch 1 - kappa_m d of every conversion between Cartesian speed and Frenet rates is kept
# >= this. The frame is singular where d reaches the radius 1 / kappa_m (an ego 1.5 m off the
# reference at a sharp joint: 1 - kappa_m d = 0.08 made s' = 12 v, and the trajectory's quintic
# sent the ego at 171 m/s; docs/design/frenet-metric.md).
MIN_STRETCH = 0.5

# interior sample points per segment of the metric-curvature table (plus both ends)
_METRIC_TAU = np.array([0.0, 0.25, 0.5, 0.75, 1.0])


class FrameArrays(NamedTuple):
    """The frame as arrays for compiled code (`FrenetFrame.arrays`).

    seg[i] = (s_i, L_i, x_i, y_i, ux_i, uy_i, nx_i, ny_i, nx_i+1, ny_i+1) of segment i (what
    `frame_xy` reads); s_v: the vertices' arc lengths; ends = (nx_0, ny_0, nx_n, ny_n), the end
    normals; ks, kh: the heading knots; ms, mv: the metric curvature's table."""

    seg: np.ndarray
    s_v: np.ndarray
    ends: np.ndarray
    ks: np.ndarray
    kh: np.ndarray
    ms: np.ndarray
    mv: np.ndarray


def _cross(ax: float, ay: float, bx: float, by: float) -> float:
    return ax * by - ay * bx


def _unwrap(p: np.ndarray) -> np.ndarray:
    """np.unwrap(p) (period 2 pi) of a 1-D float array, the same operations without numpy's
    generic axis / dtype handling."""
    dd = p[1:] - p[:-1]
    ddmod = np.mod(dd + math.pi, 2.0 * math.pi) - math.pi
    np.copyto(ddmod, math.pi, where=(ddmod == -math.pi) & (dd > 0))
    ph_correct = ddmod - dd
    np.copyto(ph_correct, 0.0, where=np.abs(dd) < math.pi)
    up = p.copy()
    up[1:] = p[1:] + ph_correct.cumsum()
    return up


# ---- table lookups (compiled; the search's rollouts call them per sample) ---------------------


@leaf
def _bisect_right(arr, x):
    lo, hi = 0, arr.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if x < arr[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@leaf
def walk(arr, x, q):
    """bisect_right(arr, x) - 1 (clamped at 0), walking from the index q of a nearby x: the
    rollouts query increasing s, so this is O(1) where a bisection costs log(n) on the long
    vertex tables of junction-internal lanes."""
    n = arr.shape[0]
    if q < 0:
        q = 0
    elif q > n - 1:
        q = n - 1
    while q + 1 < n and arr[q + 1] <= x:
        q += 1
    while q > 0 and arr[q] > x:
        q -= 1
    return q


@leaf
def lerp_from(xs, ys, s, q):
    """Piecewise-linear ys(xs) at s (xs strictly increasing, the end values kept beyond the
    ends); q: index hint (`walk`); returns (value, index)."""
    if s <= xs[0]:
        return ys[0], q
    if s >= xs[xs.shape[0] - 1]:
        return ys[ys.shape[0] - 1], q
    q = walk(xs, s, q)
    return ys[q] + (ys[q + 1] - ys[q]) * (s - xs[q]) / (xs[q + 1] - xs[q]), q


@leaf
def lerp(xs, ys, s):
    """`lerp_from` without a hint."""
    return lerp_from(xs, ys, s, _bisect_right(xs, s) - 1)[0]


@leaf
def frame_xy(seg, s_v, ends, s, d, q):
    """(x, y, segment index) of path coordinates (s, d) on the frame's arrays (FrameArrays seg,
    s_v, ends; module docstring: the interpolated normal, the end segments extended linearly);
    q: index hint."""
    last = seg.shape[0] - 1
    q = walk(s_v, s, q)
    q = last if q > last else q
    s_i, Lq, x_i, y_i, ux_i, uy_i = seg[q, 0], seg[q, 1], seg[q, 2], seg[q, 3], seg[q, 4], seg[q, 5]
    tau = (s - s_i) / Lq
    x = x_i + tau * Lq * ux_i
    y = y_i + tau * Lq * uy_i
    if tau <= 0.0 and q == 0:
        x, y = x + d * ends[0], y + d * ends[1]
    elif tau >= 1.0 and q == last:
        x, y = x + d * ends[2], y + d * ends[3]
    else:
        nx = (1.0 - tau) * seg[q, 6] + tau * seg[q, 8]
        ny = (1.0 - tau) * seg[q, 7] + tau * seg[q, 9]
        kk = d / math.sqrt(nx * nx + ny * ny)
        x, y = x + kk * nx, y + kk * ny
    return x, y, q


@leaf
def to_reference_s(ms, mv, s0, d, ss, n):
    """Reference-path s of lane-keeping samples at offset d, in place on ss[:n]: ss[m] - s0 is
    the distance driven along the offset curve, ds = du / (1 - kappa_m(s) d) with the metric
    curvature (table ms, mv) at the previous sample (the stretch of the offset mapping, clamped at
    MIN_STRETCH), so that an edge's speeds are the speeds of its positions, as in the
    trajectory's Frenet rates. Unchanged at d = 0. (Counting s as the distance driven at any d
    made the trajectory's boundary rates s' = v / (1 - kappa d) disagree with the states' s: on
    a 60 m circle at d = 3.2 the acceleration oscillated by +-3.7 m/s^2 within every step.)"""
    if d == 0.0:
        return
    q = _bisect_right(ms, s0) - 1
    s = s0
    u_prev = s0
    for m in range(n):
        k, q = lerp_from(ms, mv, s, q)
        f = 1.0 - k * d
        u = ss[m]
        s = s + (u - u_prev) / (f if f > MIN_STRETCH else MIN_STRETCH)
        u_prev = u
        ss[m] = s


# ---- construction (compiled: the same values as numpy's vectorised form, cheaper per frame) ----


def _frame_arrays(xa: np.ndarray, ya: np.ndarray, heading_blend_m: float) -> tuple:
    """The frame's arrays of the vertices xa, ya (FrenetFrame.__init__): (x, y, seg_len, ux, uy,
    s_vertices, nx, ny, heading knots k_s, k_h, metric table ms, mv). np.arctan2 stays numpy's
    (numba's libm atan2 differs from numpy's in the last bit)."""
    if xa.ndim != 1 or ya.shape != xa.shape:
        raise ValueError(f"FrenetFrame needs 1-D x and y of one length, got shapes {xa.shape} and {ya.shape}")
    if len(xa) >= 2:
        xa, ya, dx, dy, seg_len = _segments(np.ascontiguousarray(xa), np.ascontiguousarray(ya))
    if len(xa) < 2:
        raise ValueError("FrenetFrame needs at least 2 distinct vertices")
    h = _unwrap(np.arctan2(dy, dx))
    return _frame_rest(xa, ya, dx, dy, seg_len, h, heading_blend_m, _METRIC_TAU)


@njit(cache=True)
def _segments(xa, ya):
    """Repeated vertices (segments of length <= 1e-6) dropped; (x, y, dx, dy, seg_len)."""
    n = len(xa)
    keep = np.empty(n, dtype=np.bool_)
    m = 0
    for i in range(n):
        keep[i] = i == 0 or math.hypot(xa[i] - xa[i - 1], ya[i] - ya[i - 1]) > 1e-6
        m += keep[i]
    if m < n:
        xa, ya = xa[keep], ya[keep]
    dx = xa[1:] - xa[:-1]
    dy = ya[1:] - ya[:-1]
    seg_len = np.empty(len(dx))
    for i in range(len(dx)):
        seg_len[i] = math.hypot(dx[i], dy[i])
    return xa, ya, dx, dy, seg_len


@njit(cache=True)
def _frame_rest(xa, ya, dx, dy, seg_len, h, blend, tau):
    """The frame's arrays after the segment headings h.

    Vertex normals: the bisector of the adjacent left normals (-uy, ux), each weighted by the
    other segment's length (radial for vertices on a circle, also with irregular spacing: the
    plain bisector is off by (L_i - L_{i-1}) / (4 R)); a full reversal takes the incoming
    segment normal. Heading knots at min(L/2, blend) from both ends of every segment (ties
    dropped). The metric curvature kappa_m = -t_i . dN/ds (module docstring) at tau in _METRIC_TAU
    of every segment, the value at tau = 1 placed just before the vertex, 0 beyond both ends:
    with N = M / |M|, M = N_i + tau dM and the per-segment dot products a = t.N_i, b = t.dM,
    c = N_i.dM, e = dM.dM (|N_i| = 1) the numerator is linear in tau,
        kappa_m = -((b - a c) + tau (b c - a e)) / (L_i |M|^3),  |M|^2 = 1 + 2 c tau + e tau^2
    """
    ns = len(seg_len)
    ux = dx / seg_len
    uy = dy / seg_len
    s_v = np.empty(ns + 1)
    s_v[0] = 0.0
    acc = 0.0
    for i in range(ns):
        acc = seg_len[i] if i == 0 else acc + seg_len[i]
        s_v[i + 1] = acc
    nx = np.empty(ns + 1)
    ny = np.empty(ns + 1)
    nx[0], ny[0] = -uy[0], ux[0]
    nx[ns], ny[ns] = -uy[ns - 1], ux[ns - 1]
    for i in range(1, ns):
        nx[i] = seg_len[i] * -uy[i - 1] + seg_len[i - 1] * -uy[i]
        ny[i] = seg_len[i] * ux[i - 1] + seg_len[i - 1] * ux[i]
    for i in range(ns + 1):
        if math.hypot(nx[i], ny[i]) < 1e-9:  # a full reversal: the incoming segment normal
            j = 0 if i == 0 else i - 1
            nx[i], ny[i] = -uy[j], ux[j]
        nn = math.hypot(nx[i], ny[i])
        nx[i] = nx[i] / nn
        ny[i] = ny[i] / nn
    k_s = np.empty(2 * ns)
    k_h = np.empty(2 * ns)
    for i in range(ns):
        off = seg_len[i] / 2.0
        off = off if off <= blend else blend
        k_s[2 * i] = s_v[i] + off
        k_s[2 * i + 1] = s_v[i + 1] - off
        k_h[2 * i] = k_h[2 * i + 1] = h[i]
    uniq = np.empty(2 * ns, dtype=np.bool_)
    uniq[0] = True
    for i in range(1, 2 * ns):
        uniq[i] = k_s[i] - k_s[i - 1] > 1e-9
    nt = len(tau)
    bs = np.empty(ns * nt + 2)
    bv = np.empty(ns * nt + 2)
    for i in range(ns):
        n0x, n0y = nx[i], ny[i]
        dmx, dmy = nx[i + 1] - n0x, ny[i + 1] - n0y
        a = ux[i] * n0x + uy[i] * n0y
        b = ux[i] * dmx + uy[i] * dmy
        c = n0x * dmx + n0y * dmy
        e = dmx * dmx + dmy * dmy
        L = seg_len[i]
        for j in range(nt):
            t = tau[j]
            m2 = 1.0 + (2.0 * c) * t + e * (t * t)
            bv[1 + i * nt + j] = -((b - a * c) + (b * c - a * e) * t) / (L * m2 * math.sqrt(m2))
            bs[1 + i * nt + j] = s_v[i] + L * t
        eps = 1e-3 * L
        bs[1 + i * nt + nt - 1] = s_v[i + 1] - (1e-6 if 1e-6 <= eps else eps)
    eps = 1e-3 * seg_len[0]
    bs[0] = -(1e-6 if 1e-6 <= eps else eps)
    eps = 1e-3 * seg_len[ns - 1]
    bs[ns * nt + 1] = s_v[ns] + (1e-6 if 1e-6 <= eps else eps)
    bv[0] = bv[ns * nt + 1] = 0.0
    keep = np.empty(ns * nt + 2, dtype=np.bool_)
    keep[0] = True
    for i in range(1, ns * nt + 2):
        keep[i] = bs[i] > bs[i - 1]  # strictly increasing (float ties)
    return xa, ya, seg_len, ux, uy, s_v, nx, ny, k_s[uniq], k_h[uniq], bs[keep], bv[keep]


@njit(cache=True)
def _to_cartesian(s, d, s_v, x, y, seg_len, ux, uy, nx, ny):
    """FrenetFrame.to_cartesian_many per sample of 1-D s and d (NaN s maps to the last segment;
    beyond the ends the end normal is kept)."""
    n = len(s)
    m = len(seg_len)
    px = np.empty(n)
    py = np.empty(n)
    for q in range(n):
        sq = s[q]
        lo, hi = 0, len(s_v)
        while lo < hi:
            mid = (lo + hi) >> 1
            if sq < s_v[mid]:
                hi = mid
            else:
                lo = mid + 1
        i = lo - 1
        i = 0 if i < 0 else (m - 1 if i > m - 1 else i)
        tau = (sq - s_v[i]) / seg_len[i]
        bx = x[i] + (sq - s_v[i]) * ux[i]
        by = y[i] + (sq - s_v[i]) * uy[i]
        tc = 0.0 if tau < 0.0 else (1.0 if tau > 1.0 else tau)
        ax = (1.0 - tc) * nx[i] + tc * nx[i + 1]
        ay = (1.0 - tc) * ny[i] + tc * ny[i + 1]
        k = d[q] / math.hypot(ax, ay)
        px[q] = bx + k * ax
        py[q] = by + k * ay
    return px, py


class FrenetFrame:
    """Precomputed Frenet frame of a polyline. Scalar methods take floats; `_many` numpy arrays;
    `arrays` is the frame as arrays for compiled code.

    The arrays are built in __init__; their Python-list copies (`_l_*`, for the scalar inverse)
    only when first read."""

    def __init__(
        self,
        path: Polyline | None = None,
        x: np.ndarray | None = None,
        y: np.ndarray | None = None,
        heading_blend_m: float = 2.5,
        curvature_halfwidth_m: float = 1.5,
        search_radius_m: float = 15.0,
    ) -> None:
        if path is not None:
            x, y = path.x, path.y
        if x is None or y is None:
            raise ValueError("FrenetFrame needs a Polyline or x and y arrays")
        xa, ya, seg_len, ux, uy, s_v, nx, ny, k_s, k_h, ms, mv = _frame_arrays(
            np.asarray(x, dtype=float), np.asarray(y, dtype=float), float(heading_blend_m)
        )
        self._ks, self._kh = k_s, k_h
        self.x, self.y = xa, ya
        self.s_vertices = s_v
        self._seg_len, self._ux, self._uy, self._nx, self._ny = seg_len, ux, uy, nx, ny
        self._w = float(curvature_halfwidth_m)
        self._search_radius = float(search_radius_m)
        self._n_seg = len(seg_len)
        self._tree: tuple | None = None
        self._length = float(s_v[-1])
        self._ms, self._mv = ms, mv  # the metric curvature's table (_frame_rest)
        self._arrays: FrameArrays | None = None
        # the smoothed curvature's table (_cs, _cv): on first read

    def __getattr__(self, name: str) -> list[float]:
        """The lazily built Python-list copies `_l_*` of the arrays (module-level _LISTS) and the
        smoothed curvature's table `_cs`, `_cv` (the planner's conversions read the metric
        curvature; `curvature` is for other users)."""
        if name in ("_cs", "_cv"):
            self._build_curvature_table()
            return self.__dict__[name]
        src = _LISTS.get(name)
        if src is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        out = getattr(self, src).tolist()
        setattr(self, name, out)
        return out

    @property
    def length(self) -> float:
        """Arc length of the polyline [m]."""
        return self._length

    @property
    def arrays(self) -> FrameArrays:
        """The frame as arrays for compiled code (built on first read)."""
        if self._arrays is None:
            seg = np.column_stack(
                (self.s_vertices[:-1], self._seg_len, self.x[:-1], self.y[:-1], self._ux, self._uy,
                 self._nx[:-1], self._ny[:-1], self._nx[1:], self._ny[1:])
            )
            ends = np.array([self._nx[0], self._ny[0], self._nx[-1], self._ny[-1]], dtype=np.float64)
            self._arrays = FrameArrays(seg, self.s_vertices, ends, self._ks, self._kh, self._ms, self._mv)
        return self._arrays

    # ---- Cartesian from Frenet -------------------------------------------------------------
    def _seg_of(self, s: float) -> int:
        i = bisect_right(self._l_s, s) - 1
        return 0 if i < 0 else (self._n_seg - 1 if i >= self._n_seg else i)

    def to_cartesian(self, s: float, d: float) -> tuple[float, float]:
        """(x, y) [m] of path coordinates (s [m], d [m]) (`frame_xy`)."""
        fa = self.arrays
        x, y, _ = frame_xy(fa.seg, fa.s_v, fa.ends, float(s), float(d), 0)
        return float(x), float(y)

    def to_cartesian_many(self, s: np.ndarray, d: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Vectorised `to_cartesian`; s and d broadcast."""
        s = np.asarray(s, dtype=float)
        d = np.broadcast_to(np.asarray(d, dtype=float), s.shape)
        px, py = _to_cartesian(
            np.ascontiguousarray(s.ravel()), np.ascontiguousarray(d.ravel()), self.s_vertices, self.x, self.y,
            self._seg_len, self._ux, self._uy, self._nx, self._ny,
        )
        return px.reshape(s.shape), py.reshape(s.shape)

    def _row(self, i: int) -> tuple[float, ...]:
        """Segment i's (s_i, L_i, x_i, y_i, ux_i, uy_i, nx_i, ny_i, nx_i+1, ny_i+1) as Python
        floats (a scalar inverse reads up to 5 rows)."""
        return (
            float(self.s_vertices[i]),
            float(self._seg_len[i]),
            float(self.x[i]),
            float(self.y[i]),
            float(self._ux[i]),
            float(self._uy[i]),
            float(self._nx[i]),
            float(self._ny[i]),
            float(self._nx[i + 1]),
            float(self._ny[i + 1]),
        )

    # ---- Frenet from Cartesian -------------------------------------------------------------
    def _solve_on_segment(self, i: int, qx: float, qy: float) -> tuple[float, float, float] | None:
        """(tau, s, d) of the exact inverse on segment i, or None if tau is outside [0, 1]."""
        s_i, L, x_i, y_i, ux, uy, n0x, n0y, n1x, n1y = self._row(i)
        ex, ey = L * ux, L * uy
        rx, ry = qx - x_i, qy - y_i
        dnx, dny = n1x - n0x, n1y - n0y
        c0 = _cross(rx, ry, n0x, n0y)
        c1 = _cross(rx, ry, dnx, dny) - _cross(ex, ey, n0x, n0y)
        c2 = -_cross(ex, ey, dnx, dny)
        if abs(c2) < 1e-12 * L:
            if abs(c1) < 1e-15:
                return None
            roots: tuple[float, ...] = (-c0 / c1,)
        else:
            disc = c1 * c1 - 4.0 * c2 * c0
            if disc < 0.0:
                return None
            sq = math.sqrt(disc)
            qq = -0.5 * (c1 + math.copysign(sq, c1))
            roots = (qq / c2, c0 / qq) if qq != 0.0 else (-c1 / (2.0 * c2),)
        best = None
        lo, hi = -1e-9, 1.0 + 1e-9
        for tau in roots:
            if lo <= tau <= hi:
                nx, ny = n0x + tau * dnx, n0y + tau * dny
                d = ((rx - tau * ex) * nx + (ry - tau * ey) * ny) / math.sqrt(nx * nx + ny * ny)
                if best is None or abs(d) < abs(best[2]):
                    best = (tau, s_i + tau * L, d)
        return best

    def _extrapolate(self, end: int, qx: float, qy: float) -> tuple[float, float]:
        i = 0 if end == 0 else self._n_seg - 1
        v = 0 if end == 0 else self._n_seg
        rx, ry = qx - float(self.x[v]), qy - float(self.y[v])
        s0 = float(self.s_vertices[v])
        ux, uy = float(self._ux[i]), float(self._uy[i])
        return s0 + rx * ux + ry * uy, rx * float(self._nx[v]) + ry * float(self._ny[v])

    def _nearest_segment(self, qx: float, qy: float, lo: int, hi: int) -> int:
        best_i, best_d2 = lo, math.inf
        for i in range(lo, hi + 1):
            rx, ry = qx - self._l_x[i], qy - self._l_y[i]
            L = self._l_len[i]
            t = rx * self._l_ux[i] + ry * self._l_uy[i]
            t = 0.0 if t < 0.0 else (L if t > L else t)
            ex, ey = rx - t * self._l_ux[i], ry - t * self._l_uy[i]
            d2 = ex * ex + ey * ey
            if d2 < best_d2:
                best_i, best_d2 = i, d2
        return best_i

    def to_frenet(self, x: float, y: float, s_hint: float | None = None) -> tuple[float, float]:
        """(s [m], d [m]) of the point (x, y); exact inverse of `to_cartesian`.

        With s_hint only segments within search_radius_m of s_hint are searched (fast; the hint
        must be that close to the true s). Beyond either end s is extrapolated linearly.
        """
        if s_hint is None:
            i0 = self._nearest_global(x, y)
        else:
            lo = max(0, self._seg_of(s_hint - self._search_radius) - 1)
            hi = min(self._n_seg - 1, self._seg_of(s_hint + self._search_radius) + 1)
            i0 = self._nearest_segment(x, y, lo, hi)
        best = None
        for i in (i0 - 1, i0, i0 + 1, i0 - 2, i0 + 2):
            if 0 <= i < self._n_seg:
                r = self._solve_on_segment(i, x, y)
                if r is not None and (best is None or abs(r[2]) < abs(best[2]) - 1e-9):
                    best = r
        # Before the start / after the end: the linear extension of the end segment.
        if i0 <= 1:
            se, de = self._extrapolate(0, x, y)
            if se < 0.0 and (best is None or abs(de) <= abs(best[2]) + 1e-9):
                return se, de
        if i0 >= self._n_seg - 2:
            se, de = self._extrapolate(1, x, y)
            if se > self.length and (best is None or abs(de) <= abs(best[2]) + 1e-9):
                return se, de
        if best is None:  # degenerate geometry: plain projection on the nearest segment
            s_i, _, x_i, y_i, ux, uy = self._row(i0)[:6]
            rx, ry = x - x_i, y - y_i
            t = rx * ux + ry * uy
            return s_i + t, -rx * uy + ry * ux
        return best[1], best[2]

    def _nearest_global(self, x: float, y: float) -> int:
        rx, ry = x - self.x[:-1], y - self.y[:-1]
        t = np.clip(rx * self._ux + ry * self._uy, 0.0, self._seg_len)
        d2 = (rx - t * self._ux) ** 2 + (ry - t * self._uy) ** 2
        return int(np.argmin(d2))

    def _nearest_segments_tree(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Segment of the nearest point of the path resampled every <= 0.5 m (KD-tree, built
        lazily on first use): the nearest segment or a neighbour of it."""
        if self._tree is None:
            from scipy.spatial import cKDTree

            step = 0.5
            s = np.concatenate([np.arange(0.0, self.length, step), [self.length]])
            px, py = self.to_cartesian_many(s, 0.0)
            seg = np.clip(np.searchsorted(self.s_vertices, s, side="right") - 1, 0, self._n_seg - 1)
            self._tree = (cKDTree(np.column_stack((px, py))), seg)
        tree, seg_of_sample = self._tree
        _, k = tree.query(np.column_stack((xs, ys)))
        return seg_of_sample[k]

    def to_frenet_many(self, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`to_frenet` for arrays of points (global nearest segment, then the exact inverse on it
        and its two neighbours either side, vectorised)."""
        xs, ys = np.asarray(xs, dtype=float).ravel(), np.asarray(ys, dtype=float).ravel()
        n, m = len(xs), self._n_seg
        if n * m > 4000:
            seg = self._nearest_segments_tree(xs, ys)
        else:
            rx, ry = xs[:, None] - self.x[None, :-1], ys[:, None] - self.y[None, :-1]
            t = np.clip(rx * self._ux + ry * self._uy, 0.0, self._seg_len)
            seg = np.argmin((rx - t * self._ux) ** 2 + (ry - t * self._uy) ** 2, axis=1)
        best_s = np.full(n, np.nan)
        best_d = np.full(n, np.inf)
        for k in (0, -1, 1, -2, 2):
            i = seg + k
            ok = (i >= 0) & (i < m)
            i = np.clip(i, 0, m - 1)
            L = self._seg_len[i]
            ex, ey = L * self._ux[i], L * self._uy[i]
            rx, ry = xs - self.x[i], ys - self.y[i]
            n0x, n0y = self._nx[i], self._ny[i]
            dnx, dny = self._nx[i + 1] - n0x, self._ny[i + 1] - n0y
            c0 = rx * n0y - ry * n0x
            c1 = (rx * dny - ry * dnx) - (ex * n0y - ey * n0x)
            c2 = -(ex * dny - ey * dnx)
            lin = np.abs(c2) < 1e-12 * L
            disc = np.where(lin, 0.0, c1 * c1 - 4.0 * c2 * c0)
            ok &= disc >= 0.0
            sq = np.sqrt(np.maximum(disc, 0.0))
            qq = -0.5 * (c1 + np.copysign(sq, c1))
            with np.errstate(divide="ignore", invalid="ignore"):
                r_lin = -c0 / c1
                r1 = np.where(lin, r_lin, qq / c2)
                r2 = np.where(lin, np.nan, c0 / qq)
            for tau in (r1, r2):
                v = ok & (tau >= -1e-9) & (tau <= 1.0 + 1e-9)
                tau = np.where(v, tau, 0.0)
                nx, ny = n0x + tau * dnx, n0y + tau * dny
                d = ((rx - tau * ex) * nx + (ry - tau * ey) * ny) / np.hypot(nx, ny)
                better = v & (np.abs(d) < np.abs(best_d) - 1e-9)
                best_s = np.where(better, self.s_vertices[i] + tau * L, best_s)
                best_d = np.where(better, d, best_d)
        # Linear extension before the start and after the end.
        for end in (0, 1):
            v_i = 0 if end == 0 else m
            u_i = 0 if end == 0 else m - 1
            rx, ry = xs - self.x[v_i], ys - self.y[v_i]
            se = self.s_vertices[v_i] + rx * self._ux[u_i] + ry * self._uy[u_i]
            de = rx * self._nx[v_i] + ry * self._ny[v_i]
            near = seg <= 1 if end == 0 else seg >= m - 2
            beyond = se < 0.0 if end == 0 else se > self.length
            use = near & beyond & (np.abs(de) <= np.abs(best_d) + 1e-9)
            best_s = np.where(use, se, best_s)
            best_d = np.where(use, de, best_d)
        bad = ~np.isfinite(best_d)
        if bad.any():  # degenerate geometry: the scalar fallback
            for k in np.flatnonzero(bad):
                best_s[k], best_d[k] = self.to_frenet(float(xs[k]), float(ys[k]))
        return best_s, best_d

    # ---- heading and curvature -------------------------------------------------------------
    def _theta(self, s: float) -> float:
        return float(lerp(self._ks, self._kh, float(s)))

    def heading(self, s: float) -> float:
        """Path heading at s [rad] (unwrapped along the path, not wrapped to (-pi, pi])."""
        return float(lerp(self._ks, self._kh, float(s)))

    def heading_many(self, s: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(s, dtype=float), self._ks, self._kh)

    def _curvature_exact(self, s: np.ndarray) -> np.ndarray:
        lo = np.maximum(s - self._w, self._ks[0])
        hi = np.minimum(s + self._w, self._ks[-1])
        span = hi - lo
        ok = span > 1e-9
        if ok.all():  # the same elementwise values as below, without the masking
            return (np.interp(hi, self._ks, self._kh) - np.interp(lo, self._ks, self._kh)) / span
        out = np.zeros_like(s)
        out[ok] = (np.interp(hi[ok], self._ks, self._kh) - np.interp(lo[ok], self._ks, self._kh)) / span[ok]
        return out

    def _build_curvature_table(self) -> None:
        """The window average of the piecewise-constant d theta/ds is piecewise linear with
        breakpoints at knots +- w: tabulate it there (exact), plus extra points near the ends
        where the clipped window makes it nonlinear."""
        ks, w = self._ks, self._w
        ends = np.concatenate(
            (np.linspace(ks[0], min(ks[0] + w, ks[-1]), 9), np.linspace(max(ks[-1] - w, ks[0]), ks[-1], 9))
        )
        # = np.unique of the clipped breakpoints; a stable sort of these five sorted runs is a
        # merge (several times faster than unique's default sort)
        b = np.sort(np.clip(np.concatenate((ks - w, ks + w, ks, ends)), ks[0], ks[-1]), kind="stable")
        b = b[np.concatenate(([True], b[1:] != b[:-1]))]
        self._cs, self._cv = b, self._curvature_exact(b)

    def metric_curvature(self, s: float) -> float:
        """Curvature of the frame's offset mapping at s [1/m] (module docstring): the factor
        1 - kappa d of the conversions between Cartesian speed and Frenet rates."""
        return float(lerp(self._ms, self._mv, float(s)))

    def metric_curvature_many(self, s: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(s, dtype=float), self._ms, self._mv)

    def curvature(self, s: float) -> float:
        """Smoothed path curvature at s [1/m] (module docstring)."""
        return float(lerp(self._cs, self._cv, float(s)))

    def curvature_many(self, s: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(s, dtype=float), self._cs, self._cv)
