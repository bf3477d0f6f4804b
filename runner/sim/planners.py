"""Which planner drives a run: a built-in by its name, any other by `MODULE:CALLABLE`.

A `PlannerSpec` is what a batch job carries (picklable): the row's label (runs.csv `variant`),
the factory (empty for a built-in, whose label is its name) and the factory's parameters (a
suite's `[[planners]] params = {...}`, as JSON text). Worker processes call `load_planner`,
which imports the factory there, calls it with the parameters mapping and checks that the
result has `plan` (and, optionally, `reset`). Every failure is a `PlannerError` that names the
planner; the worker turns it into an error row and the batch goes on.

Built-ins (planner.names): the paper's variants (planner.variants) and the peers (planner.peers).
They take `PlannerParams` (a `--params` file's [planner] table, runner.sim.params_file); closed-loop
runs bound the graph search by expansions, not by wall clock (CLOSED_LOOP_MAX_EXPANSIONS).
"""

from __future__ import annotations

import importlib
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from planner.names import BUILTIN_PLANNERS, SUMO_VARIANT

__all__ = [
    "CLOSED_LOOP_MAX_EXPANSIONS",
    "PlannerError",
    "PlannerSpec",
    "closed_loop_params",
    "is_factory_spec",
    "load_planner",
    "planner_variants",
]

# Closed-loop runs bound the search by expansions, not by wall clock: a wall-clock deadline makes
# the result depend on the machine load (same seed, different trajectory), which breaks the
# project's determinism rule. The budget is far above what the proposed variant needs (bench:
# mean ~600, max ~6400 expansions) and caps pathological passive searches. Runtime is still
# measured per cycle; `realtime=True` restores the planner's own wall-clock deadline.
CLOSED_LOOP_MAX_EXPANSIONS = 20000

# MODULE:CALLABLE, dotted names on both sides (a callable may be a class attribute: mod:Cls.make)
_SPEC_RE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")


class PlannerError(ValueError):
    """A planner that cannot be had or misbehaves; the message names it. A ValueError: an
    unknown or unavailable variant is a bad argument of run_scenario."""


@dataclass(frozen=True)
class PlannerSpec:
    """label: runs.csv `variant`; factory: "" (a built-in named `label`) or "MODULE:CALLABLE";
    params_json: the factory's parameters as a JSON object ("" = none)."""

    label: str
    factory: str = ""
    params_json: str = ""

    @property
    def params(self) -> dict[str, Any]:
        return dict(json.loads(self.params_json)) if self.params_json else {}

    def describe(self) -> str:
        return f"{self.label!r}" + (f" ({self.factory})" if self.factory and self.factory != self.label else "")

    @staticmethod
    def of(label: str, factory: str = "", params: Mapping[str, Any] | None = None) -> PlannerSpec:
        return PlannerSpec(str(label), str(factory), json.dumps(dict(params), sort_keys=True) if params else "")


def is_factory_spec(text: str) -> bool:
    """True if `text` has the form MODULE:CALLABLE."""
    return bool(_SPEC_RE.match(text.strip()))


def planner_variants() -> tuple[str, ...]:
    """The built-in planners' names (planner.names)."""
    return BUILTIN_PLANNERS


def closed_loop_params(params: Any | None = None, realtime: bool = False) -> Any:
    """PlannerParams for a closed-loop run: `params` (default PlannerParams()) without the
    wall-clock deadline and with a deterministic expansion budget, its own max_expansions if it
    sets one (> 0), else CLOSED_LOOP_MAX_EXPANSIONS; unchanged if `realtime`."""
    from planner.params import PlannerParams

    p = PlannerParams() if params is None else params
    if realtime:
        return p
    return replace(p, deadline_ms=math.inf, max_expansions=p.max_expansions or CLOSED_LOOP_MAX_EXPANSIONS)


def load_planner(spec: str | PlannerSpec, realtime: bool = False, params: Any | None = None) -> Any:
    """The planner of `spec`: a built-in name, a "MODULE:CALLABLE" string or a PlannerSpec.

    Built-ins get `params` (PlannerParams, default the defaults) with the closed-loop budget
    (`closed_loop_params`); a factory gets its spec's parameters mapping. Raises PlannerError
    naming the planner (an unknown name, an import error, a factory that raises or returns
    something without `plan`)."""
    if isinstance(spec, str):
        spec = PlannerSpec(spec, spec if is_factory_spec(spec) else "")
    if not spec.factory:
        if spec.label == SUMO_VARIANT or spec.label not in BUILTIN_PLANNERS:
            raise PlannerError(
                f"unknown planner variant {spec.label!r}; valid: {', '.join(BUILTIN_PLANNERS)}, "
                f"{SUMO_VARIANT} (SUMO's driver), or MODULE:CALLABLE"
            )
        from planner.variants import make_planner

        try:
            return make_planner(spec.label, closed_loop_params(params, realtime))
        except ImportError as e:  # an optional peer's package (frenetix) missing
            raise PlannerError(f"planner {spec.describe()}: {e}") from e
    factory = _import_factory(spec)
    try:
        planner = factory(spec.params)
    except Exception as e:
        raise PlannerError(f"planner {spec.describe()}: the factory raised {type(e).__name__}: {e}") from e
    if not callable(getattr(planner, "plan", None)):
        raise PlannerError(
            f"planner {spec.describe()}: the factory returned {type(planner).__name__}, which has no plan()"
        )
    return planner


def _import_factory(spec: PlannerSpec) -> Any:
    if not is_factory_spec(spec.factory):
        raise PlannerError(f"planner {spec.describe()}: expected MODULE:CALLABLE, got {spec.factory!r}")
    module_name, attr = spec.factory.split(":")
    try:
        obj: Any = importlib.import_module(module_name)
    except Exception as e:  # ImportError, or whatever the module raises on import
        raise PlannerError(f"planner {spec.describe()}: cannot import {module_name}: {type(e).__name__}: {e}") from e
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise PlannerError(f"planner {spec.describe()}: {module_name} has no attribute {attr!r}")
        obj = getattr(obj, part)
    if not callable(obj):
        raise PlannerError(f"planner {spec.describe()}: {spec.factory} is not callable")
    return obj
