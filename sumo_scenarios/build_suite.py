"""Generate the base scenarios and the default suite from the committed OSM networks.

Run once (its output is committed):

    python -m sumo_scenarios.build_suite            # writes sumo_scenarios/<scenario>/ + suites/default.toml
    python -m sumo_scenarios.build_suite --dry-run  # prints the table only

For every network in `NETWORKS`, the finders of `sumo_scenarios.locate` list candidate locations;
`PLAN` says how many of each category (and kind) to take from each network, in the finders'
deterministic order. Each chosen location becomes a folder `sumo_scenarios/<name>/` with a
format-1 `scenario.toml` and a `traffic.rou.xml` holding the timed background vehicles that meet
the ego there (seeded by the scenario's seed). `suites/default.toml` expands the base scenarios by
seeds and traffic scales so that every category has >= 40 runs and the suite has 240-260
(scenario, seed, scale) runs per variant.

Locations that SUMO's own driver could not complete (ego not arriving, or a collision, in
tests/sumo_scenarios/test_default_suite.py) are listed in `EXCLUDE` with the reason.
"""

from __future__ import annotations

import argparse
import functools
import math
import shutil
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import sumolib

from sumo_scenarios import locate
from sumo_scenarios.locate import Location

PACKAGE_DIR = Path(__file__).resolve().parent
NETWORKS: dict[str, str] = {
    "a10kw": "networks/a10kw/osm.net.xml.gz",
    "drt": "networks/drt/osm.net.xml.gz",
    "helsinki": "networks/helsinki/osm.net.xml.gz",
    "bs3d": "networks/bs3d/bs.net.xml.gz",
    "ingolstadt": "networks/ingolstadt/ingolstadt.net.xml.gz",
}
SHORT = {"on_ramp": "onramp", "roundabout": "roundabout", "intersection": "junction", "lane_change": "lanechange"}

# (network, category) -> how many locations; intersections are also capped per junction type.
PLAN: dict[tuple[str, str], int] = {
    ("a10kw", "on_ramp"): 4, ("drt", "on_ramp"): 3,
    ("a10kw", "roundabout"): 6, ("helsinki", "roundabout"): 6,
    ("helsinki", "intersection"): 6, ("drt", "intersection"): 5, ("bs3d", "intersection"): 5,
    ("a10kw", "intersection"): 3, ("ingolstadt", "intersection"): 2,
    ("a10kw", "lane_change"): 4, ("drt", "lane_change"): 6, ("helsinki", "lane_change"): 6,
    ("bs3d", "lane_change"): 2, ("ingolstadt", "lane_change"): 2,
}
INTERSECTION_PER_TYPE = 2  # at most this many junctions of one type (priority / rbl / tls) per network
LANE_CHANGE_MAX_M = 420.0  # driving length of a lane-change scenario (slow leaders make it slow)

# per category: (seeds, traffic scales) in the default suite
SUITE_EXPANSION: dict[str, tuple[tuple[int, ...], tuple[float, ...]]] = {
    "on_ramp": ((1, 2, 3, 4), (1.0, 1.5)),
    "roundabout": ((1, 2, 3), (1.0, 1.5)),
    "intersection": ((1, 2), (1.0, 1.5)),
    "lane_change": ((1, 2), (1.0, 1.5)),
}
# generated background demand (veh/h) on top of the timed vehicles in traffic.rou.xml
VEHICLES_PER_HOUR = {"on_ramp": 600, "roundabout": 300, "intersection": 300, "lane_change": 600}

# scenario name -> why SUMO's own driver cannot complete it (found by the drivability check)
EXCLUDE: dict[str, str] = {
    "bs3d_junction_1": "SUMO's junction model lets crossing vehicles hit the ego while it waits inside junction 269964106",
    "helsinki_lanechange_3": "SUMO delays the ego's insertion by ~45 s (depart lane blocked), goal not reached",
    "helsinki_lanechange_4": "SUMO delays the ego's insertion by ~45 s (depart lane blocked), goal not reached",
}


@dataclass(frozen=True)
class Base:
    name: str
    loc: Location
    network_file: Path
    duration_s: float
    depart_speed_mps: float


@functools.lru_cache(maxsize=8)
def _net(path: Path) -> sumolib.net.Net:
    return locate.read_net(path)


def _red_time_s(net: sumolib.net.Net, loc: Location) -> float:
    """Longest red (non-green) stretch of the ego's signal at its point of interest, seconds."""
    route = list(loc.ego_route)
    for a, b in zip(route, route[1:]):
        for c in net.getEdge(a).getOutgoing().get(net.getEdge(b), []):
            if not c.getTLSID():
                continue
            idx = c.getTLLinkIndex()
            worst = 0.0
            for prog in [locate.active_program(net.getTLS(c.getTLSID()).getPrograms())]:
                phases = prog.getPhases()
                red = [ph.duration if not (0 <= idx < len(ph.state) and ph.state[idx] in "Gg") else 0.0
                       for ph in phases]
                run, best = 0.0, 0.0
                for r in red + red:  # cyclic
                    run = run + r if r > 0 else 0.0
                    best = max(best, run)
                worst = max(worst, min(best, sum(ph.duration for ph in phases)))
            return worst
    return 0.0


