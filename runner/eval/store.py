"""runs.csv: append-only, crash-safe, resumable.

Each row is written with one `write` call, then flushed and fsync'ed, so the file only ever
holds complete rows plus, after a hard kill mid-write, at most one partial last line; `open`
cuts such a line off before appending. The header is written once, when the file is new.
Floats are written with Python's shortest round-trip repr; NaN as an empty field.

A row can also be replaced (`RunsCsv.replace`, `upsert_row`: `gbmp batch --resume` retrying an
`error` / `timeout` row, `gbmp run` into a folder that has the run): the whole file is written to
a temporary file that is locked before it takes the place of runs.csv (os.replace), so the file
is never half-written, never holds two rows of a key, and never is without its writer's lock.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from runner.eval.metrics import DESIGN_RUNS_COLUMNS, RUNS_COLUMNS
from sumo_scenarios.errors import InputError

RunKey = tuple[str, int, str]  # (scenario, seed, variant)
# what str.splitlines splits on, with the blanks around it
_LINE_BREAKS = re.compile(r"[ \t]*[\r\n\v\f\x1c-\x1e\x85\u2028\u2029]+[ \t]*")


def run_key(scenario: str, seed: int, variant: str) -> RunKey:
    return (str(scenario), int(seed), str(variant))


def key_str(key: RunKey) -> str:
    """`<scenario>__<seed>__<variant>`: the steps file stem and the test-hook id of a run."""
    return f"{key[0]}__{key[1]}__{key[2]}"


def _cell(v: Any) -> str:
    """One field: a raw line break (an error message from SUMO, say) would split the row in two
    for a reader that is not a CSV parser; it becomes a space."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    if hasattr(v, "item") and not isinstance(v, str):  # numpy scalar
        return _cell(v.item())
    return _LINE_BREAKS.sub(" ", str(v))


def format_row(row: Mapping[str, Any], columns: Sequence[str] = RUNS_COLUMNS) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row.get(c)) for c in columns])
    return buf.getvalue()


def _repair_tail(path: Path) -> None:
    """Drop a partial last line (no trailing newline) left by a hard kill."""
    size = path.stat().st_size
    if size == 0:
        return
    with open(path, "rb+") as f:
        f.seek(-1, os.SEEK_END)
        if f.read(1) == b"\n":
            return
        f.seek(0)
        data = f.read()
        cut = data.rfind(b"\n") + 1
        f.truncate(cut)


def _header_line(columns: Sequence[str]) -> str:
    return ",".join(columns) + "\n"


def _open_locked(path: Path, mode: str) -> Any:
    """`open(path, mode)` holding an exclusive lock, or InputError if another writer holds it.

    After the lock is taken, the path must still name the locked file: a writer that replaced
    runs.csv (RunsCsv.replace) between our open and our lock holds the lock of the new file.
    """
    f = open(path, mode, newline="")
    try:  # one writer per file: a second batch into the same folder would duplicate runs
        fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        if os.fstat(f.fileno()).st_ino != os.stat(path).st_ino:
            raise OSError("replaced while opening")
    except OSError as e:
        f.close()
        raise InputError(path, None, "a folder no other batch is writing to (this file is locked)") from e
    return f


def _fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def read_rows(path: Path) -> list[dict[str, str]]:
    """The complete rows of an existing runs.csv (strings, as written)."""
    if not path.exists() or path.stat().st_size == 0:
        return []
    with open(path, newline="") as f:
        text = f.read()
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header is None:
        return []
    if tuple(header[: len(DESIGN_RUNS_COLUMNS)]) != DESIGN_RUNS_COLUMNS:
        raise InputError(path, "header", f"runs.csv columns starting {', '.join(DESIGN_RUNS_COLUMNS)}")
    return [dict(zip(header, r, strict=True)) for r in reader if len(r) == len(header)]


def row_key(row: Mapping[str, Any]) -> RunKey:
    return run_key(row["scenario"], int(row["seed"]), row["variant"])


def read_keys(path: Path) -> set[RunKey]:
    return {row_key(r) for r in read_rows(path)}


def read_statuses(path: Path) -> dict[RunKey, str]:
    """key -> `status` of its row (the last one, should a hand-edited file hold two)."""
    return {row_key(r): r["status"] for r in read_rows(path)}


def read_header(path: Path) -> tuple[str, ...] | None:
    if not path.exists() or path.stat().st_size == 0:
        return None
    with open(path, newline="") as f:
        first = f.readline()
    return tuple(next(csv.reader([first]))) if first.endswith("\n") else None


