"""The validation corpus: every bad manifest names its file, its key and what was expected."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from sumo_scenarios.errors import InputError
from sumo_scenarios.manifest import (
    CATEGORIES,
    Problem,
    Scenario,
    load_manifest,
    tomllib,
    validate_manifest,
)
from tests.sumo_scenarios.conftest import CORPUS, NETS

# case folder -> (key, fragment of the message)
BAD = {
    "unknown_key": ("colour", "unknown key"),
    "unknown_ego_key": ("ego.lane", "unknown key"),
    "unknown_traffic_key": ("traffic.density", "unknown key"),
    "wrong_type_string_for_number": ("duration_s", "expected a number, got a string"),
    "wrong_type_bool_for_int": ("ego.depart_lane", "expected an integer, got a boolean"),
    "wrong_type_float_for_int": ("seed", "expected an integer, got a float"),
    "wrong_type_route_not_array": ("ego.route", "expected an array of SUMO edge ids"),
    "missing_required_key": ("seed", "missing required key"),
    "missing_ego_table": ("ego", "missing required key"),
    "missing_network_file": ("network", "file not found: nope.net.xml"),
    "missing_routes_file": ("routes", "file not found: nope.rou.xml"),
    "unknown_edge": ("ego.route[2]", "edge 'foo' is not in network ../../nets/tiny.net.xml"),
    "internal_edge_in_route": ("ego.route[1]", "internal junction edge"),
    "disconnected_route": ("ego.route[1]", "no passenger connection from 'e0' to 'e2'"),
    "route_not_for_passenger": ("ego.route[2]", "edge 'bike' has no lane that allows vClass passenger"),
    "empty_route": ("ego.route", "at least one SUMO edge id"),
    "depart_lane_out_of_range": ("ego.depart_lane", "lane 2 out of range: edge 'e0' has 2 lane(s)"),
    "depart_lane_not_for_passenger": ("ego.depart_lane", "does not allow passenger cars"),
    "depart_pos_beyond_edge": ("ego.depart_pos_m", "beyond the end of lane 1 of edge 'e0' (length 98.50 m)"),
    "depart_pos_negative": ("ego.depart_pos_m", "expected a position >= 0 m"),
    "nonpositive_duration": ("duration_s", "expected a duration > 0 s and <= 3600 s"),
    "negative_depart_speed": ("ego.depart_speed_mps", "expected a speed >= 0 m/s and <= 55.56 m/s"),
    "nonpositive_desired_speed": ("ego.desired_speed_mps", "expected a speed > 0 m/s"),
    "negative_vehicles_per_hour": ("traffic.vehicles_per_hour", "expected a rate >= 0"),
    "negative_random_accel": ("traffic.random_accel_mps2", "expected an acceleration bound >= 0"),
    "bad_category": ("category", "unknown category 'highway'; expected one of: lane_change"),
    "bad_format_version": ("format", "unsupported format 2; expected format = 1"),
    "bad_name": ("name", "got 'tiny straight'"),
    "bad_seed_range": ("seed", "expected an integer in 0.."),
    "bad_toml_syntax": ("line 6", "TOML syntax error"),
    "corrupt_network": ("network", "corrupt.net.xml: not a readable SUMO network"),
    "corrupt_network_attribute": ("network", "lacks the required attribute 'speed'"),
    "corrupt_network_gz": ("network", "broken.net.xml.gz: not a readable SUMO network"),
    "not_a_network": ("network", "has no edges"),
    "routes_not_xml": ("routes", "not well-formed XML at line 3"),
    "routes_unknown_edge": ("routes", "<flow id='f1'> references edge 'zz'"),
    "routes_unknown_route_id": ("routes", "<flow id='f0'> uses route 'r9', which this file does not define"),
    # what SUMO would refuse or hang on, refused before any run (issue 24)
    "desired_speed_far_above_limit": ("ego.desired_speed_mps", "above 2 x the highest speed limit 14.00 m/s"),
    "depart_speed_above_lane_limit": ("ego.depart_speed_mps", "above 2 x the speed limit 14.00 m/s of the depart"),
    "depart_speed_above_top_speed": ("ego.depart_speed_mps", "<= 55.56 m/s (the top speed of SUMO's passenger"),
    "duration_too_long": ("duration_s", "<= 3600 s (the longest run a scenario may ask for), got 7200"),
    "vehicles_per_hour_too_high": ("traffic.vehicles_per_hour", "<= 10000 vehicles/h"),
    "random_accel_too_high": ("traffic.random_accel_mps2", "<= 9.81 m/s^2 (1 g"),
    "network_is_a_device": ("network", "expected a regular file, found a character device: /dev/zero"),
    "routes_bad_vtype_number": ("routes", "<vType id='car'> decel='quick'; expected a number > 0"),
    "routes_bad_depart_time": ("routes", "<vehicle id='v0'> depart='at-noon'; expected one of triggered"),
    "routes_bad_depart_lane": ("routes", "departLane='middle'; expected one of random, free"),
    "routes_trip_with_ego_id": ("routes", "<trip id='ego'> uses the ego vehicle's id"),
    "routes_flow_with_background_id": ("routes", "<flow id='bg'> uses the generated background vehicles' ids"),
    "routes_entity": ("routes", "line 3 declares the XML entity 'road', which SUMO does not expand"),
    "routes_depart_speed_above_vtype": ("routes", "departSpeed=19.5 m/s is above the maxSpeed 12 m/s of vType"),
    "routes_refused_by_sumo": ("routes", "SUMO refuses this routes file: Unknown lane change model 'LC1999'"),
}
GOOD = ("good_basic", "good_gz", "good_routes_no_traffic", "good_routes_accel_only", "good_bom")


def test_corpus_is_complete() -> None:
    on_disk = {p.name for p in CORPUS.iterdir() if (p / "scenario.toml").is_file()}
    assert on_disk == set(BAD) | set(GOOD) | {"many_problems"}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_manifest_reports_key_and_reason(case: str) -> None:
    key, fragment = BAD[case]
    problems = validate_manifest(CORPUS / case)
    assert len(problems) == 1, [p.describe() for p in problems]
    (p,) = problems
    assert p.key == key
    assert fragment in p.message
    assert p.file.endswith(f"{case}/scenario.toml")
    assert p.describe() == f"{p.file}: {key}: {p.message}"

    with pytest.raises(InputError) as err:
        load_manifest(CORPUS / case / "scenario.toml")
    assert err.value.key == key
    assert fragment in err.value.expected
    assert err.value.describe().startswith(p.file + ": " + key + ": ")


def test_all_problems_are_collected_but_load_raises_the_first() -> None:
    problems = validate_manifest(CORPUS / "many_problems")
    assert [p.key for p in problems] == ["category", "duration_s", "ego.depart_speed_mps"]
    with pytest.raises(InputError) as err:
        load_manifest(CORPUS / "many_problems")
    assert err.value.key == "category"


def test_good_manifest_values_and_paths() -> None:
    s = load_manifest(CORPUS / "good_basic")
    assert isinstance(s, Scenario)
    assert (s.name, s.category, s.seed) == ("tiny_straight", "lane_change", 1)
    assert s.category in CATEGORIES
    # '..' path resolved against the manifest folder
    assert s.network == (NETS / "tiny.net.xml").resolve()
    assert s.folder == (CORPUS / "good_basic").resolve()
    assert s.manifest_path == s.folder / "scenario.toml"
    assert s.routes is None
    # integers are accepted for floats and become floats
    assert s.duration_s == 20.0 and isinstance(s.duration_s, float)
    assert isinstance(s.ego.depart_speed_mps, float)
    assert s.ego.route == ("e0", "e1", "e2") and s.ego.depart_lane == 1
    assert s.traffic is not None and s.traffic.vehicles_per_hour == 600.0
    assert s.traffic.random_accel_mps2 == 1.0 == s.random_accel_mps2
    assert s.location.startswith("tiny test net")
    assert load_manifest(CORPUS / "good_basic" / "scenario.toml") == s


def test_gz_network_is_accepted() -> None:
    s = load_manifest(CORPUS / "good_gz")
    assert s.network.name == "tiny.net.xml.gz"
    assert validate_manifest(CORPUS / "good_gz") == []


def test_routes_without_traffic_table_keep_paper_background_rule() -> None:
    s = load_manifest(CORPUS / "good_routes_no_traffic")
    assert s.traffic is None
    assert s.random_accel_mps2 == 1.0
    assert s.routes == (CORPUS / "good_routes_no_traffic" / "traffic.rou.xml").resolve()


def test_routes_with_accel_only_traffic_table_generate_nothing() -> None:
    s = load_manifest(CORPUS / "good_routes_accel_only")
    assert s.traffic is not None and s.traffic.vehicles_per_hour == 0.0  # the default beside a routes file
    assert s.random_accel_mps2 == 0.4


def test_byte_order_mark_is_skipped() -> None:
    assert (CORPUS / "good_bom" / "scenario.toml").read_bytes()[:3] == b"\xef\xbb\xbf"
    assert load_manifest(CORPUS / "good_bom").name == "tiny_good_bom"


def test_vehicles_per_hour_still_required_without_routes(write_scenario) -> None:
    text = (CORPUS / "good_basic" / "scenario.toml").read_text().replace("vehicles_per_hour = 600",
                                                                           "random_accel_mps2 = 0.5")
    text = text.replace('"../../nets/tiny.net.xml"', f'"{NETS / "tiny.net.xml"}"')
    (p,) = validate_manifest(write_scenario("accel_only", text=text))
    assert p.key == "traffic.vehicles_per_hour" and "missing required key" in p.message


def test_random_accel_from_traffic_table(write_scenario) -> None:
    d = write_scenario("calm", traffic=False)
    extra = "\n[traffic]\nvehicles_per_hour = 0\nrandom_accel_mps2 = 0.25\n"
    text = (d / "scenario.toml").read_text() + extra
    (d / "scenario.toml").write_text(text)
    s = load_manifest(d)
    assert s.traffic is not None and s.traffic.vehicles_per_hour == 0.0
    assert s.random_accel_mps2 == 0.25


def test_folder_without_manifest_and_missing_path(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    (p,) = validate_manifest(tmp_path / "empty")
    assert "no scenario.toml" in p.message
    (p,) = validate_manifest(tmp_path / "nope" / "scenario.toml")
    assert p.message == "file not found"
    with pytest.raises(InputError, match="file not found"):
        load_manifest(tmp_path / "nope.toml")


def test_problem_without_key_describes_file_and_message() -> None:
    assert Problem("a.toml", "", "file not found").describe() == "a.toml: file not found"


def test_real_osm_network_route(tmp_path: Path, sumo_home: Path) -> None:
    """A motorway route on SUMO's OSM-derived A10KW network validates; reversed, it does not."""
    from sumo_scenarios.network import load_network, shortest_route

    net_file = sumo_home / "tools" / "game" / "A10KW" / "osm.net.xml"
    net = load_network(net_file)
    start = next(e for e in sorted(net.getEdges(), key=lambda e: e.getID())
                 if e.getFunction() != "internal" and len(e.getLanes()) >= 2 and e.allows("passenger")
                 and e.getAllowedOutgoing("passenger"))
    route = [start.getID()]
    while len(route) < 4:
        outs = sorted(e.getID() for e in net.getEdge(route[-1]).getAllowedOutgoing("passenger"))
        if not outs:
            break
        route.append(outs[0])
    assert len(route) >= 3
    assert shortest_route(net, route[0], route[-1]) is not None
    text = (f'format = 1\nname = "a10"\ncategory = "lane_change"\nnetwork = "{net_file.as_posix()}"\n'
            f'duration_s = 30\nseed = 3\n[ego]\nroute = {route!r}\ndepart_lane = 1\n'
            'depart_pos_m = 0\ndepart_speed_mps = 20\ndesired_speed_mps = 25\n').replace("'", '"')
    (tmp_path / "scenario.toml").write_text(text)
    assert validate_manifest(tmp_path) == []
    assert load_manifest(tmp_path).ego.route == tuple(route)
    (tmp_path / "scenario.toml").write_text(text.replace(repr(route).replace("'", '"'),
                                                         repr(route[::-1]).replace("'", '"')))
    keys = [p.key for p in validate_manifest(tmp_path)]
    assert "ego.route[1]" in keys


