"""A seeded generator of planning problems for `gbmp bench` (planner-only benchmark).

Seven categories, each a family of realistic single planning cycles:

    car_following   a leader in the ego lane at various gaps and speeds (platoons, followers)
    free_road       nothing ahead in the ego lane; ego below or at its desired speed
    overtake        a slow leader with a free lane to the left (2-3 lane road)
    merge           ego on an on-ramp whose lane ends beside main-road traffic, or ego on the
                    main road with an agent merging in from the ramp
    intersection    agents whose paths cross the ego path in a junction (ego_must_yield True/False)
    roundabout      ego approaching a roundabout entry, circulating agents (ego must yield)
    red_light       a red StopLine ahead, ego approaching or already stopped (maybe queued)

The categories' makers are in runner/bench/categories.py, the geometry and scene building they
share in runner/bench/builder.py.

Geometry: every road is a heading-continuous chain of straights and arcs (`_Course`); paths are
sampled at 1 m vertex spacing, coordinates rounded to 1 mm (so the file stays small; the
serialisation is exact for the rounded values), lanes are 3.2 m wide. The reference path starts
15-30 m behind the ego and reaches past the 10 s horizon; agent paths start at the agent's front
bumper and are long enough for 10 s at their speed plus a margin. Initial states are collision
free (oriented boxes checked) and, where the ego follows someone, it can match the leader's speed
braking at <= 3 m/s^2.

Problem i of category c is drawn from `numpy.random.default_rng([seed, c, i])`, so a larger
`n_per_category` only appends problems.

    python -m runner.bench.generate --seed 0 --n-per-category 30 -o runner/bench/data/bench_problems.jsonl.gz

`record_problems` (`--record SCENARIO ...`) instead keeps the observations of closed-loop SUMO
runs (libsumo, imported only there):

    python -m runner.bench.generate --record a10kw_onramp_1 drt_onramp_1 a10kw_lanechange_1 drt_lanechange_1
        a10kw_roundabout_1 helsinki_roundabout_1 a10kw_junction_1 helsinki_junction_1 --every 2
        -o runner/bench/data/recorded_problems.jsonl.gz

(one command line; this wrote the committed recorded set, used with `gbmp bench --problems`;
appended on 2026-12-20: hl5x1.5s1-t64.2, helsinki_lanechange_5 x1.5 seed 1 at t = 64.2 s, the
cycle where h_all exceeded the cost-to-go on the outer side of a curve; appended on 2026-12-21:
aj1s2-t38.0, a10kw_junction_1 seed 2 at t = 38.0 s, where h_all's stopping cap took a car joining
the lane behind the ego for its leader)
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from planner.serialize import Problem, dump_problems
from planner.types import Observation
from runner.bench.categories import _MAKERS

__all__ = ["CATEGORIES", "DEFAULT_PATH", "generate_problems", "main"]

CATEGORIES = (
    "car_following",
    "free_road",
    "overtake",
    "merge",
    "intersection",
    "roundabout",
    "red_light",
)
DEFAULT_PATH = Path(__file__).resolve().parent / "data" / "bench_problems.jsonl.gz"


def generate_problems(
    seed: int, n_per_category: int, categories: Sequence[str] = CATEGORIES
) -> list[Problem]:
    """`n_per_category` problems of each category, deterministic in `seed`."""
    unknown = [c for c in categories if c not in _MAKERS]
    if unknown:
        raise ValueError(f"unknown categories {unknown}, expected some of {list(CATEGORIES)}")
    out = []
    for c in categories:
        ci = CATEGORIES.index(c)
        for i in range(n_per_category):
            desc, obs = _MAKERS[c](np.random.default_rng([seed, ci, i]))
            out.append(Problem(id=f"{c}-{i:03d}", category=c, description=desc, observation=obs))
    return out


class _Recorder:
    """Wraps a planner and keeps the observations of planning cycles at least `every_s` apart."""

    def __init__(self, planner: Any, every_s: float) -> None:
        self.planner = planner
        self.name = getattr(planner, "name", "recorder")
        self.every_s = every_s
        self.observations: list[Observation] = []
        self._last = -math.inf

    def plan(self, obs: Observation) -> Any:
        if obs.time_s - self._last >= self.every_s - 1e-9:
            self.observations.append(obs)
            self._last = obs.time_s
        return self.planner.plan(obs)


def recording_planner(variant: str, every_s: float) -> _Recorder:
    """The built-in `variant` with the closed loop's parameters (runner.sim.planners.load_planner),
    keeping an observation every `every_s` seconds. With make_planner's defaults (a wall-clock
    deadline, another budget) a recorded run could differ from the batch run of the same
    scenario and seed (a10kw_roundabout_2 s2 reached its goal recorded and stood in the batch)."""
    from runner.sim.planners import load_planner

    return _Recorder(load_planner(variant), every_s)


def record_problems(
    scenarios: Sequence[str | Path], seed: int | None = None, variant: str = "proposed", every_s: float = 2.0
) -> list[Problem]:
    """Planning problems recorded from closed-loop SUMO runs (the observations the runner builds).

    Each scenario (folder, scenario.toml or name) runs once with `variant` driving the ego and
    `seed` (default: the manifest's), planned as in a closed-loop run (`recording_planner`: no
    wall-clock deadline, the expansion budget); every `every_s` seconds of simulated time the
    observation is kept. The problem's category is the scenario's (lane_change, on_ramp, roundabout,
    intersection); observations carry the previous plan. Needs SUMO (libsumo), imported here only.
    """
    import tempfile

    from runner.sim.loop import run_scenario
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import find_scenario

    out: list[Problem] = []
    for name in scenarios:
        sc = load_manifest(find_scenario(name))
        sd = sc.seed if seed is None else seed
        rec = recording_planner(variant, every_s)
        with tempfile.TemporaryDirectory(prefix="gbmp-record-") as tmp:
            res = run_scenario(sc, variant, sd, Path(tmp), planner=rec)
        for obs in rec.observations:
            out.append(
                Problem(
                    id=f"{sc.name}-s{sd}-t{obs.time_s:05.1f}",
                    category=sc.category,
                    description=(
                        f"recorded from {sc.name} (seed {sd}, {variant} driving, run {res.status}) at "
                        f"t={obs.time_s:.1f} s: ego {obs.ego.v_mps:.1f} m/s, {len(obs.agents)} agent(s)"
                    ),
                    observation=obs,
                )
            )
        print(
            f"  {sc.name}: {len(rec.observations)} observations ({res.status}: {res.reason})", file=sys.stderr
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m runner.bench.generate", description=__doc__.split("\n")[0])
    p.add_argument(
        "--seed", type=int, default=None, help="generator seed (0), or the SUMO seed with --record"
    )
    p.add_argument("--n-per-category", type=int, default=30)
    p.add_argument(
        "-o", "--out", default=None, help=f"default {DEFAULT_PATH} (generated) / required with --record"
    )
    p.add_argument(
        "--record", nargs="+", metavar="SCENARIO", help="record observations from SUMO runs instead"
    )
    p.add_argument(
        "--every", type=float, default=2.0, help="with --record: seconds between kept observations"
    )
    p.add_argument("--variant", default="proposed", help="with --record: the planner driving the ego")
    a = p.parse_args(argv)
    if a.record:
        if a.out is None:
            p.error("--record needs -o FILE")
        problems = record_problems(a.record, a.seed, a.variant, a.every)
        what = f"recorded from {len(a.record)} scenario(s)"
    else:
        problems = generate_problems(0 if a.seed is None else a.seed, a.n_per_category)
        what = f"{len(CATEGORIES)} categories x {a.n_per_category}"
    out = a.out or str(DEFAULT_PATH)
    dump_problems(out, problems)
    size = Path(out).stat().st_size
    print(f"wrote {len(problems)} problems ({what}) to {out} ({size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
