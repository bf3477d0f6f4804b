"""runner.sim.loop.run_scenario in closed loop with real libsumo."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planner.types import Trajectory
from runner.eval.metrics import COST_TERM_COLUMNS, STEP_COLUMNS, TRACE_COLUMNS, run_row
from runner.eval.traces import read_meta, read_sidecar, read_trace, sidecar_file, trace_file
from runner.sim.contact import geometric_hits
from runner.sim.loop import run_scenario, sample_trajectory, write_steps
from runner.sim.recording import (
    OTHERS_COLUMNS,
    OTHERS_PERIOD_S,
    OTHERS_RANGE_M,
    PLANS_COLUMNS,
    PLANS_PERIOD_S,
    figure3_steps,
)
from tests.runner.conftest import (
    A10_ROUNDABOUT_ROUTE,
    PathFollower,
    make_scenario,
    netconvert,
    write_obstacle_routes,
)

pytestmark = pytest.mark.sumo

TIMING = ("plan_runtime_ms",)


def test_sumo_variant_reaches_the_goal_and_writes_the_trace(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"), pos=10.0, speed=10.0, desired=12.0, duration=60.0)
    out = run_scenario(sc, "sumo", 1, tmp_path)
    assert out.status == "ok" and out.goal_reached and out.reason == "goal"
    assert list(out.steps.columns) == list(TRACE_COLUMNS)
    assert list(TRACE_COLUMNS[: len(STEP_COLUMNS)]) == list(STEP_COLUMNS)
    assert out.progress_m == pytest.approx(out.route_length_m - 10.0, abs=5.0)
    assert out.steps["v"].max() == pytest.approx(12.0, abs=0.05)  # drives at the desired speed
    assert (out.steps["planned"] == 0).all()
    assert np.allclose(np.diff(out.steps["t"]), 0.1)
    path = write_steps(out, trace_file(tmp_path, "cross", 1, "sumo"))
    assert path.name == "cross__1__sumo.parquet"
    back = read_trace(path)
    assert list(back.columns) == list(TRACE_COLUMNS) and len(back) == len(out.steps)
    pd.testing.assert_frame_equal(back, out.steps)  # parquet keeps values and dtypes exactly
    # no planner, no collision: cost terms and the other vehicle's numbers are empty
    assert back[[*COST_TERM_COLUMNS, "other_x", "other_v"]].isna().all().all()
    assert (back["other_id"] == "").all()
    # the trace names where it ran: a replay finds the network's lanes from it alone
    meta = read_meta(path)
    assert meta["network"] == "tests/runner/nets/cross.net.xml" and meta["route"] == ["WC", "CE"]
    assert (meta["scenario"], meta["seed"], meta["variant"], meta["status"]) == ("test", 1, "sumo", "ok")
    # sidecars next to the trace (runner.eval.plots and runner.eval.replay read them)
    plans = read_sidecar(path, "plans")
    assert path.with_name("cross__1__sumo.plans.parquet").is_file()
    assert list(plans.columns) == list(PLANS_COLUMNS) and plans.empty
    others = read_sidecar(path, "others")
    assert list(others.columns) == list(OTHERS_COLUMNS)
    # the CSV of earlier versions is still written on request and read the same way
    old = write_steps(out, trace_file(tmp_path, "cross", 1, "sumo", ".csv"))
    assert old.name == "cross__1__sumo.csv" and sidecar_file(old, "plans").name == "cross__1__sumo.plans.csv"
    assert read_trace(old)[["t", "x", "v", "lane"]].equals(back[["t", "x", "v", "lane"]])
    assert read_meta(old) == {}


def test_unknown_variant_is_a_clear_error(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"))
    with pytest.raises(ValueError, match=r"variant 'nope'.*valid: .*sumo"):
        run_scenario(sc, "nope", 1, tmp_path)


def test_planner_drives_the_ego_along_its_route_through_the_junction(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CN"), lane=1, pos=150.0, speed=8.0, duration=60.0)
    follower = PathFollower(speed_mps=8.0)
    out = run_scenario(sc, "follower", 1, tmp_path, planner=follower)
    assert out.status == "ok" and out.goal_reached, out.reason
    assert follower.calls == int(out.steps["planned"].sum()) == len(out.steps) - 1  # every step (0.1 s)
    lanes = list(dict.fromkeys(out.steps["lane"]))
    assert lanes[0] == "WC_1" and lanes[-1] == "CN_0" and any(ln.startswith(":C_") for ln in lanes)
    assert out.steps["v"].iloc[1:].to_numpy() == pytest.approx(8.0)
    assert np.all(np.diff(out.steps["s"]) > 0.0)


def test_planning_period_and_lane_change_via_trajectory(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=20.0, speed=10.0, duration=12.0)
    follower = PathFollower(speed_mps=10.0, target_offset=1, lc_start_s=2.0, lc_duration_s=4.0)
    out = run_scenario(sc, "follower", 1, tmp_path, planning_period_s=0.5, planner=follower)
    assert out.status == "ok", out.reason
    planned_t = out.steps.loc[out.steps["planned"] == 1, "t"].to_numpy()
    assert np.allclose(np.diff(planned_t), 0.5)
    # the ego ended in the left lane and stayed on its centre; the reference followed it
    assert out.steps["lane"].iloc[0] == "WC_0" and out.steps["lane"].iloc[-1] == "WC_1"
    assert abs(out.steps["d"].iloc[-1]) < 0.1
    assert out.steps["y"].iloc[-1] - out.steps["y"].iloc[0] == pytest.approx(3.2, abs=0.1)


def test_crash_into_stopped_vehicle_ends_the_run_as_collision(cross_net: Path, tmp_path: Path) -> None:
    routes = write_obstacle_routes(tmp_path / "obst.rou.xml", ("WC", "CE"), 0, 120.0)
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=10.0, speed=10.0, duration=30.0, routes=routes)
    out = run_scenario(sc, "follower", 1, tmp_path, planner=PathFollower(speed_mps=10.0))
    assert out.status == "collision"
    assert "obstacle" in out.reason
    last = out.steps.iloc[-1]
    assert last["collisions_geometric"] >= 1
    assert any(e.source == "geometric" and e.victim == "obstacle" for e in out.collision_events)
    assert out.steps["x"].iloc[-1] == pytest.approx(115.0, abs=1.1)  # front bumper at the obstacle's rear
    # the collision step records the obstacle's state (runner.eval.checks classifies with it) ...
    assert last["other_id"] == "obstacle" and last["other_lane"] == "WC_0"
    assert last["other_x"] == pytest.approx(120.0, abs=0.2) and last["other_v"] == 0.0
    assert (last["other_length"], last["other_width"]) == (5.0, 1.8)
    assert abs(last["other_heading"]) < 0.01
    assert out.steps["other_x"].iloc[:-1].isna().all() and (out.steps["other_id"].iloc[:-1] == "").all()
    # ... so the at-fault class is decided from both states: the ego rear-ended a stopped car
    from runner.eval.checks import collision_events

    path = write_steps(out, trace_file(tmp_path, "crash", 1, "follower"))
    (ev,) = collision_events(read_trace(path))
    assert (ev.basis, ev.at_fault, ev.other_id) == ("other_state", "ego_rear_ends", "obstacle")


def _same_traces(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    cols = [c for c in a.columns if c not in TIMING]
    return a[cols].equals(b[cols])


def test_same_seed_reproduces_the_trace_and_other_seeds_differ(a10_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(
        a10_net, A10_ROUNDABOUT_ROUTE, lane=0, pos=20.0, speed=8.0, desired=12.0, duration=25.0, vph=2000.0
    )
    r1 = run_scenario(sc, "sumo", 7, tmp_path / "a")
    r2 = run_scenario(sc, "sumo", 7, tmp_path / "b")
    r3 = run_scenario(sc, "sumo", 8, tmp_path / "c")
    assert r1.status == r2.status and len(r1.steps) > 100
    assert _same_traces(r1.steps, r2.steps)
    assert not _same_traces(r1.steps, r3.steps)
    assert (tmp_path / "a" / "sumo").exists()
    f1 = next((tmp_path / "a" / "sumo").glob("*/traffic.rou.xml")).read_text()
    f2 = next((tmp_path / "b" / "sumo").glob("*/traffic.rou.xml")).read_text()
    assert f1 == f2


def test_planner_runs_are_reproducible(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=20.0, speed=10.0, duration=15.0, vph=1500.0)
    r1 = run_scenario(sc, "follower", 3, tmp_path / "a", planner=_CostlyFollower(speed_mps=6.0))
    r2 = run_scenario(sc, "follower", 3, tmp_path / "b", planner=_CostlyFollower(speed_mps=6.0))
    assert _same_traces(r1.steps, r2.steps)
    assert r1.status == r2.status and r1.reason == r2.reason
    assert r1.others is not None and len(r1.others) > 10 and r1.others.equals(r2.others)
    assert r1.plans is not None and len(r1.plans) > 10 and r1.plans.equals(r2.plans)
    row1, row2 = (run_row(r, "x", "c", 3, "follower") for r in (r1, r2))
    from runner.eval.metrics import NONDETERMINISTIC_COLUMNS

    same = [k for k in row1 if k not in NONDETERMINISTIC_COLUMNS]
    assert pd.Series({k: row1[k] for k in same}).equals(pd.Series({k: row2[k] for k in same}))


def test_sample_trajectory_interpolates_and_extrapolates() -> None:
    t = np.array([0.0, 1.0])
    traj = Trajectory(
        t,
        np.array([0.0, 10.0]),
        np.array([0.0, 0.0]),
        np.array([0.0, 0.0]),
        np.array([10.0, 10.0]),
        np.array([0.0, 0.0]),
        np.zeros(2),
        np.zeros(2),
        np.zeros(2),
        np.zeros(2, dtype=int),
    )
    assert sample_trajectory(traj, 0.25)[0] == pytest.approx(2.5)
    x, y, h, v, a = sample_trajectory(traj, 1.5)
    assert (x, y, h, v, a) == pytest.approx((15.0, 0.0, 0.0, 10.0, 0.0))
    assert math.isfinite(sample_trajectory(traj, -1.0)[0])


def test_routes_file_and_generated_traffic_are_both_loaded(cross_net: Path, tmp_path: Path) -> None:
    routes = write_obstacle_routes(tmp_path / "obst.rou.xml", ("WC", "CE"), 0, 150.0)
    sc = make_scenario(
        cross_net, ("WC", "CE"), lane=0, pos=60.0, speed=10.0, duration=20.0, routes=routes, vph=900.0
    )
    out = run_scenario(sc, "sumo", 1, tmp_path)
    assert out.status == "ok" and not out.goal_reached
    # SUMO's ego stopped behind the parked obstacle from the routes file (or changed lanes past it)
    ttc = out.steps["ttc_s"].to_numpy()
    assert np.isfinite(ttc).any()
    traffic = next((tmp_path / "sumo").glob("*/traffic.rou.xml")).read_text()
    assert traffic.count("<vehicle ") > 10


def test_traffic_scale_is_applied_once() -> None:
    from runner.sim.loop import _traffic_scales

    class Sc:
        traffic_scale = 1.0

    assert _traffic_scales(Sc(), 2.0) == (2.0, 2.0)
    Sc.traffic_scale = 2.0  # sumo_scenarios.suite.scenario_with already scaled [traffic]
    assert _traffic_scales(Sc(), 2.0) == (1.0, 2.0)
    with pytest.raises(ValueError):
        _traffic_scales(Sc(), 3.0)


class _StraightOn:
    """Drives due east whatever the route says (to leave a left-turn route)."""

    name = "straight-on"

    def plan(self, obs):  # noqa: ANN001, ANN201 - test double of planner.types.Planner
        from planner.types import PlanResult

        t = np.arange(0.0, 2.0001, 0.1)
        x = obs.ego.x_m + 8.0 * t
        n = len(t)
        y = np.full(n, obs.ego.y_m)
        z = np.zeros(n)
        traj = Trajectory(t, x, y, z, np.full(n, 8.0), z, z, z, z, np.zeros(n, dtype=int))
        return PlanResult(traj, stats={"cost": 0.0, "nodes_expanded": 1.0, "nodes_generated": 1.0})


def test_ego_leaving_its_route_ends_the_run_as_error(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CN"), lane=1, pos=200.0, speed=8.0, duration=20.0)
    out = run_scenario(sc, "straight", 1, tmp_path, planner=_StraightOn())
    assert out.status == "error"
    assert "route" in out.reason
    assert out.steps["x"].iloc[-1] > 250.0  # it got past the junction centre first


@pytest.fixture(scope="module")
def overpass_net(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Road W->E (edge "WE") crossing road S->N (edge "SN") at (100, 0) with no shared node:
    a grade-separated crossing, as netconvert leaves two edges that share no junction."""
    d = tmp_path_factory.mktemp("overpass")
    (d / "n.nod.xml").write_text(
        '<nodes><node id="W" x="0" y="0"/><node id="E" x="200" y="0"/>'
        '<node id="S" x="100" y="-100"/><node id="N" x="100" y="100"/></nodes>'
    )
    (d / "e.edg.xml").write_text(
        '<edges><edge id="WE" from="W" to="E" numLanes="1" speed="13.89"/>'
        '<edge id="SN" from="S" to="N" numLanes="1" speed="13.89"/></edges>'
    )
    return netconvert(d / "n.nod.xml", d / "e.edg.xml", d / "overpass.net.xml")


