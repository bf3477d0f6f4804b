"""The closed-loop score (runner.eval.score): the formula on hand-made rows, and runs.csv filled
in place where the sumo row of the same run exists."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from runner.eval.metrics import RUNS_COLUMNS
from runner.eval.score import closed_loop_score, with_cls
from runner.eval.store import fill_cls, read_rows, write_rows

PERFECT = {
    "at_fault_collisions": 0.0,
    "ttc_within_bound": 1.0,
    "speed_limit_compliance": 1.0,
    "comfortable": 1.0,
}


def test_formula_weights_and_multipliers():
    assert closed_loop_score(PERFECT, 100.0, 100.0) == pytest.approx(1.0)
    # half of SUMO's progress: EP 0.5 of weight 5 in 16
    assert closed_loop_score(PERFECT, 50.0, 100.0) == pytest.approx(1.0 - 2.5 / 16)
    # uncomfortable and a TTC below 0.95 s: (5 + 4) / 16
    parts = {**PERFECT, "ttc_within_bound": 0.0, "comfortable": 0.0}
    assert closed_loop_score(parts, 120.0, 100.0) == pytest.approx(9 / 16)
    # the multipliers: an at-fault collision, less than 0.2 of SUMO's progress
    assert closed_loop_score({**PERFECT, "at_fault_collisions": 1.0}, 100.0, 100.0) == 0.0
    assert closed_loop_score(PERFECT, 19.0, 100.0) == 0.0
    # SUMO's driver hardly moved: progress counts as complete
    assert closed_loop_score(PERFECT, 0.5, 1.0) == pytest.approx(1.0)
    assert math.isnan(closed_loop_score({**PERFECT, "comfortable": float("nan")}, 1.0, 1.0))


def _row(scenario: str, variant: str, progress: float, status: str = "ok", **parts: float) -> dict:
    r = dict.fromkeys(RUNS_COLUMNS, float("nan"))
    r.update(scenario=scenario, category="on_ramp", seed=1, variant=variant, status=status, reason="")
    r.update(goal_reached=True, progress_m=progress, **{**PERFECT, **parts})
    return r


def test_with_cls_pairs_by_scenario_and_seed():
    runs = pd.DataFrame(
        [
            _row("a", "sumo", 200.0),
            _row("a", "proposed", 100.0, comfortable=0.0),
            _row("a@x1.5", "proposed", 100.0),  # another traffic scale: no sumo row
            _row("a", "mine", 100.0, status="error"),
        ]
    )
    cls = with_cls(runs)["cls"].tolist()
    assert cls[0] == pytest.approx(1.0)
    assert cls[1] == pytest.approx((5 + 5 * 0.5 + 4) / 16)
    assert math.isnan(cls[2]) and math.isnan(cls[3])


def test_fill_cls_writes_runs_csv_in_place(tmp_path):
    path = tmp_path / "runs.csv"
    write_rows(path, [_row("a", "sumo", 200.0), _row("a", "proposed", 150.0), _row("b", "proposed", 1.0)])
    assert fill_cls(path) == 2
    rows = {(r["scenario"], r["variant"]): r for r in read_rows(path)}
    assert float(rows[("a", "proposed")]["cls"]) == pytest.approx(1 - 5 * 0.25 / 16)
    assert rows[("b", "proposed")]["cls"] == ""
    assert float(rows[("a", "proposed")]["progress_m"]) == 150.0  # the other fields unchanged
