"""Independent collision check: oriented boxes and the separating axis theorem.

SUMO's own collision report lags (a side-swipe is reported ~0.5 s after the boxes overlap), so
the runner checks the ego's box against every other vehicle's box itself each step.
Frame and heading follow planner/types.py: x east, y north, heading in radians (0 = +x, CCW).
A vehicle's reference point is its FRONT BUMPER centre; `box_from_front` converts.

Boxes are drawn in 2-D, but roads are not: two vehicles on an overpass and the road below it
overlap in plan view without being able to touch. `can_meet` is the topological filter the
runner applies first: vehicles can touch only if their positions share a junction node (same
edge, edges into / out of the same junction, or that junction's internal lanes).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Box:
    """An oriented rectangle: centre (m), heading (rad), length along heading, width across."""

    cx: float
    cy: float
    heading_rad: float
    length_m: float
    width_m: float

    @property
    def circumradius_m(self) -> float:
        return 0.5 * math.hypot(self.length_m, self.width_m)

    def corners(self) -> list[tuple[float, float]]:
        """The four corners, counter-clockwise, starting front-left."""
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        hl, hw = 0.5 * self.length_m, 0.5 * self.width_m
        out = []
        for u, w in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)):
            out.append((self.cx + u * c - w * s, self.cy + u * s + w * c))
        return out


def box_from_front(x: float, y: float, heading_rad: float, length_m: float, width_m: float) -> Box:
    """The box of a vehicle whose front-bumper centre is (x, y)."""
    half = 0.5 * length_m
    return Box(
        x - half * math.cos(heading_rad), y - half * math.sin(heading_rad), heading_rad, length_m, width_m
    )


def can_meet(junctions_a: frozenset[str] | None, junctions_b: frozenset[str] | None) -> bool:
    """Whether two vehicles can physically touch, from the junction nodes their positions touch.

    Each argument is the set of junctions of the edge(s) under a vehicle's box ({from, to} of a
    normal edge, {junction} of an internal lane), or None if unknown. They can meet iff the sets
    intersect; unknown topology counts as "can meet" (the check must not miss a crash). Edges
    crossing at different levels (overpass) share no node.
    """
    if junctions_a is None or junctions_b is None:
        return True
    return not junctions_a.isdisjoint(junctions_b)


def boxes_overlap(a: Box, b: Box) -> bool:
    """True if the two rectangles share interior area (touching edges count as overlap).

    Separating axis theorem: two convex polygons are disjoint iff their projections are disjoint
    on some edge normal; for rectangles the candidate axes are the two box axes of each box.
    """
    dx, dy = b.cx - a.cx, b.cy - a.cy
    ca, sa = math.cos(a.heading_rad), math.sin(a.heading_rad)
    cb, sb = math.cos(b.heading_rad), math.sin(b.heading_rad)
    ahl, ahw = 0.5 * a.length_m, 0.5 * a.width_m
    bhl, bhw = 0.5 * b.length_m, 0.5 * b.width_m
    # |cos| and |sin| of the relative angle give each box's projected half-extent on the other's axes
    cab = abs(ca * cb + sa * sb)  # |cos(b - a)|
    sab = abs(sa * cb - ca * sb)  # |sin(b - a)|
    eps = 1e-9
    # axes of a
    if abs(dx * ca + dy * sa) > ahl + bhl * cab + bhw * sab + eps:
        return False
    if abs(-dx * sa + dy * ca) > ahw + bhl * sab + bhw * cab + eps:
        return False
    # axes of b
    if abs(dx * cb + dy * sb) > bhl + ahl * cab + ahw * sab + eps:
        return False
    if abs(-dx * sb + dy * cb) > bhw + ahl * sab + ahw * cab + eps:
        return False
    return True


def penetration_m(a: Box, b: Box) -> float:
    """Depth of overlap along the best separating axis (m): > 0 overlap, <= 0 the gap (negated).

    For disjoint boxes this is minus the largest gap among the four SAT axes (a lower bound of the
    distance); for overlapping boxes it is the smallest shift along a box axis that separates them.
    `boxes_overlap(a, b)` is `penetration_m(a, b) >= 0` (up to 1e-9).
    """
    dx, dy = b.cx - a.cx, b.cy - a.cy
    ca, sa = math.cos(a.heading_rad), math.sin(a.heading_rad)
    cb, sb = math.cos(b.heading_rad), math.sin(b.heading_rad)
    ahl, ahw = 0.5 * a.length_m, 0.5 * a.width_m
    bhl, bhw = 0.5 * b.length_m, 0.5 * b.width_m
    cab = abs(ca * cb + sa * sb)
    sab = abs(sa * cb - ca * sb)
    return min(
        ahl + bhl * cab + bhw * sab - abs(dx * ca + dy * sa),
        ahw + bhl * sab + bhw * cab - abs(-dx * sa + dy * ca),
        bhl + ahl * cab + ahw * sab - abs(dx * cb + dy * sb),
        bhw + ahl * sab + ahw * cab - abs(-dx * sb + dy * cb),
    )


def colliding_ids(ego: Box, others: Iterable[tuple[str, Box]], min_penetration_m: float = 0.0) -> list[str]:
    """Ids of the boxes that overlap `ego`, in input order (circle pre-check, then SAT).

    `min_penetration_m` > 0 ignores overlaps shallower than that (see `penetration_m`), e.g.
    the few centimetres two SUMO vehicles on adjacent lanes overlap at a sharp lane-shape kink.
    """
    r_ego = ego.circumradius_m
    hits = []
    for vid, box in others:
        reach = r_ego + box.circumradius_m
        dx, dy = box.cx - ego.cx, box.cy - ego.cy
        if dx * dx + dy * dy > reach * reach:
            continue
        if min_penetration_m > 0.0:
            if penetration_m(ego, box) >= min_penetration_m:
                hits.append(vid)
        elif boxes_overlap(ego, box):
            hits.append(vid)
    return hits


def polyline_intersections(a: np.ndarray, b: np.ndarray) -> list[tuple[float, float]]:
    """Intersection points of the segments of polylines a and b ((n, 2) arrays).

    On Python floats (tolist): the same double arithmetic as on numpy scalars, without their
    per-operation overhead."""
    out = []
    al, bl = np.asarray(a, dtype=float).tolist(), np.asarray(b, dtype=float).tolist()
    for i in range(len(al) - 1):
        p0, p1 = al[i][0], al[i][1]
        r0, r1 = al[i + 1][0] - p0, al[i + 1][1] - p1
        for j in range(len(bl) - 1):
            q0, q1 = bl[j][0], bl[j][1]
            s0, s1 = bl[j + 1][0] - q0, bl[j + 1][1] - q1
            den = r0 * s1 - r1 * s0
            if abs(den) < 1e-12:
                continue
            qp0, qp1 = q0 - p0, q1 - p1
            t = (qp0 * s1 - qp1 * s0) / den
            u = (qp0 * r1 - qp1 * r0) / den
            if 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0:
                out.append((p0 + t * r0, p1 + t * r1))
    return out