def test_boxes_crossing_at_different_levels_are_no_collision(overpass_net: Path, tmp_path: Path) -> None:
    from runner.sim.collisions import box_from_front, penetration_m
    from runner.sim.sumo import EGO_ID, SumoConfig, SumoSim

    routes = write_obstacle_routes(tmp_path / "below.rou.xml", ("SN",), 0, 103.0)  # parked under the bridge
    with SumoSim(SumoConfig(overpass_net, (routes,), seed=1)) as sim:
        for _ in range(100):
            sim.step()
            if sim.has_vehicle("obstacle") and sim.vehicle("obstacle").v_mps == 0.0:
                break
        assert sim.edge_junctions("WE") == {"W", "E"} and sim.edge_junctions("SN") == {"S", "N"}
        # SUMO's driver keeps the ego on its lane (moveToXY would map it onto the road below)
        sim.add_ego(("WE",), 0, 80.0, 5.0, controlled=False, desired_speed_mps=5.0)
        deepest = 0.0
        for _ in range(80):  # 0.5 m per step across the other road
            sim.step()
            e, o = sim.vehicle(EGO_ID), sim.vehicle("obstacle")
            pen = penetration_m(
                box_from_front(e.x_m, e.y_m, e.heading_rad, e.length_m, e.width_m),
                box_from_front(o.x_m, o.y_m, o.heading_rad, o.length_m, o.width_m),
            )
            deepest = max(deepest, pen)
            assert geometric_hits(sim, e) == []
            assert sim.collisions() == [] and e.road_id == "WE"
        assert e.x_m > 115.0
        assert deepest > 1.0  # the boxes overlapped deeply in plan view
    # end to end: SUMO's driver takes the ego over the bridge to its goal without a collision
    sc = make_scenario(
        overpass_net, ("WE",), pos=20.0, speed=10.0, desired=10.0, duration=30.0, routes=routes
    )
    out = run_scenario(sc, "sumo", 1, tmp_path)
    assert out.status == "ok" and out.goal_reached, out.reason
    assert out.steps["collisions_geometric"].sum() == 0
    others = out.others
    near = others[others["id"] == "obstacle"]
    assert len(near) and near["v"].iloc[-1] == 0.0  # the parked car under the bridge, every 0.2 s
    # every 0.2 s (5 replay frames per simulated second), plus the three steps Figure 3 draws
    assert OTHERS_PERIOD_S == 0.2
    fig3 = figure3_steps(out.steps["t"].to_numpy())
    assert len(fig3) == 3 and fig3 <= set(others["t"])
    k = others["t"].to_numpy() / OTHERS_PERIOD_S
    on_grid = np.isclose(k, np.round(k), atol=1e-6)
    assert set(others["t"][~on_grid]) <= fig3 and len(np.unique(k[on_grid])) > 50
    ego_xy = out.steps.set_index("t")[["x", "y"]]
    d = np.hypot(
        others["x"].to_numpy() - ego_xy.loc[others["t"], "x"].to_numpy(),
        others["y"].to_numpy() - ego_xy.loc[others["t"], "y"].to_numpy(),
    )
    assert (d <= OTHERS_RANGE_M).all()


