"""runner.eval.road: lane polygons and how a trace's network is found."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from runner.eval.road import lane_polygon, load_road, trace_network
from runner.eval.traces import PROJECT_ROOT, trace_file, write_trace
from sumo_scenarios.errors import InputError

A10KW = PROJECT_ROOT / "sumo_scenarios" / "networks" / "a10kw" / "osm.net.xml.gz"


def _area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def test_lane_polygon_is_the_centre_line_widened_to_both_sides() -> None:
    straight = lane_polygon(np.array([[0.0, 0.0], [50.0, 0.0], [100.0, 0.0]]), 3.2)
    assert _area(straight) == pytest.approx(100.0 * 3.2)
    assert straight[:, 1].max() == pytest.approx(1.6) and straight[:, 1].min() == pytest.approx(-1.6)
    # a right angle, mitred: the outer side is longer than the inner one, the width stays 3.2 m
    bend = lane_polygon(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), 3.2)
    assert _area(bend) == pytest.approx(20.0 * 3.2)
    # repeated vertices (SUMO leaves some where shapes meet) do not break it
    assert len(lane_polygon(np.array([[0.0, 0.0], [0.0, 0.0], [5.0, 0.0]]), 3.0)) == 4


def test_load_road_keeps_the_lanes_in_the_box() -> None:
    near = load_road(A10KW, (1500.0, 2300.0, 1700.0, 2450.0))
    far = load_road(A10KW, (-1e6, -1e6, -1e6 + 1.0, -1e6 + 1.0))
    everything = load_road(A10KW, (-1e9, -1e9, 1e9, 1e9))
    assert len(far) == 0 and 0 < len(near.lanes) < len(everything.lanes)
    assert len(near.junctions) > 0  # junction lanes and shapes are kept apart from the lanes


def test_trace_network_from_metadata_then_scenario_name_then_net_option(tmp_path: Path) -> None:
    steps = pd.DataFrame({"t": [0.0, 0.1], "x": [0.0, 1.0], "y": [0.0, 0.0], "heading": [0.0, 0.0]})
    # a parquet trace names its network, relative to the project
    p = write_trace(
        trace_file(tmp_path, "any", 1, "sumo"),
        steps,
        {},
        {"network": "sumo_scenarios/networks/a10kw/osm.net.xml.gz"},
    )
    assert trace_network(p) == A10KW
    # an older CSV trace: the manifest of the scenario its name names (traffic scale stripped)
    csv = trace_file(tmp_path, "a10kw_onramp_1@x1.5", 2, "proposed", ".csv")
    steps.to_csv(csv, index=False)
    assert trace_network(csv).resolve() == A10KW.resolve()
    # ... or that runs.csv gives for it
    (tmp_path / "runs.csv").write_text("scenario,seed,variant,scenario_name\nodd,1,sumo,a10kw_onramp_1\n")
    odd = trace_file(tmp_path, "odd", 1, "sumo", ".csv")
    steps.to_csv(odd, index=False)
    assert trace_network(odd).resolve() == A10KW.resolve()
    # nothing known: InputError naming the trace and the way out
    lost = trace_file(tmp_path, "nowhere", 1, "sumo", ".csv")
    steps.to_csv(lost, index=False)
    with pytest.raises(InputError) as e:
        trace_network(lost)
    assert e.value.file == str(lost) and "--net" in e.value.expected
    assert trace_network(lost, A10KW) == A10KW
    with pytest.raises(InputError, match="--net"):
        trace_network(lost, tmp_path / "missing.net.xml")