def depart_speed(loc: Location) -> float:
    return round(0.7 * loc.desired_speed_mps, 1)


def duration_for(net: sumolib.net.Net, loc: Location, v0: float) -> float:
    t = locate.ego_time_to(loc, loc.route_length_m, v0)
    if loc.category == "lane_change":
        slow = min(s.speed_mps for s in loc.streams if s.role == "slow_leader")
        t = loc.driving_length_m / max(slow, 1.0)
    extra = {"on_ramp": 10.0, "roundabout": 12.0, "intersection": 15.0, "lane_change": 5.0}[loc.category]
    t = 1.2 * t + extra + _red_time_s(net, loc)
    return float(min(100.0, max(30.0, 5.0 * math.ceil(t / 5.0))))


def _trim_lane_change(net: sumolib.net.Net, loc: Location) -> Location:
    """Shorten a lane-change route from the front to at most LANE_CHANGE_MAX_M of driving."""
    import dataclasses

    if loc.driving_length_m <= LANE_CHANGE_MAX_M:
        return loc
    depart = loc.route_length_m - LANE_CHANGE_MAX_M
    route, pos = locate._place(net, loc.ego_route, depart)
    shift = loc.route_length_m - locate.total_length(net, route)  # removed leading length
    pos = round(pos, 1)
    streams = tuple(dataclasses.replace(s, route=tuple(route), conflict_offset_m=s.conflict_offset_m - loc.ego_depart_pos_m
                                        + pos) for s in loc.streams)
    del shift
    return dataclasses.replace(
        loc, ego_route=tuple(route), ego_depart_pos_m=pos, poi_offset_m=pos + 45.0,
        route_length_m=locate.total_length(net, route), streams=streams,
        ego_depart_lane=loc.ego_depart_lane if loc.ego_depart_lane in locate.car_lanes(net.getEdge(route[0]))
        else locate._first_lane(net, route),
        description=loc.description.rsplit("(", 1)[0] + f"({LANE_CHANGE_MAX_M:.0f} m): slow leaders on the ego's lane",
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
            bases.append(Base(name, loc, net_file, duration_for(net, loc, v0), v0))
    return bases


def _toml_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def manifest_text(b: Base, seed: int = 1) -> str:
    loc = b.loc
    rel_net = Path("..") / b.network_file.relative_to(PACKAGE_DIR)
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
    folder = root / b.name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scenario.toml").write_text(manifest_text(b), encoding="utf-8")
    net = _net(b.network_file)
    locate.write_routes(net, b.loc, folder / "traffic.rou.xml", seed=1,
                        depart_speed_mps=b.depart_speed_mps, duration_s=b.duration_s)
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
        seeds, scales = SUITE_EXPANSION[b.loc.category]
        lines += [
            "[[scenarios]]",
            f'path = "../{b.name}"',
            f"seeds = [{', '.join(str(s) for s in seeds)}]",
            f"traffic_scales = [{', '.join(f'{x:g}' if x != int(x) else f'{x:.1f}' for x in scales)}]",
            "",
        ]
    return "\n".join(lines)


def run_counts(bases: list[Base]) -> Counter[str]:
    c: Counter[str] = Counter()
    for b in bases:
        seeds, scales = SUITE_EXPANSION[b.loc.category]
        c[b.loc.category] += len(seeds) * len(scales)
    return c


def table(bases: list[Base]) -> list[str]:
    rows = [f"{'scenario':24} {'network':10} {'category':12} {'route m':>7} {'dur s':>5}  location"]
    for b in bases:
        rows.append(f"{b.name:24} {b.loc.network:10} {b.loc.category:12} {b.loc.driving_length_m:7.0f} "
                    f"{b.duration_s:5.0f}  {b.loc.description}")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dry-run", action="store_true", help="print the table, write nothing")
    ap.add_argument("--out", default=str(PACKAGE_DIR), help="where the scenario folders go")
    args = ap.parse_args(argv)
    bases = plan_bases()
    print("\n".join(table(bases)))
    counts = run_counts(bases)
    print("runs per category:", dict(counts), "total", sum(counts.values()))
    if args.dry_run:
        return 0
    root = Path(args.out)
    for old in root.glob("*/scenario.toml"):  # regenerate: drop folders written by an earlier run
        if old.read_text(encoding="utf-8").startswith("# generated by sumo_scenarios/build_suite.py"):
            shutil.rmtree(old.parent)
    for b in bases:
        write_base(b, root)
    (root / "suites").mkdir(exist_ok=True)
    (root / "suites" / "default.toml").write_text(suite_text(bases), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
