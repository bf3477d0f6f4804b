"""runner.bench.generate (the committed problem set) and runner.bench.bench (gbmp bench)."""

from __future__ import annotations

import argparse
import csv
import dataclasses
import importlib.util
import math
from collections import Counter

import numpy as np
import pytest

from planner.frenet import FrenetFrame
from planner.serialize import dump_problems, load_problems, observation_to_dict
from planner.types import CostTerms, PlanResult, Trajectory, search_stats
from runner.bench import bench
from runner.bench.builder import _box, _overlap
from runner.bench.generate import CATEGORIES, DEFAULT_PATH, generate_problems
from sumo_scenarios.errors import InputError


@pytest.fixture(scope="module")
def problems():
    return load_problems(DEFAULT_PATH)


def _path_len(p) -> float:
    return float(np.hypot(np.diff(p.x), np.diff(p.y)).sum())


# ---------------------------------------------------------------- the committed set


def test_committed_set_covers_all_categories(problems) -> None:
    assert len(problems) >= 200
    counts = Counter(p.category for p in problems)
    assert set(counts) == set(CATEGORIES) and len(CATEGORIES) == 7
    assert min(counts.values()) >= 25
    assert len({p.id for p in problems}) == len(problems)
    assert all(p.description for p in problems)
    assert DEFAULT_PATH.stat().st_size < 5e6


def test_committed_set_is_what_the_generator_writes(problems) -> None:
    """The file is `python -m runner.bench.generate --seed 0 --n-per-category 30` (first 2 per category)."""
    fresh = generate_problems(0, 2)
    by_id = {p.id: p for p in problems}
    for p in fresh:
        assert p.id in by_id
        assert observation_to_dict(p.observation) == observation_to_dict(by_id[p.id].observation), p.id
        assert p.description == by_id[p.id].description


def test_generator_is_seeded_and_prefix_stable() -> None:
    a = generate_problems(7, 2, ("roundabout", "merge"))
    b = generate_problems(7, 3, ("roundabout", "merge"))
    c = generate_problems(8, 2, ("roundabout", "merge"))
    da = [observation_to_dict(p.observation) for p in a]
    assert da == [observation_to_dict(p.observation) for p in b if p.id.endswith(("000", "001"))]
    assert da != [observation_to_dict(p.observation) for p in c]
    with pytest.raises(ValueError):
        generate_problems(0, 1, ("nope",))


def test_geometry_and_states_are_realistic(problems) -> None:
    for p in problems:
        o = p.observation
        ref = o.reference_path
        seg = np.hypot(np.diff(ref.x), np.diff(ref.y))
        assert np.all(seg[:-1] > 0.99) and np.all(seg <= 1.0 + 2e-3), p.id  # 1 m vertices (mm rounding)
        fr = FrenetFrame(ref)
        s, d = fr.to_frenet(o.ego.x_m, o.ego.y_m)
        assert 14.9 <= s <= 30.1 and abs(d) < 0.01, p.id  # path starts behind the ego
        assert fr.length - s >= max(o.ego.v_mps, o.desired_speed_mps) * 10.0, p.id  # reaches past the horizon
        assert abs(math.remainder(fr.heading(s) - o.ego.heading_rad, 2 * math.pi)) < 0.05, p.id
        assert 0.0 <= o.ego.v_mps <= 30.0 and 8.0 <= o.desired_speed_mps <= 30.0, p.id
        assert o.desired_speed_mps <= o.speed_limit_mps + 1e-9, p.id
        assert any(b.offset == 0 and b.s_start_m <= s <= b.s_end_m for b in o.lanes), p.id
        assert all(b.width_m == 3.2 and b.d_center_m == pytest.approx(3.2 * b.offset) for b in o.lanes), p.id
        ego_box = _box(o.ego.x_m, o.ego.y_m, o.ego.heading_rad, o.ego.length_m, o.ego.width_m)
        boxes = [ego_box]
        for a in o.agents:
            assert 0.0 <= a.v_mps <= 30.0, p.id
            assert (a.x_m, a.y_m) == (a.path.x[0], a.path.y[0]), p.id  # path starts at the front bumper
            assert _path_len(a.path) >= a.v_mps * 10.0, (p.id, a.id)
            box = _box(a.x_m, a.y_m, a.heading_rad, a.length_m, a.width_m)
            assert not any(_overlap(box, b, margin=0.0) for b in boxes), (p.id, a.id)
            boxes.append(box)


