"""The one search engine against its golden results (tests/planner/make_golden.py): on every
committed planning problem and for every variant the same optimal cost (rtol 1e-9), the same
action sequence, exactly the same numbers of nodes expanded and generated, the same fallback
flag and reason."""

import math
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import PROPOSED, astar, h_zero
from planner.serialize import load_problems
from tests.planner.make_golden import VARIANTS, compare, load_golden, problem_files, solve_all

GOLDEN = load_golden()
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("path", problem_files(), ids=lambda p: p.name.split(".")[0])
def test_every_committed_problem_gives_its_golden_row(path, variant):
    want = [r for r in GOLDEN if r["file"] == path.name and r["variant"] == variant]
    assert len(want) == len(load_problems(path))
    diffs = compare(want, solve_all([path], [variant]))
    assert not diffs, diffs[:5]


def test_the_golden_rows_are_real_plans():
    """The check is about searches that find plans, not about empty ones."""
    found = [r for r in GOLDEN if not r["fallback"]]
    assert len(found) >= 0.97 * len(GOLDEN)
    assert all(len(r["actions"]) >= 2 and r["actions"][0] == "root" for r in found)
    assert all(r["nodes_expanded"] > 0 and math.isfinite(r["cost"]) for r in found)


_PLAIN_PYTHON = """
import json, sys
from tests.planner.make_golden import solve_all
from pathlib import Path
rows = [r for r in solve_all([Path(sys.argv[1])], ["proposed", "baseline"])]
print(json.dumps(rows))
"""


def test_the_engine_runs_as_plain_python_with_numba_disabled(tmp_path):
    """NUMBA_DISABLE_JIT=1: every compiled function runs as Python (the debugging mode) and
    gives the golden results; three recorded problems, in a subprocess (numba reads the switch
    at import)."""
    import json

    from planner.serialize import dump_problems

    probs = load_problems(ROOT / "runner/bench/data/recorded_problems.jsonl.gz")[::100][:3]
    f = tmp_path / "recorded_problems.jsonl.gz"
    dump_problems(f, probs)
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    out = subprocess.run(
        [sys.executable, "-c", _PLAIN_PYTHON, str(f)], env=env, cwd=ROOT, capture_output=True, text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    rows = json.loads(out.stdout.strip().splitlines()[-1])
    want = [r for r in GOLDEN if r["file"] == f.name and r["problem"] in {p.id for p in probs}
            and r["variant"] in ("proposed", "baseline")]
    assert len(rows) == len(want) == 6
    assert not compare(want, rows)


def test_budget_and_deadline_end_the_search():
    pr = next(r for r in GOLDEN if r["variant"] == "proposed-h0" and 500 < r["nodes_expanded"] < 20000)
    prob = next(p for p in load_problems(ROOT / "runner/bench/data" / pr["file"]) if p.id == pr["problem"])
    obs = prob.observation
    sc = build_scene(obs, FrenetFrame(obs.reference_path), PlannerParams())
    full = astar(sc, PROPOSED, h_zero)
    assert full.goal is not None and full.nodes_expanded == pr["nodes_expanded"]
    cut = astar(sc, PROPOSED, h_zero, max_expansions=50)
    assert cut.goal is None and cut.timed_out and cut.nodes_expanded == 50
    late = astar(sc, PROPOSED, h_zero, deadline_s=time.perf_counter() - 1.0)
    assert late.goal is None and late.timed_out and late.nodes_expanded == 0
