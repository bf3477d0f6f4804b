"""The claims in both forms (pooled and per-run median of paired ratios), the expansion budget in
the runtime and comfort claims, and runtime per cycle, on constructed run folders."""

from __future__ import annotations

import numpy as np
import pytest

from runner.eval.report import build_report
from tests.runner.eval.test_report import make_trace, run_row, write_run_dir

T2 = ("proposed", "proposed-h0", "baseline")


def _pairs(means: dict[str, list[float]], plans: list[int], **kw) -> list[dict]:
    """Rows of scenarios S0, S1, ... for each variant with the given per-run mean runtimes."""
    rows = []
    for v, ms in means.items():
        for i, (m, n) in enumerate(zip(ms, plans, strict=True)):
            rows.append(run_row(f"S{i}", 1, v, plans=n, sim_time_s=n / 10, runtime_mean_ms=m, **kw))
    return rows


def test_per_run_median_can_contradict_the_cycle_weighted_figure(tmp_path):
    # one long run where h_all halves the runtime, two short ones where it saves 5 % and 2 %
    rows = _pairs(
        {"proposed": [5.0, 9.5, 9.8], "proposed-h0": [10.0, 10.0, 10.0], "baseline": [10.0, 10.0, 10.0]},
        [900, 100, 100],
    )
    c = build_report(write_run_dir(tmp_path, rows)).claim("heuristic_mean_runtime_cut")
    pooled = 100 * (1 - (5 * 900 + 9.5 * 100 + 9.8 * 100) / 1100 / 10.0)
    assert c.ours == pytest.approx(pooled) and c.verdict == "holds"  # 41.4 % >= 17 - 10
    assert c.per_run == pytest.approx(5.0) and c.per_run_n == 3  # median ratio 0.95
    assert c.per_run_verdict == "does not hold"  # 5 % < 7 %
    assert "proposed/proposed-h0 0.95 [" in c.per_run_ratio


def test_jerk_claim_checked_in_both_forms(tmp_path):
    # as in the reference of 2026-12: proposed far smoother on one long run, rougher on most pairs
    rows = []
    for i, (jp, jb, t) in enumerate([(0.1, 0.5, 300.0), (0.22, 0.2, 20.0), (0.33, 0.3, 20.0)]):
        for v, j in (("proposed", jp), ("baseline", jb), ("proposed-h0", jp)):
            rows.append(run_row(f"S{i}", 1, v, sim_time_s=t, plans=int(t * 10), jerk_sq_mean=j))
    rep = build_report(write_run_dir(tmp_path, rows))
    c = rep.claim("branching_jerk_cut")
    pooled_p = (0.1 * 300 + 0.22 * 20 + 0.33 * 20) / 340
    pooled_b = (0.5 * 300 + 0.2 * 20 + 0.3 * 20) / 340
    assert c.ours == pytest.approx(100 * (1 - pooled_p / pooled_b)) and c.verdict == "holds"
    assert c.per_run == pytest.approx(-10.0) and c.per_run_verdict == "does not hold"  # median ratio 1.1
    assert c.per_run_n == 3
    md = rep.markdown
    assert "| multi-model branching lowers mean squared jerk by ~25 % vs the baseline |" in md
    assert "-10 % (N = 3; proposed/baseline 1.1 [" in md


