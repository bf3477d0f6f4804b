"""The paper's tables and claims, computed from a run folder's rows and traces (runner.eval.report).

Tables 1 and 2 are computed over the (scenario, seed) pairs for which every variant of the table
has a run with planning cycles (status ok or collision, plans > 0), so each variant is averaged
over the same situations; aggregation is summarize_runs'. Claims: see `evaluate_claims`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd

from runner.eval import paper
from runner.eval.metrics import summarize_runs
from runner.eval.perrun import PLANNED_STATUSES, Spread, column, paired, planned, ratio_spread, reduction_pct
from runner.eval.runtimes import Pooled, RunRuntime, items_of, kept_cycles, pool, pooled_over, run_runtimes

NAN = float("nan")

# A claimed reduction of X % "holds" if ours is at least X - CLAIM_TOLERANCE_PP percentage points.
CLAIM_TOLERANCE_PP = 10.0
# "Equal comfort": relative difference of squared jerk and of squared acceleration at most this [%].
EQUAL_COMFORT_TOLERANCE_PCT = 10.0
# Plans of proposed and proposed-h0 "have the same optimum" if costs agree to this relative tolerance.
SAME_COST_RTOL = 1e-6
# ego x, y [m], heading [rad], v [m/s], a [m/s^2] equal within this: the two runs have not diverged
# yet. The acceleration is part of the state the next cycle plans from (the trajectory carries it
# over); where a tie between equal-cost plans was broken differently, it differs first
STATE_ATOL = 1e-6
STATE_COLUMNS = ("x", "y", "heading", "v", "a")
NO_PER_RUN = "-"  # per_run_verdict of a claim that has no per-run form (a count, a max)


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
    budget_cycles: float = NAN  # cycles of the paired runs that hit the expansion budget (NaN: not recorded)
    budget_runs: int = 0  # paired runs with at least one

    def ours(self, column: str, variant: str) -> float:
        return next(r.ours[variant] for r in self.rows if r.column == column)


def paired_runs(runs: pd.DataFrame, variants: Sequence[str]) -> pd.DataFrame:
    """Rows of `variants` restricted to (scenario, seed) pairs where all of them have planning runs."""
    use = planned(runs)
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
    hits = column(pr, "budget_hits")
    budget = float(hits.sum()) if hits.notna().any() else NAN
    return PaperTable(title, tuple(variants), n_pairs, tuple(rows), missing, budget, int((hits > 0).sum()))


# ---------------------------------------------------------------- claims


@dataclass(frozen=True)
class ClaimResult:
    """A claim's verdict in two forms: pooled (cycles or driven samples of all paired runs, as the
    paper's tables) and per run (the median over the (scenario, seed) pairs of the ratio of the two
    variants' per-run figures, each pair counted once)."""

    key: str
    text: str
    source: str
    claimed: str  # as the paper states it
    ours: float  # our pooled figure, in `unit`
    unit: str
    verdict: str  # "holds" | "does not hold" | "not measured"
    why: str  # how it was measured, and why it does not hold where it does not
    per_run: float = NAN  # the same figure from the per-run median of the paired ratios, in `unit`
    per_run_n: int = 0  # pairs behind it
    per_run_ratio: str = ""  # the ratio(s) behind it: median [quartiles]
    per_run_verdict: str = NO_PER_RUN  # as `verdict`; NO_PER_RUN: the claim has no per-run form
    budget: str = ""  # how the searches that hit the expansion budget enter the figures


def _verdict(
    c: paper.Claim, claimed: str, unit: str, ours: float, ok: bool, why: str, why_not: str
) -> ClaimResult:
    """holds / does not hold (with `why_not` appended to `why`), or not measured if `ours` is NaN."""
    if not math.isfinite(ours):
        return ClaimResult(c.key, c.text, c.source, claimed, NAN, unit, "not measured", why)
    if ok:
        return ClaimResult(c.key, c.text, c.source, claimed, ours, unit, "holds", why)
    return ClaimResult(c.key, c.text, c.source, claimed, ours, unit, "does not hold", f"{why}: {why_not}")


def _with_per_run(
    r: ClaimResult, figure: float, ok: bool, n: int, ratio: str, budget: str = ""
) -> ClaimResult:
    verdict = "not measured" if not math.isfinite(figure) else ("holds" if ok else "does not hold")
    return dataclasses.replace(
        r, per_run=figure, per_run_n=n, per_run_ratio=ratio, per_run_verdict=verdict, budget=budget
    )


