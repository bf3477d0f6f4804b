"""Observations and planning problems as JSON: exact round-trip, gzip files.

`observation_to_dict` / `observation_from_dict` cover every field of `planner.types.Observation`
(numpy arrays become lists of Python numbers; floats survive JSON exactly because `json` writes
the shortest repr that parses back to the same double, NaN/inf included).

A problem file holds a list of `Problem`s, as JSON lines (`*.jsonl[.gz]`, a header line first)
or one document (anything else); a trailing `.gz` is gzip with mtime 0, so the same problems
give the same bytes. The layouts: docs/formats.md ("Planning-problem files").

A malformed file raises `InputError(file, key, expected)` where key is a path into the
document such as `problems[3].observation.agents[1].path.x`.
"""

from __future__ import annotations

import gzip
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from planner.errors import InputError
from planner.types import (
    Agent,
    EgoState,
    JunctionInfo,
    LaneBand,
    Observation,
    Polyline,
    StopLine,
    Trajectory,
)

__all__ = [
    "FORMAT",
    "VERSION",
    "Problem",
    "observation_to_dict",
    "observation_from_dict",
    "problem_to_dict",
    "problem_from_dict",
    "dump_problems",
    "load_problems",
]

FORMAT = "gbmp-problems"
VERSION = 1

_TRAJ_FLOAT_FIELDS = ("t_s", "x_m", "y_m", "heading_rad", "v_mps", "a_mps2", "kappa_1pm", "s_m", "d_m")


@dataclass(frozen=True, eq=False)
class Problem:
    """One recorded or generated planning problem: an observation and what it is about."""

    id: str
    category: str
    description: str
    observation: Observation


# ---------------------------------------------------------------- to dict


