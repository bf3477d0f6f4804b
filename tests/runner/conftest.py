"""Fixtures for the runner's SUMO tests: tiny networks, scenarios, a scripted path follower.

The tiny networks live in tests/runner/nets as plain XML (+ build.sh) and the built net; the
built file is rebuilt with netconvert when missing. A10KW is the project's copy of SUMO's
OpenStreetMap-derived motorway network.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from planner.types import Observation, PlanResult, Trajectory
from sumo_scenarios.manifest import EgoSpec, Scenario, TrafficSpec

NETS = Path(__file__).resolve().parent / "nets"
ROOT = Path(__file__).resolve().parents[2]
A10KW = ROOT / "sumo_scenarios" / "networks" / "a10kw" / "osm.net.xml.gz"
# Entry 151495035#2 (2 lanes) -> once around most of the roundabout -> exit 4935288.
A10_ROUNDABOUT_ROUTE = (
    "151495035#2",
    "253109041",
    "253109045",
    "253109042",
    "253109039",
    "253109043",
    "4935288",
)


def netconvert(nodes: Path, edges: Path, net: Path, *options: str) -> Path:
    """Build `net` from plain node and edge XML with SUMO's netconvert (warnings off)."""
    import sumo

    subprocess.run(
        [
            str(Path(sumo.SUMO_HOME) / "bin" / "netconvert"),
            "--node-files",
            str(nodes),
            "--edge-files",
            str(edges),
            *options,
            "--output-file",
            str(net),
            "--no-warnings",
            "true",
        ],
        check=True,
        capture_output=True,
    )
    return net


def _built(name: str, *options: str) -> Path:
    """tests/runner/nets/<name>.net.xml, rebuilt from its plain XML when missing."""
    net = NETS / f"{name}.net.xml"
    if not net.exists():
        netconvert(NETS / f"{name}.nod.xml", NETS / f"{name}.edg.xml", net, *options)
    return net


@pytest.fixture(scope="session")
def cross_net() -> Path:
    """Four-arm priority junction C: main road W-E (2 lanes each way, 13.89 m/s) priority 3,
    minor road S-N (1 lane each way) priority 1; arms 250 m."""
    return _built("cross", "--no-turnarounds", "true")


@pytest.fixture(scope="session")
def kink_net() -> Path:
    """One lane A-B (13.89 m/s), its shape turning by 0.34 rad at a vertex 150 m along it."""
    return _built("kink")


@pytest.fixture(scope="session")
def a10_net() -> Path:
    return A10KW


def make_scenario(
    net: Path,
    route: tuple[str, ...],
    *,
    lane: int = 0,
    pos: float = 10.0,
    speed: float = 10.0,
    desired: float = 12.0,
    duration: float = 30.0,
    seed: int = 1,
    vph: float | None = None,
    accel: float = 1.0,
    routes: Path | None = None,
    name: str = "test",
) -> Scenario:
    traffic = TrafficSpec(vph, accel) if vph is not None else None
    return Scenario(
        name=name,
        category="intersection",
        network=Path(net),
        routes=routes,
        duration_s=duration,
        seed=seed,
        ego=EgoSpec(tuple(route), lane, pos, speed, desired),
        traffic=traffic,
        manifest_path=Path(net),
        folder=Path(net).parent,
        random_accel_mps2=accel,
    )


@dataclasses.dataclass
class PathFollower:
    """A scripted stand-in planner: drive along the reference path at `speed_mps`, optionally
    moving to lane offset `target_offset` (smooth cosine blend over `lc_duration_s`) from
    `lc_start_s` on. Trajectory sampled at 0.1 s over 3 s. Counts its calls."""

    speed_mps: float = 10.0
    target_offset: int = 0
    lc_start_s: float = math.inf
    lc_duration_s: float = 4.0
    name: str = "path-follower"
    calls: int = 0

    def plan(self, obs: Observation) -> PlanResult:
        self.calls += 1
        px, py = obs.reference_path.x, obs.reference_path.y
        cum = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(px), np.diff(py)))))
        from runner.sim.lanegraph import project

        s0, d0, _ = project(px, py, cum, obs.ego.x_m, obs.ego.y_m)
        t = np.arange(0.0, 3.0001, 0.1)
        s = s0 + self.speed_mps * t
        d = np.zeros_like(t)
        if self.target_offset:
            # before SUMO maps the ego onto the target lane its d grows towards the band's centre;
            # afterwards the path is the target lane and d (now of the other sign) goes to 0
            side = math.copysign(1.0, self.target_offset)
            switched = d0 * side < -0.1
            band = next(
                (b for b in obs.lanes if b.offset == self.target_offset and b.s_start_m <= s0 <= b.s_end_m),
                None,
            )
            d_goal = 0.0 if switched or band is None else band.d_center_m
            begin = max(obs.time_s, self.lc_start_s)
            end_t = self.lc_start_s + self.lc_duration_s
            frac = np.clip((obs.time_s + t - begin) / max(end_t - begin, 0.1), 0.0, 1.0)
            d = d0 + (d_goal - d0) * 0.5 * (1 - np.cos(np.pi * frac))
        hx = np.gradient(np.interp(s, cum, px))
        hy = np.gradient(np.interp(s, cum, py))
        theta = np.unwrap(np.arctan2(hy, hx))
        x = np.interp(s, cum, px) - np.sin(theta) * d
        y = np.interp(s, cum, py) + np.cos(theta) * d
        heading = np.unwrap(np.arctan2(np.gradient(y), np.gradient(x)))
        n = len(t)
        traj = Trajectory(
            t,
            x,
            y,
            heading,
            np.full(n, self.speed_mps),
            np.zeros(n),
            np.zeros(n),
            s,
            d,
            np.zeros(n, dtype=int),
        )
        return PlanResult(traj, stats={"cost": 0.0, "nodes_expanded": 1.0, "nodes_generated": 1.0})


@pytest.fixture
def path_follower() -> type[PathFollower]:
    return PathFollower


def write_obstacle_routes(path: Path, edge_route: tuple[str, ...], lane: int, stop_pos_m: float) -> Path:
    """A route file with one vehicle 'obstacle' parked (stopped) on `lane` at `stop_pos_m`."""
    path.write_text(
        "<routes>\n"
        f'  <route id="obst_r" edges="{" ".join(edge_route)}"/>\n'
        f'  <vehicle id="obstacle" route="obst_r" depart="0" departLane="{lane}" '
        f'departPos="{stop_pos_m - 5:.1f}" departSpeed="0">\n'
        f'    <stop lane="{edge_route[0]}_{lane}" endPos="{stop_pos_m:.1f}" duration="10000"/>\n'
        "  </vehicle>\n</routes>\n"
    )
    return path
