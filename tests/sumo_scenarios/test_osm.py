"""`import_osm` / `gbmp scenarios import-osm` with the real netconvert on small OSM inputs."""

from __future__ import annotations

import gzip
import sys
from pathlib import Path

import pytest

from runner.cli import main
from sumo_scenarios import osm
from sumo_scenarios.errors import InputError
from sumo_scenarios.locate_net import read_net

pytestmark = pytest.mark.sumo

# A ~300 m x 300 m town: a two-lane secondary road W-E with a signalised crossing, a residential
# road N-S, and a one-way roundabout (junction=roundabout) on the east end. Coordinates near
# 52.5 N 13.4 E (1e-3 deg lat = 111 m, 1e-3 deg lon = 68 m).
_NODES = {
    1: (52.5000, 13.3950),
    2: (52.5000, 13.4000),
    3: (52.5000, 13.4045),
    4: (52.5025, 13.4000),
    5: (52.4975, 13.4000),
    # roundabout ring around (52.5000, 13.4060), radius ~15 m
    10: (52.5000, 13.40475),
    11: (52.50013, 13.4060),
    12: (52.5000, 13.40725),
    13: (52.49987, 13.4060),
    14: (52.5000, 13.4110),
    15: (52.5030, 13.4060),
    16: (52.4970, 13.4060),
}


def _osm_xml(ways: list[str], signal_node: int | None = 2) -> str:
    nodes = []
    for nid, (lat, lon) in _NODES.items():
        tag = '<tag k="highway" v="traffic_signals"/>' if nid == signal_node else ""
        nodes.append(f'  <node id="{nid}" version="1" lat="{lat}" lon="{lon}">{tag}</node>')
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6" generator="test">\n'
        + "\n".join(nodes)
        + "\n"
        + "\n".join(ways)
        + "\n</osm>\n"
    )


def _way(wid: int, refs: list[int], **tags: str) -> str:
    nds = "".join(f'<nd ref="{r}"/>' for r in refs)
    tg = "".join(f'<tag k="{k}" v="{v}"/>' for k, v in tags.items())
    return f'  <way id="{wid}" version="1">{nds}{tg}</way>'


TOWN = _osm_xml(
    [
        _way(100, [1, 2, 3, 10], highway="secondary", lanes="2", maxspeed="50", name="Hauptstrasse"),
        _way(101, [4, 2, 5], highway="residential", name="Nebenweg"),
        _way(102, [10, 13, 12, 11, 10], highway="secondary", junction="roundabout"),
        _way(103, [12, 14], highway="secondary", name="Ostweg"),
        _way(104, [11, 15], highway="tertiary"),
        _way(105, [13, 16], highway="tertiary"),
    ]
)
FOOTPATHS_ONLY = _osm_xml(
    [
        _way(200, [1, 2, 3], highway="footway"),
        _way(201, [4, 2, 5], highway="cycleway"),
    ],
    signal_node=None,
)


def test_import_builds_a_car_network_with_roundabout_signal_and_source(tmp_path: Path) -> None:
    src = tmp_path / "town.osm"
    src.write_text(TOWN, encoding="utf-8")
    net_file = osm.import_osm(src, tmp_path / "out")
    assert net_file == tmp_path / "out" / "osm.net.xml.gz"
    with gzip.open(net_file, "rt", encoding="utf-8") as fh:
        assert "<net " in fh.read(4000)
    net = read_net(net_file)
    car = [e for e in net.getEdges() if e.getFunction() == "" and e.allows("passenger")]
    assert len(car) >= 8
    assert len(net.getRoundabouts()) == 1
    assert len(net.getTrafficLights()) == 1
    names = {e.getName() for e in car}
    assert "Hauptstrasse" in names  # --output.street-names
    source = (tmp_path / "out" / "SOURCE.md").read_text(encoding="utf-8")
    assert "--keep-edges.by-vclass passenger" in source and "--roundabouts.guess" in source
    assert "$SUMO_HOME/data/typemap/osmNetconvert.typ.xml" in source
    assert str(tmp_path) not in source  # portable: no machine paths


