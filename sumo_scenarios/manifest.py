"""Scenario manifests (`scenario.toml`, format 1): load, validate, and the frozen spec types.

A scenario is a folder with a `scenario.toml` beside its SUMO files; every key, its bounds and
the background rule it sets are in docs/formats.md ("Scenario manifest"). Paths are relative to
the manifest's folder; any key not listed there is an error; every number has an upper bound
that says what makes a larger value meaningless (sumo_scenarios.limits). A routes file is
checked for what SUMO would refuse (sumo_scenarios.routes).

`validate_manifest` collects every problem; `load_manifest` raises the first as `InputError`.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

from sumo_scenarios.errors import InputError
from sumo_scenarios.files import regular_file_problem, resolve
from sumo_scenarios.limits import (
    DEFAULT_MAX_SPEED_MPS,
    MAX_DURATION_S,
    MAX_RANDOM_ACCEL_MPS2,
    MAX_SEED,
    MAX_SPEED_FACTOR,
    MAX_VEHICLES_PER_HOUR,
)
from sumo_scenarios.network import PASSENGER, indexed_route_problems, load_network
from sumo_scenarios.routes import check_routes

FORMAT = 1
MANIFEST_NAME = "scenario.toml"
CATEGORIES = ("lane_change", "on_ramp", "roundabout", "intersection")
DEFAULT_RANDOM_ACCEL_MPS2 = 1.0
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")

_TOP_KEYS = ("format", "name", "category", "location", "network", "routes", "duration_s", "seed",
             "ego", "traffic")
_EGO_KEYS = ("route", "depart_lane", "depart_pos_m", "depart_speed_mps", "desired_speed_mps")
_TRAFFIC_KEYS = ("vehicles_per_hour", "random_accel_mps2")
EGO_MAX_SPEED_MPS = DEFAULT_MAX_SPEED_MPS


def fmt_bound(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".")


@dataclass(frozen=True)
class Bound:
    """lo..hi for a number (lo excluded if lo_open), in `unit`; `why` says where hi comes from."""

    what: str
    lo: float
    hi: float
    unit: str
    why: str
    lo_open: bool = False

    def holds(self, v: float) -> bool:
        return (v > self.lo if self.lo_open else v >= self.lo) and v <= self.hi

    def expected(self) -> str:
        u = f" {self.unit}" if self.unit else ""
        op = ">" if self.lo_open else ">="
        lo, hi = fmt_bound(self.lo), fmt_bound(self.hi)
        return f"expected {self.what} {op} {lo}{u} and <= {hi}{u} ({self.why})"


_TOP_SPEED = "the top speed of SUMO's passenger car, which the ego is"
DURATION = Bound("a duration", 0.0, MAX_DURATION_S, "s", "the longest run a scenario may ask for", True)
DEPART_SPEED = Bound("a speed", 0.0, EGO_MAX_SPEED_MPS, "m/s", _TOP_SPEED)
DESIRED_SPEED = Bound("a speed", 0.0, EGO_MAX_SPEED_MPS, "m/s", _TOP_SPEED, True)
VEHICLES_PER_HOUR = Bound("a rate", 0.0, MAX_VEHICLES_PER_HOUR, "vehicles/h",
                          "about five motorway lanes at capacity")
RANDOM_ACCEL = Bound("an acceleration bound", 0.0, MAX_RANDOM_ACCEL_MPS2, "m/s^2",
                     "1 g: more than tyres transmit")


@dataclass(frozen=True)
class EgoSpec:
    route: tuple[str, ...]
    depart_lane: int
    depart_pos_m: float
    depart_speed_mps: float
    desired_speed_mps: float


@dataclass(frozen=True)
class TrafficSpec:
    vehicles_per_hour: float
    random_accel_mps2: float = DEFAULT_RANDOM_ACCEL_MPS2


@dataclass(frozen=True)
class Scenario:
    """A validated manifest. Paths are absolute.

    traffic_scale: demand factor already applied to `traffic.vehicles_per_hour`; the runner
    applies it to the `routes` file's demand (SUMO `--scale`). 1.0 as loaded; set by
    `sumo_scenarios.suite.scenario_with`.
    """

    name: str
    category: str
    network: Path
    routes: Path | None
    duration_s: float
    seed: int
    ego: EgoSpec
    traffic: TrafficSpec | None
    manifest_path: Path
    folder: Path
    location: str = ""
    random_accel_mps2: float = DEFAULT_RANDOM_ACCEL_MPS2
    traffic_scale: float = 1.0


@dataclass(frozen=True)
class Problem:
    """One validation finding: `file: key: message` (key is "" for whole-file problems)."""

    file: str
    key: str
    message: str

    def describe(self) -> str:
        return f"{self.file}: {self.key}: {self.message}" if self.key else f"{self.file}: {self.message}"

    def to_error(self) -> InputError:
        return InputError(self.file, self.key or None, self.message)


def manifest_file(path: str | Path) -> Path:
    """The manifest file for a scenario folder or a manifest path (not checked for existence)."""
    p = Path(path)
    return p / MANIFEST_NAME if p.is_dir() else p


def read_toml(file: Path) -> tuple[dict[str, Any] | None, Problem | None]:
    """Parse a TOML file (a leading UTF-8 byte-order mark is skipped); a syntax error becomes a
    Problem keyed `line N`."""
    why = regular_file_problem(file)  # before opening: a FIFO would block, /dev/zero never end
    if why is not None:
        return None, Problem(str(file), "", why)
    try:
        data = file.read_bytes()
    except OSError as e:
        return None, Problem(str(file), "", f"cannot read file: {e.strerror or e}")
    try:  # utf-8-sig: editors on Windows save a byte-order mark that TOML does not allow
        return tomllib.loads(data.decode("utf-8-sig")), None
    except UnicodeDecodeError:
        return None, Problem(str(file), "", "not UTF-8 text; expected a TOML file")
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        key = f"line {m.group(1)}" if m else ""
        return None, Problem(str(file), key, f"TOML syntax error: {msg}")


class _Reader:
    """Typed access to one TOML table that records a Problem instead of raising."""

    def __init__(self, file: str, problems: list[Problem]) -> None:
        self.file = file
        self.problems = problems

    def add(self, key: str, message: str) -> None:
        self.problems.append(Problem(self.file, key, message))

    def unknown_keys(self, table: dict[str, Any], allowed: tuple[str, ...], prefix: str) -> None:
        for k in table:
            if k not in allowed:
                self.add(prefix + k, f"unknown key; expected one of: {', '.join(allowed)}")

    def get(self, table: dict[str, Any], key: str, prefix: str, required: bool, what: str) -> Any:
        if key in table:
            return table[key]
        if required:
            self.add(prefix + key, f"missing required key; expected {what}")
        return None

    def string(self, table: dict[str, Any], key: str, prefix: str, required: bool = True) -> str | None:
        v = self.get(table, key, prefix, required, "a string")
        if v is None:
            return None
        if not isinstance(v, str):
            self.add(prefix + key, f"expected a string, got {type_name(v)} {v!r}")
            return None
        return v

    def number(self, table: dict[str, Any], key: str, prefix: str, required: bool = True) -> float | None:
        v = self.get(table, key, prefix, required, "a number")
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.add(prefix + key, f"expected a number, got {type_name(v)} {v!r}")
            return None
        if not math.isfinite(v):
            self.add(prefix + key, f"expected a finite number, got {v!r}")
            return None
        return float(v)

    def bounded(self, table: dict[str, Any], key: str, prefix: str, bound: Bound,
                required: bool = True) -> float | None:
        """`number`, within `bound`; the message names the bound and why it is there."""
        v = self.number(table, key, prefix, required)
        if v is None or bound.holds(v):
            return v
        self.add(prefix + key, f"{bound.expected()}, got {v:g}")
        return None

    def integer(self, table: dict[str, Any], key: str, prefix: str, required: bool = True) -> int | None:
        v = self.get(table, key, prefix, required, "an integer")
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, int):
            self.add(prefix + key, f"expected an integer, got {type_name(v)} {v!r}")
            return None
        return v

    def table(self, data: dict[str, Any], key: str, required: bool) -> dict[str, Any] | None:
        v = self.get(data, key, "", required, f"a table [{key}]")
        if v is None:
            return None
        if not isinstance(v, dict):
            self.add(key, f"expected a table [{key}], got {type_name(v)}")
            return None
        return v


def type_name(v: object) -> str:
    return {bool: "a boolean", int: "an integer", float: "a float", str: "a string", list: "an array",
            dict: "a table"}.get(type(v), type(v).__name__)


def check_manifest(path: str | Path) -> tuple[Scenario | None, list[Problem]]:
    """Validate a manifest; return the Scenario (None if any problem) and all problems."""
    file = manifest_file(path)
    problems: list[Problem] = []
    if Path(path).is_dir() and not os.path.lexists(file):
        return None, [Problem(str(path), "", f"no {MANIFEST_NAME} in this folder")]
    data, err = read_toml(file)
    if data is None:
        return None, [err] if err else []
    r = _Reader(str(file), problems)
    folder = resolve(file)[0].parent
    r.unknown_keys(data, _TOP_KEYS, "")

    fmt = r.integer(data, "format", "")
    if fmt is not None and fmt != FORMAT:
        r.add("format", f"unsupported format {fmt}; expected format = {FORMAT}")

    name = r.string(data, "name", "")
    if name is not None and not NAME_RE.match(name):
        r.add("name", "expected letters, digits, '_', '.', '-' (starting with a letter or digit), "
              f"got {name!r}")
    category = r.string(data, "category", "")
    if category is not None and category not in CATEGORIES:
        r.add("category", f"unknown category {category!r}; expected one of: {', '.join(CATEGORIES)}")
    location = r.string(data, "location", "", required=False) or ""

    duration_s = r.bounded(data, "duration_s", "", DURATION)
    seed = r.integer(data, "seed", "")
    if seed is not None and not 0 <= seed <= MAX_SEED:
        r.add("seed", f"expected an integer in 0..{MAX_SEED}, got {seed}")

    net_value = r.string(data, "network", "")
    network_path = _existing_file(r, folder, "network", net_value)
    routes_value = r.string(data, "routes", "", required=False)
    routes_path = _existing_file(r, folder, "routes", routes_value)

    ego = _read_ego(r, r.table(data, "ego", required=True))
    traffic = _read_traffic(r, r.table(data, "traffic", required=False), routes_value is not None)

    net = None
    if network_path is not None:
        try:
            net = load_network(network_path)
        except InputError as e:
            r.add("network", f"{net_value}: {e.expected}")
    if net is not None and ego is not None:
        _check_ego_on_net(r, net, net_value or "", ego)
    if routes_path is not None:
        check_routes(routes_path, routes_value or "", net, network_path if net is not None else None,
                     net_value or "", lambda msg: r.add("routes", msg))

    if problems:
        return None, problems
    if not name or not category or duration_s is None or seed is None or network_path is None or ego is None:
        return None, [Problem(str(file), "", "manifest incomplete")]  # unreachable without a problem
    scenario = Scenario(
        name=name, category=category, network=network_path, routes=routes_path,
        duration_s=duration_s, seed=seed, ego=ego, traffic=traffic,
        manifest_path=resolve(file)[0], folder=folder, location=location,
        random_accel_mps2=traffic.random_accel_mps2 if traffic else DEFAULT_RANDOM_ACCEL_MPS2,
    )
    return scenario, problems


def _existing_file(r: _Reader, folder: Path, key: str, value: str | None) -> Path | None:
    if value is None:
        return None
    if not value.strip():
        r.add(key, "expected a file path relative to the manifest, got an empty string")
        return None
    p, _ = resolve(folder / value)
    why = regular_file_problem(p)
    if why == "file not found":
        r.add(key, f"file not found: {value} (looked for {p})")
        return None
    if why is not None:
        r.add(key, f"{why}: {value} ({p})")
        return None
    return p


def _read_ego(r: _Reader, t: dict[str, Any] | None) -> EgoSpec | None:
    if t is None:
        return None
    n_before = len(r.problems)
    r.unknown_keys(t, _EGO_KEYS, "ego.")
    route_v = r.get(t, "route", "ego.", True, "an array of SUMO edge ids")
    route: tuple[str, ...] | None = None
    if route_v is not None:
        if not isinstance(route_v, list):
            r.add("ego.route", f"expected an array of SUMO edge ids, got {type_name(route_v)}")
        elif not route_v:
            r.add("ego.route", "expected at least one SUMO edge id, got an empty array")
        else:
            bad = False
            for i, e in enumerate(route_v):
                if not isinstance(e, str) or not e:
                    r.add(f"ego.route[{i}]", f"expected a SUMO edge id (non-empty string), got {e!r}")
                    bad = True
            route = None if bad else tuple(route_v)
    lane = r.integer(t, "depart_lane", "ego.")
    if lane is not None and lane < 0:
        r.add("ego.depart_lane", f"expected a lane index >= 0, got {lane}")
    pos = r.number(t, "depart_pos_m", "ego.")
    if pos is not None and pos < 0:
        r.add("ego.depart_pos_m", f"expected a position >= 0 m from the start of the edge, got {pos:g}")
    v0 = r.bounded(t, "depart_speed_mps", "ego.", DEPART_SPEED)
    vd = r.bounded(t, "desired_speed_mps", "ego.", DESIRED_SPEED)
    if len(r.problems) > n_before or route is None or lane is None or pos is None or v0 is None or vd is None:
        return None
    return EgoSpec(route, lane, pos, v0, vd)


def _read_traffic(r: _Reader, t: dict[str, Any] | None, has_routes: bool) -> TrafficSpec | None:
    """[traffic]; without a routes file `vehicles_per_hour` is required (nothing else would drive),
    with one it defaults to 0 (the routes file's vehicles, under the paper's random acceleration)."""
    if t is None:
        return None
    n_before = len(r.problems)
    r.unknown_keys(t, _TRAFFIC_KEYS, "traffic.")
    vph = r.bounded(t, "vehicles_per_hour", "traffic.", VEHICLES_PER_HOUR, required=not has_routes)
    if vph is None and has_routes and "vehicles_per_hour" not in t:
        vph = 0.0
    acc = r.bounded(t, "random_accel_mps2", "traffic.", RANDOM_ACCEL, required=False)
    if len(r.problems) > n_before or vph is None:
        return None
    return TrafficSpec(vph, DEFAULT_RANDOM_ACCEL_MPS2 if acc is None else acc)


def _check_ego_on_net(r: _Reader, net: Any, net_name: str, ego: EgoSpec) -> None:
    for i, msg in indexed_route_problems(net, ego.route, PASSENGER):
        msg = msg.replace("is not in the network", f"is not in network {net_name}")
        r.add(f"ego.route[{i}]", msg)
    first = ego.route[0]
    if not net.hasEdge(first) or net.getEdge(first).getFunction() == "internal":
        return
    edge = net.getEdge(first)
    lanes = edge.getLanes()
    if ego.depart_lane >= len(lanes):
        r.add("ego.depart_lane", f"lane {ego.depart_lane} out of range: edge '{first}' has {len(lanes)} "
              f"lane(s), expected 0..{len(lanes) - 1}")
    elif not lanes[ego.depart_lane].allows(PASSENGER):
        ok = [i for i, ln in enumerate(lanes) if ln.allows(PASSENGER)]
        r.add("ego.depart_lane", f"lane {ego.depart_lane} of edge '{first}' does not allow passenger cars; "
              f"expected one of {ok}")
    # lanes of one edge can differ in length (curves); SUMO checks the depart lane's
    lane_ok = ego.depart_lane < len(lanes)
    length = lanes[ego.depart_lane].getLength() if lane_ok else edge.getLength()
    if ego.depart_pos_m > length:
        what = f"lane {ego.depart_lane} of edge '{first}'" if lane_ok else f"edge '{first}'"
        r.add("ego.depart_pos_m", f"{ego.depart_pos_m:g} m is beyond the end of {what} "
              f"(length {length:.2f} m); expected 0..{length:.2f}")
    if lane_ok:
        _check_ego_speeds(r, net, ego, lanes[ego.depart_lane])


def _check_ego_speeds(r: _Reader, net: Any, ego: EgoSpec, depart_lane: Any) -> None:
    """Speeds against the road: SUMO drivers never exceed MAX_SPEED_FACTOR x the limit, and the
    `sumo` variant's ego asked for much more made libsumo's vehicle.add loop forever."""
    limit = float(depart_lane.getSpeed())
    if ego.depart_speed_mps > MAX_SPEED_FACTOR * limit + 1e-9:
        r.add("ego.depart_speed_mps", f"{ego.depart_speed_mps:g} m/s is above {MAX_SPEED_FACTOR:g} x the "
              f"speed limit {limit:.2f} m/s of the depart lane (SUMO's largest speed factor); expected at "
              f"most {MAX_SPEED_FACTOR * limit:.2f} m/s")
    edges = [net.getEdge(e) for e in ego.route if net.hasEdge(e)]
    speeds = [float(ln.getSpeed()) for e in edges for ln in e.getLanes() if ln.allows(PASSENGER)]
    if speeds and ego.desired_speed_mps > MAX_SPEED_FACTOR * max(speeds) + 1e-9:
        r.add("ego.desired_speed_mps", f"{ego.desired_speed_mps:g} m/s is above {MAX_SPEED_FACTOR:g} x the "
              f"highest speed limit {max(speeds):.2f} m/s along the route (SUMO's largest speed factor); "
              f"expected at most {MAX_SPEED_FACTOR * max(speeds):.2f} m/s")


def validate_manifest(path: str | Path) -> list[Problem]:
    """Every problem of the manifest at `path` (a scenario folder or its scenario.toml)."""
    return check_manifest(path)[1]


def load_manifest(path: str | Path) -> Scenario:
    """Load and fully validate a manifest (network included); raise InputError on the first problem."""
    scenario, problems = check_manifest(path)
    if problems:
        raise problems[0].to_error()
    if scenario is None:  # unreachable: no problems means a scenario was built
        raise InputError(str(path), None, "manifest could not be read")
    return scenario
