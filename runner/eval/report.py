"""`gbmp report RUN_DIR`: the paper's tables, closed-loop checks, claims and plots of a batch run.

Reads `RUN_DIR/runs.csv` and, where present, `RUN_DIR/steps/<scenario>__<seed>__<variant>.parquet`
(or the .csv of earlier versions).
Writes `RUN_DIR/summary.csv` (runner.eval.metrics.summarize_runs plus the columns of
`EXTRA_SUMMARY_COLUMNS`), `RUN_DIR/report.md` and `RUN_DIR/plots/*.png`; prints the tables.

How the figures are formed:
- Tables 1 and 2 are computed over the (scenario, seed) pairs for which every variant of the
  table has a run with planning cycles (status ok or collision, plans > 0), so each variant is
  averaged over the same situations; aggregation is summarize_runs' (runtime mean over all
  planning cycles, max over runs, squared jerk/acceleration weighted by sim_time_s).
- runtime_p95_ms in summary.csv is the 95th percentile of all planning cycles of the group
  pooled from the traces; without traces, the plans-weighted mean of the per-run p95.
- Checks (runner.eval.checks) run on each trace; pass_<check> is the share of traces passing.
- Tables and claims: runner.eval.claims (`compute_table`, `evaluate_claims`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pandas as pd

from runner.eval import paper
from runner.eval.checks import (
    AT_FAULT_CLASSES,
    MIN_PROGRESS_RATIO,
    CollisionEvent,
    TraceChecks,
    check_trace,
    collision_events,
    progress_ratios,
    summarize_checks,
)
from runner.eval.claims import (
    STATE_COLUMNS,
    ClaimResult,
    PaperTable,
    compute_table,
    evaluate_claims,
)
from runner.eval.markdown import fmt, md_table
from runner.eval.metrics import RUNS_COLUMNS, summarize_runs
from runner.eval.peer_table import cls_md, peer_md
from runner.eval.perrun import stand_rows
from runner.eval.runtimes import cycle_rows
from runner.eval.score import with_cls
from runner.eval.sections import apart_md, claims_md, comfort_md, runtime_md, stand_md
from runner.eval.store import fill_cls
from runner.eval.suites import SuitePart, split_suites
from runner.eval.traces import find_trace, read_trace
from sumo_scenarios.errors import InputError

NAN = float("nan")

REQUIRED_RUNS_COLUMNS: tuple[str, ...] = RUNS_COLUMNS[: RUNS_COLUMNS.index("wall_s") + 1]
_TEXT_COLUMNS = ("scenario", "category", "variant", "status", "reason", "scenario_name", "suite")
_BOOL_COLUMNS = ("goal_reached",)

EXTRA_SUMMARY_COLUMNS: tuple[str, ...] = (
    "runtime_p95_ms",
    "n_traces",
    "fallback_share",
    "pass_accel_lon",
    "pass_accel_lat",
    "pass_jerk_lon",
    "pass_yaw_rate",
    "pass_ttc",
    "pass_comfort",
    *(f"fault_{c}" for c in AT_FAULT_CLASSES),
    "progress_ratio_vs_sumo",
    "pass_progress",
    # SUMO's ssm device beside our min_ttc_s (runner.sim.ssm): extremes over the group's runs
    "ssm_min_ttc_s",
    "ssm_max_drac_mps2",
    "ssm_min_pet_s",
    # standing beside SUMO's driver on the same (scenario, seed) pairs (runner.eval.perrun.stand_rows)
    "stand_pairs",
    "sumo_stand_s_mean",
    "stand_excess_share",
)

MAX_LISTED_EVENTS = 30  # collision events listed one by one in report.md
OPTIMUM_VARIANTS = ("proposed", "proposed-h0")  # h_all vs h0: same optimal cost expected


# ---------------------------------------------------------------- loading


def load_runs(run_dir: Path) -> pd.DataFrame:
    """runs.csv as a DataFrame (numbers as float, goal_reached as bool); InputError if unusable."""
    path = Path(run_dir) / "runs.csv"
    if not path.is_file():
        raise InputError(path, None, "a runs.csv written by `gbmp batch` or `gbmp run` (file not found)")
    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise InputError(path, None, f"a CSV file with the runs.csv header ({type(e).__name__}: {e})") from e
    for col in REQUIRED_RUNS_COLUMNS:
        if col not in df.columns:
            raise InputError(path, col, f"column {col!r} (runs.csv needs {', '.join(REQUIRED_RUNS_COLUMNS)})")
    for col in df.columns:
        if col in _TEXT_COLUMNS:
            continue
        raw = df[col].str.strip()
        if col in _BOOL_COLUMNS:
            low = raw.str.lower()
            bad = ~low.isin(("true", "false", "1", "0", "1.0", "0.0", ""))
            if bad.any():
                raise InputError(
                    path, col, f"True/False, got {raw[bad].iloc[0]!r} in data row {int(bad.idxmax()) + 1}"
                )
            df[col] = low.isin(("true", "1", "1.0"))
            continue
        num = pd.to_numeric(raw.replace("", np.nan), errors="coerce")
        bad = num.isna() & (raw != "") & ~raw.str.lower().isin(("nan", "inf", "-inf"))
        if bad.any():
            if col in REQUIRED_RUNS_COLUMNS:
                raise InputError(
                    path, col, f"a number, got {raw[bad].iloc[0]!r} in data row {int(bad.idxmax()) + 1}"
                )
            continue  # an unknown extra text column: keep as text
        df[col] = num.astype(float)
    if df["seed"].isna().any():
        raise InputError(path, "seed", "an integer seed in every row")
    df["seed"] = df["seed"].astype(int)
    return df


def trace_path(run_dir: Path, scenario: str, seed: int, variant: str) -> Path:
    """The run's trace: parquet, else an older CSV one (runner.eval.traces.find_trace)."""
    return find_trace(run_dir, scenario, seed, variant)


