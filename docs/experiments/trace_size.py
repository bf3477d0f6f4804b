"""Trace sizes, CSV (the format before 2026-12-20) against parquet, on a sample of the default suite.

    python docs/experiments/trace_size.py OUT_DIR [EVERY]

Runs every EVERY-th run (default 41: variants are innermost, so each is sampled) of the default
suite crossed with the reference batch's variants (proposed, proposed-h0, baseline, sumo), two
at a time, with the others sidecar kept at every step, and writes each trace four ways from the
same run:
- csv: steps, others every 0.5 s, plans every 1 s, as CSV (what runs wrote before);
- parquet: steps, others every 0.2 s, plans every 0.5 s (what runs write now);
- parquet_0.1: the same with others at every step (the smoothest replay);
- parquet_0.5: others every 0.5 s and plans every 1 s (the old content, new format).
Prints the bytes of each per simulated second and the whole reference batch extrapolated by its
simulated time (results/reference/runs.csv).
"""

from __future__ import annotations

import json
import sys
from dataclasses import replace
from multiprocessing import Pool
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
VARIANTS = ("proposed", "proposed-h0", "baseline", "sumo")


def _on_grid(t: np.ndarray, period: float, t0: float = 0.0) -> np.ndarray:
    k = (t - t0) / period
    return np.isclose(k, np.round(k), atol=1e-6)


def _sizes(job: tuple[str, str, int, str, str, float]) -> dict:
    scenario_path, run, seed, variant, out, scale = job
    from runner.eval.traces import trace_files, write_trace
    from runner.sim import recording
    from runner.sim.loop import run_scenario, write_steps
    from runner.sim.recording import figure3_steps
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import scenario_with

    recording.OTHERS_PERIOD_S = 0.1  # keep every step; each format thins below
    sc = scenario_with(load_manifest(scenario_path), seed, scale)
    res = run_scenario(sc, variant, seed, Path(out) / "work", run_name=run)
    sim_s = float(res.steps["t"].iloc[-1] - res.steps["t"].iloc[0]) if len(res.steps) else 0.0
    fig3 = figure3_steps(res.steps["t"].to_numpy())
    o, p = res.others, res.plans
    ot = o["t"].to_numpy(dtype=float)
    pt = p["t_plan"].to_numpy(dtype=float)
    p0 = float(pt[0]) if len(pt) else 0.0
    versions = {
        "csv": (".csv", _on_grid(ot, 0.5), _on_grid(pt, 1.0, p0)),
        "parquet": (".parquet", _on_grid(ot, 0.2), _on_grid(pt, 0.5, p0)),
        "parquet_0.1": (".parquet", np.ones(len(ot), bool), _on_grid(pt, 0.5, p0)),
        "parquet_0.5": (".parquet", _on_grid(ot, 0.5), _on_grid(pt, 1.0, p0)),
    }
    row = {"run": run, "seed": seed, "variant": variant, "sim_s": sim_s, "status": res.status}
    for name, (suffix, o_keep, p_keep) in versions.items():
        o_keep = o_keep | np.isin(np.round(ot, 6), list(fig3))
        path = Path(out) / name / f"{run}__{seed}__{variant}{suffix}"
        if name == "parquet":
            write_steps(replace(res, others=o[o_keep], plans=p[p_keep]), path)  # what a run writes
        else:
            sides = {"others": o[o_keep], "plans": p[p_keep]}
            write_trace(path, res.steps, sides, {"network": str(sc.network)})
        row[name] = sum(f.stat().st_size for f in trace_files(path))
    return row


def main() -> None:
    out = Path(sys.argv[1])
    every = int(sys.argv[2]) if len(sys.argv) > 2 else 41
    sys.path.insert(0, str(ROOT))
    from sumo_scenarios.suite import default_suite_path, expand, load_suite

    jobs = [
        (str(s.scenario_path), s.run_name, int(s.seed), v, str(out), float(s.traffic_scale))
        for s, v in expand(load_suite(default_suite_path()), list(VARIANTS))
    ][::every]
    out.mkdir(parents=True, exist_ok=True)
    log = out / "sizes.jsonl"  # one row per finished run; a rerun skips those
    done = (
        {(r["run"], r["seed"], r["variant"]) for r in map(json.loads, log.read_text().splitlines())}
        if log.exists()
        else set()
    )
    todo = [j for j in jobs if (j[1], j[2], j[3]) not in done]
    with Pool(2) as pool, log.open("a") as f:
        for row in pool.imap_unordered(_sizes, todo, chunksize=1):
            f.write(json.dumps(row) + "\n")
            f.flush()
    df = pd.DataFrame([json.loads(ln) for ln in log.read_text().splitlines()])
    ref = pd.read_csv(ROOT / "results" / "reference" / "runs.csv")
    total_s = float(ref["sim_time_s"].sum())
    print(f"{len(df)} runs, {df['sim_s'].sum():.0f} s simulated; reference: {len(ref)} runs, {total_s:.0f} s")
    for name in ("csv", "parquet", "parquet_0.1", "parquet_0.5"):
        per_s = df[name].sum() / df["sim_s"].sum()
        print(
            f"{name:12s} {per_s / 1e3:7.2f} kB per simulated s -> reference {per_s * total_s / 1e6:7.1f} MB"
        )


if __name__ == "__main__":
    main()