def test_categories_have_their_defining_features(problems) -> None:
    by_cat: dict[str, list] = {}
    for p in problems:
        by_cat.setdefault(p.category, []).append(p.observation)
    for o in by_cat["red_light"]:
        fr = FrenetFrame(o.reference_path)
        s_ego, _ = fr.to_frenet(o.ego.x_m, o.ego.y_m)
        assert len(o.stop_lines) == 1 and o.stop_lines[0].state == "r" and o.stop_lines[0].s_m > s_ego
    assert any(o.ego.v_mps == 0.0 for o in by_cat["red_light"]) and any(
        o.ego.v_mps > 3 for o in by_cat["red_light"]
    )
    yields = {a.ego_must_yield for o in by_cat["intersection"] for a in o.agents}
    assert yields == {True, False}
    assert all(o.junctions and o.junctions[0].kind == "priority" for o in by_cat["intersection"])
    for o in by_cat["roundabout"]:
        assert o.agents and all(a.ego_must_yield for a in o.agents)
        assert o.junctions[0].kind == "roundabout" and not o.junctions[0].ego_has_priority
        for a in o.agents:  # curved circulating paths: the first 30 m bulge > 1 m from their chord
            x, y = a.path.x[:30] - a.path.x[0], a.path.y[:30] - a.path.y[0]
            cx, cy = x[-1], y[-1]
            assert np.max(np.abs(x * cy - y * cx)) / math.hypot(cx, cy) > 1.0
    ramp = [o for o in by_cat["merge"] if any(b.offset == 0 and not b.continues_route for b in o.lanes)]
    main = [o for o in by_cat["merge"] if any(b.offset == -1 and not b.continues_route for b in o.lanes)]
    assert ramp and main and len(ramp) + len(main) == len(by_cat["merge"])
    for o in by_cat["overtake"]:
        assert any(b.offset == 1 for b in o.lanes) and len(o.lanes) >= 2
    assert all(o.agents for o in by_cat["car_following"])
    curved = [
        o
        for o in by_cat["free_road"]
        if np.ptp(np.unwrap(np.arctan2(np.diff(o.reference_path.y), np.diff(o.reference_path.x)))) > 0.1
    ]
    assert 0 < len(curved) < len(by_cat["free_road"])  # straight and curved roads


# ---------------------------------------------------------------- bench mechanics (fake planner)


class _FakePlanner:
    def __init__(self, name: str, costs: dict[str, float] | None = None) -> None:
        self.name = name
        self.costs = costs or {}
        self.calls = 0

    def plan(self, obs) -> PlanResult:
        self.calls += 1
        key = f"{obs.ego.x_m:.3f}"
        cost = self.costs.get(key, 1.0 + obs.ego.v_mps)
        t = Trajectory(*(np.zeros(2) for _ in range(9)), lane_offset=np.zeros(2, dtype=int))
        fb = math.isnan(cost)
        stats = search_stats(cost, CostTerms(), 10 + int(obs.ego.v_mps), 30, 0.5)
        return PlanResult(t, fallback=fb, reason="deadline" if fb else "", stats=stats)


def _fake_factory(overrides: dict[str, dict[str, float]]):
    made = {}

    def factory(name, params):
        made[name] = _FakePlanner(name, overrides.get(name))
        return made[name]

    return factory, made


