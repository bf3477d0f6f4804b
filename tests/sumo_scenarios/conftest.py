"""Fixtures for sumo_scenarios tests: the committed tiny network, the validation corpus, and a
helper that writes manifests into tmp_path."""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
NETS = HERE / "nets"
CORPUS = HERE / "corpus"
TINY_NET = NETS / "tiny.net.xml"

GOOD_MANIFEST = """\
format = 1
name = "{name}"
category = "{category}"
network = "{network}"
duration_s = 20.0
seed = 1

[ego]
route = ["e0", "e1", "e2"]
depart_lane = 1
depart_pos_m = 5.0
depart_speed_mps = 10.0
desired_speed_mps = 20.0
{traffic}"""


@pytest.fixture(scope="session")
def sumo_home() -> Path:
    import sumo

    return Path(sumo.SUMO_HOME)


@pytest.fixture(scope="session")
def built_tiny_net(tmp_path_factory: pytest.TempPathFactory, sumo_home: Path) -> Path:
    """tiny.net.xml rebuilt from its plain XML sources with the real netconvert."""
    out = tmp_path_factory.mktemp("nets")
    for f in ("tiny.nod.xml", "tiny.edg.xml", "tiny.netccfg"):
        shutil.copy(NETS / f, out / f)
    env = dict(os.environ, SUMO_HOME=str(sumo_home))
    subprocess.run([str(sumo_home / "bin" / "netconvert"), "-c", "tiny.netccfg"], cwd=out, env=env,
                   check=True, capture_output=True, timeout=60)
    return out / "tiny.net.xml"


@pytest.fixture
def write_scenario(tmp_path: Path) -> Callable[..., Path]:
    """write_scenario(folder_name, name=..., category=..., traffic=True, text=None) -> folder."""

    def write(folder: str, name: str | None = None, category: str = "lane_change", traffic: bool = True,
              text: str | None = None) -> Path:
        d = tmp_path / folder
        d.mkdir(parents=True, exist_ok=True)
        if text is None:
            tr = "\n[traffic]\nvehicles_per_hour = 600.0\n" if traffic else ""
            text = GOOD_MANIFEST.format(name=name or folder, category=category, network=TINY_NET.as_posix(),
                                        traffic=tr)
        (d / "scenario.toml").write_text(text)
        return d

    return write


def assert_sumo_driver_reaches_goal(manifest: Path) -> None:
    """SUMO's own driver (runner.sim.loop variant `sumo`) drives the scenario at its manifest seed
    to the goal before duration_s, with no collision by SUMO or by the box check."""
    import tempfile

    from runner.sim.loop import run_scenario
    from sumo_scenarios.manifest import load_manifest

    sc = load_manifest(manifest)
    with tempfile.TemporaryDirectory() as tmp:
        out = run_scenario(sc, "sumo", sc.seed, Path(tmp))
    assert out.status == "ok", out.reason
    assert out.goal_reached, (out.reason, out.sim_time_s, out.progress_m, out.route_length_m)
    assert out.collision_events == []
    assert int(out.steps["collisions"].sum()) == 0 and int(out.steps["collisions_geometric"].sum()) == 0
    assert out.sim_time_s < sc.duration_s
