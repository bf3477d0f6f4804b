"""The two peers (planner.peers) in closed loop on real scenarios of the default suite (SUMO):
each reaches the goal without a collision where SUMO's driver does, and its figures are
recorded like the graph planner's (runs.csv row, stats of its own)."""

from __future__ import annotations

from pathlib import Path

import pytest

from runner.eval.metrics import run_row
from runner.sim.loop import run_scenario
from sumo_scenarios.manifest import load_manifest

SCENARIOS = Path(__file__).resolve().parents[3] / "sumo_scenarios" / "scenarios"

CASES = [
    ("idm-mobil", "a10kw_lanechange_1"),
    ("idm-mobil", "a10kw_roundabout_1"),
    ("idm-mobil", "drt_junction_1"),
    ("frenetix", "a10kw_lanechange_1"),
    ("frenetix", "a10kw_onramp_1"),
]


@pytest.mark.sumo
@pytest.mark.parametrize("variant, name", CASES)
def test_peer_reaches_the_goal_without_collision(variant, name, tmp_path):
    sc = load_manifest(SCENARIOS / name / "scenario.toml")
    out = run_scenario(sc, variant, 1, tmp_path)
    row = run_row(out, name, "x", 1, variant)
    assert row["status"] == "ok", row["reason"]
    assert row["goal_reached"] is True
    assert row["collisions"] == 0 and row["collisions_geometric"] == 0
    assert row["plans"] > 50 and row["runtime_mean_ms"] > 0
    # not a standing fallback all along: the peer planned itself on most cycles
    assert row["fallbacks"] < 0.2 * row["plans"]
