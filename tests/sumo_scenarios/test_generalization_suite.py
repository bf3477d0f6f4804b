"""The committed generalization suite: shape, the four kinds it must cover (read from the networks,
not from names), new places only, regenerated exactly by its plan, and every base drivable by
SUMO's own driver."""

from __future__ import annotations

import tempfile
from collections import Counter
from pathlib import Path

import pytest

from sumo_scenarios import build_suite, locate, locate_net, locate_traffic
from sumo_scenarios.manifest import Scenario, load_manifest, validate_manifest
from sumo_scenarios.network import load_network, route_length_m
from sumo_scenarios.suite import check_suite, default_suite_path, load_suite
from tests.sumo_scenarios.conftest import assert_sumo_driver_reaches_goal

pytestmark = pytest.mark.sumo

PKG = Path(__file__).resolve().parents[2] / "sumo_scenarios"
SUITE_PATH = PKG / "suites" / "generalization.toml"
SUITE = load_suite(SUITE_PATH)
BASES = sorted({r.scenario_path for r in SUITE.runs})
SCENARIOS = {p.parent.name: load_manifest(p) for p in BASES}


def _conns(net, sc: Scenario):  # type: ignore[no-untyped-def]
    """(from edge, to edge, connections) along the ego route."""
    for a, b in zip(sc.ego.route, sc.ego.route[1:], strict=False):
        ea, eb = net.getEdge(a), net.getEdge(b)
        yield ea, eb, locate_net._conns(ea, eb)


def kind_of(sc: Scenario) -> str:
    """The kind a base really is, from its network: roundabout_1 / roundabout_2 (lanes of the
    ring edge the ego enters), lane_end (a <= 50 m edge with a lane that does not lead on),
    merge (a motorway lane the ramp joins that has no successor: an acceleration lane), unprotected_turn (a
    left turn that yields, or a right-before-left junction)."""
    net = locate_net.read_net(sc.network)
    _nodes, rb_edges = locate._roundabout_sets(net)
    for ea, eb, _cs in _conns(net, sc):
        if eb.getID() in rb_edges and ea.getID() not in rb_edges:
            return f"roundabout_{len(locate_net.car_lanes(eb))}"
    if sc.category == "on_ramp":
        for ea, eb, cs in _conns(net, sc):
            joined = {c.getToLane() for c in cs}
            # a motorway by type, or by speed where a hand-built network has no types
            motorway = "motorway" in ea.getType() + eb.getType() or eb.getSpeed() >= 22.0
            if motorway and joined and all(not la.getOutgoing() for la in joined):
                return "merge"
    if sc.category == "lane_change":
        for _ea, eb, cs in _conns(net, sc):
            nxt = sc.ego.route[sc.ego.route.index(eb.getID()) + 1 :][:1]
            if not nxt or eb.getLength() > 50.0 or len(locate_net.car_lanes(eb)) < 2:
                continue
            leads_on = {c.getFromLane().getIndex() for c in locate_net._conns(eb, net.getEdge(nxt[0]))}
            if {c.getToLane().getIndex() for c in cs} - leads_on:
                return "lane_end"
    if sc.category == "intersection":
        for ea, _eb, cs in _conns(net, sc):
            node = ea.getToNode()
            if node.getType() == "right_before_left" or any(
                c.getDirection() == "l" and c.getState() in ("m", "=") for c in cs
            ):
                return "unprotected_turn"
    return "other"


def test_suite_validates_and_has_the_runs_of_the_brief() -> None:
    assert check_suite(SUITE_PATH).problems == ()
    assert SUITE.name == "generalization"
    assert len(BASES) >= 16
    for r in SUITE.runs:
        assert r.scenario_path in BASES
    per_base = Counter(r.scenario_path for r in SUITE.runs)
    assert set(per_base.values()) == {4}  # seeds [1, 2] x traffic scales [1.0, 1.5]
    assert {r.seed for r in SUITE.runs} == {1, 2}
    assert {r.traffic_scale for r in SUITE.runs} == {1.0, 1.5}


def test_every_kind_has_at_least_three_bases() -> None:
    kinds = Counter(kind_of(sc) for sc in SCENARIOS.values())
    assert kinds["other"] == 0, kinds
    for kind in ("roundabout_1", "roundabout_2", "lane_end", "merge", "unprotected_turn"):
        assert kinds[kind] >= 3, kinds
    assert {sc.category for sc in SCENARIOS.values()} == {
        "roundabout",
        "lane_change",
        "intersection",
        "on_ramp",
    }


@pytest.fixture(scope="module")
def planned() -> dict[str, build_suite.Base]:
    return {b.name: b for b in build_suite.plan_bases(build_suite.GENERALIZATION)}


def test_bases_are_new_scenarios_at_new_places(planned: dict[str, build_suite.Base]) -> None:
    default = load_suite(default_suite_path())
    default_names = {r.scenario_path.parent.name for r in default.runs}
    assert not default_names & set(SCENARIOS)
    default_nets = {load_manifest(p).network for p in {r.scenario_path for r in default.runs}}
    used = build_suite.default_places()
    for name, sc in SCENARIOS.items():
        if sc.network in default_nets:  # a network the default suite uses: another place on it
            b = planned[name]
            net = locate_net.read_net(sc.network)
            assert not build_suite.places(b.loc.network, net, b.loc) & used, name


def test_committed_files_are_what_the_plan_generates(planned: dict[str, build_suite.Base]) -> None:
    """`python -m runner.batch.calibrate --suite generalization` wrote them: the plan still
    reproduces every kept base's manifest and timed traffic byte for byte."""
    assert set(SCENARIOS) <= set(planned)
    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENARIOS:
            b = planned[name]
            folder = PKG / "scenarios" / name
            assert (folder / "scenario.toml").read_text(encoding="utf-8") == build_suite.manifest_text(b)
            routes = Path(tmp) / f"{name}.rou.xml"
            locate_traffic.write_routes(
                locate_net.read_net(b.network_file),
                b.loc,
                routes,
                seed=1,
                depart_speed_mps=b.depart_speed_mps,
                duration_s=b.duration_s,
            )
            assert (folder / "traffic.rou.xml").read_text(encoding="utf-8") == routes.read_text(
                encoding="utf-8"
            )
    kept = [planned[n] for n in build_suite.suite_names(SUITE_PATH)]
    assert SUITE_PATH.read_text(encoding="utf-8") == build_suite.suite_text(kept, build_suite.GENERALIZATION)


@pytest.mark.parametrize("manifest", BASES, ids=[p.parent.name for p in BASES])
def test_base_scenario_validates(manifest: Path) -> None:
    assert validate_manifest(manifest) == []
    sc = load_manifest(manifest)
    assert sc.network.is_relative_to(PKG / "networks")
    assert (sc.network.parent / "SOURCE.md").is_file()
    assert sc.routes is not None and sc.routes.is_file()
    net = load_network(sc.network)
    driving = route_length_m(net, sc.ego.route) - sc.ego.depart_pos_m
    assert 250.0 <= driving <= 1200.0, driving
    lane = net.getEdge(sc.ego.route[0]).getLanes()[sc.ego.depart_lane]
    assert sc.ego.route[1] in {c.getTo().getID() for c in lane.getOutgoing()}, lane.getID()
    assert sc.random_accel_mps2 == 1.0


@pytest.mark.parametrize("manifest", BASES, ids=[p.parent.name for p in BASES])
def test_sumo_driver_reaches_the_goal_without_collision(manifest: Path) -> None:
    assert_sumo_driver_reaches_goal(manifest)