def load_trace(path: Path) -> pd.DataFrame | None:
    """A step trace (parquet or CSV), or None if missing/unreadable (a report never fails on one
    bad trace)."""
    return read_trace(path)


# ---------------------------------------------------------------- per-trace figures


@dataclass(frozen=True)
class TraceFigures:
    """What the report needs from one trace."""

    scenario: str
    seed: int
    variant: str
    category: str
    checks: TraceChecks
    fault_counts: Mapping[str, int]
    cycle_runtimes_ms: np.ndarray = field(repr=False)
    first_plan_cost: float
    cost_terms: Mapping[str, float]  # mean over planning cycles of each cost-term column
    # rows x (x, y, v, plan_cost; cost NaN where no cycle ran): only for OPTIMUM_VARIANTS, else None
    states: np.ndarray | None = field(default=None, repr=False)
    events: tuple[CollisionEvent, ...] = ()
    # per entry of cycle_runtimes_ms: did the search hit the expansion budget (fallback_reason
    # "budget"); None for traces without fallback_reason (earlier versions)
    cycle_budget: np.ndarray | None = field(default=None, repr=False)


def cost_term_columns(steps: pd.DataFrame) -> tuple[str, ...]:
    """Per-cycle cost-term columns: `cost_<term>` (besides the optimal total `plan_cost`)."""
    return tuple(c for c in steps.columns if c.startswith("cost_") and c not in ("cost_mean",))