def test_planner_ego_stays_on_its_road_over_a_grade_separated_crossing(
    overpass_net: Path, tmp_path: Path
) -> None:
    """moveToXY keepRoute=2 alone maps the ego onto the road below (SN_0), where SUMO reports a
    collision with the car parked there; near grade-separated crossings the adapter maps the ego
    to its route edges only."""
    routes = write_obstacle_routes(tmp_path / "below.rou.xml", ("SN",), 0, 103.0)
    sc = make_scenario(
        overpass_net, ("WE",), pos=20.0, speed=10.0, desired=10.0, duration=30.0, routes=routes
    )
    out = run_scenario(sc, "follower", 1, tmp_path, planner=PathFollower(speed_mps=10.0))
    assert set(out.steps["lane"]) == {"WE_0"}
    assert out.status == "ok" and out.goal_reached, out.reason


@dataclasses.dataclass
class _CostlyFollower(PathFollower):
    """A PathFollower whose plans carry cost terms; every third cycle is a fallback like
    planner.fallback's (cost inf, zero terms, reason)."""

    def plan(self, obs):  # noqa: ANN001, ANN201 - test double of planner.types.Planner
        from planner.types import CostTerms, search_stats

        res = super().plan(obs)
        k = self.calls
        if k % 3 == 0:
            stats = search_stats(math.inf, CostTerms(), 1, 1, 0.0)
            return dataclasses.replace(res, stats=stats, fallback=True, reason="budget")
        terms = CostTerms(1.0 * k, 2.0, 3.0, 0.5, 0.25, 0.0 if k % 2 else 4.0)
        return dataclasses.replace(res, stats=search_stats(terms.total, terms, 1, 1, 0.0))


