"""The compiled search (planner/kernel.py) against the Python reference (planner/search.py,
expansion.py, heuristics.py): on the committed benchmark problems (generated and recorded in
closed loop) both engines must find the same optimal cost, the same action sequence, and
expand and generate exactly the same number of nodes, for every variant."""

import math
import time
from pathlib import Path

import pytest

from planner import kernel
from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import astar
from planner.serialize import load_problems
from planner.variants import _SPEC, make_planner
from runner.bench.generate import DEFAULT_PATH

RECORDED = Path(DEFAULT_PATH).with_name("recorded_problems.jsonl.gz")
PARAMS = PlannerParams()

pytestmark = pytest.mark.skipif(not kernel.HAVE_NUMBA, reason="numba missing: nothing to compare")


def _solve(problem, variant, engine, max_expansions=20000):
    obs = problem.observation
    sc = build_scene(obs, FrenetFrame(obs.reference_path), PARAMS)
    sel, heur = _SPEC[variant]
    return astar(sc, sel, heur, engine=engine, max_expansions=max_expansions)


def _compare(problems, variant, max_expansions=20000):
    diffs = []
    found = 0
    for pr in problems:
        a = _solve(pr, variant, "python", max_expansions)
        b = _solve(pr, variant, "kernel", max_expansions)
        ga = a.goal.g if a.goal else None
        gb = b.goal.g if b.goal else None
        same_cost = (ga is None and gb is None) or (
            ga is not None and gb is not None and math.isclose(ga, gb, rel_tol=1e-12, abs_tol=1e-12)
        )
        same_path = [(n.action, n.k, n.lane, n.target) for n in a.path] == [
            (n.action, n.k, n.lane, n.target) for n in b.path
        ]
        states_a = [(n.s, n.d, n.v, n.a) for n in a.path]
        states_b = [(n.s, n.d, n.v, n.a) for n in b.path]
        close = len(states_a) == len(states_b) and all(
            math.isclose(x, y, rel_tol=0, abs_tol=1e-9) for sa, sb in zip(states_a, states_b) for x, y in zip(sa, sb)
        )
        counts = (a.nodes_expanded, a.nodes_generated, a.timed_out) == (b.nodes_expanded, b.nodes_generated, b.timed_out)
        if not (same_cost and same_path and close and counts):
            diffs.append((pr.id, ga, gb, a.nodes_expanded, b.nodes_expanded))
        found += ga is not None
    return diffs, found


GENERATED = load_problems(DEFAULT_PATH)


@pytest.mark.parametrize("variant", ["proposed", "proposed-h0", "baseline"])
def test_kernel_equals_reference_on_generated_problems(variant):
    problems = GENERATED[::3]  # 70 problems, every category
    diffs, found = _compare(problems, variant)
    assert not diffs, diffs[:5]
    assert found >= len(problems) - 3  # the comparison is about real plans, not empty searches


def test_kernel_equals_reference_for_passive_on_small_problems():
    problems = GENERATED[::15]
    diffs, _ = _compare(problems, "passive", max_expansions=3000)
    assert not diffs, diffs[:5]


def test_kernel_equals_reference_on_recorded_closed_loop_problems():
    problems = load_problems(RECORDED)[::4]
    for variant in ("proposed", "baseline"):
        diffs, found = _compare(problems, variant)
        assert not diffs, (variant, diffs[:5])
        assert found >= 0.9 * len(problems)


def test_kernel_budget_and_deadline_end_the_search():
    pr = next(p for p in GENERATED if 500 < _solve(p, "proposed-h0", "kernel").nodes_expanded < 20000)
    full = _solve(pr, "proposed-h0", "kernel")
    assert full.goal is not None
    cut = _solve(pr, "proposed-h0", "kernel", max_expansions=50)
    assert cut.goal is None and cut.timed_out and cut.nodes_expanded == 50
    obs = pr.observation
    sc = build_scene(obs, FrenetFrame(obs.reference_path), PARAMS)
    sel, heur = _SPEC["proposed-h0"]
    late = astar(sc, sel, heur, deadline_s=time.perf_counter() - 1.0, engine="kernel")
    assert late.goal is None and late.timed_out and late.nodes_expanded == 0


def test_planner_uses_the_kernel_and_python_engine_can_be_forced(monkeypatch):
    pr = next(p for p in GENERATED if p.category == "free_road")
    params = PlannerParams(deadline_ms=1e6)
    fast = make_planner("proposed", params).plan(pr.observation)
    monkeypatch.setenv("GBMP_ENGINE", "python")
    slow = make_planner("proposed", params).plan(pr.observation)
    assert not fast.fallback and not slow.fallback
    assert math.isclose(fast.cost, slow.cost, rel_tol=1e-12)
    assert [b.action for b in fast.behavior] == [b.action for b in slow.behavior]


def test_the_kernel_repeats_the_frames_minimum_stretch():
    """kernel._MIN_STRETCH is a compile-time constant of the cached kernels; it must equal the
    value every Python conversion uses."""
    from planner import frenet, kernel

    assert kernel._MIN_STRETCH == frenet.MIN_STRETCH