def test_run_bench_rows_warm_up_and_cost_check(problems) -> None:
    few = problems[:4]
    key = f"{few[2].observation.ego.x_m:.3f}"
    factory, made = _fake_factory({"proposed": {key: 123.0}})
    rows = bench.run_bench(few, ["proposed", "proposed-h0"], factory)
    assert len(rows) == 8 and made["proposed"].calls == 5  # 4 problems + 1 warm-up
    bad = bench.compare_costs(rows)
    assert [a.problem for a, _ in bad] == [few[2].id]
    report = bench.format_report(rows, ["proposed", "proposed-h0"], 100.0)
    assert "proposed-h0" in report and "goals:" in report


def test_costs_match_rules() -> None:
    def row(cost, fallback=False, reason=""):
        return bench.BenchRow("p", "c", "v", 1.0, 1, 1, cost, fallback, reason, 1.0)

    assert bench.costs_match(row(10.0), row(10.0 * (1 + 5e-10)))
    assert not bench.costs_match(row(10.0), row(10.0 * (1 + 5e-9)))
    assert bench.costs_match(row(0.0), row(1e-14))
    assert bench.costs_match(row(math.nan, True, "deadline"), row(math.inf, True, "no plan"))
    assert not bench.costs_match(row(5.0), row(5.0, True, "deadline"))
    assert not bench.costs_match(row(math.inf), row(math.inf))
    assert not bench.costs_match(row(math.nan, True, "error: boom"), row(math.nan, True, "error: boom"))


def _args(**kw) -> argparse.Namespace:
    base = {"variants": None, "problems": None, "limit": None, "csv": None}
    base.update(kw)
    return argparse.Namespace(**base)


def test_cmd_bench_with_fake_planner_exit_codes_and_csv(monkeypatch, tmp_path, problems, capsys) -> None:
    known = ("proposed", "proposed-h0", "passive", "baseline")
    good, _ = _fake_factory({})
    monkeypatch.setattr(bench, "_default_factory", lambda: (good, known))
    out_csv = tmp_path / "b.csv"
    assert bench.cmd_bench(_args(limit=3, csv=str(out_csv))) == 0
    text = capsys.readouterr().out
    assert "optimality check" in text and "passive/proposed" in text
    with open(out_csv) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 12 and list(rows[0])[:8] == list(bench.CSV_COLUMNS[:8])
    assert {r["variant"] for r in rows} == set(known)

    key = f"{problems[1].observation.ego.x_m:.3f}"
    bad, _ = _fake_factory({"proposed-h0": {key: -1.0}})
    monkeypatch.setattr(bench, "_default_factory", lambda: (bad, known))
    assert bench.cmd_bench(_args(limit=3, variants="proposed,proposed-h0")) == 1
    assert problems[1].id in capsys.readouterr().out

    with pytest.raises(InputError) as e:
        bench.cmd_bench(_args(variants="proposed,warp-drive"))
    assert e.value.key == "--variants" and "warp-drive" in e.value.expected
    with pytest.raises(InputError):
        bench.cmd_bench(_args(limit=0))
    with pytest.raises(InputError):
        bench.cmd_bench(_args(problems=str(tmp_path / "missing.jsonl.gz")))
    monkeypatch.setenv(bench.DEADLINE_ENV, "-3")
    with pytest.raises(InputError) as e:
        bench.cmd_bench(_args(limit=1))
    assert e.value.key == bench.DEADLINE_ENV


def test_deadline_fallbacks_are_reported(problems) -> None:
    key = f"{problems[0].observation.ego.x_m:.3f}"
    factory, _ = _fake_factory({"passive": {key: math.nan}})
    rows = bench.run_bench(problems[:2], ["proposed", "passive"], factory)
    report = bench.format_report(rows, ["proposed", "passive"], 100.0)
    assert f"passive hit the planner's deadline on 1 problem(s): {problems[0].id}" in report


# ---------------------------------------------------------------- the real planner