def trace_figures(steps: pd.DataFrame, scenario: str, seed: int, variant: str, category: str) -> TraceFigures:
    planned = (
        pd.to_numeric(steps.get("planned", pd.Series(0, index=steps.index)), errors="coerce").fillna(0) > 0.5
    )
    rt = pd.to_numeric(steps.get("plan_runtime_ms", pd.Series(np.nan, index=steps.index)), errors="coerce")
    rt = rt[planned].to_numpy(dtype=float)
    budget = None
    if "fallback_reason" in steps.columns:
        budget = (steps["fallback_reason"][planned].astype(str).to_numpy() == "budget")[np.isfinite(rt)]
    cost = pd.to_numeric(steps.get("plan_cost", pd.Series(np.nan, index=steps.index)), errors="coerce")[
        planned
    ]
    cost = cost[np.isfinite(cost)]
    terms = {}
    for c in cost_term_columns(steps):
        x = pd.to_numeric(steps[c], errors="coerce")[planned]
        x = x[np.isfinite(x)]
        if len(x):
            terms[c[len("cost_") :]] = float(x.mean())
    faults = dict.fromkeys(AT_FAULT_CLASSES, 0)
    events = collision_events(steps)
    for ev in events:
        faults[ev.at_fault] += 1
    states = None
    if variant in OPTIMUM_VARIANTS:
        cols = [
            pd.to_numeric(steps.get(k, pd.Series(np.nan, index=steps.index)), errors="coerce")
            for k in (*STATE_COLUMNS, "plan_cost")
        ]
        cols[-1] = cols[-1].where(planned)
        states = np.column_stack([c.to_numpy(dtype=float) for c in cols])
    return TraceFigures(
        scenario,
        int(seed),
        variant,
        category,
        check_trace(steps),
        MappingProxyType(faults),
        rt[np.isfinite(rt)],
        float(cost.iloc[0]) if len(cost) else NAN,
        MappingProxyType(terms),
        states,
        events,
        budget,
    )


# ---------------------------------------------------------------- summary


def _extra_summary_row(
    g_runs: pd.DataFrame, figs: Sequence[TraceFigures], ratios: Mapping[tuple[str, int, str], float]
) -> dict[str, float]:
    rts = [f.cycle_runtimes_ms for f in figs if f.cycle_runtimes_ms.size]
    if rts:
        p95 = float(np.percentile(np.concatenate(rts), 95))
    else:
        v = pd.to_numeric(g_runs["runtime_p95_ms"], errors="coerce").to_numpy(dtype=float)
        w = pd.to_numeric(g_runs["plans"], errors="coerce").to_numpy(dtype=float)
        ok = np.isfinite(v) & np.isfinite(w) & (w > 0)
        p95 = float(np.sum(v[ok] * w[ok]) / np.sum(w[ok])) if ok.any() else NAN
    row: dict[str, float] = {"runtime_p95_ms": p95, "n_traces": float(len(figs))}
    row.update(summarize_checks([f.checks for f in figs]))
    for cls in AT_FAULT_CLASSES:
        row[f"fault_{cls}"] = float(sum(f.fault_counts[cls] for f in figs))
    r = np.array(
        [
            ratios.get((s, int(sd), v), NAN)
            for s, sd, v in zip(g_runs["scenario"], g_runs["seed"], g_runs["variant"], strict=True)
        ],
        dtype=float,
    )
    r = r[np.isfinite(r)]
    row["progress_ratio_vs_sumo"] = float(np.mean(r)) if r.size else NAN
    row["pass_progress"] = float(np.mean(r >= MIN_PROGRESS_RATIO)) if r.size else NAN
    plans = float(pd.to_numeric(g_runs["plans"], errors="coerce").fillna(0).sum())
    fb = float(pd.to_numeric(g_runs["fallbacks"], errors="coerce").fillna(0).sum())
    row["fallback_share"] = fb / plans if plans > 0 else NAN
    for col, pick in (("ssm_min_ttc_s", np.min), ("ssm_max_drac_mps2", np.max), ("ssm_min_pet_s", np.min)):
        x = pd.to_numeric(g_runs.get(col, pd.Series(dtype=float)), errors="coerce").to_numpy(dtype=float)
        x = x[np.isfinite(x)]  # runs.csv of earlier versions have no ssm columns
        row[col] = float(pick(x)) if x.size else NAN
    return row


