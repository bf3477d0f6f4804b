"""The paper's tables and claims, computed from a run folder's rows and traces (runner.eval.report).

Tables 1 and 2 are computed over the (scenario, seed) pairs for which every variant of the table
has a run with planning cycles (status ok or collision, plans > 0), so each variant is averaged
over the same situations; aggregation is summarize_runs'. Claims: see `evaluate_claims`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd

from runner.eval import paper
from runner.eval.metrics import summarize_runs

NAN = float("nan")

# A claimed reduction of X % "holds" if ours is at least X - CLAIM_TOLERANCE_PP percentage points.
CLAIM_TOLERANCE_PP = 10.0
# "Equal comfort": relative difference of squared jerk and of squared acceleration at most this [%].
EQUAL_COMFORT_TOLERANCE_PCT = 10.0
# Plans of proposed and proposed-h0 "have the same optimum" if costs agree to this relative tolerance.
SAME_COST_RTOL = 1e-6
PLANNED_STATUSES = ("ok", "collision")
# ego x, y [m], heading [rad], v [m/s], a [m/s^2] equal within this: the two runs have not diverged
# yet. The acceleration is part of the state the next cycle plans from (the trajectory carries it
# over); where a tie between equal-cost plans was broken differently, it differs first
STATE_ATOL = 1e-6
STATE_COLUMNS = ("x", "y", "heading", "v", "a")


# ---------------------------------------------------------------- tables


@dataclass(frozen=True)
class TableRow:
    column: str
    label: str
    unit: str
    ours: Mapping[str, float]
    paper: Mapping[str, float]


@dataclass(frozen=True)
class PaperTable:
    title: str
    variants: tuple[str, ...]
    n_pairs: int  # (scenario, seed) pairs every variant of the table ran with plans
    rows: tuple[TableRow, ...]
    missing: tuple[str, ...]  # table variants absent from the run

    def ours(self, column: str, variant: str) -> float:
        return next(r.ours[variant] for r in self.rows if r.column == column)


def _usable(runs: pd.DataFrame) -> pd.DataFrame:
    ok = runs["status"].isin(PLANNED_STATUSES) & (runs["plans"].fillna(0) > 0)
    return runs[ok]


def paired_runs(runs: pd.DataFrame, variants: Sequence[str]) -> pd.DataFrame:
    """Rows of `variants` restricted to (scenario, seed) pairs where all of them have planning runs."""
    use = _usable(runs)
    use = use[use["variant"].isin(variants)]
    if use.empty:
        return use
    n = use.groupby(["scenario", "seed"])["variant"].nunique()
    keys = set(n[n == len(set(variants))].index)
    mask = [(s, sd) in keys for s, sd in zip(use["scenario"], use["seed"], strict=True)]
    return use[mask]


def compute_table(
    runs: pd.DataFrame,
    title: str,
    variants: Sequence[str],
    reference: Mapping[str, Mapping[str, paper.PaperValue]],
) -> PaperTable:
    present = set(runs["variant"])
    missing = tuple(v for v in variants if v not in present)
    pr = paired_runs(runs, variants)
    summ = summarize_runs(pr) if len(pr) else pd.DataFrame(columns=["variant", "category"])
    summ = summ[summ["category"] == "all"].set_index("variant") if len(summ) else summ
    rows = []
    for col, label, unit in paper.TABLE_METRICS:
        ours = {v: float(summ.at[v, col]) if v in summ.index else NAN for v in variants}
        ref = {v: reference[v][col].value for v in variants}
        rows.append(TableRow(col, label, unit, MappingProxyType(ours), MappingProxyType(ref)))
    n_pairs = int(pr.groupby(["scenario", "seed"]).ngroups) if len(pr) else 0
    return PaperTable(title, tuple(variants), n_pairs, tuple(rows), missing)


# ---------------------------------------------------------------- claims


@dataclass(frozen=True)
class ClaimResult:
    key: str
    text: str
    source: str
    claimed: str  # as the paper states it
    ours: float  # our figure, in `unit`
    unit: str
    verdict: str  # "holds" | "does not hold" | "not measured"
    why: str  # how it was measured, and why it does not hold where it does not


def _verdict(
    c: paper.Claim, claimed: str, unit: str, ours: float, ok: bool, why: str, why_not: str
) -> ClaimResult:
    """holds / does not hold (with `why_not` appended to `why`), or not measured if `ours` is NaN."""
    if not math.isfinite(ours):
        return ClaimResult(c.key, c.text, c.source, claimed, NAN, unit, "not measured", why)
    if ok:
        return ClaimResult(c.key, c.text, c.source, claimed, ours, unit, "holds", why)
    return ClaimResult(c.key, c.text, c.source, claimed, ours, unit, "does not hold", f"{why}: {why_not}")


def _reduction_pct(new: float, old: float) -> float:
    if not (math.isfinite(new) and math.isfinite(old)) or old <= 0:
        return NAN
    return 100.0 * (1.0 - new / old)


def _reduction_claim(c: paper.Claim, t: PaperTable, col: str, new: str, old: str, what: str) -> ClaimResult:
    a, b = t.ours(col, new), t.ours(col, old)
    red = _reduction_pct(a, b) if t.n_pairs else NAN
    need = c.claimed - CLAIM_TOLERANCE_PP
    if not math.isfinite(red):
        why = f"needs runs of {new} and {old} with planning cycles on the same scenario/seed"
    else:
        why = f"{what}: {new} {a:.4g} vs {old} {b:.4g} over {t.n_pairs} paired runs"
    why_not = f"{red:.1f} % < {need:g} % (claimed {c.claimed:g} % less {CLAIM_TOLERANCE_PP:g} pp)"
    return _verdict(c, f"~{c.claimed:g} %", "%", red, red >= need, why, why_not)


def common_prefix_costs(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plan costs of the cycles two runs planned from identical ego states.

    `a`, `b`: rows x (*STATE_COLUMNS, plan_cost). Row k's cycle planned from the state recorded
    at row k - 1, so cycles are compared up to and including the first row whose state differs.
    """
    n = min(len(a), len(b))
    k = len(STATE_COLUMNS)
    same = np.all(np.abs(a[:n, :k] - b[:n, :k]) <= STATE_ATOL, axis=1)
    first_diff = int(np.argmin(same)) if not same.all() else n - 1
    ca, cb = a[: first_diff + 1, k], b[: first_diff + 1, k]
    ok = np.isfinite(ca) & np.isfinite(cb)
    return ca[ok], cb[ok]


