"""The generalization finders (sumo_scenarios.locate_kinds) on the committed hand-built and OSM
networks (sumolib only)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_scenarios import locate, locate_kinds, locate_net
from sumo_scenarios.network import route_problems

pytestmark = pytest.mark.sumo

NETS = Path(__file__).resolve().parents[2] / "sumo_scenarios" / "networks"


def _net(name: str, file: str):  # type: ignore[no-untyped-def]
    return locate_net.read_net(NETS / name / file)


def _lane(net, loc: locate.Location, edge: str, lane: int):  # type: ignore[no-untyped-def]
    return net.getEdge(edge).getLanes()[lane]


def test_lane_ends_put_the_ego_on_the_lane_that_ends_and_traffic_on_the_one_that_goes_on() -> None:
    net = _net("lanedrop", "lanedrop.net.xml.gz")
    locs = locate_kinds.find_lane_ends(net, "lanedrop")
    assert [(loc.ego_route, loc.ego_depart_lane) for loc in locs] == [
        (("a_approach", "a_drop", "a_exit"), 0),
        (("b_approach", "b_drop", "b_exit"), 2),
        (("c_approach", "c_split", "c_straight"), 0),  # its lane 0 only turns right
    ]
    for loc, drop in zip(locs, ("a_drop", "b_drop", "c_split"), strict=True):
        assert route_problems(net, loc.ego_route) == []
        assert loc.approach_m >= 200.0
        # the ego's lane leads into the lane of the short edge that has no successor
        (c,) = net.getEdge(loc.ego_route[0]).getLanes()[loc.ego_depart_lane].getOutgoing()
        assert c.getToLane().getEdge().getID() == drop
        assert loc.ego_route[2] not in {n.getTo().getID() for n in c.getToLane().getOutgoing()}
        assert net.getEdge(drop).getLength() <= locate_kinds.LANE_END_EDGE_M
        # the poi is where the short edge starts
        assert loc.poi_offset_m == pytest.approx(locate_net.offsets(net, loc.ego_route)[1])
        (st,) = loc.streams
        # the platoon drives on the lane next to the ego's, which leads on
        assert st.role == "target_lane" and st.route[:3] == loc.ego_route and st.lane == 1
        assert st.conflict_offset_m == pytest.approx(net.getEdge(loc.ego_route[0]).getLength())


def test_a_strict_lane_end_is_one_no_lane_of_the_approach_avoids() -> None:
    net = _net("helsinki", "osm.net.xml.gz")
    locs = locate_kinds.find_lane_ends(net, "helsinki")
    strict = [loc for loc in locs if loc.kind == "lane_end_strict"]
    assert len(strict) >= 2 and locs[: len(strict)] == strict  # strict places first
    for loc in strict:
        offs = locate_net.offsets(net, loc.ego_route)
        i = offs.index(next(o for o in offs if abs(o - loc.poi_offset_m) < 1e-6))
        a, b, c = (net.getEdge(e) for e in loc.ego_route[i - 1 : i + 2])
        fed = {cn.getToLane().getIndex() for cn in locate_net._conns(a, b)}
        leads_on = {cn.getFromLane().getIndex() for cn in locate_net._conns(b, c)}
        assert fed and leads_on and not fed & leads_on, loc.description
        assert b.getLength() <= locate_kinds.LANE_END_EDGE_M


def test_acceleration_lanes_end_and_the_route_goes_past_them() -> None:
    net = _net("accmerge", "accmerge.net.xml.gz")
    locs = locate_kinds.find_acceleration_lanes(net, "accmerge")
    assert [loc.ego_route for loc in locs] == [("ramp1", "acc1", "main1"), ("ramp2", "acc2", "main2")]
    for loc, acc_m in zip(locs, (250.0, 150.0), strict=True):
        assert loc.kind == "accel_lane_motorway" and loc.category == "on_ramp"
        acc = net.getEdge(loc.ego_route[1])
        assert acc.getLanes()[0].getOutgoing() == []  # the lane the ramp joins ends
        assert acc.getLength() == pytest.approx(acc_m, abs=6.0)
        assert loc.route_length_m - loc.poi_offset_m > acc.getLength() + 100.0
        (st,) = loc.streams
        assert st.role == "main_road" and st.route[1] == acc.getID()
        main_lane = net.getEdge(st.route[0]).getLanes()[st.lane]
        assert {c.getToLane().getIndex() for c in main_lane.getOutgoing()} == {1}  # beside lane 0


def test_kotka_motorway_on_ramps_have_acceleration_lanes() -> None:
    net = _net("kotka", "osm.net.xml.gz")
    locs = locate_kinds.find_acceleration_lanes(net, "kotka")
    assert len(locs) == 3
    for loc in locs:
        assert any(net.getEdge(e).getType() == "highway.motorway_link" for e in loc.ego_route)
        assert any(e.endswith("-AddedOnRampEdge") for e in loc.ego_route)  # netconvert --ramps.guess


def test_unprotected_lefts_yield_to_the_oncoming_straight_stream() -> None:
    net = _net("kotka", "osm.net.xml.gz")
    locs = locate_kinds.find_unprotected_lefts(net, "kotka")
    assert len(locs) >= 10 and len({loc.node for loc in locs}) == len(locs)
    for loc in locs[:5]:
        node = net.getNode(loc.node)
        (ego,) = [
            c
            for a, b in zip(loc.ego_route, loc.ego_route[1:], strict=False)
            for c in locate_net._conns(net.getEdge(a), net.getEdge(b))
            if c.getJunction() is node
        ][:1]
        assert ego.getDirection() == "l" and ego.getState() in ("m", "=")
        (st,) = loc.streams
        assert st.role == "oncoming"
        foe = [
            c
            for a, b in zip(st.route, st.route[1:], strict=False)
            for c in locate_net._conns(net.getEdge(a), net.getEdge(b))
            if c.getJunction() is node
        ]
        assert foe and foe[0].getDirection() == "s" and node.forbids(foe[0], ego)
