"""Experiment runner (2026-12-17, commit d22345e): the runs of `subset.toml` (seed 1, traffic
x1.0) with a planner built from a named configuration, to compare action-selection and parameter
variants that are not planner variants of the contract. Not part of the package; kept as the
record of how the 2026-12-17 rows in this folder were made (imports updated to the package
layout of 2026-12-20).

    python docs/experiments/variant_subset.py CONFIG OUT_DIR [SCENARIO_SUBSTRINGS]

CONFIG: proposed | baseline (as in the batch, closed-loop expansion budget), noidm (proposed
without IDM edges), noexcl (proposed without the IDM exclusion), novt (without velocity
targets), nomobil (without MOBIL gating); any name starting with "proposed" is proposed.
Parameter overrides from the environment: EXP_VEL_J (velocity-target jerk limit),
EXP_FOLLOW_RANGE (follow_range_m), EXP_IDM_AMAX (IDM a_max), EXP_WCONS (added 2026-12-17:
weights.w_consistency). Rows go to OUT_DIR/rows.jsonl (appended, resumable), traces to
OUT_DIR/steps/<scenario>__1__<CONFIG>.csv; at the end it prints
per configuration: runs, goals, collision runs, squared jerk (sample-weighted, without
ingolstadt_lanechange_1, whose start is infeasible) and fallback cycles. Two worker processes.
"""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from dataclasses import replace
from multiprocessing import Pool
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

SUBSET = Path(__file__).resolve().parent / "subset.toml"
CHAOTIC = "ingolstadt_lanechange_1"


def _params():
    from planner.params import PlannerParams
    from runner.sim.loop import CLOSED_LOOP_MAX_EXPANSIONS

    p = replace(PlannerParams(), deadline_ms=math.inf, max_expansions=CLOSED_LOOP_MAX_EXPANSIONS)
    if os.environ.get("EXP_VEL_J"):
        p = replace(p, velocity=replace(p.velocity, j_max_mps3=float(os.environ["EXP_VEL_J"])))
    if os.environ.get("EXP_FOLLOW_RANGE"):
        p = replace(p, follow_range_m=float(os.environ["EXP_FOLLOW_RANGE"]))
    if os.environ.get("EXP_WCONS"):
        p = replace(p, weights=replace(p.weights, w_consistency=float(os.environ["EXP_WCONS"])))
    if os.environ.get("EXP_IDM_AMAX"):
        p = replace(p, idm=replace(p.idm, a_max_mps2=float(os.environ["EXP_IDM_AMAX"])))
    return p


def make_planner(name: str):
    from planner.search import BASELINE, PROPOSED, h_all, h_zero
    from planner.variants import GraphPlanner

    p = _params()
    if name == "baseline":
        return GraphPlanner("baseline", BASELINE, h_zero, p)
    sel = {
        "noidm": replace(PROPOSED, use_idm=False, idm_exclusion=False),
        "noexcl": replace(PROPOSED, idm_exclusion=False),
        "novt": replace(PROPOSED, velocity_targets=False),
        "nomobil": replace(PROPOSED, mobil_gating=False),
    }.get(name, PROPOSED if name.startswith("proposed") else None)
    if sel is None:
        raise SystemExit(f"unknown configuration {name!r}")
    return GraphPlanner("proposed", sel, h_all, p)


def _job(args):
    scen, conf, out = args
    from runner.eval.metrics import compute_run_metrics
    from runner.sim.loop import run_scenario
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import find_scenario

    sc = load_manifest(find_scenario(scen))
    with tempfile.TemporaryDirectory() as tmp:
        res = run_scenario(
            sc, "baseline" if conf == "baseline" else "proposed", 1, Path(tmp), planner=make_planner(conf)
        )
    res.steps.to_csv(f"{out}/steps/{scen}__1__{conf}.csv", index=False)
    m = compute_run_metrics(res.steps, res.desired_speed_mps)
    keys = (
        "jerk_sq_mean",
        "n_steps",
        "fallbacks",
        "collisions",
        "collisions_geometric",
        "progress_m",
        "runtime_mean_ms",
    )
    return dict(
        scenario=scen, variant=conf, status=res.status, goal=res.goal_reached, **{k: m[k] for k in keys}
    )


def main() -> None:
    conf, out = sys.argv[1], sys.argv[2]
    os.makedirs(f"{out}/steps", exist_ok=True)
    scens = [Path(s["path"]).name for s in tomllib.load(SUBSET.open("rb"))["scenarios"]]
    if len(sys.argv) > 3:
        scens = [s for s in scens if any(f in s for f in sys.argv[3].split(","))]
    rows_path = Path(out) / "rows.jsonl"
    done = set()
    if rows_path.exists():
        done = {
            r["scenario"] for r in map(json.loads, rows_path.read_text().splitlines()) if r["variant"] == conf
        }
    todo = [(s, conf, out) for s in scens if s not in done]
    with Pool(2) as pool, rows_path.open("a") as f:
        for r in pool.imap_unordered(_job, todo):
            f.write(json.dumps(r) + "\n")
            f.flush()
    import pandas as pd

    rows = pd.DataFrame([json.loads(x) for x in rows_path.read_text().splitlines()])
    for v, g in rows.groupby("variant"):
        g = g[g.scenario != CHAOTIC]
        jerk = (g.jerk_sq_mean * g.n_steps).sum() / g.n_steps.sum()
        coll = int((g.collisions + g.collisions_geometric > 0).sum())
        print(
            v,
            len(g),
            "goal",
            int(g.goal.sum()),
            "coll",
            coll,
            "jerk2",
            round(jerk, 4),
            "fb",
            int(g.fallbacks.sum()),
        )


if __name__ == "__main__":
    main()
