"""Plots of a batch run (matplotlib, Agg): the paper's Figure 3, runtime histograms, comfort boxes.

Every plot function takes data (DataFrames / arrays), returns the matplotlib Figure and, given
`out`, saves a PNG there; `make_plots(report)` writes them all into RUN_DIR/plots/.

Figure 3 (the left turn) shows, like the paper: a top view at three instants (the ego box, its
driven path, the planned trajectory if the trace has one) over the ego's velocity and acceleration.
Planned trajectories are looked for in the sidecar `plans` (runner.eval.traces:
`steps/<stem>.plans.parquet`, or .csv) with columns `t_plan, t, x, y` (t_plan = the cycle's
start time); other vehicles in the sidecar `others` with columns
`t, id, x, y, heading[, length, width]`, or in trace
columns `other_x, other_y, other_heading` (one vehicle: the leader / collider). Whatever is
missing is left out and the caption says so.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from planner.names import BUILTIN_PLANNERS, SUMO_VARIANT  # noqa: E402
from runner.eval import paper  # noqa: E402
from runner.eval.report import Report, load_trace, trace_path  # noqa: E402
from runner.eval.road import Road, draw_road, load_road, trace_network  # noqa: E402
from runner.eval.traces import read_sidecar  # noqa: E402
from runner.sim.collisions import box_from_front  # noqa: E402
from sumo_scenarios.errors import InputError  # noqa: E402

VARIANT_ORDER: tuple[str, ...] = (*BUILTIN_PLANNERS, SUMO_VARIANT)  # the paper's variants, the peers, SUMO
EGO_LENGTH_M, EGO_WIDTH_M = 5.0, 1.8
VIEW_HALF_M = 35.0
DPI = 120


def _num(df: pd.DataFrame, col: str) -> np.ndarray:
    if col not in df.columns:
        return np.full(len(df), np.nan)
    return pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)


def _order(variants: Sequence[str]) -> list[str]:
    known = [v for v in VARIANT_ORDER if v in variants]
    return known + sorted(v for v in variants if v not in VARIANT_ORDER)


def _save(fig: Figure, out: Path | None) -> Figure:
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI)
    return fig


def figure3_instants(t: np.ndarray) -> tuple[float, float, float]:
    """Three instants at the paper's relative positions (6, 11, 16 s of 17.95 s) of the trace."""
    t = t[np.isfinite(t)]
    if t.size == 0:
        return (0.0, 0.0, 0.0)
    t0, t1 = float(t.min()), float(t.max())
    f = [x / paper.FIGURE3_T_END_S for x in paper.FIGURE3_INSTANTS_S]
    return tuple(t0 + fi * (t1 - t0) for fi in f)  # type: ignore[return-value]


def _box(ax, x: float, y: float, h: float, length: float, width: float, color: str, z: int) -> None:
    if not all(math.isfinite(v) for v in (x, y, h)):
        return
    ax.add_patch(
        Polygon(
            box_from_front(x, y, h, length, width).corners(),
            closed=True,
            facecolor=color,
            edgecolor="black",
            lw=0.6,
            alpha=0.85,
            zorder=z,
        )
    )


def plot_figure3(
    steps: pd.DataFrame,
    title: str = "",
    out: Path | None = None,
    plans: pd.DataFrame | None = None,
    others: pd.DataFrame | None = None,
    instants: Sequence[float] | None = None,
    road: Road | None = None,
) -> Figure:
    """Top view at three instants over v(t) and a(t) (the paper's Figure 3) for one trace, on the
    lanes of `road` (runner.eval.road) where given.

    Axes: fig.axes[0:3] top views, fig.axes[3] velocity, fig.axes[4] acceleration.
    """
    t, x, y, h = _num(steps, "t"), _num(steps, "x"), _num(steps, "y"), _num(steps, "heading")
    v, a = _num(steps, "v"), _num(steps, "a")
    inst = tuple(instants) if instants is not None else figure3_instants(t)
    if others is None and {"other_x", "other_y"} <= set(steps.columns):
        others = _others_from_trace(steps, t)
    fig = plt.figure(figsize=(12, 7.2))
    gs = fig.add_gridspec(3, 3, height_ratios=[2.2, 1, 1], hspace=0.55, wspace=0.25)
    tops = [fig.add_subplot(gs[0, i]) for i in range(3)]
    ax_v = fig.add_subplot(gs[1, :])
    ax_a = fig.add_subplot(gs[2, :], sharex=ax_v)
    for k, (ax, ti) in enumerate(zip(tops, inst, strict=False), start=1):
        i = int(np.nanargmin(np.abs(t - ti))) if np.isfinite(t).any() else 0
        _draw_top_view(ax, k, t, x, y, h, i, plans, others, road)
    _draw_profiles(ax_v, ax_a, t, v, a, inst)
    fig.suptitle(
        title or "Figure 3 (cf. paper): top view at three instants, velocity and acceleration", fontsize=11
    )
    fig.text(
        0.5,
        0.005,
        _figure3_caption(plans, others, road),
        ha="center",
        va="bottom",
        fontsize=8,
        style="italic",
    )
    return _save(fig, out)


