"""Where the planner's time goes, per phase, in CPU time (robust to a shared machine).

    python -m runner.bench.profile [--problems FILE] [--limit N] [--variants proposed,...]
                                     [--repeat R] [--csv OUT] [--top K] [--profile ID]

Per problem and variant: CPU ms of the Frenet frame, the scene (predictions), the search and
the trajectory, nodes expanded / generated, the optimal cost. Prints per-variant mean / p50 /
p95 / max of each phase and the slowest problems; --csv writes the rows (to compare costs and
node counts before / after a change: `--compare OLD.csv` checks equal costs and prints the node
and time ratios). --profile ID runs pyinstrument on one problem's search.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from pathlib import Path

import numpy as np

from planner.frenet import FrenetFrame
from planner.prediction import build_scene
from planner.search import astar
from planner.serialize import load_problems
from planner.trajectory import plan_trajectory
from planner.variants import _SPEC, behavior_of
from runner.bench.generate import DEFAULT_PATH


def _run(obs, variant, params):
    sel, heur = _SPEC[variant]
    c0 = time.process_time()
    frame = FrenetFrame(obs.reference_path)
    c1 = time.process_time()
    sc = build_scene(obs, frame, params)
    c2 = time.process_time()
    res = astar(sc, sel, heur, max_expansions=params.max_expansions)
    c3 = time.process_time()
    if res.goal is not None:
        beh = behavior_of(res.path, sc)
        centres = {o: segs[0][2] for o, segs in sc.bands.items()}
        plan_trajectory(frame, beh, step_s=0.1, lane_d_center_m=centres)
    c4 = time.process_time()
    cost = res.goal.g if res.goal is not None else math.inf
    return {
        "frame_ms": (c1 - c0) * 1e3,
        "scene_ms": (c2 - c1) * 1e3,
        "search_ms": (c3 - c2) * 1e3,
        "traj_ms": (c4 - c3) * 1e3,
        "total_ms": (c4 - c0) * 1e3,
        "expanded": res.nodes_expanded,
        "generated": res.nodes_generated,
        "cost": cost,
    }


PHASES = ("frame_ms", "scene_ms", "search_ms", "traj_ms", "total_ms", "expanded", "generated")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m runner.bench.profile")
    ap.add_argument("--problems", default=str(DEFAULT_PATH))
    ap.add_argument("--limit", type=int, default=None)
    ap.add_argument("--variants", default="proposed,proposed-h0")
    ap.add_argument("--repeat", type=int, default=1, help="min CPU time over R runs per problem")
    ap.add_argument("--csv", default=None)
    ap.add_argument("--compare", default=None, help="CSV of an earlier run: check costs, print ratios")
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("--only", default=None, help="comma-separated problem ids")
    ap.add_argument("--profile", default=None, help="pyinstrument one problem id (first variant)")
    args = ap.parse_args(argv)
    from planner.params import PlannerParams

    params = PlannerParams()
    problems = load_problems(Path(args.problems))
    if args.only:
        want = set(args.only.split(","))
        problems = [p for p in problems if p.id in want]
    if args.limit:
        problems = problems[: args.limit]
    variants = args.variants.split(",")
    if args.profile:
        from pyinstrument import Profiler

        prob = next(p for p in problems if p.id == args.profile)
        _run(prob.observation, variants[0], params)
        prof = Profiler(interval=0.0005)
        prof.start()
        for _ in range(max(1, args.repeat)):
            _run(prob.observation, variants[0], params)
        prof.stop()
        print(prof.output_text(unicode=False, color=False, show_all=False))
        return 0
    _run(problems[0].observation, variants[0], params)  # warm-up
    rows = []
    for prob in problems:
        for v in variants:
            best = None
            for _ in range(max(1, args.repeat)):
                r = _run(prob.observation, v, params)
                if best is None or r["total_ms"] < best["total_ms"]:
                    best = r
            rows.append({"problem": prob.id, "category": prob.category, "variant": v, **best})
    for v in variants:
        rs = [r for r in rows if r["variant"] == v]
        print(f"{v}: {len(rs)} problems (CPU ms; mean / p50 / p95 / max)")
        for ph in PHASES:
            a = np.array([r[ph] for r in rs], dtype=float)
            print(
                f"  {ph:10s} {a.mean():9.2f} {np.percentile(a, 50):9.2f} "
                f"{np.percentile(a, 95):9.2f} {a.max():9.2f}"
            )
        worst = sorted(rs, key=lambda r: -r["total_ms"])[: args.top]
        for r in worst:
            print(
                f"    {r['problem']:28s} total {r['total_ms']:8.1f} search {r['search_ms']:8.1f} "
                f"scene {r['scene_ms']:6.1f} exp {r['expanded']:6d} gen {r['generated']:6d}"
            )
    if "proposed" in variants and "proposed-h0" in variants:
        by = {(r["problem"], r["variant"]): r for r in rows}
        num = [by[(p.id, "proposed")]["expanded"] for p in problems]
        den = [by[(p.id, "proposed-h0")]["expanded"] for p in problems]
        bad = [
            p.id
            for p in problems
            if not _same(by[(p.id, "proposed")]["cost"], by[(p.id, "proposed-h0")]["cost"])
        ]
        print(
            f"nodes h_all / h0: ratio of means {sum(num) / max(1, sum(den)):.3f}, "
            f"mean of ratios {np.mean([a / max(1, b) for a, b in zip(num, den, strict=True)]):.3f}; "
            f"cost mismatches: {len(bad)} {bad[:5]}"
        )
    if args.compare:
        with open(args.compare) as f:
            old = {(r["problem"], r["variant"]): r for r in csv.DictReader(f)}
        for v in variants:
            pairs = [(r, old.get((r["problem"], v))) for r in rows if r["variant"] == v]
            pairs = [(r, o) for r, o in pairs if o is not None]
            diff = [r["problem"] for r, o in pairs if not _same(r["cost"], float(o["cost"]))]
            ne = sum(r["expanded"] for r, _ in pairs) / max(1, sum(int(o["expanded"]) for _, o in pairs))
            ts = sum(r["search_ms"] for r, _ in pairs) / max(
                1e-9, sum(float(o["search_ms"]) for _, o in pairs)
            )
            tt = sum(r["total_ms"] for r, _ in pairs) / max(1e-9, sum(float(o["total_ms"]) for _, o in pairs))
            print(
                f"compare {v}: {len(pairs)} problems, cost changed on {len(diff)} {diff[:5]}; "
                f"expanded x{ne:.3f}, search CPU x{ts:.3f}, total CPU x{tt:.3f}"
            )
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    return 0


def _same(a: float, b: float) -> bool:
    if a == b:
        return True
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-12


if __name__ == "__main__":
    sys.exit(main())
