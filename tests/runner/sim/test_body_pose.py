"""The ego's body pose in the box check (runner.sim.loop.BodyTrace): angle from the back position on
the front bumper's own trace to the front, as SUMO poses its own vehicles; SUMO itself (and so
the planner) keeps the trajectory's heading."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from runner.sim.collisions import box_from_front
from runner.sim.loop import BodyTrace, run_scenario, sample_trajectory
from tests.runner.conftest import ROOT, PathFollower, make_scenario

DRT = ROOT / "sumo_scenarios" / "networks" / "drt" / "osm.net.xml.gz"


def test_body_angle_is_the_chord_one_length_back_along_the_trace() -> None:
    L, R = 5.0, 3.0
    body = BodyTrace(0.0, -R, 0.0, L)  # inserted heading east, at the bottom of a circle
    assert body.heading_to(1.0, -R) == pytest.approx(0.0)  # straight on: the tangent
    # drive counter-clockwise round the circle of radius 3 m (a sharp junction turn)
    for phi in np.linspace(0.0, math.pi, 400)[1:]:
        h = body.heading_to(R * math.sin(phi), -R * math.cos(phi))
    # the chord of an arc of length L lags the tangent (pi + 0) by half its angle, L / (2 R)
    # (the polyline's chord of 5 m spans an arc slightly longer than 5 m: 1e-2)
    assert h == pytest.approx(math.pi - L / (2.0 * R), abs=1e-2)
    assert body.heading_to(R * math.sin(math.pi), -R * math.cos(math.pi)) == pytest.approx(h)  # at rest


@pytest.mark.sumo
def test_tight_right_turn_keeps_the_neighbour_lane_clear(tmp_path: Path) -> None:
    """DRT junction cluster_261705708_987195315 (drt_junction_5): the right turn from
    40191606#0_1 (internal lanes _2_0, _7_0: about 3 m radius) runs beside the straight
    :.._3_1 from the next lane, whose link SUMO does not count as its foe: both may drive at
    once. With the bumper's tangent as the body angle the ego's rear swung 0.3-0.6 m into the
    room of a car on _3_1 (the reference run's box-check contacts with bg.17 / bg.20)."""
    import sumolib

    net = sumolib.net.readNet(str(DRT), withInternal=True)
    sx, sy = np.asarray(net.getLane(":cluster_261705708_987195315_3_1").getShape(), dtype=float).T
    x0, y0, ux, uy = sx[0], sy[0], sx[-1] - sx[0], sy[-1] - sy[0]  # _3_1 is straight
    seg = math.hypot(ux, uy)
    ux, uy = ux / seg, uy / seg

    class Follower(PathFollower):
        seen: list[tuple[float, float]] = []
        prev = None

        def plan(self, obs):
            if self.prev is not None:  # the planner sees the trajectory's heading
                self.seen.append((obs.ego.heading_rad, sample_trajectory(self.prev, 0.1)[2]))
            res = super().plan(obs)
            self.prev = res.trajectory
            return res

    route = ("40191606#0", "-23925119#1", "23925122")
    sc = make_scenario(DRT, route, lane=1, pos=40.0, speed=4.0, duration=10.0)
    follower = Follower(speed_mps=4.0)
    out = run_scenario(sc, "follower", 1, tmp_path, planner=follower)
    lanes = list(dict.fromkeys(out.steps["lane"]))
    assert ":cluster_261705708_987195315_2_0" in lanes and "-23925119#1_1" in lanes, lanes
    assert all(a == pytest.approx(b, abs=1e-9) for a, b in follower.seen) and len(follower.seen) > 50
    xyh = out.steps[["x", "y", "heading"]].to_numpy()
    body = BodyTrace(*xyh[0], 5.0)
    body_h = [body.heading_to(x, y) for x, y, _ in xyh]

    def room(headings) -> float:
        """Closest approach of an ego box corner to _3_1's centre line, along _3_1."""
        r = math.inf
        for (x, y, _), h in zip(xyh, headings, strict=True):
            for cx, cy in box_from_front(x, y, h, 5.0, 1.8).corners():
                u = (cx - x0) * ux + (cy - y0) * uy
                if 0.0 <= u <= seg:
                    r = min(r, abs(-(cx - x0) * uy + (cy - y0) * ux))
        return r

    # the body along the chord: a car (half width 0.9 m) on _3_1's centre line keeps more than
    # the box check's 2 x 0.1 m; the tangent pose (what SUMO gets) reached into its room
    assert room(body_h) > 0.9 + 0.2, room(body_h)
    assert room(xyh[:, 2]) < 0.9, room(xyh[:, 2])
