"""Per-run distributions and paired per-run ratios beside the pooled figures of the report.

The paper's tables pool cycles (runtime) and samples (comfort), so long runs weigh more; a few
long runs can carry a verdict that most (scenario, seed) pairs contradict. The forms here count
each run, or each pair of runs of two variants on the same (scenario, seed), once:
- `Spread`: median and quartiles (numpy's linear interpolation) of per-run values;
- `paired`: the per-run values of two variants aligned on their common (scenario, seed) pairs;
- `comfort_rows` / `ratio_rows`: squared jerk and acceleration per category and variant, and the
  proposed/baseline ratio, pooled and per run;
- `stand_rows`: stand_s and max_stand_s of every variant beside SUMO's driver on the same runs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from runner.eval.metrics import summarize_runs

NAN = float("nan")
PLANNED_STATUSES = ("ok", "collision")  # runs that drove to their end (a trace, figures)
SUMO_VARIANT = "sumo"
# the ego stands this much longer than SUMO's driver on the same run: the run "froze"
STAND_EXCESS_S = 5.0
ALL = "all"


@dataclass(frozen=True)
class Spread:
    """Median and quartiles of per-run values (NaN when there are none)."""

    n: int
    median: float
    q1: float
    q3: float

    @classmethod
    def of(cls, values: np.ndarray | Sequence[float]) -> Spread:
        x = np.asarray(values, dtype=float)
        x = x[np.isfinite(x)]
        if not x.size:
            return cls(0, NAN, NAN, NAN)
        q1, med, q3 = np.percentile(x, [25, 50, 75])
        return cls(int(x.size), float(med), float(q1), float(q3))

    def text(self, nd: int = 3) -> str:
        """`median [q1, q3]`, or "-" without values."""
        if not self.n:
            return "-"
        return f"{self.median:.{nd}g} [{self.q1:.{nd}g}, {self.q3:.{nd}g}]"


def completed(runs: pd.DataFrame) -> pd.DataFrame:
    """Rows of runs that drove to their end (ok or collision)."""
    return runs[runs["status"].isin(PLANNED_STATUSES)]


def planned(runs: pd.DataFrame) -> pd.DataFrame:
    """Completed rows with planning cycles (plans > 0): what the paper's tables compare."""
    done = completed(runs)
    return done[pd.to_numeric(done["plans"], errors="coerce").fillna(0) > 0]


def column(runs: pd.DataFrame, col: str) -> pd.Series:
    """A numeric column, NaN everywhere if the runs.csv (of an earlier version) has none."""
    if col not in runs.columns:
        return pd.Series(NAN, index=runs.index, dtype=float)
    return pd.to_numeric(runs[col], errors="coerce").astype(float)


def paired_frame(runs: pd.DataFrame, new: str, old: str, col: str) -> pd.DataFrame:
    """`col` of variants `new` and `old` (columns "new", "old") on the (scenario, seed) pairs both
    have, indexed by the pair; the first row of a key counts, pairs with a non-finite value drop."""

    def one(v: str) -> pd.Series:
        g = runs[runs["variant"] == v]
        x = column(g, col).set_axis(pd.MultiIndex.from_arrays([g["scenario"], g["seed"]]))
        return x[~x.index.duplicated()]

    f = pd.concat({"new": one(new), "old": one(old)}, axis=1, join="inner")
    return f[np.isfinite(f["new"]) & np.isfinite(f["old"])]


def paired(runs: pd.DataFrame, new: str, old: str, col: str) -> tuple[np.ndarray, np.ndarray]:
    """`paired_frame` as two aligned arrays."""
    f = paired_frame(runs, new, old, col)
    return f["new"].to_numpy(dtype=float), f["old"].to_numpy(dtype=float)


def ratio_spread(new: np.ndarray, old: np.ndarray) -> tuple[Spread, np.ndarray]:
    """Spread of the per-pair ratios new/old (pairs with old > 0), and the ratios."""
    new, old = np.asarray(new, dtype=float), np.asarray(old, dtype=float)
    ok = np.isfinite(new) & np.isfinite(old) & (old > 0)
    r = new[ok] / old[ok]
    return Spread.of(r), r


def reduction_pct(ratio: float) -> float:
    """1 - ratio in percent (NaN stays NaN)."""
    return 100.0 * (1.0 - ratio) if math.isfinite(ratio) else NAN


def _categories(runs: pd.DataFrame) -> list[str]:
    return [ALL, *sorted(set(runs["category"].astype(str)))]


def _in_category(runs: pd.DataFrame, category: str) -> pd.DataFrame:
    return runs if category == ALL else runs[runs["category"].astype(str) == category]


# ---------------------------------------------------------------- comfort


