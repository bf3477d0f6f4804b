"""SUMO's ssm device on the ego (runner.sim.ssm): real SUMO runs and the output parser."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from runner.eval.metrics import NONDETERMINISTIC_COLUMNS, run_row
from runner.sim.loop import run_scenario
from runner.sim.ssm import SSM_COLUMNS, read_ssm
from tests.runner.conftest import make_scenario, write_obstacle_routes


@pytest.mark.sumo
def test_ssm_columns_agree_with_our_ttc_behind_a_stopped_car_and_repeat(
    cross_net: Path, tmp_path: Path
) -> None:
    # one-lane minor road: SUMO's driver brakes the ego to a stop behind a parked car
    routes = write_obstacle_routes(tmp_path / "obst.rou.xml", ("SC", "CN"), 0, 150.0)
    sc = make_scenario(
        cross_net, ("SC", "CN"), pos=10.0, speed=12.0, desired=13.0, duration=20.0, routes=routes
    )
    rows = []
    for k in range(2):
        out = run_scenario(sc, "sumo", 1, tmp_path / f"run{k}")
        assert out.status == "ok" and out.steps["v"].iloc[-1] < 0.1, out.reason
        rows.append(run_row(out, "obst", "intersection", 1, "sumo"))
    a = rows[0]
    # the device logs the approach as a conflict with the parked car; its minimal TTC is ours
    # (it writes two decimals), the braking it asked for is the DRAC; no crossing path: no PET
    assert 1.0 < a["min_ttc_s"] < 3.0
    assert a["ssm_min_ttc_s"] == pytest.approx(a["min_ttc_s"], abs=0.01)
    assert 0.5 < a["ssm_max_drac_mps2"] < 4.5
    assert math.isnan(a["ssm_min_pet_s"])
    # same scenario and seed: the same row, ssm columns included
    same = [c for c in a if c not in NONDETERMINISTIC_COLUMNS]
    assert all(a[c] == rows[1][c] or (a[c] != a[c] and rows[1][c] != rows[1][c]) for c in same)


@pytest.mark.sumo
def test_ssm_columns_are_nan_without_a_conflict(cross_net: Path, tmp_path: Path) -> None:
    sc = make_scenario(cross_net, ("WC", "CE"), pos=10.0, speed=10.0, desired=12.0, duration=10.0)
    row = run_row(run_scenario(sc, "sumo", 1, tmp_path), "free", "intersection", 1, "sumo")
    assert all(math.isnan(row[c]) for c in SSM_COLUMNS)


SSM_XML = """<?xml version="1.0" encoding="UTF-8"?>
<SSMLog>
    <conflict begin="1.0" end="9.0" ego="ego" foe="a">
        <minTTC time="2.0" position="0,0" type="2" value="2.50" speed="10"/>
        <maxDRAC time="2.0" position="0,0" type="2" value="1.20" speed="10"/>
        <PET time="NA" position="NA" type="NA" value="NA" speed="NA"/>
    </conflict>
    <conflict begin="3.0" end="12.0" ego="ego" foe="b">
        <minTTC time="NA" position="NA" type="NA" value="NA" speed="NA"/>
        <maxDRAC time="4.0" position="0,0" type="10" value="3.40" speed="9"/>
        <PET time="8.0" position="0,0" type="17" value="1.75" speed="9"/>
    </conflict>
    <conflict begin="3.0" end="12.0" ego="other" foe="ego">
        <minTTC time="4.0" position="0,0" type="2" value="0.30" speed="9"/>
        <maxDRAC time="4.0" position="0,0" type="2" value="9.00" speed="9"/>
        <PET time="8.0" position="0,0" type="17" value="0.10" speed="9"/>
    </conflict>
</SSMLog>
"""


def test_read_ssm_takes_the_extremes_of_the_egos_conflicts(tmp_path: Path) -> None:
    f = tmp_path / "ssm.xml"
    f.write_text(SSM_XML)
    # the third conflict is another vehicle's device: not the ego's figures
    assert read_ssm(f, "ego") == {"ssm_min_ttc_s": 2.5, "ssm_max_drac_mps2": 3.4, "ssm_min_pet_s": 1.75}
    assert read_ssm(f, "other") == {"ssm_min_ttc_s": 0.3, "ssm_max_drac_mps2": 9.0, "ssm_min_pet_s": 0.1}
    # a run that ended with SUMO gone leaves no file or half a file: NaN, never an error
    for broken in (tmp_path / "missing.xml", tmp_path / "cut.xml"):
        if broken.name == "cut.xml":
            broken.write_text(SSM_XML[:300])
        assert all(math.isnan(v) for v in read_ssm(broken, "ego").values())