def _others_from_trace(steps: pd.DataFrame, t: np.ndarray) -> pd.DataFrame:
    """The one other vehicle of the trace's other_* columns, in the `others` sidecar's form."""
    return pd.DataFrame(
        {
            "t": t,
            "id": steps.get("other_id", pd.Series("other", index=steps.index)),
            "x": _num(steps, "other_x"),
            "y": _num(steps, "other_y"),
            "heading": _num(steps, "other_heading"),
        }
    )


def _draw_top_view(
    ax,
    k: int,
    t: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    h: np.ndarray,
    i: int,
    plans: pd.DataFrame | None,
    others: pd.DataFrame | None,
    road: Road | None,
) -> None:
    """Figure 3's top view number k at trace sample i: the road, the driven path, the ego box,
    the latest plan by then and the other vehicles at that time, centred on the ego."""
    if road is not None:
        draw_road(ax, road)
    ax.plot(x, y, color="0.55", lw=1.0, label="driven path (whole run)")
    ax.plot(x[: i + 1], y[: i + 1], color="tab:red", lw=1.6, label="driven so far")
    _box(ax, x[i], y[i], h[i], EGO_LENGTH_M, EGO_WIDTH_M, "tab:red", 5)
    if plans is not None and len(plans):
        tp = _num(plans, "t_plan")
        cycles = np.unique(tp[np.isfinite(tp) & (tp <= t[i] + 1e-9)])
        if cycles.size:
            sel = plans[np.isclose(tp, cycles[-1])]
            ax.scatter(
                _num(sel, "x"),
                _num(sel, "y"),
                c=_num(sel, "t"),
                cmap="autumn_r",
                s=9,
                zorder=6,
                label="planned trajectory",
            )
    if others is not None and len(others):
        to = _num(others, "t")
        sel = others[np.isclose(to, t[i], atol=1e-6)]
        for _, r in sel.iterrows():
            _box(
                ax,
                float(r["x"]),
                float(r["y"]),
                float(r.get("heading", np.nan)),
                float(r.get("length", EGO_LENGTH_M)),
                float(r.get("width", EGO_WIDTH_M)),
                "tab:blue",
                4,
            )
    if math.isfinite(x[i]) and math.isfinite(y[i]):
        ax.set_xlim(x[i] - VIEW_HALF_M, x[i] + VIEW_HALF_M)
        ax.set_ylim(y[i] - VIEW_HALF_M, y[i] + VIEW_HALF_M)
    ax.set_aspect("equal", adjustable="box")
    ax.set_title(f"({k})  t = {t[i]:.1f} s", fontsize=10)
    ax.set_xlabel("x [m]")
    if k == 1:
        ax.set_ylabel("y [m]")
        ax.legend(fontsize=7, loc="upper left")
    ax.tick_params(labelsize=8)


def _draw_profiles(ax_v, ax_a, t: np.ndarray, v: np.ndarray, a: np.ndarray, inst: Sequence[float]) -> None:
    """Figure 3's v(t) and a(t) panels, the instants of the top views marked 1, 2, 3."""
    ax_v.plot(t, v, color="tab:blue", lw=1.4)
    ax_v.set_ylabel("v [m/s]")
    if np.isfinite(v).any():
        ax_v.set_ylim(0.0, max(1.0, float(np.nanmax(v))) * 1.1)
    ax_a.plot(t, a, color="tab:blue", lw=1.4)
    ax_a.set_ylabel("a [m/s²]")
    ax_a.set_xlabel("t [s]")
    for ax in (ax_v, ax_a):
        for k, ti in enumerate(inst, start=1):
            ax.axvline(ti, color="black", lw=0.8)
            ax.annotate(
                str(k), (ti, 1.0), xycoords=("data", "axes fraction"), ha="right", va="top", fontsize=8
            )
        ax.grid(alpha=0.3)
    if np.isfinite(t).any():
        ax_v.set_xlim(float(np.nanmin(t)), float(np.nanmax(t)))


