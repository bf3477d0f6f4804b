"""`gbmp bench`: the planner alone on a fixed set of planning problems (no SUMO).

Every variant plans every problem once (after one untimed warm-up call per variant); problems are
the outer loop and variants the inner one, so paired figures share the machine's load. Runtime
is the wall clock of `plan()` (the project's definition); the planner's own `runtime_ms` goes to
the CSV as `planner_runtime_ms`, and the CPU time of the process during `plan()` as `cpu_ms` (on a
shared machine wall clock includes waiting for a core; CPU time does not).

Printed: per variant runtime mean / p95 / max [ms], nodes expanded mean / max, nodes generated
mean, fallbacks (and how many hit the search deadline), mean optimal cost; the same compactly per
category; the ratios of the paper (h_all vs h0, passive vs proposed) from this run; the issue's
goals (met / not met); and the optimality check: per problem, `proposed` (h_all) must return the
same cost as `proposed-h0` (relative tolerance 1e-9, plus 1e-12 absolute for costs near 0; both
fallback counts as equal). Exit code 1 if any cost differs or a planner raised, else 0.

The search deadline of every variant is raised to `DEFAULT_DEADLINE_MS` (so the benchmark
measures searches, not time-outs); `--deadline-ms` (if the CLI has it) or the environment variable
GBMP_BENCH_DEADLINE_MS override it, e.g. to bound the slow `passive` variant.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from planner.serialize import Problem, load_problems
from planner.types import Observation, Planner, PlanResult
from runner.bench.generate import DEFAULT_PATH
from sumo_scenarios.errors import InputError

__all__ = [
    "BenchRow",
    "DEFAULT_DEADLINE_MS",
    "GOALS",
    "cmd_bench",
    "compare_costs",
    "costs_match",
    "format_report",
    "run_bench",
    "write_csv",
]

DEFAULT_DEADLINE_MS = 10_000.0
DEADLINE_ENV = "GBMP_BENCH_DEADLINE_MS"
CSV_COLUMNS = (
    "problem",
    "category",
    "variant",
    "runtime_ms",
    "nodes_expanded",
    "nodes_generated",
    "cost",
    "fallback",
    "reason",
    "planner_runtime_ms",
    "cpu_ms",
)
RTOL, ATOL = 1e-9, 1e-12

# The goals: proposed mean / max runtime [ms], nodes(h_all)/nodes(h0), runtime passive/proposed.
GOALS = {"runtime_mean_ms": 10.0, "runtime_max_ms": 50.0, "nodes_ratio_h": 0.6, "passive_speedup": 8.0}

PlannerFactory = Callable[[str, Any], Planner]


@dataclass(frozen=True)
class BenchRow:
    problem: str
    category: str
    variant: str
    runtime_ms: float  # wall clock of plan()
    nodes_expanded: int
    nodes_generated: int
    cost: float
    fallback: bool
    reason: str
    planner_runtime_ms: float
    cpu_ms: float = math.nan  # CPU time of this process during plan(): robust to a shared machine

    @property
    def hit_deadline(self) -> bool:
        return self.fallback and "deadline" in self.reason

    @property
    def error(self) -> bool:
        return self.reason.startswith("error:")


# ---------------------------------------------------------------- running


def _default_factory() -> tuple[PlannerFactory, tuple[str, ...]]:
    from planner.variants import VARIANTS, make_planner

    return make_planner, tuple(VARIANTS)


def _params_with_deadline(deadline_ms: float | None, base: Any | None = None) -> Any:
    """`base` (PlannerParams, default the defaults; a `--params` file's [planner]) with the
    bench's deadline; None (the planners' own defaults) without either."""
    if deadline_ms is None:
        return base
    from planner.params import PlannerParams

    return replace(base if base is not None else PlannerParams(), deadline_ms=float(deadline_ms))


def _plan_once(planner: Planner, obs: Observation) -> tuple[float, float, PlanResult | None, str]:
    """(wall ms, CPU ms of this process, result or None, error text) of one plan() call."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        res = planner.plan(obs)
    except Exception as e:  # noqa: BLE001 - a planner bug becomes a reported row, not a lost run
        err = f"error: {type(e).__name__}: {e}"
        return (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3, None, err
    return (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3, res, ""


def run_bench(
    problems: Sequence[Problem],
    variants: Sequence[str],
    factory: PlannerFactory | None = None,
    params: Any = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[BenchRow]:
    """Plan every problem with every variant; one row per (problem, variant)."""
    if factory is None:
        factory, _ = _default_factory()
    planners = {v: factory(v, params) for v in variants}
    if problems:
        for p in planners.values():  # warm-up: imports, caches, JIT
            _plan_once(p, problems[0].observation)
    rows: list[BenchRow] = []
    for i, prob in enumerate(problems):
        for v, planner in planners.items():
            wall, cpu, res, err = _plan_once(planner, prob.observation)
            if res is None:
                rows.append(
                    BenchRow(prob.id, prob.category, v, wall, 0, 0, math.nan, True, err, math.nan, cpu)
                )
                continue
            rows.append(
                BenchRow(
                    problem=prob.id,
                    category=prob.category,
                    variant=v,
                    runtime_ms=wall,
                    nodes_expanded=int(res.nodes_expanded),
                    nodes_generated=int(res.nodes_generated),
                    cost=float(res.cost),
                    fallback=bool(res.fallback),
                    reason=str(res.reason),
                    planner_runtime_ms=float(res.runtime_ms),
                    cpu_ms=cpu,
                )
            )
        if progress is not None:
            progress(i + 1, len(problems))
    return rows


# ---------------------------------------------------------------- checks and figures


def costs_match(a: BenchRow, b: BenchRow, rtol: float = RTOL, atol: float = ATOL) -> bool:
    """Same optimal cost: both fallback, or both searched with finite costs within tolerance."""
    if a.fallback or b.fallback:
        return a.fallback and b.fallback and not (a.error or b.error)
    if not (math.isfinite(a.cost) and math.isfinite(b.cost)):
        return False
    return abs(a.cost - b.cost) <= atol + rtol * max(abs(a.cost), abs(b.cost))


def _by(rows: Sequence[BenchRow], variant: str) -> dict[str, BenchRow]:
    return {r.problem: r for r in rows if r.variant == variant}


def compare_costs(
    rows: Sequence[BenchRow], a: str = "proposed", b: str = "proposed-h0"
) -> list[tuple[BenchRow, BenchRow]]:
    """Pairs (row of a, row of b) whose costs differ, in problem order; [] if a or b did not run."""
    ra, rb = _by(rows, a), _by(rows, b)
    return [(ra[p], rb[p]) for p in ra if p in rb and not costs_match(ra[p], rb[p])]


def _stats(rows: Sequence[BenchRow]) -> dict[str, float]:
    rt = np.array([r.runtime_ms for r in rows], dtype=float)
    ne = np.array([r.nodes_expanded for r in rows], dtype=float)
    ng = np.array([r.nodes_generated for r in rows], dtype=float)
    costs = np.array([r.cost for r in rows if not r.fallback and math.isfinite(r.cost)], dtype=float)
    return {
        "n": len(rows),
        "runtime_mean_ms": float(rt.mean()) if len(rt) else math.nan,
        "runtime_p95_ms": float(np.percentile(rt, 95)) if len(rt) else math.nan,
        "runtime_max_ms": float(rt.max()) if len(rt) else math.nan,
        "cpu_mean_ms": float(np.mean([r.cpu_ms for r in rows])) if rows else math.nan,
        "cpu_max_ms": float(np.max([r.cpu_ms for r in rows])) if rows else math.nan,
        "nodes_expanded_mean": float(ne.mean()) if len(ne) else math.nan,
        "nodes_expanded_max": float(ne.max()) if len(ne) else math.nan,
        "nodes_generated_mean": float(ng.mean()) if len(ng) else math.nan,
        "fallbacks": sum(r.fallback for r in rows),
        "deadline": sum(r.hit_deadline for r in rows),
        "errors": sum(r.error for r in rows),
        "cost_mean": float(costs.mean()) if len(costs) else math.nan,
    }


def _ratios(rows: Sequence[BenchRow], num: str, den: str, field: str) -> tuple[float, float, int]:
    """(mean of per-problem ratios, ratio of means, pairs) of `field`, num over den, same problems."""
    a, b = _by(rows, num), _by(rows, den)
    pairs = [(float(getattr(a[p], field)), float(getattr(b[p], field))) for p in a if p in b]
    if not pairs:
        return math.nan, math.nan, 0
    x, y = np.array(pairs).T
    ok = y > 0
    per = float(np.mean(x[ok] / y[ok])) if ok.any() else math.nan
    mean_ratio = float(x.mean() / y.mean()) if y.mean() > 0 else math.nan
    return per, mean_ratio, len(pairs)


def _f(v: float, nd: int = 2) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "-"
    return f"{v:.{nd}f}"


def _table(header: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in body)) if body else len(h) for i, h in enumerate(header)]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(
            c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(cells, widths, strict=True))
        )

    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in body])


