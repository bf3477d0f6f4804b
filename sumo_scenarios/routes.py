"""Routes files (a manifest's `routes = ...`): everything SUMO would refuse, found before a run.

A routes file that SUMO refuses ends a run with an error row long after `gbmp scenarios
validate` said "ok", or, worse, keeps a batch busy with runs that all fail. So a routes file is
checked in three passes, each reported under the manifest key `routes`:

1. XML: well-formed, rooted at <routes> or <additional>, and without <!ENTITY> declarations
   (Python's parser expands them, SUMO's does not: the file would mean two different things);
2. the project's own rules, with precise messages: vehicle attribute values (times, lanes,
   positions, speeds, vType numbers) of the forms SUMO accepts; a numeric departSpeed at most its
   vType's maxSpeed; no id the runner uses itself (the ego, its vType and route, the generated
   background traffic); route and edge references that exist;
3. SUMO itself: when the file passed 1 and 2, the `sumo` binary loads the network and the whole
   file (`--route-steps 0`, no simulated time) and its first error is the message. This catches
   whatever pass 2 does not model; it costs one SUMO start per (network, routes file), cached
   per process by the files' size and modification time.
"""

from __future__ import annotations

import functools
import gzip
import hashlib
import math
import os
import re
import subprocess
import xml.etree.ElementTree as ET
import xml.parsers.expat
from collections.abc import Callable
from pathlib import Path
from typing import Any

from sumo_scenarios.limits import DEFAULT_MAX_SPEED_MPS

# Ids the runner gives its own SUMO objects (runner.sim.sumo, runner.sim.traffic use these).
EGO_ID = "ego"
EGO_TYPE_ID = "gbmp_ego"
EGO_ROUTE_ID = "gbmp_ego_route"
BACKGROUND_TYPE_ID = "gbmp_bg"
BACKGROUND_VEHICLE_PREFIX = "bg."  # generated vehicles are bg.0, bg.1, ...
BACKGROUND_ROUTE_PREFIX = "bg_route"
SCRIPTED_ROUTE_PREFIX = "gbmp_route_"

MAX_PROBLEMS = 5
SUMO_CHECK_TIMEOUT_S = 120.0

_VEHICLE_TAGS = ("vehicle", "trip", "flow")
_TIME_RE = re.compile(r"^\d+(:\d+){1,3}(\.\d*)?$")  # SUMO also reads [[d:]h:]m:s
_DIST_RE = re.compile(r"^(norm|normc)\(\s*[-+0-9.eE]+(\s*,\s*[-+0-9.eE]+){1,3}\s*\)$")
_DEPART = ("triggered", "containerTriggered", "now", "begin", "split")
_ENUMS: dict[str, tuple[str, ...]] = {
    "departLane": ("random", "free", "allowed", "best", "first"),
    "departPos": ("random", "free", "random_free", "base", "last", "stop", "splitFront"),
    "departSpeed": ("random", "max", "desired", "speedLimit", "last", "avg"),
    "departPosLat": ("random", "free", "random_free", "left", "right", "center"),
    "arrivalLane": ("current", "random", "first"),
    "arrivalPos": ("random", "max", "center"),
    "arrivalSpeed": ("current",),
    "arrivalPosLat": ("left", "right", "center"),
}
# attribute -> (kind, lower bound): "int" lane indices, "float" positions and speeds
_ENUM_NUMBERS: dict[str, tuple[str, float]] = {
    "departLane": ("int", 0.0),
    "departPos": ("float", -math.inf),
    "departSpeed": ("float", 0.0),
    "departPosLat": ("float", -math.inf),
    "arrivalLane": ("int", 0.0),
    "arrivalPos": ("float", -math.inf),
    "arrivalSpeed": ("float", 0.0),
    "arrivalPosLat": ("float", -math.inf),
}
# vType attributes SUMO reads as numbers: (lower bound, lower bound allowed, upper bound)
_VTYPE_NUMBERS: dict[str, tuple[float, bool, float]] = {
    "accel": (0.0, False, math.inf),
    "decel": (0.0, False, math.inf),
    "emergencyDecel": (0.0, False, math.inf),
    "apparentDecel": (0.0, False, math.inf),
    "tau": (0.0, False, math.inf),
    "sigma": (0.0, True, 1.0),
    "length": (0.0, False, math.inf),
    "minGap": (0.0, True, math.inf),
    "maxSpeed": (0.0, False, math.inf),
    "desiredMaxSpeed": (0.0, False, math.inf),
    "width": (0.0, False, math.inf),
    "height": (0.0, False, math.inf),
    "speedDev": (0.0, True, math.inf),
    "minGapLat": (0.0, True, math.inf),
    "maxSpeedLat": (0.0, False, math.inf),
    "actionStepLength": (0.0, True, math.inf),
    "probability": (0.0, True, math.inf),
}
_FLOW_NUMBERS: dict[str, tuple[float, bool, float]] = {
    "vehsPerHour": (0.0, True, math.inf),
    "probability": (0.0, True, 1.0),
    "number": (0.0, True, math.inf),
}