def _floats(a: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def _polyline_to_dict(p: Polyline) -> dict[str, Any]:
    return {"x": _floats(p.x), "y": _floats(p.y)}


def _ego_to_dict(e: EgoState) -> dict[str, Any]:
    return {
        "x_m": float(e.x_m),
        "y_m": float(e.y_m),
        "heading_rad": float(e.heading_rad),
        "v_mps": float(e.v_mps),
        "a_mps2": float(e.a_mps2),
        "length_m": float(e.length_m),
        "width_m": float(e.width_m),
    }


def _lane_to_dict(b: LaneBand) -> dict[str, Any]:
    return {
        "offset": int(b.offset),
        "s_start_m": float(b.s_start_m),
        "s_end_m": float(b.s_end_m),
        "d_center_m": float(b.d_center_m),
        "width_m": float(b.width_m),
        "continues_route": bool(b.continues_route),
        "lane_id": str(b.lane_id),
    }


def _agent_to_dict(a: Agent) -> dict[str, Any]:
    return {
        "id": str(a.id),
        "x_m": float(a.x_m),
        "y_m": float(a.y_m),
        "heading_rad": float(a.heading_rad),
        "v_mps": float(a.v_mps),
        "a_mps2": float(a.a_mps2),
        "length_m": float(a.length_m),
        "width_m": float(a.width_m),
        "path": _polyline_to_dict(a.path),
        "ego_must_yield": bool(a.ego_must_yield),
        "lane_id": str(a.lane_id),
        "stop_m": None if math.isinf(a.stop_m) else float(a.stop_m),
    }


def _stop_line_to_dict(s: StopLine) -> dict[str, Any]:
    return {"s_m": float(s.s_m), "state": str(s.state), "kind": str(s.kind)}


def _junction_to_dict(j: JunctionInfo) -> dict[str, Any]:
    return {
        "s_entry_m": float(j.s_entry_m),
        "s_exit_m": float(j.s_exit_m),
        "ego_has_priority": bool(j.ego_has_priority),
        "kind": str(j.kind),
    }


def _trajectory_to_dict(t: Trajectory) -> dict[str, Any]:
    d: dict[str, Any] = {name: _floats(getattr(t, name)) for name in _TRAJ_FLOAT_FIELDS}
    d["lane_offset"] = [int(v) for v in np.asarray(t.lane_offset).ravel()]
    return d


def observation_to_dict(obs: Observation) -> dict[str, Any]:
    """Every field of `obs` as JSON-ready Python values (lists, floats, ints, str, bool, None)."""
    return {
        "time_s": float(obs.time_s),
        "ego": _ego_to_dict(obs.ego),
        "reference_path": _polyline_to_dict(obs.reference_path),
        "lanes": [_lane_to_dict(b) for b in obs.lanes],
        "agents": [_agent_to_dict(a) for a in obs.agents],
        "desired_speed_mps": float(obs.desired_speed_mps),
        "speed_limit_mps": float(obs.speed_limit_mps),
        "goal_s_m": None if obs.goal_s_m is None else float(obs.goal_s_m),
        "stop_lines": [_stop_line_to_dict(s) for s in obs.stop_lines],
        "junctions": [_junction_to_dict(j) for j in obs.junctions],
        "previous": None if obs.previous is None else _trajectory_to_dict(obs.previous),
        "no_lane_change": [[float(a), float(b)] for a, b in obs.no_lane_change],
    }


def problem_to_dict(p: Problem) -> dict[str, Any]:
    return {
        "id": p.id,
        "category": p.category,
        "description": p.description,
        "observation": observation_to_dict(p.observation),
    }


# ---------------------------------------------------------------- from dict


def _k(key: str, name: str) -> str:
    return f"{key}.{name}" if key else name


class _Reader:
    """Typed access to a JSON dict; every failure names the file and the key path."""

    def __init__(self, file: str | Path | None) -> None:
        self.file = file

    def fail(self, key: str, expected: str) -> InputError:
        return InputError(self.file, key, expected)

    def obj(self, v: Any, key: str) -> dict[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(key, f"expected an object, got {type(v).__name__}")
        return v

    def get(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> Any:
        if name not in d:
            if default is ...:
                raise self.fail(_k(key, name), "missing required key")
            return default
        return d[name]

    def number(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> float:
        v = self.get(d, name, key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(_k(key, name), f"expected a number, got {v!r:.40}")
        return float(v)

    def opt_number(self, d: dict[str, Any], name: str, key: str) -> float | None:
        v = self.get(d, name, key, None)
        if v is None:
            return None
        return self.number(d, name, key)

    def integer(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> int:
        v = self.get(d, name, key, default)
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(_k(key, name), f"expected an integer, got {v!r:.40}")
        return v

    def string(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> str:
        v = self.get(d, name, key, default)
        if not isinstance(v, str):
            raise self.fail(_k(key, name), f"expected a string, got {v!r:.40}")
        return v

    def boolean(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> bool:
        v = self.get(d, name, key, default)
        if not isinstance(v, bool):
            raise self.fail(_k(key, name), f"expected true or false, got {v!r:.40}")
        return v

    def seq(self, d: dict[str, Any], name: str, key: str, default: Any = ...) -> list[Any]:
        v = self.get(d, name, key, default)
        if not isinstance(v, list):
            raise self.fail(_k(key, name), f"expected a list, got {type(v).__name__}")
        return v

    def array(self, d: dict[str, Any], name: str, key: str, dtype: type = float) -> np.ndarray:
        v = self.seq(d, name, key)
        for i, x in enumerate(v):
            if (
                isinstance(x, bool)
                or not isinstance(x, (int, float))
                or (dtype is int and not isinstance(x, int))
            ):
                kind = "integers" if dtype is int else "numbers"
                raise self.fail(f"{_k(key, name)}[{i}]", f"expected a list of {kind}, got {x!r:.40}")
        return np.asarray(v, dtype=np.int64 if dtype is int else np.float64)

    # -- the types

    def polyline(self, v: Any, key: str) -> Polyline:
        d = self.obj(v, key)
        x = self.array(d, "x", key)
        y = self.array(d, "y", key)
        if len(x) != len(y) or len(x) < 2:
            raise self.fail(key, f"expected x and y of equal length >= 2, got {len(x)} and {len(y)}")
        return Polyline(x=x, y=y)

    def ego(self, v: Any, key: str) -> EgoState:
        d = self.obj(v, key)
        return EgoState(
            x_m=self.number(d, "x_m", key),
            y_m=self.number(d, "y_m", key),
            heading_rad=self.number(d, "heading_rad", key),
            v_mps=self.number(d, "v_mps", key),
            a_mps2=self.number(d, "a_mps2", key),
            length_m=self.number(d, "length_m", key, 5.0),
            width_m=self.number(d, "width_m", key, 1.8),
        )

    def lane(self, v: Any, key: str) -> LaneBand:
        d = self.obj(v, key)
        return LaneBand(
            offset=self.integer(d, "offset", key),
            s_start_m=self.number(d, "s_start_m", key),
            s_end_m=self.number(d, "s_end_m", key),
            d_center_m=self.number(d, "d_center_m", key),
            width_m=self.number(d, "width_m", key),
            continues_route=self.boolean(d, "continues_route", key, True),
            lane_id=self.string(d, "lane_id", key, ""),
        )

    def agent(self, v: Any, key: str) -> Agent:
        d = self.obj(v, key)
        return Agent(
            id=self.string(d, "id", key),
            x_m=self.number(d, "x_m", key),
            y_m=self.number(d, "y_m", key),
            heading_rad=self.number(d, "heading_rad", key),
            v_mps=self.number(d, "v_mps", key),
            a_mps2=self.number(d, "a_mps2", key),
            length_m=self.number(d, "length_m", key),
            width_m=self.number(d, "width_m", key),
            path=self.polyline(self.get(d, "path", key), f"{key}.path"),
            ego_must_yield=self.boolean(d, "ego_must_yield", key, False),
            lane_id=self.string(d, "lane_id", key, ""),
            stop_m=self._stop_m(d, key),
        )

    def _stop_m(self, d: dict[str, Any], key: str) -> float:
        v = self.opt_number(d, "stop_m", key)
        if v is None:
            return math.inf
        if not math.isfinite(v) or v < 0.0:
            raise self.fail(_k(key, "stop_m"), f"expected a distance >= 0 m or null, got {v!r}")
        return v

    def stop_line(self, v: Any, key: str) -> StopLine:
        d = self.obj(v, key)
        return StopLine(
            s_m=self.number(d, "s_m", key),
            state=self.string(d, "state", key),
            kind=self.string(d, "kind", key, "traffic_light"),
        )

    def junction(self, v: Any, key: str) -> JunctionInfo:
        d = self.obj(v, key)
        return JunctionInfo(
            s_entry_m=self.number(d, "s_entry_m", key),
            s_exit_m=self.number(d, "s_exit_m", key),
            ego_has_priority=self.boolean(d, "ego_has_priority", key),
            kind=self.string(d, "kind", key, "priority"),
        )

    def trajectory(self, v: Any, key: str) -> Trajectory:
        d = self.obj(v, key)
        arrays = {name: self.array(d, name, key) for name in _TRAJ_FLOAT_FIELDS}
        arrays["lane_offset"] = self.array(d, "lane_offset", key, dtype=int)
        n = len(arrays["t_s"])
        for name, a in arrays.items():
            if len(a) != n:
                raise self.fail(_k(key, name), f"expected {n} values like t_s, got {len(a)}")
        return Trajectory(**arrays)

    def observation(self, v: Any, key: str) -> Observation:
        d = self.obj(v, key)
        prev = self.get(d, "previous", key, None)
        return Observation(
            time_s=self.number(d, "time_s", key),
            ego=self.ego(self.get(d, "ego", key), f"{key}.ego"),
            reference_path=self.polyline(self.get(d, "reference_path", key), f"{key}.reference_path"),
            lanes=tuple(self.lane(b, f"{key}.lanes[{i}]") for i, b in enumerate(self.seq(d, "lanes", key))),
            agents=tuple(
                self.agent(a, f"{key}.agents[{i}]") for i, a in enumerate(self.seq(d, "agents", key))
            ),
            desired_speed_mps=self.number(d, "desired_speed_mps", key),
            speed_limit_mps=self.number(d, "speed_limit_mps", key),
            goal_s_m=self.opt_number(d, "goal_s_m", key),
            stop_lines=tuple(
                self.stop_line(s, f"{key}.stop_lines[{i}]")
                for i, s in enumerate(self.seq(d, "stop_lines", key, []))
            ),
            junctions=tuple(
                self.junction(j, f"{key}.junctions[{i}]")
                for i, j in enumerate(self.seq(d, "junctions", key, []))
            ),
            previous=None if prev is None else self.trajectory(prev, f"{key}.previous"),
            no_lane_change=tuple(
                self.interval(iv, f"{key}.no_lane_change[{i}]")
                for i, iv in enumerate(self.seq(d, "no_lane_change", key, []))
            ),
        )

    def interval(self, v: Any, key: str) -> tuple[float, float]:
        def number(x: Any) -> bool:
            return not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x)

        if not isinstance(v, list) or len(v) != 2 or not all(number(x) for x in v) or v[0] > v[1]:
            raise self.fail(key, f"expected [start, end] with start <= end (finite numbers), got {v!r}")
        return float(v[0]), float(v[1])

    def problem(self, v: Any, key: str) -> Problem:
        d = self.obj(v, key)
        return Problem(
            id=self.string(d, "id", key),
            category=self.string(d, "category", key),
            description=self.string(d, "description", key, ""),
            observation=self.observation(self.get(d, "observation", key), f"{key}.observation"),
        )


def observation_from_dict(
    d: dict[str, Any], file: str | Path | None = None, key: str = "observation"
) -> Observation:
    """Inverse of `observation_to_dict`; raises InputError(file, key, expected) on bad input."""
    return _Reader(file).observation(d, key)


def problem_from_dict(d: dict[str, Any], file: str | Path | None = None, key: str = "problem") -> Problem:
    return _Reader(file).problem(d, key)


# ---------------------------------------------------------------- files


def _is_lines(path: Path) -> bool:
    name = path.name.lower()
    return name.endswith(".jsonl") or name.endswith(".jsonl.gz")


def _header(count: int) -> dict[str, Any]:
    return {"format": FORMAT, "version": VERSION, "count": count}


def dump_problems(path: str | Path, problems: Sequence[Problem]) -> None:
    """Write `problems` to `path` (layout and compression from the file name, see module doc)."""
    path = Path(path)
    ids = [p.id for p in problems]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})[:5]
        raise ValueError(f"problem ids must be unique, duplicated: {dup}")
    buf = io.StringIO()
    if _is_lines(path):
        buf.write(json.dumps(_header(len(problems)), separators=(",", ":")) + "\n")
        for p in problems:
            buf.write(json.dumps(problem_to_dict(p), separators=(",", ":")) + "\n")
    else:
        doc = {"format": FORMAT, "version": VERSION, "problems": [problem_to_dict(p) for p in problems]}
        buf.write(json.dumps(doc, separators=(",", ":")))
    data = buf.getvalue().encode("utf-8")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.name.lower().endswith(".gz"):
        with (
            open(path, "wb") as raw,
            gzip.GzipFile(filename="", fileobj=raw, mode="wb", mtime=0, compresslevel=9) as gz,
        ):
            gz.write(data)
    else:
        path.write_bytes(data)


def _read_text(path: Path) -> str:
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise InputError(path, None, f"cannot read problem file ({e.strerror or e})") from e
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as e:
            raise InputError(path, None, f"expected a valid gzip file ({e})") from e
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(path, None, f"expected UTF-8 JSON ({e})") from e


def _check_header(r: _Reader, d: Any, key: str) -> dict[str, Any]:
    d = r.obj(d, key)
    fmt = d.get("format")
    if fmt != FORMAT:
        raise r.fail(_k(key, "format"), f"expected {FORMAT!r}, got {fmt!r}")
    ver = d.get("version")
    if ver != VERSION:
        raise r.fail(_k(key, "version"), f"expected {VERSION}, got {ver!r}")
    return d


def load_problems(path: str | Path) -> list[Problem]:
    """Read a problem file written by `dump_problems` (gzip detected from the content)."""
    path = Path(path)
    r = _Reader(path)
    text = _read_text(path)
    problems: list[Problem] = []
    if _is_lines(path):
        lines = [ln for ln in text.splitlines() if ln.strip()]
        if not lines:
            raise r.fail("line 1", "expected a header line, the file is empty")
        docs = []
        for i, ln in enumerate(lines, start=1):
            try:
                docs.append(json.loads(ln))
            except json.JSONDecodeError as e:
                raise r.fail(
                    f"line {i}", f"expected one JSON object per line ({e.msg} at column {e.colno})"
                ) from e
        header = _check_header(r, docs[0], "")
        for i, d in enumerate(docs[1:]):
            problems.append(r.problem(d, f"problems[{i}]"))
        count = header.get("count")
        if count is not None and count != len(problems):
            raise r.fail("count", f"header says {count} problems, the file holds {len(problems)}")
    else:
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise r.fail(
                None, f"expected one JSON document ({e.msg} at line {e.lineno} column {e.colno})"
            ) from e
        doc = _check_header(r, doc, "")
        items = r.seq(doc, "problems", "")
        problems = [r.problem(d, f"problems[{i}]") for i, d in enumerate(items)]
    seen: set[str] = set()
    for i, p in enumerate(problems):
        if p.id in seen:
            raise r.fail(f"problems[{i}].id", f"expected unique problem ids, {p.id!r} appears twice")
        seen.add(p.id)
    return problems