class _PreviousRecorder(PathFollower):
    """A PathFollower that keeps (time, Observation.previous, its own trajectory) of each cycle."""

    def __init__(self, speed_mps: float) -> None:
        super().__init__(speed_mps=speed_mps)
        self.seen: list = []

    def plan(self, obs):  # noqa: ANN001, ANN201 - test double of planner.types.Planner
        res = super().plan(obs)
        self.seen.append((obs.time_s, obs.previous, res.trajectory))
        return res


def test_the_previous_plan_is_passed_timed_from_the_new_observation(cross_net: Path, tmp_path: Path) -> None:
    """Observation.previous is the last cycle's trajectory with t = 0 at the new observation
    (the planner's consistency cost reads its acceleration at t = dt); before, it kept the old
    cycle's times, one planning period off."""
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=20.0, speed=10.0, duration=3.0)
    rec = _PreviousRecorder(speed_mps=10.0)
    out = run_scenario(sc, "follower", 1, tmp_path, planning_period_s=0.5, planner=rec)
    assert out.status == "ok", out.reason
    assert len(rec.seen) >= 5 and rec.seen[0][1] is None
    for (t0, _, traj0), (t1, prev, _) in zip(rec.seen, rec.seen[1:]):
        assert t1 - t0 == pytest.approx(0.5)
        assert prev.t_s == pytest.approx(traj0.t_s - 0.5)
        assert np.array_equal(prev.x_m, traj0.x_m) and np.array_equal(prev.a_mps2, traj0.a_mps2)