def build_summary(runs: pd.DataFrame, figures: Sequence[TraceFigures]) -> pd.DataFrame:
    """summary.csv: runner.eval.metrics.summarize_runs, then EXTRA_SUMMARY_COLUMNS."""
    base = summarize_runs(runs)
    ratios = {(p.scenario, p.seed, p.variant): p.ratio for p in progress_ratios(runs)}
    stand = {(str(r["category"]), str(r["variant"])): r for r in stand_rows(runs)}
    extra = []
    for variant, category in zip(base["variant"], base["category"], strict=True):
        g = runs[runs["variant"] == variant]
        figs = [f for f in figures if f.variant == variant]
        if category != "all":
            g = g[g["category"].astype(str) == category]
            figs = [f for f in figs if f.category == category]
        row = _extra_summary_row(g, figs, ratios)
        st = stand.get((str(category), str(variant)), {})
        row.update(
            stand_pairs=float(st.get("pairs", NAN)),  # type: ignore[arg-type]
            sumo_stand_s_mean=float(st.get("sumo_stand_mean", NAN)),  # type: ignore[arg-type]
            stand_excess_share=float(st.get("share_excess", NAN)),  # type: ignore[arg-type]
        )
        extra.append(row)
    ext = pd.DataFrame(extra, columns=list(EXTRA_SUMMARY_COLUMNS), index=base.index)
    return pd.concat([base, ext], axis=1)


# ---------------------------------------------------------------- the report


@dataclass(frozen=True)
class Report:
    run_dir: Path
    runs: pd.DataFrame = field(repr=False)
    summary: pd.DataFrame = field(repr=False)
    table1: PaperTable
    table2: PaperTable
    claims: tuple[ClaimResult, ...]
    figures: tuple[TraceFigures, ...] = field(repr=False)
    cost_terms: pd.DataFrame = field(repr=False)  # variant x term mean; empty if no cost-term columns
    markdown: str = field(repr=False)
    # the main part's suite names ("" for rows naming none) and the suites reported apart
    # (runner.eval.suites); `runs` and everything above are the main part's
    suites: tuple[str, ...] = ()
    apart: tuple[SuitePart, ...] = field(default=(), repr=False)

    @property
    def all_runs(self) -> pd.DataFrame:
        """Every row of runs.csv, the suites reported apart included."""
        return pd.concat([self.runs, *(p.runs for p in self.apart)]) if self.apart else self.runs

    def claim(self, key: str) -> ClaimResult:
        return next(c for c in self.claims if c.key == key)

    def cycle_runtimes(self) -> dict[str, np.ndarray]:
        """Per-cycle plan() wall clock [ms] pooled per variant from the traces."""
        out: dict[str, list[np.ndarray]] = {}
        for f in self.figures:
            out.setdefault(f.variant, []).append(f.cycle_runtimes_ms)
        return {v: np.concatenate(x) if x else np.zeros(0) for v, x in out.items()}


def _cost_terms(figures: Sequence[TraceFigures]) -> pd.DataFrame:
    rows = [{"variant": f.variant, **f.cost_terms} for f in figures if f.cost_terms]
    if not rows:
        return pd.DataFrame()
    return pd.DataFrame(rows).groupby("variant", sort=True).mean()


def build_report(run_dir: str | Path) -> Report:
    """Everything `gbmp report` writes, computed from RUN_DIR's CSV files (writes nothing)."""
    run_dir = Path(run_dir)
    main, apart = split_suites(with_cls(load_runs(run_dir)))
    runs = main.runs
    figures = []
    for s, sd, v, cat, _st in zip(
        runs["scenario"], runs["seed"], runs["variant"], runs["category"], runs["status"], strict=True
    ):
        steps = load_trace(trace_path(run_dir, s, sd, v))
        if steps is not None and len(steps):
            figures.append(trace_figures(steps, str(s), int(sd), str(v), str(cat)))
    t1 = compute_table(runs, "Table 1: action selection (no heuristic)", paper.TABLE1_VARIANTS, paper.TABLE1)
    t2 = compute_table(runs, "Table 2: heuristics and branching", paper.TABLE2_VARIANTS, paper.TABLE2)
    claims = evaluate_claims(runs, t1, t2, figures)
    summary = build_summary(runs, figures)
    cost_terms = _cost_terms(figures)
    rep = Report(run_dir, runs, summary, t1, t2, claims, tuple(figures), cost_terms, "", main.suites, apart)
    return dataclasses.replace(rep, markdown=render_markdown(rep))


# ---------------------------------------------------------------- markdown


