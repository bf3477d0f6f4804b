"""runs.csv writing/resume, summary aggregation, and real batch runs (sumo variant)."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from runner.cli import main as gbmp
from runner.eval.metrics import (
    NONDETERMINISTIC_COLUMNS,
    RUNS_COLUMNS,
    SUMMARY_COLUMNS,
    compute_run_metrics,
    empty_row,
    summarize_runs,
)
from runner.eval.store import RunsCsv, read_keys, read_rows, upsert_row
from runner.eval.traces import read_trace
from tests.conftest import repo_env


def _row(scenario="s", seed=1, variant="sumo", category="lane_change", **kw):
    r = empty_row(scenario, category, seed, variant, kw.pop("status", "ok"), kw.pop("reason", "goal"), 1.5)
    r.update(kw)
    return r


# ---------------------------------------------------------------- runs.csv


def test_runs_csv_header_once_no_duplicates_and_round_trip(tmp_path):
    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        assert out.append(_row(seed=1, reason='says "hi", then, stops'))
        assert out.append(_row(seed=2, jerk_sq_mean=0.1 + 0.2))
        assert not out.append(_row(seed=1))  # duplicate key refused
    with RunsCsv(p) as out:  # reopen: header not repeated, keys remembered
        assert not out.append(_row(seed=2))
        assert out.append(_row(seed=3, variant="proposed"))
    lines = p.read_text().splitlines()
    assert lines[0] == ",".join(RUNS_COLUMNS) and sum(line.startswith("scenario,") for line in lines) == 1
    df = pd.read_csv(p)
    assert list(df.columns) == list(RUNS_COLUMNS)
    assert list(df["seed"]) == [1, 2, 3]
    assert df.loc[0, "reason"] == 'says "hi", then, stops'
    assert df.loc[1, "jerk_sq_mean"] == 0.1 + 0.2  # shortest repr round-trips exactly
    assert math.isnan(df.loc[0, "runtime_mean_ms"])
    assert read_keys(p) == {("s", 1, "sumo"), ("s", 2, "sumo"), ("s", 3, "proposed")}


def test_partial_last_line_is_dropped_before_appending(tmp_path):
    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        out.append(_row(seed=1))
    with open(p, "a") as f:
        f.write("s,lane_change,2,sumo,ok,go")  # a hard kill mid-write
    assert read_keys(p) == {("s", 1, "sumo")}
    with RunsCsv(p) as out:
        assert out.append(_row(seed=2))
    df = pd.read_csv(p)
    assert list(df["seed"]) == [1, 2] and list(df["status"]) == ["ok", "ok"]


def test_upsert_replaces_only_its_key(tmp_path):
    p = tmp_path / "runs.csv"
    upsert_row(p, _row(seed=1, reason="first"))
    upsert_row(p, _row(seed=2, reason="other"))
    upsert_row(p, _row(seed=1, reason="again"))
    df = pd.read_csv(p)
    assert sorted(zip(df["seed"], df["reason"], strict=True)) == [(1, "again"), (2, "other")]
    assert not (tmp_path / "runs.csv.tmp").exists()


def test_older_file_keeps_its_columns(tmp_path):
    from runner.eval.metrics import DESIGN_RUNS_COLUMNS

    p = tmp_path / "runs.csv"
    old_cols = [*DESIGN_RUNS_COLUMNS, "old_extra"]
    with RunsCsv(p, old_cols) as out:
        out.append({**_row(seed=1), "old_extra": "x"})
    with RunsCsv(p) as out:  # current columns differ; the file's header wins
        assert out.append(_row(seed=2))
    df = pd.read_csv(p, dtype=str, keep_default_na=False)
    assert (
        list(df.columns) == old_cols and list(df["old_extra"]) == ["x", ""] and list(df["seed"]) == ["1", "2"]
    )


def test_replace_keeps_other_rows_byte_for_byte_and_the_lock(tmp_path):
    from sumo_scenarios.errors import InputError

    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        for seed in (1, 2, 3):
            out.append(_row(seed=seed, status="error" if seed == 2 else "ok", reason=f"r{seed}, x"))
    before = p.read_text().splitlines()
    with RunsCsv(p) as out:
        assert out.statuses[("s", 2, "sumo")] == "error"
        out.replace(_row(seed=2, reason="goal"))
        with pytest.raises(InputError, match="locked"):  # the replacing file is locked too
            RunsCsv(p)
        assert not out.append(_row(seed=2)) and out.statuses[("s", 2, "sumo")] == "ok"
        assert out.append(_row(seed=4))  # appending goes on into the new file
    after = p.read_text().splitlines()
    assert after[:2] == before[:2] and after[3] == before[3] and after[2] != before[2]
    df = pd.read_csv(p)
    assert list(df["seed"]) == [1, 2, 3, 4] and df.loc[1, "status"] == "ok" and df.loc[1, "reason"] == "goal"
    assert not (tmp_path / "runs.csv.tmp").exists()


def test_kill_hook_values():
    from runner.batch.workers import parse_kill_hook
    from sumo_scenarios.errors import InputError

    assert parse_kill_hook(None) is None and parse_kill_hook("") is None
    assert parse_kill_hook("tiny_road__2__sumo") == ("tiny_road__2__sumo", 0)  # at worker start
    assert parse_kill_hook("tiny_road__2__sumo@0") == ("tiny_road__2__sumo", 0)
    assert parse_kill_hook("tiny_road__2__sumo@50") == ("tiny_road__2__sumo", 50)  # after step 50
    for bad in ("tiny_road__2__sumo@", "tiny_road__2__sumo@-3", "tiny_road__2__sumo@5s", "@5"):
        with pytest.raises(InputError, match="GBMP_TEST_KILL_RUN"):
            parse_kill_hook(bad)


def test_second_writer_is_refused(tmp_path):
    from sumo_scenarios.errors import InputError

    with RunsCsv(tmp_path / "runs.csv"):
        with pytest.raises(InputError, match="locked"):
            RunsCsv(tmp_path / "runs.csv")
    RunsCsv(tmp_path / "runs.csv").close()  # free again once the first writer is closed


def test_foreign_header_is_an_input_error(tmp_path):
    from sumo_scenarios.errors import InputError

    p = tmp_path / "runs.csv"
    p.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(InputError):
        read_rows(p)


# ---------------------------------------------------------------- summary


def test_summary_weights_runtime_by_plans_and_jerk_by_time():
    runs = pd.DataFrame(
        [
            _row(
                "a",
                1,
                "proposed",
                "on_ramp",
                plans=10,
                runtime_mean_ms=10.0,
                runtime_max_ms=50.0,
                sim_time_s=10.0,
                n_steps=101,
                jerk_sq_mean=1.0,
                accel_sq_mean=2.0,
                goal_reached=True,
                collisions=0,
                min_ttc_s=3.0,
            ),
            _row(
                "b",
                1,
                "proposed",
                "roundabout",
                plans=30,
                runtime_mean_ms=20.0,
                runtime_max_ms=40.0,
                sim_time_s=30.0,
                n_steps=301,
                jerk_sq_mean=3.0,
                accel_sq_mean=4.0,
                goal_reached=False,
                collisions=1,
                status="collision",
                min_ttc_s=1.0,
            ),
            _row("c", 1, "proposed", "roundabout", status="timeout", reason="wall clock"),
            _row("a", 1, "sumo", "on_ramp", sim_time_s=20.0, jerk_sq_mean=0.5, goal_reached=True),
        ]
    )
    s = summarize_runs(runs)
    assert list(s.columns) == list(SUMMARY_COLUMNS)
    allp = s[(s.variant == "proposed") & (s.category == "all")].iloc[0]
    assert allp.n_runs == 3 and allp.n_collision == 1 and allp.n_timeout == 1 and allp.n_ok == 1
    assert allp.runtime_mean_ms == pytest.approx((10 * 10 + 30 * 20) / 40)
    assert allp.runtime_max_ms == 50.0
    assert allp.jerk_sq_mean == pytest.approx((100 * 1 + 300 * 3) / 400)  # pooled jerk values
    assert allp.accel_sq_mean == pytest.approx((101 * 2 + 301 * 4) / 402)  # pooled samples
    assert allp.goal_rate == pytest.approx(1 / 3) and allp.collisions == 1 and allp.min_ttc_s == 1.0
    rb = s[(s.variant == "proposed") & (s.category == "roundabout")].iloc[0]
    assert rb.n_runs == 2 and rb.runtime_max_ms == 40.0
    sumo = s[(s.variant == "sumo") & (s.category == "all")].iloc[0]
    assert sumo.plans == 0 and math.isnan(sumo.runtime_mean_ms) and sumo.goal_rate == 1.0
    assert len(s) == 2 + 3  # two variant rows, three (variant, category) rows


# ---------------------------------------------------------------- real runs (sumo variant)


NODES = """<nodes>
    <node id="a" x="0" y="0"/> <node id="b" x="250" y="0"/> <node id="c" x="500" y="0"/>
