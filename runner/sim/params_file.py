"""Parameters from a file (`--params FILE`, a suite's `params = "file.toml"`).

A TOML file with up to two tables, each optional, any subset of the keys (planner.config reads
them; nested dataclasses are nested tables):

    [planner]                 # planner.params.PlannerParams
    follow_range_m = 50.0
    [planner.weights]         # PlannerParams.weights: CostWeights
    w_consistency = 10.0
    [observer]                # runner.sim.observe.ObserverParams
    agent_radius_m = 120.0

Unknown tables or keys and values of the wrong type are InputErrors naming the file and the key.
The built-in planners (the paper's variants and the peers) take [planner]; a planner of
`--planner MODULE:CALLABLE` gets its own parameters (a suite's [[planners]] params) instead.
Closed-loop runs search without a wall-clock deadline and with an expansion budget: the file's
planner.max_expansions if it sets one (> 0), else runner.sim.planners.CLOSED_LOOP_MAX_EXPANSIONS.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import tomllib

from planner.config import from_table
from planner.errors import InputError
from planner.params import PlannerParams
from runner.sim.observe import ObserverParams

__all__ = ["RunParams", "load_params_file"]

_TABLES = ("planner", "observer")


@dataclass(frozen=True)
class RunParams:
    """What a params file sets: the planner's and the observer's parameters (defaults where the
    file is silent)."""

    planner: PlannerParams = field(default_factory=PlannerParams)
    observer: ObserverParams = field(default_factory=ObserverParams)
    path: str = ""


def load_params_file(path: str | Path | None) -> RunParams:
    """The RunParams of a params file (module docstring); None or "" gives the defaults."""
    if not path:
        return RunParams()
    p = Path(path)
    try:
        with open(p, "rb") as f:
            data: dict[str, Any] = tomllib.load(f)
    except FileNotFoundError:
        raise InputError(p, None, "a TOML parameters file (file not found)") from None
    except IsADirectoryError:
        raise InputError(p, None, "a TOML parameters file, found a folder") from None
    except OSError as e:
        raise InputError(p, None, f"a readable TOML parameters file ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise InputError(p, None, f"valid TOML ({e})") from None
    for k, v in data.items():
        if k not in _TABLES:
            raise InputError(p, k, f"unknown table; expected [{'] or ['.join(_TABLES)}]")
        if not isinstance(v, dict):
            raise InputError(p, k, f"expected a table [{k}], got {v!r}")
    planner = from_table(PlannerParams, data.get("planner", {}), p, "planner")
    observer = from_table(ObserverParams, data.get("observer", {}), p, "observer")
    return RunParams(planner, observer, str(p.resolve()))
