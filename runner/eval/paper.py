"""The paper's reference figures, frozen, each with where it comes from.

Source: Speidel, Ruof, Dietmayer, "Graph-based Motion Planning for automated Vehicles using
multi-model branching and admissible heuristics", the LaTeX text in
/work/shared/paper/000_89f9828c070a702d.txt; "line N" below is a line of that file.

Nothing here is computed from our runs; `runner.eval.report` puts our figures beside these.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType


@dataclass(frozen=True)
class PaperValue:
    value: float
    unit: str
    source: str


# The four rows of Tables 1 and 2, keyed by the runs.csv / summary.csv column they correspond to.
TABLE_METRICS: tuple[tuple[str, str, str], ...] = (
    # (column, row label as in the paper, unit)
    ("runtime_mean_ms", "mean runtime", "ms"),
    ("runtime_max_ms", "max runtime", "ms"),
    ("jerk_sq_mean", "mean squared jerk", "(m/s^3)^2"),
    ("accel_sq_mean", "mean squared acceleration", "(m/s^2)^2"),
)


def _table(
    source: str, lines: Mapping[str, int], cols: Mapping[str, tuple[float, ...]]
) -> Mapping[str, Mapping[str, PaperValue]]:
    out: dict[str, Mapping[str, PaperValue]] = {}
    for variant, values in cols.items():
        out[variant] = MappingProxyType(
            {
                col: PaperValue(v, unit, f"{source}, row '{label}', column {variant!r}; line {lines[col]}")
                for (col, label, unit), v in zip(TABLE_METRICS, values, strict=True)
            }
        )
    return MappingProxyType(out)


# Table 1 (tab:MobilEval, lines 1098-1113): proposed action selection (h0) vs passive selection.
TABLE1_VARIANTS: tuple[str, ...] = ("proposed-h0", "passive")
TABLE1 = _table(
    "Table 1",
    {"runtime_mean_ms": 1105, "runtime_max_ms": 1106, "jerk_sq_mean": 1107, "accel_sq_mean": 1108},
    {"proposed-h0": (18.09, 158.33, 0.056, 0.39), "passive": (189.61, 1588.67, 0.056, 0.39)},
)

# Table 2 (tab:IDMEval, lines 1122-1137): proposed h0 / proposed h_all / baseline [Hubmann16, Speidel19].
TABLE2_VARIANTS: tuple[str, ...] = ("proposed-h0", "proposed", "baseline")
TABLE2 = _table(
    "Table 2",
    {"runtime_mean_ms": 1129, "runtime_max_ms": 1130, "jerk_sq_mean": 1131, "accel_sq_mean": 1132},
    {
        "proposed-h0": (18.09, 158.33, 0.056, 0.39),
        "proposed": (14.96, 62.67, 0.055, 0.39),
        "baseline": (14.79, 103.00, 0.073, 0.40),
    },
)


@dataclass(frozen=True)
class Claim:
    """A statement of the paper's text that a batch run can confirm or contradict.

    `claimed` is the figure as the paper states it (a percentage, a count or milliseconds);
    how our figure is measured and when it "holds" is `runner.eval.report.evaluate_claims`.
    """

    key: str
    text: str
    claimed: float
    unit: str
    source: str


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "selection_runtime_cut",
        "the proposed action selection cuts mean runtime by ~90 % vs passive",
        90.0,
        "%",
        "Sec. 4.1, line 1095 (Table 1: 1 - 18.09/189.61 = 90.5 %)",
    ),
    Claim(
        "selection_equal_comfort",
        "... at equal comfort (mean squared jerk and acceleration as passive)",
        0.0,
        "% difference",
        "Sec. 4.1, lines 1094-1095 (Table 1: 0.056 vs 0.056, 0.39 vs 0.39)",
    ),
    Claim(
        "heuristic_mean_runtime_cut",
        "the heuristics h_all cut mean runtime by ~17 % vs h0",
        17.0,
        "%",
        "Sec. 4.1, line 1118 (Table 2: 1 - 14.96/18.09 = 17.3 %)",
    ),
    Claim(
        "heuristic_max_runtime_cut",
        "the heuristics h_all cut max runtime by ~60 % vs h0",
        60.0,
        "%",
        "Sec. 4.1, line 1118 (Table 2: 158.3 -> 62.67 ms, 60.4 %)",
    ),
    Claim(
        "heuristic_same_optimum",
        "with h_all the behaviour plan remains optimal (same cost as h0)",
        0.0,
        "% of cycles differing",
        "Sec. 3 line 255 and Sec. 4.1 line 1118",
    ),
    Claim(
        "heuristic_fewer_nodes",
        "h_all expands fewer nodes than h0 (what makes it faster)",
        0.0,
        "% fewer nodes",
        "Sec. 3 line 255 ('significant reduction of calculation times'; node counts are not given); "
        "the project's goal: h_all returns h_0's optimum 'while expanding fewer nodes'",
    ),
    Claim(
        "branching_jerk_cut",
        "multi-model branching lowers mean squared jerk by ~25 % vs the baseline",
        25.0,
        "%",
        "Sec. 4.1, line 1117 (Table 2: 1 - 0.055/0.073 = 24.7 %)",
    ),
    Claim(
        "branching_accel_not_worse",
        "mean squared acceleration slightly reduced vs the baseline",
        2.5,
        "%",
        "Sec. 4.1, line 1117 (Table 2: 0.39 vs 0.40)",
    ),
    Claim(
        "no_collisions",
        "no collisions in ~250 scenarios (proposed)",
        0.0,
        "collisions",
        "Sec. 4.2, line 1143 (and line 1090: ~250 scenarios)",
    ),
    Claim(
        "max_planning_time",
        "max overall motion-planning time 89.33 ms (proposed)",
        89.33,
        "ms",
        "Sec. 4.2, line 1143",
    ),
)

CLAIMS_BY_KEY: Mapping[str, Claim] = MappingProxyType({c.key: c for c in CLAIMS})

N_SCENARIOS_PAPER = 250  # line 1090: "about 250 scenarios were analyzed"

# Figure 3 (fig:evalLeftTurn, lines 256-1085): the left turn. Axis ranges and the three marked
# instants, read from the pgfplots source: t in [0, 17.95] s (lines 278, 686), v in [0, 11.11] m/s
# (line 282), a in [-1.5, 1.5] m/s^2 (lines 688-689), instants 1/2/3 at t = 6, 11, 16 s
# (lines 650-672, 1056-1076).
FIGURE3_T_END_S = 17.95
FIGURE3_INSTANTS_S: tuple[float, float, float] = (6.0, 11.0, 16.0)
FIGURE3_V_RANGE_MPS: tuple[float, float] = (0.0, 11.11)
FIGURE3_A_RANGE_MPS2: tuple[float, float] = (-1.5, 1.5)
