"""runner.sim.observe on real networks: reference path, s, lane bands, agents, right of way."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from planner.types import Observation
from runner.sim.lanegraph import RouteLanes, drop_short_segments, lane_graph, project
from runner.sim.observe import MIN_SEGMENT_M, Observer, _remap_s
from runner.sim.sumo import EGO_ID, SumoConfig, SumoSim
from tests.runner.conftest import A10_ROUNDABOUT_ROUTE

pytestmark = pytest.mark.sumo


def _cum(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))


def _observe(
    net: Path,
    route: tuple[str, ...],
    lane: int,
    pos: float,
    speed: float = 10.0,
    others: tuple[tuple[str, tuple[str, ...], int, float, float], ...] = (),
) -> tuple[Observation, dict]:
    with SumoSim(SumoConfig(net, seed=1)) as sim:
        for vid, r, ln, p, v in others:
            sim.add_vehicle(vid, r, ln, p, v)
        sim.add_ego(route, lane, pos, speed, controlled=True, desired_speed_mps=12.0)
        assert all(sim.has_vehicle(o[0]) for o in others), [o[0] for o in others if not sim.has_vehicle(o[0])]
        obs = Observer(net, route, 12.0).observe(sim)
        ego = sim.vehicle(EGO_ID)
        info = {"lane_id": ego.lane_id, "lane_pos": ego.lane_pos_m}
    return obs, info


def _s_d(obs: Observation, x: float, y: float) -> tuple[float, float, float]:
    px, py = obs.reference_path.x, obs.reference_path.y
    return project(px, py, _cum(px, py), x, y)


def test_reference_path_through_ego_and_s_consistent_with_lane_position(cross_net: Path) -> None:
    obs, info = _observe(cross_net, ("WC", "CE"), 0, 100.0, speed=10.0)
    s, d, dist = _s_d(obs, obs.ego.x_m, obs.ego.y_m)
    assert dist < 0.5
    assert s == pytest.approx(20.0, abs=0.5)  # the path starts 20 m behind the front bumper
    lane = lane_graph(str(cross_net.resolve())).lane("WC_0")
    end_x, end_y = lane.getShape()[-1]
    s_end, _, _ = _s_d(obs, end_x, end_y)
    assert s_end - s == pytest.approx(lane.getLength() - info["lane_pos"], abs=0.5)
    length = float(_cum(obs.reference_path.x, obs.reference_path.y)[-1])
    assert length >= 20.0 + 12.0 * 10.0 + 50.0 - 1e-6  # max(v, v_desired) * 10 s + 50 m ahead
    assert obs.goal_s_m is None
    assert obs.speed_limit_mps == pytest.approx(13.89)


def test_reference_path_on_a10kw_follows_the_route_to_its_end(a10_net: Path) -> None:
    # lane 1 of the entry edge leads into the ring (lane 0 must be left: see the tests below)
    obs, info = _observe(a10_net, A10_ROUNDABOUT_ROUTE, 1, 30.0, speed=12.0)
    s, _, dist = _s_d(obs, obs.ego.x_m, obs.ego.y_m)
    assert dist < 0.5
    assert s == pytest.approx(20.0, abs=0.5)
    length = float(_cum(obs.reference_path.x, obs.reference_path.y)[-1])
    # the smoothed curve (runner.sim.smoothing) is shorter than the lanes' polygon by the corners
    # it cuts (the roundabout's turns)
    assert length >= 20.0 + 12.0 * 10.0 + 50.0 - 2.0 or obs.goal_s_m is not None
    segments = np.hypot(np.diff(obs.reference_path.x), np.diff(obs.reference_path.y))
    assert segments.min() >= MIN_SEGMENT_M
    # every vertex of the path lies on a lane of the route (or a junction-internal lane)
    net = lane_graph(str(a10_net.resolve())).net
    for x, y in zip(obs.reference_path.x[::3], obs.reference_path.y[::3], strict=False):
        near = net.getNeighboringLanes(x, y, r=0.6, includeJunctions=True)
        edges = {ln.getEdge().getID() for ln, _ in near}
        assert edges & set(A10_ROUNDABOUT_ROUTE) or any(e.startswith(":") for e in edges), (x, y, edges)


def test_goal_s_is_the_route_end(cross_net: Path) -> None:
    obs, info = _observe(cross_net, ("CE",), 0, 100.0, speed=13.0)
    goal = Observer(cross_net, ("CE",), 12.0)
    remaining = goal.route_length_m - goal.progress_m(info["lane_id"], info["lane_pos"])
    assert obs.goal_s_m is not None
    assert obs.goal_s_m - 20.0 == pytest.approx(remaining, abs=1.0)


def test_neighbour_bands_on_a_three_lane_motorway_edge(a10_net: Path) -> None:
    g = lane_graph(str(a10_net.resolve()))
    edge = g.net.getEdge("264306385")
    assert edge.getLaneNumber() == 3
    nxt = sorted({c.getTo().getID() for c in edge.getOutgoing() for c in edge.getOutgoing()[c]})[0]
    obs, _ = _observe(a10_net, ("264306385", nxt), 1, 400.0, speed=20.0)
    s_ego = 20.0
    at_ego = {b.offset: b for b in obs.lanes if b.s_start_m <= s_ego <= b.s_end_m}
    assert set(at_ego) == {-1, 0, 1}
    widths = [ln.getWidth() for ln in edge.getLanes()]
    assert at_ego[0].d_center_m == 0.0
    assert at_ego[1].d_center_m == pytest.approx(0.5 * (widths[1] + widths[2]), abs=1e-6)
    assert at_ego[-1].d_center_m == pytest.approx(-0.5 * (widths[0] + widths[1]), abs=1e-6)
    assert at_ego[1].lane_id == "264306385_2" and at_ego[-1].lane_id == "264306385_0"
    # the neighbour centres really are where SUMO's lanes are
    for off in (-1, 1):
        pts = np.asarray(edge.getLanes()[1 + off].getShape())
        lc = _cum(pts[:, 0], pts[:, 1])
        ls, _, _ = project(pts[:, 0], pts[:, 1], lc, obs.ego.x_m, obs.ego.y_m)
        _, d, _ = _s_d(obs, float(np.interp(ls, lc, pts[:, 0])), float(np.interp(ls, lc, pts[:, 1])))
        assert d == pytest.approx(at_ego[off].d_center_m, abs=0.3)


def test_route_lanes_free_distance_on_the_cross(cross_net: Path) -> None:
    g = lane_graph(str(cross_net.resolve()))
    lanes = RouteLanes(g, ("WC", "CN"))
    wc0, wc1 = g.lane("WC_0"), g.lane("WC_1")
    # WC_0 has no connection onto CN: it must be left (LANE_END_MARGIN_M before its end); WC_1
    # leads to the route's end
    from runner.sim.lanegraph import LANE_END_MARGIN_M

    assert lanes.free_m("WC_0", 0) == pytest.approx(float(g.shape("WC_0")[2][-1]) - LANE_END_MARGIN_M)
    assert lanes.free_m("WC_1", 0) == math.inf
    assert lanes.free_m("CN_0", 1) == math.inf
    assert lanes.step("WC_1", 0).to_lane == "CN_0"
    # an ego far before the lane end keeps its own lane as the path (the change is not due yet)
    assert lanes.path_lane("WC_0", 0, 10.0, 170.0) == "WC_0"
    assert lanes.path_lane("WC_0", 0, 150.0, 170.0) == "WC_1"
    assert lanes.path_lane("WC_1", 0, 150.0, 170.0) == "WC_1"
    # too close to where WC_0 must be left for a lane change: the path stays and jumps at its
    # end, unless the path already followed WC_1 (a change under way is not taken back)
    late = lanes.free_m("WC_0", 0) - 5.0
    assert lanes.path_lane("WC_0", 0, late, 170.0) == "WC_0"
    assert lanes.path_lane("WC_0", 0, late, 170.0, previous="WC_1") == "WC_1"
    assert wc0.getIndex() == 0 and wc1.getIndex() == 1


def test_lane_that_must_be_left_is_a_side_band_of_the_path_along_the_lane_that_leads_on(cross_net: Path) -> None:
    # WC_0 goes straight / right only; the left turn to CN needs lane WC_1. The ego, 100 m before
    # WC_0's end, sees it as band -1 ending where it must be left, and the path follows WC_1.
    obs, info = _observe(cross_net, ("WC", "CN"), 0, 150.0, speed=10.0)
    s, d, _ = _s_d(obs, obs.ego.x_m, obs.ego.y_m)
    assert d == pytest.approx(-3.2, abs=0.2) and s == pytest.approx(20.0, abs=0.5)
    own = [b for b in obs.lanes if b.offset == -1]
    route = [b for b in obs.lanes if b.offset == 0]
    assert len(own) == 1 and own[0].lane_id == "WC_0" and not own[0].continues_route
    from runner.sim.lanegraph import LANE_END_MARGIN_M

    lane_len = lane_graph(str(cross_net.resolve())).lane("WC_0").getLength()
    assert own[0].s_end_m == pytest.approx(20.0 + lane_len - info["lane_pos"] - LANE_END_MARGIN_M, abs=0.5)
    assert len(route) == 1 and route[0].continues_route and route[0].s_end_m >= obs.lanes[-1].s_end_m - 1e-6
    # no jump: up to WC_1's end the path is WC_1's centre line
    x, y = obs.reference_path.x, obs.reference_path.y
    cum = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    lx, ly, lcum = lane_graph(str(cross_net.resolve())).shape("WC_1")
    s_end = own[0].s_end_m + LANE_END_MARGIN_M
    for s in np.linspace(0.0, s_end - 0.5, 20):
        _, _, dist = project(lx, ly, lcum, float(np.interp(s, cum, x)), float(np.interp(s, cum, y)))
        assert dist < 0.25, s  # the smoothed centre line (runner.sim.smoothing) enters the turn
    assert obs.reference_path.y[-1] > 260.0  # the path leads to the goal edge CN
    # the junction's internal lanes are where no lane change may start
    (zone,) = obs.no_lane_change
    assert zone == pytest.approx((obs.junctions[0].s_entry_m, obs.junctions[0].s_exit_m), abs=0.05)
    assert zone[0] == pytest.approx(own[0].s_end_m + LANE_END_MARGIN_M, abs=0.5)  # where WC_1 ends


def test_a_jump_ahead_keeps_band_zero_along_the_path(a10_net: Path) -> None:
    """On the A10KW two-lane ring the route arrives on 253109041's inner lane and leaves from its
    outer one (2.3 m long): the path jumps there (diagonally, to the exit's connection). Band 0
    follows the drivable path across the jump: one band from the ego to the path's end, no lane
    end in it; the outer lane's piece before the jump ends where the jump starts."""
    route = ("253109038", "253109040", "4935289", "253109041", "4935299#0", "4935299#1")
    g = lane_graph(str(a10_net.resolve()))
    assert not any(c.getTo().getID() == "4935299#0" for c in g.lane("253109041_1").getOutgoing())
    obs, _ = _observe(a10_net, route, 1, 20.0, speed=8.0)
    b0 = [b for b in obs.lanes if b.offset == 0]
    path_len = float(_cum(obs.reference_path.x, obs.reference_path.y)[-1])
    assert len(b0) == 1 and b0[0].s_start_m <= 20.0 and b0[0].s_end_m >= path_len - 1e-6
    outer = [b for b in obs.lanes if b.lane_id == "253109041_0"]
    assert len(outer) == 1 and outer[0].s_end_m - outer[0].s_start_m < 2.3
    # the path still lies on the route: its end is on the exit edge's continuation
    near = g.net.getNeighboringLanes(float(obs.reference_path.x[-1]), float(obs.reference_path.y[-1]), r=1.0)
    assert {ln.getEdge().getID() for ln, _ in near} & set(route)


def test_a_junction_is_crossed_along_the_path_it_was_entered_by(a10_net: Path) -> None:
    """On the A10KW ring the entry joins lane 0 of a 3.5 m edge whose lane 0 leads to the exit
    only: the path jumps diagonally into lane 1's connection onto the ring. Driving that
    diagonal, SUMO maps the ego onto lane 1's internal lane; the path stays the one the ego
    entered the junction by and goes through the ego (rebuilt from that internal lane's centre
    line it lay 1.4 m beside the ego, and Pure Pursuit swung the ego off the road)."""
    route = ("5067107#5", "253109043", "253109044", "253109040", "4935300#0")
    with SumoSim(SumoConfig(a10_net, seed=1)) as sim:
        sim.add_ego(route, 0, 5.0, 3.0, controlled=True, desired_speed_mps=12.0)
        observer = Observer(a10_net, route, 12.0)
        first = observer.observe(sim)
        fx, fy = np.asarray(first.reference_path.x), np.asarray(first.reference_path.y)
        fc = _cum(fx, fy)
        s_ego = project(fx, fy, fc, sim.vehicle(EGO_ID).x_m, sim.vehicle(EGO_ID).y_m)[0]
        lanes, worst = set(), 0.0
        for ds in np.arange(1.0, 24.0, 1.0):  # along the first path, observed every metre
            s = s_ego + ds
            i = int(np.searchsorted(fc, s))
            heading = math.atan2(fy[i] - fy[i - 1], fx[i] - fx[i - 1])
            sim.move_ego(float(np.interp(s, fc, fx)), float(np.interp(s, fc, fy)), heading, 3.0)
            sim.step()
            ev = sim.vehicle(EGO_ID)
            obs = observer.observe(sim)
            lanes.add(ev.lane_id)
            worst = max(worst, abs(_s_d(obs, ev.x_m, ev.y_m)[1]))
    assert ":21432441_2_0" in lanes  # lane 1's connection onto the ring (the diagonal's end)
    assert worst < 0.1


def test_a_path_that_jumps_into_the_next_lanes_connection_yields_to_the_traffic_on_that_lane(a10_net: Path) -> None:
    """The same jump as above: the entry joins lane 0 of the 3.5 m edge and the ego's path
    crosses lane 1 diagonally to lane 1's connection onto the ring. SUMO's request matrix has
    no conflict there (the entry and the ring arrive on different lanes, and lane 1's two
    connections have no foes), but the ego changes across the ring's lane: it yields to a ring
    car arriving on lane 1, also one that leaves by the exit from lane 1 (its path crosses the
    diagonal). A car ahead of the ego on its own entry lane is no such car."""
    route = ("5067107#5", "253109043", "253109044", "253109040", "4935300#0")
    with SumoSim(SumoConfig(a10_net, seed=1)) as sim:
        sim.add_vehicle("ring_exit", ("253109042", "253109039", "253109043", "4935288"), 0, 1.0, 2.0)
        sim.add_vehicle("entering", ("5067107#5", "253109043", "253109044"), 0, 0.0, 2.0)
        sim.add_ego(route, 0, 7.0, 3.0, controlled=True, desired_speed_mps=12.0)
        obs = Observer(a10_net, route, 12.0).observe(sim)
    yields = {a.id: a.ego_must_yield for a in obs.agents}
    assert yields == {"ring_exit": True, "entering": False}


KOTKA = Path(__file__).resolve().parents[3] / "sumo_scenarios" / "networks" / "kotka" / "osm.net.xml.gz"


@pytest.mark.parametrize(("pos", "speed", "yields"), [(205.0, 0.0, False), (150.0, 10.0, True)])
def test_a_waiting_car_that_yields_to_the_ego_on_its_path_ahead_is_not_yielded_to(
    pos: float, speed: float, yields: bool
) -> None:
    """Rule (e): the ego turns left from the main road (junction 876232661, its link minor to
    the main road's oncoming traffic) onto a 2.9 m link, and left again at 3350088354, where
    it yields to the side road's straight lane. A car on that lane turns onto the main road at
    876232661 and yields to the ego's left turn there: waiting before 3350088354 it waits for
    the ego, which therefore does not yield to it (each waited for the other, kotka_leftturn_2
    s2); one that drives on is yielded to."""
    route = ("-5184590#7", "74057311#0", "328196554#0")
    side = ("-74057311#2", "-74057311#1", "-5184590#6")
    obs, _ = _observe(KOTKA, route, 0, 228.0, speed=0.0, others=(("side", side, 0, pos, speed),))
    assert {a.id: a.ego_must_yield for a in obs.agents} == {"side": yields}


def test_a_lane_off_the_route_ends_at_the_same_s_whichever_lane_the_path_follows(cross_net: Path) -> None:
    """WC_0 does not lead to CN. Followed by the path (the ego in WC_0) its band ends where the
    path leaves it, JUMP_LEAVE_M before the lane end; seen from WC_1 it is a side band and must
    end there too: an ego that changes lanes on a road with the route two lanes over must not see
    the lane it enters end sooner once the path switches to it."""
    from runner.sim.lanegraph import LANE_END_MARGIN_M

    lane_len = lane_graph(str(cross_net.resolve())).lane("WC_0").getLength()
    ends = []
    for lane in (0, 1):
        obs, info = _observe(cross_net, ("WC", "CN"), lane, 150.0, speed=10.0)
        off = -1  # WC_0 must be left within the path's reach: the path follows WC_1 either way
        band = [b for b in obs.lanes if b.offset == off]
        assert len(band) == 1 and band[0].lane_id == "WC_0" and not band[0].continues_route
        ends.append(band[0].s_end_m - 20.0 + info["lane_pos"])  # from the lane's start
        route_band = [b for b in obs.lanes if b.offset == off + 1]
        assert route_band and route_band[0].continues_route
    assert ends[0] == pytest.approx(lane_len - LANE_END_MARGIN_M, abs=0.5)
    assert ends[1] == pytest.approx(ends[0], abs=0.5)


def test_right_of_way_at_a_priority_junction(cross_net: Path) -> None:
    others = (
        ("main", ("WC", "CE"), 1, 180.0, 5.0),  # on the main road towards C: priority over the ego
        ("opposite", ("NC", "CS"), 0, 200.0, 0.0),  # minor road opposite, straight: no conflict
        ("gone", ("CW",), 0, 20.0, 5.0),  # already past the junction
    )
    obs, _ = _observe(cross_net, ("SC", "CN"), 0, 200.0, speed=0.0, others=others)
    agents = {a.id: a for a in obs.agents}
    assert set(agents) == {"main", "opposite", "gone"}
    assert agents["main"].ego_must_yield
    assert not agents["opposite"].ego_must_yield
    assert not agents["gone"].ego_must_yield
    j = obs.junctions[0]
    assert not j.ego_has_priority and j.kind == "priority"
    assert j.s_entry_m == pytest.approx(20.0 + (239.6 - 200.0), abs=1.0)
    assert j.s_exit_m > j.s_entry_m + 10.0
    for a in obs.agents:  # each path starts at the agent's front bumper and covers the horizon
        assert math.hypot(a.path.x[0] - a.x_m, a.path.y[0] - a.y_m) < 1.0
        assert float(_cum(a.path.x, a.path.y)[-1]) >= 30.0 - 1e-6 or a.id == "gone"


def test_main_road_ego_does_not_yield_to_the_minor_road(cross_net: Path) -> None:
    others = (("minor", ("SC", "CN"), 0, 200.0, 0.0),)
    obs, _ = _observe(cross_net, ("WC", "CE"), 0, 180.0, speed=5.0, others=others)
    assert [a.id for a in obs.agents] == ["minor"]
    assert not obs.agents[0].ego_must_yield
    assert obs.junctions[0].ego_has_priority


def test_left_turn_yields_to_oncoming_traffic(cross_net: Path) -> None:
    others = (("oncoming", ("EC", "CW"), 1, 180.0, 5.0),)
    obs, _ = _observe(cross_net, ("WC", "CN"), 1, 200.0, speed=5.0, others=others)
    assert obs.agents[0].ego_must_yield
    assert not obs.junctions[0].ego_has_priority


def test_roundabout_entry_yields_to_circulating_traffic(a10_net: Path) -> None:
    g = lane_graph(str(a10_net.resolve()))
    entry = g.net.getEdge(A10_ROUNDABOUT_ROUTE[0])
    node = entry.getToNode()
    ring = set(g.net.getRoundabouts()[0].getEdges())
    ring_in = next(e for e in node.getIncoming() if e.getID() in ring)
    others = (
        (
            "circulating",
            (ring_in.getID(), A10_ROUNDABOUT_ROUTE[1]),
            0,
            max(1.0, ring_in.getLength() - 8.0),
            3.0,
        ),
    )
    # the one-lane ring merges into lane 1 of the exit edge: entry lane 1 conflicts with it
    obs, _ = _observe(a10_net, A10_ROUNDABOUT_ROUTE, 1, entry.getLength() - 15.0, speed=3.0, others=others)
    a = next(a for a in obs.agents if a.id == "circulating")
    assert a.ego_must_yield
    assert obs.junctions[0].kind == "roundabout" and not obs.junctions[0].ego_has_priority
    # entry lane 0 continues into lane 0 (no foe at this node in SUMO's request matrix), but that
    # lane does not lead on along the route: the path follows lane 1, and so does the right of way
    obs, _ = _observe(a10_net, A10_ROUNDABOUT_ROUTE, 0, entry.getLength() - 15.0, speed=3.0, others=others)
    assert next(b for b in obs.lanes if b.lane_id == A10_ROUNDABOUT_ROUTE[0] + "_0").offset == -1
    assert next(a for a in obs.agents if a.id == "circulating").ego_must_yield


def test_locate_rejects_internal_lanes_of_other_connections(cross_net: Path) -> None:
    """SUMO may map the ego onto an overlapping internal lane of a turn it does not take."""
    from runner.sim.observe import OffRouteError
    from runner.sim.sumo import VehicleState

    g = lane_graph(str(cross_net.resolve()))
    wc0 = g.lane("WC_0")
    straight = next(c for c in wc0.getOutgoing() if c.getTo().getID() == "CE")
    right = next(c for c in wc0.getOutgoing() if c.getTo().getID() == "CS")
    lane_s = g.via_chain(straight)[0]
    x, y, cum = g.shape(lane_s)
    px, py = float(np.interp(2.0, cum, x)), float(np.interp(2.0, cum, y))
    obs = Observer(cross_net, ("WC", "CE"), 12.0)
    wrong = VehicleState("ego", px, py, 0.0, 5.0, 0.0, 5.0, 1.8, g.via_chain(right)[0], 0, 2.0, 0.0, "", 0)
    with pytest.raises(OffRouteError):
        obs.route_index(wrong.lane_id)
    lane, pos = obs.locate(wrong)
    assert lane == lane_s and pos == pytest.approx(2.0, abs=0.2)
    far = VehicleState("ego", px, py + 50.0, 0.0, 5.0, 0.0, 5.0, 1.8, "", 0, 0.0, 0.0, "", 0)
    with pytest.raises(OffRouteError):
        obs.locate(far)


def test_traffic_light_stop_lines_and_priority(tmp_path: Path) -> None:
    from tests.runner.conftest import NETS

    net = NETS / "cross_tls.net.xml"  # phase 0 (t < 42 s): main road W-E green, minor road red
    obs, info = _observe(net, ("SC", "CN"), 0, 150.0, speed=10.0)
    lane_len = lane_graph(str(net.resolve())).lane("SC_0").getLength()
    assert len(obs.stop_lines) == 1
    sl = obs.stop_lines[0]
    assert sl.state == "r" and sl.must_stop and sl.kind == "traffic_light"
    assert sl.s_m == pytest.approx(20.0 + lane_len - info["lane_pos"], abs=0.5)
    assert obs.junctions[0].kind == "traffic_light" and not obs.junctions[0].ego_has_priority
    # agents know where they will stop: at their red light (the minor road), not on green
    others = (("minor", ("NC", "CS"), 0, 200.0, 8.0), ("main", ("EC", "CW"), 0, 200.0, 8.0))
    obs, _ = _observe(net, ("WC", "CE"), 0, 200.0, speed=10.0, others=others)
    agents = {a.id: a for a in obs.agents}
    nc_len = lane_graph(str(net.resolve())).lane("NC_0").getLength()
    assert agents["minor"].stop_m == pytest.approx(nc_len - 200.0, abs=0.5)
    assert math.isinf(agents["main"].stop_m)
    assert [s.state for s in obs.stop_lines] == ["G"] and obs.junctions[0].ego_has_priority
    # left turn on a permissive green ('g') yields to oncoming traffic
    others = (("oncoming", ("EC", "CW"), 1, 180.0, 5.0),)
    obs, _ = _observe(net, ("WC", "CN"), 1, 200.0, speed=5.0, others=others)
    assert [s.state for s in obs.stop_lines] == ["g"] and not obs.stop_lines[0].must_stop
    assert not obs.junctions[0].ego_has_priority
    assert obs.agents[0].ego_must_yield


def test_lane_split_takes_the_branch_that_stays_on_the_route() -> None:
    from tests.runner.conftest import ROOT

    net = ROOT / "sumo_scenarios" / "networks" / "ingolstadt" / "ingolstadt.net.xml.gz"
    route = ("29119849#1", "29119850", "29119850.76", "gneE12", "54169280#0")
    g = lane_graph(str(net.resolve()))
    # 29119850_2 splits into 29119850.76_2 (turns off the route) and _3 (continues to gneE12)
    ch = g.chain("29119849#1_2", route, 0, need_m=1e9)
    assert "29119850.76_3" in ch.lanes and "29119850.76_2" not in ch.lanes
    assert all(c.getFromLane().getID() == ch.lanes[i] for c, i in ch.conns)  # no jump needed


def test_agent_at_the_end_of_an_ending_lane_has_its_path_from_its_position(a10_net: Path) -> None:
    """264308374_0 (an on-ramp's acceleration lane) has no successor: a car 5 m before its end
    must merge left. Its path starts at its front bumper beside the ego's lane, not on the lane it
    joins (where cutting the centre-line chain at its lane position put it: 2.7 m to the side)."""
    route = ("264308374", "399250313")
    g = lane_graph(str(a10_net.resolve()))
    end = g.net.getEdge("264308374").getLanes()[0].getLength()
    obs, _ = _observe(a10_net, route, 1, end - 8.0, speed=5.0, others=(("m", route, 0, end - 5.0, 0.0),))
    (m,) = [a for a in obs.agents if a.id == "m"]
    assert math.hypot(m.path.x[0] - m.x_m, m.path.y[0] - m.y_m) < 1e-9
    s_m, d_m, _ = _s_d(obs, m.x_m, m.y_m)
    assert d_m == pytest.approx(-3.2, abs=0.3)  # it stands in the lane to the ego's right
    # the path then joins the ego's lane ahead of the agent, not beside it
    s1, d1, _ = _s_d(obs, float(m.path.x[1]), float(m.path.y[1]))
    assert s1 >= s_m + 7.0 and abs(d1) < 0.5


def test_short_segments_are_dropped_and_path_s_follows() -> None:
    # a 3 degree joint on a 0.1 m segment between two longer ones, then a short last segment
    x = np.array([0.0, 6.0, 6.1, 10.0, 14.0, 14.3])
    y = np.array([0.0, 0.0, 0.005, 0.2, 0.4, 0.41])
    keep = drop_short_segments(x, y, MIN_SEGMENT_M)
    assert keep.tolist() == [0, 1, 3, 5]  # the vertex 0.1 m after 1 goes; 14.3 replaces 14.0
    kx, ky = x[keep], y[keep]
    assert np.hypot(np.diff(kx), np.diff(ky)).min() >= MIN_SEGMENT_M
    s_full = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    s_kept = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(kx), np.diff(ky)))))
    f = _remap_s(s_full[keep], s_kept)
    # a kept vertex keeps its place on the path; before the start and past the end: shifted
    at_vertex, before, after = f([float(s_full[3]), -1.0, float(s_full[-1]) + 5.0])
    assert at_vertex == pytest.approx(float(s_kept[2]))
    assert before == -1.0
    assert after == pytest.approx(float(s_kept[-1]) + 5.0)
    # one call for many s gives each the value of np.interp on that s alone (bit for bit)
    ss = np.random.default_rng(0).uniform(0.01, float(s_full[-1]) - 0.01, 50).tolist()
    assert f(ss) == [float(np.interp(s, s_full[keep], s_kept)) for s in ss]
    assert f([]) == []
    assert s_kept[-1] < s_full[-1]  # the cut corners are shorter
    assert drop_short_segments(np.array([0.0, 0.2]), np.array([0.0, 0.0]), MIN_SEGMENT_M).tolist() == [0, 1]


