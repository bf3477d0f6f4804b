"""The road drawn under replays and Figure 3: lane areas from a SUMO network (sumolib shapes).

`load_road(net, bbox)` collects every lane (internal lanes of junctions included) whose bounding
box meets `bbox` as a polygon: the lane's centre line offset by half its width to both sides.
`draw_road(ax, road)` fills them in one collection each (lanes with white edges, which read as
lane markings; junction lanes and junction areas without), below everything else.

`trace_network(trace)` finds the network a trace was driven on: the trace's own metadata
(runner.eval.traces), else the manifest of its scenario, found by the scenario name in the run
folder's runs.csv or in the trace's file name (older CSV traces have no metadata).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from runner.eval.traces import read_meta, resolve_stored_path
from sumo_scenarios.errors import InputError

ROAD_COLOR = "#c9c9c9"
JUNCTION_COLOR = "#d4d4d4"
MARKING_COLOR = "white"
GROUND_COLOR = "#eef2e6"


@dataclass(frozen=True)
class Road:
    lanes: tuple[np.ndarray, ...]  # (n, 2) polygons of normal lanes
    junctions: tuple[np.ndarray, ...]  # internal lanes and junction shapes

    def __len__(self) -> int:
        return len(self.lanes) + len(self.junctions)


def lane_polygon(shape: np.ndarray, width_m: float) -> np.ndarray:
    """A lane's area: its centre line offset by width/2 to the left, back along the right side.

    A joint is offset along the bisector of its segments' normals, by width/2 / cos(half the
    turn) so that both segments keep their width (mitred; at most twice width/2 at sharp turns)."""
    p = np.asarray(shape, dtype=float)
    seg = np.diff(p, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    keep = length > 1e-6
    seg, length = seg[keep], length[keep]
    if not len(seg):
        return np.zeros((0, 2))
    n = np.column_stack((-seg[:, 1], seg[:, 0])) / length[:, None]
    vn = np.vstack((n[:1], n[:-1] + n[1:], n[-1:]))
    vn /= np.maximum(np.hypot(vn[:, 0], vn[:, 1]), 1e-9)[:, None]
    cos_half = np.concatenate(([1.0], (vn[1:-1] * n[1:]).sum(axis=1), [1.0]))
    vn /= np.maximum(cos_half, 0.5)[:, None]
    pts = np.vstack((p[:1], p[1:][keep]))
    half = 0.5 * float(width_m)
    return np.vstack((pts + half * vn, (pts - half * vn)[::-1]))


@functools.lru_cache(maxsize=4)
def _network_lanes(net_file: str) -> tuple[tuple[np.ndarray, tuple[float, ...], bool], ...]:
    """(polygon, bbox, internal) of every lane and junction of a network (cached per file)."""
    from sumo_scenarios.network import load_network

    net = load_network(net_file, with_internal=True)
    out = []
    for edge in net.getEdges(withInternal=True):
        internal = edge.getFunction() == "internal"
        for lane in edge.getLanes():
            poly = lane_polygon(np.asarray(lane.getShape(), dtype=float), lane.getWidth())
            if len(poly):
                out.append((poly, (*poly.min(axis=0), *poly.max(axis=0)), internal))
    for node in net.getNodes():
        shape = np.asarray(node.getShape(), dtype=float).reshape(-1, 2)
        if len(shape) >= 3:
            out.append((shape, (*shape.min(axis=0), *shape.max(axis=0)), True))
    return tuple(out)


def load_road(net_file: str | Path, bbox: tuple[float, float, float, float]) -> Road:
    """The lanes of `net_file` whose area meets bbox = (xmin, ymin, xmax, ymax) [m]."""
    x0, y0, x1, y1 = bbox
    lanes: list[np.ndarray] = []
    junctions: list[np.ndarray] = []
    for poly, (a0, b0, a1, b1), internal in _network_lanes(str(Path(net_file).resolve())):
        if a1 < x0 or a0 > x1 or b1 < y0 or b0 > y1:
            continue
        (junctions if internal else lanes).append(poly)
    return Road(tuple(lanes), tuple(junctions))


def draw_road(ax, road: Road, zorder: float = 0.0) -> None:
    """Junctions, then lanes with white edges, below `zorder` + 1 (the axes' background: ground)."""
    from matplotlib.collections import PolyCollection

    ax.set_facecolor(GROUND_COLOR)
    if road.junctions:
        ax.add_collection(
            PolyCollection(
                list(road.junctions),
                facecolors=JUNCTION_COLOR,
                edgecolors="none",
                zorder=zorder,
                antialiased=False,
            ),
            autolim=False,
        )
    if road.lanes:
        ax.add_collection(
            PolyCollection(
                list(road.lanes),
                facecolors=ROAD_COLOR,
                edgecolors=MARKING_COLOR,
                linewidths=0.6,
                zorder=zorder + 0.5,
            ),
            autolim=False,
        )


def _scenario_name_of(trace: Path) -> str | None:
    """The manifest name of a trace's scenario: runs.csv's scenario_name of the row whose key is the
    trace's stem, else the stem's scenario part without a traffic scale (`name@x1.5`)."""
    stem = trace.stem
    parts = stem.rsplit("__", 2)
    if len(parts) != 3:
        return None
    runs = trace.parent.parent / "runs.csv"
    if runs.is_file():
        import pandas as pd

        try:
            df = pd.read_csv(runs, dtype=str, keep_default_na=False)
            hit = df[(df["scenario"] == parts[0]) & (df["seed"] == parts[1]) & (df["variant"] == parts[2])]
            if len(hit) and hit["scenario_name"].iloc[0]:
                return str(hit["scenario_name"].iloc[0])
        except (OSError, KeyError, ValueError, pd.errors.ParserError):
            pass
    return parts[0].split("@x", 1)[0]


def trace_network(trace: Path, override: Path | None = None) -> Path:
    """The SUMO network a trace was driven on (module docstring); InputError naming the trace if
    none is found. `override` (replay's --net) wins."""
    trace = Path(trace)
    if override is not None:
        if not Path(override).is_file():
            raise InputError(override, "--net", "a SUMO network file (.net.xml or .net.xml.gz)")
        return Path(override)
    found = resolve_stored_path(str(read_meta(trace).get("network", "")))
    if found is not None:
        return found
    name = _scenario_name_of(trace)
    if name:
        from sumo_scenarios.manifest import load_manifest
        from sumo_scenarios.suite import find_scenario

        try:
            return Path(load_manifest(find_scenario(name)).network)
        except InputError:
            pass
    raise InputError(
        trace,
        "network",
        "the network the run drove on: a parquet trace names it in its metadata, an older CSV trace "
        "through its scenario's name (not found); pass --net FILE.net.xml",
    )