class RunsCsv:
    """Appends rows to runs.csv; refuses a second row for a key already in the file.

    Holds an exclusive lock on the file while open. An existing file keeps its header: rows are
    written in its column order (a file from a version with other extra columns stays valid).
    `keys` are the keys in the file, `statuses` their rows' `status`.
    """

    def __init__(self, path: Path, columns: Sequence[str] = RUNS_COLUMNS) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = _open_locked(self.path, "a")
        try:
            self.statuses = read_statuses(self.path)  # validates the header
        except BaseException:
            self._f.close()
            raise
        self.keys = set(self.statuses)
        _repair_tail(self.path)
        self._f.seek(0, os.SEEK_END)
        self.columns = read_header(self.path) or tuple(columns)
        if self._f.tell() == 0:
            self._write(_header_line(self.columns))

    def _write(self, line: str) -> None:
        """Append one line, or nothing: a failed write (a full disk) is cut back off so that the
        file keeps only complete rows; the OSError names the file."""
        start = self._f.tell()
        try:
            self._f.write(line)
            self._f.flush()
            os.fsync(self._f.fileno())
        except OSError as e:
            with contextlib.suppress(OSError):
                os.ftruncate(self._f.fileno(), start)
            raise OSError(e.errno, e.strerror, str(self.path)) from e

    def append(self, row: Mapping[str, Any]) -> bool:
        """Write one row; False (nothing written) if its key is already in the file."""
        key = run_key(row["scenario"], row["seed"], row["variant"])
        if key in self.keys:
            return False
        self._write(format_row(row, self.columns))
        self.keys.add(key)
        self.statuses[key] = str(row["status"])
        return True

    def replace(self, row: Mapping[str, Any]) -> None:
        """Put `row` in the place of the row with its key (appended if the key is new).

        Every other row is written back unchanged (same fields, same order). The new content goes
        to `runs.csv.tmp`, locked and fsync'ed, which then replaces runs.csv (os.replace): a kill
        at any moment leaves either the old or the new file, and the lock never lapses.
        """
        key = run_key(row["scenario"], row["seed"], row["variant"])
        if key not in self.keys:
            self.append(row)
            return
        lines = [_header_line(self.columns)]
        placed = False
        for r in read_rows(self.path):
            if row_key(r) != key:
                lines.append(format_row(r, self.columns))
            elif not placed:  # a (hand-made) second row of the key is dropped
                lines.append(format_row(row, self.columns))
                placed = True
        self._rewrite(lines)
        self.statuses[key] = str(row["status"])

    def fill(self, column: str, values: Mapping[RunKey, Any]) -> int:
        """Set `column` of the rows whose key is in `values`, every other field unchanged (written
        as `replace` writes); 0 (nothing written) if the file's header has no such column."""
        if column not in self.columns:
            return 0
        lines = [_header_line(self.columns)]
        n = 0
        for r in read_rows(self.path):
            key = row_key(r)
            if key in values:
                r = {**r, column: values[key]}
                n += 1
            lines.append(format_row(r, self.columns))
        self._rewrite(lines)
        return n

    def _rewrite(self, lines: Sequence[str]) -> None:
        """The file's new content via `runs.csv.tmp`, locked and fsync'ed, which then replaces
        runs.csv (os.replace): a kill at any moment leaves either the old or the new file, and
        the lock never lapses."""
        tmp = self.path.with_name(self.path.name + ".tmp")
        tmp.unlink(missing_ok=True)
        f = _open_locked(tmp, "w")
        try:
            f.write("".join(lines))
            f.flush()
            os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except BaseException as e:
            f.close()
            tmp.unlink(missing_ok=True)
            if isinstance(e, OSError) and e.filename is None:
                raise OSError(e.errno, e.strerror, str(tmp)) from e
            raise
        _fsync_dir(self.path.parent)
        old, self._f = self._f, f  # f now is runs.csv, locked, positioned at its end
        old.close()

    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> RunsCsv:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def upsert_row(path: Path, row: Mapping[str, Any]) -> None:
    """Put `row` into runs.csv, replacing an earlier row with its key in place (other rows are
    kept). Holds the file's lock throughout; see `RunsCsv.replace`."""
    with RunsCsv(path) as cur:
        cur.replace(row)


def fill_cls(path: Path, cur: RunsCsv | None = None) -> int:
    """Fill the `cls` column of runs.csv (runner.eval.score.with_cls) where the sumo row of the
    same run is there; the number of rows written with a score. `cur`: the file, already open
    (a batch holds its lock until the end). A runs.csv of a version without the column is left
    as it is."""
    import pandas as pd

    from runner.eval.score import with_cls

    rows = read_rows(Path(path))
    if not rows or "cls" not in rows[0]:
        return 0
    scored = with_cls(pd.DataFrame(rows))
    values = {
        row_key(r): ("" if not math.isfinite(c) else c)
        for r, c in zip(rows, scored["cls"], strict=True)
    }
    if cur is not None:
        cur.fill("cls", values)
    else:
        with RunsCsv(Path(path)) as own:
            own.fill("cls", values)
    return sum(1 for v in values.values() if v != "")


def write_atomically(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file that replaces it when complete: a failed
    write leaves the previous file (or none), never a truncated one. OSError names the path."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "w", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise OSError(e.errno, e.strerror, e.filename or str(path)) from e


def write_rows(path: Path, rows: Iterable[Mapping[str, Any]]) -> None:
    with RunsCsv(path) as out:
        for r in rows:
            out.append(r)