def _float(text: str) -> float | None:
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def _is_time(text: str) -> bool:
    v = _float(text)
    return (v is not None and v >= 0.0) or bool(_TIME_RE.match(text.strip()))


def _range_text(lo: float, lo_ok: bool, hi: float) -> str:
    low = f">= {lo:g}" if lo_ok else f"> {lo:g}"
    return low if math.isinf(hi) else f"in {lo:g}..{hi:g}"


def _in_range(v: float, lo: float, lo_ok: bool, hi: float) -> bool:
    return (v >= lo if lo_ok else v > lo) and v <= hi


def _element(el: ET.Element) -> str:
    ident = el.get("id")
    return f"<{el.tag} id={ident!r}>" if ident is not None else f"<{el.tag}>"


def _vehicle_attribute_problems(el: ET.Element) -> list[str]:
    out: list[str] = []
    times = ("begin", "end") if el.tag == "flow" else ("depart",)
    for key in times:
        v = el.get(key)
        if v is None:
            continue
        if not (_is_time(v) or (key == "depart" and v in _DEPART)):
            extra = f"one of {', '.join(_DEPART)}, or " if key == "depart" else ""
            out.append(f"{_element(el)} {key}={v!r}; expected {extra}a time >= 0 s")
    for key, words in _ENUMS.items():
        v = el.get(key)
        if v is None or v in words:
            continue
        kind, lo = _ENUM_NUMBERS[key]
        num = _float(v)
        if num is None or num < lo or (kind == "int" and not num.is_integer()):
            what = "a number" if lo == -math.inf else f"a number >= {lo:g}"
            what = "a lane index >= 0" if kind == "int" else what
            out.append(f"{_element(el)} {key}={v!r}; expected one of {', '.join(words)}, or {what}")
    if el.tag == "flow":
        for key, (lo, lo_ok, hi) in _FLOW_NUMBERS.items():
            v = el.get(key)
            if v is not None and not ((num := _float(v)) is not None and _in_range(num, lo, lo_ok, hi)):
                out.append(f"{_element(el)} {key}={v!r}; expected a number {_range_text(lo, lo_ok, hi)}")
        period = el.get("period")
        if period is not None and not period.startswith("exp("):
            num = _float(period)
            if num is None or num <= 0:
                out.append(f"{_element(el)} period={period!r}; expected a time > 0 s or exp(rate)")
    return out


def _speed_factor_ok(text: str) -> bool:
    num = _float(text)
    return (num is not None and num > 0) or bool(_DIST_RE.match(text.strip()))


def _vtype_problems(el: ET.Element) -> list[str]:
    out = []
    for key, (lo, lo_ok, hi) in _VTYPE_NUMBERS.items():
        v = el.get(key)
        if v is not None and not ((num := _float(v)) is not None and _in_range(num, lo, lo_ok, hi)):
            out.append(f"{_element(el)} {key}={v!r}; expected a number {_range_text(lo, lo_ok, hi)}")
    v = el.get("speedFactor")
    if v is not None and not _speed_factor_ok(v):
        out.append(f"{_element(el)} speedFactor={v!r}; expected a number > 0 or norm(mean, dev[, min, max])")
    return out


def _reserved_id_problem(el: ET.Element) -> str | None:
    ident = el.get("id")
    if ident is None:
        return None
    clash = None
    if el.tag in ("vehicle", "trip"):
        if ident == EGO_ID:
            clash = "the ego vehicle's id"
        elif ident.startswith(BACKGROUND_VEHICLE_PREFIX):
            clash = f"the generated background vehicles' ids ({BACKGROUND_VEHICLE_PREFIX}N)"
    elif el.tag == "flow" and ident + "." == BACKGROUND_VEHICLE_PREFIX:
        clash = f"the generated background vehicles' ids ({BACKGROUND_VEHICLE_PREFIX}N, as this flow's)"
    elif el.tag == "vType" and ident in (EGO_TYPE_ID, BACKGROUND_TYPE_ID):
        clash = "a vType id of the runner's own"
    elif el.tag == "route" and (
        ident == EGO_ROUTE_ID or ident.startswith((BACKGROUND_ROUTE_PREFIX, SCRIPTED_ROUTE_PREFIX))
    ):
        clash = "a route id of the runner's own"
    if clash is None:
        return None
    return f"{_element(el)} uses {clash}; expected another id"