def test_first_heading_is_the_lanes_where_sumo_inserts_the_ego_at_a_lane_start_off_it(a10_net: Path) -> None:
    # at position 0 the ego's back is before the lane: SUMO's angle was 1.2 rad off the lane
    route = ("5067107#1", "5067107#2", "5067107#3")
    with SumoSim(SumoConfig(a10_net, seed=1)) as sim:
        ev = sim.add_ego(route, 0, 0.0, 9.7, controlled=True, desired_speed_mps=13.9)
        observer = Observer(a10_net, route, 13.9)
        (x0, y0), (x1, y1) = lane_graph(str(a10_net.resolve())).lane("5067107#1_0").getShape()[:2]
        lane_h = math.atan2(y1 - y0, x1 - x0)
        assert observer.lane_heading(ev) == pytest.approx(lane_h, abs=1e-9)
        off = (ev.heading_rad - lane_h + math.pi) % (2 * math.pi) - math.pi
        assert abs(off) > 1.0  # what SUMO reports (if SUMO fixes this, the rule is a no-op here)
        h0 = observer.insertion_heading(ev)
        assert h0 == pytest.approx(lane_h, abs=1e-9)
        obs = observer.observe(sim, ego_heading_rad=h0)
        assert obs.ego.heading_rad == pytest.approx(lane_h, abs=1e-9)
        assert observer.observe(sim).ego.heading_rad == ev.heading_rad  # without it: SUMO's angle


