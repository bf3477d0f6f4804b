"""Command-line values: the one place that checks numbers and the one that checks output paths.

Numbers: every numeric flag is declared once in NUMBERS with its type and its bounds (each
bound says where it comes from); `number(flag)` is the argparse `type=` that enforces it, so a
bad value is refused before any work starts, with one line naming the flag. A new numeric flag
is one more NUMBERS entry.

Paths: `output_folder(path, flag)` creates an output folder and proves it writable; every
failure is an InputError naming the path, the flag and the OS reason.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import NoReturn

from sumo_scenarios.errors import InputError
from sumo_scenarios.limits import MAX_SEED, MAX_TRAFFIC_SCALE

DEFAULT_TIMEOUT_S = 600.0  # wall-clock limit of one run, `gbmp run` and `gbmp batch` alike
STEP_S = 0.1  # the simulation step (runner.sim.loop.STEP_LENGTH_S)
HORIZON_S = 10.0  # the planner's horizon: a plan cannot be followed for longer
MAX_TIMEOUT_S = 86_400.0
MAX_WORKERS = 256


@dataclass(frozen=True)
class Number:
    """An integer or float flag within lo..hi (lo excluded if lo_open); `why` explains hi."""

    kind: type
    lo: float
    hi: float
    why: str
    lo_open: bool = False

    def expected(self) -> str:
        what = "an integer" if self.kind is int else "a number"
        op = ">" if self.lo_open else ">="
        return f"expected {what} {op} {self.lo:g} and <= {self.hi:g} ({self.why})"

    def parse(self, text: str) -> int | float:
        try:
            v: int | float = int(text) if self.kind is int else float(text)
        except ValueError:
            raise ValueError(f"{self.expected()}, got {text!r}") from None
        ok = math.isfinite(v) and (v > self.lo if self.lo_open else v >= self.lo) and v <= self.hi
        if not ok:
            raise ValueError(f"{self.expected()}, got {text!r}")
        return v


NUMBERS: dict[str, Number] = {
    "--seed": Number(int, 0, MAX_SEED, "SUMO's seed is a 32-bit integer"),
    "--timeout": Number(float, 0, MAX_TIMEOUT_S, "one day", lo_open=True),
    "--planning-period": Number(
        float,
        STEP_S,
        HORIZON_S,
        f"from the {STEP_S:g} s simulation step to the planner's {HORIZON_S:g} s horizon",
    ),
    "--traffic-scale": Number(float, 0, MAX_TRAFFIC_SCALE, "ten times the scenario's demand", lo_open=True),
    "--workers": Number(int, 1, MAX_WORKERS, "processes on one machine"),
    "--limit": Number(int, 1, 10**7, "runs of one batch"),
    "--deadline-ms": Number(float, 0, 600_000, "ten minutes per problem", lo_open=True),
}


def number(flag: str) -> Callable[[str], int | float]:
    """The argparse `type=` of a flag declared in NUMBERS."""
    spec = NUMBERS[flag]

    def parse(text: str) -> int | float:
        try:
            return spec.parse(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e)) from None

    parse.__name__ = flag  # argparse names the type in some messages
    return parse


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (the flag and what was expected) and exit code 2,
    like every other bad input of the CLI."""

    def error(self, message: str) -> NoReturn:
        print(f"error: {self.prog}: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def output_folder(path: str | Path, flag: str = "--out") -> Path:
    """Create `path` (and parents) if needed and prove a file can be created in it.

    Raises InputError(path, flag, ...) naming the OS reason: an existing file, a read-only or
    full file system, a folder the user may not write.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(p, flag, "expected a folder to write into, found an existing file")
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".gbmp-write-test-", dir=p)
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise InputError(p, flag, f"a folder this user can write into ({os_reason(e)})") from None
    return p


def os_reason(e: OSError) -> str:
    """`[Errno 28] No space left on device` -> `No space left on device (ENOSPC)`."""
    import errno

    name = errno.errorcode.get(e.errno or 0, "")
    text = e.strerror or str(e)
    return f"{text} ({name})" if name else text