def _table_md(t: PaperTable) -> str:
    headers = ["metric"] + [f"{v} (ours)" for v in t.variants] + [f"{v} (paper)" for v in t.variants]
    rows = [
        [f"{r.label} [{r.unit}]"]
        + [fmt(r.ours[v], 4) for v in t.variants]
        + [f"{r.paper[v]:g}" for v in t.variants]
        for r in t.rows
    ]
    note = f"N = {t.n_pairs} (scenario, seed) pairs run by all of {', '.join(t.variants)}"
    if t.missing:
        note += f"; not in this run: {', '.join(t.missing)}"
    if t.n_pairs:
        note += (
            f"; {int(t.budget_cycles)} cycles in {t.budget_runs} of these runs hit the expansion budget "
            "(in these figures; the claims leave them out of runtimes where the traces tell)"
            if math.isfinite(t.budget_cycles)
            else "; budget hits not recorded (runs.csv of an earlier version)"
        )
    return f"### {t.title}\n\n{md_table(headers, rows)}\n\n{note}.\n"


def render_markdown(rep: Report) -> str:
    runs = rep.runs
    parts = [f"# Report: {rep.run_dir}\n", *([line] if (line := _suites_line(rep)) else [])]
    parts.append(_runs_md(rep))
    parts.append("## The paper's tables, ours beside the paper's\n")
    parts.append(_table_md(rep.table1))
    parts.append(_table_md(rep.table2))
    parts.append(
        "Runtime is the wall clock of plan() per planning cycle (mean over all cycles, max over runs); "
        "squared jerk and acceleration are means over the driven samples (runs weighted by sim time). "
        "The paper's runtimes are single-thread C++ on a 3.2 GHz Xeon; ours are Python.\n"
    )
    parts.append(claims_md(rep.claims))
    for section in (peer_md(runs, rep.figures), cls_md(runs)):
        if section:
            parts.append(section)
    for section in (runtime_md(cycle_rows(runs, rep.figures)), comfort_md(runs), stand_md(runs)):
        if section:
            parts.append(section)
    parts += _category_md(rep.summary)
    parts += _at_fault_md(rep)
    parts.append(_cost_terms_md(rep.cost_terms))
    parts += [apart_md(p) for p in rep.apart]
    return "\n".join(parts) + "\n"


def _runs_md(rep: Report) -> str:
    """Runs per variant by status, and how many have a trace."""
    n_rows = []
    for v, g in rep.runs.groupby("variant", sort=True):
        st = g["status"].value_counts()
        n_traces = sum(1 for f in rep.figures if f.variant == v)
        n_rows.append(
            [v, len(g), *(int(st.get(s, 0)) for s in ("ok", "collision", "timeout", "error")), n_traces]
        )
    return (
        "## Runs per variant\n\n"
        + md_table(["variant", "runs", "ok", "collision", "timeout", "error", "traces"], n_rows)
        + "\n"
    )


# summary.csv columns of the per-category table, after category, variant and n_runs
_CATEGORY_COLUMNS = (
    "collisions",
    "collisions_geometric",
    "goal_rate",
    "fallbacks",
    "fallback_share",
    "min_ttc_s",
    "ssm_min_ttc_s",
    "ssm_max_drac_mps2",
    "ssm_min_pet_s",
    "pass_accel_lon",
    "pass_accel_lat",
    "pass_jerk_lon",
    "pass_yaw_rate",
    "pass_ttc",
    "pass_comfort",
    "progress_ratio_vs_sumo",
)