# cases where SUMO itself decides whether the ego can be inserted and driven
SUMO_AGREES = ("good_basic", "good_gz", "good_routes_no_traffic", "unknown_edge", "disconnected_route",
               "route_not_for_passenger", "depart_lane_out_of_range", "depart_lane_not_for_passenger")


@pytest.mark.sumo
@pytest.mark.parametrize("case", SUMO_AGREES)
def test_sumo_accepts_exactly_what_validation_accepts(case: str, tmp_path: Path, sumo_home: Path) -> None:
    folder = CORPUS / case
    data = tomllib.loads((folder / "scenario.toml").read_text())
    ego = data["ego"]
    rou = tmp_path / "ego.rou.xml"
    rou.write_text(
        f'<routes><route id="ego_r" edges="{" ".join(ego["route"])}"/>'
        f'<vehicle id="ego" route="ego_r" depart="0" departLane="{ego["depart_lane"]}" '
        f'departPos="{ego["depart_pos_m"]}" departSpeed="{ego["depart_speed_mps"]}"/></routes>')
    routes = [str(rou)] + ([str(folder / data["routes"])] if "routes" in data else [])
    cmd = [str(sumo_home / "bin" / "sumo"), "-n", str(folder / data["network"]), "-r", ",".join(routes),
           "--end", "5", "--no-step-log", "--no-warnings"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, SUMO_HOME=str(sumo_home)))
    valid = validate_manifest(folder) == []
    assert (res.returncode == 0) == valid, res.stdout + res.stderr


