"""Bad input through the real console script: refused before any run, cleanly.

Every case runs `python -m runner.cli ...` in a subprocess and must give exit code 2, exactly
one line on stderr that names the file (or the flag) and the key, nothing on stdout, no
traceback, no output folder, and finish well within MAX_WALL_S. The cases are of the kinds of
issue 24 (speeds SUMO hangs or fails on, numbers without a bound, routes files SUMO refuses,
paths that are not regular files, CLI numbers out of range, unusable output folders), with
values of their own. The subprocesses run two at a time (the machine has two cores).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.conftest import repo_env
from tests.sumo_scenarios.conftest import CORPUS, NETS

MAX_WALL_S = 90.0  # two at a time on a busy 2-core machine; a refusal itself takes ~2 s

# corpus folder -> the key its one line must name
MANIFEST_CASES = {
    "desired_speed_far_above_limit": "ego.desired_speed_mps",
    "depart_speed_above_lane_limit": "ego.depart_speed_mps",
    "depart_speed_above_top_speed": "ego.depart_speed_mps",
    "duration_too_long": "duration_s",
    "vehicles_per_hour_too_high": "traffic.vehicles_per_hour",
    "random_accel_too_high": "traffic.random_accel_mps2",
    "network_is_a_device": "network",
    "routes_bad_vtype_number": "routes",
    "routes_bad_depart_time": "routes",
    "routes_bad_depart_lane": "routes",
    "routes_trip_with_ego_id": "routes",
    "routes_flow_with_background_id": "routes",
    "routes_entity": "routes",
    "routes_depart_speed_above_vtype": "routes",
    "routes_refused_by_sumo": "routes",
    "negative_vehicles_per_hour": "traffic.vehicles_per_hour",
    "corrupt_network": "network",
}
GOOD = CORPUS / "good_basic"

# (case id, argv after `gbmp`, fragments the stderr line must contain); OUT is replaced by a
# fresh output folder, BUSY_FILE by an existing file
FLAG_CASES = [
    ("run-timeout-nan", ["run", str(GOOD), "--timeout", "nan"], ["--timeout", "nan"]),
    ("run-timeout-negative", ["run", str(GOOD), "--timeout", "-30"], ["--timeout", "> 0"]),
    ("run-period-zero", ["run", str(GOOD), "--planning-period", "0"], ["--planning-period", ">= 0.1"]),
    ("run-period-negative", ["run", str(GOOD), "--planning-period", "-0.25"], ["--planning-period"]),
    ("run-period-tiny", ["run", str(GOOD), "--planning-period", "3e-8"], ["--planning-period"]),
    ("run-period-nan", ["run", str(GOOD), "--planning-period", "NaN"], ["--planning-period"]),
    ("run-period-long", ["run", str(GOOD), "--planning-period", "60"], ["--planning-period", "horizon"]),
    ("run-seed-negative", ["run", str(GOOD), "--seed", "-11"], ["--seed", ">= 0"]),
    ("run-seed-huge", ["run", str(GOOD), "--seed", "99999999999"], ["--seed", "32-bit"]),
    ("run-seed-float", ["run", str(GOOD), "--seed", "2.5"], ["--seed", "an integer"]),
    ("run-scale-huge", ["run", str(GOOD), "--traffic-scale", "7e250"], ["--traffic-scale", "<= 10"]),
    ("run-scale-inf", ["run", str(GOOD), "--traffic-scale", "inf"], ["--traffic-scale"]),
    ("run-scale-zero", ["run", str(GOOD), "--traffic-scale", "0"], ["--traffic-scale", "> 0"]),
    ("batch-limit-negative", ["batch", "--limit", "-4"], ["--limit", ">= 1"]),
    ("batch-limit-zero", ["batch", "--limit", "0"], ["--limit"]),
    ("batch-workers-zero", ["batch", "--workers", "0"], ["--workers"]),
    ("batch-timeout-inf", ["batch", "--timeout", "inf"], ["--timeout"]),
    ("bench-limit-negative", ["bench", "--limit", "-1"], ["--limit"]),
    ("bench-deadline-nan", ["bench", "--deadline-ms", "nan"], ["--deadline-ms"]),
    (
        "run-out-is-a-file",
        ["run", str(GOOD), "--variant", "sumo", "--out", "BUSY_FILE"],
        ["BUSY_FILE", "--out"],
    ),
]


@dataclass(frozen=True)
class Outcome:
    returncode: int
    stdout: str
    stderr: str
    wall_s: float
    out_dir: Path


def _gbmp(argv: list[str], out_dir: Path) -> Outcome:
    t0 = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-m", "runner.cli", *argv],
        capture_output=True,
        text=True,
        timeout=MAX_WALL_S * 2,
        env=repo_env(),
        cwd=out_dir.parent,
        stdin=subprocess.DEVNULL,
    )
    return Outcome(done.returncode, done.stdout, done.stderr, time.monotonic() - t0, out_dir)


def _path_cases(root: Path) -> dict[str, tuple[list[str], list[str]]]:
    """Cases whose bad file cannot live in git: a symlink loop and a FIFO as the network, a FIFO as
    the manifest, each through `run` and `batch`; a demand that a scale pushes past its bound."""
    cases: dict[str, tuple[list[str], list[str]]] = {}
    text = (GOOD / "scenario.toml").read_text()
    for kind in ("loop", "fifo"):
        d = root / f"net_{kind}"
        d.mkdir()
        (d / "scenario.toml").write_text(text.replace("../../nets/tiny.net.xml", "road.net.xml"))
        if kind == "loop":
            (d / "road.net.xml").symlink_to("other.net.xml")
            (d / "other.net.xml").symlink_to("road.net.xml")
        else:
            os.mkfifo(d / "road.net.xml")
        suite = root / f"suite_{kind}.toml"
        suite.write_text(f'format = 1\nvariants = ["sumo"]\n[[scenarios]]\npath = "{d}"\n')
        cases[f"run-network-{kind}"] = (
            ["run", str(d), "--variant", "sumo"],
            [f"{d}/scenario.toml", "network"],
        )
        cases[f"batch-network-{kind}"] = (["batch", str(suite)], [f"{d}/scenario.toml", "network"])
    fifo_manifest = root / "fifo_manifest"
    fifo_manifest.mkdir()
    os.mkfifo(fifo_manifest / "scenario.toml")
    cases["run-manifest-fifo"] = (["run", str(fifo_manifest)], ["scenario.toml", "FIFO"])
    dense = root / "dense"
    dense.mkdir()
    (dense / "scenario.toml").write_text(
        text.replace("vehicles_per_hour = 600", "vehicles_per_hour = 4000").replace(
            "../../nets/tiny.net.xml", str(NETS / "tiny.net.xml")
        )
    )
    cases["run-scaled-demand"] = (["run", str(dense), "--traffic-scale", "3"], ["--traffic-scale", "12000"])
    return cases


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Outcome, list[str]]]:
    root = tmp_path_factory.mktemp("cli_corpus")
    busy = root / "busy_file"
    busy.write_text("not a folder\n")
    jobs: dict[str, tuple[list[str], list[str]]] = {
        f"run-{case}": (["run", str(CORPUS / case), "--variant", "sumo"], [f"{case}/scenario.toml", key])
        for case, key in MANIFEST_CASES.items()
    }
    jobs.update(
        {
            f"batch-{case}": (["batch", _suite(root, case)], [f"{case}/scenario.toml", MANIFEST_CASES[case]])
            for case in ("desired_speed_far_above_limit", "routes_entity")
        }
    )
    jobs.update({cid: (argv, frags) for cid, argv, frags in FLAG_CASES})
    jobs.update(_path_cases(root))

    def one(item: tuple[str, tuple[list[str], list[str]]]) -> tuple[str, tuple[Outcome, list[str]]]:
        cid, (argv, frags) = item
        out = root / f"out_{cid}"
        argv = [str(busy) if a == "BUSY_FILE" else a for a in argv]
        frags = [str(busy) if f == "BUSY_FILE" else f for f in frags]
        if "--out" not in argv and argv[0] in ("run", "batch"):
            argv = [*argv, "--out", str(out)]
        return cid, (_gbmp(argv, out), frags)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(one, jobs.items()))


def _suite(root: Path, case: str) -> str:
    p = root / f"suite_{case}.toml"
    p.write_text(f'format = 1\nvariants = ["sumo"]\n[[scenarios]]\npath = "{CORPUS / case}"\n')
    return str(p)


CASE_IDS = (
    [f"run-{c}" for c in MANIFEST_CASES]
    + ["batch-desired_speed_far_above_limit", "batch-routes_entity"]
    + [cid for cid, _, _ in FLAG_CASES]
    + [f"{cmd}-network-{kind}" for kind in ("loop", "fifo") for cmd in ("run", "batch")]
    + ["run-manifest-fifo", "run-scaled-demand"]
)


@pytest.mark.sumo
@pytest.mark.parametrize("case", CASE_IDS)
def test_bad_input_is_refused_in_one_line(case: str, outcomes: dict[str, tuple[Outcome, list[str]]]) -> None:
    o, fragments = outcomes[case]
    lines = [ln for ln in o.stderr.splitlines() if ln.strip()]
    assert o.returncode == 2, o.stderr + o.stdout
    assert "Traceback" not in o.stderr + o.stdout
    assert len(lines) == 1, o.stderr
    assert lines[0].startswith("error: ")
    for f in fragments:
        assert f in lines[0], (f, lines[0])
    assert o.stdout == ""
    assert o.wall_s < MAX_WALL_S
    assert not o.out_dir.exists()  # refused before anything was written


def test_corpus_cases_are_all_there() -> None:
    assert all((CORPUS / c / "scenario.toml").is_file() for c in MANIFEST_CASES)
