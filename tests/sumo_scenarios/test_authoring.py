"""`gbmp scenarios new`: a valid, commented manifest template, and InputErrors for bad input."""

from __future__ import annotations

import gzip
import shutil
from pathlib import Path

import pytest

from runner.cli import main
from sumo_scenarios.authoring import auto_route, new_scenario
from sumo_scenarios.errors import InputError
from sumo_scenarios.manifest import load_manifest, validate_manifest
from sumo_scenarios.network import load_network, route_length_m, route_problems

pytestmark = pytest.mark.sumo

PKG = Path(__file__).resolve().parents[2] / "sumo_scenarios"
EXAMPLE = PKG / "examples" / "netedit_example"
T_NET = EXAMPLE / "t_junction.net.xml.gz"
A10 = PKG / "networks" / "a10kw" / "osm.net.xml.gz"


def test_from_to_gives_the_shortest_route_and_a_valid_manifest(tmp_path: Path) -> None:
    folder = tmp_path / "left_turn"
    manifest = new_scenario(folder, T_NET, "S2C", "C2W", "intersection")
    assert validate_manifest(manifest) == []
    sc = load_manifest(manifest)
    assert sc.ego.route == ("S2C", "C2W")
    assert sc.category == "intersection" and sc.name == "left_turn"
    assert sc.network == T_NET.resolve()
    assert sc.routes is None
    text = manifest.read_text(encoding="utf-8")
    # every key is explained, and the network path is relative to the folder
    for key in (
        "format",
        "name",
        "category",
        "network",
        "duration_s",
        "seed",
        "route =",
        "depart_lane",
        "depart_pos_m",
        "depart_speed_mps",
        "desired_speed_mps",
        "vehicles_per_hour",
        "random_accel_mps2",
    ):
        line = next(ln for ln in text.splitlines() if ln.startswith(key) or ln.startswith(f"{key} "))
        assert "#" in line or key == "route =", line
    assert 'network = "../' in text


def test_routes_file_in_the_folder_becomes_the_routes_key(tmp_path: Path) -> None:
    folder = tmp_path / "with_traffic"
    folder.mkdir()
    shutil.copy(EXAMPLE / "traffic.rou.xml", folder / "traffic.rou.xml")
    sc = load_manifest(new_scenario(folder, T_NET, "W2C", "C2E"))
    assert sc.routes == (folder / "traffic.rou.xml").resolve()
    assert sc.ego.route == ("W2C", "C2E")


def test_automatic_route_is_long_connected_and_on_real_roads() -> None:
    net = load_network(A10)
    route = auto_route(net)
    assert route is not None and route_problems(net, route) == []
    assert 300.0 <= route_length_m(net, route) <= 800.0
    assert all(net.getEdge(e).getSpeed() >= 8.3 for e in route)  # no tracks
    assert auto_route(net) == route  # deterministic


def test_cli_new_without_from_to_validates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "auto"
    assert main(["scenarios", "new", str(folder), "--net", str(A10), "--category", "on_ramp"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert main(["scenarios", "validate", str(folder)]) == 0
    assert load_manifest(folder / "scenario.toml").category == "on_ramp"


@pytest.mark.parametrize(
    "from_edge, to_edge, key, expected",
    [
        ("nope", "C2W", "--from", "'nope' is not in the network"),
        ("S2C", "gone", "--to", "'gone' is not in the network"),
        ("C2W", "S2C", "--to", "no passenger-car route"),  # leaves the network at W: no way back
        (":C_0", "C2W", "--from", "internal"),
        ("S2C", None, "--to", "together"),
    ],
)
def test_bad_edges_are_input_errors(
    tmp_path: Path, from_edge: str, to_edge: str | None, key: str, expected: str
) -> None:
    with pytest.raises(InputError) as e:
        new_scenario(tmp_path / "x", T_NET, from_edge, to_edge)
    assert e.value.key == key and expected in e.value.expected
    assert not (tmp_path / "x" / "scenario.toml").exists()


@pytest.mark.parametrize(
    "content",
    [None, b"", b"<net><broken", gzip.compress(b"not xml at all")],
    ids=["missing", "empty", "truncated-xml", "gzip-garbage"],
)
def test_bad_network_files_are_input_errors_naming_the_file(tmp_path: Path, content: bytes | None) -> None:
    net = tmp_path / "bad.net.xml.gz" if content and content[:2] == b"\x1f\x8b" else tmp_path / "bad.net.xml"
    if content is not None:
        net.write_bytes(content)
    with pytest.raises(InputError) as e:
        new_scenario(tmp_path / "x", net)
    assert e.value.file is not None and Path(e.value.file).name == net.name


def test_existing_manifest_and_bad_category(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    new_scenario(tmp_path / "x", T_NET, "S2C", "C2W")
    with pytest.raises(InputError, match="already exists"):
        new_scenario(tmp_path / "x", T_NET, "S2C", "C2W")
    assert main(["scenarios", "new", str(tmp_path / "y"), "--net", str(T_NET), "--category", "parking"]) == 2
    assert "--category" in capsys.readouterr().err


def test_netedit_example_is_a_valid_scenario_and_matches_its_plain_xml() -> None:
    """The committed example: manifest valid, its network built from the nod/edg/con files."""
    assert validate_manifest(EXAMPLE / "scenario.toml") == []
    for f in ("t_junction.nod.xml", "t_junction.edg.xml", "t_junction.con.xml", "traffic.rou.xml"):
        assert (EXAMPLE / f).is_file()
    net = load_network(T_NET)
    assert {e.getID() for e in net.getEdges() if e.getFunction() == ""} == {
        "W2C",
        "C2W",
        "E2C",
        "C2E",
        "S2C",
        "C2S",
    }
    conn = net.getEdge("S2C").getOutgoing()[net.getEdge("C2W")][0]
    assert conn.getDirection() == "l" and conn.getState() == "m"  # a left turn that must yield
