"""No worker outlives its batch: every helper process dies with the process it serves.

A batch killed with SIGKILL runs no cleanup, so its processes must notice on their own:
- `die_with_parent()`: the kernel sends SIGKILL when the parent exits (Linux
  prctl(PR_SET_PDEATHSIG)), and a watchdog thread checks every second that the parent is still
  the same process (other systems, and a parent that died before the prctl took effect);
- `die_with(pid)`: the watchdog alone, for a process whose parent is not the one to follow (a ray
  worker's parent is the raylet; it follows the driver).
The local backend chains them: the forkserver follows the batch, each worker the forkserver.
`kill_after(seconds)`: a worker also ends itself past its wall-clock limit plus a grace, should
nobody be left to enforce the limit. `start_reaper()`: a separate process that kills a driver's
whole process tree when the driver is gone (ray's agents follow their raylet only after ~60 s).
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import signal
import subprocess
import sys
import threading
import time
import uuid
from collections.abc import Callable
from pathlib import Path

PR_SET_PDEATHSIG = 1  # linux/prctl.h
REAPER_TOKEN_ENV = "GBMP_REAPER_TOKEN"
WATCHDOG_PERIOD_S = 1.0


def _kill_self() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def _set_parent_death_signal(sig: int) -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return int(libc.prctl(PR_SET_PDEATHSIG, sig, 0, 0, 0)) == 0
    except (OSError, AttributeError):
        return False


def _alive(pid: int) -> bool:
    """`pid` exists and is not a zombie (a killed parent stays a zombie until it is reaped)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    with contextlib.suppress(OSError, IndexError):
        stat = Path(f"/proc/{pid}/stat").read_text()
        return stat[stat.rindex(")") + 2] not in "ZX"
    return True


def _watch(gone: Callable[[], bool]) -> None:
    while True:
        time.sleep(WATCHDOG_PERIOD_S)
        if gone():
            _kill_self()


def _start_watchdog(gone: Callable[[], bool], name: str) -> None:
    threading.Thread(target=_watch, args=(gone,), name=name, daemon=True).start()


def die_with_parent() -> None:
    """This process is SIGKILLed when its parent exits (see the module docstring)."""
    parent = os.getppid()
    _set_parent_death_signal(signal.SIGKILL)
    if os.getppid() != parent or parent == 1:  # the parent died before the prctl
        _kill_self()
    _start_watchdog(lambda: os.getppid() != parent, "gbmp-parent-watchdog")


def die_with(pid: int) -> None:
    """This process is SIGKILLed within about WATCHDOG_PERIOD_S once process `pid` is gone."""
    if not _alive(pid):
        _kill_self()
    _start_watchdog(lambda: not _alive(pid), "gbmp-driver-watchdog")


def kill_after(seconds: float) -> None:
    """SIGKILL this process `seconds` from now (a timer thread: it fires whatever the main thread
    is blocked in, libsumo included)."""
    if not math.isfinite(seconds) or seconds <= 0:
        return
    timer = threading.Timer(seconds, _kill_self)
    timer.daemon = True
    timer.name = "gbmp-wall-clock-limit"
    timer.start()


# ---------------------------------------------------------------- reaper (a driver's whole tree)


def _proc_table() -> dict[int, tuple[int, str]]:
    """pid -> (parent pid, start time in clock ticks) of every process (Linux /proc)."""
    table = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        with contextlib.suppress(OSError, IndexError, ValueError):
            stat = Path(f"/proc/{name}/stat").read_text()
            fields = stat[stat.rindex(")") + 2 :].split()
            table[int(name)] = (int(fields[1]), fields[19])
    return table


def _descendants(root: int, table: dict[int, tuple[int, str]]) -> dict[int, str]:
    found: dict[int, str] = {}
    frontier = {root}
    while frontier:
        frontier = {p for p, (pp, _) in table.items() if pp in frontier and p not in found and p != root}
        found.update({p: table[p][1] for p in frontier})
    return found


def _marked(token: str, table: dict[int, tuple[int, str]]) -> dict[int, str]:
    """Processes whose environment holds REAPER_TOKEN_ENV=token (inherited from the root)."""
    mark = f"{REAPER_TOKEN_ENV}={token}".encode()
    found = {}
    for p, (_, start) in table.items():
        with contextlib.suppress(OSError):
            if mark in Path(f"/proc/{p}/environ").read_bytes().split(b"\0"):
                found[p] = start
    return found


def reap(root: int, token: str, period_s: float = 0.5) -> None:
    """Follow process `root`; when it is gone, SIGKILL every process that descended from it.

    Two ways to know them: the environment variable REAPER_TOKEN_ENV=token that they inherited,
    and the descendants recorded while `root` lives (its death reparents them); the first also
    finds a process `root` forked just before it died. A recorded pid is taken only if it still
    has the recorded start time (never a process that reused the pid). The tree is stopped
    (SIGSTOP) before it is killed, so that a process it forks meanwhile is still the child of a
    stopped one at the next look, and found."""
    me = os.getpid()
    seen: dict[int, str] = {}
    while _alive(root):
        table = _proc_table()
        seen = {p: t for p, t in seen.items() if table.get(p, (0, ""))[1] == t}
        seen.update({p: t for p, t in _descendants(root, table).items() if p != me})
        time.sleep(period_s)
    stopped: set[int] = set()
    while True:
        table = _proc_table()
        seen.update({p: t for p, t in _marked(token, table).items() if p != me})
        targets = {p for p, t in seen.items() if table.get(p, (0, ""))[1] == t}
        grew = True
        while grew:  # and whatever they forked since the last look
            new = {p for p, (pp, _) in table.items() if pp in targets and p != me} - targets
            targets |= new
            grew = bool(new)
        todo = targets - stopped
        if not todo:
            break
        for p in todo:
            with contextlib.suppress(OSError):
                os.kill(p, signal.SIGSTOP)
        stopped |= todo
        seen.update({p: table[p][1] for p in todo})
        time.sleep(0.05)
    for p in stopped:
        with contextlib.suppress(OSError):
            os.kill(p, signal.SIGKILL)


def start_reaper() -> subprocess.Popen[bytes] | None:
    """A process that SIGKILLs this process's whole tree once this process is gone, however it
    ends (for helpers that do not follow their parent, e.g. ray's agents). Linux only; after a
    normal end stop it with `.kill()` and drop REAPER_TOKEN_ENV from os.environ."""
    if not Path("/proc/self/stat").exists():
        return None
    token = f"{os.getpid()}-{uuid.uuid4().hex}"
    os.environ[REAPER_TOKEN_ENV] = token  # what this process starts from now on inherits it
    return subprocess.Popen(
        [sys.executable, "-S", __file__, str(os.getpid()), token],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # a Ctrl-C of the terminal's process group must not reach it
    )


if __name__ == "__main__":
    reap(int(sys.argv[1]), sys.argv[2])