def test_budget_cycles_are_left_out_of_runtime_claims_where_traces_tell(tmp_path):
    n = 101
    rt = np.full(n, 10.0)
    rt[[20, 21, 60]] = 500.0  # three searches stopped by the budget: they time the cap
    reasons = np.array([""] * n, dtype=object)
    reasons[[20, 21, 60]] = "budget"
    prop = make_trace(runtimes=rt, fallback_reason=reasons)
    h0 = make_trace(runtimes=np.full(n, 20.0), fallback_reason="")
    base = make_trace(runtimes=np.full(n, 20.0), fallback_reason="")
    rows = [
        run_row(
            "A", 1, "proposed", plans=n, runtime_mean_ms=float(rt.mean()), runtime_max_ms=500.0, budget_hits=3
        ),
        run_row("A", 1, "proposed-h0", plans=n, runtime_mean_ms=20.0, runtime_max_ms=20.0, budget_hits=0),
        run_row("A", 1, "baseline", plans=n, runtime_mean_ms=20.0, runtime_max_ms=20.0, budget_hits=0),
    ]
    tr = {("A", 1, "proposed"): prop, ("A", 1, "proposed-h0"): h0, ("A", 1, "baseline"): base}
    rep = build_report(write_run_dir(tmp_path, rows, tr))
    c = rep.claim("heuristic_mean_runtime_cut")
    assert c.ours == pytest.approx(50.0)  # 10 vs 20 ms over the 98 cycles that ran to the end
    assert "3 cycles in 1 runs hit the expansion budget: 3 left out" in c.budget
    m = rep.claim("max_planning_time")
    assert m.ours == pytest.approx(10.0) and m.verdict == "holds"  # 500 ms were the budget's
    assert "over 98 proposed cycles" in m.why and "p99 10 ms" in m.why
    # the tables keep every cycle, and say so
    assert rep.table2.ours("runtime_max_ms", "proposed") == 500.0 and rep.table2.budget_cycles == 3
    assert "3 cycles in 1 of these runs hit the expansion budget" in rep.markdown
    section = rep.markdown.split("## Runtime per planning cycle")[1]
    line = next(ln for ln in section.splitlines() if ln.startswith("| proposed | 1 | 1 |"))
    cells = [x.strip() for x in line.strip("|").split("|")]
    # variant, runs, traces, cycles, budget cycles (runs), mean, p50, p95, p99, max, max with budget
    assert cells[3] == "98" and cells[4] == "3 (1)" and cells[8] == "10" and cells[9] == "10"
    assert cells[10] == "500"


def test_budget_cycles_without_traces_are_counted_not_left_out(tmp_path):
    rows = _pairs({"proposed": [5.0, 9.5], "proposed-h0": [10.0, 10.0], "baseline": [10.0, 10.0]}, [100, 100])
    rows[0]["budget_hits"] = 4
    for r in rows[1:]:
        r["budget_hits"] = 0
    rows[3]["budget_hits"] = 2  # S1 proposed-h0
    rep = build_report(write_run_dir(tmp_path, rows))
    c = rep.claim("heuristic_mean_runtime_cut")
    assert c.ours == pytest.approx(100 * (1 - 7.25 / 10))
    assert c.budget == "6 cycles in 2 runs hit the expansion budget: included (no traces)"
    j = rep.claim("branching_jerk_cut")
    assert j.budget.startswith("4 cycles in 1 of the 4 paired runs hit the expansion budget")


def test_runtime_claims_say_when_budget_hits_were_not_recorded(tmp_path):
    rows = _pairs({"proposed": [5.0], "proposed-h0": [10.0], "baseline": [10.0]}, [100])  # no budget_hits
    rep = build_report(write_run_dir(tmp_path, rows))
    assert rep.claim("heuristic_mean_runtime_cut").budget == "budget hits not recorded for 2 of 2 runs"
    assert "budget hits not recorded (runs.csv of an earlier version)" in rep.markdown
    assert rep.claim("no_collisions").per_run_verdict == "-"


def test_equal_comfort_per_run(tmp_path):
    rows = []
    for i, (j0, jp) in enumerate([(0.1, 0.1), (0.2, 0.25), (0.3, 0.3)]):
        rows.append(run_row(f"S{i}", 1, "proposed-h0", jerk_sq_mean=j0, accel_sq_mean=0.4))
        rows.append(run_row(f"S{i}", 1, "passive", jerk_sq_mean=jp, accel_sq_mean=0.4))
    c = build_report(write_run_dir(tmp_path, rows)).claim("selection_equal_comfort")
    assert c.per_run == pytest.approx(0.0) and c.per_run_verdict == "holds"  # median ratios 1 and 1
    assert c.ours == pytest.approx(100 * abs(0.6 - 0.65) / 0.65)
