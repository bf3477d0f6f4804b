"""The two peers (planner.peers) in closed loop on real scenarios of the default suite (SUMO):
each reaches the goal without a collision where SUMO's driver does, and its figures are
recorded like the graph planner's (runs.csv row, stats of its own)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from runner.eval.metrics import run_row
from runner.sim.loop import run_scenario
from sumo_scenarios.manifest import load_manifest
from sumo_scenarios.suite import scenario_with
from tests.conftest import repo_env

SCENARIOS = Path(__file__).resolve().parents[3] / "sumo_scenarios" / "scenarios"

CASES = [
    ("idm-mobil", "a10kw_lanechange_1"),
    ("idm-mobil", "a10kw_roundabout_1"),
    ("idm-mobil", "drt_junction_1"),
    # SUMO's angle of an ego inserted at a lane's start is off the lane (runner.sim.observe)
    ("idm-mobil", "a10kw_roundabout_5"),
    ("idm-mobil", "bs3d_junction_3"),
    # the path switches to the exit lane 1.45 m to the right: the lateral quintic swung past it
    ("idm-mobil", "a10kw_roundabout_2"),
    # a change to the left with a fast car 37 m behind, out of MOBIL's sight (collision at 6.8 s)
    ("idm-mobil", "a10kw_lanechange_3"),
    ("frenetix", "a10kw_lanechange_1"),
    ("frenetix", "a10kw_onramp_1"),
]


# (scenario, seed, traffic scale) of idm-mobil failures of the reference (2026-12-20)
IDM_MOBIL_SEEDED = [
    ("a10kw_roundabout_4", 2, 1.0),  # the path moved into the inner ring lane beside a car
    ("helsinki_lanechange_5", 2, 1.0),  # a lane change at a crawl; one into a lane that ends
]


@pytest.mark.sumo
@pytest.mark.parametrize("name, seed, scale", IDM_MOBIL_SEEDED)
def test_idm_mobil_reaches_the_goal_without_collision(name, seed, scale, tmp_path):
    sc = scenario_with(load_manifest(SCENARIOS / name / "scenario.toml"), seed, scale)
    row = run_row(run_scenario(sc, "idm-mobil", seed, tmp_path, traffic_scale=scale), name, "x", seed, "idm-mobil")
    assert row["status"] == "ok", row["reason"]
    assert bool(row["goal_reached"]) is True
    assert row["collisions"] == 0 and row["collisions_geometric"] == 0


@pytest.mark.sumo
@pytest.mark.parametrize("variant, name", CASES)
def test_peer_reaches_the_goal_without_collision(variant, name, tmp_path):
    if variant == "frenetix":
        row = _run_in_subprocess(variant, name, tmp_path)
    else:
        sc = load_manifest(SCENARIOS / name / "scenario.toml")
        row = run_row(run_scenario(sc, variant, 1, tmp_path), name, "x", 1, variant)
    assert row["status"] == "ok", row["reason"]
    assert bool(row["goal_reached"]) is True
    assert row["collisions"] == 0 and row["collisions_geometric"] == 0
    assert row["plans"] > 50 and row["runtime_mean_ms"] > 0
    # not a standing fallback all along: the peer planned itself on most cycles
    assert row["fallbacks"] < 0.2 * row["plans"]


def _run_in_subprocess(variant: str, name: str, tmp_path: Path) -> dict:
    """`gbmp run` in a process of its own, its runs.csv row. Why: with frenetix's extension
    loaded in the test process the interpreter aborted at exit (PyThreadState_Get while
    finalizing, exit code 134) after the batch tests had passed in the same process."""
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "runner.cli", "run", name, "--variant", variant, "--seed", "1", "--out", str(out)]
    p = subprocess.run(cmd, env=repo_env(), capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    return pd.read_csv(out / "runs.csv").iloc[0].to_dict()
