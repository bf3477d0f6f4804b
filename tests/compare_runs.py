"""Compare two runs.csv files row by row outside the runtime columns (the behaviour check of a
change that must not change results).

    python -m tests.compare_runs BEFORE/runs.csv AFTER/runs.csv

Rows are matched by (scenario, seed, variant); numbers compare with rtol 1e-9, text exactly.
Exit code 1 on any difference or unmatched row.
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

KEY = ["scenario", "seed", "variant"]
# machine-dependent: wall clock of plan() and of the run
RUNTIME = ("runtime_mean_ms", "runtime_max_ms", "runtime_p95_ms", "wall_s")


def differences(before: pd.DataFrame, after: pd.DataFrame, rtol: float = 1e-9) -> list[str]:
    out = []
    a, b = before.set_index(KEY).sort_index(), after.set_index(KEY).sort_index()
    for k in a.index.symmetric_difference(b.index):
        out.append(f"{k}: only in {'before' if k in a.index else 'after'}")
    common = a.index.intersection(b.index)
    cols = [c for c in a.columns if c in b.columns and c not in RUNTIME]
    out += [f"column {c}: only in one file" for c in a.columns.symmetric_difference(b.columns) if c not in RUNTIME]
    for c in cols:
        x, y = a.loc[common, c], b.loc[common, c]
        if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y):
            same = np.isclose(x.to_numpy(float), y.to_numpy(float), rtol=rtol, atol=0.0, equal_nan=True)
        else:
            same = (x.astype(str) == y.astype(str)).to_numpy()
        for k in common[~same]:
            out.append(f"{k} {c}: {a.loc[k, c]!r} -> {b.loc[k, c]!r}")
    return out


def main(argv: list[str]) -> int:
    before, after = (pd.read_csv(p) for p in argv[:2])
    diffs = differences(before, after)
    for line in diffs:
        print(line)
    n = len(before)
    print(f"{len(diffs)} difference(s) over {n} rows x {len(before.columns)} columns (runtime columns {', '.join(RUNTIME)} left out)")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