</nodes>
"""
EDGES = """<edges>
    <edge id="e0" from="a" to="b" numLanes="2" speed="30"/>
    <edge id="e1" from="b" to="c" numLanes="2" speed="30"/>
</edges>
"""
MANIFEST = """format = 1
name = "tiny_road"
category = "lane_change"
network = "road.net.xml"
duration_s = 30.0
seed = 1

[ego]
route = ["e0", "e1"]
depart_lane = 0
depart_pos_m = 10.0
depart_speed_mps = 10.0
desired_speed_mps = 25.0

[traffic]
vehicles_per_hour = 1800
random_accel_mps2 = 1.0
"""


@pytest.fixture(scope="module")
def scenario_dir(tmp_path_factory) -> Path:
    """A 500 m two-lane road built with netconvert, with generated background traffic."""
    import sumo

    d = tmp_path_factory.mktemp("tiny_road")
    (d / "n.nod.xml").write_text(NODES)
    (d / "n.edg.xml").write_text(EDGES)
    subprocess.run(
        [
            str(Path(sumo.SUMO_HOME) / "bin" / "netconvert"),
            "--node-files",
            "n.nod.xml",
            "--edge-files",
            "n.edg.xml",
            "-o",
            "road.net.xml",
            "--no-turnarounds",
            "true",
            "--no-warnings",
            "true",
        ],
        cwd=d,
        check=True,
        capture_output=True,
    )
    (d / "scenario.toml").write_text(MANIFEST)
    return d


def _suite(tmp_path: Path, scenario_dir: Path, seeds: list[int]) -> Path:
    p = tmp_path / "tiny.toml"
    p.write_text(
        f'format = 1\nname = "tiny"\nvariants = ["sumo"]\n\n[[scenarios]]\npath = "{scenario_dir}"\n'
        f"seeds = {seeds}\n"
    )
    return p


def _runs(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "runs.csv", keep_default_na=False, dtype=str)


def _keys(df: pd.DataFrame) -> list[tuple[str, str, str]]:
    return list(zip(df["scenario"], df["seed"], df["variant"], strict=True))


@pytest.mark.sumo
def test_gbmp_run_writes_row_and_trace_that_recompute(scenario_dir, tmp_path, capsys):
    out = tmp_path / "run"
    assert (
        gbmp(
            [
                "run",
                str(scenario_dir / "scenario.toml"),
                "--variant",
                "sumo",
                "--seed",
                "2",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    line = capsys.readouterr().out
    assert "tiny_road seed 2 sumo" in line
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) == 1
    row = runs.iloc[0]
    assert row["status"] == "ok" and bool(row["goal_reached"]) and row["progress_m"] > 450
    steps = read_trace(out / "steps" / "tiny_road__2__sumo.parquet")
    assert steps["t"].iloc[-1] == pytest.approx(row["sim_time_s"])
    assert len(steps) == int(round((steps["t"].iloc[-1] - steps["t"].iloc[0]) / 0.1)) + 1  # every step
    m = compute_run_metrics(steps, 25.0)  # metrics are a pure function of the trace file
    for k, v in m.items():
        if k in runs.columns:
            assert row[k] == pytest.approx(v, nan_ok=True), k
    # a second run into the same folder adds its row; repeating a run replaces its row
    for seed in ("3", "2"):
        assert gbmp(["run", str(scenario_dir), "--variant", "sumo", "--seed", seed, "--out", str(out)]) == 0
    assert sorted(pd.read_csv(out / "runs.csv")["seed"]) == [2, 3]


@pytest.mark.sumo
def test_gbmp_run_input_errors_exit_2(scenario_dir, tmp_path, capsys):
    assert gbmp(["run", str(scenario_dir), "--variant", "nope", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "nope" in err and "sumo" in err
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "scenario.toml").write_text(
        MANIFEST.replace("duration_s = 30.0", "duration_s = -1.0").replace(
            '"road.net.xml"', f'"{scenario_dir / "road.net.xml"}"'
        )
    )
    assert gbmp(["run", str(bad), "--variant", "sumo", "--out", str(tmp_path / "y")]) == 2
    assert "duration_s" in capsys.readouterr().err
    assert (
        gbmp(
            [
                "batch",
                str(_suite(tmp_path, scenario_dir, [1])),
                "--variants",
                "sumo,bogus",
                "--out",
                str(tmp_path / "z"),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "bogus" in err and "sumo" in err
    assert not (tmp_path / "z").exists()


@pytest.mark.sumo
def test_same_seed_same_row_and_trace(scenario_dir, tmp_path):
    suite = _suite(tmp_path, scenario_dir, [1, 2])
    for name in ("a", "b"):
        assert gbmp(["batch", str(suite), "--out", str(tmp_path / name), "--workers", "2"]) == 0
    a, b = _runs(tmp_path / "a"), _runs(tmp_path / "b")
    a = a.sort_values("seed").reset_index(drop=True).drop(columns=list(NONDETERMINISTIC_COLUMNS))
    b = b.sort_values("seed").reset_index(drop=True).drop(columns=list(NONDETERMINISTIC_COLUMNS))
    assert list(a["status"]) == ["ok", "ok"]
    pd.testing.assert_frame_equal(a, b)
    for seed in (1, 2):
        f = f"steps/tiny_road__{seed}__sumo.parquet"
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes()
    # the same run in this process (the function both backends call) gives the same row
    from runner.batch.workers import run_one
    from sumo_scenarios.suite import load_suite

    spec = next(r for r in load_suite(suite).runs if r.seed == 2)
    with RunsCsv(tmp_path / "c" / "runs.csv") as out:
        out.append(run_one(spec, "sumo", tmp_path / "c", suite="tiny"))
    c = _runs(tmp_path / "c").drop(columns=list(NONDETERMINISTIC_COLUMNS))
    # cls is filled where runs.csv is summarised (a batch's end): the lone row has none yet
    assert c.loc[0, "cls"] == "" and a["cls"].astype(float).between(0.0, 1.0).all()
    a = a.drop(columns=["cls"])
    pd.testing.assert_frame_equal(c.drop(columns=["cls"]), a[a["seed"] == "2"].reset_index(drop=True))
    summary = pd.read_csv(tmp_path / "a" / "summary.csv")
    assert list(summary["category"]) == ["all", "lane_change"] and list(summary["n_runs"]) == [2, 2]


@pytest.mark.sumo
def test_killed_worker_becomes_error_row_and_batch_goes_on(scenario_dir, tmp_path, monkeypatch):
    # killed in the middle of the simulation (libsumo open), 5 s into a run of about 25 s
    monkeypatch.setenv("GBMP_TEST_KILL_RUN", "tiny_road__2__sumo@50")
    out = tmp_path / "k"
    assert (
        gbmp(["batch", str(_suite(tmp_path, scenario_dir, [1, 2, 3])), "--out", str(out), "--workers", "2"])
        == 0
    )
    df = _runs(out).set_index("seed")
    assert sorted(df.index) == ["1", "2", "3"]
    assert df.loc["2", "status"] == "error" and "SIGKILL" in df.loc["2", "reason"]
    # the log's last line, written by the hook just before the kill, is quoted in the reason
    assert "SIGKILL after simulation step 50 (t = " in df.loc["2", "reason"]
    assert float(df.loc["2", "wall_s"]) > 0
    assert df.loc["1", "status"] == "ok" and df.loc["3", "status"] == "ok"
    assert not (out / "steps" / "tiny_road__2__sumo.parquet").exists()
    assert (
        "logs/tiny_road__2__sumo.log" in df.loc["2", "reason"]
        and (out / "logs" / "tiny_road__2__sumo.log").exists()
    )
    s = pd.read_csv(out / "summary.csv")
    assert s.loc[0, "n_error"] == 1 and s.loc[0, "n_ok"] == 2


@pytest.mark.sumo
def test_resume_retries_error_rows_and_keeps_completed_ones(scenario_dir, tmp_path, monkeypatch):
    suite, out = _suite(tmp_path, scenario_dir, [1, 2, 3]), tmp_path / "e"
    monkeypatch.setenv("GBMP_TEST_KILL_RUN", "tiny_road__2__sumo@50")
    assert gbmp(["batch", str(suite), "--out", str(out), "--workers", "1"]) == 0
    before = (out / "runs.csv").read_text().splitlines()
    assert list(_runs(out)["status"]) == ["ok", "error", "ok"]
    traces = {s: (out / "steps" / f"tiny_road__{s}__sumo.parquet").stat().st_mtime_ns for s in (1, 3)}
    monkeypatch.delenv("GBMP_TEST_KILL_RUN")
    assert gbmp(["batch", str(suite), "--out", str(out), "--workers", "1", "--resume"]) == 0
    after = (out / "runs.csv").read_text().splitlines()
    df = _runs(out)
    assert _keys(df) == [("tiny_road", str(s), "sumo") for s in (1, 2, 3)]  # one row per key, in place
    assert list(df["status"]) == ["ok", "ok", "ok"] and df.loc[1, "reason"] == "goal"
    # the completed runs were not run again: their rows (wall_s included) and traces are untouched
    assert [after[0], after[1], after[3]] == [before[0], before[1], before[3]]
    assert {s: (out / "steps" / f"tiny_road__{s}__sumo.parquet").stat().st_mtime_ns for s in (1, 3)} == traces
    assert (out / "steps" / "tiny_road__2__sumo.parquet").exists()
    s = pd.read_csv(out / "summary.csv")
    assert s.loc[0, "n_ok"] == 3 and s.loc[0, "n_error"] == 0
    assert gbmp(["batch", str(suite), "--out", str(out), "--resume"]) == 0  # nothing left: no change
    assert (out / "runs.csv").read_text().splitlines() == after


@pytest.mark.sumo
def test_resume_retries_timeout_rows(scenario_dir, tmp_path):
    suite, out = _suite(tmp_path, scenario_dir, [1]), tmp_path / "rt"
    assert gbmp(["batch", str(suite), "--out", str(out), "--timeout", "0.05"]) == 1  # all runs failed
    assert list(_runs(out)["status"]) == ["timeout"]
    assert gbmp(["batch", str(suite), "--out", str(out), "--resume"]) == 0
    df = _runs(out)
    assert _keys(df) == [("tiny_road", "1", "sumo")] and list(df["status"]) == ["ok"]


@pytest.mark.sumo
def test_timeout_becomes_timeout_row(scenario_dir, tmp_path, capsys):
    out = tmp_path / "t"
    t0 = time.monotonic()
    assert (
        gbmp(["batch", str(_suite(tmp_path, scenario_dir, [1, 2])), "--out", str(out), "--timeout", "0.05"])
        == 1
    )
    assert "failed: all 2 runs ended in error or timeout" in capsys.readouterr().err
    assert time.monotonic() - t0 < 30
    df = _runs(out)
    assert list(df["status"]) == ["timeout", "timeout"]
    assert all("wall-clock limit" in r for r in df["reason"])


@pytest.mark.sumo
def test_resume_after_limit_runs_each_key_once(scenario_dir, tmp_path):
    suite, out = _suite(tmp_path, scenario_dir, [1, 2, 3, 4]), tmp_path / "r"
    assert gbmp(["batch", str(suite), "--out", str(out), "--limit", "2", "--workers", "1"]) == 0
    assert _keys(_runs(out)) == [("tiny_road", "1", "sumo"), ("tiny_road", "2", "sumo")]
    # a folder with runs is not silently appended to without --resume
    assert gbmp(["batch", str(suite), "--out", str(out)]) == 2
    before = (out / "runs.csv").read_text()
    assert gbmp(["batch", str(suite), "--out", str(out), "--resume"]) == 0
    after = (out / "runs.csv").read_text()
    assert after.startswith(before)  # appended, earlier rows untouched
    keys = _keys(_runs(out))
    assert sorted(keys) == [("tiny_road", str(s), "sumo") for s in (1, 2, 3, 4)] and len(set(keys)) == 4
    assert gbmp(["batch", str(suite), "--out", str(out), "--resume"]) == 0  # nothing left: no change
    assert (out / "runs.csv").read_text() == after


@pytest.mark.sumo
def test_sigint_leaves_valid_runs_csv_and_resume_completes(scenario_dir, tmp_path):
    suite, out = _suite(tmp_path, scenario_dir, list(range(1, 13))), tmp_path / "i"
    cmd = [sys.executable, "-m", "runner.cli", "batch", str(suite), "--out", str(out), "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=tmp_path, env=repo_env())
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if (out / "runs.csv").exists() and len((out / "runs.csv").read_text().splitlines()) >= 3:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    interrupted = proc.returncode == 130
    rows = _runs(out)
    assert 2 <= len(rows) <= 12 and set(rows["status"]) == {"ok"}
    assert (out / "runs.csv").read_text().endswith("\n")
    if interrupted:
        assert len(rows) < 12, err
        assert b"interrupted" in err
    r = subprocess.run(cmd + ["--resume"], capture_output=True, cwd=tmp_path, timeout=120, env=repo_env())
    assert r.returncode == 0, r.stderr
    keys = _keys(_runs(out))
    assert sorted(keys, key=lambda k: int(k[1])) == [("tiny_road", str(s), "sumo") for s in range(1, 13)]


def test_jobs_of_the_default_suite_run_the_variants_of_a_run_one_after_another(tmp_path):
    from runner.batch.commands import jobs_from_suite
    from sumo_scenarios.suite import VARIANTS, load_suite

    suite = load_suite()
    jobs = jobs_from_suite(suite, VARIANTS, tmp_path, 0.1)
    assert len(jobs) == len(suite.runs) * len(VARIANTS) >= 240 * len(VARIANTS)
    groups = [jobs[i : i + len(VARIANTS)] for i in range(0, len(jobs), len(VARIANTS))]
    for group, spec in zip(groups, suite.runs, strict=True):
        assert {(j.scenario, j.seed) for j in group} == {(spec.run_name, spec.seed)}
        assert tuple(j.variant for j in group) == VARIANTS
    assert {j.suite for j in jobs} == {"default"}
    # every key once: a variant of a run is never started apart from its siblings
    assert len({(j.scenario, j.seed) for j in jobs}) == len(groups)


@pytest.mark.sumo
def test_batch_rows_come_per_run_with_its_variants_and_name_the_suite(scenario_dir, tmp_path):
    suite = tmp_path / "pair.toml"
    suite.write_text(
        f'format = 1\nname = "pair"\nvariants = ["sumo", "baseline"]\n\n[[scenarios]]\n'
        f'path = "{scenario_dir}"\nseeds = [1, 2]\n'
    )
    out = tmp_path / "b"
    assert gbmp(["batch", str(suite), "--out", str(out), "--workers", "1"]) == 0
    df = _runs(out)  # one worker: rows in start order
    assert _keys(df) == [
        ("tiny_road", "1", "sumo"),
        ("tiny_road", "1", "baseline"),
        ("tiny_road", "2", "sumo"),
        ("tiny_road", "2", "baseline"),
    ]
    assert list(df["suite"]) == ["pair"] * 4 and set(df["status"]) == {"ok"}


@pytest.mark.sumo
@pytest.mark.slow
def test_ray_backend_gives_the_local_rows(scenario_dir, tmp_path, monkeypatch):
    pytest.importorskip("ray")
    monkeypatch.setenv("GBMP_TEST_KILL_RUN", "tiny_road__2__sumo")
    suite = _suite(tmp_path, scenario_dir, [1, 2, 3])
    assert gbmp(["batch", str(suite), "--out", str(tmp_path / "l"), "--workers", "2"]) == 0
    assert (
        gbmp(["batch", str(suite), "--out", str(tmp_path / "r"), "--workers", "2", "--backend", "ray"]) == 0
    )
    drop = [*NONDETERMINISTIC_COLUMNS, "reason"]
    local = _runs(tmp_path / "l").sort_values("seed").reset_index(drop=True)
    ray_ = _runs(tmp_path / "r").sort_values("seed").reset_index(drop=True)
    assert list(ray_["status"]) == ["ok", "error", "ok"] and "Worker" in ray_.loc[1, "reason"]
    pd.testing.assert_frame_equal(local.drop(columns=drop), ray_.drop(columns=drop))
    for seed in (1, 3):
        # the trace and its sidecars come back from the ray workers byte for byte
        for f in (f"tiny_road__{seed}__sumo{s}.parquet" for s in ("", ".others", ".plans")):
            assert (tmp_path / "l" / "steps" / f).read_bytes() == (tmp_path / "r" / "steps" / f).read_bytes()


@pytest.mark.sumo
def test_gbmp_run_traffic_scale_names_the_run_as_a_suite_does(scenario_dir, tmp_path, capsys):
    out = tmp_path / "scaled"
    args = ["run", str(scenario_dir), "--variant", "sumo", "--seed", "2", "--out", str(out)]
    assert gbmp([*args, "--traffic-scale", "1.5"]) == 0
    runs = pd.read_csv(out / "runs.csv")
    assert list(runs["scenario"]) == ["tiny_road@x1.5"] and runs["traffic_scale"].iloc[0] == 1.5
    assert (out / "steps" / "tiny_road@x1.5__2__sumo.parquet").exists()
    capsys.readouterr()
    assert gbmp([*args, "--traffic-scale", "-1"]) == 2
    assert "--traffic-scale" in capsys.readouterr().err


def test_forked_runs_find_the_batch_networks_already_read(tmp_path: Path) -> None:
    """The forkserver reads the networks the parent names (runner.batch.preload), so a run forked
    from it does not parse its SUMO network again (0.2-0.5 s per run). In a fresh interpreter:
    a forkserver already running in this one may have started with other networks."""
    import multiprocessing as mp

    from runner.batch.local import _job_networks
    from runner.batch.workers import RunJob

    if "forkserver" not in mp.get_all_start_methods():
        pytest.skip("no forkserver on this platform")
    scen = Path(__file__).resolve().parents[3] / "sumo_scenarios" / "scenarios" / "a10kw_lanechange_4"
    name = "a10kw_lanechange_4"
    job = RunJob(str(scen), name, name, "lane_change", 1, "proposed", 1.0, str(tmp_path))
    nets = _job_networks([job, job])
    assert nets == [str((scen / "../../networks/a10kw/osm.net.xml.gz").resolve())]
    script = f"""
import os
from runner.batch.local import PRELOAD_NETWORKS_ENV, _context
os.environ[PRELOAD_NETWORKS_ENV] = {nets[0]!r}
def child(q):
    from sumo_scenarios.network import _read_net
    q.put(_read_net.cache_info().currsize)
if __name__ == "__main__":
    ctx = _context()
    q = ctx.Queue()
    p = ctx.Process(target=child, args=(q,))
    p.start()
    print(q.get(timeout=120))
    p.join()
"""
    f = tmp_path / "probe.py"
    f.write_text(script)
    out = subprocess.run([sys.executable, str(f)], capture_output=True, text=True, timeout=300, env=repo_env())
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.strip().splitlines()[-1]) == 1  # the network, read before the fork


def test_the_default_suite_runs_passive_with_the_other_variants():
    """Table 1 pairs passive with proposed-h0 on the whole default suite: one batch of the default
    suite file runs both (no subset suite file for passive)."""
    from sumo_scenarios.suite import default_suite_path, load_suite

    suite = load_suite()
    assert {"proposed-h0", "passive", "proposed", "baseline", "sumo"} <= set(suite.variants)
    assert len(suite.runs) >= 240
    assert not (default_suite_path().parent / "passive.toml").exists()
