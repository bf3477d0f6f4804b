"""Planners of `--planner` / `[[planners]]` that fail (an import error, a factory or a plan()
that raises, a result that is not a usable PlanResult) give error rows naming the planner, and
the batch goes on; `--params` files with an error are refused naming the file and the key (exit
2). Real batches on the generated tiny road (SUMO); the planners live in a module of tmp_path
that the batch's workers import."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from runner.sim.planners import PlannerError, load_planner
from tests.conftest import repo_env
from tests.runner.batch.test_batch import scenario_dir  # noqa: F401  (the fixture)

PLANNERS = """
import math
import numpy as np
from planner.api import PlanResult, trajectory_from_arrays


class Raises:
    def plan(self, obs):
        raise RuntimeError("boom in plan")


class NanPositions:
    def plan(self, obs):
        t = np.array([0.0, 0.1])
        x = np.array([obs.ego.x_m, math.nan])
        return PlanResult(trajectory_from_arrays(t, x, np.zeros(2), np.zeros(2), np.ones(2)))


class NotAResult:
    def plan(self, obs):
        return {"x": 1.0}


def raises(params):
    return Raises()


def nan_positions(params):
    return NanPositions()


def not_a_result(params):
    return NotAResult()


def factory_raises(params):
    raise ValueError("bad params " + repr(dict(params)))
"""


def _gbmp(args: list[str], pythonpath: Path, cwd: Path) -> subprocess.CompletedProcess:
    env = repo_env()
    env["PYTHONPATH"] = f"{pythonpath}:{env['PYTHONPATH']}"
    return subprocess.run(
        [sys.executable, "-m", "runner.cli", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )


@pytest.mark.sumo
def test_failing_planners_give_error_rows_naming_them_and_the_batch_goes_on(scenario_dir, tmp_path):  # noqa: F811
    (tmp_path / "bad_planners.py").write_text(PLANNERS)
    planners = {
        "raiser": "bad_planners:raises",
        "nan-xy": "bad_planners:nan_positions",
        "dict": "bad_planners:not_a_result",
        "no-factory": "bad_planners:factory_raises",
        "no-module": "no_such_module_here:make",
    }
    suite = tmp_path / "bad.toml"
    suite.write_text(
        f'format = 1\nname = "bad"\nvariants = ["sumo"]\n\n'
        f'[[scenarios]]\npath = "{scenario_dir}"\nseeds = [1]\n'
        + "".join(
            f'\n[[planners]]\nname = "{n}"\nfactory = "{f}"\nparams = {{k = 1}}\n'
            for n, f in planners.items()
        )
    )
    out = tmp_path / "b"
    p = _gbmp(["batch", str(suite), "--workers", "1", "--out", str(out)], tmp_path, tmp_path)
    assert p.returncode in (0, 1), p.stderr[-2000:]
    df = pd.read_csv(out / "runs.csv", keep_default_na=False, dtype=str).set_index("variant")
    assert set(df.index) == {"sumo", *planners}
    assert df.loc["sumo", "status"] == "ok"  # the batch went on past every failure
    # the batch's end filled cls where the sumo row is there: SUMO's own row, not the error rows
    assert 0.0 <= float(df.loc["sumo", "cls"]) <= 1.0
    assert all(df.loc[n, "cls"] == "" for n in planners)
    for name in planners:
        assert df.loc[name, "status"] == "error", name
        assert f"planner '{name}'" in df.loc[name, "reason"], df.loc[name, "reason"]
    for name in ("no-factory", "no-module"):  # failures before the run name the factory too
        assert f"planner '{name}' ({planners[name]})" in df.loc[name, "reason"], df.loc[name, "reason"]
    assert "boom in plan" in df.loc["raiser", "reason"]
    assert "x_m is not finite at sample 1" in df.loc["nan-xy", "reason"]
    assert "returned dict, expected a PlanResult" in df.loc["dict", "reason"]
    assert "the factory raised ValueError: bad params {'k': 1}" in df.loc["no-factory", "reason"]
    assert "cannot import no_such_module_here" in df.loc["no-module", "reason"]
    assert (
        pd.read_csv(out / "summary.csv").set_index(["variant", "category"]).loc[("raiser", "all"), "n_error"]
        == 1
    )


def test_missing_frenetix_is_a_clear_error():
    # in a process of its own where frenetix cannot be imported. Why not in this one: with
    # frenetix's extension loaded in the test process the interpreter aborted at exit
    # (PyThreadState_Get while finalizing, exit code 134) after the batch tests had passed
    code = (
        "import sys; sys.modules['frenetix'] = None\n"
        "from runner.sim.planners import PlannerError, load_planner\n"
        "try:\n"
        "    load_planner('frenetix')\n"
        "except PlannerError as e:\n"
        "    print(e)\n"
    )
    p = subprocess.run([sys.executable, "-c", code], env=repo_env(), capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "planner 'frenetix'" in p.stdout and "pip install 'gbmp[peers]'" in p.stdout


@pytest.mark.parametrize(
    "text, key, expected",
    [
        ("[planner]\nno_such_key = 1\n", "planner.no_such_key", "unknown"),
        ('[planner]\nhorizon_s = "long"\n', "planner.horizon_s", "a number"),
        ("[planner.weights]\nw_nope = 1.0\n", "planner.weights.w_nope", "unknown"),
        ("[observer]\nagent_radius_m = true\n", "observer.agent_radius_m", "a number"),
        ("[nonsense]\nx = 1\n", "nonsense", ""),
    ],
)
def test_params_file_errors_name_file_and_key_and_exit_2(scenario_dir, tmp_path, text, key, expected):  # noqa: F811
    bad = tmp_path / "bad_params.toml"
    bad.write_text(text)
    for args in (
        [
            "run",
            str(scenario_dir),
            "--variant",
            "proposed",
            "--params",
            str(bad),
            "--out",
            str(tmp_path / "r"),
        ],
        ["batch", str(_suite(tmp_path, scenario_dir)), "--params", str(bad), "--out", str(tmp_path / "b")],
    ):
        p = _gbmp(args, tmp_path, tmp_path)
        assert p.returncode == 2, (args[0], p.stderr[-1500:])
        err = p.stderr.strip().splitlines()[-1]
        assert "bad_params.toml" in err and key in err and expected in err, err
        assert not (tmp_path / "r" / "runs.csv").exists() and not (tmp_path / "b" / "runs.csv").exists()


def _suite(tmp_path: Path, scenario_dir: Path) -> Path:  # noqa: F811
    p = tmp_path / "one.toml"
    p.write_text(
        f'format = 1\nname = "one"\nvariants = ["proposed"]\n\n'
        f'[[scenarios]]\npath = "{scenario_dir}"\nseeds = [1]\n'
    )
    return p
