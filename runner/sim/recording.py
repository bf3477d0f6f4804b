"""The trace's sidecar tables, recorded during a run (runner.sim.loop) for replays and Figure 3.

- `others` (OTHERS_COLUMNS): every vehicle within OTHERS_RANGE_M of the ego, every
  OTHERS_PERIOD_S and at the three instants Figure 3 draws (`figure3_steps`). The period gives a
  replay (runner.eval.replay) a frame of exact boxes at 5 frames per simulated second.
- `plans` (PLANS_COLUMNS): the planned trajectory of one cycle per PLANS_PERIOD_S, every
  PLAN_POINT_STRIDE-th sample and the last; a replay draws the latest one as the plan of the
  moment.
Values are rounded (cm, 1e-4 rad, cm/s): they are for drawing; the step trace keeps full precision.
The columns: docs/formats.md ("Step traces and their sidecars").
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from planner.types import Trajectory
from runner.eval import paper
from runner.sim.sumo import EGO_ID, SumoSim, VehicleState

OTHERS_RANGE_M = 80.0
OTHERS_PERIOD_S = 0.2
PLANS_PERIOD_S = 0.5
PLAN_POINT_STRIDE = 3
OTHERS_COLUMNS: tuple[str, ...] = ("t", "id", "x", "y", "heading", "v", "length", "width")
PLANS_COLUMNS: tuple[str, ...] = ("t_plan", "t", "x", "y", "v")


def record_others(sim: SumoSim, ego: VehicleState, out: list[tuple[Any, ...]]) -> None:
    """Append the vehicles within OTHERS_RANGE_M of the ego (every step; `thin_others` thins)."""
    t = round(sim.time_s(), 6)
    ids, xy = sim.positions()
    if not ids:
        return
    near = np.nonzero((xy[:, 0] - ego.x_m) ** 2 + (xy[:, 1] - ego.y_m) ** 2 <= OTHERS_RANGE_M**2)[0]
    for j in near:
        vid = ids[int(j)]
        if vid == EGO_ID:
            continue
        o = sim.vehicle(vid)
        out.append(
            (
                t,
                vid,
                round(o.x_m, 2),
                round(o.y_m, 2),
                round(o.heading_rad, 4),
                round(o.v_mps, 2),
                o.length_m,
                o.width_m,
            )
        )


def figure3_steps(t: np.ndarray) -> set[float]:
    """The trace times runner.eval.plots.plot_figure3 draws by default: the samples nearest to the
    paper's instants (6, 11, 16 s of 17.95 s) scaled onto the trace (same rule as
    runner.eval.plots.figure3_instants; that module is not imported here: matplotlib)."""
    t = np.asarray(t, dtype=float)
    t = t[np.isfinite(t)]
    if t.size == 0:
        return set()
    t0, t1 = float(t.min()), float(t.max())
    out = set()
    for f in paper.FIGURE3_INSTANTS_S:
        ti = t0 + f / paper.FIGURE3_T_END_S * (t1 - t0)
        out.add(round(float(t[int(np.argmin(np.abs(t - ti)))]), 6))
    return out


def thin_others(rows: list[tuple[Any, ...]], trace_t: np.ndarray) -> pd.DataFrame:
    """Rows at multiples of OTHERS_PERIOD_S and at the Figure-3 steps of the trace."""
    keep = figure3_steps(trace_t)
    out = []
    for r in rows:
        k = r[0] / OTHERS_PERIOD_S
        if abs(k - round(k)) <= 1e-6 or r[0] in keep:
            out.append(r)
    return pd.DataFrame(out, columns=list(OTHERS_COLUMNS))


def record_plan(t_plan: float, traj: Trajectory, out: list[tuple[float, ...]]) -> None:
    """Append every PLAN_POINT_STRIDE-th sample (and the last) of a planned trajectory, absolute t."""
    n = len(traj.t_s)
    for i in sorted({*range(0, n, PLAN_POINT_STRIDE), n - 1} if n else set()):
        out.append(
            (
                round(t_plan, 6),
                round(t_plan + float(traj.t_s[i]), 6),
                round(float(traj.x_m[i]), 2),
                round(float(traj.y_m[i]), 2),
                round(float(traj.v_mps[i]), 2),
            )
        )