def _same_optimum(c: paper.Claim, figures: Sequence[Any]) -> ClaimResult:
    by = {(f.scenario, f.seed, f.variant): f.states for f in figures if f.states is not None}
    n_pairs, n_cycles, n_differ, worst, bad_pairs = 0, 0, 0, 0.0, 0
    for s, sd, v in list(by):
        if v != "proposed" or (s, sd, "proposed-h0") not in by:
            continue
        ca, cb = common_prefix_costs(by[(s, sd, "proposed")], by[(s, sd, "proposed-h0")])  # type: ignore[arg-type]
        if not ca.size:
            continue
        rel = np.abs(ca - cb) / np.maximum(1.0, np.maximum(np.abs(ca), np.abs(cb)))
        n_pairs += 1
        n_cycles += int(ca.size)
        n_differ += int((rel > SAME_COST_RTOL).sum())
        bad_pairs += int((rel > SAME_COST_RTOL).any())
        worst = max(worst, float(rel.max()))
    if n_cycles == 0:
        why = "needs proposed and proposed-h0 traces with plan_cost on the same scenario/seed"
    else:
        why = (f"optimal plan cost equal within rtol {SAME_COST_RTOL:g} in {n_cycles - n_differ} of "
               f"{n_cycles} cycles planned from identical ego states ({n_pairs} scenario/seed pairs)")
    pct = 100.0 * n_differ / n_cycles if n_cycles else NAN
    why_not = (f"{bad_pairs} pairs differ, largest relative difference {worst:.3g}: h_all is not admissible "
               "there (or the search is not exhaustive)")
    return _verdict(c, "0 % differing", "% of cycles", pct, n_differ == 0, why, why_not)


def _fewer_nodes(c: paper.Claim, runs: pd.DataFrame) -> ClaimResult:
    pr = paired_runs(runs, ("proposed", "proposed-h0"))
    empty = pd.DataFrame(columns=["variant", "category", "nodes_expanded_mean"])
    summ = summarize_runs(pr) if len(pr) else empty
    nodes = summ[summ["category"] == "all"].set_index("variant")["nodes_expanded_mean"]
    n_all, n_h0 = float(nodes.get("proposed", NAN)), float(nodes.get("proposed-h0", NAN))
    red = _reduction_pct(n_all, n_h0)
    n = int(pr.groupby(["scenario", "seed"]).ngroups) if len(pr) else 0
    why = (f"mean nodes expanded per cycle: proposed {n_all:.4g} vs proposed-h0 {n_h0:.4g} "
           f"over {n} paired runs" if math.isfinite(red)
           else "needs paired proposed and proposed-h0 runs with nodes_expanded")
    return _verdict(c, "fewer", "%", red, red > 0, why, f"h_all expands {-red:.1f} % more")


