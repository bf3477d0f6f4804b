"""`gbmp report RUN_DIR`: the report (runner.eval.report), its plots (runner.eval.plots) and replays of
the failing runs and of one good run per category (runner.eval.replay)."""

from __future__ import annotations

import argparse
from pathlib import Path

from runner.eval.plots import choose_figure3_run, make_plots
from runner.eval.replay import report_replays
from runner.eval.report import build_report, write_report


def cmd_report(args: argparse.Namespace) -> int:
    rep = build_report(Path(args.run_dir))
    paths = write_report(rep)
    key = choose_figure3_run(rep.runs, [(f.scenario, f.seed, f.variant) for f in rep.figures])
    pngs = make_plots(rep, key)
    if pngs:
        what = {
            "figure3": f"Figure 3 (cf. paper) for {key[0]} seed {key[1]}, {key[2]}" if key else "Figure 3",
            "runtime_hist": "plan() runtime histograms per variant",
            "comfort_box": "squared jerk / acceleration per run, by variant and category",
        }
        rel = "\n".join(f"- plots/{p.name}: {what.get(k, k)}" for k, p in pngs.items())
        rep_md = rep.markdown + f"## Plots\n\n{rel}\n"
        paths["report"].write_text(rep_md)
    replays = report_replays(rep.run_dir, rep.all_runs)
    if replays:
        listed = "\n".join(
            f"- replays/{r.path.name}: {why}, {r.frames} frames over {r.sim_s:.1f} s, {r.bytes / 1e6:.2f} MB"
            for why, r in replays
        )
        paths["report"].write_text(paths["report"].read_text() + f"\n## Replays\n\n{listed}\n")
    print(rep.markdown)
    print(
        f"wrote {paths['summary']}, {paths['report']}, {len(pngs)} plots in {rep.run_dir / 'plots'}, "
        f"{len(replays)} replays in {rep.run_dir / 'replays'}"
    )
    return 0