def test_first_heading_is_sumos_where_the_ego_is_inserted_along_its_lane(a10_net: Path) -> None:
    with SumoSim(SumoConfig(a10_net, seed=1)) as sim:
        ev = sim.add_ego(A10_ROUNDABOUT_ROUTE, 1, 30.0, 12.0, controlled=True, desired_speed_mps=12.0)
        observer = Observer(a10_net, A10_ROUNDABOUT_ROUTE, 12.0)
        assert abs(ev.heading_rad - observer.lane_heading(ev)) < 0.05
        assert observer.insertion_heading(ev) == ev.heading_rad


DRT = Path(__file__).resolve().parents[3] / "sumo_scenarios" / "networks" / "drt" / "osm.net.xml.gz"
# The route of drt_junction_6 from the last one-lane edge: -318210373#0's lane leads only onto the
# right lane of -142575672#3 (10.9 m), which after a 5.4 m junction ends on -142575672#2; only
# the left lane (_2) leads on to the left turn at the light.
DRT_SHORT_EDGES_ROUTE = ("-318210373#0", "-142575672#3", "-142575672#2", "670062912#0", "670062912#1")


def test_a_lane_too_short_to_change_out_of_is_not_entered_the_path_crosses_at_the_edge_start() -> None:
    """RouteLanes.entry_lane: before the junction the path crosses from the connection's lane
    (-142575672#3_1, which must be left 26 m after its start) to the lane that leads on, at the
    edge's start; band 0 follows the path across, the connection's lane is band -1 from the edge's
    start. On the edge the path behind the ego is the same diagonal, so the ego 2 m into the
    connection's lane is on its way across (about a quarter of the lane width) instead of a
    whole lane off its path."""
    g = lane_graph(str(DRT.resolve()))
    rl = RouteLanes(g, DRT_SHORT_EDGES_ROUTE)
    assert rl.entry_lane("-142575672#3_1", 1) == "-142575672#3_2"
    obs, _ = _observe(DRT, DRT_SHORT_EDGES_ROUTE, 1, 20.0, speed=8.0)
    b0 = [b for b in obs.lanes if b.offset == 0]
    assert len(b0) == 1 and b0[0].s_start_m <= 20.0 and b0[0].continues_route
    right = [b for b in obs.lanes if b.lane_id == "-142575672#3_1"]
    # the ego's front is at s = 20 m, 20 m along its lane: the edge starts at the lane's length
    edge_start = g.lane("-318210373#0_1").getLength()
    assert len(right) == 1 and right[0].offset == -1
    assert right[0].s_start_m > edge_start and right[0].s_end_m < edge_start + 30.0
    # beyond the crossing the path is the left lane's centre line
    x, y = obs.reference_path.x, obs.reference_path.y
    cum = _cum(x, y)
    lx, ly, lcum = g.shape("-142575672#3_2")
    for s in np.linspace(right[0].s_start_m + 9.0, right[0].s_start_m + 10.5, 4):
        _, _, dist = project(lx, ly, lcum, float(np.interp(s, cum, x)), float(np.interp(s, cum, y)))
        assert dist < 0.25, s  # smoothed (runner.sim.smoothing): the crossing's diagonal rounded
    # the ego's path from the left lane (the path lane once the ego is on the edge), with the
    # lanes behind it
    behind = g.chain(
        "-142575672#3_2",
        DRT_SHORT_EDGES_ROUTE,
        1,
        need_m=60.0,
        behind_m=30.0,
        lane_s_m=2.0,
        step=rl.step,
        enter=rl.entry_lane,
    )
    assert behind.lanes[:3] == ["-318210373#0_1", ":1652675093_0_0", "-142575672#3_2"]
    rx, ry, rcum = g.shape("-142575672#3_1")
    px, py = float(np.interp(2.0, rcum, rx)), float(np.interp(2.0, rcum, ry))
    _, d, _ = project(behind.x, behind.y, behind.cum, px, py)
    assert -1.4 < d < -0.4