def format_report(rows: Sequence[BenchRow], variants: Sequence[str], deadline_ms: float | None = None) -> str:
    n_prob = len({r.problem for r in rows})
    out = [
        f"{n_prob} problems x {len(variants)} variants"
        + (f", search deadline {deadline_ms:g} ms" if deadline_ms is not None else ""),
        "",
    ]
    out += _variant_lines(rows, variants)
    out += _category_lines(rows, variants)
    ratio_lines, ratio = _ratio_lines(rows)
    out += ratio_lines
    out.append(_goals_line(rows, variants, ratio))
    for v in variants:
        out += _note_lines(rows, v)
    return "\n".join(out)


_VARIANT_HEAD = (
    "variant",
    "n",
    "rt_mean",
    "rt_p95",
    "rt_max",
    "cpu_mean",
    "cpu_max",
    "exp_mean",
    "exp_max",
    "gen_mean",
    "fallb",
    "deadl",
    "cost_mean",
)


def _variant_lines(rows: Sequence[BenchRow], variants: Sequence[str]) -> list[str]:
    """The per-variant table of format_report, a blank line after it."""
    body = []
    for v in variants:
        s = _stats([r for r in rows if r.variant == v])
        body.append(
            [
                v,
                str(s["n"]),
                _f(s["runtime_mean_ms"]),
                _f(s["runtime_p95_ms"]),
                _f(s["runtime_max_ms"]),
                _f(s["cpu_mean_ms"]),
                _f(s["cpu_max_ms"]),
                _f(s["nodes_expanded_mean"], 1),
                _f(s["nodes_expanded_max"], 0),
                _f(s["nodes_generated_mean"], 1),
                str(s["fallbacks"]),
                str(s["deadline"]),
                _f(s["cost_mean"], 3),
            ]
        )
    return [
        "per variant (rt = wall clock of plan() [ms]; cpu = CPU time of the process during plan() [ms], "
        "less sensitive to a shared machine; exp/gen = nodes expanded/generated)",
        _table(_VARIANT_HEAD, body),
        "",
    ]


