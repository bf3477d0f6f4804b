"""runner.sim.traffic: generated background traffic is seeded, passes the ego's area, and loads in SUMO."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from runner.sim.sumo import EGO_ID, SumoConfig, SumoSim
from runner.sim.traffic import plan_traffic, write_traffic_routes
from tests.runner.conftest import A10_ROUNDABOUT_ROUTE, make_scenario


def test_same_seed_same_file_other_seed_differs(a10_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(a10_net, A10_ROUNDABOUT_ROUTE, duration=40.0, vph=1500.0)
    a = write_traffic_routes(sc, tmp_path / "a.rou.xml", seed=3).read_text()
    b = write_traffic_routes(sc, tmp_path / "b.rou.xml", seed=3).read_text()
    c = write_traffic_routes(sc, tmp_path / "c.rou.xml", seed=4).read_text()
    assert a == b
    assert a != c


def test_routes_interact_with_the_ego_route(a10_net: Path) -> None:
    sc = make_scenario(a10_net, A10_ROUNDABOUT_ROUTE, pos=20.0, lane=0, duration=40.0, vph=1500.0)
    plan = plan_traffic(sc, seed=1)
    assert plan.routes[0] == A10_ROUNDABOUT_ROUTE
    assert len(plan.routes) > 3
    ego_edges = set(A10_ROUNDABOUT_ROUTE)
    from sumo_scenarios.network import load_network

    net = load_network(a10_net)
    ego_nodes = {
        n
        for e in ego_edges
        for n in (net.getEdge(e).getFromNode().getID(), net.getEdge(e).getToNode().getID())
    }
    for r in plan.routes[1:]:
        nodes = {
            n for e in r for n in (net.getEdge(e).getFromNode().getID(), net.getEdge(e).getToNode().getID())
        }
        assert ego_edges & set(r) or ego_nodes & nodes, r
    # consecutive edges are connected (SUMO would reject the route otherwise)
    for r in plan.routes:
        for u, w in zip(r, r[1:], strict=False):
            assert net.getEdge(w) in net.getEdge(u).getOutgoing(), (u, w)
    # an initial population ahead of the ego on its own route, none right at the ego
    first = [v for v in plan.vehicles if v.depart_s <= 0.1 and v.route[0] == A10_ROUNDABOUT_ROUTE[0]]
    assert first
    for v in first:
        if v.depart_lane == "0":
            assert abs(float(v.depart_pos) - 20.0) >= 30.0


def test_demand_scales_with_vehicles_per_hour(cross_net: Path) -> None:
    lo = plan_traffic(make_scenario(cross_net, ("WC", "CE"), duration=600.0, vph=600.0), seed=2)
    hi = plan_traffic(make_scenario(cross_net, ("WC", "CE"), duration=600.0, vph=1800.0), seed=2)
    n_lo = sum(v.depart_s > 0.1 for v in lo.vehicles)
    n_hi = sum(v.depart_s > 0.1 for v in hi.vehicles)
    assert n_lo == pytest.approx(100, rel=0.3)  # Poisson(600 / h * 600 s)
    assert n_hi == pytest.approx(300, rel=0.2)
    assert sum(v.depart_s <= 0.1 for v in hi.vehicles) > sum(v.depart_s <= 0.1 for v in lo.vehicles)


@pytest.mark.sumo
def test_generated_traffic_loads_and_meets_the_ego(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"), pos=30.0, duration=30.0, vph=1500.0)
    f = write_traffic_routes(sc, tmp_path / "t.rou.xml", seed=1)
    root = ET.parse(f).getroot()
    departs = [float(v.get("depart")) for v in root.iter("vehicle")]
    assert departs == sorted(departs)
    log = tmp_path / "err.log"
    with SumoSim(SumoConfig(cross_net, (f,), seed=1, error_log=log)) as sim:
        sim.add_ego(("WC", "CE"), 0, 30.0, 10.0, controlled=False, desired_speed_mps=12.0)
        seen, met = set(), 0
        for _ in range(200):
            sim.step()
            seen |= set(sim.vehicle_ids())
            e = sim.vehicle(EGO_ID)
            _, xy = sim.positions()
            met = max(met, int((((xy[:, 0] - e.x_m) ** 2 + (xy[:, 1] - e.y_m) ** 2) < 100.0**2).sum()) - 1)
    assert len(seen) > 40
    assert met >= 5  # vehicles within 100 m of the ego at some step
    assert "Error" not in log.read_text()


INGOLSTADT_NET = Path(__file__).resolve().parents[3] / "sumo_scenarios/networks/ingolstadt/ingolstadt.net.xml.gz"
INGOLSTADT_ROUTE = ("29119849#1", "29119850", "29119850.76", "gneE12", "54169280#0", "54169280#1", "54169280#2")


@pytest.mark.sumo
def test_routes_never_use_lanes_cars_may_not_drive(tmp_path: Path) -> None:
    """Ingolstadt has bicycle-only lanes and connections: every generated route must be drivable
    by a passenger car, and SUMO must insert every generated vehicle (it stops the simulation with
    'has no valid route' otherwise)."""
    sc = make_scenario(INGOLSTADT_NET, INGOLSTADT_ROUTE, duration=30.0, vph=1500.0)
    from sumo_scenarios.network import load_network, route_problems

    net = load_network(INGOLSTADT_NET)
    for seed in (1, 2, 3):
        plan = plan_traffic(sc, seed=seed)
        assert plan.vehicles
        for r in plan.routes:
            assert route_problems(net, r) == [], r
    routes = write_traffic_routes(sc, tmp_path / "bg.rou.xml", seed=2)
    with SumoSim(SumoConfig(INGOLSTADT_NET, (routes,), seed=2)) as sim:
        for _ in range(50):
            sim.step()
        assert len(sim.vehicle_ids()) > 0


def test_no_demand_means_no_vehicles(cross_net: Path) -> None:
    plan = plan_traffic(make_scenario(cross_net, ("WC", "CE"), duration=60.0, vph=0.0), seed=1)
    assert plan.vehicles == ()
