"""The per-agent prediction geometry of planner/agent_prediction.py, compiled (numba; plain Python
without it, planner.jit).

`agent_bands` maps one agent's predictions into the ego's bands (agent_prediction's module docstring
has the rules); `occupancy_order` sorts the scene's occupancy rows. Where the code stands for a
numpy call, it computes the same values bit for bit (tests/planner/test_prediction.py compares
them with numpy's):

- np.interp: numpy's C loop (compiled_base.c, arr_interp): on [xp[j], xp[j+1])
  slope * (x - xp[j]) + fp[j], slope = (fp[j+1] - fp[j]) / (xp[j+1] - xp[j]) (if NaN, from the
  right end); x == xp[j] gives fp[j]; below / above the table `left` / `right`.
- np.arange(start, stop, step) (floats): length ceil((stop - start) / step), a[0] = start,
  a[1] = start + step, a[i] = start + i * (a[1] - a[0]) (numpy's DOUBLE_fill).
- np.unwrap (period 2 pi): ddmod = (dd + pi) % (2 pi) - pi, pi where ddmod == -pi and dd > 0,
  no correction where |dd| < pi, corrections summed sequentially (cumsum).
- argmin / argmax: the first extreme index; np.lexsort: `occupancy_order`.
- np.arctan2 is not computed here (numpy's SIMD version differs from libm in the last bit): the
  agent path's segment headings come in already computed by numpy. cos, sin, hypot and the
  float modulo of numba and numpy agree bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from planner.jit import leaf, njit

__all__ = ["agent_bands", "occupancy_order", "path_prep", "predict_along_path"]

_TWO_PI = 2.0 * math.pi


@leaf
def _interp(x, xp, fp, left, right, out):
    """np.interp(x, xp, fp, left, right) into out (xp strictly increasing)."""
    n, m = len(x), len(xp)
    if m == 1:
        for i in range(n):
            xv = x[i]
            out[i] = left if xv < xp[0] else (right if xv > xp[0] else fp[0])
        return
    for i in range(n):
        xv = x[i]
        if math.isnan(xv):
            out[i] = xv
            continue
        if xv < xp[0]:
            out[i] = left
            continue
        if xv > xp[m - 1]:
            out[i] = right
            continue
        # largest j with xp[j] <= xv
        lo, hi = 0, m
        while hi - lo > 1:
            mid = (lo + hi) >> 1
            if xp[mid] <= xv:
                lo = mid
            else:
                hi = mid
        j = lo
        if j == m - 1:
            out[i] = fp[j]
        elif xp[j] == xv:
            out[i] = fp[j]
        else:
            slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
            r = slope * (xv - xp[j]) + fp[j]
            if math.isnan(r):
                r = slope * (xv - xp[j + 1]) + fp[j + 1]
                if math.isnan(r) and fp[j] == fp[j + 1]:
                    r = fp[j]
            out[i] = r


@njit(cache=True)
def _unwrap(p):
    out = p.copy()
    acc = 0.0
    for i in range(1, len(p)):
        dd = p[i] - p[i - 1]
        ddmod = (dd + math.pi) % _TWO_PI - math.pi
        if ddmod == -math.pi and dd > 0.0:
            ddmod = math.pi
        corr = ddmod - dd
        if abs(dd) < math.pi:
            corr = 0.0
        acc += corr
        out[i] = p[i] + acc
    return out


@leaf
def _wrap(a):
    return (a + math.pi) % _TWO_PI - math.pi


@njit(cache=True)
def _arange(start, stop, step):
    n = int(math.ceil((stop - start) / step))
    out = np.empty(max(n, 0))
    if n >= 1:
        out[0] = start
    if n >= 2:
        out[1] = start + step
        delta = out[1] - out[0]
        for i in range(2, n):
            out[i] = start + i * delta
    return out


@njit(cache=True)
def predict_along_path(u0, v0, accels, t, duration):
    """Arc length u [m] and speed v [m/s] along the agent's path, shape (len(accels), len(t)):
    constant acceleration accels[p] for `duration` [s], then constant speed, clamped at
    standstill."""
    P, n = len(accels), len(t)
    uu = np.empty((P, n))
    vv = np.empty((P, n))
    for k in range(P):
        a = accels[k]
        t_stop = v0 / max(-a, 1e-12) if a < 0 else np.inf
        for j in range(n):
            ta = min(min(t[j], t_stop), duration)  # time spent accelerating
            v_end = v0 + a * ta
            ve = max(v_end, 0.0)
            uu[k, j] = u0 + v0 * ta + 0.5 * a * ta * ta + ve * (t[j] - ta)
            vv[k, j] = ve
    return uu, vv


@njit(cache=True)
def path_prep(xr, yr):
    """(x, y, u, dx, dy) of the agent path with repeated vertices dropped (u: arc length); the
    caller takes the headings np.arctan2(dy, dx)."""
    n = len(xr)
    keep = np.empty(n, dtype=np.bool_)
    keep[0] = True
    for i in range(1, n):
        keep[i] = math.hypot(xr[i] - xr[i - 1], yr[i] - yr[i - 1]) > 1e-6
    x = xr[keep]
    y = yr[keep]
    m = len(x)
    dx = np.empty(m - 1)
    dy = np.empty(m - 1)
    u = np.empty(m)
    u[0] = 0.0
    acc = 0.0
    for i in range(m - 1):
        dx[i] = x[i + 1] - x[i]
        dy[i] = y[i + 1] - y[i]
        seg = math.hypot(dx[i], dy[i])
        acc = seg if i == 0 else acc + seg
        u[i + 1] = acc
    return x, y, u, dx, dy


@njit(cache=True)
def _front_on_path(x, y, u, dx, dy, ax, ay):
    """Arc length u0 of the agent's front (ax, ay) on its path: the nearest point of its
    segments (the first of equally near ones)."""
    best, i0, t0 = np.inf, 0, 0.0
    for k in range(len(x) - 1):
        segl = u[k + 1] - u[k]
        ux, uy = dx[k] / segl, dy[k] / segl
        rx, ry = ax - x[k], ay - y[k]
        tt = rx * ux + ry * uy
        tt = min(max(tt, 0.0), segl)
        ex, ey = rx - tt * ux, ry - tt * uy
        d2 = ex * ex + ey * ey
        if d2 < best:
            best, i0, t0 = d2, k, tt
    return u[i0] + t0


@njit(cache=True)
def _path_grid_in_frame(x, y, u, hseg, lo, hi, fx, fy, fseg, fux, fuy, fsv, fks, fkh, h_back):
    """An arc-length grid ug every 2.5 m over [lo, hi] along the agent path (x, y, u, segment
    headings hseg; extended linearly beyond its ends: before its start along h_back, after its
    end along the last segment), mapped once into the ego frame: (ug, s, d, heading relative to
    the frame, unwrapped)."""
    ug = _arange(lo, hi + 2.5, 2.5)
    ng = len(ug)
    xg, yg, hg = np.empty(ng), np.empty(ng), np.empty(ng)
    _interp(ug, u, x, np.nan, np.nan, xg)
    _interp(ug, u, y, np.nan, np.nan, yg)
    mid = 0.5 * (u[:-1] + u[1:])
    _interp(ug, mid, hseg, hseg[0], hseg[-1], hg)
    c0, s0_ = math.cos(h_back), math.sin(h_back)
    c1, s1_ = math.cos(hseg[-1]), math.sin(hseg[-1])
    for i in range(ng):
        if ug[i] < 0.0:
            xg[i] = x[0] + (ug[i] - u[0]) * c0
            yg[i] = y[0] + (ug[i] - u[0]) * s0_
            hg[i] = h_back
    for i in range(ng):
        if ug[i] > u[-1]:
            xg[i] = x[-1] + (ug[i] - u[-1]) * c1
            yg[i] = y[-1] + (ug[i] - u[-1]) * s1_
    # orthogonal projection onto the nearest segment of the ego path: cheaper than the frame's
    # exact inverse, from which it differs only by d * (heading change at a vertex), negligible
    # for obstacle mapping; beyond the ends the end segments are extended linearly
    nf = len(fseg)
    sg, dg = np.empty(ng), np.empty(ng)
    for i in range(ng):
        bd, bi, bt = np.inf, 0, 0.0
        for k in range(nf):
            rx, ry = xg[i] - fx[k], yg[i] - fy[k]
            tk = rx * fux[k] + ry * fuy[k]
            # the end segments extend beyond the path's ends: a car 18 m behind the path's start
            # in the ego's lane was nearer to a point of the path 200 m ahead (where the route
            # came back past it) than to the start vertex, and was mapped there
            tc = min(max(tk, -np.inf if k == 0 else 0.0), np.inf if k == nf - 1 else fseg[k])
            ex, ey = rx - tc * fux[k], ry - tc * fuy[k]
            d2 = ex * ex + ey * ey
            if d2 < bd:
                bd, bi, bt = d2, k, tk
        if bi > 0 and bt < 0.0:
            bt = max(bt, 0.0)
        if bi < nf - 1 and bt > fseg[bi]:
            bt = min(bt, fseg[bi])
        sg[i] = fsv[bi] + bt
        rx, ry = xg[i] - fx[bi], yg[i] - fy[bi]
        dg[i] = -rx * fuy[bi] + ry * fux[bi]
    hf = np.empty(ng)
    _interp(sg, fks, fkh, fkh[0], fkh[-1], hf)
    phig = np.empty(ng)
    for i in range(ng):
        phig[i] = _wrap(hg[i] - hf[i])
    return ug, sg, dg, _unwrap(phig)


@njit(cache=True)
def _entries(ov, aligned, rear, front, v_al, mode):
    """The agent's Entry per band and fine index (M, V of `agent_bands`) from its samples in
    each band (ov) kept by the right-of-way filter (mode 0: all, 1: aligned ones, 2: none)."""
    nb, P, n = ov.shape
    M = np.zeros((nb, n), dtype=np.bool_)
    V = np.zeros((nb, 7, n))
    for b in range(nb):
        for j in range(n):
            ir, jf = -1, -1
            for k in range(P):
                if ov[b, k, j] and (mode == 0 or (mode == 1 and aligned[k, j])):
                    if ir < 0 or rear[k, j] < rear[ir, j]:
                        ir = k
                    if jf < 0 or front[k, j] > front[jf, j]:
                        jf = k
                    if k == 0:
                        M[b, j] = True
            if ir < 0:
                continue
            nom = M[b, j]  # prediction 0 (the nominal one) is in the band
            M[b, j] = True
            V[b, 0, j] = rear[ir, j]
            V[b, 1, j] = front[jf, j]
            V[b, 2, j] = v_al[ir, j]
            V[b, 3, j] = v_al[jf, j]
            V[b, 4, j] = rear[0, j] if nom else rear[ir, j]
            V[b, 5, j] = front[0, j] if nom else front[jf, j]
            V[b, 6, j] = v_al[0, j] if nom else v_al[ir, j]
    return M, V


# ~105 lines, of which 30 are its arguments (compiled code takes the frame's and the agent's
# arrays one by one) and 18 its docstring; the body (predict, map to the frame, overlap with
# the bands, the right-of-way filter) is ~55 lines of calls and loops.
@njit(cache=True)
def agent_bands(
    x,
    y,
    u,
    dx,
    dy,
    hraw,
    ax,
    ay,
    v0,
    length,
    width,
    accels,
    t,
    duration,
    fx,
    fy,
    fseg,
    fux,
    fuy,
    fsv,
    fks,
    fkh,
    seg_ptr,
    segs,
    half_ego,
    aligned_rad,
    must_yield,
    waiting,
    stop_at=np.inf,
    lat_margin=0.0,
    heading=np.nan,
):
    """The geometry of one agent (agent_prediction's module docstring): its front on its path (x, y, u,
    dx, dy from `path_prep`, hraw its segment headings), its predictions (accels for `duration`)
    at the fine times t, each box mapped to the ego frame (fx, fy, fseg, fux, fuy, fsv: the
    frame's vertices, segment lengths and unit tangents, vertex s; fks, fkh: its heading knots)
    and tested against the bands (seg_ptr, segs: (s_start, s_end, d_center) per band).

    Returns, with P predictions and n fine times: M (bands, n): the agent is in the band at j
    (after the right-of-way filter: an agent that yields keeps only its aligned samples, one
    that waits none, unless it is in the ego's lanes at t = 0 or the ego must yield to it);
    V (bands, 7, n): rear_m, front_m, v_lo_mps, v_hi_mps, rear_nom_m, front_nom_m, v_nom_mps of
    its Entry there (meaningful where M; the nominal values are prediction 0's where it is in
    the band, else the worst case); any_ov (P, n): a sample overlaps some band (before the
    filter); hit (bands,): the band is overlapped by some sample (before the filter); aligned,
    rear, front (P, n) per sample; in_at_start: it overlaps a band at t = 0, for an agent that
    waits and that the ego need not yield to with its box itself (half_ego less lat_margin, the
    ego's half width: where it stands is known; agent_prediction's module docstring). stop_at:
    how far ahead on its path its front stops (inf: it does not). heading: the agent's body
    heading, along which its path is extended back from its start (where its box is while its
    front is near the start: at t = 0, the path starting at its front); NaN: along the path's
    first segment. A first segment 0.1 m long from a car's front at its lane's end to the next
    lane's start, 0.66 rad off the car, put its box there half across the ego's lane
    (drt_leftturn_1 x1.5 s2)."""
    hseg = _unwrap(hraw)
    h_back = hseg[0] if math.isnan(heading) else hseg[0] + _wrap(heading - hseg[0])
    u0 = _front_on_path(x, y, u, dx, dy, ax, ay)
    P, n = len(accels), len(t)
    uu, vv = predict_along_path(u0, v0, accels, t, duration)
    if stop_at < np.inf:
        u_stop = u0 + max(stop_at, 0.0)
        for k in range(P):
            for j in range(n):
                if uu[k, j] >= u_stop:
                    uu[k, j] = u_stop
                    vv[k, j] = 0.0
    uc = uu - 0.5 * length  # box centre
    ucf = uc.ravel()
    ug, sg, dg, phig = _path_grid_in_frame(
        x, y, u, hseg, ucf.min() - 2.0, ucf.max() + 2.0, fx, fy, fseg, fux, fuy, fsv, fks, fkh, h_back
    )
    N = P * n
    s, d, phi = np.empty(N), np.empty(N), np.empty(N)
    _interp(ucf, ug, sg, sg[0], sg[-1], s)
    _interp(ucf, ug, dg, dg[0], dg[-1], d)
    _interp(ucf, ug, phig, phig[0], phig[-1], phi)
    L2, W2 = 0.5 * length, 0.5 * width
    rear = np.empty((P, n))
    front = np.empty((P, n))
    v_al = np.empty((P, n))
    aligned = np.empty((P, n), dtype=np.bool_)
    dh = np.empty(N)
    for q in range(N):
        k, j = q // n, q % n
        ph = _wrap(phi[q])
        c, sn = abs(math.cos(ph)), abs(math.sin(ph))
        sh = L2 * c + W2 * sn
        dh[q] = L2 * sn + W2 * c
        rear[k, j] = s[q] - sh
        front[k, j] = s[q] + sh
        v_al[k, j] = vv[k, j] * math.cos(ph)
        aligned[k, j] = abs(ph) < aligned_rad
    # overlap with each band's ego corridor; at t = 0 also with the corridor of `body`
    # (in_at_start: the docstring)
    nb = len(seg_ptr) - 1
    ov = np.zeros((nb, P, n), dtype=np.bool_)
    any_ov = np.zeros((P, n), dtype=np.bool_)
    body = half_ego - lat_margin if waiting and not must_yield else half_ego
    in_at_start = False
    for b in range(nb):
        for g in range(seg_ptr[b], seg_ptr[b + 1]):
            a_, b_, dc = segs[g, 0], segs[g, 1], segs[g, 2]
            for k in range(P):
                for j in range(n):
                    q = k * n + j
                    if front[k, j] < a_ or rear[k, j] > b_:
                        continue
                    off = abs(d[q] - dc) - dh[q]
                    if off < half_ego:
                        ov[b, k, j] = True
                        any_ov[k, j] = True
                    if j == 0 and off < body:
                        in_at_start = True
    mode = 0  # keep all samples
    if not must_yield and not in_at_start:
        # it yields: crossing samples dropped (it waits before the conflict); one that waits
        # stays out of our lanes altogether
        mode = 2 if waiting else 1  # 2: none, 1: aligned ones
    M, V = _entries(ov, aligned, rear, front, v_al, mode)
    return M, V, any_ov, ov.reshape(nb, N).sum(axis=1) > 0, aligned, rear, front, in_at_start


@leaf
def _row_after(vals0, uid, a, b):
    """Row a sorts after row b by (rear_m, uid), NaN rear_m last (np.lexsort's order)."""
    x, y = vals0[a], vals0[b]
    if x != y:
        if math.isnan(x):
            return not math.isnan(y)
        if math.isnan(y):
            return False
        return x > y
    return uid[a] > uid[b]


@njit(cache=True)
def occupancy_order(cell, vals0, uid, n_cells):
    """np.lexsort((uid, vals0, cell)) and the row pointers of the sorted cells (Occupancy.ptr):
    a counting sort by cell, then an insertion sort of each cell's few rows by (rear_m, uid).
    (cell, uid) is unique per row, so the order is the same as lexsort's."""
    n = cell.shape[0]
    ptr = np.zeros(n_cells + 1, dtype=np.int64)
    for r in range(n):
        ptr[cell[r] + 1] += 1
    for c in range(n_cells):
        ptr[c + 1] += ptr[c]
    pos = ptr[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for r in range(n):
        order[pos[cell[r]]] = r
        pos[cell[r]] += 1
    for c in range(n_cells):
        lo, hi = ptr[c], ptr[c + 1]
        for i in range(lo + 1, hi):
            x = order[i]
            j = i - 1
            while j >= lo and _row_after(vals0, uid, order[j], x):
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = x
    return order, ptr