def test_cost_terms_fallback_reason_and_plans_are_recorded(cross_net: Path, tmp_path: Path) -> None:
    routes = write_obstacle_routes(tmp_path / "obst.rou.xml", ("WC", "CE"), 1, 60.0)  # parked, other lane
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=20.0, speed=10.0, duration=5.0, routes=routes)
    out = run_scenario(
        sc, "follower", 1, tmp_path, planning_period_s=0.5, planner=_CostlyFollower(speed_mps=10.0)
    )
    assert out.status == "ok", out.reason
    cyc = out.steps[out.steps["planned"] == 1]
    k = np.arange(1, len(cyc) + 1)
    fb = k % 3 == 0
    assert cyc["cost_following"].to_numpy()[~fb] == pytest.approx(1.0 * k[~fb])
    assert cyc["cost_lane_change"].to_numpy()[~fb] == pytest.approx(np.where(k % 2, 0.0, 4.0)[~fb])
    total = cyc[list(COST_TERM_COLUMNS)].sum(axis=1).to_numpy()
    assert total[~fb] == pytest.approx(cyc["plan_cost"].to_numpy()[~fb])
    # a fallback has no optimal plan (cost inf): its terms are NaN, not the fallback's zeros
    assert cyc[list(COST_TERM_COLUMNS)][fb].isna().all().all() and np.isinf(cyc["plan_cost"][fb]).all()
    assert list(cyc["fallback_reason"]) == ["budget" if i % 3 == 0 else "" for i in k]
    assert (cyc["fallback"] == (k % 3 == 0)).all()
    rest = out.steps[out.steps["planned"] == 0]
    assert rest[list(COST_TERM_COLUMNS)].isna().all().all() and (rest["fallback_reason"] == "").all()
    # the report's per-cost-term breakdown reads these columns back from the CSV
    from runner.eval.report import trace_figures

    path = write_steps(out, trace_file(tmp_path, "cc", 1, "follower"))
    back = read_trace(path)
    fig = trace_figures(back, "cc", 1, "follower", "intersection")
    assert set(fig.cost_terms) == {c[len("cost_") :] for c in COST_TERM_COLUMNS}
    assert fig.cost_terms["following"] == pytest.approx(k[~fb].mean())
    # plans sidecar: one cycle per PLANS_PERIOD_S of planning, absolute times from the cycle's start
    plans = read_sidecar(path, "plans")
    t_plan = np.unique(plans["t_plan"])
    assert np.allclose(np.diff(t_plan), PLANS_PERIOD_S)
    assert t_plan[0] == pytest.approx(cyc["t"].iloc[0] - 0.0, abs=0.11)
    first = plans[plans["t_plan"] == t_plan[0]]
    assert first["t"].iloc[0] == pytest.approx(t_plan[0]) and first["t"].iloc[-1] == pytest.approx(
        t_plan[0] + 3.0
    )
    assert len(first) == 11  # every 3rd of 31 samples, plus the last
    assert np.all(np.diff(first["x"]) > 0)
    # Figure 3 from the files as the report finds them: the others and the plan at each instant
    from runner.eval.plots import figure3_road, plot_figure3

    others = read_sidecar(path, "others")
    assert len(others) and set(others["t"]) <= set(back["t"])
    road = figure3_road(path, back)  # the lanes of the network the trace names
    assert road is not None and len(road.lanes) == 4 and len(road.junctions) >= 1  # WC both ways
    fig = plot_figure3(back, plans=plans, others=others, road=road)
    assert all(len(ax.patches) >= 2 for ax in fig.axes[:3])  # ego + at least one other vehicle
    assert all(len(ax.collections) == 3 for ax in fig.axes[:3])  # junctions, lanes, planned dots
    assert "not" not in fig.texts[-1].get_text()  # caption: nothing missing
    import matplotlib.pyplot as plt

    plt.close(fig)
    # background collisions go into runs.csv
    row = run_row(out, "cc", "intersection", 1, "follower")
    assert row["background_collisions"] == 0


