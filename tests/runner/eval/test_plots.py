"""Plots: files are written, non-trivial, and the axes hold the trace's data."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from runner.eval.plots import (
    choose_figure3_run,
    figure3_instants,
    make_plots,
    plot_comfort_boxplots,
    plot_figure3,
    plot_runtime_histograms,
)
from runner.eval.report import build_report
from tests.runner.eval.test_report import make_trace, run_row, write_run_dir

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _is_png(path, min_bytes=10_000) -> bool:
    return path.is_file() and path.stat().st_size > min_bytes and path.read_bytes()[:8] == PNG_MAGIC


def _turn_trace() -> pd.DataFrame:
    """18 s: slows from 8 to ~2 m/s, then accelerates; turns left by 90 deg between 6 and 12 s."""
    tr = make_trace(n=181, v0=8.0, amp=1.0, period_s=18.0)
    tr["a"] = -1.0 * np.sin(2 * np.pi * tr["t"] / 12.0)
    dt = 0.1
    v = 8.0 + np.concatenate(([0.0], np.cumsum(tr["a"].to_numpy()[1:] * dt)))
    yaw = np.where((tr["t"] > 6) & (tr["t"] <= 12), (np.pi / 2) / 6.0, 0.0)
    h = np.cumsum(yaw * dt)
    tr["v"], tr["heading"], tr["yaw_rate"] = v, h, yaw
    tr["x"] = np.cumsum(v * np.cos(h) * dt)
    tr["y"] = np.cumsum(v * np.sin(h) * dt)
    return tr


def test_figure3_axes_hold_the_trace(tmp_path):
    tr = _turn_trace()
    out = tmp_path / "fig3.png"
    fig = plot_figure3(tr, out=out)
    assert _is_png(out)
    tops, ax_v, ax_a = fig.axes[:3], fig.axes[3], fig.axes[4]
    tv = ax_v.lines[0].get_xydata()
    np.testing.assert_allclose(tv[:, 1], tr["v"])
    np.testing.assert_allclose(ax_a.lines[0].get_ydata(), tr["a"])
    assert ax_v.get_xlim() == pytest.approx((0.0, 18.0))
    assert ax_v.get_ylim()[0] == 0.0 and ax_v.get_ylim()[1] >= tr["v"].max()
    # the paper's instants 6/11/16 s of 17.95 s, rescaled to this 18 s trace
    inst = figure3_instants(tr["t"].to_numpy())
    assert inst == pytest.approx((6.0 * 18 / 17.95, 11.0 * 18 / 17.95, 16.0 * 18 / 17.95))
    for ax, ti in zip(tops, inst, strict=True):
        i = int(np.argmin(np.abs(tr["t"] - ti)))
        cx, cy = np.mean(ax.get_xlim()), np.mean(ax.get_ylim())
        assert (cx, cy) == pytest.approx((tr["x"][i], tr["y"][i]), abs=1e-6)  # view centred on the ego
        assert len(ax.patches) == 1  # only the ego box
        driven = ax.lines[1].get_xydata()
        assert len(driven) == i + 1
    assert "only the ego is drawn" in " ".join(t.get_text() for t in fig.texts)


def test_figure3_draws_others_and_plans_when_present(tmp_path):
    tr = _turn_trace()
    others = pd.DataFrame(
        {"t": tr["t"], "id": "v1", "x": tr["x"] + 10, "y": tr["y"], "heading": tr["heading"]}
    )
    plans = pd.DataFrame(
        {"t_plan": 0.0, "t": np.arange(0, 10.0, 0.5), "x": np.arange(0, 10.0, 0.5) * 8, "y": 0.0}
    )
    fig = plot_figure3(tr, plans=plans, others=others)
    assert len(fig.axes[0].patches) == 2
    assert len(fig.axes[0].collections) == 1  # planned trajectory dots
    assert "only the ego" not in " ".join(t.get_text() for t in fig.texts)


def test_runtime_histograms_and_boxplots_written(tmp_path):
    rng = np.random.default_rng(1)
    rts = {"proposed": rng.lognormal(2.5, 0.5, 400), "passive": rng.lognormal(5.0, 0.5, 400)}
    fig = plot_runtime_histograms(rts, tmp_path / "h.png")
    assert _is_png(tmp_path / "h.png")
    assert len(fig.axes) == 2 and fig.axes[0].get_title(loc="left").startswith("proposed  (n = 400)")
    counts = sum(p.get_height() for p in fig.axes[1].patches)
    assert counts == 400
    runs = pd.DataFrame(
        [
            run_row(
                f"S{i}",
                1,
                v,
                category=c,
                jerk_sq_mean=rng.uniform(0, 0.1),
                accel_sq_mean=rng.uniform(0.2, 0.6),
            )
            for i in range(4)
            for v in ("proposed", "baseline")
            for c in ("intersection", "on_ramp")
        ]
    )
    for c in ("jerk_sq_mean", "accel_sq_mean"):
        runs[c] = runs[c].astype(float)
    fig = plot_comfort_boxplots(runs, tmp_path / "b.png")
    assert _is_png(tmp_path / "b.png")
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["intersection", "on_ramp"]


def test_make_plots_picks_intersection_proposed_and_falls_back_to_runs_csv(tmp_path):
    rows = [
        run_row("L", 1, "proposed"),
        run_row("X", 1, "proposed", category="intersection"),
        run_row("X", 1, "baseline", category="intersection"),
    ]
    tr = {
        ("L", 1, "proposed"): make_trace(),
        ("X", 1, "proposed"): _turn_trace(),
        ("X", 1, "baseline"): make_trace(),
    }
    rep = build_report(write_run_dir(tmp_path / "with", rows, tr))
    assert choose_figure3_run(rep.runs, [(f.scenario, f.seed, f.variant) for f in rep.figures]) == (
        "X",
        1,
        "proposed",
    )
    paths = make_plots(rep)
    assert set(paths) == {"figure3", "runtime_hist", "comfort_box"}
    assert all(_is_png(p) for p in paths.values())
    # no traces: histogram of per-run means from runs.csv, no Figure 3
    rep = build_report(write_run_dir(tmp_path / "without", rows))
    paths = make_plots(rep)
    assert "figure3" not in paths and _is_png(paths["runtime_hist"])
