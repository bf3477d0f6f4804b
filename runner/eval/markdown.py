"""Markdown tables of the report: numbers to 3 significant digits, NaN as "-"."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def fmt(x: object, nd: int = 3) -> str:
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        if not math.isfinite(float(x)):
            return "-" if math.isnan(float(x)) else str(x)
        return f"{float(x):.{nd}g}" if abs(float(x)) < 1e4 else f"{float(x):.0f}"
    return str(x)


def md_table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)