def _reduction_verdicts(
    c: paper.Claim,
    pooled: tuple[float, float],
    ratios: Spread,
    new: str,
    old: str,
    what: str,
    n_pairs: int,
    budget: str,
) -> ClaimResult:
    """A claimed reduction by c.claimed % of `new` against `old`, pooled and per run."""
    a, b = pooled
    red = 100.0 * (1.0 - a / b) if math.isfinite(a) and math.isfinite(b) and b > 0 else NAN
    need = c.claimed - CLAIM_TOLERANCE_PP
    if not math.isfinite(red):
        why = f"needs runs of {new} and {old} with planning cycles on the same scenario/seed"
    else:
        why = f"{what}: {new} {a:.4g} vs {old} {b:.4g} over {n_pairs} paired runs"
    short = f"< {need:g} % (claimed {c.claimed:g} % less {CLAIM_TOLERANCE_PP:g} pp)"
    r = _verdict(c, f"~{c.claimed:g} %", "%", red, red >= need, why, f"{red:.1f} % {short}")
    per = reduction_pct(ratios.median)
    return _with_per_run(r, per, per >= need, ratios.n, f"{new}/{old} {ratios.text()}", budget)


def _runtime_claim(
    c: paper.Claim,
    runs: pd.DataFrame,
    table: Mapping[Any, RunRuntime],
    stat: str,
    new: str,
    old: str,
    pair_variants: Sequence[str],
    what: str,
) -> ClaimResult:
    """A runtime reduction (stat: "mean_ms" over cycles, or "max_ms") with the budget cycles left
    out where the traces tell (runner.eval.runtimes)."""
    pr = paired_runs(runs, pair_variants)
    pn, po = pooled_over(table, pr, new), pooled_over(table, pr, old)
    per_new, per_old = [], []
    for s, sd in sorted(set(zip(pr["scenario"], pr["seed"], strict=True))):
        rn, ro = table.get((s, int(sd), new)), table.get((s, int(sd), old))
        if rn is not None and ro is not None:
            per_new.append(getattr(rn, stat))
            per_old.append(getattr(ro, stat))
    spread, _ = ratio_spread(np.array(per_new), np.array(per_old))
    n_pairs = int(pr.groupby(["scenario", "seed"]).ngroups) if len(pr) else 0
    both = pool([*items_of(table, pr, new), *items_of(table, pr, old)])
    return _reduction_verdicts(
        c, (getattr(pn, stat), getattr(po, stat)), spread, new, old, what, n_pairs, both.budget_note()
    )


def _comfort_budget(p: Pooled) -> str:
    """Comfort figures keep every driven sample: the budget cycles are flagged, not left out."""
    if not p.runs:
        return ""
    out = []
    if p.budget_cycles:
        out.append(
            f"{p.budget_cycles} cycles in {p.budget_runs} of the {p.runs} paired runs hit the expansion "
            "budget (their fallback motion is in these figures)"
        )
    elif p.unknown_runs < p.runs:
        out.append("no cycle of the paired runs hit the expansion budget")
    if p.unknown_runs:
        out.append(f"budget hits not recorded for {p.unknown_runs} of {p.runs} runs")
    return "; ".join(out)


def _comfort_claim(
    c: paper.Claim,
    runs: pd.DataFrame,
    t: PaperTable,
    table: Mapping[Any, RunRuntime],
    col: str,
    new: str,
    old: str,
    what: str,
) -> ClaimResult:
    pr = paired_runs(runs, t.variants)
    spread, _ = ratio_spread(*paired(pr, new, old, col))
    budget = _comfort_budget(pool([*items_of(table, pr, new), *items_of(table, pr, old)]))
    return _reduction_verdicts(
        c, (t.ours(col, new), t.ours(col, old)), spread, new, old, what, t.n_pairs, budget
    )


def _equal_comfort(
    c: paper.Claim, runs: pd.DataFrame, t: PaperTable, table: Mapping[Any, RunRuntime]
) -> ClaimResult:
    """proposed-h0 and passive within EQUAL_COMFORT_TOLERANCE_PCT in jerk^2 and in a^2."""
    j0, j1 = t.ours("jerk_sq_mean", "proposed-h0"), t.ours("jerk_sq_mean", "passive")
    a0, a1 = t.ours("accel_sq_mean", "proposed-h0"), t.ours("accel_sq_mean", "passive")
    diff = NAN
    if t.n_pairs and j1 > 0 and a1 > 0:
        diff = max(100.0 * abs(j0 - j1) / j1, 100.0 * abs(a0 - a1) / a1)
    why = (
        f"jerk^2 {j0:.4g} vs {j1:.4g}, accel^2 {a0:.4g} vs {a1:.4g}"
        if math.isfinite(diff)
        else "needs paired proposed-h0 and passive runs"
    )
    tol = EQUAL_COMFORT_TOLERANCE_PCT
    r = _verdict(
        c,
        "equal (0.056/0.39 both)",
        "% difference",
        diff,
        diff <= tol,
        why,
        f"differ by {diff:.1f} % > {tol:g} %",
    )
    pr = paired_runs(runs, t.variants)
    sj, _ = ratio_spread(*paired(pr, "proposed-h0", "passive", "jerk_sq_mean"))
    sa, _ = ratio_spread(*paired(pr, "proposed-h0", "passive", "accel_sq_mean"))
    per = max(100.0 * abs(sj.median - 1.0), 100.0 * abs(sa.median - 1.0)) if sj.n and sa.n else NAN
    budget = _comfort_budget(pool([*items_of(table, pr, "proposed-h0"), *items_of(table, pr, "passive")]))
    ratio = f"proposed-h0/passive jerk^2 {sj.text()}, a^2 {sa.text()}"
    return _with_per_run(r, per, per <= tol, min(sj.n, sa.n), ratio, budget)


