"""`gbmp replay` and the report's replays, on traces of real closed-loop runs (libsumo)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from runner.cli import main as gbmp
from runner.eval.metrics import RUNS_COLUMNS, run_row
from runner.eval.replay import REPORT_MAX_BYTES, ReplayOptions, choose_replays, frame_times, render_replay
from runner.eval.traces import trace_file
from runner.sim.loop import run_scenario, write_steps
from tests.runner.conftest import PathFollower, make_scenario, write_obstacle_routes

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def runs(cross_net: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run folder: a left turn through traffic (goal) and a crash into a parked car."""
    d = tmp_path_factory.mktemp("replay_runs")
    turn = make_scenario(
        cross_net, ("WC", "CN"), lane=1, pos=150.0, speed=8.0, duration=60.0, vph=900.0, name="turn"
    )
    routes = write_obstacle_routes(d / "obst.rou.xml", ("WC", "CE"), 0, 120.0)
    crash = make_scenario(
        cross_net, ("WC", "CE"), pos=10.0, speed=10.0, duration=30.0, routes=routes, name="crash"
    )
    rows = []
    # SUMO's driver yields to the cross traffic; the scripted follower drives into the parked car
    for sc, category, variant in ((turn, "intersection", "sumo"), (crash, "lane_change", "proposed")):
        planner = PathFollower(speed_mps=10.0) if variant == "proposed" else None
        out = run_scenario(sc, variant, 1, d, planner=planner)
        write_steps(out, trace_file(d, sc.name, 1, variant))
        rows.append(run_row(out, sc.name, category, 1, variant))
    assert [r["status"] for r in rows] == ["ok", "collision"] and rows[0]["goal_reached"]
    pd.DataFrame(rows, columns=list(RUNS_COLUMNS)).to_csv(d / "runs.csv", index=False)
    return d


def _share(frame: Image.Image, rgb: tuple[int, int, int], tol: int = 12) -> float:
    px = np.asarray(frame.convert("RGB"), dtype=int)
    return float((np.abs(px - np.array(rgb)).max(axis=2) <= tol).mean())