@pytest.mark.parametrize(
    ("old", "new", "key", "fragment"),
    [
        ("depart_pos_m = 5.0", "depart_pos_m = 5", None, None),  # int for float: fine
        ("depart_pos_m = 5.0", "depart_pos_m = true", "ego.depart_pos_m", "got a boolean"),
        ("duration_s = 20.0", "duration_s = inf", "duration_s", "finite"),
        ("duration_s = 20.0", "duration_s = nan", "duration_s", "finite"),
        ("format = 1", "format = 1.0", "format", "expected an integer, got a float"),
        ("format = 1", "format = true", "format", "got a boolean"),
        ('name = "t"', "name = 3", "name", "expected a string, got an integer"),
        ('route = ["e0", "e1", "e2"]', 'route = ["e0", 1]', "ego.route[1]", "non-empty string"),
        ("[ego]", "ego = 3\n[other]", "ego", "expected a table [ego], got an integer"),
    ],
)
def test_type_rules(write_scenario, old: str, new: str, key: str | None, fragment: str | None) -> None:
    d = write_scenario("t")
    text = (d / "scenario.toml").read_text()
    assert old in text
    (d / "scenario.toml").write_text(text.replace(old, new, 1))
    problems = validate_manifest(d)
    if key is None:
        assert problems == []
    else:
        assert (key, True) in [(p.key, fragment in p.message) for p in problems], problems