def _accel_not_worse(
    c: paper.Claim, runs: pd.DataFrame, t: PaperTable, table: Mapping[Any, RunRuntime]
) -> ClaimResult:
    pa, ba = t.ours("accel_sq_mean", "proposed"), t.ours("accel_sq_mean", "baseline")
    red = reduction_pct(pa / ba) if t.n_pairs and ba > 0 else NAN
    why = (
        f"accel^2 proposed {pa:.4g} vs baseline {ba:.4g}"
        if math.isfinite(red)
        else "needs paired proposed and baseline runs"
    )
    r = _verdict(c, "0.39 vs 0.40", "%", red, red >= 0, why, f"proposed is {-red:.1f} % higher")
    pr = paired_runs(runs, t.variants)
    spread, _ = ratio_spread(*paired(pr, "proposed", "baseline", "accel_sq_mean"))
    per = reduction_pct(spread.median)
    budget = _comfort_budget(pool([*items_of(table, pr, "proposed"), *items_of(table, pr, "baseline")]))
    return _with_per_run(r, per, per >= 0, spread.n, f"proposed/baseline {spread.text()}", budget)


def common_prefix_costs(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plan costs of the cycles two runs planned from identical ego states.

    `a`, `b`: rows x (*STATE_COLUMNS, plan_cost). Row k's cycle planned from the state recorded
    at row k - 1, so cycles are compared up to and including the first row whose state differs.
    Cycles without an optimal cost in either run (a fallback: no plan found, the expansion budget
    hit) are not compared.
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
        why = (
            f"optimal plan cost equal within rtol {SAME_COST_RTOL:g} in {n_cycles - n_differ} of "
            f"{n_cycles} cycles planned from identical ego states ({n_pairs} scenario/seed pairs)"
        )
    pct = 100.0 * n_differ / n_cycles if n_cycles else NAN
    why_not = (
        f"{bad_pairs} pairs differ, largest relative difference {worst:.3g}: h_all is not admissible "
        "there (or the search is not exhaustive)"
    )
    r = _verdict(c, "0 % differing", "% of cycles", pct, n_differ == 0, why, why_not)
    return dataclasses.replace(
        r, budget="cycles where either search returned the fallback (budget included) are not compared"
    )


def _fewer_nodes(c: paper.Claim, runs: pd.DataFrame) -> ClaimResult:
    pr = paired_runs(runs, ("proposed", "proposed-h0"))
    empty = pd.DataFrame(columns=["variant", "category", "nodes_expanded_mean"])
    summ = summarize_runs(pr) if len(pr) else empty
    nodes = summ[summ["category"] == "all"].set_index("variant")["nodes_expanded_mean"]
    n_all, n_h0 = float(nodes.get("proposed", NAN)), float(nodes.get("proposed-h0", NAN))
    red = reduction_pct(n_all / n_h0) if n_h0 > 0 else NAN
    n = int(pr.groupby(["scenario", "seed"]).ngroups) if len(pr) else 0
    why = (
        f"mean nodes expanded per cycle: proposed {n_all:.4g} vs proposed-h0 {n_h0:.4g} over {n} paired runs"
        if math.isfinite(red)
        else "needs paired proposed and proposed-h0 runs with nodes_expanded"
    )
    r = _verdict(c, "fewer", "%", red, red > 0, why, f"h_all expands {-red:.1f} % more")
    spread, _ = ratio_spread(*paired(pr, "proposed", "proposed-h0", "nodes_expanded_mean"))
    per = reduction_pct(spread.median)
    return _with_per_run(r, per, per > 0, spread.n, f"proposed/proposed-h0 {spread.text()}")


def _no_collisions(c: paper.Claim, runs: pd.DataFrame) -> ClaimResult:
    prop = runs[(runs["variant"] == "proposed") & runs["status"].isin(PLANNED_STATUSES)]
    n_sumo = int(prop["collisions"].fillna(0).sum())
    n_geo = int(prop["collisions_geometric"].fillna(0).sum())
    hit = prop[(prop["collisions"].fillna(0) > 0) | (prop["collisions_geometric"].fillna(0) > 0)]
    where = ", ".join(f"{s}/{sd}" for s, sd in zip(hit["scenario"][:3], hit["seed"][:3], strict=True))
    why = (
        f"{n_sumo} SUMO / {n_geo} box collision events in {len(prop)} proposed runs"
        if len(prop)
        else "no completed proposed runs"
    )
    return _verdict(
        c,
        "0 in ~250",
        "collisions",
        float(max(n_sumo, n_geo)) if len(prop) else NAN,
        n_sumo == 0 and n_geo == 0,
        why,
        f"e.g. {where}",
    )


def _max_planning_time(
    c: paper.Claim, runs: pd.DataFrame, table: Mapping[Any, RunRuntime], figures: Sequence[Any]
) -> ClaimResult:
    """The max of proposed's plan() wall clock over all its cycles, the budget cycles left out where
    the traces tell; the 99th percentile beside it (over the cycles of the traces)."""
    use = planned(runs)
    p = pooled_over(table, use, "proposed")
    cycles = kept_cycles([f for f in figures if f.variant == "proposed" and f.cycle_runtimes_ms.size])
    mx = p.max_ms if p.runs else NAN
    p99 = (
        f", p99 {np.percentile(cycles, 99):.3g} ms over the {cycles.size} cycles of the traces"
        if cycles.size
        else ", p99 needs the traces"
    )
    why = (
        f"max plan() wall clock over {p.cycles} proposed cycles{p99}"
        if math.isfinite(mx)
        else "no proposed planning cycles"
    )
    r = _verdict(
        c,
        f"{c.claimed:g} ms",
        "ms",
        mx,
        mx <= c.claimed,
        why,
        f"{mx:.1f} ms > {c.claimed:g} ms (Python on a shared 2-core machine vs the paper's "
        "single-thread C++ on a 3.2 GHz Xeon)",
    )
    return dataclasses.replace(r, budget=p.budget_note())


def evaluate_claims(
    runs: pd.DataFrame, table1: PaperTable, table2: PaperTable, figures: Sequence[Any]
) -> tuple[ClaimResult, ...]:
    """Each claim of `runner.eval.paper.CLAIMS` against our figures of the same run folder.

    Reductions hold if ours >= claimed - CLAIM_TOLERANCE_PP (exceeding the claim counts as holding);
    equal comfort if both relative differences <= EQUAL_COMFORT_TOLERANCE_PCT; "slightly reduced
    acceleration" if ours is not above the baseline's; no collisions if the proposed runs have
    zero SUMO and zero geometric collision events; max planning time if the proposed runs' max
    plan() wall clock is <= 89.33 ms. Comparisons between variants use the tables' paired runs.

    Each runtime and comfort claim is judged twice: pooled (as the tables: cycles, or driven
    samples) and per run (the median over the pairs of the per-run ratio). Runtime figures leave
    out the cycles whose search hit the expansion budget where the traces tell which they are
    (runner.eval.runtimes); comfort figures keep them and say how many there are.
    """
    C = paper.CLAIMS_BY_KEY
    t1, t2 = table1, table2
    rt = run_runtimes(runs, figures)
    return (
        _runtime_claim(
            C["selection_runtime_cut"],
            runs,
            rt,
            "mean_ms",
            "proposed-h0",
            "passive",
            t1.variants,
            "mean runtime per cycle [ms]",
        ),
        _equal_comfort(C["selection_equal_comfort"], runs, t1, rt),
        _runtime_claim(
            C["heuristic_mean_runtime_cut"],
            runs,
            rt,
            "mean_ms",
            "proposed",
            "proposed-h0",
            t2.variants,
            "mean runtime per cycle [ms]",
        ),
        _runtime_claim(
            C["heuristic_max_runtime_cut"],
            runs,
            rt,
            "max_ms",
            "proposed",
            "proposed-h0",
            t2.variants,
            "max runtime per cycle [ms]",
        ),
        _same_optimum(C["heuristic_same_optimum"], figures),
        _fewer_nodes(C["heuristic_fewer_nodes"], runs),
        _comfort_claim(
            C["branching_jerk_cut"], runs, t2, rt, "jerk_sq_mean", "proposed", "baseline", "mean squared jerk"
        ),
        _accel_not_worse(C["branching_accel_not_worse"], runs, t2, rt),
        _no_collisions(C["no_collisions"], runs),
        _max_planning_time(C["max_planning_time"], runs, rt, figures),
    )