def _category_lines(rows: Sequence[BenchRow], variants: Sequence[str]) -> list[str]:
    """The per-category table of format_report, a blank line after it."""
    cats = list(dict.fromkeys(r.category for r in rows))
    head = ["category", "n"]
    for v in variants:
        head += [f"{v} rt", "max", "exp", "fb"]
    body = []
    for c in cats:
        cell = [c, str(len({r.problem for r in rows if r.category == c}))]
        for v in variants:
            s = _stats([r for r in rows if r.variant == v and r.category == c])
            cell += [
                _f(s["runtime_mean_ms"], 1),
                _f(s["runtime_max_ms"], 0),
                _f(s["nodes_expanded_mean"], 0),
                str(s["fallbacks"]),
            ]
        body.append(cell)
    return [
        "per category (per variant: runtime mean and max [ms], nodes expanded mean, fallbacks)",
        _table(head, body),
        "",
    ]


# (label, numerator variant, denominator variant, BenchRow field) of the report's ratio lines
_RATIOS = (
    ("nodes expanded proposed/proposed-h0", "proposed", "proposed-h0", "nodes_expanded"),
    ("runtime proposed/proposed-h0", "proposed", "proposed-h0", "runtime_ms"),
    ("cpu time proposed/proposed-h0", "proposed", "proposed-h0", "cpu_ms"),
    ("nodes expanded passive/proposed", "passive", "proposed", "nodes_expanded"),
    ("runtime passive/proposed", "passive", "proposed", "runtime_ms"),
    ("cpu time passive/proposed", "passive", "proposed", "cpu_ms"),
    ("nodes expanded passive/proposed-h0", "passive", "proposed-h0", "nodes_expanded"),
    ("runtime passive/proposed-h0", "passive", "proposed-h0", "runtime_ms"),
    ("runtime baseline/proposed", "baseline", "proposed", "runtime_ms"),
)


