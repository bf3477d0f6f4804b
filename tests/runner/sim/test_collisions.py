"""Oriented-box collision check against a brute-force polygon reference."""

from __future__ import annotations

import math
import random

import pytest

from runner.sim.collisions import Box, box_from_front, boxes_overlap, colliding_ids, penetration_m


def _seg_intersect(p1, p2, q1, q2) -> bool:
    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    return ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0))


def _inside(pt, poly) -> bool:
    """Ray casting point-in-polygon."""
    x, y = pt
    inside = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def reference_overlap(a: Box, b: Box) -> bool:
    pa, pb = a.corners(), b.corners()
    for i in range(4):
        for j in range(4):
            if _seg_intersect(pa[i], pa[(i + 1) % 4], pb[j], pb[(j + 1) % 4]):
                return True
    return _inside(pa[0], pb) or _inside(pb[0], pa)


CAR = (5.0, 2.0)


def car(cx, cy, deg):
    return Box(cx, cy, math.radians(deg), *CAR)


@pytest.mark.parametrize(
    "a, b, expected",
    [
        (car(0, 0, 0), car(4.9, 0, 0), True),  # rear-end overlap 0.1 m
        (car(0, 0, 0), car(5.1, 0, 0), False),  # 0.1 m gap behind
        (car(0, 0, 0), car(0, 1.9, 0), True),  # side-swipe, 0.1 m lateral overlap
        (car(0, 0, 0), car(0, 2.1, 0), False),  # adjacent lanes, 0.1 m apart
        (car(0, 0, 0), car(1.0, 1.9, 3), True),  # side-swipe with a slight angle
        (car(0, 0, 0), car(0, 0, 90), True),  # crossing
        # 45 deg box: half-extent along x is 0.5 * (5 + 2) * cos 45 = 2.475 m; ego front at 2.5
        (car(0, 0, 0), car(2.5 + 2.475 - 0.2, 0, 45), True),
        (car(0, 0, 0), car(2.5 + 2.475 + 0.2, 0, 45), False),
        (car(0, 0, 0), car(20, 0, 45), False),
        (car(0, 0, 0), car(100, 100, 10), False),
    ],
)
def test_cases(a, b, expected):
    assert boxes_overlap(a, b) is expected
    assert boxes_overlap(b, a) is expected
    assert reference_overlap(a, b) is expected


def test_t_bone_45deg_nose_into_side():
    ego = car(0, 0, 0)  # side at y = +1
    # a car heading -45 deg drives its front corner into the ego's left side (y = +1); the
    # corner lies 0.707 m below its front-bumper centre
    h = math.radians(-45)
    hit = box_from_front(0.0, 1.0 + 0.707 - 0.2, h, *CAR)  # corner 0.2 m inside the side
    miss = box_from_front(0.0, 1.0 + 0.707 + 0.3, h, *CAR)  # corner 0.3 m short of the side
    assert boxes_overlap(ego, hit) and reference_overlap(ego, hit)
    nearest = min(c[1] for c in miss.corners())
    assert nearest > 1.0
    assert not boxes_overlap(ego, miss) and not reference_overlap(ego, miss)


def test_touching_counts_as_overlap():
    assert boxes_overlap(car(0, 0, 0), car(5.0, 0, 0))
    assert boxes_overlap(car(0, 0, 0), car(0, 2.0, 0))


def test_rotated_near_miss_that_circles_would_flag():
    # two 45-deg-rotated boxes whose bounding circles overlap but the boxes do not
    a = car(0, 0, 45)
    b = car(-2.5, 2.5, 45)  # shifted along a's left normal by 3.54 m > width
    assert math.hypot(b.cx - a.cx, b.cy - a.cy) < a.circumradius_m + b.circumradius_m
    assert not boxes_overlap(a, b) and not reference_overlap(a, b)


def test_box_from_front_puts_centre_behind_bumper():
    b = box_from_front(10.0, 5.0, math.pi / 2, 4.0, 2.0)
    assert b.cx == pytest.approx(10.0) and b.cy == pytest.approx(3.0)
    front = max(b.corners(), key=lambda c: c[1])
    assert front[1] == pytest.approx(5.0)


def test_random_boxes_agree_with_reference():
    rng = random.Random(7)
    n_hits = 0
    for _ in range(3000):
        a = Box(0.0, 0.0, rng.uniform(-math.pi, math.pi), rng.uniform(2, 12), rng.uniform(1, 3))
        b = Box(
            rng.uniform(-10, 10),
            rng.uniform(-10, 10),
            rng.uniform(-math.pi, math.pi),
            rng.uniform(2, 12),
            rng.uniform(1, 3),
        )
        want = reference_overlap(a, b)
        n_hits += want
        assert boxes_overlap(a, b) is want, (a, b)
    assert 300 < n_hits < 2700  # both outcomes are exercised


def test_colliding_ids_order_and_filter():
    ego = car(0, 0, 0)
    others = [
        ("far", car(50, 0, 0)),
        ("side", car(0, 1.9, 0)),
        ("gap", car(5.2, 0, 0)),
        ("rear", car(-4.5, 0, 0)),
    ]
    assert colliding_ids(ego, others) == ["side", "rear"]
    assert colliding_ids(ego, []) == []


def test_penetration_depth_sign_and_value():
    ego = car(0, 0, 0)
    assert penetration_m(ego, car(4.9, 0, 0)) == pytest.approx(0.1)  # rear-end, 0.1 m deep
    assert penetration_m(ego, car(0, 1.97, 0)) == pytest.approx(0.03)  # 3 cm side overlap
    assert penetration_m(ego, car(5.3, 0, 0)) == pytest.approx(-0.3)  # 0.3 m gap
    rng = random.Random(3)
    for _ in range(2000):
        a = Box(0.0, 0.0, rng.uniform(-3, 3), rng.uniform(2, 12), rng.uniform(1, 3))
        b = Box(
            rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-3, 3), rng.uniform(2, 12), rng.uniform(1, 3)
        )
        assert (penetration_m(a, b) >= -1e-9) is boxes_overlap(a, b)


def test_colliding_ids_min_penetration_ignores_shallow_overlaps():
    ego = car(0, 0, 0)
    others = [("shallow", car(0, 1.97, 0)), ("deep", car(4.0, 0, 0))]
    assert colliding_ids(ego, others) == ["shallow", "deep"]
    assert colliding_ids(ego, others, min_penetration_m=0.1) == ["deep"]


def test_can_meet_needs_a_shared_junction_node():
    from runner.sim.collisions import can_meet

    motorway, below = frozenset({"A", "B"}), frozenset({"C", "D"})  # crossing on an overpass
    assert not can_meet(motorway, below)
    assert can_meet(motorway, frozenset({"B", "E"}))  # edges into / out of junction B
    assert can_meet(frozenset({"B"}), motorway)  # an internal lane of B and an edge into B
    assert can_meet(frozenset({"B"}), frozenset({"B"}))  # two internal lanes of B
    assert can_meet(None, below) and can_meet(motorway, None)  # unknown topology: counted
