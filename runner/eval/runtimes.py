"""Runtime per planning cycle without the searches that hit the expansion budget.

A search that hits the closed-loop expansion budget (`PlannerParams`, reason "budget") stops
and returns the fallback: its wall clock measures the cap, not the planner. The runtime claims
therefore count only the cycles whose search ended by itself:
- with a trace, its cycles are known one by one (`fallback_reason` "budget", kept by
  runner.eval.report.TraceFigures as `cycle_budget`): the budget cycles are left out;
- without one (a runs.csv on its own), only the run's mean and max over all its cycles are
  known: they stand, and the run's `budget_hits` says how many budget cycles they include
  (NaN: a runs.csv of an earlier version, which did not count them).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from runner.eval.perrun import column, planned

NAN = float("nan")
RunKey = tuple[str, int, str]


@dataclass(frozen=True)
class RunRuntime:
    """One run's plan() wall clock over its cycles, budget cycles left out where the trace tells."""

    cycles: int  # cycles the figures are over
    mean_ms: float
    max_ms: float
    budget_cycles: float  # the run's budget cycles (NaN: not known)
    excluded: bool  # True: the budget cycles are left out of cycles/mean/max (from the trace)


def budget_mask(fig: Any) -> np.ndarray | None:
    """Per cycle of a TraceFigures: did its search hit the budget (None: the trace does not say)."""
    mask = getattr(fig, "cycle_budget", None)
    if mask is None or np.asarray(mask).size != np.asarray(fig.cycle_runtimes_ms).size:
        return None
    return np.asarray(mask, dtype=bool)


def _from_trace(fig: Any, budget_hits: float) -> RunRuntime:
    rt = np.asarray(fig.cycle_runtimes_ms, dtype=float)
    mask = budget_mask(fig)
    if mask is None:  # a trace of an earlier version: all its cycles, the row's count of budget hits
        return RunRuntime(int(rt.size), float(rt.mean()), float(rt.max()), budget_hits, False)
    keep = rt[~mask]
    return RunRuntime(
        int(keep.size),
        float(keep.mean()) if keep.size else NAN,
        float(keep.max()) if keep.size else NAN,
        float(mask.sum()),
        True,
    )


def run_runtimes(runs: pd.DataFrame, figures: Sequence[Any]) -> dict[RunKey, RunRuntime]:
    """RunRuntime of every run with planning cycles: from its trace where the report read one,
    else from its runs.csv row."""
    by_key = {(f.scenario, int(f.seed), f.variant): f for f in figures if f.cycle_runtimes_ms.size}
    use = planned(runs)
    out: dict[RunKey, RunRuntime] = {}
    rows = zip(
        use["scenario"].astype(str),
        use["seed"].astype(int),
        use["variant"].astype(str),
        column(use, "plans"),
        column(use, "runtime_mean_ms"),
        column(use, "runtime_max_ms"),
        column(use, "budget_hits"),
        strict=True,
    )
    for s, sd, v, plans, mean, mx, hits in rows:
        key = (s, sd, v)
        if key in by_key:
            out[key] = _from_trace(by_key[key], float(hits))
        else:
            out[key] = RunRuntime(int(plans), float(mean), float(mx), float(hits), False)
    return out


@dataclass(frozen=True)
class Pooled:
    """RunRuntimes of a set of runs taken together."""

    runs: int
    cycles: int
    mean_ms: float  # over all their cycles (runs weighted by cycles)
    max_ms: float
    budget_cycles: int  # known budget cycles
    budget_runs: int  # runs with at least one
    excluded_cycles: int  # of budget_cycles, left out of the figures (from traces)
    unknown_runs: int  # runs whose budget cycles are not known (earlier runs.csv, no trace)

    def budget_note(self) -> str:
        """How the budget cycles of these runs enter the figures, in a few words."""
        if not self.runs:
            return ""
        parts = []
        if self.budget_cycles:
            kept = self.budget_cycles - self.excluded_cycles
            what = (
                f"{self.excluded_cycles} left out"
                + (f", {kept} included (runs without traces)" if kept else "")
                if self.excluded_cycles
                else "included (no traces)"
            )
            parts.append(
                f"{self.budget_cycles} cycles in {self.budget_runs} runs hit the expansion budget: {what}"
            )
        else:
            parts.append("no cycle hit the expansion budget" if not self.unknown_runs else "")
        if self.unknown_runs:
            parts.append(f"budget hits not recorded for {self.unknown_runs} of {self.runs} runs")
        return "; ".join(p for p in parts if p)


