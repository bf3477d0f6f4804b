"""Which suite a run of a run folder belongs to, and which suites the report sets apart.

Each runs.csv row of `gbmp batch` names its suite (column `suite`, the suite file's `name`);
rows of `gbmp run` and of earlier versions name none. The report's main part covers the folder's
main suite: the named suite with the most rows, every suite that shares a base scenario
(`scenario_name`) with it (a subset of it such as `reference`, or a second batch of the same
runs), and the rows that name no suite. Every other group of suites, sharing no base scenario
with the main part, is reported apart (the generalization suite, whose places the default suite
does not use). A folder holding one suite only has no part apart. No scenario or suite name is
known here: the grouping follows the rows alone (docs/design/suites-in-one-folder.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pandas as pd


@dataclass(frozen=True)
class SuitePart:
    """Runs of one or more suites that the report treats as one."""

    suites: tuple[str, ...]  # suite names, most rows first ("" for rows that name no suite)
    runs: pd.DataFrame = field(repr=False)

    @property
    def title(self) -> str:
        named = [s for s in self.suites if s]
        return ", ".join(named) if named else "(no suite named)"


def suite_labels(runs: pd.DataFrame) -> pd.Series:
    """The `suite` of every row ("" where the column or the value is missing)."""
    if "suite" not in runs.columns:
        return pd.Series("", index=runs.index, dtype=str)
    col = runs["suite"]
    return col.astype(object).where(col.notna(), "").astype(str).str.strip()


def _bases(runs: pd.DataFrame) -> pd.Series:
    if "scenario_name" in runs.columns:
        names = runs["scenario_name"].fillna("").astype(str)
        return names.where(names != "", runs["scenario"].astype(str))
    return runs["scenario"].astype(str).str.replace(r"@x[0-9.]+$", "", regex=True)


def split_suites(runs: pd.DataFrame) -> tuple[SuitePart, tuple[SuitePart, ...]]:
    """(the main part, the parts reported apart, largest first); see the module docstring."""
    labels = suite_labels(runs)
    bases = _bases(runs)
    counts = labels[labels != ""].value_counts()
    # most rows first, ties by name: the same folder always gives the same main suite
    order = sorted(counts.index, key=lambda s: (-int(counts[s]), s))
    base_sets = {s: set(bases[labels == s]) for s in order}
    groups: list[list[str]] = []
    group_bases: list[set[str]] = []
    for s in order:  # join every group that shares a base scenario with s
        hits = [i for i, b in enumerate(group_bases) if b & base_sets[s]]
        merged, merged_bases = [s], set(base_sets[s])
        for i in reversed(hits):
            merged = groups.pop(i) + merged
            merged_bases |= group_bases.pop(i)
        groups.append(merged)
        group_bases.append(merged_bases)
    groups.sort(key=lambda g: order.index(g[0]))
    main_names = groups[0] if groups else []
    main_mask = labels.isin(main_names) | (labels == "")
    unnamed = ("",) if bool((labels == "").any()) else ()
    main = SuitePart((*sorted(main_names, key=order.index), *unnamed), runs[main_mask])
    apart = tuple(SuitePart(tuple(sorted(g, key=order.index)), runs[labels.isin(g)]) for g in groups[1:])
    return main, apart
