"""report.md's planners side by side (every label in runs.csv, whatever planner made it) and
the closed-loop score per label and category (runner.eval.score; docs/design/closed-loop-score.md).

The rows are the runs.csv `variant` labels, sorted, SUMO's driver last: no planner's name is
written here. Pooling as summary.csv's (runner.eval.metrics.summarize_runs): jerk^2 and a^2
over all driven samples, runtime over all planning cycles (mean; p99 and max from the traces'
cycles, the row's runtime_max_ms where a run has no trace); collision runs are runs with a SUMO
or a box collision; stand time is the mean of the runs' stand_s.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from planner.names import PAPER_VARIANTS, PEERS, SUMO_VARIANT
from runner.eval.markdown import md_table
from runner.eval.metrics import summarize_runs

__all__ = ["cls_md", "label_order", "peer_md", "peer_rows", "peer_verdicts"]

NAN = float("nan")


def label_order(runs: pd.DataFrame) -> list[str]:
    """The labels of `runs`, sorted, SUMO's driver last."""
    labels = sorted({str(v) for v in runs["variant"]})
    return [v for v in labels if v != SUMO_VARIANT] + [v for v in labels if v == SUMO_VARIANT]


def _num(g: pd.DataFrame, col: str) -> np.ndarray:
    if col not in g.columns:
        return np.full(len(g), NAN)
    return pd.to_numeric(g[col], errors="coerce").to_numpy(dtype=float)


def peer_rows(runs: pd.DataFrame, figures: Sequence[Any]) -> list[dict[str, Any]]:
    """One dict per label (module docstring)."""
    summ = summarize_runs(runs)
    summ = summ[summ["category"] == "all"].set_index("variant")
    out = []
    for label in label_order(runs):
        g = runs[runs["variant"].astype(str) == label]
        s = summ.loc[label]
        coll = (np.nan_to_num(_num(g, "collisions")) > 0) | (
            np.nan_to_num(_num(g, "collisions_geometric")) > 0
        )
        cycles = [np.asarray(f.cycle_runtimes_ms, dtype=float) for f in figures if f.variant == label]
        traced = {(f.scenario, f.seed) for f in figures if f.variant == label}
        rt = np.concatenate(cycles) if cycles else np.zeros(0)
        rt = rt[np.isfinite(rt)]
        untraced_max = [
            m
            for sc, sd, m in zip(
                g["scenario"].astype(str), g["seed"].astype(int), _num(g, "runtime_max_ms"), strict=True
            )
            if (sc, sd) not in traced and np.isfinite(m)
        ]
        cls = _num(g, "cls")
        out.append(
            {
                "label": label,
                "runs": len(g),
                "goal_rate": float(s["goal_rate"]),
                "collision_runs": int(coll.sum()),
                "stand_s_mean": float(s["stand_s_mean"]),
                "jerk_sq_mean": float(s["jerk_sq_mean"]),
                "accel_sq_mean": float(s["accel_sq_mean"]),
                "runtime_mean_ms": float(s["runtime_mean_ms"]),
                "runtime_p99_ms": float(np.percentile(rt, 99)) if rt.size and not untraced_max else NAN,
                "runtime_max_ms": float(max([*rt.tolist(), *untraced_max]))
                if rt.size or untraced_max
                else NAN,
                "cls_mean": float(np.nanmean(cls)) if np.isfinite(cls).any() else NAN,
                "cls_runs": int(np.isfinite(cls).sum()),
            }
        )
    return out


PEER_HEADERS = (
    "planner",
    "runs",
    "goal rate",
    "collision runs",
    "stand time [s]",
    "jerk² [m²/s⁶]",
    "a² [m²/s⁴]",
    "runtime mean [ms]",
    "runtime p99 [ms]",
    "runtime max [ms]",
    "cls",
    "cls runs",
)


def peer_verdicts(rows: Sequence[dict[str, Any]], ours: str = PAPER_VARIANTS[0]) -> list[str]:
    """One line per built-in peer in `rows` (peer_rows): is `ours` ahead of it in cls (higher)
    and jerk^2 (lower), with no more collision runs? Each figure with its verdict; [] if `ours`
    or no peer has rows."""
    by = {r["label"]: r for r in rows}
    if ours not in by:
        return []
    o = by[ours]
    out = []
    for peer in (p for p in PEERS if p in by):
        r = by[peer]
        checks = (
            ("cls", o["cls_mean"], r["cls_mean"], o["cls_mean"] > r["cls_mean"], "{:.3f}"),
            ("jerk²", o["jerk_sq_mean"], r["jerk_sq_mean"], o["jerk_sq_mean"] < r["jerk_sq_mean"], "{:.3f}"),
            (
                "collision runs",
                o["collision_runs"],
                r["collision_runs"],
                o["collision_runs"] <= r["collision_runs"],
                "{}",
            ),
        )
        parts = [
            f"{name} {fmt.format(a)} vs {fmt.format(b)} ({'ahead' if ok else 'NOT ahead'})"
            for name, a, b, ok, fmt in checks
        ]
        out.append(f"- {ours} vs {peer}: " + ", ".join(parts))
    return out


def peer_md(runs: pd.DataFrame, figures: Sequence[Any]) -> str:
    """The planners-side-by-side section; "" without runs."""
    if runs.empty:
        return ""
    found = peer_rows(runs, figures)
    rows = [list(r.values()) for r in found]
    verdicts = peer_verdicts(found)
    why = (
        "\n\n" + "\n".join(verdicts) + "\n\nWhere a verdict is NOT ahead, "
        "docs/experiments/reference-runs.md says why for the committed reference."
        if verdicts
        else ""
    )
    return (
        "## Planners side by side\n\n"
        + md_table(PEER_HEADERS, rows)
        + "\n\nEvery label of runs.csv (the built-in variants, the peers, `--planner` / `[[planners]]` "
        "labels, sumo = SUMO's own driver). Collision runs: runs with a SUMO or a box collision. Runtime: "
        "plan() per planning cycle, all cycles (budget-truncated searches included; p99 needs every run's "
        "trace). cls: mean closed-loop score over the `cls runs` whose sumo row exists "
        "(docs/design/closed-loop-score.md)." + why + "\n"
    )


def cls_md(runs: pd.DataFrame) -> str:
    """Mean cls per label and category (runs with a filled cls); "" if none is filled."""
    if runs.empty or "cls" not in runs.columns or not np.isfinite(_num(runs, "cls")).any():
        return ""
    labels = label_order(runs)
    cats = sorted({str(c) for c in runs["category"]})
    rows = []
    for label in labels:
        g = runs[runs["variant"].astype(str) == label]
        row: list[Any] = [label, _mean(_num(g, "cls"))]
        for c in cats:
            row.append(_mean(_num(g[g["category"].astype(str) == c], "cls")))
        rows.append(row)
    return (
        "## Closed-loop score\n\n"
        + md_table(["planner", "all", *cats], rows)
        + "\n\nMean cls (nuPlan's closed-loop score on our runs, 0..1; docs/design/closed-loop-score.md) "
        "over the runs whose sumo row of the same (scenario, seed) exists; '-' where none does.\n"
    )


def _mean(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(x.mean()) if x.size else NAN