def _ratio_lines(rows: Sequence[BenchRow]) -> tuple[list[str], dict[tuple[str, str, str], float]]:
    """The ratio lines of format_report (a blank line after them) and every ratio of means by
    (numerator, denominator, field), the goals' input."""
    out = ["ratios (same run, same problems; 'per-problem' = mean of per-problem ratios)"]
    ratio = {}
    for label, a, b, fld in _RATIOS:
        per, of_means, n = _ratios(rows, a, b, fld)
        ratio[(a, b, fld)] = of_means
        if n:
            out.append(
                f"  {label:38s} ratio of means {_f(of_means, 3):>8s}   per-problem {_f(per, 3):>8s}   (n={n})"
            )
    out.append("")
    return out, ratio


def _goal(ok: bool | None) -> str:
    return "n/a" if ok is None else ("met" if ok else "NOT met")


def _goals_line(
    rows: Sequence[BenchRow], variants: Sequence[str], ratio: dict[tuple[str, str, str], float]
) -> str:
    """The issue's goals (GOALS), each met, NOT met or n/a."""
    sp = _stats([r for r in rows if r.variant == "proposed"]) if "proposed" in variants else None
    nh = ratio.get(("proposed", "proposed-h0", "nodes_expanded"), math.nan)
    pp = ratio.get(("passive", "proposed", "runtime_ms"), math.nan)
    g = [
        f"proposed mean <= {GOALS['runtime_mean_ms']:g} ms: "
        + (
            _goal(sp["runtime_mean_ms"] <= GOALS["runtime_mean_ms"]) + f" ({_f(sp['runtime_mean_ms'])})"
            if sp
            else "n/a"
        ),
        f"max <= {GOALS['runtime_max_ms']:g} ms: "
        + (
            _goal(sp["runtime_max_ms"] <= GOALS["runtime_max_ms"]) + f" ({_f(sp['runtime_max_ms'])})"
            if sp
            else "n/a"
        ),
        f"nodes h_all <= {GOALS['nodes_ratio_h']:g} x h0: "
        + (_goal(nh <= GOALS["nodes_ratio_h"]) + f" ({_f(nh, 3)})" if not math.isnan(nh) else "n/a"),
        f"passive >= {GOALS['passive_speedup']:g} x proposed (runtime): "
        + (_goal(pp >= GOALS["passive_speedup"]) + f" ({_f(pp, 2)})" if not math.isnan(pp) else "n/a"),
    ]
    return "goals: " + "; ".join(g)


def _note_lines(rows: Sequence[BenchRow], v: str) -> list[str]:
    """Variant v's deadline hits, other fallbacks and errors (the first few of each)."""
    out = []
    hit = [r.problem for r in rows if r.variant == v and r.hit_deadline]
    if hit:
        out.append(
            f"note: {v} hit the planner's deadline on {len(hit)} problem(s): {', '.join(hit[:10])}"
            + (" ..." if len(hit) > 10 else "")
            + " (their runtime is the deadline, not a search)"
        )
    other = [r for r in rows if r.variant == v and r.fallback and not r.hit_deadline and not r.error]
    if other:
        out.append(
            f"note: {v} fell back on {len(other)} other problem(s): "
            + ", ".join(f"{r.problem} ({r.reason or 'fallback'})" for r in other[:10])
            + (" ..." if len(other) > 10 else "")
        )
    errs = [r for r in rows if r.variant == v and r.error]
    for r in errs[:5]:
        out.append(f"ERROR: {v} raised on {r.problem}: {r.reason[7:]}")
    if len(errs) > 5:
        out.append(f"ERROR: {v} raised on {len(errs)} problems in all")
    return out


