"""The committed default suite: shape, validity, provenance, and every base scenario drivable by
SUMO's own driver (runner.sim.loop variant `sumo`: goal reached, no collision)."""

from __future__ import annotations

import tempfile
from collections import Counter, defaultdict
from pathlib import Path

import pytest

from sumo_scenarios.build_suite import START_DECEL_MPS2, START_MARGIN_M
from sumo_scenarios.locate_net import first_signal_m
from sumo_scenarios.manifest import load_manifest, validate_manifest
from sumo_scenarios.network import load_network, route_length_m
from sumo_scenarios.suite import default_suite_path, load_suite
from tests.sumo_scenarios.conftest import assert_sumo_driver_reaches_goal

pytestmark = pytest.mark.sumo

PKG = Path(__file__).resolve().parents[2] / "sumo_scenarios"
SUITE = load_suite(default_suite_path())
BASES = sorted({r.scenario_path for r in SUITE.runs})


def test_suite_size_and_category_balance() -> None:
    assert default_suite_path() == PKG / "suites" / "default.toml"
    assert set(SUITE.variants) == {"proposed", "proposed-h0", "passive", "baseline", "sumo"}
    assert 240 <= len(SUITE.runs) <= 260
    per_cat = Counter(r.category for r in SUITE.runs)
    assert set(per_cat) == {"lane_change", "on_ramp", "roundabout", "intersection"}
    assert min(per_cat.values()) >= 40, per_cat
    assert len({(r.run_name, r.seed) for r in SUITE.runs}) == len(SUITE.runs)


def test_each_category_has_several_locations_on_two_networks() -> None:
    nets: dict[str, set[str]] = defaultdict(set)
    locations: dict[str, set[str]] = defaultdict(set)
    for p in BASES:
        sc = load_manifest(p)
        nets[sc.category].add(sc.network.parent.name)
        locations[sc.category].add(sc.location.split(";")[0])
    for cat in ("lane_change", "on_ramp", "roundabout", "intersection"):
        assert len(nets[cat]) >= 2, (cat, nets[cat])
        assert len(locations[cat]) >= 3, (cat, locations[cat])


@pytest.mark.parametrize("manifest", BASES, ids=[p.parent.name for p in BASES])
def test_base_scenario_validates_and_is_short(manifest: Path) -> None:
    assert validate_manifest(manifest) == []
    sc = load_manifest(manifest)
    assert sc.network.is_relative_to(PKG / "networks")
    assert sc.routes is not None and sc.routes.is_file()
    net = load_network(sc.network)
    driving = route_length_m(net, sc.ego.route) - sc.ego.depart_pos_m
    assert 250.0 <= driving <= 850.0, driving
    # the ego departs on a lane that leads on along its route (not an exit lane it must leave)
    if len(sc.ego.route) > 1:
        lane = net.getEdge(sc.ego.route[0]).getLanes()[sc.ego.depart_lane]
        assert sc.ego.route[1] in {c.getTo().getID() for c in lane.getOutgoing()}, lane.getID()
    # ... and can stop before the first traffic light of its route (it may be red at t = 0)
    signal = first_signal_m(net, sc.ego.route, sc.ego.depart_pos_m)
    need = sc.ego.depart_speed_mps**2 / (2.0 * START_DECEL_MPS2) + START_MARGIN_M
    assert signal is None or signal >= need or sc.ego.depart_pos_m == 0.0, (signal, need)
    assert 30.0 <= sc.duration_s <= 150.0
    assert sc.random_accel_mps2 == 1.0


def test_networks_are_documented_and_small() -> None:
    folders = [p for p in (PKG / "networks").iterdir() if p.is_dir()]
    assert len(folders) >= 5
    for f in folders:
        source = (f / "SOURCE.md").read_text(encoding="utf-8")
        # provenance: map data, or plain XML drawn by hand; and the command that built the net
        assert ("OpenStreetMap" in source or "hand-built" in source) and "```sh" in source, f
        assert list(f.glob("*.net.xml.gz")), f
    total = sum(p.stat().st_size for p in PKG.rglob("*") if p.is_file() and "__pycache__" not in p.parts)
    assert total < 30e6


@pytest.mark.parametrize("manifest", BASES, ids=[p.parent.name for p in BASES])
def test_sumo_driver_reaches_the_goal_without_collision(manifest: Path) -> None:
    assert_sumo_driver_reaches_goal(manifest)


def test_netedit_example_is_drivable() -> None:
    from runner.sim.loop import run_scenario

    sc = load_manifest(PKG / "examples" / "netedit_example" / "scenario.toml")
    with tempfile.TemporaryDirectory() as tmp:
        out = run_scenario(sc, "sumo", sc.seed, Path(tmp))
    assert out.goal_reached and out.collision_events == [], out.reason
