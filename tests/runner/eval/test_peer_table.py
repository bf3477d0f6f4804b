"""report.md's planners side by side and cls per category (runner.eval.peer_table): every
runs.csv label, a user's among them, sumo last; the figures pooled as summary.csv's."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from runner.eval.metrics import empty_row
from runner.eval.peer_table import cls_md, peer_md, peer_rows, peer_verdicts


def _row(scenario, variant, category="on_ramp", **kw):
    r = empty_row(scenario, category, 1, variant, kw.pop("status", "ok"), "goal", 1.0)
    r.update(goal_reached=True, collisions=0, collisions_geometric=0, plans=10, n_steps=100, sim_time_s=10.0)
    r.update(jerk_sq_mean=1.0, accel_sq_mean=1.0, runtime_mean_ms=2.0, runtime_max_ms=5.0, stand_s=0.0)
    r.update(kw)
    return r


def test_rows_per_label_pooled_and_sumo_last():
    runs = pd.DataFrame(
        [
            _row("a", "sumo", cls=0.9),
            _row("a", "zz-mine", collisions_geometric=1, goal_reached=False, cls=0.0, stand_s=4.0),
            _row("b", "zz-mine", category="roundabout", runtime_max_ms=50.0, cls=0.5),
            _row("a", "idm-mobil", jerk_sq_mean=3.0),
        ]
    )
    figs = [SimpleNamespace(variant="zz-mine", scenario="a", seed=1, cycle_runtimes_ms=np.arange(1.0, 101.0))]
    rows = {r["label"]: r for r in peer_rows(runs, figs)}
    assert list(rows) == ["idm-mobil", "zz-mine", "sumo"]
    mine = rows["zz-mine"]
    assert mine["runs"] == 2 and mine["goal_rate"] == 0.5 and mine["collision_runs"] == 1
    assert mine["stand_s_mean"] == 2.0 and mine["cls_mean"] == pytest.approx(0.25) and mine["cls_runs"] == 2
    # run b has no trace: its runtime_max_ms counts in the max, p99 needs every trace
    assert mine["runtime_max_ms"] == max(100.0, 50.0) and math.isnan(mine["runtime_p99_ms"])
    assert math.isnan(rows["idm-mobil"]["cls_mean"]) and rows["idm-mobil"]["jerk_sq_mean"] == 3.0
    md = peer_md(runs, figs)
    assert md.startswith("## Planners side by side") and "| zz-mine | 2 | 0.5 | 1 |" in md
    cm = cls_md(runs)
    assert "| planner | all | on_ramp | roundabout |" in cm and "| zz-mine | 0.25 | 0 | 0.5 |" in cm
    assert cls_md(runs.drop(columns=["cls"])) == ""


def test_verdicts_of_proposed_against_each_peer():
    runs = pd.DataFrame(
        [
            _row("a", "proposed", jerk_sq_mean=0.5, cls=0.9),
            _row("b", "proposed", jerk_sq_mean=0.5, collisions=1, cls=0.7),
            _row("a", "frenetix", jerk_sq_mean=0.4, cls=0.6),
            _row("b", "frenetix", jerk_sq_mean=0.4, cls=0.6),
            _row("a", "idm-mobil", jerk_sq_mean=2.0, collisions_geometric=1, cls=0.5),
            _row("b", "idm-mobil", jerk_sq_mean=2.0, collisions=1, cls=0.5),
            _row("a", "zz-mine", jerk_sq_mean=9.0, cls=0.1),
        ]
    )
    v = peer_verdicts(peer_rows(runs, []))
    assert v == [
        "- proposed vs frenetix: cls 0.800 vs 0.600 (ahead), jerk² 0.500 vs 0.400 (NOT ahead), "
        "collision runs 1 vs 0 (NOT ahead)",
        "- proposed vs idm-mobil: cls 0.800 vs 0.500 (ahead), jerk² 0.500 vs 2.000 (ahead), "
        "collision runs 1 vs 2 (ahead)",
    ]
    assert v[0] in peer_md(runs, [])
    assert peer_verdicts(peer_rows(runs[runs["variant"] != "proposed"], [])) == []