def test_import_accepts_gzipped_osm(tmp_path: Path) -> None:
    src = tmp_path / "town.osm.gz"
    src.write_bytes(gzip.compress(TOWN.encode()))
    net = read_net(osm.import_osm(src, tmp_path / "out"))
    assert len(net.getRoundabouts()) == 1


def test_pbf_goes_through_pyosmium_or_says_how_to_get_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    xml = tmp_path / "town.osm"
    xml.write_text(TOWN, encoding="utf-8")
    pbf = tmp_path / "town.osm.pbf"
    try:
        import osmium
    except ImportError:
        osmium = None
    if osmium is not None:
        with osmium.SimpleWriter(str(pbf)) as w:
            for obj in osmium.FileProcessor(str(xml)):
                w.add(obj)
        net = read_net(osm.import_osm(pbf, tmp_path / "out"))
        assert len(net.getRoundabouts()) == 1
        assert "pyosmium" in (tmp_path / "out" / "SOURCE.md").read_text(encoding="utf-8")
    else:
        pbf.write_bytes(b"\x00\x00\x00\x0dnot really a pbf")
    monkeypatch.setitem(sys.modules, "osmium", None)  # import osmium -> ImportError
    with pytest.raises(InputError) as e:
        osm.import_osm(pbf, tmp_path / "out2")
    assert "pip install osmium" in str(e.value) and e.value.file == str(pbf)


def test_corrupt_pbf_is_an_input_error(tmp_path: Path) -> None:
    pytest.importorskip("osmium")
    bad = tmp_path / "bad.osm.pbf"
    bad.write_bytes(b"\x00\x00\x00\x0e" + b"garbage" * 50)
    with pytest.raises(InputError) as e:
        osm.import_osm(bad, tmp_path / "out")
    assert e.value.file == str(bad)


@pytest.mark.parametrize(
    "content, expected",
    [
        (None, "not found"),
        (b"", "empty"),
        (b"\x89PNG\r\n\x1a\n\x00\x00binary", "not an OSM XML file"),
        (b'<?xml version="1.0"?><routes><vehicle id="a"/></routes>', "root element is <routes>"),
        (TOWN[: len(TOWN) // 2].encode(), "netconvert could not build a network"),
        (FOOTPATHS_ONLY.encode(), "passenger cars"),
    ],
    ids=["missing", "empty", "binary", "not-osm", "truncated", "car-free"],
)
def test_bad_input_is_an_input_error_naming_the_file(
    tmp_path: Path, content: bytes | None, expected: str
) -> None:
    src = tmp_path / "in.osm"
    if content is not None:
        src.write_bytes(content)
    with pytest.raises(InputError) as e:
        osm.import_osm(src, tmp_path / "out")
    assert e.value.file == str(src)
    assert expected in e.value.expected
    assert not (tmp_path / "out" / osm.NET_NAME).exists()


def test_real_raceway_osm_from_sumo_is_car_free(tmp_path: Path) -> None:
    """spreewaldring.osm (real OSM, shipped with SUMO) holds a raceway and service roads only."""
    src = osm.sumo_home() / "tools" / "game" / "racing" / "spreewaldring.osm"
    with pytest.raises(InputError) as e:
        osm.import_osm(src, tmp_path / "out")
    assert "passenger cars" in e.value.expected


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "town.osm"
    src.write_text(TOWN, encoding="utf-8")
    assert main(["scenarios", "import-osm", str(src), "-o", str(tmp_path / "ok")]) == 0
    assert "passenger edges" in capsys.readouterr().out
    bad = tmp_path / "broken.osm"
    bad.write_text("this is not xml", encoding="utf-8")
    assert main(["scenarios", "import-osm", str(bad), "-o", str(tmp_path / "no")]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "Traceback" not in err


def test_stderr_summary_keeps_errors_and_counts_warnings() -> None:
    text = (
        "Warning: Cannot find proj.db\nWarning: a\nWarning: b\nError: the input is broken\n"
        "Quitting (on error).\n"
    )
    s = osm.summarise_stderr(text)
    assert s.startswith("Error: the input is broken")
    assert "2 warnings" in s and "proj.db" not in s