def pool(items: Iterable[RunRuntime]) -> Pooled:
    rr = list(items)
    w = np.array([r.cycles for r in rr], dtype=float)
    m = np.array([r.mean_ms for r in rr], dtype=float)
    ok = np.isfinite(m) & (w > 0)
    mx = [r.max_ms for r in rr if math.isfinite(r.max_ms)]
    known = [r for r in rr if math.isfinite(r.budget_cycles)]
    return Pooled(
        runs=len(rr),
        cycles=int(w[ok].sum()),
        mean_ms=float(np.sum(m[ok] * w[ok]) / np.sum(w[ok])) if ok.any() else NAN,
        max_ms=float(max(mx)) if mx else NAN,
        budget_cycles=int(sum(r.budget_cycles for r in known)),
        budget_runs=sum(1 for r in known if r.budget_cycles > 0),
        excluded_cycles=int(sum(r.budget_cycles for r in known if r.excluded)),
        unknown_runs=len(rr) - len(known),
    )


def items_of(table: Mapping[RunKey, RunRuntime], rows: pd.DataFrame, variant: str) -> list[RunRuntime]:
    """The RunRuntimes of `variant`'s rows among `rows`."""
    g = rows[rows["variant"] == variant]
    keys = zip(g["scenario"].astype(str), g["seed"].astype(int), g["variant"].astype(str), strict=True)
    return [table[k] for k in keys if k in table]


def pooled_over(table: Mapping[RunKey, RunRuntime], rows: pd.DataFrame, variant: str) -> Pooled:
    """Pooled runtimes of `variant`'s rows among `rows`."""
    return pool(items_of(table, rows, variant))


# ---------------------------------------------------------------- per-cycle table


CYCLE_PERCENTILES: tuple[int, ...] = (50, 95, 99)


def kept_cycles(figures: Sequence[Any]) -> np.ndarray:
    """plan() wall clock [ms] of the figures' cycles pooled, the budget cycles left out where known."""
    kept = []
    for f in figures:
        rt = np.asarray(f.cycle_runtimes_ms, dtype=float)
        mask = budget_mask(f)
        kept.append(rt if mask is None else rt[~mask])
    return np.concatenate(kept) if kept else np.zeros(0)


def cycle_rows(runs: pd.DataFrame, figures: Sequence[Any]) -> list[dict[str, object]]:
    """Per planner variant: plan() wall clock per cycle pooled over its runs' cycles with the budget
    cycles left out where the traces tell (percentiles: over the runs with a trace), and the max
    over all cycles (runs.csv, budget cycles included)."""
    table = run_runtimes(runs, figures)
    use = planned(runs)
    rows: list[dict[str, object]] = []
    for variant in sorted(set(use["variant"].astype(str))):
        g = use[use["variant"] == variant]
        p = pooled_over(table, use, variant)
        figs = [f for f in figures if f.variant == variant and f.cycle_runtimes_ms.size]
        cycles = kept_cycles(figs)
        known = p.unknown_runs < p.runs
        row: dict[str, object] = {
            "variant": variant,
            "runs": p.runs,
            "traces": len(figs),
            "cycles": p.cycles,
            "budget_cycles": p.budget_cycles if known else NAN,
            "budget_runs": p.budget_runs if known else NAN,
            "mean_ms": p.mean_ms,
            "max_ms": p.max_ms,
            "max_all_ms": float(column(g, "runtime_max_ms").max()),
        }
        for q in CYCLE_PERCENTILES:
            row[f"p{q}_ms"] = float(np.percentile(cycles, q)) if cycles.size else NAN
        rows.append(row)
    return rows
