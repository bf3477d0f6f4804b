"""Suites in one run folder: the main part and the suites reported apart (runner.eval.suites)."""

from __future__ import annotations

import pandas as pd

from runner.eval.report import build_report
from runner.eval.suites import split_suites
from tests.runner.eval.test_report import run_row, write_run_dir


def _rows(suite: str, bases: list[str], variants=("proposed", "proposed-h0", "baseline", "sumo"), **kw):
    return [
        run_row(b, 1, v, suite=suite, scenario_name=b.split("@")[0], plans=0 if v == "sumo" else 100, **kw)
        for b in bases
        for v in variants
    ]


def _frame(rows):
    return pd.DataFrame(rows)


def test_split_keeps_overlapping_suites_together_and_sets_disjoint_ones_apart():
    rows = (
        _rows("default", ["a", "a@x1.5", "b", "c"])
        + _rows("reference", ["a"], variants=("passive",))  # a subset of default's places
        + _rows("", ["c@x1.5"], variants=("proposed",))  # gbmp run / an earlier version
        + _rows("generalization", ["g1", "g2"])
        + _rows("other", ["z"])
    )
    main, apart = split_suites(_frame(rows))
    assert main.suites == ("default", "reference", "")
    assert len(main.runs) == 16 + 1 + 1
    assert [p.suites for p in apart] == [("generalization",), ("other",)]
    assert set(apart[0].runs["scenario"]) == {"g1", "g2"}


def test_split_joins_suites_linked_through_a_third():
    rows = _rows("big", ["a", "b", "c"]) + _rows("x", ["d"]) + _rows("y", ["d", "a"])
    main, apart = split_suites(_frame(rows))
    assert set(main.suites) == {"big", "x", "y"} and apart == ()


def test_a_folder_of_one_suite_or_of_no_suite_has_nothing_apart():
    main, apart = split_suites(_frame(_rows("generalization", ["g1"])))
    assert main.suites == ("generalization",) and apart == () and len(main.runs) == 4
    rows = _frame(_rows("", ["a"])).drop(columns=["suite"])
    main, apart = split_suites(rows)
    assert main.suites == ("",) and apart == () and len(main.runs) == 4


def test_report_sets_the_generalization_suite_apart(tmp_path):
    rows = _rows("default", ["a", "b"], jerk_sq_mean=0.1) + _rows(
        "generalization", ["g1", "g2"], jerk_sq_mean=9.0, category="roundabout", stand_s=0.0, max_stand_s=0.0
    )
    g1 = next(r for r in rows if r["scenario"] == "g1" and r["variant"] == "proposed")
    g1.update(goal_reached=False, stand_s=40.0, max_stand_s=35.0)
    g2 = next(r for r in rows if r["scenario"] == "g2" and r["variant"] == "baseline")
    g2.update(status="collision", collisions=1)
    rep = build_report(write_run_dir(tmp_path, rows))
    assert rep.suites == ("default",) and [p.title for p in rep.apart] == ["generalization"]
    # the main part's tables and summary do not see the generalization runs
    assert rep.table2.n_pairs == 2 and rep.table2.ours("jerk_sq_mean", "proposed") == 0.1
    assert set(rep.summary["category"]) == {"all", "lane_change"}
    assert len(rep.all_runs) == 16
    md = rep.markdown
    assert "Suite: default (8 runs); reported apart at the end: generalization (8 runs)." in md
    part = md.split("## Suite reported apart: generalization")[1]
    assert "8 runs of 2 base scenarios" in part
    assert "| all | proposed | 2 | 1 | 0.5 | 0 | 0 | 0 | 0 | 0 |" in part
    assert "| roundabout | baseline | 2 | 2 | 1 | 1 | 0 | 1 | 0 | 0 |" in part
    stand = part.split("### Standing beside SUMO's driver (generalization)")[1]
    assert "| roundabout | proposed | 2 | 2 | 20 | 20 | 0 | 35 | 0 | 0.5 |" in stand
