"""gbmp report on constructed run folders: table values, claims verdicts, summary, input errors."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from runner.eval import paper
from runner.eval.commands import cmd_report
from runner.eval.metrics import RUNS_COLUMNS, STEP_COLUMNS
from runner.eval.report import (
    EXTRA_SUMMARY_COLUMNS,
    build_report,
    load_runs,
    trace_path,
)
from runner.eval.traces import trace_file, write_trace
from sumo_scenarios.errors import InputError


def make_trace(
    n: int = 101,
    dt: float = 0.1,
    v0: float = 8.0,
    amp: float = 0.5,
    period_s: float = 4.0,
    runtimes=None,
    plan_cost: float = 10.0,
    heading: float = 0.0,
    **extra,
) -> pd.DataFrame:
    """A smooth straight-line trace: a = amp sin(2 pi t / period), planned every step."""
    t = dt * np.arange(n)
    a = amp * np.sin(2 * np.pi * t / period_s)
    v = v0 + np.concatenate(([0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * dt)))
    s = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)))
    rt = np.full(n, 10.0) if runtimes is None else np.asarray(runtimes, float)
    df = pd.DataFrame(
        {
            "t": t,
            "x": s * math.cos(heading),
            "y": s * math.sin(heading),
            "heading": heading,
            "v": v,
            "a": a,
            "jerk": np.gradient(a, dt),
            "lane": "e0_0",
            "s": s,
            "d": 0.0,
            "a_lat": 0.0,
            "yaw_rate": 0.0,
            "ttc_s": np.nan,
            "collisions": 0,
            "collisions_geometric": 0,
            "planned": 1,
            "plan_runtime_ms": rt,
            "nodes_expanded": 50,
            "nodes_generated": 200,
            "fallback": 0,
            "plan_cost": plan_cost,
        }
    )
    for k, val in extra.items():
        df[k] = val
    return df[[*STEP_COLUMNS, *extra]]


def run_row(scenario: str, seed: int, variant: str, category: str = "lane_change", **kw) -> dict:
    row = dict.fromkeys(RUNS_COLUMNS, "")
    row.update(
        scenario=scenario,
        category=category,
        seed=seed,
        variant=variant,
        status="ok",
        reason="",
        sim_time_s=10.0,
        goal_reached=True,
        collisions=0,
        collisions_geometric=0,
        plans=100,
        runtime_mean_ms=10.0,
        runtime_max_ms=20.0,
        runtime_p95_ms=15.0,
        nodes_expanded_mean=50,
        nodes_expanded_max=80,
        jerk_sq_mean=0.05,
        accel_sq_mean=0.4,
        accel_lat_max=0.5,
        jerk_abs_max=1.0,
        min_ttc_s=5.0,
        progress_m=100.0,
        mean_speed_ratio=0.9,
        fallbacks=0,
        wall_s=3.0,
        scenario_name=scenario,
        traffic_scale=1.0,
    )
    row.update(kw)
    return row


def write_run_dir(tmp: Path, rows: list[dict], traces: dict | None = None, suffix: str = ".parquet") -> Path:
    """A run folder: runs.csv and traces (parquet as runs write them, or the CSV of earlier versions)."""
    tmp.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows, columns=list(RUNS_COLUMNS)).to_csv(tmp / "runs.csv", index=False)
    for (sc, seed, var), df in (traces or {}).items():
        write_trace(trace_file(tmp, sc, seed, var, suffix), df, {}, {})
    return tmp


def _table_rows() -> list[dict]:
    """Two scenarios x {proposed-h0, passive, proposed, baseline}, plus an unpaired passive run."""
    r = []
    # scenario A: plans 100, sim 10 s;  scenario B: plans 300, sim 30 s
    r.append(
        run_row(
            "A",
            1,
            "proposed-h0",
            plans=100,
            sim_time_s=10,
            runtime_mean_ms=20,
            runtime_max_ms=100,
            jerk_sq_mean=0.06,
            accel_sq_mean=0.40,
        )
    )
    r.append(
        run_row(
            "B",
            1,
            "proposed-h0",
            plans=300,
            sim_time_s=30,
            runtime_mean_ms=16,
            runtime_max_ms=150,
            jerk_sq_mean=0.02,
            accel_sq_mean=0.20,
        )
    )
    r.append(
        run_row(
            "A",
            1,
            "passive",
            plans=100,
            sim_time_s=10,
            runtime_mean_ms=200,
            runtime_max_ms=1500,
            jerk_sq_mean=0.06,
            accel_sq_mean=0.40,
        )
    )
    r.append(
        run_row(
            "B",
            1,
            "passive",
            plans=300,
            sim_time_s=30,
            runtime_mean_ms=180,
            runtime_max_ms=1000,
            jerk_sq_mean=0.02,
            accel_sq_mean=0.20,
        )
    )
    # unpaired: only passive ran scenario C -> must not enter Table 1
    r.append(run_row("C", 1, "passive", plans=100, sim_time_s=10, runtime_mean_ms=5000, runtime_max_ms=9000))
    # a timeout row of proposed-h0 on C (no metrics) does not pair either
    r.append(run_row("C", 1, "proposed-h0", status="timeout", plans=0, runtime_mean_ms="", runtime_max_ms=""))
    r.append(
        run_row(
            "A",
            1,
            "proposed",
            nodes_expanded_mean=30,
            plans=100,
            sim_time_s=10,
            runtime_mean_ms=12,
            runtime_max_ms=40,
            jerk_sq_mean=0.05,
            accel_sq_mean=0.40,
        )
    )
    r.append(
        run_row(
            "B",
            1,
            "proposed",
            nodes_expanded_mean=30,
            plans=300,
            sim_time_s=30,
            runtime_mean_ms=16,
            runtime_max_ms=60,
            jerk_sq_mean=0.02,
            accel_sq_mean=0.20,
        )
    )
    r.append(
        run_row(
            "A",
            1,
            "baseline",
            plans=100,
            sim_time_s=10,
            runtime_mean_ms=14,
            runtime_max_ms=90,
            jerk_sq_mean=0.08,
            accel_sq_mean=0.44,
        )
    )
    r.append(
        run_row(
            "B",
            1,
            "baseline",
            plans=300,
            sim_time_s=30,
            runtime_mean_ms=14,
            runtime_max_ms=100,
            jerk_sq_mean=0.04,
            accel_sq_mean=0.24,
        )
    )
    return r


def test_tables_equal_hand_computed_values(tmp_path):
    rep = build_report(write_run_dir(tmp_path, _table_rows()))
    t1, t2 = rep.table1, rep.table2
    assert t1.n_pairs == 2 and t2.n_pairs == 2
    # runtime mean weighted by plans: (20*100 + 16*300) / 400 = 17.0; passive (200*100+180*300)/400 = 185
    assert t1.ours("runtime_mean_ms", "proposed-h0") == pytest.approx(17.0)
    assert t1.ours("runtime_mean_ms", "passive") == pytest.approx(185.0)  # C (5000 ms) excluded: unpaired
    assert t1.ours("runtime_max_ms", "passive") == pytest.approx(1500.0)
    # jerk^2 weighted by sim time: (0.06*10 + 0.02*30) / 40 = 0.03
    assert t1.ours("jerk_sq_mean", "proposed-h0") == pytest.approx(0.03)
    assert t1.ours("accel_sq_mean", "passive") == pytest.approx((0.4 * 10 + 0.2 * 30) / 40)
    assert t2.ours("runtime_mean_ms", "proposed") == pytest.approx((12 * 100 + 16 * 300) / 400)
    assert t2.ours("runtime_max_ms", "proposed") == pytest.approx(60.0)
    assert t2.ours("jerk_sq_mean", "baseline") == pytest.approx((0.08 * 10 + 0.04 * 30) / 40)
    # the paper's values ride along, frozen
    assert t1.rows[0].paper["passive"] == 189.61 and t2.rows[1].paper["proposed"] == 62.67


def test_claims_verdicts_follow_our_numbers(tmp_path):
    rep = build_report(write_run_dir(tmp_path, _table_rows()))
    c = rep.claim("selection_runtime_cut")
    assert c.ours == pytest.approx(100 * (1 - 17.0 / 185.0)) and c.verdict == "holds"  # 90.8 %
    c = rep.claim("selection_equal_comfort")
    assert c.verdict == "holds" and c.ours == pytest.approx(0.0)
    # heuristics: mean 15.0 vs 17.0 -> 11.8 % >= 17 - 10: holds; max 60 vs 150 -> 60 %: holds
    assert rep.claim("heuristic_mean_runtime_cut").ours == pytest.approx(100 * (1 - 15.0 / 17.0))
    assert rep.claim("heuristic_mean_runtime_cut").verdict == "holds"
    assert rep.claim("heuristic_max_runtime_cut").ours == pytest.approx(60.0)
    # jerk: proposed (0.05*10+0.02*30)/40 = 0.0275 vs baseline 0.05 -> 45 % cut: holds
    assert rep.claim("branching_jerk_cut").ours == pytest.approx(45.0)
    assert rep.claim("no_collisions").verdict == "holds"
    assert rep.claim("max_planning_time").verdict == "holds"  # 60 ms <= 89.33
    assert rep.claim("heuristic_same_optimum").verdict == "not measured"  # no traces
    assert rep.claim("heuristic_fewer_nodes").ours == pytest.approx(40.0)  # 30 vs 50 nodes per cycle
    assert rep.claim("heuristic_fewer_nodes").verdict == "holds"


def test_claims_do_not_hold_when_numbers_contradict(tmp_path):
    rows = _table_rows()
    for r in rows:
        if r["variant"] == "proposed":  # slower than h0, jerkier than the baseline, a collision
            r.update(
                runtime_mean_ms=30,
                runtime_max_ms=400,
                jerk_sq_mean=0.09,
                accel_sq_mean=0.6,
                nodes_expanded_mean=80,
            )
        if r["variant"] == "passive" and r["scenario"] in "AB":
            r.update(runtime_mean_ms=25, jerk_sq_mean=0.2)
    rows[6].update(collisions=1, status="collision")
    rep = build_report(write_run_dir(tmp_path, rows))
    for key in (
        "selection_runtime_cut",
        "selection_equal_comfort",
        "heuristic_mean_runtime_cut",
        "heuristic_max_runtime_cut",
        "heuristic_fewer_nodes",
        "branching_jerk_cut",
        "branching_accel_not_worse",
        "no_collisions",
        "max_planning_time",
    ):
        c = rep.claim(key)
        assert c.verdict == "does not hold", (key, c)
        assert c.why
    assert rep.claim("heuristic_mean_runtime_cut").ours == pytest.approx(100 * (1 - 30 / 17.0))
    assert rep.claim("max_planning_time").ours == pytest.approx(400.0)
    assert "A/1" in rep.claim("no_collisions").why
    md = rep.markdown
    assert "does not hold" in md and "189.61" in md and "62.67" in md


def test_claims_not_measured_without_variants(tmp_path):
    rep = build_report(write_run_dir(tmp_path, [run_row("A", 1, "sumo", plans=0)]))
    assert {c.verdict for c in rep.claims} == {"not measured"}
    assert rep.table1.missing == ("proposed-h0", "passive")


def test_same_optimum_from_first_cycle_costs(tmp_path):
    rows = [
        run_row("A", 1, "proposed"),
        run_row("A", 1, "proposed-h0"),
        run_row("B", 1, "proposed"),
        run_row("B", 1, "proposed-h0"),
    ]
    tr = {
        ("A", 1, "proposed"): make_trace(plan_cost=12.5),
        ("A", 1, "proposed-h0"): make_trace(plan_cost=12.5),
        ("B", 1, "proposed"): make_trace(plan_cost=12.5),
        ("B", 1, "proposed-h0"): make_trace(plan_cost=12.5),
    }
    rep = build_report(write_run_dir(tmp_path / "same", rows, tr))
    assert rep.claim("heuristic_same_optimum").verdict == "holds"
    tr[("B", 1, "proposed")] = make_trace(plan_cost=13.0)  # h_all found a worse plan: inadmissible
    rep = build_report(write_run_dir(tmp_path / "diff", rows, tr))
    c = rep.claim("heuristic_same_optimum")
    assert c.verdict == "does not hold" and c.ours == pytest.approx(50.0)


def test_same_optimum_compares_only_cycles_before_the_runs_diverge(tmp_path):
    rows = [run_row("A", 1, "proposed"), run_row("A", 1, "proposed-h0")]
    h_all, h0 = make_trace(plan_cost=12.5), make_trace(plan_cost=12.5)
    h_all.loc[30:, "x"] += 0.5  # trajectories diverge at row 30 (a tie broken differently)
    h_all.loc[40:, "plan_cost"] = 99.0  # later costs differ: planned from different states, not compared
    rep = build_report(
        write_run_dir(tmp_path / "a", rows, {("A", 1, "proposed"): h_all, ("A", 1, "proposed-h0"): h0})
    )
    c = rep.claim("heuristic_same_optimum")
    assert c.verdict == "holds" and "31 of 31 cycles" in c.why
    h_all.loc[30, "plan_cost"] = 12.6  # the cycle at the divergence row planned from identical states
    rep = build_report(
        write_run_dir(tmp_path / "b", rows, {("A", 1, "proposed"): h_all, ("A", 1, "proposed-h0"): h0})
    )
    c = rep.claim("heuristic_same_optimum")
    assert c.verdict == "does not hold" and c.ours == pytest.approx(100 / 31)


def test_same_optimum_ends_where_only_the_acceleration_differs(tmp_path):
    # helsinki_roundabout_6 s2 (reference of 2026-12): a tie between plans of equal cost was broken
    # differently at one cycle; positions and speeds agreed within 1e-6, the executed
    # acceleration by 1e-5 only, and the next cycle planned from it at a cost 1.3e-5 apart
    rows = [run_row("A", 1, "proposed"), run_row("A", 1, "proposed-h0")]
    h_all, h0 = make_trace(plan_cost=12.5), make_trace(plan_cost=12.5)
    h_all.loc[30:, "a"] += 1e-5
    h_all.loc[31:, "plan_cost"] = 12.5002
    rep = build_report(
        write_run_dir(tmp_path / "a", rows, {("A", 1, "proposed"): h_all, ("A", 1, "proposed-h0"): h0})
    )
    c = rep.claim("heuristic_same_optimum")
    assert c.verdict == "holds" and "31 of 31 cycles" in c.why


def test_summary_extra_columns_from_traces(tmp_path):
    rows = [
        run_row("A", 1, "proposed", category="intersection", fallbacks=30),
        run_row("B", 1, "proposed", fallbacks=10),
        run_row("A", 1, "sumo", category="intersection", plans=0, progress_m=200.0),
        run_row("B", 1, "sumo", plans=0, progress_m=10.0),
    ]
    rows[0]["progress_m"] = 30.0  # 30/200 = 0.15 < 0.2: not making progress
    rows[1]["progress_m"] = 20.0  # 20/10 = 2.0
    spike = make_trace(runtimes=np.arange(1, 102, dtype=float))
    spike.loc[50:, "a"] = spike.loc[50:, "a"] + 3.0  # a 3 m/s^2 step: jerk bound violated
    smooth = make_trace(runtimes=np.full(101, 5.0))
    tr = {("A", 1, "proposed"): spike, ("B", 1, "proposed"): smooth}
    rd = write_run_dir(tmp_path, rows, tr)
    rc = cmd_report(argparse.Namespace(run_dir=str(rd)))
    assert rc == 0
    summ = pd.read_csv(rd / "summary.csv")
    for col in EXTRA_SUMMARY_COLUMNS:
        assert col in summ.columns
    allp = summ[(summ.variant == "proposed") & (summ.category == "all")].iloc[0]
    assert allp["n_traces"] == 2
    assert allp["fallback_share"] == pytest.approx(40 / 200)
    assert allp["pass_jerk_lon"] == pytest.approx(0.5)
    assert allp["pass_comfort"] == pytest.approx(0.5)
    # pooled p95 over the 202 cycles [1..101] + 101 x 5.0
    pooled = np.concatenate([np.arange(1, 102, dtype=float), np.full(101, 5.0)])
    assert allp["runtime_p95_ms"] == pytest.approx(np.percentile(pooled, 95))
    assert allp["progress_ratio_vs_sumo"] == pytest.approx((0.15 + 2.0) / 2)
    assert allp["pass_progress"] == pytest.approx(0.5)
    inter = summ[(summ.variant == "proposed") & (summ.category == "intersection")].iloc[0]
    assert inter["pass_jerk_lon"] == 0.0 and inter["n_runs"] == 1
    assert (rd / "report.md").read_text().count("| intersection |") >= 1
    assert (rd / "plots" / "figure3.png").is_file()
    # the CSV traces of earlier versions give the same summary
    rd_csv = write_run_dir(tmp_path / "csv", rows, tr, suffix=".csv")
    assert trace_path(rd_csv, "A", 1, "proposed").suffix == ".csv"
    assert cmd_report(argparse.Namespace(run_dir=str(rd_csv))) == 0
    pd.testing.assert_frame_equal(pd.read_csv(rd_csv / "summary.csv"), summ)


def test_missing_or_malformed_runs_csv_names_file_and_column(tmp_path):
    with pytest.raises(InputError) as e:
        load_runs(tmp_path)
    assert "runs.csv" in str(e.value)
    pd.DataFrame([run_row("A", 1, "proposed")]).drop(columns=["plans"]).to_csv(
        tmp_path / "runs.csv", index=False
    )
    with pytest.raises(InputError) as e:
        load_runs(tmp_path)
    assert e.value.key == "plans" and e.value.file.endswith("runs.csv")
    pd.DataFrame([run_row("A", 1, "proposed", runtime_mean_ms="fast")]).to_csv(
        tmp_path / "runs.csv", index=False
    )
    with pytest.raises(InputError) as e:
        load_runs(tmp_path)
    assert e.value.key == "runtime_mean_ms"


def test_cli_report_exit_code_2_on_missing_run_dir(tmp_path, capsys):
    from runner.cli import main

    assert main(["report", str(tmp_path / "nope")]) == 2
    assert "runs.csv" in capsys.readouterr().err


def test_cost_term_breakdown(tmp_path):
    rows = [run_row("A", 1, "proposed")]
    tr = {("A", 1, "proposed"): make_trace(cost_f=1.0, cost_v=3.0)}
    rep = build_report(write_run_dir(tmp_path, rows, tr))
    assert rep.cost_terms.loc["proposed", "v"] == pytest.approx(3.0)
    assert "Cost terms (mean" in rep.markdown


def test_paper_constants_have_sources():
    for t in (paper.TABLE1, paper.TABLE2):
        for cols in t.values():
            for pv in cols.values():
                assert "line" in pv.source
    assert paper.TABLE2["baseline"]["jerk_sq_mean"].value == 0.073
    assert all("line" in c.source for c in paper.CLAIMS)


def test_report_on_header_only_and_failed_runs(tmp_path, capsys):
    empty = write_run_dir(tmp_path / "empty", [])
    assert cmd_report(argparse.Namespace(run_dir=str(empty))) == 0
    failed = write_run_dir(
        tmp_path / "failed",
        [
            run_row(
                "A",
                1,
                "proposed",
                status="error",
                plans=0,
                runtime_mean_ms="",
                runtime_max_ms="",
                jerk_sq_mean="",
                accel_sq_mean="",
            ),
            run_row("A", 1, "proposed-h0", status="timeout", plans=0, runtime_mean_ms="", runtime_max_ms=""),
        ],
    )
    assert cmd_report(argparse.Namespace(run_dir=str(failed))) == 0
    out = capsys.readouterr().out
    assert "Table 2: heuristics and branching" in out and "| proposed | 1 | 0 | 0 | 0 | 1 | 0 |" in out
    rep = build_report(failed)
    assert rep.claim("no_collisions").verdict == "not measured"
    assert (failed / "plots" / "runtime_hist.png").is_file()


def test_collision_at_fault_counted_in_summary_and_listed(tmp_path):
    tr = make_trace(amp=0.0)
    tr.loc[55:59, "ttc_s"] = 0.3  # closing on the leader
    tr.loc[60:, "collisions"] = 1
    rows = [run_row("A", 1, "proposed", status="collision", collisions=1), run_row("B", 1, "proposed")]
    rep = build_report(
        write_run_dir(tmp_path, rows, {("A", 1, "proposed"): tr, ("B", 1, "proposed"): make_trace()})
    )
    allp = rep.summary[(rep.summary.variant == "proposed") & (rep.summary.category == "all")].iloc[0]
    assert allp["fault_ego_rear_ends"] == 1 and allp["fault_other"] == 0
    assert allp["pass_ttc"] == pytest.approx(0.0)  # the one trace with a leader had TTC 0.3 s
    assert "| A | 1 | proposed | 6 | sumo | ego_rear_ends | ego_trace_only |" in rep.markdown
    assert rep.claim("no_collisions").verdict == "does not hold"


def test_committed_reference_reports_with_the_new_figures_na(tmp_path):
    """results/reference as an earlier version wrote it (no stand_s, max_stand_s, budget_hits,
    suite, no traces): the report still comes out, the new per-run figures filled, the rest n/a."""
    ref = Path(__file__).resolve().parents[3] / "results" / "reference" / "runs.csv"
    runs = pd.read_csv(ref, dtype=str, keep_default_na=False)
    runs = runs.drop(columns=[c for c in ("stand_s", "max_stand_s", "budget_hits", "suite") if c in runs])
    tmp_path.mkdir(exist_ok=True)
    runs.to_csv(tmp_path / "runs.csv", index=False)
    assert cmd_report(argparse.Namespace(run_dir=str(tmp_path))) == 0
    rep = build_report(tmp_path)
    c = rep.claim("heuristic_mean_runtime_cut")
    assert c.per_run_n == rep.table2.n_pairs > 200 and math.isfinite(c.per_run)
    assert c.budget.startswith("budget hits not recorded for")
    assert rep.claim("heuristic_same_optimum").verdict == "not measured"  # traces are not committed
    md = (tmp_path / "report.md").read_text()
    assert "has no stand_s / max_stand_s (written by an earlier version): n/a" in md
    runtime = md.split("## Runtime per planning cycle")[1].split("##")[0]
    proposed = next(ln for ln in runtime.splitlines() if ln.startswith("| proposed |"))
    assert proposed.split("|")[5].strip() == "-" and proposed.split("|")[9].strip() == "-"  # budget, p99
    assert "## Comfort per run" in md and "### proposed/baseline" in md