def _figure3_caption(plans: pd.DataFrame | None, others: pd.DataFrame | None, road: Road | None) -> str:
    """What Figure 3 shows, and what it leaves out for want of data."""
    missing = [] if road is not None and len(road) else ["lanes not drawn (network not found)"]
    if plans is None or not len(plans):
        missing.append("planned trajectory not recorded")
    if others is None or not len(others):
        missing.append("other vehicles' positions not in the trace: only the ego is drawn")
    return "Ego (red box), driven path; " + (
        "; ".join(missing) if missing else "others blue, plan dots by time"
    )


def plot_runtime_histograms(
    runtimes_ms: Mapping[str, np.ndarray],
    out: Path | None = None,
    source: str = "per planning cycle (traces)",
) -> Figure:
    """One histogram per variant on a shared log-spaced runtime axis."""
    variants = [v for v in _order(list(runtimes_ms)) if np.asarray(runtimes_ms[v]).size]
    fig, axes = plt.subplots(
        max(1, len(variants)), 1, figsize=(8, 1.9 * max(1, len(variants)) + 0.6), sharex=True, squeeze=False
    )
    allv = np.concatenate([np.asarray(runtimes_ms[v], float) for v in variants]) if variants else np.zeros(0)
    allv = allv[np.isfinite(allv) & (allv > 0)]
    lo, hi = (max(float(allv.min()), 1e-3), float(allv.max())) if allv.size else (0.1, 1000.0)
    bins = np.geomspace(lo, hi * 1.0001 if hi > lo else lo * 10, 40)
    for ax, v in zip(axes[:, 0], variants, strict=False):
        r = np.asarray(runtimes_ms[v], float)
        r = r[np.isfinite(r) & (r > 0)]
        ax.hist(r, bins=bins, color="tab:blue", alpha=0.8)
        ax.axvline(float(np.mean(r)), color="tab:red", lw=1.2, label=f"mean {np.mean(r):.1f} ms")
        ax.axvline(float(np.max(r)), color="black", lw=1.0, ls="--", label=f"max {np.max(r):.1f} ms")
        ax.set_xscale("log")
        ax.set_ylabel("count")
        ax.set_title(f"{v}  (n = {r.size})", fontsize=9, loc="left")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("plan() runtime [ms]")
    if not variants:
        axes[0, 0].text(
            0.5, 0.5, "no runtimes recorded", ha="center", va="center", transform=axes[0, 0].transAxes
        )
    fig.suptitle(f"Planning runtime per variant, {source}", fontsize=10)
    fig.tight_layout()
    return _save(fig, out)


def plot_comfort_boxplots(runs: pd.DataFrame, out: Path | None = None) -> Figure:
    """Box plots of per-run mean squared jerk and acceleration, per variant, grouped by category."""
    runs = runs[np.isfinite(_num(runs, "jerk_sq_mean")) | np.isfinite(_num(runs, "accel_sq_mean"))]
    cats = sorted(runs["category"].astype(str).unique()) if len(runs) else []
    variants = _order(list(runs["variant"].astype(str).unique())) if len(runs) else []
    fig, axes = plt.subplots(2, 1, figsize=(max(8, 1.2 * len(cats) * max(1, len(variants)) * 0.5 + 3), 7))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    width = 0.8 / max(1, len(variants))
    for ax, col, label in (
        (axes[0], "jerk_sq_mean", "mean squared jerk [(m/s³)²]"),
        (axes[1], "accel_sq_mean", "mean squared accel. [(m/s²)²]"),
    ):
        for j, var in enumerate(variants):
            data, pos = [], []
            for i, cat in enumerate(cats):
                g = runs[(runs["variant"] == var) & (runs["category"].astype(str) == cat)]
                d = _num(g, col)
                d = d[np.isfinite(d)]
                if d.size:
                    data.append(d)
                    pos.append(i + (j - (len(variants) - 1) / 2) * width)
            if data:
                bp = ax.boxplot(
                    data,
                    positions=pos,
                    widths=width * 0.9,
                    patch_artist=True,
                    showfliers=False,
                    manage_ticks=False,
                    medianprops={"color": "black"},
                )
                for patch in bp["boxes"]:
                    patch.set_facecolor(colors[j % len(colors)])
                    patch.set_alpha(0.7)
                for p_, d in zip(pos, data, strict=True):  # every run as a dot: small groups stay visible
                    ax.scatter(np.full(d.size, p_), d, s=8, color="black", alpha=0.6, zorder=3)
                ax.plot([], [], color=colors[j % len(colors)], lw=6, alpha=0.7, label=var)
        vals = _num(runs, col)
        vals = vals[np.isfinite(vals)]
        if vals.size and vals.min() > 0 and vals.max() / vals.min() > 30:
            ax.set_yscale("log")  # e.g. SUMO's driver beside the planners: keep both readable
        ax.set_xticks(range(len(cats)))
        ax.set_xticklabels(cats)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    if variants:
        axes[0].legend(
            fontsize=8, ncol=len(variants), loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False
        )
    fig.suptitle("Comfort per run (dots), by category and variant", fontsize=10)
    fig.tight_layout()
    return _save(fig, out)


