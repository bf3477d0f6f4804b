"""Generate the base scenarios and the suites from the committed networks.

Run once per suite (its output is committed):

    python -m runner.batch.calibrate                # writes sumo_scenarios/scenarios/<name>/ + suites/default.toml
    python -m runner.batch.calibrate --suite generalization   # ... + suites/generalization.toml
    python -m sumo_scenarios.build_suite --dry-run [--suite NAME]  # prints the table only

A `SuitePlan` names the suite's networks and, per (network, kind), how many candidate locations
to take, in the deterministic order of the kind's finder (`KINDS`: the category finders of
`sumo_scenarios.locate` and the finders of `sumo_scenarios.locate_kinds`). Each becomes a folder
`sumo_scenarios/scenarios/<network>_<short kind>_<n>/` with a format-1 `scenario.toml` and a
`traffic.rou.xml` holding the timed background vehicles that meet the ego there.

Plans: `DEFAULT` (OSM networks, the four categories) and `GENERALIZATION` (the kinds the
planner failed at in the default suite: single- and two-lane roundabout entries, lanes that end
within 50 m, unprotected left turns and right-before-left junctions, motorway merges from an
acceleration lane; on networks the default suite does not use, or at points of interest it
does not use: `new_places_only`). The generalization suite runs every base at seeds (1, 2) and
scales (1.0, 1.5) and keeps a base only if SUMO's driver passes all four runs; its log is
`suites/generalization.calibration.txt`.

Calibration (the slow part, ~10 min on 2 cores): every base is driven by SUMO's own driver
(`runner.batch.calibrate`, variant `sumo`) at each of CALIBRATION_SEEDS x SCALES. `choose_seeds` picks how
many seeds each category gets so that every category has >= 40 runs and the suite 240-260
(scenario, seed, scale) runs per variant; a base that failed (ego not at the goal within
duration_s, or any collision) at one of its suite runs is dropped. The log is
`suites/default.calibration.txt`. Locations left out by hand are in the plan's `exclude` with
the reason.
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
from dataclasses import dataclass, field
from pathlib import Path

import sumolib

from sumo_scenarios import locate, locate_kinds, locate_net, locate_traffic
from sumo_scenarios.locate import Location

PACKAGE_DIR = Path(__file__).resolve().parent
SCENARIOS_DIR = "scenarios"  # the scenario folders, under PACKAGE_DIR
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
    return locate_net.read_net(path)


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
    dist = locate_net.first_signal_m(net, loc.ego_route, loc.ego_depart_pos_m)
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
    route, pos = locate_traffic._place(net, loc.ego_route, depart)
    shift = loc.route_length_m - locate_net.total_length(net, route)  # removed leading length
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
        route_length_m=locate_net.total_length(net, route),
        streams=streams,
        ego_depart_lane=loc.ego_depart_lane
        if loc.ego_depart_lane in locate_net.car_lanes(net.getEdge(route[0]))
        else locate_net._first_lane(net, route),
        description=re.sub(
            r"^(\d+-lane road) \S+ \.\. \S+ \(\d+ m\)",
            f"\\1 {route[0]} .. {route[-1]} ({LANE_CHANGE_MAX_M:.0f} m)",
            loc.description,
        ),
    )


def _intersections(net: sumolib.net.Net, net_name: str) -> list[Location]:
    """find_intersections with the junction types interleaved, so a small count covers all three."""
    by: dict[str, list[Location]] = {}
    for loc in locate.find_intersections(net, net_name, per_type=INTERSECTION_PER_TYPE):
        by.setdefault(loc.kind.split("_")[0], []).append(loc)
    mixed: list[Location] = []
    while any(by.values()):
        for k in sorted(by):
            if by[k]:
                mixed.append(by[k].pop(0))
    return mixed


def _right_before_left(net: sumolib.net.Net, net_name: str) -> list[Location]:
    locs = locate.find_intersections(net, net_name, per_type=RBL_PER_NETWORK)
    return [loc for loc in locs if loc.kind.startswith("right_before_left")]


Finder = Callable[[sumolib.net.Net, str], list[Location]]
# kind -> its finder (every location it returns has the kind's category)
KINDS: dict[str, Finder] = {
    "on_ramp": locate.find_on_ramps,
    "roundabout": locate.find_roundabouts,
    "intersection": _intersections,
    "lane_change": lambda net, n: [
        _trim_lane_change(net, loc) for loc in locate.find_multilane_segments(net, n)
    ],
    # one exit per entry: every entry is its own place
    "roundabout_entry": lambda net, n: locate.find_roundabouts(net, n, exits_per_entry=1),
    "lane_end": locate_kinds.find_lane_ends,
    "unprotected_left": locate_kinds.find_unprotected_lefts,
    "right_before_left": _right_before_left,
    "merge": locate_kinds.find_acceleration_lanes,
}
RBL_PER_NETWORK = 12  # right-before-left junctions the generalization finder looks at per network


@dataclass(frozen=True)
class SuitePlan:
    """What one suite is generated from. `plan`: (network, kind) -> how many candidate locations
    of that kind to take (the calibration then drops some); `short`: kind -> the name part."""

    name: str
    description: str
    networks: dict[str, str]  # network name -> its file, relative to PACKAGE_DIR
    plan: dict[tuple[str, str], int]
    short: dict[str, str]
    seeds: tuple[int, ...] | None = None  # every base's seeds; None: runner.batch.calibrate.choose_seeds
    exclude: dict[str, str] = field(default_factory=dict)  # scenario name -> why it is left out
    new_places_only: bool = False  # drop locations at a point of interest of the default suite


DEFAULT = SuitePlan(
    name="default",
    description="Base scenarios on OpenStreetMap networks (A10KW, DRT, Helsinki, Braunschweig, "
    "Ingolstadt): on-ramps, roundabouts, intersections, lane changes",
    networks={
        "a10kw": "networks/a10kw/osm.net.xml.gz",
        "drt": "networks/drt/osm.net.xml.gz",
        "helsinki": "networks/helsinki/osm.net.xml.gz",
        "bs3d": "networks/bs3d/bs.net.xml.gz",
        "ingolstadt": "networks/ingolstadt/ingolstadt.net.xml.gz",
    },
    plan={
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
    },
    short={
        "on_ramp": "onramp",
        "roundabout": "roundabout",
        "intersection": "junction",
        "lane_change": "lanechange",
    },
    exclude={
        "bs3d_junction_1": "SUMO's junction model lets crossing vehicles hit the ego while it waits inside junction 269964106",
    },
)

GENERALIZATION = SuitePlan(
    name="generalization",
    description="The kinds the planner failed at in the default suite: single- and two-lane roundabout "
    "entries, lanes that end within 50 m, unprotected left turns and right-before-left junctions, "
    "motorway merges from an acceleration lane; candidates on hand-built networks, Kotka (OSM) and "
    "SUMO's ramp game, and at places the default suite does not use on Helsinki, DRT, Braunschweig "
    "and A10KW",
    networks={
        "rb1lane": "networks/rb1lane/rb1lane.net.xml.gz",
        "rb2lane": "networks/rb2lane/rb2lane.net.xml.gz",
        "lanedrop": "networks/lanedrop/lanedrop.net.xml.gz",
        "accmerge": "networks/accmerge/accmerge.net.xml.gz",
        "ramp": "networks/ramp/ramp.net.xml.gz",
        "kotka": "networks/kotka/osm.net.xml.gz",
        "helsinki": "networks/helsinki/osm.net.xml.gz",
        "drt": "networks/drt/osm.net.xml.gz",
        "bs3d": "networks/bs3d/bs.net.xml.gz",
        "a10kw": "networks/a10kw/osm.net.xml.gz",
    },
    plan={
        ("rb1lane", "roundabout_entry"): 4,
        ("rb2lane", "roundabout_entry"): 4,
        ("lanedrop", "lane_end"): 3,
        ("helsinki", "lane_end"): 2,
        ("drt", "lane_end"): 2,
        ("bs3d", "lane_end"): 1,
        ("kotka", "unprotected_left"): 3,
        ("drt", "unprotected_left"): 1,
        ("helsinki", "right_before_left"): 5,
        ("a10kw", "right_before_left"): 2,
        ("bs3d", "right_before_left"): 1,
        ("kotka", "merge"): 3,
        ("accmerge", "merge"): 2,
        ("ramp", "merge"): 1,
    },
    short={
        "roundabout_entry": "roundabout",
        "lane_end": "laneend",
        "unprotected_left": "leftturn",
        "right_before_left": "rbl",
        "merge": "merge",
    },
    seeds=(1, 2),
    new_places_only=True,
)
PLANS = {p.name: p for p in (DEFAULT, GENERALIZATION)}


def poi_edge(net: sumolib.net.Net, loc: Location) -> str:
    """The route edge the point of interest lies on (the later one where it is an edge's start)."""
    offs = locate_net.offsets(net, loc.ego_route)
    pairs = list(zip(loc.ego_route, offs, strict=True))
    return next(e for e, o in reversed(pairs) if o <= loc.poi_offset_m + 1e-6)


def places(net_name: str, net: sumolib.net.Net, loc: Location) -> set[str]:
    """Where a location is: its junction, and the edge of its point of interest."""
    out = {f"{net_name}:edge:{poi_edge(net, loc)}"}
    if loc.node:
        out.add(f"{net_name}:node:{loc.node}")
    return out


@functools.lru_cache(maxsize=1)
def default_places() -> frozenset[str]:
    """The places of the bases in the committed default suite (suites/default.toml), and every edge
    its lane-change bases drive on (a place on one of them is not new either)."""
    kept = set(suite_names(PACKAGE_DIR / "suites" / "default.toml"))
    out: set[str] = set()
    for b in plan_bases(DEFAULT):
        if b.name not in kept:
            continue
        net = _net(b.network_file)
        out |= places(b.loc.network, net, b.loc)
        if b.loc.category == "lane_change":
            out |= {f"{b.loc.network}:edge:{e}" for e in b.loc.ego_route}
    return frozenset(out)


def select(plan: SuitePlan, net_name: str, net: sumolib.net.Net) -> list[tuple[str, Location]]:
    """(kind, location) for every (net_name, kind) of the plan, in the plan's order."""
    chosen: list[tuple[str, Location]] = []
    for (n, kind), count in plan.plan.items():
        if n != net_name:
            continue
        locs = [loc for loc in KINDS[kind](net, net_name) if loc.streams]
        if plan.new_places_only:
            locs = [loc for loc in locs if not places(net_name, net, loc) & default_places()]
        chosen += [(kind, loc) for loc in locs[:count]]
    return chosen


def plan_bases(plan: SuitePlan = DEFAULT) -> list[Base]:
    bases: list[Base] = []
    for net_name, rel in plan.networks.items():
        net_file = PACKAGE_DIR / rel
        net = _net(net_file)
        counters: Counter[str] = Counter()
        for kind, loc in select(plan, net_name, net):
            short = plan.short[kind]
            counters[short] += 1
            name = f"{net_name}_{short}_{counters[short]}"
            if name in plan.exclude:
                continue
            v0 = depart_speed(loc)
            loc = start_before_signal(net, loc, v0)
            seeds = plan.seeds if plan.seeds is not None else CALIBRATION_SEEDS
            bases.append(Base(name, loc, net_file, DURATION_S[loc.category], v0, seeds))
    return bases


def suite_names(path: Path) -> list[str]:
    """The scenario folder names a generated suite file lists (none if it does not exist)."""
    if not path.is_file():
        return []
    text = path.read_text(encoding="utf-8")
    return re.findall(rf'^path = "\.\./{SCENARIOS_DIR}/([^"]+)"$', text, flags=re.M)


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
    locate_traffic.write_routes(
        net,
        b.loc,
        folder / "traffic.rou.xml",
        seed=1,
        depart_speed_mps=b.depart_speed_mps,
        duration_s=b.duration_s,
    )
    return folder


def suite_text(bases: list[Base], plan: SuitePlan = DEFAULT) -> str:
    lines = [
        "# generated by sumo_scenarios/build_suite.py; base scenarios x seeds x traffic scales",
        "format = 1",
        f"name = {_toml_str(plan.name)}",
        f"description = {_toml_str(plan.description)}",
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


Calibrate = Callable[[SuitePlan, list[Base], Path, list[str], int], list[Base]]
GENERATED = "# generated by sumo_scenarios/build_suite.py"


def _drop_generated(root: Path, names: set[str]) -> None:
    """Remove the generated scenario folders among `names` (a folder edited by hand stays)."""
    for name in sorted(names):
        manifest = root / SCENARIOS_DIR / name / "scenario.toml"
        if manifest.is_file() and manifest.read_text(encoding="utf-8").startswith(GENERATED):
            shutil.rmtree(manifest.parent)


def main(argv: list[str] | None = None, calibrate: Calibrate | None = None) -> int:
    """The generator's command line. `calibrate` drives the bases with SUMO's driver; it lives
    in runner.batch.calibrate (this package does not import the runner), so
    `python -m runner.batch.calibrate` is the full build and this module's own entry point
    runs only with --dry-run or --no-calibrate."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--suite", choices=sorted(PLANS), default=DEFAULT.name, help="which suite to generate")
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
    plan = PLANS[args.suite]
    bases = plan_bases(plan)
    planned = {b.name for b in bases}
    root = Path(args.out)
    suite_file = root / "suites" / f"{plan.name}.toml"
    if calibrate is not None and not args.dry_run and not args.no_calibrate:
        for b in bases:
            write_base(b, root)
        log: list[str] = []
        bases = calibrate(plan, bases, root, log, args.workers)
        print("\n".join(log))
        (root / "suites").mkdir(exist_ok=True)
        (root / "suites" / f"{plan.name}.calibration.txt").write_text(
            "# python -m runner.batch.calibrate"
            + ("" if plan is DEFAULT else f" --suite {plan.name}")
            + ": every suite run driven by SUMO's own driver (variant sumo)\n"
            + "\n".join(log)
            + "\n",
            encoding="utf-8",
        )
    print("\n".join(table(bases)))
    counts = run_counts(bases)
    print("runs per category:", dict(counts), "total", sum(counts.values()))
    if args.dry_run:
        return 0
    # regenerate: drop this suite's folders of an earlier run (and those the calibration dropped)
    _drop_generated(root, planned | set(suite_names(suite_file)))
    for b in bases:
        write_base(b, root)
    (root / "suites").mkdir(exist_ok=True)
    suite_file.write_text(suite_text(bases, plan), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