def _speed_problems(root: ET.Element) -> list[str]:
    """A numeric departSpeed above its vType's maxSpeed: SUMO refuses the vehicle when it departs."""
    max_speed: dict[str, float | None] = {}
    for el in root.iter("vType"):
        vclass = el.get("vClass", "passenger")
        num = _float(el.get("maxSpeed", "")) if el.get("maxSpeed") else DEFAULT_MAX_SPEED_MPS
        max_speed[el.get("id", "")] = num if vclass == "passenger" else None
    out = []
    for el in root.iter():
        if el.tag not in _VEHICLE_TAGS or el.get("departSpeed") is None:
            continue
        v = _float(el.get("departSpeed", ""))
        type_id = el.get("type")
        limit = DEFAULT_MAX_SPEED_MPS if type_id is None else max_speed.get(type_id)
        if v is not None and limit is not None and v > limit + 1e-9:
            whose = f"vType {type_id!r}" if type_id else "SUMO's default passenger vType"
            out.append(f"{_element(el)} departSpeed={v:g} m/s is above the maxSpeed {limit:g} m/s of "
                       f"{whose}; expected at most that")
    return out


def read_xml(path: Path) -> bytes:
    """The file's bytes, gunzipped when it starts with the gzip magic."""
    with path.open("rb") as fh:
        data = fh.read()
    return gzip.decompress(data) if data[:2] == b"\x1f\x8b" else data