def choose_figure3_run(
    runs: pd.DataFrame, available: Sequence[tuple[str, int, str]]
) -> tuple[str, int, str] | None:
    """An intersection run of `proposed` with a trace, else any proposed run, else the first one."""
    avail = list(available)
    if not avail:
        return None
    cat = {
        (str(s), int(sd), str(v)): str(c)
        for s, sd, v, c in zip(runs["scenario"], runs["seed"], runs["variant"], runs["category"], strict=True)
    }
    for pred in (
        lambda k: k[2] == "proposed" and cat.get(k) == "intersection",
        lambda k: k[2] == "proposed",
        lambda k: True,
    ):
        hits = [k for k in avail if pred(k)]
        if hits:
            return hits[0]
    return None


def figure3_road(trace: Path, steps: pd.DataFrame) -> Road | None:
    """The lanes around a trace's path for Figure 3, or None when its network cannot be found."""
    x, y = _num(steps, "x"), _num(steps, "y")
    if not (np.isfinite(x).any() and np.isfinite(y).any()):
        return None
    try:
        net = trace_network(trace)
    except InputError:
        return None
    pad = 2 * VIEW_HALF_M
    return load_road(net, (np.nanmin(x) - pad, np.nanmin(y) - pad, np.nanmax(x) + pad, np.nanmax(y) + pad))


def make_plots(rep: Report, figure3_run: tuple[str, int, str] | None = None) -> dict[str, Path]:
    """All PNGs of a report into RUN_DIR/plots/; returns {name: path}."""
    out_dir = rep.run_dir / "plots"
    out_dir.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    key = figure3_run or choose_figure3_run(rep.runs, [(f.scenario, f.seed, f.variant) for f in rep.figures])
    if key is not None:
        tp = trace_path(rep.run_dir, *key)
        steps = load_trace(tp)
        if steps is not None:
            p = out_dir / "figure3.png"
            fig = plot_figure3(
                steps,
                f"Figure 3 (cf. paper): {key[0]} seed {key[1]}, {key[2]}",
                p,
                plans=read_sidecar(tp, "plans"),
                others=read_sidecar(tp, "others"),
                road=figure3_road(tp, steps),
            )
            plt.close(fig)
            paths["figure3"] = p
    rts = rep.cycle_runtimes()
    if any(r.size for r in rts.values()):
        fig = plot_runtime_histograms(rts, out_dir / "runtime_hist.png")
    else:
        fallback = {}
        for v, g in rep.runs.groupby("variant"):
            r = _num(g, "runtime_mean_ms")
            fallback[str(v)] = r[np.isfinite(r)]
        fig = plot_runtime_histograms(
            fallback, out_dir / "runtime_hist.png", source="per-run means (runs.csv)"
        )
    plt.close(fig)
    paths["runtime_hist"] = out_dir / "runtime_hist.png"
    fig = plot_comfort_boxplots(rep.runs, out_dir / "comfort_box.png")
    plt.close(fig)
    paths["comfort_box"] = out_dir / "comfort_box.png"
    return paths
