"""runner.sim.sumo against real libsumo: exact ego replay, both collision checks, the background rule."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from runner.sim.contact import GEOMETRIC_MARGIN_M, geometric_hits
from runner.sim.lanegraph import lane_graph
from runner.sim.sumo import (
    EGO_ID,
    MAX_DEPART_DELAY_S,
    SumoConfig,
    SumoFatalError,
    SumoRecoverableError,
    SumoSim,
    enu_rad_from_nav_deg,
    nav_deg_from_enu_rad,
)
from runner.sim.traffic import write_traffic_routes
from tests.runner.conftest import A10_ROUNDABOUT_ROUTE, make_scenario, write_obstacle_routes

pytestmark = pytest.mark.sumo


def test_angle_conversion_round_trip() -> None:
    assert nav_deg_from_enu_rad(0.0) == pytest.approx(90.0)  # east
    assert nav_deg_from_enu_rad(math.pi / 2) == pytest.approx(0.0)  # north
    assert nav_deg_from_enu_rad(math.pi) == pytest.approx(270.0)  # west
    for h in np.linspace(-3.1, 3.1, 13):
        assert enu_rad_from_nav_deg(nav_deg_from_enu_rad(h)) == pytest.approx(h, abs=1e-12)


def _replay(
    net: Path, route: tuple[str, ...], lane: int, depart_pos: float, v: float
) -> tuple[float, float, list[str]]:
    """Drive the ego along the centre line of its lanes (internal lanes included) at speed v.

    Returns the max position error, max heading error and the lanes SUMO reported."""
    g = lane_graph(str(net.resolve()))
    ch = g.chain(f"{route[0]}_{lane}", route, 0, need_m=1e9)
    cum, X, Y = ch.cum, ch.x, ch.y
    s_end = float(cum[-1]) - 15.0
    max_err, max_herr, lanes = 0.0, 0.0, []
    with SumoSim(SumoConfig(net, seed=3)) as sim:
        start = sim.add_ego(route, lane, depart_pos, v, controlled=True, desired_speed_mps=v)
        s = depart_pos
        assert (
            math.hypot(start.x_m - np.interp(s, cum, X), start.y_m - np.interp(s, cum, Y)) < 1.0
        )  # lane-length vs shape units
        while s + v * sim.step_length_s < s_end:
            s += v * sim.step_length_s
            x, y = float(np.interp(s, cum, X)), float(np.interp(s, cum, Y))
            x2, y2 = float(np.interp(s + 0.5, cum, X)), float(np.interp(s + 0.5, cum, Y))
            h = math.atan2(y2 - y, x2 - x)
            sim.move_ego(x, y, h, v)
            sim.step()
            sim.keep_ego_route()
            e = sim.vehicle(EGO_ID)
            max_err = max(max_err, math.hypot(e.x_m - x, e.y_m - y))
            max_herr = max(max_herr, abs(math.remainder(e.heading_rad - h, 2 * math.pi)))
            assert e.v_mps == pytest.approx(v, abs=1e-6)
            if not lanes or lanes[-1] != e.lane_id:
                lanes.append(e.lane_id)
        assert sim.route(EGO_ID)[-1] == route[-1]
    return max_err, max_herr, lanes


def test_replay_left_turn_through_junction_is_exact(cross_net: Path) -> None:
    err, herr, lanes = _replay(cross_net, ("WC", "CN"), 1, 150.0, 8.0)
    assert err < 0.01
    assert herr < 1e-3
    assert lanes[0] == "WC_1" and lanes[-1] == "CN_0"
    assert any(ln.startswith(":C_") for ln in lanes), lanes  # mapped onto the junction's internal lanes


def test_replay_through_a10kw_roundabout_is_exact(a10_net: Path) -> None:
    err, herr, lanes = _replay(a10_net, A10_ROUNDABOUT_ROUTE, 0, 20.0, 9.0)
    assert err < 0.01
    assert herr < 1e-3
    edges = [ln.rpartition("_")[0] for ln in lanes if not ln.startswith(":")]
    assert edges[0] == A10_ROUNDABOUT_ROUTE[0] and edges[-1] == A10_ROUNDABOUT_ROUTE[-1]
    assert set(A10_ROUNDABOUT_ROUTE) <= set(edges)


def _first_detections(sim: SumoSim, drive, n_steps: int) -> tuple[float | None, float | None, list]:
    t_sumo = t_geo = None
    events = []
    for _ in range(n_steps):
        drive()
        sim.step()
        ego = sim.vehicle(EGO_ID)
        mine = [c for c in sim.collisions() if EGO_ID in (c.collider, c.victim)]
        events += mine
        if mine and t_sumo is None:
            t_sumo = sim.time_s()
        if geometric_hits(sim, ego) and t_geo is None:
            t_geo = sim.time_s()
        if t_sumo is not None and t_geo is not None:
            break
    return t_sumo, t_geo, events


def test_rear_end_into_stopped_vehicle_detected_by_both_checks(cross_net: Path, tmp_path: Path) -> None:
    routes = write_obstacle_routes(tmp_path / "obstacle.rou.xml", ("WC", "CE"), 0, 150.0)
    with SumoSim(SumoConfig(cross_net, (routes,), seed=1)) as sim:
        for _ in range(100):
            sim.step()
            if (
                sim.has_vehicle("obstacle")
                and sim.vehicle("obstacle").lane_pos_m > 149.0
                and sim.vehicle("obstacle").v_mps == 0.0
            ):
                break
        obst = sim.vehicle("obstacle")
        assert obst.v_mps == 0.0
        ego = sim.add_ego(("WC", "CE"), 0, 60.0, 10.0, controlled=True, desired_speed_mps=10.0)
        x = [ego.x_m]
        ego_t0 = sim.time_s()

        def drive() -> None:
            x[0] += 1.0
            sim.move_ego(x[0], ego.y_m, 0.0, 10.0)

        t_sumo, t_geo, events = _first_detections(sim, drive, 200)
        assert t_geo is not None and t_sumo is not None
        assert t_geo <= t_sumo + 1e-9
        assert t_sumo - t_geo < 1.0
        assert any(c.victim == "obstacle" or c.collider == "obstacle" for c in events)
        # the box check fired on the first step the ego's front was 2 margins past the obstacle's rear
        rear_x = obst.x_m - obst.length_m
        steps_to_contact = math.ceil((rear_x - ego.x_m + 2 * GEOMETRIC_MARGIN_M) / 1.0 - 1e-9)
        assert t_geo == pytest.approx(ego_t0 + 0.1 * steps_to_contact, abs=1e-6)


def test_crossing_collision_inside_junction_detected_by_both_checks(cross_net: Path) -> None:
    with SumoSim(SumoConfig(cross_net, seed=1)) as sim:
        # main-road car at constant 10 m/s that ignores everything (speedMode 0)
        sim.add_vehicle("crosser", ("WC", "CE"), 0, 156.4, 10.0)
        ego = sim.add_ego(("SC", "CN"), 0, 150.0, 10.0, controlled=True, desired_speed_mps=10.0)
        sim.set_speed_mode("crosser", 0)
        sim.set_speed("crosser", 10.0)
        c0 = sim.vehicle("crosser")
        assert c0.lane_id == "WC_0"
        y = [ego.y_m]

        def drive() -> None:
            y[0] += 1.0
            sim.move_ego(ego.x_m, y[0], math.pi / 2, 10.0)

        t_sumo, t_geo, events = _first_detections(sim, drive, 200)
        assert t_geo is not None and t_sumo is not None
        assert abs(t_sumo - t_geo) < 1.0
        ev = next(c for c in events if "crosser" in (c.collider, c.victim))
        assert ev.lane_id.startswith(":C_") or ev.kind == "junction"


def test_random_acceleration_background_is_collision_free_in_dense_traffic(
    a10_net: Path, tmp_path: Path
) -> None:
    sc = make_scenario(a10_net, A10_ROUNDABOUT_ROUTE, duration=60.0, vph=4000.0)
    routes = write_traffic_routes(sc, tmp_path / "dense.rou.xml", seed=5)
    rng = np.random.default_rng(5)
    n_collisions, max_vehicles, commanded, arrived = 0, 0, 0, 0
    with SumoSim(SumoConfig(a10_net, (routes,), seed=5)) as sim:
        while sim.time_s() < 60.0 - 1e-9:
            commanded += sim.apply_random_acceleration(rng, 1.0)
            sim.step()
            n_collisions += len(sim.collisions())
            arrived += len(sim.arrived_ids())
            max_vehicles = max(max_vehicles, len(sim.vehicle_ids()))
    assert max_vehicles >= 60
    assert commanded > 600 * 40
    assert arrived > 20
    assert n_collisions == 0


def test_errors_are_sorted(cross_net: Path) -> None:
    with SumoSim(SumoConfig(cross_net, seed=1)) as sim:
        with pytest.raises(SumoRecoverableError):
            sim.vehicle("nobody")
        with pytest.raises(SumoRecoverableError):
            sim.set_speed("nobody", 3.0)
        with pytest.raises(SumoFatalError):
            SumoSim(SumoConfig(cross_net, seed=1)).start()  # a second one in this process
    with pytest.raises(SumoFatalError):
        SumoSim(SumoConfig(cross_net.parent / "missing.net.xml")).start()


def test_link_and_leader_getters(cross_net: Path) -> None:
    with SumoSim(SumoConfig(cross_net, seed=1)) as sim:
        sim.add_vehicle("lead", ("SC", "CN"), 0, 120.0, 0.0)
        sim.add_ego(("SC", "CN"), 0, 60.0, 5.0, controlled=False, desired_speed_mps=5.0)
        links = sim.next_links(EGO_ID)
        assert links[0].approached_lane == "CN_0" and links[0].state == "m" and not links[0].has_priority
        lead = sim.leader(EGO_ID, 100.0)
        assert lead is not None and lead.id == "lead"
        e, ld = sim.vehicle(EGO_ID), sim.vehicle("lead")
        assert lead.gap_m == pytest.approx(ld.lane_pos_m - ld.length_m - e.lane_pos_m, abs=0.1)
        assert sim.next_tls(EGO_ID) == []


def test_a_vehicle_blocked_at_its_depart_position_is_dropped_not_inserted_later(
    cross_net: Path, tmp_path: Path
) -> None:
    """MAX_DEPART_DELAY_S: a background car that cannot enter at its depart time is dropped. SUMO
    used to insert it there whenever the spot cleared, seconds later, beside a planner-driven
    ego whose body SUMO's lane bookkeeping did not see (a10kw_lanechange_3 x1.5 seed 1)."""
    routes = write_obstacle_routes(tmp_path / "obstacle.rou.xml", ("WC", "CE"), 0, 150.0)
    blocked = tmp_path / "blocked.rou.xml"
    blocked.write_text(
        "<routes>\n"
        '  <route id="b_r" edges="WC CE"/>\n'
        '  <vehicle id="blocked" route="b_r" depart="1" departLane="0" departPos="146" departSpeed="0"/>\n'
        "</routes>\n"
    )
    with SumoSim(SumoConfig(cross_net, (routes, blocked), seed=1)) as sim:
        seen_pending = seen = False
        while sim.time_s() < MAX_DEPART_DELAY_S + 3.0:
            sim.step()
            seen = seen or sim.has_vehicle("blocked")
            if 1.5 <= sim.time_s() <= MAX_DEPART_DELAY_S:
                seen_pending = seen_pending or "blocked" in sim._api.simulation.getPendingVehicles()
        assert sim.has_vehicle("obstacle")
        assert seen_pending  # it did wait for its place ...
        assert not seen and "blocked" not in sim._api.simulation.getPendingVehicles()  # ... then was dropped
