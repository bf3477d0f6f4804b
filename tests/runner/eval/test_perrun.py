"""Per-run distributions beside pooled means, paired ratios, and standing beside SUMO's driver."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from runner.eval.perrun import Spread, comfort_rows, ratio_rows, stand_rows
from runner.eval.report import build_report
from tests.runner.eval.test_report import run_row, write_run_dir


def _load(tmp_path, rows):
    return build_report(write_run_dir(tmp_path, rows))


def test_spread_is_median_and_quartiles_and_ignores_nan():
    s = Spread.of([4.0, 1.0, np.nan, 3.0, 2.0])
    assert (s.n, s.median, s.q1, s.q3) == (4, 2.5, 1.75, 3.25)
    assert s.text() == "2.5 [1.75, 3.25]" and Spread.of([]).text() == "-"


def test_comfort_rows_pooled_beside_median_quartiles_and_goal_runs(tmp_path):
    rows = [
        run_row("A", 1, "proposed", category="roundabout", jerk_sq_mean=0.1, sim_time_s=100.0, n_steps=1001),
        run_row("B", 1, "proposed", category="roundabout", jerk_sq_mean=0.3, sim_time_s=10.0, n_steps=101),
        run_row(
            "C",
            1,
            "proposed",
            category="roundabout",
            jerk_sq_mean=0.5,
            sim_time_s=10.0,
            n_steps=101,
            goal_reached=False,
        ),
        run_row("D", 1, "proposed", category="roundabout", status="timeout", jerk_sq_mean=""),
    ]
    rep = _load(tmp_path, rows)
    r = next(x for x in comfort_rows(rep.runs) if x["category"] == "roundabout")
    assert r["runs"] == 3  # the timeout row drove to no end
    assert r["jerk_sq_mean_pooled"] == pytest.approx((0.1 * 1000 + 0.3 * 100 + 0.5 * 100) / 1200)
    sp = r["jerk_sq_mean_spread"]
    assert (sp.median, sp.q1, sp.q3) == pytest.approx((0.3, 0.2, 0.4))
    assert r["jerk_sq_mean_goal_median"] == pytest.approx(0.2)  # A and B reached their goal
    assert "## Comfort per run" in rep.markdown


def test_ratio_rows_proposed_over_baseline_per_category(tmp_path):
    rows = []
    for i, (jp, jb, cat, t) in enumerate(
        [(0.1, 0.4, "roundabout", 100.0), (0.3, 0.2, "lane_change", 10.0), (0.44, 0.4, "lane_change", 10.0)]
    ):
        rows.append(run_row(f"S{i}", 1, "proposed", category=cat, jerk_sq_mean=jp, sim_time_s=t))
        rows.append(run_row(f"S{i}", 1, "baseline", category=cat, jerk_sq_mean=jb, sim_time_s=t))
    rows.append(run_row("S9", 1, "proposed", jerk_sq_mean=9.0))  # no baseline beside it: not a pair
    rep = _load(tmp_path, rows)
    by = {r["category"]: r for r in ratio_rows(rep.runs, "proposed", "baseline")}
    allr, lc = by["all"], by["lane_change"]
    assert allr["jerk_sq_mean_pairs"] == 3
    assert allr["jerk_sq_mean_pooled"] == pytest.approx(
        (0.1 * 100 + 0.3 * 10 + 0.44 * 10) / (0.4 * 100 + 0.4 * 10 + 0.2 * 10)
    )
    assert allr["jerk_sq_mean_spread"].median == pytest.approx(1.1)  # ratios 0.25, 1.5, 1.1
    assert allr["jerk_sq_mean_share_higher"] == pytest.approx(2 / 3)
    assert lc["jerk_sq_mean_pairs"] == 2 and lc["jerk_sq_mean_spread"].median == pytest.approx(1.3)
    assert "### proposed/baseline" in rep.markdown


def _stand(scenario, variant, stand, longest, category="roundabout", **kw):
    return run_row(scenario, 1, variant, category=category, stand_s=stand, max_stand_s=longest, **kw)


def test_stand_rows_beside_sumo_on_the_same_runs(tmp_path):
    rows = [
        _stand("A", "proposed", 60.0, 40.0),
        _stand("A", "sumo", 2.0, 2.0, plans=0),
        _stand("B", "proposed", 7.0, 7.0),  # exactly 5 s more than sumo: not counted
        _stand("B", "sumo", 2.0, 1.0, plans=0),
        _stand("C", "proposed", 0.0, 0.0, category="on_ramp"),
        _stand("C", "sumo", 0.0, 0.0, category="on_ramp", plans=0),
        _stand("D", "proposed", 30.0, 30.0, category="on_ramp"),  # no sumo run of D
        _stand("E", "proposed", "", "", status="error", plans=0),
    ]
    rep = _load(tmp_path, rows)
    by = {(r["category"], r["variant"]): r for r in stand_rows(rep.runs)}
    rb = by[("roundabout", "proposed")]
    assert rb["pairs"] == 2 and rb["stand_mean"] == pytest.approx(33.5)
    assert rb["sumo_stand_mean"] == pytest.approx(2.0) and rb["max_stand"] == 40.0
    assert rb["sumo_max_stand"] == 2.0 and rb["share_excess"] == pytest.approx(0.5)
    a = by[("all", "proposed")]
    assert a["runs"] == 4 and a["pairs"] == 3 and a["share_excess"] == pytest.approx(1 / 3)
    assert ("all", "sumo") not in by
    s = rep.summary.set_index(["variant", "category"])
    assert s.at[("proposed", "all"), "stand_excess_share"] == pytest.approx(1 / 3)
    assert s.at[("proposed", "all"), "stand_pairs"] == 3
    assert s.at[("proposed", "all"), "max_stand_s"] == 40.0
    assert s.at[("proposed", "all"), "stand_s_mean"] == pytest.approx((60 + 7 + 0 + 30) / 4)
    md = rep.markdown.split("## Standing beside SUMO's driver")[1]
    assert "| roundabout | proposed | 2 | 2 | 33.5 | 33.5 | 2 | 40 | 2 | 0.5 |" in md


def test_stand_without_any_sumo_run_is_the_variant_alone(tmp_path):
    rep = _load(tmp_path, [_stand("A", "proposed", 12.0, 8.0), _stand("B", "proposed", 4.0, 4.0)])
    r = next(x for x in stand_rows(rep.runs) if x["category"] == "all")
    assert r["pairs"] == 0 and r["stand_mean"] == pytest.approx(8.0) and r["max_stand"] == 8.0
    assert math.isnan(r["sumo_stand_mean"]) and math.isnan(r["share_excess"])


def test_runs_csv_without_the_new_columns_reports_them_as_na(tmp_path):
    rows = [run_row("A", 1, v) for v in ("proposed", "proposed-h0", "baseline", "sumo")]
    rd = write_run_dir(tmp_path, rows)
    old = pd.read_csv(rd / "runs.csv").drop(columns=["stand_s", "max_stand_s", "budget_hits", "suite"])
    old.to_csv(rd / "runs.csv", index=False)
    rep = build_report(rd)
    assert "has no stand_s / max_stand_s (written by an earlier version): n/a" in rep.markdown
    s = rep.summary.set_index(["variant", "category"])
    assert math.isnan(s.at[("proposed", "all"), "budget_hits"])
    assert math.isnan(s.at[("proposed", "all"), "stand_s_mean"])
    assert rep.claim("heuristic_mean_runtime_cut").per_run_n == 1
