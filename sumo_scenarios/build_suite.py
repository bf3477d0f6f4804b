"""Generate the base scenarios and the default suite from the committed OSM networks.

Run once (its output is committed):

    python -m runner.batch.calibrate                # writes sumo_scenarios/scenarios/<name>/ + suites/default.toml
    python -m sumo_scenarios.build_suite --dry-run  # prints the table only

For every network in `NETWORKS`, the finders of `sumo_scenarios.locate` list candidate locations;
`PLAN` says how many of each category to take from each network, in the finders' deterministic
order. Each becomes a folder `sumo_scenarios/scenarios/<name>/` with a format-1 `scenario.toml` and a
`traffic.rou.xml` holding the timed background vehicles that meet the ego there.

Calibration (the slow part, ~10 min on 2 cores): every base is driven by SUMO's own driver
(`runner.batch.calibrate`, variant `sumo`) at each of CALIBRATION_SEEDS x SCALES. `choose_seeds` picks how
many seeds each category gets so that every category has >= 40 runs and the suite 240-260
(scenario, seed, scale) runs per variant; a base that failed (ego not at the goal within
duration_s, or any collision) at one of its suite runs is dropped. The log is
`suites/default.calibration.txt`. Locations left out by hand are in `EXCLUDE` with the reason.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import re
import shutil
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import sumolib

from sumo_scenarios import locate
from sumo_scenarios.locate import Location

PACKAGE_DIR = Path(__file__).resolve().parent
SCENARIOS_DIR = "scenarios"  # the scenario folders, under PACKAGE_DIR
NETWORKS: dict[str, str] = {
    "a10kw": "networks/a10kw/osm.net.xml.gz",
    "drt": "networks/drt/osm.net.xml.gz",
    "helsinki": "networks/helsinki/osm.net.xml.gz",
    "bs3d": "networks/bs3d/bs.net.xml.gz",
    "ingolstadt": "networks/ingolstadt/ingolstadt.net.xml.gz",
}
SHORT = {
    "on_ramp": "onramp",
    "roundabout": "roundabout",
    "intersection": "junction",
    "lane_change": "lanechange",
}

# (network, category) -> how many candidate locations (the calibration then drops some);
# intersections are also capped per junction type.
PLAN: dict[tuple[str, str], int] = {
    ("a10kw", "on_ramp"): 8,
    ("drt", "on_ramp"): 8,
    ("helsinki", "on_ramp"): 4,
    ("bs3d", "on_ramp"): 4,
    ("ingolstadt", "on_ramp"): 4,
    ("a10kw", "roundabout"): 8,
    ("helsinki", "roundabout"): 8,
    ("helsinki", "intersection"): 8,
    ("drt", "intersection"): 9,
    ("bs3d", "intersection"): 6,
    ("a10kw", "intersection"): 5,
    ("ingolstadt", "intersection"): 2,
    ("a10kw", "lane_change"): 4,
    ("drt", "lane_change"): 10,
    ("helsinki", "lane_change"): 6,
    ("bs3d", "lane_change"): 2,
    ("ingolstadt", "lane_change"): 4,
}
INTERSECTION_PER_TYPE = 3  # at most this many junctions of one type (priority / rbl / tls) per network
LANE_CHANGE_MAX_M = 420.0  # driving length of a lane-change scenario (slow leaders make it slow)

# The default suite crosses each base with its first k seeds of CALIBRATION_SEEDS (k per category,
# chosen by `choose_seeds`) and with SCALES; every such run is driven by SUMO's driver first.
CALIBRATION_SEEDS = (1, 2, 3)
SCALES = (1.0, 1.5)
SUITE_RUNS = (240, 260)  # (scenario, seed, scale) runs per variant
MIN_RUNS_PER_CATEGORY = 40
# generated background demand (veh/h) on top of the timed vehicles in traffic.rou.xml, every
# network alike (runner.sim.traffic routes only over connections cars may drive since 0e6c481, so
# Ingolstadt's bicycle lanes no longer need an exception)
VEHICLES_PER_HOUR = {"on_ramp": 300, "roundabout": 150, "intersection": 150, "lane_change": 300}

# duration_s of every base, per category. The same value is the time limit of the calibration
# runs, so a suite run at scale 1.0 is exactly a calibration run (runner.sim.traffic draws its
# departures over duration_s: another duration would be other traffic). Runs end at the goal;
# the limit only bounds a stuck run. Roundabouts get more: Helsinki's roundabout is signalised
# (57 s red phases) and it is the second network with a roundabout.
DURATION_S = {"on_ramp": 100.0, "roundabout": 150.0, "intersection": 100.0, "lane_change": 100.0}
# scenario name -> why it is left out without calibration (found by inspection)
EXCLUDE: dict[str, str] = {
    "bs3d_junction_1": "SUMO's junction model lets crossing vehicles hit the ego while it waits inside junction 269964106",
}


@dataclass(frozen=True)
class Base:
    name: str
    loc: Location
    network_file: Path
    duration_s: float
    depart_speed_mps: float
    seeds: tuple[int, ...] = CALIBRATION_SEEDS  # the suite's seeds for this base


@functools.lru_cache(maxsize=8)
def _net(path: Path) -> sumolib.net.Net:
    return locate.read_net(path)


def depart_speed(loc: Location) -> float:
    return round(0.7 * loc.desired_speed_mps, 1)


# The first traffic light of the ego's route may be red at t = 0: from its depart speed the ego
# must be able to stop before it at START_DECEL_MPS2 with START_MARGIN_M to spare. Four bases
# departed 14-48 m before a red light (ingolstadt_lanechange_1/2, a10kw_onramp_5/6), and every
# variant, SUMO's driver too, began its run with an emergency stop.
START_DECEL_MPS2 = 2.0
START_MARGIN_M = 10.0


def start_before_signal(net: sumolib.net.Net, loc: Location, v0: float) -> Location:
    """loc with its depart position moved back along route[0] (not below 0) until the ego,
    departing at v0, can stop before the first traffic light of its route (START_DECEL_MPS2,
    START_MARGIN_M)."""
    dist = locate.first_signal_m(net, loc.ego_route, loc.ego_depart_pos_m)
    need = v0 * v0 / (2.0 * START_DECEL_MPS2) + START_MARGIN_M
    if dist is None or dist >= need:
        return loc
    pos = max(0.0, math.floor(10.0 * (loc.ego_depart_pos_m - (need - dist))) / 10.0)
    return dataclasses.replace(loc, ego_depart_pos_m=pos)


def _trim_lane_change(net: sumolib.net.Net, loc: Location) -> Location:
    """Shorten a lane-change route from the front to at most LANE_CHANGE_MAX_M of driving."""
    if loc.driving_length_m <= LANE_CHANGE_MAX_M:
        return loc
    depart = loc.route_length_m - LANE_CHANGE_MAX_M
    route, pos = locate._place(net, loc.ego_route, depart)
    shift = loc.route_length_m - locate.total_length(net, route)  # removed leading length
    pos = round(pos, 1)
    streams = tuple(
        dataclasses.replace(
            s, route=tuple(route), conflict_offset_m=s.conflict_offset_m - loc.ego_depart_pos_m + pos
        )
        for s in loc.streams
    )
    del shift
    return dataclasses.replace(
        loc,
        ego_route=tuple(route),
        ego_depart_pos_m=pos,
        poi_offset_m=pos + 45.0,
        route_length_m=locate.total_length(net, route),
        streams=streams,
        ego_depart_lane=loc.ego_depart_lane
        if loc.ego_depart_lane in locate.car_lanes(net.getEdge(route[0]))
        else locate._first_lane(net, route),
        description=re.sub(
            r"^(\d+-lane road) \S+ \.\. \S+ \(\d+ m\)",
            f"\\1 {route[0]} .. {route[-1]} ({LANE_CHANGE_MAX_M:.0f} m)",
            loc.description,
        ),
    )


def select(net_name: str, net: sumolib.net.Net) -> list[Location]:
    finders = {
        "on_ramp": lambda: locate.find_on_ramps(net, net_name),
        "roundabout": lambda: locate.find_roundabouts(net, net_name),
        "intersection": lambda: locate.find_intersections(net, net_name, per_type=INTERSECTION_PER_TYPE),
        "lane_change": lambda: locate.find_multilane_segments(net, net_name),
    }
    chosen: list[Location] = []
    for (n, cat), count in PLAN.items():
        if n != net_name:
            continue
        locs = finders[cat]()
        if cat == "lane_change":
            locs = [_trim_lane_change(net, loc) for loc in locs]
        if cat == "intersection":
            # interleave junction types so a small count still covers all three
            by: dict[str, list[Location]] = {}
            for loc in locs:
                by.setdefault(loc.kind.split("_")[0], []).append(loc)
            mixed: list[Location] = []
            while any(by.values()):
                for k in sorted(by):
                    if by[k]:
                        mixed.append(by[k].pop(0))
            locs = mixed
        chosen += [loc for loc in locs if loc.streams][:count]
    return chosen


def plan_bases() -> list[Base]:
    bases: list[Base] = []
    for net_name, rel in NETWORKS.items():
        net_file = PACKAGE_DIR / rel
        net = _net(net_file)
        counters: Counter[str] = Counter()
        for loc in select(net_name, net):
            counters[loc.category] += 1
            name = f"{net_name}_{SHORT[loc.category]}_{counters[loc.category]}"
            if name in EXCLUDE:
                continue
            v0 = depart_speed(loc)
            loc = start_before_signal(net, loc, v0)
            bases.append(Base(name, loc, net_file, DURATION_S[loc.category], v0))
    return bases


def _toml_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def manifest_text(b: Base, seed: int = 1) -> str:
    loc = b.loc
    rel_net = Path("../..") / b.network_file.relative_to(PACKAGE_DIR)
    route = ", ".join(_toml_str(e) for e in loc.ego_route)
    return (
        f"# generated by sumo_scenarios/build_suite.py from sumo_scenarios/locate.py; do not edit by hand\n"
        f"format = 1\n"
        f"name = {_toml_str(b.name)}\n"
        f"category = {_toml_str(loc.category)}\n"
        f"location = {_toml_str(f'{loc.network}: {loc.description}')}\n"
        f"network = {_toml_str(rel_net.as_posix())}\n"
        f'routes = "traffic.rou.xml"\n'
        f"duration_s = {b.duration_s:.1f}\n"
        f"seed = {seed}\n\n"
        f"[ego]\n"
        f"route = [{route}]\n"
        f"depart_lane = {loc.ego_depart_lane}\n"
        f"depart_pos_m = {loc.ego_depart_pos_m:.1f}\n"
        f"depart_speed_mps = {b.depart_speed_mps:.1f}\n"
        f"desired_speed_mps = {loc.desired_speed_mps:.1f}\n"
        f"# {loc.approach_m:.0f} m before the point of interest, {loc.exit_m:.0f} m after it; "
        f"{loc.driving_length_m:.0f} m of driving\n\n"
        f"[traffic]\n"
        f"vehicles_per_hour = {VEHICLES_PER_HOUR[loc.category]}\n"
        f"random_accel_mps2 = 1.0\n"
    )


def write_base(b: Base, root: Path = PACKAGE_DIR) -> Path:
    folder = root / SCENARIOS_DIR / b.name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scenario.toml").write_text(manifest_text(b), encoding="utf-8")
    net = _net(b.network_file)
    locate.write_routes(
        net,
        b.loc,
        folder / "traffic.rou.xml",
        seed=1,
        depart_speed_mps=b.depart_speed_mps,
        duration_s=b.duration_s,
    )
    return folder


def suite_text(bases: list[Base]) -> str:
    lines = [
        "# generated by sumo_scenarios/build_suite.py; base scenarios x seeds x traffic scales",
        "format = 1",
        'name = "default"',
        'description = "Base scenarios on OpenStreetMap networks (A10KW, DRT, Helsinki, Braunschweig, '
        'Ingolstadt): on-ramps, roundabouts, intersections, lane changes"',
        'variants = ["proposed", "proposed-h0", "passive", "baseline", "sumo"]',
        "",
    ]
    for b in bases:
        lines += [
            "[[scenarios]]",
            f'path = "../{SCENARIOS_DIR}/{b.name}"',
            f"seeds = [{', '.join(str(s) for s in b.seeds)}]",
            f"traffic_scales = [{', '.join(f'{x:.1f}' for x in SCALES)}]",
            "",
        ]
    return "\n".join(lines)


def run_counts(bases: list[Base]) -> Counter[str]:
    c: Counter[str] = Counter()
    for b in bases:
        c[b.loc.category] += len(b.seeds) * len(SCALES)
    return c


def table(bases: list[Base]) -> list[str]:
    rows = [f"{'scenario':24} {'network':10} {'category':12} {'route m':>7} {'dur s':>5}  location"]
    for b in bases:
        rows.append(
            f"{b.name:24} {b.loc.network:10} {b.loc.category:12} {b.loc.driving_length_m:7.0f} "
            f"{b.duration_s:5.0f}  {b.loc.description}"
        )
    return rows


Calibrate = Callable[[list[Base], Path, list[str], int], list[Base]]


def main(argv: list[str] | None = None, calibrate: Calibrate | None = None) -> int:
    """The generator's command line. `calibrate` drives the bases with SUMO's driver; it lives
    in runner.batch.calibrate (this package does not import the runner), so
    `python -m runner.batch.calibrate` is the full build and this module's own entry point
    runs only with --dry-run or --no-calibrate."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dry-run", action="store_true", help="print the table, write nothing")
    ap.add_argument("--out", default=str(PACKAGE_DIR), help="where the scenario folders go")
    ap.add_argument(
        "--no-calibrate",
        action="store_true",
        help="skip driving every run with SUMO's driver (faster; durations are estimates)",
    )
    ap.add_argument("--workers", type=int, default=2, help="processes for the calibration runs")
    args = ap.parse_args(argv)
    if calibrate is None and not (args.dry_run or args.no_calibrate):
        ap.error("calibration drives SUMO: run `python -m runner.batch.calibrate`, or pass --dry-run / --no-calibrate")
    bases = plan_bases()
    root = Path(args.out)
    if not args.dry_run and not args.no_calibrate:
        for b in bases:
            write_base(b, root)
        log: list[str] = []
        bases = calibrate(bases, root, log, args.workers)
        print("\n".join(log))
        (root / "suites").mkdir(exist_ok=True)
        (root / "suites" / "default.calibration.txt").write_text(
            "# python -m sumo_scenarios.build_suite: every suite run driven by SUMO's own driver (variant sumo)\n"
            + "\n".join(log)
            + "\n",
            encoding="utf-8",
        )
    print("\n".join(table(bases)))
    counts = run_counts(bases)
    print("runs per category:", dict(counts), "total", sum(counts.values()))
    if args.dry_run:
        return 0
    for old in (root / SCENARIOS_DIR).glob("*/scenario.toml"):  # regenerate: drop folders written by an earlier run
        if old.read_text(encoding="utf-8").startswith("# generated by sumo_scenarios/build_suite.py"):
            shutil.rmtree(old.parent)
    for b in bases:
        write_base(b, root)
    (root / "suites").mkdir(exist_ok=True)
    (root / "suites" / "default.toml").write_text(suite_text(bases), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