def _category_md(summ: pd.DataFrame) -> list[str]:
    """The per-category section and the notes on its TTC and checks columns (three parts)."""
    cat = summ[summ["category"] != "all"].sort_values(["category", "variant"], kind="stable")
    table = "## Per category\n\n" + md_table(
        [
            "category",
            "variant",
            "runs",
            "SUMO coll.",
            "box coll.",
            "goal rate",
            "fallbacks",
            "fallback share",
            "min TTC [s]",
            "SUMO ssm min TTC [s]",
            "SUMO ssm max DRAC [m/s²]",
            "SUMO ssm min PET [s]",
            "pass a_lon",
            "pass a_lat",
            "pass jerk",
            "pass yaw",
            "pass TTC",
            "pass comfort",
            "progress/sumo",
        ],
        [
            [r["category"], r["variant"], r["n_runs"], *(r[c] for c in _CATEGORY_COLUMNS)]
            for _, r in cat.iterrows()
        ],
    )
    return [
        table,
        "\nmin TTC is ours (every closing leader in the ego's lane); the ssm columns are SUMO's ssm device "
        "on the ego (runner/sim/ssm.py: conflicts with TTC < 10 s, DRAC > 0.5 m/s² or PET < 5 s, '-' where "
        "none). The device follows lanes and junction foes: lateral conflicts with vehicles on neighbouring "
        "lanes (side-swipes, cut-ins before SUMO maps the ego onto the lane) are not among them.\n",
        "\nChecks (runner/eval/checks.py): nuPlan comfort bounds on Savitzky-Golay-filtered signals "
        "(0.7 s window, order 2); pass rate = share of traces with no violating sample.\n",
    ]


def _at_fault_md(rep: Report) -> list[str]:
    """Collisions by at-fault class and the collision events (two parts), none without any."""
    fault_cols = [f"fault_{c}" for c in AT_FAULT_CLASSES]
    allv = rep.summary[rep.summary["category"] == "all"]
    if not (len(allv) and allv[fault_cols].fillna(0).to_numpy().sum() > 0):
        return []
    parts = []
    parts.append(
        "## Collisions by at-fault class\n\n"
        + md_table(
            ["variant", *AT_FAULT_CLASSES],
            [[r["variant"], *(int(r[c]) for c in fault_cols)] for _, r in allv.iterrows()],
        )
        + "\n"
    )
    evs = [(f, e) for f in rep.figures for e in f.events]
    parts.append(
        md_table(
            ["scenario", "seed", "variant", "t [s]", "detected by", "at fault", "basis", "why"],
            [
                [f.scenario, f.seed, f.variant, e.t_s, e.source, e.at_fault, e.basis, e.why]
                for f, e in evs[:MAX_LISTED_EVENTS]
            ],
        )
        + (f"\n\n({len(evs) - MAX_LISTED_EVENTS} more not listed)" if len(evs) > MAX_LISTED_EVENTS else "")
        + "\n\nRules (runner/eval/checks.py classify_collision, first match): ego speed < 0.1 m/s -> "
        "ego_hit_while_stopped; other ahead in ego's heading and ego closing -> ego_rear_ends; ego "
        "moving laterally (|dd/dt| >= 0.2 m/s over the last 1 s) towards it -> ego_cuts_in; else other. "
        "Without the other vehicle's state in the trace (basis ego_trace_only), a closing leader "
        "(finite TTC) just before stands for 'other ahead'.\n"
    )
    return parts


def _cost_terms_md(ct: pd.DataFrame) -> str:
    """The mean cost terms per variant, or why there are none."""
    if ct.empty:
        return "## Cost terms\n\nThe traces have no cost-term columns (cost_<term>); not broken down.\n"
    return (
        "## Cost terms (mean per planning cycle of the optimal plan)\n\n"
        + md_table(["variant", *ct.columns], [[v, *ct.loc[v].tolist()] for v in ct.index])
        + "\n"
    )


def _suites_line(rep: Report) -> str:
    named = [s for s in rep.suites if s]
    if not named and not rep.apart:
        return ""
    line = f"Suite: {', '.join(named) or '(none named)'} ({len(rep.runs)} runs)"
    if "" in rep.suites and named:
        line += ", with the rows that name no suite"
    if rep.apart:
        line += "; reported apart at the end: " + ", ".join(
            f"{p.title} ({len(p.runs)} runs)" for p in rep.apart
        )
    return line + ".\n"


def write_report(rep: Report) -> dict[str, Path]:
    """runs.csv's cls (runner.eval.store.fill_cls), summary.csv and report.md into the run folder."""
    fill_cls(rep.run_dir / "runs.csv")
    out = {"summary": rep.run_dir / "summary.csv", "report": rep.run_dir / "report.md"}
    rep.summary.to_csv(out["summary"], index=False)
    out["report"].write_text(rep.markdown)
    return out