def evaluate_claims(
    runs: pd.DataFrame, table1: PaperTable, table2: PaperTable, figures: Sequence[Any]
) -> tuple[ClaimResult, ...]:
    """Each claim of `runner.eval.paper.CLAIMS` against our figures of the same run folder.

    Reductions hold if ours >= claimed - CLAIM_TOLERANCE_PP (exceeding the claim counts as holding);
    equal comfort if both relative differences <= EQUAL_COMFORT_TOLERANCE_PCT; "slightly reduced
    acceleration" if ours is not above the baseline's; no collisions if the proposed runs have
    zero SUMO and zero geometric collision events; max planning time if the proposed runs' max
    plan() wall clock is <= 89.33 ms. Comparisons between variants use the tables' paired runs.
    """
    C = paper.CLAIMS_BY_KEY
    t1, t2 = table1, table2
    out = [_reduction_claim(C["selection_runtime_cut"], t1, "runtime_mean_ms", "proposed-h0", "passive",
                            "mean runtime [ms]")]

    j0, j1 = t1.ours("jerk_sq_mean", "proposed-h0"), t1.ours("jerk_sq_mean", "passive")
    a0, a1 = t1.ours("accel_sq_mean", "proposed-h0"), t1.ours("accel_sq_mean", "passive")
    diff = NAN
    if t1.n_pairs and j1 > 0 and a1 > 0:
        diff = max(100.0 * abs(j0 - j1) / j1, 100.0 * abs(a0 - a1) / a1)
    why = (f"jerk^2 {j0:.4g} vs {j1:.4g}, accel^2 {a0:.4g} vs {a1:.4g}" if math.isfinite(diff)
           else "needs paired proposed-h0 and passive runs")
    out.append(_verdict(C["selection_equal_comfort"], "equal (0.056/0.39 both)", "% difference", diff,
                        diff <= EQUAL_COMFORT_TOLERANCE_PCT, why,
                        f"differ by {diff:.1f} % > {EQUAL_COMFORT_TOLERANCE_PCT:g} %"))

    out.append(_reduction_claim(C["heuristic_mean_runtime_cut"], t2, "runtime_mean_ms", "proposed",
                                "proposed-h0", "mean runtime [ms]"))
    out.append(_reduction_claim(C["heuristic_max_runtime_cut"], t2, "runtime_max_ms", "proposed",
                                "proposed-h0", "max runtime [ms]"))
    out.append(_same_optimum(C["heuristic_same_optimum"], figures))
    out.append(_fewer_nodes(C["heuristic_fewer_nodes"], runs))
    out.append(_reduction_claim(C["branching_jerk_cut"], t2, "jerk_sq_mean", "proposed", "baseline",
                                "mean squared jerk"))

    pa, ba = t2.ours("accel_sq_mean", "proposed"), t2.ours("accel_sq_mean", "baseline")
    red = _reduction_pct(pa, ba) if t2.n_pairs else NAN
    why = (f"accel^2 proposed {pa:.4g} vs baseline {ba:.4g}" if math.isfinite(red)
           else "needs paired proposed and baseline runs")
    out.append(_verdict(C["branching_accel_not_worse"], "0.39 vs 0.40", "%", red, red >= 0, why,
                        f"proposed is {-red:.1f} % higher"))

    prop = runs[(runs["variant"] == "proposed") & runs["status"].isin(PLANNED_STATUSES)]
    n_sumo = int(prop["collisions"].fillna(0).sum())
    n_geo = int(prop["collisions_geometric"].fillna(0).sum())
    hit = prop[(prop["collisions"].fillna(0) > 0) | (prop["collisions_geometric"].fillna(0) > 0)]
    where = ", ".join(f"{s}/{sd}" for s, sd in zip(hit["scenario"][:3], hit["seed"][:3], strict=True))
    why = (f"{n_sumo} SUMO / {n_geo} box collision events in {len(prop)} proposed runs" if len(prop)
           else "no completed proposed runs")
    out.append(_verdict(C["no_collisions"], "0 in ~250", "collisions",
                        float(max(n_sumo, n_geo)) if len(prop) else NAN, n_sumo == 0 and n_geo == 0, why,
                        f"e.g. {where}"))

    c = C["max_planning_time"]
    mx = float(pd.to_numeric(prop["runtime_max_ms"], errors="coerce").max()) if len(prop) else NAN
    why = (f"max plan() wall clock over {int(prop['plans'].fillna(0).sum())} proposed cycles"
           if math.isfinite(mx) else "no proposed planning cycles")
    out.append(_verdict(c, "89.33 ms", "ms", mx, mx <= c.claimed,
                        why, f"{mx:.1f} ms > 89.33 ms (Python on a shared 2-core machine vs the paper's "
                        "single-thread C++ on a 3.2 GHz Xeon)"))
    return tuple(out)
