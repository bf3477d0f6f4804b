"""Typed helpers over sumolib networks: loading (cached), route checks, lengths, shortest routes.

Everything that reads a `.net.xml` / `.net.xml.gz` outside libsumo goes through here, so a bad
file becomes one `InputError` naming it instead of a SAX traceback.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path

import sumolib

from sumo_scenarios.errors import InputError
from sumo_scenarios.files import regular_file_problem, resolve

PASSENGER = "passenger"


@functools.lru_cache(maxsize=8)  # networks cost 16-56 MB each; a suite uses a handful
def _read_net(path: str, mtime_ns: int, size: int, with_internal: bool) -> sumolib.net.Net:
    del mtime_ns, size  # part of the cache key only: an edited file is read again
    return sumolib.net.readNet(path, withInternal=with_internal)


def load_network(path: str | Path, with_internal: bool = True) -> sumolib.net.Net:
    """Read a SUMO network (plain or gzip), cached per (path, mtime, size, with_internal).

    Raises InputError(path, None, ...) when the file is missing, unreadable, not XML or holds
    no edges. The returned object is shared between callers: do not modify it.
    """
    p, _ = resolve(path)
    why = regular_file_problem(p)
    if why is not None:
        raise InputError(p, None, f"expected a SUMO network file (.net.xml or .net.xml.gz): {why}")
    st = p.stat()
    try:
        net = _read_net(str(p), st.st_mtime_ns, st.st_size, with_internal)
    except Exception as e:  # sumolib raises SAX, gzip, EOF, Key and Value errors alike
        if isinstance(e, KeyError):  # sumolib indexes XML attributes directly
            reason = f"an element lacks the required attribute {e}"
        else:
            reason = str(e).strip() or type(e).__name__
        expected = f"not a readable SUMO network (.net.xml or .net.xml.gz): {reason}"
        raise InputError(p, None, expected) from None
    if not any(e.getFunction() != "internal" for e in net.getEdges()):
        raise InputError(p, None, "SUMO network has no edges (is this a .net.xml file?)")
    return net


def edge_problem(net: sumolib.net.Net, edge_id: str, vclass: str = PASSENGER) -> str | None:
    """Why `edge_id` cannot be driven by `vclass` in `net`, or None if it can."""
    if not net.hasEdge(edge_id):
        return f"edge '{edge_id}' is not in the network"
    edge = net.getEdge(edge_id)
    if edge.getFunction() == "internal":
        return f"edge '{edge_id}' is an internal junction edge; list normal edges only"
    if not edge.allows(vclass):
        return f"edge '{edge_id}' has no lane that allows vClass {vclass}"
    return None


def indexed_route_problems(
    net: sumolib.net.Net, edges: Sequence[str], vclass: str = PASSENGER
) -> list[tuple[int, str]]:
    """(index into `edges`, message) for every unknown edge and every unconnected consecutive pair.

    A pair is connected when some connection from edges[i] to edges[i+1] has both lanes and the
    connection itself allowing `vclass`. The pair problem is reported at the later index.
    """
    problems: list[tuple[int, str]] = []
    if not edges:
        return [(0, "route is empty; expected at least one edge id")]
    ok = [False] * len(edges)
    for i, eid in enumerate(edges):
        msg = edge_problem(net, eid, vclass)
        if msg is None:
            ok[i] = True
        else:
            problems.append((i, msg))
    for i in range(1, len(edges)):
        if not (ok[i - 1] and ok[i]):
            continue
        prev, cur = net.getEdge(edges[i - 1]), net.getEdge(edges[i])
        if cur not in prev.getAllowedOutgoing(vclass):
            reachable = sorted(e.getID() for e in prev.getAllowedOutgoing(vclass))
            hint = ", ".join(f"'{r}'" for r in reachable[:6]) or "none"
            problems.append(
                (i, f"no {vclass} connection from '{edges[i - 1]}' to '{edges[i]}' (reachable: {hint})")
            )
    problems.sort(key=lambda p: p[0])
    return problems


def route_problems(net: sumolib.net.Net, edges: Sequence[str], vclass: str = PASSENGER) -> list[str]:
    """Human-readable problems of a route, each prefixed `route[i]: `; empty when drivable."""
    return [f"route[{i}]: {msg}" for i, msg in indexed_route_problems(net, edges, vclass)]


def _connection_length_m(net: sumolib.net.Net, a: str, b: str, vclass: str) -> float:
    """Length of the internal lanes of the first `vclass` connection a -> b (0 without internals)."""
    conns = net.getEdge(a).getAllowedOutgoing(vclass).get(net.getEdge(b), [])
    if not conns:
        return 0.0
    length = 0.0
    via = conns[0].getViaLaneID()
    seen: set[str] = set()
    while via and via not in seen and net.hasEdge(via.rsplit("_", 1)[0]):
        seen.add(via)
        lane = net.getLane(via)
        length += lane.getLength()
        outs = lane.getOutgoing()
        via = outs[0].getViaLaneID() if outs else ""
    return length


def route_length_m(net: sumolib.net.Net, edges: Sequence[str], vclass: str = PASSENGER) -> float:
    """Driving length of a route: edge lengths plus the junction-internal lanes between them
    (the latter only when the network was loaded with internal edges).

    Raises InputError(None, "route[i]", ...) when the route is not drivable by `vclass`.
    """
    problems = indexed_route_problems(net, edges, vclass)
    if problems:
        i, msg = problems[0]
        raise InputError(None, f"route[{i}]", msg)
    total = sum(net.getEdge(e).getLength() for e in edges)
    total += sum(_connection_length_m(net, a, b, vclass) for a, b in zip(edges, edges[1:], strict=False))
    return float(total)


def shortest_route(
    net: sumolib.net.Net, from_edge: str, to_edge: str, vclass: str = PASSENGER
) -> tuple[str, ...] | None:
    """Shortest (by length) normal-edge route from `from_edge` to `to_edge` for `vclass`, or None.

    Raises InputError(None, "from"/"to", ...) for an edge that is unknown or not drivable.
    """
    for key, eid in (("from", from_edge), ("to", to_edge)):
        msg = edge_problem(net, eid, vclass)
        if msg is not None:
            raise InputError(None, key, msg)
    path, _cost = net.getShortestPath(net.getEdge(from_edge), net.getEdge(to_edge), vClass=vclass)
    if path is None:
        return None
    return tuple(e.getID() for e in path if e.getFunction() != "internal")

