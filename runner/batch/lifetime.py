"""No worker outlives its batch: every helper process dies with the process it serves.

A batch killed with SIGKILL runs no cleanup, so its processes must notice on their own:
- `die_with_parent()`: the kernel sends SIGKILL when the parent exits (Linux
  prctl(PR_SET_PDEATHSIG)), and a watchdog thread checks every second that the parent is still
  the same process (other systems, and a parent that died before the prctl took effect);
- `die_with(pid)`: the watchdog alone, for a process whose parent is not the one to follow (a ray
  worker's parent is the raylet; it follows the driver).
The local backend chains them: the forkserver follows the batch, each worker the forkserver.
`kill_after(seconds)`: a worker also ends itself past its wall-clock limit plus a grace, should
nobody be left to enforce the limit.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

PR_SET_PDEATHSIG = 1  # linux/prctl.h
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