def test_gif_has_five_frames_per_simulated_second_with_road_boxes_and_strip(
    runs: Path, tmp_path: Path
) -> None:
    trace = trace_file(runs, "turn", 1, "sumo")
    t0 = time.perf_counter()
    res = render_replay(trace, tmp_path / "turn.gif")
    wall = time.perf_counter() - t0
    steps = pd.read_parquet(trace)
    assert res.frames == len(frame_times(steps["t"].to_numpy(), 5.0)) >= 5 * res.sim_s
    assert res.sim_s > 15.0 and wall < res.sim_s  # faster than real time (the budget: 60 s per 60 s run)
    assert res.bytes == (tmp_path / "turn.gif").stat().st_size < REPORT_MAX_BYTES
    gif = Image.open(tmp_path / "turn.gif")
    assert gif.n_frames == res.frames and gif.info["duration"] == 200  # real time: 5 frames per second
    gif.seek(gif.n_frames // 2)
    frame = gif.convert("RGB")
    assert frame.size == (640, 512)
    assert _share(frame, (201, 201, 201)) > 0.02  # the lanes (ROAD_COLOR #c9c9c9)
    assert _share(frame, (238, 242, 230)) > 0.2  # the ground around them
    assert _share(frame, (214, 39, 40), tol=30) > 1e-4  # the ego's box and driven path
    assert _share(frame, (31, 95, 191), tol=30) > 1e-5  # other vehicles (900 veh/h)
    first, last = (np.asarray(gif_frame(tmp_path / "turn.gif", k)) for k in (0, res.frames - 1))
    # the progress bar: empty in the first frame, full in the last (its row below the map)
    bar_row = int(512 * (1 - 0.214))
    dark = np.array([85, 85, 85])
    assert (np.abs(first[bar_row, 60:580] - dark).max(axis=1) < 20).mean() < 0.05
    assert (np.abs(last[bar_row, 60:580] - dark).max(axis=1) < 20).mean() > 0.95


def gif_frame(path: Path, k: int) -> Image.Image:
    im = Image.open(path)
    im.seek(k)
    return im.convert("RGB")


def test_follow_mp4_and_the_cli(runs: Path, tmp_path: Path, capsys) -> None:
    trace = trace_file(runs, "turn", 1, "sumo")
    out = tmp_path / "turn.mp4"
    assert gbmp(["replay", str(trace), "-o", str(out), "--fps", "2", "--follow"]) == 0
    assert "per simulated second" in capsys.readouterr().out
    assert out.read_bytes()[4:8] == b"ftyp" and out.stat().st_size > 10_000
    res = render_replay(trace, tmp_path / "f.gif", ReplayOptions(fps=2.0, follow=True))
    assert res.frames >= 2 * res.sim_s


def test_bad_replay_input_is_one_line_and_exit_2(runs: Path, tmp_path: Path, capsys, monkeypatch) -> None:
    trace = trace_file(runs, "turn", 1, "sumo")
    for args, what in (
        ([str(trace), "-o", str(tmp_path / "x.avi")], ".gif or .mp4"),
        ([str(trace), "-o", str(tmp_path / "x.gif"), "--fps", "1"], "--fps"),
        ([str(tmp_path / "none.parquet"), "-o", str(tmp_path / "x.gif")], "step trace"),
    ):
        assert gbmp(["replay", *args]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and what in err[0]
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # as if it were not installed
    assert gbmp(["replay", str(trace), "-o", str(tmp_path / "x.mp4")]) == 2
    assert "imageio-ffmpeg" in capsys.readouterr().err
    assert not (tmp_path / "x.gif").exists()


def test_older_csv_trace_is_replayed_with_its_network_given(
    runs: Path, tmp_path: Path, cross_net, capsys
) -> None:
    steps = pd.read_parquet(trace_file(runs, "turn", 1, "sumo"))
    csv = trace_file(tmp_path, "turn", 1, "sumo", ".csv")
    csv.parent.mkdir(parents=True)
    steps.to_csv(csv, index=False)  # no metadata, no sidecars, a scenario name no manifest has
    assert gbmp(["replay", str(csv), "-o", str(tmp_path / "c.gif")]) == 2
    assert "--net" in capsys.readouterr().err
    assert gbmp(["replay", str(csv), "-o", str(tmp_path / "c.gif"), "--net", str(cross_net)]) == 0
    assert Image.open(tmp_path / "c.gif").n_frames >= 2 * (steps["t"].iloc[-1] - steps["t"].iloc[0])


def test_report_renders_the_failing_run_and_one_good_run_per_category(runs: Path) -> None:
    table = pd.read_csv(runs / "runs.csv", keep_default_na=False)
    table["goal_reached"] = table["goal_reached"].astype(str) == "True"
    assert choose_replays(table, lambda s, sd, v: True) == [
        ("crash", 1, "proposed", "collision"),
        ("turn", 1, "sumo", "good run (intersection)"),
    ]
    from runner.eval.commands import cmd_report

    assert cmd_report(argparse.Namespace(run_dir=str(runs))) == 0
    gifs = sorted((runs / "replays").glob("*.gif"))
    assert [g.name for g in gifs] == ["crash__1__proposed.gif", "turn__1__sumo.gif"]
    assert all(g.stat().st_size <= REPORT_MAX_BYTES for g in gifs)
    md = (runs / "report.md").read_text()
    assert "replays/crash__1__proposed.gif: collision" in md
    # the collision is drawn: from the contact on the ego's box is magenta
    crash = Image.open(gifs[0])
    crash.seek(crash.n_frames - 1)
    assert _share(crash.convert("RGB"), (214, 31, 214), tol=30) > 1e-4
