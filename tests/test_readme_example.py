"""The README's example planner ("Bring your own planner"), exactly as written: extracted from
README.md, saved as cruise.py and run in closed loop with `gbmp run --planner cruise:make` on a
real scenario (SUMO), as a user would."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = "a10kw_lanechange_1"


def readme_example() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Bring your own planner", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.DOTALL)
    assert len(blocks) == 1, "the section has one python block"
    return blocks[0]


def test_readme_example_is_short_and_names_the_command():
    code = readme_example()
    assert 25 <= len(code.splitlines()) <= 45
    assert "def make(params)" in code
    assert f"gbmp run {SCENARIO} --planner cruise:make" in (ROOT / "README.md").read_text().replace("\n", " ")


def test_readme_example_drives_a_real_scenario(tmp_path):
    (tmp_path / "cruise.py").write_text(readme_example(), encoding="utf-8")
    out = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "runner.cli",
        "run",
        SCENARIO,
        "--planner",
        "cruise:make",
        "--label",
        "cruise",
    ]
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{ROOT}"}
    p = subprocess.run(
        [*cmd, "--out", str(out)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600
    )
    assert p.returncode == 0, p.stderr[-2000:]
    row = pd.read_csv(out / "runs.csv").iloc[0]
    assert row["variant"] == "cruise"
    assert row["status"] == "ok", row["reason"]
    assert row["collisions"] == 0 and row["fallbacks"] == 0
    assert row["progress_m"] > 300.0  # the route is 418 m long
    assert row["plans"] > 100