def test_stand_time_counts_stops_without_a_reason(cross_net: Path, tmp_path: Path) -> None:
    """An ego that stands on a free road accrues stand_s; one that waits behind standing traffic
    in both lanes does not (wait_excused), though it stands just as long."""
    from runner.eval.metrics import compute_run_metrics

    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=10.0, speed=0.0, duration=12.0)
    free = run_scenario(sc, "still", 1, tmp_path / "free", planner=PathFollower(speed_mps=0.0))
    m = compute_run_metrics(free.steps, 12.0)
    assert m["stand_s"] == pytest.approx(12.0, abs=0.15) and m["max_stand_s"] == pytest.approx(m["stand_s"])

    routes = tmp_path / "queue.rou.xml"
    routes.write_text(
        "<routes>\n  <route id=\"q\" edges=\"WC CE\"/>\n"
        + "".join(
            f'  <vehicle id="parked{ln}" route="q" depart="0" departLane="{ln}" departPos="45" departSpeed="0">\n'
            f'    <stop lane="WC_{ln}" endPos="50" duration="10000"/>\n  </vehicle>\n'
            for ln in (0, 1)
        )
        + "</routes>\n"
    )
    sc = make_scenario(cross_net, ("WC", "CE"), lane=0, pos=10.0, speed=5.0, duration=25.0, routes=routes)
    queued = run_scenario(sc, "proposed", 1, tmp_path / "queued")
    m = compute_run_metrics(queued.steps, 12.0)
    standing = float((queued.steps["v"] < 0.1).mean()) * queued.sim_time_s
    assert queued.status == "ok" and not queued.goal_reached
    assert standing > 8.0  # it did wait behind the parked cars ...
    assert m["stand_s"] < 0.5  # ... and every second of it was excused
    assert queued.steps["wait_excused"].sum() > 90