COMFORT_COLUMNS: tuple[tuple[str, str], ...] = (("jerk_sq_mean", "jerk^2"), ("accel_sq_mean", "a^2"))


def comfort_rows(runs: pd.DataFrame) -> list[dict[str, object]]:
    """Per category ("all" first) and variant: for jerk^2 and a^2 the pooled mean over the driven
    samples (summarize_runs, runs weighted by their samples), the per-run median and quartiles, and
    the per-run median over the runs that reached their goal."""
    done = completed(runs)
    if done.empty:
        return []
    summ = summarize_runs(done).set_index(["variant", "category"])
    rows: list[dict[str, object]] = []
    for category in _categories(done):
        cat = _in_category(done, category)
        for variant, g in cat.groupby("variant", sort=True):
            goal = g["goal_reached"].astype(bool)
            row: dict[str, object] = {"category": category, "variant": str(variant), "runs": len(g)}
            for col, _ in COMFORT_COLUMNS:
                x = column(g, col).to_numpy(dtype=float)
                row[f"{col}_pooled"] = float(summ.at[(str(variant), category), col])
                row[f"{col}_spread"] = Spread.of(x)
                row[f"{col}_goal_median"] = Spread.of(x[goal.to_numpy()]).median
            rows.append(row)
    return rows


def ratio_rows(runs: pd.DataFrame, new: str, old: str) -> list[dict[str, object]]:
    """Per category ("all" first): the ratio new/old of jerk^2 and of a^2 over the (scenario, seed)
    pairs both completed, pooled (ratio of the pooled means over the pairs) and per pair (median,
    quartiles, share of pairs where `new` is higher)."""
    done = completed(runs)
    rows: list[dict[str, object]] = []
    for category in _categories(done) if len(done) else []:
        cat = _in_category(done, category)
        row: dict[str, object] = {"category": category}
        for col, _ in COMFORT_COLUMNS:
            f = paired_frame(cat, new, old, col)
            spread, r = ratio_spread(f["new"].to_numpy(), f["old"].to_numpy())
            keys = set(f.index)
            sub = cat[[(s, sd) in keys for s, sd in zip(cat["scenario"], cat["seed"], strict=True)]]
            sub = sub[sub["variant"].isin((new, old))]
            pooled = NAN
            if len(sub):
                s = summarize_runs(sub)
                s = s[s["category"] == ALL].set_index("variant")[col]
                if new in s.index and old in s.index and s[old] > 0:
                    pooled = float(s[new] / s[old])
            row[f"{col}_pairs"] = spread.n
            row[f"{col}_pooled"] = pooled
            row[f"{col}_spread"] = spread
            row[f"{col}_share_higher"] = float(np.mean(r > 1.0)) if r.size else NAN
        if row["jerk_sq_mean_pairs"] or row["accel_sq_mean_pairs"]:
            rows.append(row)
    return rows


# ---------------------------------------------------------------- standing


def stand_rows(runs: pd.DataFrame) -> list[dict[str, object]]:
    """Per category ("all" first) and variant other than sumo: stand_s and max_stand_s on the
    (scenario, seed) pairs that SUMO's driver ran too (both completed, both with stand_s), SUMO's
    values on the same pairs, and the share of pairs where the variant stands more than
    STAND_EXCESS_S longer. Without a sumo run of any pair, the variant's own figures are over
    all its completed runs and the sumo columns are NaN."""
    done = completed(runs)
    rows: list[dict[str, object]] = []
    if done.empty:
        return rows
    for category in _categories(done):
        cat = _in_category(done, category)
        for variant in sorted(set(cat["variant"].astype(str)) - {SUMO_VARIANT}):
            own, sumo = paired(cat, variant, SUMO_VARIANT, "stand_s")
            own_max, sumo_max = paired(cat, variant, SUMO_VARIANT, "max_stand_s")
            g = cat[cat["variant"] == variant]
            row: dict[str, object] = {
                "category": category,
                "variant": variant,
                "runs": len(g),
                "pairs": own.size,
            }
            if not own.size:  # no sumo beside it: the variant alone
                own = column(g, "stand_s").to_numpy(dtype=float)
                own_max = column(g, "max_stand_s").to_numpy(dtype=float)
                own, own_max = own[np.isfinite(own)], own_max[np.isfinite(own_max)]
            row.update(
                stand_mean=float(own.mean()) if own.size else NAN,
                stand_median=float(np.median(own)) if own.size else NAN,
                sumo_stand_mean=float(sumo.mean()) if sumo.size else NAN,
                max_stand=float(own_max.max()) if own_max.size else NAN,
                sumo_max_stand=float(sumo_max.max()) if sumo_max.size else NAN,
                share_excess=float(np.mean(own - sumo > STAND_EXCESS_S)) if sumo.size else NAN,
            )
            rows.append(row)
    return rows