def entity_problem(data: bytes) -> str | None:
    """An <!ENTITY> declaration (line and name), or None. Parses without expanding anything."""
    found: list[str] = []

    def on_entity(name: str, *_args: Any) -> None:
        found.append(f"line {parser.CurrentLineNumber} declares the XML entity {name!r}")
        raise _Stop

    parser = xml.parsers.expat.ParserCreate()
    parser.SetParamEntityParsing(xml.parsers.expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.EntityDeclHandler = on_entity
    try:
        parser.Parse(data, True)
    except _Stop:
        pass
    except xml.parsers.expat.ExpatError:
        return None  # not well-formed: ElementTree reports it with its position
    if found:
        return f"{found[0]}, which SUMO does not expand; expected the text written out in its place"
    return None


class _Stop(Exception):
    pass


def routes_problems(path: Path, value: str, net: Any | None, net_name: str) -> list[str]:
    """Every problem of the routes file `path` (`value`: as the manifest names it), at most
    MAX_PROBLEMS of each pass plus a count of the rest. `net` None: edges are not checked."""
    try:
        data = read_xml(path)
    except (OSError, EOFError, gzip.BadGzipFile) as e:
        return [f"{value}: cannot read: {getattr(e, 'strerror', None) or e}"]
    entity = entity_problem(data)
    if entity:
        return [f"{value}: {entity}"]
    try:
        root = ET.fromstring(data)
    except ET.ParseError as e:
        line, col = e.position
        return [f"{value}: not well-formed XML at line {line}, column {col}; expected a SUMO routes file"]
    if root.tag not in ("routes", "additional"):
        return [f"{value}: root element <{root.tag}>; expected a SUMO routes file (<routes>)"]
    found = _capped(_reference_problems(root, net, net_name), "unknown references")
    found += _capped(_value_problems(root), "bad attribute values")
    return [f"{value}: {msg}" for msg in found]


def _capped(problems: list[str], what: str) -> list[str]:
    if len(problems) <= MAX_PROBLEMS:
        return problems
    return problems[:MAX_PROBLEMS] + [f"{len(problems) - MAX_PROBLEMS} more {what}"]


def _value_problems(root: ET.Element) -> list[str]:
    out: list[str] = []
    for el in root.iter():
        clash = _reserved_id_problem(el)
        if clash:
            out.append(clash)
        if el.tag in _VEHICLE_TAGS:
            out += _vehicle_attribute_problems(el)
        elif el.tag == "vType":
            out += _vtype_problems(el)
    return out + _speed_problems(root)


def _reference_problems(root: ET.Element, net: Any | None, net_name: str) -> list[str]:
    route_ids = {el.get("id") for el in root.iter() if el.tag in ("route", "routeDistribution")}
    out = []
    for el in root.iter():
        ref = el.get("route") if el.tag in _VEHICLE_TAGS else None
        if ref and ref not in route_ids:
            out.append(f"{_element(el)} uses route {ref!r}, which this file does not define; expected a "
                       "<route> or <routeDistribution> id")
    if net is None:
        return out
    for el in root.iter():
        refs: list[str] = []
        if el.tag == "route":
            refs += el.get("edges", "").split()
        if el.tag in ("trip", "flow", "vehicle", "personTrip"):
            refs += [el.get(k, "") for k in ("from", "to")] + el.get("via", "").split()
        out += [f"{_element(el)} references edge '{eid}' which is not in network {net_name}"
                for eid in refs if eid and not net.hasEdge(eid)]
    return out


def _stat_key(p: Path) -> tuple[str, int, int]:
    st = p.stat()
    return str(p), st.st_mtime_ns, st.st_size


def sumo_refusal(net_path: Path, routes_path: Path) -> str | None:
    """SUMO's first error when it loads `routes_path` on `net_path` (None: SUMO accepts it)."""
    return _sumo_refusal(_stat_key(net_path), _stat_key(routes_path))


def cache_dir() -> Path:
    """Where SUMO's verdicts are kept: $GBMP_CACHE_DIR, else $XDG_CACHE_HOME/gbmp, else ~/.cache/gbmp."""
    if os.environ.get("GBMP_CACHE_DIR"):
        return Path(os.environ["GBMP_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "gbmp"


def _verdict_file(net: Path, routes: Path) -> Path:
    """One file per (SUMO version, network bytes, routes bytes) that SUMO accepted: a suite's 65
    manifests cost 65 SUMO starts (15-50 s on 2 busy cores) the first time, nothing after."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        sumo_version = version("eclipse-sumo")
    except PackageNotFoundError:
        sumo_version = "unknown"
    h = hashlib.sha256(f"sumo {sumo_version}\n".encode())
    for p in (net, routes):
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return cache_dir() / "sumo-accepted" / h.hexdigest()


@functools.lru_cache(maxsize=256)
def _sumo_refusal(net: tuple[str, int, int], routes: tuple[str, int, int]) -> str | None:
    from sumo_scenarios.osm import sumo_home, sumo_tool

    marker = _verdict_file(Path(net[0]), Path(routes[0]))
    if marker.is_file():
        return None
    cmd = [str(sumo_tool("sumo")), "--net-file", net[0], "--route-files", routes[0], "--route-steps", "0",
           "--begin", "0", "--end", "0", "--no-step-log", "true", "--no-warnings", "true",
           "--duration-log.disable", "true"]
    env = dict(os.environ, SUMO_HOME=str(sumo_home()))
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, errors="replace", env=env,
                              timeout=SUMO_CHECK_TIMEOUT_S, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return f"SUMO did not finish loading it within {SUMO_CHECK_TIMEOUT_S:g} s"
    if done.returncode != 0:
        return summarize_sumo_error(done.stderr) or f"SUMO exited with code {done.returncode}"
    try:  # only a shortcut: an unwritable cache costs time, never a verdict
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.write_text(f"{net[0]}\n{routes[0]}\n")
    except OSError:
        pass
    return None


def summarize_sumo_error(stderr: str) -> str:
    """SUMO's first "Error:" message with its continuation lines, as one line."""
    lines = [ln.strip() for ln in stderr.splitlines()]
    start = next((i for i, ln in enumerate(lines) if ln.startswith("Error:")), None)
    if start is None:
        return ""
    parts = [lines[start].removeprefix("Error:").strip()]
    for ln in lines[start + 1:]:
        if not ln or ln.startswith(("Error:", "Warning:", "Quitting")):
            break
        parts.append(ln)
    return " ".join(p for p in parts if p)


def check_routes(path: Path, value: str, net: Any | None, net_path: Path | None, net_name: str,
                 add: Callable[[str], None]) -> None:
    """Report every problem of a routes file through `add(message)`; SUMO's own check runs only
    on a file that passed the others and with a readable network."""
    problems = routes_problems(path, value, net, net_name)
    for msg in problems:
        add(msg)
    if problems or net is None or net_path is None:
        return
    refusal = sumo_refusal(net_path, path)
    if refusal:
        add(f"{value}: SUMO refuses this routes file: {refusal}")
