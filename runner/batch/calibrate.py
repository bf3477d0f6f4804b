"""Calibration of the generated suite: every base scenario driven by SUMO's own driver.

`python -m runner.batch.calibrate [--suite default|generalization] [--out DIR] [--workers N]` is
sumo_scenarios.build_suite's command line with the calibration that needs the closed loop (this
module imports the runner; sumo_scenarios does not). See sumo_scenarios/build_suite.py for what
is generated.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from sumo_scenarios.build_suite import (
    CALIBRATION_SEEDS,
    MIN_RUNS_PER_CATEGORY,
    SCALES,
    SCENARIOS_DIR,
    SUITE_RUNS,
    Base,
    SuitePlan,
)
from sumo_scenarios.build_suite import main as build_main


@dataclass(frozen=True)
class Drive:
    """One calibration run: SUMO's own driver on a base at (seed, scale)."""

    seed: int
    scale: float
    ok: bool
    sim_time_s: float
    reason: str


def _drive_base(args: tuple[str, str, tuple[int, ...]]) -> tuple[str, list[Drive]]:
    """Worker: all calibration runs of one base (one libsumo simulation at a time per process)."""
    import tempfile

    from runner.sim.loop import run_scenario
    from sumo_scenarios.manifest import load_manifest

    name, manifest, seeds = args
    sc = load_manifest(manifest)
    drives = []
    for seed in seeds:
        for scale in SCALES:
            with tempfile.TemporaryDirectory() as tmp:
                o = run_scenario(sc, "sumo", seed, Path(tmp), traffic_scale=scale)
            ok = o.goal_reached and not o.collision_events
            drives.append(Drive(seed, scale, ok, o.sim_time_s, "goal" if ok else f"{o.status}: {o.reason}"))
    return name, drives


def drive_all(
    bases: list[Base], root: Path, workers: int = 2, seeds: tuple[int, ...] = CALIBRATION_SEEDS
) -> dict[str, list[Drive]]:
    """Every base at every seeds x SCALES with runner.sim.loop's variant `sumo`, with the
    manifest's duration_s (DURATION_S), in `workers` processes. ok = goal reached and no
    collision (SUMO's or the runner's box check). The runner (libsumo) is imported in the
    workers only: the rest of this module needs only sumolib."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    jobs = [(b.name, str(root / SCENARIOS_DIR / b.name / "scenario.toml"), seeds) for b in bases]
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        return dict(pool.map(_drive_base, jobs))


def passes(drives: list[Drive], k: int) -> bool:
    return all(d.ok for d in drives if d.seed in CALIBRATION_SEEDS[:k])


def choose_seeds(bases: list[Base], drives: dict[str, list[Drive]]) -> dict[str, int]:
    """Seeds per category (k of CALIBRATION_SEEDS): every category >= MIN_RUNS_PER_CATEGORY runs,
    the total in SUITE_RUNS, as balanced across categories as possible; a base is kept only if
    all its runs at those seeds passed."""
    import itertools

    cats = sorted({b.loc.category for b in bases})
    runs_at = {
        c: {
            k: len(SCALES) * k * sum(1 for b in bases if b.loc.category == c and passes(drives[b.name], k))
            for k in range(1, len(CALIBRATION_SEEDS) + 1)
        }
        for c in cats
    }
    best: tuple[float, dict[str, int]] | None = None
    for ks in itertools.product(range(1, len(CALIBRATION_SEEDS) + 1), repeat=len(cats)):
        runs = [runs_at[c][k] for c, k in zip(cats, ks)]
        if min(runs) < MIN_RUNS_PER_CATEGORY or not SUITE_RUNS[0] <= sum(runs) <= SUITE_RUNS[1]:
            continue
        spread = max(runs) - min(runs) - 0.01 * sum(runs)
        if best is None or spread < best[0]:
            best = (spread, dict(zip(cats, ks)))
    if best is None:
        raise SystemExit(
            f"no seed choice gives {SUITE_RUNS} runs with >= {MIN_RUNS_PER_CATEGORY} per category: "
            f"{runs_at}; add locations to PLAN"
        )
    return best[1]


def calibrate(plan: SuitePlan, bases: list[Base], root: Path, log: list[str], workers: int = 2) -> list[Base]:
    """Drive all calibration runs, choose the seeds (the plan's, else `choose_seeds`), drop bases
    that failed at any of those seeds."""
    seeds = plan.seeds if plan.seeds is not None else CALIBRATION_SEEDS
    drives = drive_all(bases, root, workers, seeds)
    if plan.seeds is None:
        ks = choose_seeds(bases, drives)
        chosen = {c: CALIBRATION_SEEDS[:k] for c, k in ks.items()}
    else:
        chosen = {b.loc.category: plan.seeds for b in bases}
    kept: list[Base] = []
    for b in bases:
        mine = [d for d in drives[b.name] if d.seed in chosen[b.loc.category]]
        bad = [d for d in mine if not d.ok]
        if bad:
            d = bad[0]
            log.append(f"{b.name}: removed (seed {d.seed} x{d.scale:g}: {d.reason})")
            continue
        worst = max(d.sim_time_s for d in mine)
        log.append(
            f"{b.name}: SUMO's driver reaches the goal in all {len(mine)} runs "
            f"(slowest {worst:.1f} s of {b.duration_s:.0f} s)"
        )
        kept.append(dataclasses.replace(b, seeds=chosen[b.loc.category]))
    return kept


def main(argv: list[str] | None = None) -> int:
    return build_main(argv, calibrate)


if __name__ == "__main__":
    raise SystemExit(main())
