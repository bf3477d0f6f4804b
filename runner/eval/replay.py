"""`gbmp replay TRACE -o FILE.gif|FILE.mp4 [--fps N] [--follow]`: an animation of one run.

Each frame shows, from the trace and its sidecars (runner.eval.traces):
- the lanes of the run's network around the ego (runner.eval.road, sumolib shapes);
- the ego's box (red; magenta from a collision on) and its path driven so far;
- the other vehicles' boxes (blue; the collision partner magenta) from the `others` sidecar, the
  recorded instant nearest to the frame (recorded every 0.2 s: runner.sim.recording);
- the plan of the moment (the latest recorded cycle at or before the frame, from the frame on);
- a strip of v and a over t with a cursor, a progress bar, and t / v / a / status as text.
Frames are `1 / fps` simulated seconds apart and play at `fps`: the animation runs in real time.
The view is the whole driven path, or with `follow` a window of at least 2 x `view_half_m` that
re-centres (half a view ahead of the ego) whenever the ego leaves its inner half: a view that
moved every frame changed every pixel of every frame, a GIF 4 times as large (a10kw_onramp_1,
23 s at 5 frames per second: 1.5 MB against 0.38 MB re-centring, 0.23 MB in the fixed view).

Rendering is matplotlib's Agg canvas without pyplot. Everything but the moving artists is drawn
once per view and each frame restores that background and draws only them (blitting). GIFs are
written by Pillow with one palette for all frames (from the first, middle and last frame, no
dithering); each frame after the first keeps only its changed pixels (`_write_gif`). MP4 goes
through imageio-ffmpeg (optional: `pip install imageio-ffmpeg`, or the `video` extra).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

from runner.eval.plots import EGO_LENGTH_M, EGO_WIDTH_M
from runner.eval.road import draw_road, load_road, trace_network
from runner.eval.traces import read_meta, read_sidecar, read_trace
from runner.sim.collisions import box_from_front
from sumo_scenarios.errors import InputError

MIN_FPS = 2.0  # frames per simulated second a replay needs to be watched (below: a slide show)
MAX_FPS = 30.0
FIXED_MARGIN_M = 25.0  # road shown around the driven path in the fixed view
EGO_COLOR, OTHER_COLOR, HIT_COLOR, PLAN_COLOR = "#d62728", "#1f5fbf", "#d61fd6", "#ff9900"
SWATCHES = (EGO_COLOR, OTHER_COLOR, HIT_COLOR, PLAN_COLOR)
MAP_BOX = (0.0, 0.26, 1.0, 0.74)  # the top view in figure fractions; below it bar and strip


@dataclass(frozen=True)
class ReplayOptions:
    fps: float = 5.0  # frames per simulated second (and per second of playback)
    follow: bool = False
    width_px: int = 640  # multiples of 16 (video codecs' macro blocks)
    height_px: int = 512
    view_half_m: float = 40.0  # half width of the following view
    gif_colors: int = 64


@dataclass(frozen=True)
class ReplayResult:
    path: Path
    frames: int
    sim_s: float
    render_s: float
    bytes: int
    options: ReplayOptions = field(repr=False)


@dataclass(frozen=True)
class _Run:
    steps: pd.DataFrame
    others: pd.DataFrame | None
    plans: pd.DataFrame | None
    title: str
    network: Path


def _num(df: pd.DataFrame, col: str) -> np.ndarray:
    if col not in df.columns:
        return np.full(len(df), np.nan)
    return pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)


def load_run(trace: Path, net: Path | None = None) -> _Run:
    trace = Path(trace)
    steps = read_trace(trace)
    if steps is None or not len(steps) or not {"t", "x", "y", "heading"} <= set(steps.columns):
        raise InputError(
            trace, None, "a step trace (.parquet or .csv) with t, x, y, heading, written by gbmp run"
        )
    steps = steps[np.isfinite(_num(steps, "t")) & np.isfinite(_num(steps, "x"))].reset_index(drop=True)
    meta = read_meta(trace)
    who = (
        f"{meta['scenario']} seed {meta['seed']}, {meta['variant']}"
        if {"scenario", "seed", "variant"} <= set(meta)
        else trace.stem.replace("__", " ")
    )
    if meta.get("status"):
        who += f" ({meta['status']}: {meta.get('reason', '')})"
    others, plans = read_sidecar(trace, "others"), read_sidecar(trace, "plans")
    return _Run(steps, others, plans, who, trace_network(trace, net))


def frame_times(t: np.ndarray, fps: float) -> np.ndarray:
    """Frame instants every 1/fps s from the first sample to the last (the last always included)."""
    t0, t1 = float(np.min(t)), float(np.max(t))
    n = int(math.floor((t1 - t0) * fps + 1e-9))
    ts = t0 + np.arange(n + 1) / fps
    return ts if ts[-1] >= t1 - 1e-9 else np.append(ts, t1)


def _box(x: float, y: float, h: float, length: float, width: float) -> np.ndarray:
    return np.asarray(box_from_front(x, y, h, length, width).corners(), dtype=float)


class _Scene:
    """The figure and its moving artists; `frame(i)` draws frame i and returns its RGB pixels."""

    def __init__(self, run: _Run, opt: ReplayOptions) -> None:
        self.run, self.opt = run, opt
        s = run.steps
        self.t, self.x, self.y, self.h = _num(s, "t"), _num(s, "x"), _num(s, "y"), _num(s, "heading")
        self.v, self.a = _num(s, "v"), _num(s, "a")
        hits = np.nan_to_num(_num(s, "collisions")) + np.nan_to_num(_num(s, "collisions_geometric"))
        self.first_hit = int(np.argmax(hits > 0)) if (hits > 0).any() else None
        self.hit_id = (
            str(s["other_id"].iloc[self.first_hit]) if self.first_hit is not None and "other_id" in s else ""
        )
        self._index_others()
        dpi = 100
        self.fig = Figure(figsize=(opt.width_px / dpi, opt.height_px / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_axes(MAP_BOX)
        self.ax.set_xticks([])
        self.ax.set_yticks([])
        draw_road(self.ax, load_road(run.network, self._road_bbox()))
        self.ax.plot(self.x, self.y, color=EGO_COLOR, lw=0.6, alpha=0.35, zorder=2)
        self._strip()
        anim: dict[str, Any] = dict(animated=True)
        self.driven = self.ax.plot([], [], color=EGO_COLOR, lw=1.4, zorder=3, **anim)[0]
        self.plan = self.ax.plot([], [], color=PLAN_COLOR, lw=1.6, marker="o", ms=2.2, zorder=4, **anim)[0]
        self.others = PolyCollection(
            [], facecolors=OTHER_COLOR, edgecolors="black", linewidths=0.5, zorder=5, **anim
        )
        self.ax.add_collection(self.others, autolim=False)
        self.ego = Polygon(np.zeros((4, 2)), closed=True, fc=EGO_COLOR, ec="black", lw=0.6, zorder=6, **anim)
        self.ax.add_patch(self.ego)
        self.label = self.ax.text(
            0.01, 0.99, "", transform=self.ax.transAxes, va="top", ha="left", fontsize=8, zorder=7,
            bbox=dict(boxstyle="square,pad=0.25", fc="white", ec="none", alpha=0.8), **anim,
        )  # fmt: skip
        self.moving = [self.driven, self.plan, self.others, self.ego, self.label, self.cursor, self.bar]
        self.centre = (float(self.x[0]), float(self.y[0]))
        self._set_view(*self._look_ahead(0))
        self._draw_background()

    def _draw_background(self) -> None:
        self.canvas.draw()  # everything but the animated artists
        self.background = self.canvas.copy_from_bbox(self.fig.bbox)

    def _look_ahead(self, i: int) -> tuple[float, float]:
        """A following view's new centre: half the view ahead of the ego, along its heading."""
        d = 0.5 * self.opt.view_half_m
        return float(self.x[i] + d * math.cos(self.h[i])), float(self.y[i] + d * math.sin(self.h[i]))

    def _follow(self, i: int) -> None:
        """Re-centre the following view when the ego leaves its inner half (module docstring)."""
        cx, cy = self.centre
        if max(abs(self.x[i] - cx), abs(self.y[i] - cy)) > 0.5 * self.opt.view_half_m:
            self._set_view(*self._look_ahead(i))
            self._draw_background()

    def _index_others(self) -> None:
        o = self.run.others
        self.o_t = np.zeros(0)
        if o is None or not len(o) or not {"t", "x", "y", "heading"} <= set(o.columns):
            return
        t = np.round(_num(o, "t"), 6)
        order = np.argsort(t, kind="stable")
        t = t[order]
        cols = [_num(o, c)[order] for c in ("x", "y", "heading")]
        length = _num(o, "length")[order] if "length" in o else np.full(len(o), EGO_LENGTH_M)
        width = _num(o, "width")[order] if "width" in o else np.full(len(o), EGO_WIDTH_M)
        ids = o["id"].astype(str).to_numpy()[order] if "id" in o else np.full(len(o), "")
        self.o_t, starts = np.unique(t, return_index=True)
        sizes = (np.nan_to_num(length, nan=EGO_LENGTH_M), np.nan_to_num(width, nan=EGO_WIDTH_M))
        self.o_rows = np.split(np.column_stack((*cols, *sizes)), starts[1:])
        self.o_ids = np.split(ids, starts[1:])

    def _limits(self, cx: float, cy: float, hw: float, hh: float) -> tuple[float, float, float, float]:
        """The view around (cx, cy) of at least 2 hw x 2 hh metres, widened to the axes' pixel
        aspect so that one metre is as long across as up (no aspect adjustment by matplotlib)."""
        w_px, h_px = self.opt.width_px * MAP_BOX[2], self.opt.height_px * MAP_BOX[3]
        scale = max(hw / w_px, hh / h_px)  # metres per pixel
        return cx - scale * w_px, cy - scale * h_px, cx + scale * w_px, cy + scale * h_px

    def _fixed_limits(self) -> tuple[float, float, float, float]:
        x0, x1 = float(np.nanmin(self.x)), float(np.nanmax(self.x))
        y0, y1 = float(np.nanmin(self.y)), float(np.nanmax(self.y))
        m = FIXED_MARGIN_M
        return self._limits((x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2 + m, (y1 - y0) / 2 + m)

    def _road_bbox(self) -> tuple[float, float, float, float]:
        """What the views can show: the fixed view, or every following view along the path."""
        if not self.opt.follow:
            return self._fixed_limits()
        a0, b0, a1, b1 = self._limits(0.0, 0.0, self.opt.view_half_m, self.opt.view_half_m)
        pad = 2.0 * max(a1 - a0, b1 - b0)
        return (
            float(np.nanmin(self.x)) - pad,
            float(np.nanmin(self.y)) - pad,
            float(np.nanmax(self.x)) + pad,
            float(np.nanmax(self.y)) + pad,
        )

    def _set_view(self, cx: float, cy: float) -> None:
        if self.opt.follow:
            self.centre = (cx, cy)
            x0, y0, x1, y1 = self._limits(cx, cy, self.opt.view_half_m, self.opt.view_half_m)
        else:
            x0, y0, x1, y1 = self._fixed_limits()
        self.ax.set_xlim(x0, x1)
        self.ax.set_ylim(y0, y1)

    def _strip(self) -> None:
        ax = self.fig.add_axes((0.07, 0.065, 0.86, 0.13))
        t0, t1 = float(self.t[0]), float(self.t[-1])
        ax.plot(self.t, self.v, color="tab:blue", lw=1.0)
        ax.set_xlim(t0, max(t1, t0 + 0.1))
        ax.set_ylabel("v [m/s]", fontsize=7, color="tab:blue")
        ax.tick_params(labelsize=6)
        ax.set_xlabel("t [s]", fontsize=7, labelpad=0)
        ax2 = ax.twinx()
        ax2.plot(self.t, self.a, color="tab:orange", lw=0.8)
        ax2.set_ylabel("a [m/s²]", fontsize=7, color="tab:orange")
        ax2.tick_params(labelsize=6)
        self.cursor = ax.axvline(t0, color="black", lw=0.8, animated=True)
        bar = self.fig.add_axes((0.07, 0.205, 0.86, 0.018))
        bar.set_xlim(0.0, 1.0)
        bar.set_ylim(0.0, 1.0)
        bar.set_xticks([])
        bar.set_yticks([])
        bar.set_facecolor("#e6e6e6")
        self.bar = Rectangle((0.0, 0.0), 0.0, 1.0, color="#555555", animated=True)
        bar.add_patch(self.bar)
        self.fig.text(0.5, 0.232, self.run.title, ha="center", va="bottom", fontsize=7)

    def _others_at(self, t: float) -> tuple[list[np.ndarray], list[str]]:
        if not self.o_t.size:
            return [], []
        k = int(np.clip(np.searchsorted(self.o_t, t), 1, self.o_t.size - 1)) if self.o_t.size > 1 else 0
        if self.o_t.size > 1 and abs(self.o_t[k - 1] - t) <= abs(self.o_t[k] - t):
            k -= 1
        if abs(self.o_t[k] - t) > 0.5:  # nothing recorded near this instant
            return [], []
        rows = self.o_rows[k]
        return [_box(*r) for r in rows if np.isfinite(r[:3]).all()], [
            str(i) for i, r in zip(self.o_ids[k], rows, strict=True) if np.isfinite(r[:3]).all()
        ]

    def _plan_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        p = self.run.plans
        if p is None or not len(p) or "t_plan" not in p:
            return np.zeros(0), np.zeros(0)
        tp = _num(p, "t_plan")
        cycles = tp[tp <= t + 1e-6]
        if not cycles.size:
            return np.zeros(0), np.zeros(0)
        sel = (tp == cycles.max()) & (_num(p, "t") >= t - 1e-6)
        return _num(p, "x")[sel], _num(p, "y")[sel]

    def frame(self, t: float) -> np.ndarray:
        i = int(np.clip(np.searchsorted(self.t, t - 1e-6), 0, len(self.t) - 1))
        hit = self.first_hit is not None and i >= self.first_hit
        self.driven.set_data(self.x[: i + 1], self.y[: i + 1])
        self.plan.set_data(*self._plan_at(float(self.t[i])))
        boxes, ids = self._others_at(float(self.t[i]))
        self.others.set_verts(boxes)
        self.others.set_facecolor(
            [HIT_COLOR if hit and j == self.hit_id else OTHER_COLOR for j in ids] or OTHER_COLOR
        )
        self.ego.set_xy(_box(self.x[i], self.y[i], self.h[i], EGO_LENGTH_M, EGO_WIDTH_M))
        self.ego.set_facecolor(HIT_COLOR if hit else EGO_COLOR)
        text = f"t = {self.t[i]:5.1f} s   v = {self.v[i]:4.1f} m/s   a = {self.a[i]:+4.1f} m/s²"
        self.label.set_text(
            text + ("   COLLISION" + (f" with {self.hit_id}" if self.hit_id else "") if hit else "")
        )
        self.cursor.set_xdata([self.t[i], self.t[i]])
        span = float(self.t[-1] - self.t[0])
        self.bar.set_width((float(self.t[i] - self.t[0]) / span) if span > 0 else 1.0)
        if self.opt.follow:
            self._follow(i)
        self.canvas.restore_region(self.background)
        for a in self.moving:
            a.axes.draw_artist(a) if a.axes is not None else self.fig.draw_artist(a)
        return np.asarray(self.canvas.buffer_rgba())[:, :, :3].copy()


def _frames(run: _Run, opt: ReplayOptions) -> Iterator[np.ndarray]:
    scene = _Scene(run, opt)
    for t in frame_times(scene.t, opt.fps):
        yield scene.frame(float(t))


def _write_gif(frames: Iterator[np.ndarray], out: Path, opt: ReplayOptions) -> int:
    """One palette for all frames; every frame after the first stores only the pixels that changed,
    the others as the transparent index over the previous frame (disposal 1): the background
    costs bytes once, wherever on the frame the moving parts are."""
    from PIL import Image, ImageColor

    images = [Image.fromarray(f) for f in frames]
    if not images:
        return 0
    probe = [images[0], images[len(images) // 2], images[-1]]
    w, h = images[0].size
    strip = Image.new("RGB", (w, h * len(probe) + h // 2))
    for k, im in enumerate(probe):
        strip.paste(im, (0, k * h))
    # the moving parts' colours as large swatches: a few boxes' pixels would lose the vote
    # to the antialiased shades of the road (a collision's magenta became red)
    swatch = w // len(SWATCHES)
    for k, c in enumerate(SWATCHES):
        strip.paste(
            ImageColor.getrgb(c), (k * swatch, h * len(probe), (k + 1) * swatch, h * len(probe) + h // 2)
        )
    # the last palette index stays free: it marks "unchanged"
    palette = strip.quantize(
        colors=opt.gif_colors - 1, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    keep = opt.gif_colors - 1
    colors = (palette.getpalette() or [])[: 3 * keep]
    colors += [255, 255, 255] * (keep + 1 - len(colors) // 3)  # unused entries, then "unchanged"
    indexed, prev = [], None
    for im in images:
        idx = np.asarray(im.quantize(palette=palette, dither=Image.Dither.NONE))
        frame = idx.copy()
        if prev is not None:
            frame[idx == prev] = keep
        prev = idx
        p = Image.frombytes("P", im.size, np.ascontiguousarray(frame).tobytes())
        p.putpalette(colors)
        indexed.append(p)
    indexed[0].save(
        out,
        save_all=True,
        append_images=indexed[1:],
        duration=round(1000.0 / opt.fps),
        loop=0,
        optimize=False,
        disposal=1,
        transparency=keep,
    )
    return len(indexed)


def _write_mp4(frames: Iterator[np.ndarray], out: Path, opt: ReplayOptions) -> int:
    try:
        import imageio_ffmpeg
    except ImportError as e:
        raise InputError(
            out,
            "-o",
            f"imageio-ffmpeg installed for MP4 (pip install imageio-ffmpeg), or a .gif output ({e})",
        ) from e
    writer = imageio_ffmpeg.write_frames(
        str(out), (opt.width_px, opt.height_px), fps=opt.fps, codec="libx264", pix_fmt_out="yuv420p",
        macro_block_size=16, quality=6, ffmpeg_log_level="error",
    )  # fmt: skip
    writer.send(None)
    n = 0
    try:
        for f in frames:
            writer.send(np.ascontiguousarray(f))
            n += 1
    finally:
        writer.close()
    return n


def render_replay(
    trace: Path, out: Path, options: ReplayOptions = ReplayOptions(), net: Path | None = None
) -> ReplayResult:
    """Render `trace` into `out` (.gif or .mp4); InputError for a bad trace, output or option."""
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise InputError(out, "-o", "an output file ending in .gif or .mp4")
    if not (math.isfinite(options.fps) and MIN_FPS <= options.fps <= MAX_FPS):
        raise InputError(
            None, "--fps", f"frames per simulated second in [{MIN_FPS:g}, {MAX_FPS:g}], got {options.fps}"
        )
    run = load_run(trace, net)
    t0 = time.perf_counter()
    out.parent.mkdir(parents=True, exist_ok=True)
    write = _write_gif if suffix == ".gif" else _write_mp4
    n = write(_frames(run, options), out, options)
    sim_s = float(_num(run.steps, "t")[-1] - _num(run.steps, "t")[0])
    return ReplayResult(out, n, sim_s, time.perf_counter() - t0, out.stat().st_size, options)


REPORT_MAX_BYTES = 2_000_000  # per replay in RUN_DIR/replays/
FOLLOW_ABOVE_M = 250.0  # a good run's report replay follows the ego when its path spans more


def render_within(trace: Path, out: Path, max_bytes: int, options: ReplayOptions) -> ReplayResult:
    """`render_replay`, then smaller frames, fewer colours and fewer frames (not below MIN_FPS)
    until the file is at most `max_bytes`; the last attempt is kept if none fits."""
    attempts = [
        options,
        replace(options, width_px=512, height_px=416, gif_colors=32),
        replace(options, width_px=448, height_px=352, gif_colors=24, fps=max(MIN_FPS, options.fps / 2)),
        replace(options, width_px=384, height_px=304, gif_colors=16, fps=MIN_FPS),
    ]
    for opt in attempts:
        res = render_replay(trace, out, opt)
        if res.bytes <= max_bytes:
            break
    return res


def choose_replays(
    runs: pd.DataFrame, has_trace: Callable[[str, int, str], bool]
) -> list[tuple[str, int, str, str]]:
    """(scenario, seed, variant, why) of the runs `gbmp report` animates: every run that failed
    (status collision or error) or collided (a SUMO or box collision event), then one good run
    (status ok, goal reached) per category, a `proposed` one where there is one."""
    out: list[tuple[str, int, str, str]] = []
    coll = pd.to_numeric(runs["collisions"], errors="coerce").fillna(0) + pd.to_numeric(
        runs["collisions_geometric"], errors="coerce"
    ).fillna(0)
    bad = runs["status"].isin(("collision", "error")) | (coll > 0)
    for s, sd, v, st in zip(
        runs["scenario"][bad], runs["seed"][bad], runs["variant"][bad], runs["status"][bad], strict=True
    ):
        if has_trace(str(s), int(sd), str(v)):
            out.append((str(s), int(sd), str(v), str(st) if st != "ok" else "collided"))
    good = runs[(runs["status"] == "ok") & runs["goal_reached"].astype(bool) & ~bad]
    good = good.assign(_rank=(good["variant"] != "proposed").astype(int)).sort_values(
        ["category", "_rank", "scenario", "seed", "variant"], kind="stable"
    )
    for cat, g in good.groupby("category", sort=True):
        hit = next(
            (
                k
                for k in zip(g["scenario"], g["seed"], g["variant"], strict=True)
                if has_trace(str(k[0]), int(k[1]), str(k[2]))
            ),
            None,
        )
        if hit is not None:
            out.append((str(hit[0]), int(hit[1]), str(hit[2]), f"good run ({cat})"))
    return out


def report_replays(run_dir: Path, runs: pd.DataFrame) -> list[tuple[str, ReplayResult]]:
    """Render `choose_replays` into RUN_DIR/replays/<key>.gif, each at most REPORT_MAX_BYTES;
    a trace that cannot be rendered (no network found) is skipped with a note on stderr."""
    from runner.eval.traces import find_trace

    def has(s: str, sd: int, v: str) -> bool:
        return find_trace(run_dir, s, sd, v).is_file()

    done = []
    for s, sd, v, why in choose_replays(runs, has):
        trace = find_trace(run_dir, s, sd, v)
        steps = read_trace(trace)
        if steps is None or not len(steps):
            continue
        span = max(
            np.nanmax(_num(steps, "x")) - np.nanmin(_num(steps, "x")),
            np.nanmax(_num(steps, "y")) - np.nanmin(_num(steps, "y")),
        )
        # a failure is a local event: seen up close; a good run whole unless it is long
        opt = ReplayOptions(follow=bool(not why.startswith("good") or span > FOLLOW_ABOVE_M))
        try:
            res = render_within(trace, Path(run_dir) / "replays" / f"{trace.stem}.gif", REPORT_MAX_BYTES, opt)
        except InputError as e:
            print(f"replay of {trace.name} skipped: {e.describe()}", file=sys.stderr)
            continue
        done.append((why, res))
    return done


def cmd_replay(args: argparse.Namespace) -> int:
    opt = ReplayOptions(fps=float(args.fps), follow=bool(args.follow))
    res = render_replay(Path(args.trace), Path(args.out), opt, Path(args.net) if args.net else None)
    rate = res.frames / max(res.sim_s, 1e-9)
    print(
        f"wrote {res.path}: {res.frames} frames for {res.sim_s:.1f} s simulated ({rate:.1f} per simulated "
        f"second), {res.bytes / 1e6:.2f} MB, rendered in {res.render_s:.1f} s"
    )
    return 0