def test_the_ego_keeps_its_commanded_speed_where_the_path_jumps_across_a_lane_end(
    a10_net: Path, tmp_path: Path
) -> None:
    """On the A10KW ring the entry 26216780#1 leads onto the outer lane of the ring edge 253109042,
    whose connection leaves the route; the route goes on from the inner lane: the path jumps
    across (observe: band 0 follows it). Driven along that path, the ego passes the end of the
    outer lane, where SUMO reports speed 0 for a step (an "emergency stop" at a lane end off the
    route): the trace and the next observation keep the commanded speed."""
    route = ("26216780#1", "253109042", "253109039", "253109043", "4935288")
    sc = make_scenario(a10_net, route, lane=0, pos=2.0, speed=8.0, desired=8.0, duration=8.0)
    out = run_scenario(sc, "follower", 1, tmp_path, planner=PathFollower(speed_mps=8.0))
    assert out.status == "ok", out.reason
    assert {"253109042_0", "253109039_0"} <= set(out.steps["lane"])  # across the jump
    assert out.steps["v"].min() == pytest.approx(8.0, abs=1e-6)


def test_traci_path_of_gui_runs_gives_the_libsumo_row(a10_net: Path, tmp_path: Path) -> None:
    """`gbmp run --gui` drives sumo-gui through TraCI; the same path with the plain sumo binary
    (no display needed) must give the row libsumo gives, planner and traffic included."""
    from runner.eval.metrics import NONDETERMINISTIC_COLUMNS

    sc = make_scenario(
        a10_net, A10_ROUNDABOUT_ROUTE, lane=0, pos=20.0, speed=8.0, desired=12.0, duration=12.0, vph=2000.0
    )
    rows, steps = {}, {}
    for traci in (False, True):
        out = run_scenario(sc, "proposed", 1, tmp_path / str(traci), traci=traci)
        assert out.status == "ok" and out.steps["planned"].sum() > 100, out.reason
        rows[traci], steps[traci] = run_row(out, "rb", "roundabout", 1, "proposed"), out.steps
    assert _same_traces(steps[False], steps[True])
    a, b = rows[False], rows[True]
    same = [c for c in a if c not in NONDETERMINISTIC_COLUMNS]
    assert [c for c in same if a[c] != b[c] and not (a[c] != a[c] and b[c] != b[c])] == []
    assert b["ssm_max_drac_mps2"] > 0.5  # the device runs on the TraCI path too
