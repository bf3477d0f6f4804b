"""The closed-loop score `cls` of a run, after nuPlan's closed-loop score (CLS); the formula,
its sources and where it departs from nuPlan: docs/design/closed-loop-score.md.

Two stages, because one part needs the run's trace and another SUMO's driver's run:
- `score_parts(steps, desired_speed_mps)`, when the run's row is made (runner.eval.metrics
  run_row): at_fault_collisions, ttc_within_bound, speed_limit_compliance, comfortable;
- `with_cls(runs)`, where runs.csv is summarised (the batch's summary.csv, `gbmp report`): cls
  from those parts and the progress of the `sumo` row of the same (scenario, seed); the
  scenario column names the traffic scale, so the pair is of the same traffic too. NaN where
  that row is missing, for error rows, and for rows of runs.csv versions without the parts.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from planner.names import SUMO_VARIANT
from runner.eval.checks import MIN_PROGRESS_RATIO, check_trace, collision_events

__all__ = ["PART_COLUMNS", "closed_loop_score", "score_parts", "with_cls"]

PART_COLUMNS: tuple[str, ...] = (
    "at_fault_collisions",
    "ttc_within_bound",
    "speed_limit_compliance",
    "comfortable",
)

# nuPlan's weights of the weighted average (ttc, progress, speed limit, comfort)
WEIGHTS: tuple[float, float, float, float] = (5.0, 5.0, 4.0, 2.0)
# nuPlan's speed_limit_compliance: max_overspeed_value_threshold [m/s]
MAX_OVERSPEED_MPS = 2.23
# nuPlan's ego_progress_along_expert_route: score_progress_threshold [m]; below it the ratio is 1
PROGRESS_THRESHOLD_M = 2.0
AT_FAULT = frozenset({"ego_rear_ends", "ego_cuts_in"})

NAN = float("nan")


def score_parts(steps: pd.DataFrame, desired_speed_mps: float) -> dict[str, float]:
    """The trace's parts of the score (module docstring); NaN for an empty trace."""
    if steps is None or len(steps) == 0:
        return dict.fromkeys(PART_COLUMNS, NAN)
    checks = check_trace(steps)
    at_fault = sum(1 for e in collision_events(steps) if e.at_fault in AT_FAULT)
    v = pd.to_numeric(steps["v"], errors="coerce").to_numpy(dtype=float) if "v" in steps else np.zeros(0)
    v = v[np.isfinite(v)]
    over = float(np.mean(np.maximum(v - desired_speed_mps, 0.0))) if v.size and desired_speed_mps > 0 else 0.0
    return {
        "at_fault_collisions": float(at_fault),
        "ttc_within_bound": 1.0 if checks.ttc.passed else 0.0,
        "speed_limit_compliance": max(0.0, 1.0 - over / MAX_OVERSPEED_MPS),
        "comfortable": 1.0 if checks.comfort_passed else 0.0,
    }


def closed_loop_score(parts: dict[str, Any], progress_m: float, sumo_progress_m: float) -> float:
    """cls of one run from its parts and the progress of SUMO's driver on the same run."""
    vals = [float(parts.get(k, NAN)) for k in PART_COLUMNS]
    if not all(math.isfinite(x) for x in (*vals, progress_m, sumo_progress_m)):
        return NAN
    at_fault, ttc, speed, comfort = vals
    ratio = 1.0 if sumo_progress_m < PROGRESS_THRESHOLD_M else max(0.0, progress_m) / sumo_progress_m
    multiplier = float(at_fault == 0) * float(ratio >= MIN_PROGRESS_RATIO)
    terms = (ttc, min(1.0, ratio), speed, comfort)
    return multiplier * sum(w * x for w, x in zip(WEIGHTS, terms, strict=True)) / sum(WEIGHTS)


def with_cls(runs: pd.DataFrame) -> pd.DataFrame:
    """`runs` (runs.csv rows) with the cls column filled (module docstring)."""
    out = runs.copy()
    if out.empty or not {"scenario", "seed", "variant", "progress_m"} <= set(out.columns):
        out["cls"] = NAN
        return out
    prog = pd.to_numeric(out["progress_m"], errors="coerce")
    status = out["status"].astype(str) if "status" in out else pd.Series("ok", index=out.index)
    keys = list(zip(out["scenario"].astype(str), out["seed"].astype(int), strict=True))
    sumo = {
        k: float(p)
        for k, v, p, st in zip(keys, out["variant"], prog, status, strict=True)
        if v == SUMO_VARIANT and st != "error"
    }
    parts = {
        c: pd.to_numeric(out[c], errors="coerce") if c in out else pd.Series(NAN, index=out.index)
        for c in PART_COLUMNS
    }
    scores = []
    for i, (k, p, st) in enumerate(zip(keys, prog, status, strict=True)):
        if st == "error" or k not in sumo:
            scores.append(NAN)
            continue
        scores.append(closed_loop_score({c: parts[c].iloc[i] for c in PART_COLUMNS}, float(p), sumo[k]))
    out["cls"] = scores
    return out
