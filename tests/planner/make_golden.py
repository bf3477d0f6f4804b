"""Golden search results of every committed planning problem, the check of the one search engine.

For every problem of the committed sets (the bench's generated and recorded problems and the
test problems under tests/planner/data) and each planner variant, one row: the optimal cost, the
action sequence of the optimal plan, nodes expanded and generated, the fallback flag and reason.
The planners run without a wall-clock deadline and without an expansion budget (every search of
the committed problems completes: passive, the slowest, needs at most ~150 000 expansions and
under 1 s), so the rows do not depend on the machine.

    python -m tests.planner.make_golden            # rewrite tests/planner/data/golden.jsonl.gz
    python -m tests.planner.make_golden --check    # compare with it (exit code 1 on a difference)

tests/planner/test_golden.py runs the check.
"""

from __future__ import annotations

import argparse
import gzip
import json
import math
import sys
from collections.abc import Iterable, Iterator
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parent / "data" / "golden.jsonl.gz"
PROBLEM_FILES = (
    "runner/bench/data/bench_problems.jsonl.gz",
    "runner/bench/data/recorded_problems.jsonl.gz",
    "tests/planner/data/lc_corridor.jsonl.gz",
)
VARIANTS = ("proposed", "proposed-h0", "passive", "baseline")
COST_RTOL = 1e-9
FIELDS = ("cost", "actions", "nodes_expanded", "nodes_generated", "fallback", "reason")


def problem_files() -> list[Path]:
    """The committed problem files, the ones the bench reads by default first."""
    return [ROOT / f for f in PROBLEM_FILES]


def solve_all(files: Iterable[Path], variants: Iterable[str] = VARIANTS) -> Iterator[dict]:
    """One golden row per (file, problem, variant), in file, problem, variant order."""
    from planner.params import PlannerParams
    from planner.serialize import load_problems
    from planner.variants import make_planner

    params = replace(PlannerParams(), deadline_ms=math.inf, max_expansions=0)
    planners = {v: make_planner(v, params) for v in variants}
    for f in files:
        for pr in load_problems(f):
            for v, pl in planners.items():
                r = pl.plan(pr.observation)
                yield {
                    "file": Path(f).name,
                    "problem": pr.id,
                    "variant": v,
                    "cost": float(r.cost),
                    "actions": [b.action for b in r.behavior],
                    "nodes_expanded": int(r.nodes_expanded),
                    "nodes_generated": int(r.nodes_generated),
                    "fallback": bool(r.fallback),
                    "reason": str(r.reason),
                }


def load_golden(path: Path = GOLDEN) -> list[dict]:
    with gzip.open(path, "rt") as f:
        return [json.loads(line) for line in f if line.strip()]


def write_golden(rows: Iterable[dict], path: Path = GOLDEN) -> int:
    n = 0
    path.parent.mkdir(parents=True, exist_ok=True)
    # mtime 0: the same rows give the same bytes
    with open(path, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as gz:
        for r in rows:
            gz.write((json.dumps(r, sort_keys=True) + "\n").encode())
            n += 1
    return n


def row_differences(want: dict, got: dict) -> list[str]:
    """What differs between a golden row and a new one ([] if equal): costs to COST_RTOL, the
    rest exactly."""
    out = []
    for k in FIELDS:
        a, b = want[k], got[k]
        if k == "cost":
            same = a == b or (
                math.isfinite(a) and math.isfinite(b) and abs(a - b) <= COST_RTOL * max(abs(a), abs(b), 1e-12)
            )
        else:
            same = a == b
        if not same:
            out.append(f"{k}: golden {a!r}, now {b!r}")
    return out


def compare(golden: list[dict], rows: Iterable[dict]) -> list[str]:
    """One line per differing (file, problem, variant), and one per row missing on either side."""
    want = {(r["file"], r["problem"], r["variant"]): r for r in golden}
    seen = set()
    out = []
    for r in rows:
        key = (r["file"], r["problem"], r["variant"])
        seen.add(key)
        if key not in want:
            out.append(f"{key}: not in the golden file")
            continue
        d = row_differences(want[key], r)
        if d:
            out.append(f"{key}: " + "; ".join(d))
    out += [f"{k}: golden row not produced" for k in want if k not in seen]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with the golden file instead of writing it")
    ap.add_argument("-o", "--out", type=Path, default=GOLDEN)
    a = ap.parse_args(argv)
    if a.check:
        diffs = compare(load_golden(a.out), solve_all(problem_files()))
        for line in diffs:
            print(line)
        print(f"{len(diffs)} difference(s)")
        return 1 if diffs else 0
    n = write_golden(solve_all(problem_files()), a.out)
    print(f"{n} rows written to {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