def write_csv(path: str | Path, rows: Sequence[BenchRow]) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for r in rows:
            w.writerow(
                [
                    r.problem,
                    r.category,
                    r.variant,
                    f"{r.runtime_ms:.4f}",
                    r.nodes_expanded,
                    r.nodes_generated,
                    repr(r.cost),
                    int(r.fallback),
                    r.reason,
                    f"{r.planner_runtime_ms:.4f}",
                    f"{r.cpu_ms:.4f}",
                ]
            )


# ---------------------------------------------------------------- CLI


def _parse_variants(text: str | None, known: Sequence[str]) -> list[str]:
    if text is None:
        return list(known)
    names = [v.strip() for v in text.split(",") if v.strip()]
    if not names:
        raise InputError(None, "--variants", f"expected a comma-separated list of {', '.join(known)}")
    bad = [v for v in names if v not in known]
    if bad:
        raise InputError(
            None, "--variants", f"unknown variant(s) {', '.join(bad)}; expected some of {', '.join(known)}"
        )
    return list(dict.fromkeys(names))


def _deadline(args: argparse.Namespace) -> float:
    v = getattr(args, "deadline_ms", None)
    key = "--deadline-ms"
    if v is None and os.environ.get(DEADLINE_ENV):
        v, key = os.environ[DEADLINE_ENV], DEADLINE_ENV
    if v is None:
        return DEFAULT_DEADLINE_MS
    try:
        d = float(v)
    except ValueError:
        d = math.nan
    if not (d > 0):
        raise InputError(None, key, f"expected a positive number of milliseconds, got {v!r}")
    return d


def _progress(i: int, n: int) -> None:
    step = max(1, n // 10)
    if i % step == 0 or i == n:
        print(f"  {i}/{n} problems", file=sys.stderr, flush=True)


def cmd_bench(args: argparse.Namespace) -> int:
    factory, known = _default_factory()
    variants = _parse_variants(getattr(args, "variants", None), known)
    path = Path(args.problems) if getattr(args, "problems", None) else DEFAULT_PATH
    problems = load_problems(path)
    limit = getattr(args, "limit", None)
    if limit is not None:
        if limit < 1:
            raise InputError(None, "--limit", f"expected a positive number of problems, got {limit}")
        problems = problems[:limit]
    if not problems:
        raise InputError(path, None, "expected at least one problem")
    deadline = _deadline(args)
    base = None
    if getattr(args, "params", None):
        from runner.sim.params_file import load_params_file

        base = load_params_file(args.params).planner  # the bench's deadline still applies
    print(
        f"gbmp bench: {len(problems)} problems from {path}, variants {', '.join(variants)}", file=sys.stderr
    )
    t0 = time.perf_counter()
    rows = run_bench(problems, variants, factory, _params_with_deadline(deadline, base), progress=_progress)
    print(format_report(rows, variants, deadline))
    print(f"wall time {time.perf_counter() - t0:.1f} s")
    if getattr(args, "csv", None):
        write_csv(args.csv, rows)
        print(f"per-problem rows written to {args.csv}")
    status = 0
    if "proposed" in variants and "proposed-h0" in variants:
        bad = compare_costs(rows)
        n = len({r.problem for r in rows})
        if bad:
            status = 1
            print(
                "OPTIMALITY CHECK FAILED: proposed (h_all) and proposed-h0 differ in cost on "
                f"{len(bad)} of {n} problems:"
            )
            for a, b in bad:
                print(
                    f"  {a.problem}: proposed {a.cost!r} ({a.reason or 'searched'}), "
                    f"proposed-h0 {b.cost!r} ({b.reason or 'searched'})"
                )
        else:
            print(
                f"optimality check: proposed (h_all) and proposed-h0 have the same cost on all {n} problems "
                f"(rtol {RTOL:g})"
            )
    if any(r.error for r in rows):
        status = 1
        print("a planner raised an exception (see ERROR lines above)")
    return status
