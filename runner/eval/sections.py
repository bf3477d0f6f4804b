"""Sections of report.md beyond the paper's tables: the claims in both forms, runtime per cycle,
comfort per run, standing beside SUMO's driver, and the suites reported apart.

Each function takes figures already computed (runner.eval.claims, perrun, runtimes, suites) and
returns markdown; nothing here computes a figure of its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import pandas as pd

from runner.eval.claims import CLAIM_TOLERANCE_PP, EQUAL_COMFORT_TOLERANCE_PCT, ClaimResult
from runner.eval.markdown import fmt, md_table
from runner.eval.metrics import summarize_runs
from runner.eval.perrun import (
    COMFORT_COLUMNS,
    STAND_EXCESS_S,
    SUMO_VARIANT,
    Spread,
    comfort_rows,
    ratio_rows,
    stand_rows,
)
from runner.eval.suites import SuitePart

RATIO_VARIANTS = ("proposed", "baseline")  # the paper's branching comparison (Table 2)


def _figure(x: float, unit: str) -> str:
    return f"{fmt(x)} {unit}" if math.isfinite(x) else "-"


def claims_md(claims: Sequence[ClaimResult]) -> str:
    rows = []
    for c in claims:
        per = "-" if c.per_run_verdict == "-" else _figure(c.per_run, c.unit)
        if c.per_run_n:
            per += f" (N = {c.per_run_n}; {c.per_run_ratio})"
        how = c.why + (f"; {c.budget}" if c.budget else "")
        rows.append([c.text, c.claimed, _figure(c.ours, c.unit), c.verdict, per, c.per_run_verdict, how])
    table = md_table(
        [
            "claim",
            "paper",
            "ours: pooled",
            "verdict",
            "ours: per run (median of paired ratios)",
            "verdict",
            "how measured / why not",
        ],
        rows,
    )
    return (
        f"## Claims\n\n{table}\n\n"
        f"A claimed reduction of X % holds if ours is at least X - {CLAIM_TOLERANCE_PP:g} pp; equal comfort: "
        f"within {EQUAL_COMFORT_TOLERANCE_PCT:g} %. Pooled: over all cycles (runtime) or driven samples "
        "(comfort) of the paired runs, as the tables; per run: 1 - the median over the (scenario, seed) "
        "pairs of the ratio of the two variants' per-run figures [quartiles of the ratio], N pairs, each "
        "pair counted once. Runtime figures leave out the cycles whose search hit the expansion budget "
        "where the traces tell (a truncated search times the cap, not the planner); comfort figures keep "
        "them and say how many there are. Sources: runner/eval/paper.py.\n"
    )


def _count_cell(count: object, runs: object) -> str:
    """`count (runs)`, or "-" where not recorded."""
    c, n = float(count), float(runs)  # type: ignore[arg-type]
    return f"{int(c)} ({int(n)})" if math.isfinite(c) and math.isfinite(n) else "-"


def runtime_md(rows: Sequence[dict[str, object]]) -> str:
    if not rows:
        return ""
    body = md_table(
        [
            "variant",
            "runs",
            "traces",
            "cycles",
            "budget cycles (runs)",
            "mean [ms]",
            "p50 [ms]",
            "p95 [ms]",
            "p99 [ms]",
            "max [ms]",
            "max with budget cycles [ms]",
        ],
        [
            [
                r["variant"],
                r["runs"],
                r["traces"],
                r["cycles"],
                _count_cell(r["budget_cycles"], r["budget_runs"]),
                r["mean_ms"],
                r["p50_ms"],
                r["p95_ms"],
                r["p99_ms"],
                r["max_ms"],
                r["max_all_ms"],
            ]
            for r in rows
        ],
    )
    return (
        "## Runtime per planning cycle\n\n" + body + "\n\nplan() wall clock pooled over the cycles of all "
        "runs of a variant (not only the paired ones), without the cycles whose search hit the expansion "
        "budget where the traces tell which they are; percentiles over the cycles of the runs with a trace "
        "('-' without traces); the last column is over every cycle (runs.csv). Budget cycles: '-' where "
        "runs.csv does not record them (an earlier version).\n"
    )


def _spread_cells(sp: object) -> list[object]:
    s = sp if isinstance(sp, Spread) else Spread.of([])
    return [s.median, s.q1, s.q3]


def comfort_md(runs: pd.DataFrame) -> str:
    rows = comfort_rows(runs)
    if not rows:
        return ""
    head = ["category", "variant", "runs"]
    for _, label in COMFORT_COLUMNS:
        head += [
            f"{label} pooled",
            f"{label} median",
            f"{label} Q1",
            f"{label} Q3",
            f"{label} median (goal runs)",
        ]
    body = [
        [r["category"], r["variant"], r["runs"]]
        + [
            c
            for col, _ in COMFORT_COLUMNS
            for c in (r[f"{col}_pooled"], *_spread_cells(r[f"{col}_spread"]), r[f"{col}_goal_median"])
        ]
        for r in rows
    ]
    new, old = RATIO_VARIANTS
    ratios = ratio_rows(runs, new, old)
    out = (
        "## Comfort per run\n\n" + md_table(head, body) + "\n\nSquared jerk [(m/s^3)^2] and acceleration "
        "[(m/s^2)^2] of the completed runs (ok or collision): pooled = the mean over all their driven "
        "samples (long runs weigh more, as in the tables); median and quartiles over the runs, each run "
        "once; the last column over the runs that reached their goal.\n"
    )
    if ratios:
        rhead = ["category"]
        for _, label in COMFORT_COLUMNS:
            rhead += [
                f"{label} pairs",
                f"{label} pooled ratio",
                f"{label} median ratio",
                f"{label} Q1",
                f"{label} Q3",
                f"{label} share {new} higher",
            ]
        rbody = [
            [r["category"]]
            + [
                c
                for col, _ in COMFORT_COLUMNS
                for c in (
                    r[f"{col}_pairs"],
                    r[f"{col}_pooled"],
                    *_spread_cells(r[f"{col}_spread"]),
                    r[f"{col}_share_higher"],
                )
            ]
            for r in ratios
        ]
        out += (
            f"\n### {new}/{old}\n\n" + md_table(rhead, rbody) + f"\n\nOver the (scenario, seed) pairs both "
            f"completed: the pooled ratio is {new}'s pooled mean over {old}'s; the median and quartiles are "
            f"of the per-pair ratios; a ratio below 1 means {new} is smoother. The paper's Table 2 gives "
            "0.055/0.073 = 0.75 for jerk^2.\n"
        )
    return out


def stand_md(runs: pd.DataFrame, title: str = "## Standing beside SUMO's driver") -> str:
    rows = stand_rows(runs)
    if not rows:
        return ""
    if "stand_s" not in runs.columns or not pd.to_numeric(runs["stand_s"], errors="coerce").notna().any():
        return (
            f"{title}\n\nThis runs.csv has no stand_s / max_stand_s (written by an earlier version): n/a.\n"
        )
    body = md_table(
        [
            "category",
            "variant",
            "runs",
            "pairs with sumo",
            "stand_s mean [s]",
            "stand_s median [s]",
            "sumo stand_s mean [s]",
            "max_stand_s [s]",
            "sumo max_stand_s [s]",
            f"share stand_s > sumo + {STAND_EXCESS_S:g} s",
        ],
        [
            [
                r["category"],
                r["variant"],
                r["runs"],
                r["pairs"],
                r["stand_mean"],
                r["stand_median"],
                r["sumo_stand_mean"],
                r["max_stand"],
                r["sumo_max_stand"],
                r["share_excess"],
            ]
            for r in rows
        ],
    )
    return (
        f"{title}\n\n{body}\n\nstand_s: seconds the ego stands (v < 0.1 m/s) without a standing leader "
        "within 30 m ahead in its lane and without a red light or stop line ahead; max_stand_s: the "
        f"longest such episode (max over the runs). Over the (scenario, seed) pairs that {SUMO_VARIANT} "
        "ran as well (both completed), SUMO's driver's values on the same pairs beside them; a variant "
        "without any sumo pair is shown over all its completed runs.\n"
    )


def apart_md(part: SuitePart) -> str:
    """A suite reported apart from the main one: goals, collisions and standing per category."""
    runs = part.runs
    summ = summarize_runs(runs)
    summ = summ.sort_values(["category", "variant"], key=lambda c: c.map(lambda x: (x != "all", x)))
    goals = md_table(
        [
            "category",
            "variant",
            "runs",
            "goals",
            "goal rate",
            "SUMO coll.",
            "box coll.",
            "collision runs",
            "timeout",
            "error",
        ],
        [
            [
                r["category"],
                r["variant"],
                r["n_runs"],
                round(r["goal_rate"] * r["n_runs"]),
                r["goal_rate"],
                r["collisions"],
                r["collisions_geometric"],
                r["n_collision"],
                r["n_timeout"],
                r["n_error"],
            ]
            for _, r in summ.iterrows()
        ],
    )
    n_bases = (
        runs["scenario_name"].nunique() if "scenario_name" in runs.columns else runs["scenario"].nunique()
    )
    out = (
        f"## Suite reported apart: {part.title}\n\n{len(runs)} runs of {n_bases} base scenarios that the "
        "main part does not use (runner/eval/suites.py); not in the tables, claims and categories above.\n\n"
        f"{goals}\n"
    )
    stand = stand_md(runs, title=f"### Standing beside SUMO's driver ({part.title})")
    return out + ("\n" + stand if stand else "")
