"""Location finders on the committed OSM networks (sumolib only; SUMO runs are in test_default_suite)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sumo_scenarios import locate, locate_net, locate_traffic
from sumo_scenarios.network import route_problems

pytestmark = pytest.mark.sumo

NETS = Path(__file__).resolve().parents[2] / "sumo_scenarios" / "networks"


@pytest.fixture(scope="module")
def a10():
    return locate_net.read_net(NETS / "a10kw" / "osm.net.xml.gz")


@pytest.fixture(scope="module")
def drt():
    return locate_net.read_net(NETS / "drt" / "osm.net.xml.gz")


@pytest.fixture(scope="module")
def helsinki():
    return locate_net.read_net(NETS / "helsinki" / "osm.net.xml.gz")


def _check_route(net, loc: locate.Location, exit_min_m: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    assert route_problems(net, loc.ego_route) == [], loc.description
    assert loc.approach_m >= 200.0, (loc.description, loc.approach_m)
    assert loc.exit_m >= exit_min_m, (loc.description, loc.exit_m)
    assert loc.driving_length_m <= locate_net.MAX_ROUTE_M
    assert 0.0 <= loc.ego_depart_pos_m <= net.getEdge(loc.ego_route[0]).getLength()
    assert loc.ego_depart_lane in locate_net.car_lanes(net.getEdge(loc.ego_route[0]))
    assert locate_net.route_signals_ok(net, loc.ego_route)
    for st in loc.streams:
        assert route_problems(net, st.route) == [], (loc.description, st.role)


def test_a10_on_ramps_are_the_two_motorway_merges(a10) -> None:  # type: ignore[no-untyped-def]
    locs = locate.find_on_ramps(a10, "a10kw")
    assert {loc.node for loc in locs} == {"21432413", "32500343"}
    ramp_ego = [loc for loc in locs if loc.kind.startswith("motorway_ramp_ego")]
    assert {loc.node for loc in ramp_ego} == {"21432413", "32500343"}
    for loc in locs:
        _check_route(a10, loc)
        (merged,) = [e.getID() for e in a10.getNode(loc.node).getOutgoing() if e.getFunction() == ""]
        assert merged in loc.ego_route
        (st,) = loc.streams
        assert merged in st.route  # the other stream reaches the same merge edge
    for loc in ramp_ego:  # the ego really comes up a motorway link
        assert any(a10.getEdge(e).getType() == "highway.motorway_link" for e in loc.ego_route)
        assert loc.streams[0].role == "main_road"


def test_a10_roundabout_entries_drive_through_the_ring_with_circulating_traffic(a10) -> None:  # type: ignore[no-untyped-def]
    locs = locate.find_roundabouts(a10, "a10kw")
    ring = set(a10.getRoundabouts()[0].getEdges())
    assert len({loc.node for loc in locs}) >= 2
    for loc in locs:
        _check_route(a10, loc)
        assert ring.intersection(loc.ego_route)
        (st,) = loc.streams
        assert st.role == "circulating"
        # the circulating route passes the ego's entry node inside the ring
        assert any(a10.getEdge(e).getToNode().getID() == loc.node for e in st.route if e in ring)


def test_intersections_are_classified_and_the_ego_must_yield(drt, helsinki) -> None:  # type: ignore[no-untyped-def]
    seen: set[str] = set()
    for net, name in ((drt, "drt"), (helsinki, "helsinki")):
        for loc in locate.find_intersections(net, name):
            _check_route(net, loc)
            node = net.getNode(loc.node)
            assert node.getType() == loc.kind.rsplit("_", 1)[0]
            seen.add(node.getType())
            i = next(i for i, e in enumerate(loc.ego_route) if net.getEdge(e).getToNode() is node)
            ego_conn = net.getEdge(loc.ego_route[i]).getOutgoing()[net.getEdge(loc.ego_route[i + 1])][0]
            assert loc.streams
            for st in loc.streams:  # every foe stream has a connection that forbids the ego's
                j = next(j for j, e in enumerate(st.route) if net.getEdge(e).getToNode() is node)
                foe_conns = net.getEdge(st.route[j]).getOutgoing()[net.getEdge(st.route[j + 1])]
                assert any(node.forbids(f, ego_conn) for f in foe_conns), (loc.description, st.route)
            if "left turn without right of way" in loc.description:
                assert ego_conn.getDirection() == "l"
    assert {"priority", "right_before_left", "traffic_light"} <= seen


def test_multilane_segments_put_slow_leaders_on_the_ego_lane(drt) -> None:  # type: ignore[no-untyped-def]
    locs = locate.find_multilane_segments(drt, "drt", min_length_m=300.0)
    assert len(locs) >= 6
    for loc in locs:
        assert route_problems(drt, loc.ego_route) == []
        assert loc.driving_length_m >= 300.0
        assert all(len(locate_net.car_lanes(drt.getEdge(e))) >= 2 for e in loc.ego_route)
        slow = [s for s in loc.streams if s.role == "slow_leader"]
        adj = [s for s in loc.streams if s.role == "adjacent"]
        assert slow and adj
        assert slow[0].lane == loc.ego_depart_lane and adj[0].lane != loc.ego_depart_lane
        assert slow[0].speed_mps <= 0.6 * loc.desired_speed_mps
        assert slow[0].conflict_offset_m > loc.ego_depart_pos_m  # ahead of the ego


def test_platoons_are_timed_to_meet_the_ego(a10) -> None:  # type: ignore[no-untyped-def]
    loc = next(loc for loc in locate.find_on_ramps(a10, "a10kw") if loc.kind == "motorway_ramp_ego")
    v0 = 15.0
    t_meet = locate_traffic.ego_time_to(loc, loc.poi_offset_m, v0)
    st = loc.streams[0]
    vehicles = locate_traffic.build_vehicles(a10, loc, seed=3, depart_speed_mps=v0, duration_s=40.0)
    assert len(vehicles) == st.count
    arrivals = []
    for v in vehicles:
        route = v["route"].split()
        offs = locate_net.offsets(a10, st.route)
        s0 = offs[st.route.index(route[0])] + float(v["departPos"])
        arrivals.append(
            float(v["depart"])
            + (st.conflict_offset_m - s0) / (float(v["speedFactor"]) * a10.getEdge(route[0]).getSpeed())
        )
    # the platoon spans the ego's arrival at the merge
    assert min(arrivals) < t_meet < max(arrivals)
    assert max(arrivals) - min(arrivals) < st.count * st.headway_s * 1.5 + 2.0


def test_routes_file_is_deterministic_valid_xml(a10, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    loc = locate.find_multilane_segments(a10, "a10kw")[0]
    write = locate_traffic.write_routes
    a = write(a10, loc, tmp_path / "a.rou.xml", seed=1, depart_speed_mps=10.0, duration_s=40.0)
    b = write(a10, loc, tmp_path / "b.rou.xml", seed=1, depart_speed_mps=10.0, duration_s=40.0)
    c = write(a10, loc, tmp_path / "c.rou.xml", seed=2, depart_speed_mps=10.0, duration_s=40.0)
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()
    root = ET.parse(a).getroot()
    types = {t.get("id"): t for t in root.iter("vType")}
    vehicles = list(root.iter("vehicle"))
    assert vehicles and all(v.get("type") in types for v in vehicles)
    departs = [float(v.get("depart")) for v in vehicles]
    assert departs == sorted(departs)
    slow = [v for v in vehicles if v.get("id").startswith("slow_leader")]
    assert slow and all(float(types[v.get("type")].get("maxSpeed")) < loc.desired_speed_mps for v in slow)
    for v in vehicles:
        assert route_problems(a10, v.find("route").get("edges").split()) == []


def test_game_signals_that_stay_red_are_avoided(a10) -> None:  # type: ignore[no-untyped-def]
    # A10KW's game signal holds its first 10000 s phase: link 1 (240042194#0 -> 151495020) is red there
    assert not locate_net.route_signals_ok(a10, ["240042194#0", "151495020"])
    for loc in locate.find_all(a10, "a10kw"):
        assert locate_net.route_signals_ok(a10, loc.ego_route)
