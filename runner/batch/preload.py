"""Imported once by the batch's forkserver (runner.batch.local._context), so that every run forked
from it starts with what all runs need already in memory:

- the compiled planner (numba's cached machine code, ~0.3 s per process);
- the SUMO networks of the batch's scenarios (sumolib, 0.2-0.5 s per network and process),
  named by the parent in the environment variable runner.batch.local.PRELOAD_NETWORKS_ENV
  (os.pathsep-separated paths). `load_network` caches per (path, mtime, size), so a forked run
  finds them; a file edited afterwards is read again. A path that fails here is skipped: the run
  itself reports it.

The forkserver also follows the process that started it (runner.batch.local.FORKSERVER_PARENT_ENV):
when that batch dies, however, the forkserver dies, and with it every worker it forked.
"""

from __future__ import annotations

import os

from planner.variants import warm_up
from runner.batch.lifetime import die_with_parent
from runner.batch.local import FORKSERVER_PARENT_ENV, PRELOAD_NETWORKS_ENV


def preload_networks(paths: list[str]) -> int:
    """Read each network into load_network's cache; returns how many were read."""
    from sumo_scenarios.errors import InputError
    from sumo_scenarios.network import load_network

    n = 0
    for p in paths:
        try:
            load_network(p)
            n += 1
        except (InputError, OSError):
            pass
    return n


if os.environ.get(FORKSERVER_PARENT_ENV) == str(os.getppid()):  # in the forkserver only
    die_with_parent()
warm_up()
preload_networks([p for p in os.environ.get(PRELOAD_NETWORKS_ENV, "").split(os.pathsep) if p])
