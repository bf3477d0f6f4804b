"""Step trace files: `steps/<scenario>__<seed>__<variant>.parquet` and their sidecars.

A run writes its step trace (columns runner.eval.metrics.TRACE_COLUMNS) as parquet (pyarrow,
zstd) with two sidecar tables beside it, `<stem>.others.parquet` (vehicles around the ego) and
`<stem>.plans.parquet` (planned trajectories), and a JSON document under the schema metadata key
`gbmp` of the step table: the run's identity, its network and route (`TraceMeta`), so that a
replay finds the road without the run folder. Files are written to a temporary name and renamed,
so a trace is either complete or absent.

Every reader goes through `find_trace` / `read_trace` / `read_sidecar`, which accept the CSV
traces of earlier versions (`<key>.csv`, `<key>.others.csv`, `<key>.plans.csv`) as well:
parquet is preferred when both exist. runs.csv and summary.csv stay CSV (runner.eval.store).
Columns, metadata keys and sidecars: docs/formats.md ("Step traces and their sidecars").
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from runner.eval.store import key_str, run_key

PARQUET = ".parquet"
CSV = ".csv"
SUFFIXES: tuple[str, ...] = (PARQUET, CSV)  # in order of preference when reading
SIDECARS: tuple[str, ...] = ("others", "plans")
META_KEY = b"gbmp"
META_FORMAT = 1
# paths inside the project are stored relative to its root: a committed run folder still finds
# its network on another machine or in another checkout
PROJECT_ROOT = Path(__file__).resolve().parents[2]


def trace_file(run_dir: Path, scenario: str, seed: int, variant: str, suffix: str = PARQUET) -> Path:
    """RUN_DIR/steps/<scenario>__<seed>__<variant><suffix> (the name a run writes by default)."""
    return Path(run_dir) / "steps" / f"{key_str(run_key(scenario, seed, variant))}{suffix}"


def find_trace(run_dir: Path, scenario: str, seed: int, variant: str) -> Path:
    """The trace of a run: the parquet file, else an older CSV one; the parquet name if neither."""
    for suffix in SUFFIXES:
        p = trace_file(run_dir, scenario, seed, variant, suffix)
        if p.is_file():
            return p
    return trace_file(run_dir, scenario, seed, variant)


def sidecar_file(trace: Path, name: str) -> Path:
    """`<stem>.<name><suffix>` beside a trace, in the trace's own format (name: others | plans)."""
    p = Path(trace)
    return p.with_name(f"{p.stem}.{name}{p.suffix}")


def trace_files(trace: Path) -> list[Path]:
    """The trace and those of its sidecars that exist (what moves with a run)."""
    return [p for p in (Path(trace), *(sidecar_file(trace, n) for n in SIDECARS)) if p.is_file()]


def _portable(path: str | Path | None) -> str:
    if path is None or str(path) == "":
        return ""
    p = Path(path).resolve()
    try:
        return p.relative_to(PROJECT_ROOT).as_posix()
    except ValueError:
        return str(p)


def resolve_stored_path(stored: str) -> Path | None:
    """A path as `write_trace` stored it (project-relative or absolute) -> an existing file, or None."""
    if not stored:
        return None
    p = Path(stored)
    p = p if p.is_absolute() else PROJECT_ROOT / p
    return p if p.is_file() else None


def _write_parquet(df: pd.DataFrame, path: Path, meta: Mapping[str, Any] | None = None) -> None:
    """Compact parquet: full-precision float columns byte-stream-split (their bytes compress about
    twice as well so), sidecar positions and speeds as float32 (rounded to cm for drawing anyway), no pandas
    metadata and no column statistics (both larger than the data of a short run), zstd."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(df, preserve_index=False)
    floats = [f.name for f in table.schema if pa.types.is_floating(f.type)]
    if meta is None:
        # times stay float64: readers match sidecar rows to trace times within 1e-6 s
        narrow = [f for f in floats if f not in ("t", "t_plan")]
        table = table.cast(
            pa.schema([pa.field(f.name, pa.float32()) if f.name in narrow else f for f in table.schema])
        )
        layout: dict[str, Any] = {}
    else:
        layout = dict(
            use_byte_stream_split=floats, use_dictionary=[c for c in table.column_names if c not in floats]
        )
    extra = {} if meta is None else {META_KEY: json.dumps(meta, sort_keys=True).encode()}
    table = table.replace_schema_metadata(extra)
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(
        table,
        tmp,
        compression="zstd",
        compression_level=9,
        write_statistics=False,
        **layout,
    )
    os.replace(tmp, path)


def write_trace(
    path: Path,
    steps: pd.DataFrame,
    sidecars: Mapping[str, pd.DataFrame],
    meta: Mapping[str, Any],
) -> Path:
    """Write a trace and its sidecars (format by the suffix of `path`: .parquet, or .csv).

    `meta` (run identity, network, route: see `run_meta`) goes into the parquet schema metadata;
    a CSV trace cannot carry it (readers then find the network through the run folder).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    parquet = path.suffix == PARQUET
    for name in SIDECARS:
        side = sidecars.get(name, pd.DataFrame())
        dest = sidecar_file(path, name)
        _write_parquet(side, dest) if parquet else side.to_csv(dest, index=False)
    # the step table last: a reader that finds it finds the sidecars too
    _write_parquet(steps, path, dict(meta)) if parquet else steps.to_csv(path, index=False)
    return path


def run_meta(
    *,
    scenario: str,
    scenario_name: str,
    seed: int,
    variant: str,
    network: str | Path,
    route: tuple[str, ...],
    manifest: str | Path | None,
    step_length_s: float,
    status: str,
    reason: str,
) -> dict[str, Any]:
    """The metadata document of a trace (JSON under the schema key `gbmp`)."""
    return {
        "format": META_FORMAT,
        "scenario": str(scenario),
        "scenario_name": str(scenario_name),
        "seed": int(seed),
        "variant": str(variant),
        "network": _portable(network),
        "manifest": _portable(manifest),
        "route": [str(e) for e in route],
        "step_length_s": float(step_length_s),
        "status": str(status),
        "reason": str(reason),
    }


def _read(path: Path) -> pd.DataFrame | None:
    if not path.is_file() or path.stat().st_size == 0:
        return None
    try:
        if path.suffix == PARQUET:
            import pyarrow.parquet as pq

            return pq.read_table(path).to_pandas()
        return pd.read_csv(path)
    except (OSError, ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return None  # pyarrow's ArrowInvalid is a ValueError


def read_trace(path: Path) -> pd.DataFrame | None:
    """A step trace (parquet or CSV), or None if missing or unreadable (a report never fails on one
    bad trace)."""
    return _read(Path(path))


def read_sidecar(trace: Path, name: str) -> pd.DataFrame | None:
    """The `others` / `plans` table beside a trace, or None if missing or unreadable."""
    return _read(sidecar_file(trace, name))


def read_meta(trace: Path) -> dict[str, Any]:
    """The metadata document of a parquet trace ({} for CSV traces and traces without one)."""
    p = Path(trace)
    if p.suffix != PARQUET or not p.is_file():
        return {}
    import pyarrow.parquet as pq

    try:
        raw = (pq.read_schema(p).metadata or {}).get(META_KEY)
        return dict(json.loads(raw)) if raw else {}
    except (OSError, ValueError):
        return {}