@pytest.mark.skipif(
    importlib.util.find_spec("planner.variants") is None, reason="planner.variants not there yet"
)
def test_gbmp_bench_real_planner_costs_match(tmp_path, capsys, problems) -> None:
    """`gbmp bench` end to end on a handful of quick problems, one per category (one with a fallback)."""
    from runner.cli import main

    pick = (
        "car_following-010",
        "overtake-025",
        "merge-017",
        "intersection-005",
        "roundabout-006",
        "red_light-026",
        "roundabout-009",
    )
    subset = tmp_path / "few.jsonl.gz"
    dump_problems(subset, [p for p in problems if p.id in pick])
    out_csv = tmp_path / "b.csv"
    code = main(
        [
            "bench",
            "--problems",
            str(subset),
            "--limit",
            "7",
            "--variants",
            "proposed,proposed-h0",
            "--csv",
            str(out_csv),
        ]
    )
    text = capsys.readouterr().out
    assert code == 0, text
    with open(out_csv) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 14
    by = {(r["problem"], r["variant"]): r for r in rows}
    searched = 0
    for (prob, v), r in by.items():
        if v == "proposed":
            h0 = by[(prob, "proposed-h0")]
            assert r["fallback"] == h0["fallback"], (prob, r["reason"], h0["reason"])
            assert not r["reason"].startswith("error") and not h0["reason"].startswith("error"), prob
            if r["fallback"] == "0":
                searched += 1
                assert float(r["cost"]) == pytest.approx(float(h0["cost"]), rel=1e-9)
                assert int(r["nodes_expanded"]) <= int(h0["nodes_expanded"])
    assert searched >= 3, text  # most of the first problems have a plan


def test_cmd_bench_passes_the_deadline_to_every_planner(monkeypatch, capsys) -> None:
    seen = []

    def factory(name, params):
        seen.append((name, params.deadline_ms))
        return _FakePlanner(name)

    monkeypatch.setattr(bench, "_default_factory", lambda: (factory, ("proposed", "passive")))
    assert bench.cmd_bench(_args(limit=1)) == 0
    assert seen == [("proposed", bench.DEFAULT_DEADLINE_MS), ("passive", bench.DEFAULT_DEADLINE_MS)]
    seen.clear()
    monkeypatch.setenv(bench.DEADLINE_ENV, "250")
    assert bench.cmd_bench(_args(limit=1, variants="passive")) == 0
    assert seen == [("passive", 250.0)]
    seen.clear()
    assert (
        bench.cmd_bench(argparse.Namespace(**vars(_args(limit=1, variants="passive")), deadline_ms=40.0)) == 0
    )
    assert seen == [("passive", 40.0)]  # a --deadline-ms flag wins over the environment
    assert "search deadline 40 ms" in capsys.readouterr().out


def test_recorder_keeps_observations_every_n_seconds(problems) -> None:
    from runner.bench.generate import _Recorder

    inner = _FakePlanner("proposed")
    rec = _Recorder(inner, every_s=1.0)
    base = problems[0].observation
    times = [0.0, 0.1, 0.5, 0.9, 1.0, 1.3, 2.05, 2.1, 3.0]
    results = [rec.plan(dataclasses.replace(base, time_s=t)) for t in times]
    assert [o.time_s for o in rec.observations] == [0.0, 1.0, 2.05]
    assert inner.calls == len(times) and all(isinstance(r, PlanResult) for r in results)
    assert rec.name == "proposed"


def test_problems_are_recorded_with_the_closed_loops_planner_parameters() -> None:
    import math

    from runner.bench.generate import recording_planner
    from runner.sim.planners import CLOSED_LOOP_MAX_EXPANSIONS

    rec = recording_planner("proposed", 1.0)
    assert rec.planner.params.deadline_ms == math.inf
    assert rec.planner.params.max_expansions == CLOSED_LOOP_MAX_EXPANSIONS


def test_recorded_set_loads_with_sumo_geometry() -> None:
    path = DEFAULT_PATH.parent / "recorded_problems.jsonl.gz"
    rec = load_problems(path)
    assert len(rec) >= 200
    assert {p.category for p in rec} == {"lane_change", "on_ramp", "roundabout", "intersection"}
    assert sum(p.observation.previous is not None for p in rec) > len(rec) // 2  # closed loop: previous plans
    assert any(a.ego_must_yield for p in rec for a in p.observation.agents)
