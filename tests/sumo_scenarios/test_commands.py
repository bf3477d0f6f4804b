"""`gbmp scenarios validate|list`: output lines and exit codes."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import pytest

from runner.cli import main
from sumo_scenarios.commands import cmd_list, cmd_validate
from sumo_scenarios.errors import InputError
from tests.sumo_scenarios.conftest import CORPUS

GOOD = [str(CORPUS / c) for c in ("good_basic", "good_gz", "good_routes_no_traffic")]


def validate(capsys: pytest.CaptureFixture[str], *paths: str | Path) -> tuple[int, list[str]]:
    rc = cmd_validate(argparse.Namespace(paths=[str(p) for p in paths]))
    return rc, capsys.readouterr().out.splitlines()


def test_good_manifests_exit_0(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = validate(capsys, *GOOD, CORPUS / "good_basic" / "scenario.toml")
    assert rc == 0
    assert out == ["ok: 3 manifests"]  # the same manifest named twice is checked once


def test_bad_manifest_prints_file_key_message_and_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = validate(capsys, GOOD[0], CORPUS / "unknown_edge")
    assert rc == 2
    assert out[0] == (f"{CORPUS / 'unknown_edge' / 'scenario.toml'}: ego.route[2]: "
                      "edge 'foo' is not in network ../../nets/tiny.net.xml")
    assert out[-1] == "1 problem(s): 1 of 2 manifest(s) invalid"


def test_folder_is_searched_recursively(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out = validate(capsys, CORPUS)
    n_cases = sum(1 for p in CORPUS.iterdir() if (p / "scenario.toml").is_file())
    assert rc == 2
    n_good = sum(1 for p in CORPUS.iterdir() if p.name.startswith("good_"))
    assert n_good == 5
    assert out[-1].endswith(f"{n_cases - n_good} of {n_cases} manifest(s) invalid")
    assert not any("good_" in line for line in out[:-1])


def test_missing_path_and_empty_folder_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    rc, out = validate(capsys, tmp_path / "nope")
    assert rc == 2 and "not found" in out[0]
    rc, out = validate(capsys, tmp_path)
    assert rc == 2 and "no scenario.toml found" in out[0]


def test_suite_file_validates_its_manifests(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    suite = tmp_path / "s.toml"
    suite.write_text(f'format = 1\n[[scenarios]]\npath = "{(CORPUS / "good_basic").as_posix()}"\n'
                     f'[[scenarios]]\npath = "{(CORPUS / "bad_category").as_posix()}"\n')
    rc, out = validate(capsys, suite)
    assert rc == 2
    assert out[0].startswith(f"{suite}: scenarios[1].path: invalid scenario")
    assert out[1].endswith("bad_category/scenario.toml: category: unknown category 'highway'; "
                           "expected one of: lane_change, on_ramp, roundabout, intersection")
    assert out[-1] == "2 problem(s): 1 of 2 manifest(s) invalid, 1 of 1 suite(s) invalid"
    # named directly (relative path) and through the suite (absolute): reported once
    rel = (CORPUS / "bad_category").relative_to(Path.cwd()) if CORPUS.is_relative_to(Path.cwd()) else CORPUS
    rc, out = validate(capsys, rel, suite)
    assert rc == 2
    assert sum("unknown category 'highway'" in line and "invalid scenario" not in line for line in out) == 1
    assert out[-1] == "2 problem(s): 1 of 2 manifest(s) invalid, 1 of 1 suite(s) invalid"


def test_list_groups_runs_per_scenario_with_route_length(capsys: pytest.CaptureFixture[str],
                                                         tmp_path: Path) -> None:
    suite = tmp_path / "s.toml"
    suite.write_text(f'format = 1\nvariants = ["proposed", "sumo"]\n[[scenarios]]\n'
                     f'path = "{(CORPUS / "good_basic").as_posix()}"\n'
                     'seeds = [1, 2, 3]\ntraffic_scales = [1, 2]\n'
                     f'[[scenarios]]\npath = "{(CORPUS / "good_routes_no_traffic").as_posix()}"\n')
    assert cmd_list(argparse.Namespace(suite=str(suite))) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("2 scenarios, 7 runs x 2 variants = 14 runs")
    row = next(line for line in out if line.startswith("tiny_straight "))
    assert row.split()[1] == "lane_change"
    assert row.split()[2:4] == ["1,2,3", "1,2"]
    assert 295.0 < float(row.split()[4]) < 310.0  # 287.6 m of edges plus two junctions
    assert row.endswith("  tiny test net, straight 3-edge road")
    assert out[-2].split() == ["lane_change", "2", "7", "14"]
    assert out[-1].split() == ["total", "2", "7", "14"]


def test_list_of_bad_suite_raises_input_error(tmp_path: Path) -> None:
    suite = tmp_path / "s.toml"
    suite.write_text("format = 1\nnope = 2\n")
    with pytest.raises(InputError) as err:
        cmd_list(argparse.Namespace(suite=str(suite)))
    assert err.value.key == "nope"
    assert main(["scenarios", "list", str(suite)]) == 2


def test_console_script_exit_codes() -> None:
    gbmp = [sys.executable, "-m", "runner.cli", "scenarios", "validate"]
    ok = subprocess.run([*gbmp, *GOOD], capture_output=True, text=True, timeout=60)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert ok.stdout.strip() == "ok: 3 manifests"
    bad = subprocess.run([*gbmp, str(CORPUS / "bad_toml_syntax")], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2
    assert "bad_toml_syntax/scenario.toml: line 6: TOML syntax error" in bad.stdout
