"""sumo_scenarios.network on the committed tiny net (a-b-c-d straight, T branch at c)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from sumo_scenarios.errors import InputError
from sumo_scenarios.network import (
    load_network,
    route_length_m,
    route_problems,
    shortest_route,
)
from tests.sumo_scenarios.conftest import NETS, TINY_NET

EDGE_LENGTHS_M = {"e0": 98.5, "e1": 93.8, "e2": 95.3}


def test_load_is_cached_and_reloaded_after_an_edit(tmp_path: Path) -> None:
    f = tmp_path / "n.net.xml"
    shutil.copy(TINY_NET, f)
    a = load_network(f)
    assert load_network(f) is a
    assert load_network(f, with_internal=False) is not a
    f.write_text(TINY_NET.read_text().replace('id="iso"', 'id="iso2"').replace('"iso_0"', '"iso2_0"'))
    os.utime(f, ns=(1, 1))
    b = load_network(f)
    assert b is not a
    assert b.hasEdge("iso2") and not b.hasEdge("iso")


def test_gz_and_plain_give_the_same_edges() -> None:
    plain = load_network(TINY_NET)
    gz = load_network(NETS / "tiny.net.xml.gz")
    ids = lambda n: sorted(e.getID() for e in n.getEdges())  # noqa: E731
    assert ids(plain) == ids(gz)


def test_missing_and_garbage_files_raise_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError) as err:
        load_network(tmp_path / "none.net.xml")
    assert err.value.file == str((tmp_path / "none.net.xml").resolve())
    bad = tmp_path / "bad.net.xml"
    bad.write_text("not xml at all")
    with pytest.raises(InputError, match="not a readable SUMO network"):
        load_network(bad)


def test_route_problems() -> None:
    net = load_network(TINY_NET)
    assert route_problems(net, ["e0", "e1", "e2"]) == []
    assert route_problems(net, ["e0", "e1", "side"]) == []
    probs = route_problems(net, ["e0", "e2", "foo", "e1", "bike"])
    assert probs[0].startswith("route[1]: no passenger connection from 'e0' to 'e2'")
    assert probs[1] == "route[2]: edge 'foo' is not in the network"
    assert probs[2].startswith("route[4]: edge 'bike'")
    assert len(probs) == 3  # pairs next to an unknown edge are not reported twice
    # the bicycle spur is connected for bicycles, not for cars
    assert route_problems(net, ["e1", "bike"], vclass="bicycle") == []
    assert route_problems(net, []) == ["route[0]: route is empty; expected at least one edge id"]


def test_route_length_counts_junction_lanes_only_with_internals() -> None:
    plain_sum = sum(EDGE_LENGTHS_M.values())
    without = route_length_m(load_network(TINY_NET, with_internal=False), ["e0", "e1", "e2"])
    assert without == pytest.approx(plain_sum, abs=1e-6)
    with_int = route_length_m(load_network(TINY_NET), ["e0", "e1", "e2"])
    # two junctions at b and c, each a few metres of internal lane, straight through
    assert plain_sum + 5.0 < with_int < plain_sum + 25.0
    with pytest.raises(InputError) as err:
        route_length_m(load_network(TINY_NET), ["e0", "e2"])
    assert err.value.key == "route[1]"


def test_shortest_route() -> None:
    net = load_network(TINY_NET)
    assert shortest_route(net, "e0", "side") == ("e0", "e1", "side")
    assert shortest_route(net, "e0", "e0") == ("e0",)
    assert shortest_route(net, "e2", "e0") is None  # one-way road
    assert shortest_route(net, "e0", "iso") is None
    with pytest.raises(InputError) as err:
        shortest_route(net, "nope", "e2")
    assert err.value.key == "from"
    with pytest.raises(InputError) as err:
        shortest_route(net, "e0", "bike")
    assert err.value.key == "to"


@pytest.mark.sumo
def test_committed_net_matches_its_plain_xml_sources(built_tiny_net: Path) -> None:
    """Guards the committed tiny.net.xml against drifting from tiny.nod.xml / tiny.edg.xml."""
    built, committed = load_network(built_tiny_net), load_network(TINY_NET)

    def shape(net):  # noqa: ANN001
        return {
            e.getID(): (len(e.getLanes()), round(e.getLength(), 2),
                        tuple(ln.allows("passenger") for ln in e.getLanes()),
                        tuple(sorted(o.getID() for o in e.getAllowedOutgoing("passenger"))))
            for e in net.getEdges() if e.getFunction() != "internal"
        }

    assert shape(built) == shape(committed)
    assert {eid: v[1] for eid, v in shape(built).items() if eid in EDGE_LENGTHS_M} == EDGE_LENGTHS_M
