"""Suites: which scenarios, seeds, traffic levels and variants a batch runs.

A suite file (format 1, every key: docs/formats.md, "Suite file") lives in
`sumo_scenarios/suites/*.toml` (any path works). Each entry expands to one `RunSpec` per
(traffic scale, seed), in the order written; its `run_name` is the scenario name, suffixed
`@x<scale>` when the scale is not 1: the `scenario` column of runs.csv, unique per run together
with the seed. `expand` crosses the runs with the variants (variants innermost). Every
referenced manifest is validated when the suite loads; unknown keys, bad values, missing
folders, invalid manifests and duplicate runs are `InputError`s naming the suite file and the
key (e.g. `scenarios[3].path`, `planners[0].factory`). A `[[planners]]` factory is imported
only by the workers (an import error there is an error row naming the planner).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from planner.names import BUILTIN_PLANNERS, PAPER_VARIANTS, SUMO_VARIANT
from sumo_scenarios.errors import InputError
from sumo_scenarios.files import regular_file_problem, resolve
from sumo_scenarios.limits import MAX_SEED, MAX_TRAFFIC_SCALE, MAX_VEHICLES_PER_HOUR
from sumo_scenarios.manifest import (
    FORMAT,
    MANIFEST_NAME,
    NAME_RE,
    Problem,
    Scenario,
    check_manifest,
    load_manifest,
    read_toml,
    type_name,
)

VARIANTS = (*PAPER_VARIANTS, SUMO_VARIANT)  # a suite's default
KNOWN_VARIANTS = (*BUILTIN_PLANNERS, SUMO_VARIANT)  # every name a suite may list
PACKAGE_DIR = Path(__file__).resolve().parent

_TOP_KEYS = ("format", "name", "description", "variants", "seeds", "traffic_scales", "params", "scenarios",
             "planners")
_ENTRY_KEYS = ("path", "seeds", "traffic_scales")
_PLANNER_KEYS = ("name", "factory", "params")
_FACTORY_RE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")


@dataclass(frozen=True)
class RunSpec:
    """One (scenario, seed, traffic scale); a batch crosses it with variants.

    scenario_path is the scenario's manifest file (absolute); load it with `load_run`.
    """

    scenario_path: Path
    scenario_name: str
    run_name: str
    category: str
    seed: int
    traffic_scale: float


@dataclass(frozen=True)
class SuitePlanner:
    """A [[planners]] entry: runs.csv label, MODULE:CALLABLE, the factory's params as JSON."""

    name: str
    factory: str
    params_json: str = ""


@dataclass(frozen=True)
class Suite:
    name: str
    variants: tuple[str, ...]
    runs: tuple[RunSpec, ...]
    path: Path
    description: str = ""
    planners: tuple[SuitePlanner, ...] = ()
    params_file: Path | None = None  # `params`, resolved


@dataclass(frozen=True)
class SuiteReport:
    """Result of `check_suite`: the suite (None if invalid), every problem of the suite file and of
    the manifests it references (each manifest's problems follow the suite line naming it), and the
    manifest files referenced."""

    suite: Suite | None
    problems: tuple[Problem, ...]
    manifests: tuple[Path, ...]


def default_suite_path() -> Path:
    return PACKAGE_DIR / "suites" / "default.toml"


def run_name(scenario_name: str, traffic_scale: float) -> str:
    """`name`, or `name@x<scale>` when the scale is not 1 (the runs.csv `scenario` column)."""
    return scenario_name if traffic_scale == 1.0 else f"{scenario_name}@x{traffic_scale:g}"


def scenario_with(scenario: Scenario, seed: int, traffic_scale: float = 1.0) -> Scenario:
    """The scenario with another seed and its background demand multiplied by `traffic_scale`.

    `[traffic].vehicles_per_hour` is multiplied here; `Scenario.traffic_scale` accumulates the
    factor so the runner can scale the routes file's demand (SUMO `--scale`).
    """
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise InputError(None, "seed", f"expected an integer in 0..{MAX_SEED}, got {seed!r}")
    why = scale_problem(scenario, traffic_scale)
    if why is not None:
        raise InputError(None, "traffic_scale", why)
    traffic = scenario.traffic
    if traffic is not None and traffic_scale != 1.0:
        traffic = dataclasses.replace(traffic, vehicles_per_hour=traffic.vehicles_per_hour * traffic_scale)
    return dataclasses.replace(scenario, seed=seed, traffic=traffic,
                               traffic_scale=scenario.traffic_scale * float(traffic_scale))


def scale_problem(scenario: Scenario | None, traffic_scale: object) -> str | None:
    """Why `traffic_scale` cannot scale `scenario`'s demand (None: it can). Without a scenario
    only the factor itself is checked."""
    if not (isinstance(traffic_scale, int | float) and not isinstance(traffic_scale, bool)
            and math.isfinite(traffic_scale) and 0 < traffic_scale <= MAX_TRAFFIC_SCALE):
        return (f"expected a factor > 0 and <= {MAX_TRAFFIC_SCALE:g} (ten times the scenario's demand), "
                f"got {traffic_scale!r}")
    if scenario is not None and scenario.traffic is not None:
        vph = scenario.traffic.vehicles_per_hour * scenario.traffic_scale * float(traffic_scale)
        if vph > MAX_VEHICLES_PER_HOUR:
            return (f"{traffic_scale:g} x [traffic].vehicles_per_hour {scenario.traffic.vehicles_per_hour:g} "
                    f"is {vph:g} vehicles/h; expected at most {MAX_VEHICLES_PER_HOUR:g} (about five motorway "
                    "lanes at capacity)")
    return None


def load_run(run: RunSpec) -> Scenario:
    """The validated scenario of a run, with the run's seed and traffic scale applied."""
    return scenario_with(load_manifest(run.scenario_path), run.seed, run.traffic_scale)


def expand(suite: Suite, variants: Sequence[str] | None = None) -> list[tuple[RunSpec, str]]:
    """(run, variant) pairs: runs in suite order, variants innermost. `variants` overrides the
    suite's list; unknown or repeated names raise InputError(None, "variants", ...)."""
    chosen = tuple(suite.variants if variants is None else variants)
    check_variants(chosen, file=None, key="variants")
    return [(run, v) for run in suite.runs for v in chosen]


def check_variants(variants: Sequence[str], file: str | Path | None, key: str) -> None:
    if not variants:
        raise InputError(file, key, f"expected at least one variant of: {', '.join(KNOWN_VARIANTS)}")
    seen: set[str] = set()
    for v in variants:
        if v not in KNOWN_VARIANTS:
            raise InputError(file, key, f"unknown variant {v!r}; expected one of: {', '.join(KNOWN_VARIANTS)}")
        if v in seen:
            raise InputError(file, key, f"variant {v!r} listed twice")
        seen.add(v)


def parse_variants(text: str | None) -> tuple[str, ...] | None:
    """`--variants a,b` -> ("a", "b") (validated); None stays None (use the suite's)."""
    if text is None:
        return None
    names = tuple(v.strip() for v in text.split(",") if v.strip())
    check_variants(names, file=None, key="--variants")
    return names


def check_suite(path: str | Path) -> SuiteReport:
    """Validate a suite file and every manifest it references; never raises for bad input."""
    file = Path(path)
    data, err = read_toml(file)
    if data is None:
        return SuiteReport(None, (err,) if err else (), ())
    problems: list[Problem] = []

    def add(key: str, message: str) -> None:
        problems.append(Problem(str(file), key, message))

    name, description, variants = _check_top(file, data, add)
    default_seeds = _seeds(data, "seeds", add) if "seeds" in data else None
    default_scales = _scales(data, "traffic_scales", add) if "traffic_scales" in data else (1.0,)
    entries = _scenario_entries(data, add)
    runs, manifests = _check_entries(file, data, entries, default_seeds, default_scales, add, problems)
    planners = _planners(data, variants, add)
    params_file = _params_file(file, data, add)
    suite = None
    if not problems:
        suite = Suite(str(name), variants, tuple(runs), file.resolve(), description, planners, params_file)
    return SuiteReport(suite, tuple(problems), tuple(manifests))


def _check_top(file: Path, data: dict[str, Any], add: Any) -> tuple[Any, str, tuple[str, ...]]:
    """The suite's own keys: (name, description, variants); problems go to `add`."""
    for k in data:
        if k not in _TOP_KEYS:
            add(k, f"unknown key; expected one of: {', '.join(_TOP_KEYS)}")
    fmt = data.get("format")
    if fmt is None:
        add("format", f"missing required key; expected format = {FORMAT}")
    elif isinstance(fmt, bool) or not isinstance(fmt, int):
        add("format", f"expected an integer, got {type_name(fmt)} {fmt!r}")
    elif fmt != FORMAT:
        add("format", f"unsupported format {fmt}; expected format = {FORMAT}")
    name = data.get("name", file.name.removesuffix(".toml"))
    if not isinstance(name, str) or not NAME_RE.match(name):
        add("name", f"expected letters, digits, '_', '.', '-', got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        add("description", f"expected a string, got {type_name(description)}")
        description = ""
    variants: tuple[str, ...] = VARIANTS
    if "variants" in data:
        v = data["variants"]
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            add("variants", f"expected an array of variant names, got {type_name(v)}")
        else:
            try:
                check_variants(v, file, "variants")
                variants = tuple(v)
            except InputError as e:
                add("variants", e.expected)
    return name, description, variants


def _scenario_entries(data: dict[str, Any], add: Any) -> list[Any]:
    """The [[scenarios]] tables, [] where the key is missing or malformed (reported to `add`)."""
    entries = data.get("scenarios")
    if entries is None:
        add("scenarios", "missing required key; expected at least one [[scenarios]] table")
        return []
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        add("scenarios", "expected an array of tables [[scenarios]] with `path = ...`")
        return []
    if not entries:
        add("scenarios", "expected at least one [[scenarios]] table")
    return entries


def _check_entries(
    file: Path,
    data: dict[str, Any],
    entries: list[Any],
    default_seeds: tuple[int, ...] | None,
    default_scales: tuple[float, ...] | None,
    add: Any,
    problems: list[Problem],
) -> tuple[list[RunSpec], list[Path]]:
    """The runs of the [[scenarios]] entries and the manifests they name; each manifest is checked
    once, its problems appended to `problems` after the entry's own."""
    runs: list[RunSpec] = []
    manifests: list[Path] = []
    checked: dict[Path, tuple[Scenario | None, list[Problem]]] = {}
    seen_runs: dict[tuple[str, int], str] = {}
    name_folder: dict[str, Path] = {}
    for i, entry in enumerate(entries):
        pre = f"scenarios[{i}]"
        for k in entry:
            if k not in _ENTRY_KEYS:
                add(f"{pre}.{k}", f"unknown key; expected one of: {', '.join(_ENTRY_KEYS)}")
        manifest = _entry_manifest(file, entry, pre, add)
        # () = not given anywhere: the manifest's seed; None = given but invalid (already reported)
        seeds: tuple[int, ...] | None = ()
        if "seeds" in entry:
            seeds = _seeds(entry, "seeds", add, pre)
        elif "seeds" in data:
            seeds = default_seeds
        scales = _scales(entry, "traffic_scales", add, pre) if "traffic_scales" in entry else default_scales
        if manifest is None:
            continue
        manifests.append(manifest)
        if manifest not in checked:
            checked[manifest] = check_manifest(manifest)
            scenario, mprobs = checked[manifest]
            if mprobs:
                add(f"{pre}.path", f"invalid scenario {entry['path']}: {len(mprobs)} problem(s), first: "
                    f"{mprobs[0].describe()}")
                problems.extend(mprobs)
        scenario, _ = checked[manifest]
        if scenario is None or seeds is None or scales is None:
            continue
        runs += _entry_runs(manifest, scenario, seeds, scales, pre, seen_runs, name_folder, add)
    return runs, manifests


def _entry_runs(
    manifest: Path,
    scenario: Scenario,
    seeds: tuple[int, ...],
    scales: tuple[float, ...],
    pre: str,
    seen_runs: dict[tuple[str, int], str],
    name_folder: dict[str, Path],
    add: Any,
) -> list[RunSpec]:
    """One valid entry's runs (scales x seeds), none where its scenario's name is taken, its scales
    do not fit it or (per run) the run is listed already; `seen_runs` and `name_folder` collect
    what the entries so far have used."""
    out: list[RunSpec] = []
    other = name_folder.setdefault(scenario.name, scenario.folder)
    if other != scenario.folder:
        add(f"{pre}.path", f"scenario name {scenario.name!r} is also used by {other}; "
            "names must be unique")
        return []
    if scenario.traffic is None and scenario.routes is None and any(s != 1.0 for s in scales):
        add(f"{pre}.traffic_scales", "scales other than 1.0 need background traffic, but the manifest "
            "has neither [traffic] nor routes")
        return []
    too_much = next(((s, w) for s in scales if (w := scale_problem(scenario, s)) is not None), None)
    if too_much is not None:
        add(f"{pre}.traffic_scales", too_much[1])
        return []
    for scale in scales:
        for seed in seeds or (scenario.seed,):
            rn = run_name(scenario.name, scale)
            if (rn, seed) in seen_runs:
                add(pre, f"run {rn} seed {seed} is already listed by {seen_runs[(rn, seed)]}")
                continue
            seen_runs[(rn, seed)] = pre
            out.append(RunSpec(manifest, scenario.name, rn, scenario.category, seed, scale))
    return out


def _planners(data: dict[str, Any], variants: Sequence[str], add: Any) -> tuple[SuitePlanner, ...]:
    """The [[planners]] entries (module docstring); problems go to `add`."""
    entries = data.get("planners", [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        add("planners", "expected an array of tables [[planners]] with name and factory")
        return ()
    out: list[SuitePlanner] = []
    taken = set(KNOWN_VARIANTS)
    for i, e in enumerate(entries):
        pre = f"planners[{i}]"
        for k in e:
            if k not in _PLANNER_KEYS:
                add(f"{pre}.{k}", f"unknown key; expected one of: {', '.join(_PLANNER_KEYS)}")
        name, factory, params = e.get("name"), e.get("factory"), e.get("params", {})
        if not isinstance(name, str) or not NAME_RE.match(name):
            add(f"{pre}.name", f"expected a name of letters, digits, '_', '.', '-', got {name!r}")
            continue
        if name in taken:
            what = "a built-in planner's name" if name in KNOWN_VARIANTS else "listed twice"
            add(f"{pre}.name", f"{name!r} is {what}; expected a name of its own (the runs.csv variant)")
            continue
        taken.add(name)
        if not isinstance(factory, str) or not _FACTORY_RE.match(factory):
            add(f"{pre}.factory", f"expected MODULE:CALLABLE (e.g. \"mypkg.planner:make\"), got {factory!r}")
            continue
        if not isinstance(params, dict):
            add(f"{pre}.params", f"expected a table of the factory's parameters, got {type_name(params)} {params!r}")
            continue
        out.append(SuitePlanner(name, factory, json.dumps(params, sort_keys=True) if params else ""))
    return tuple(out)


def _params_file(file: Path, data: dict[str, Any], add: Any) -> Path | None:
    if "params" not in data:
        return None
    v = data["params"]
    if not isinstance(v, str) or not v.strip():
        add("params", f"expected a parameters file (string) relative to the suite, got {type_name(v)} {v!r}")
        return None
    p = (resolve(file)[0].parent / v).resolve()
    if not p.is_file():
        add("params", f"parameters file not found: {v} (looked for {p})")
        return None
    return p


def _entry_manifest(suite_file: Path, entry: dict[str, Any], pre: str, add: Any) -> Path | None:
    if "path" not in entry:
        add(f"{pre}.path", "missing required key; expected a scenario folder relative to the suite file")
        return None
    v = entry["path"]
    if not isinstance(v, str) or not v.strip():
        add(f"{pre}.path", f"expected a scenario folder (string), got {type_name(v)} {v!r}")
        return None
    p, why = resolve(resolve(suite_file)[0].parent / v)
    if why is not None:
        add(f"{pre}.path", f"{v}: {why}")
        return None
    if p.is_dir():
        p = p / MANIFEST_NAME
        if not p.is_file():
            add(f"{pre}.path", f"no {MANIFEST_NAME} in {v} ({p.parent})")
            return None
    elif not p.exists():
        add(f"{pre}.path", f"scenario folder not found: {v} (looked for {p})")
        return None
    elif (why := regular_file_problem(p)) is not None:
        add(f"{pre}.path", f"expected a scenario folder or its {MANIFEST_NAME}: {why}: {v} ({p})")
        return None
    return p


def _seeds(table: dict[str, Any], key: str, add: Any, pre: str = "") -> tuple[int, ...] | None:
    k = f"{pre}.{key}" if pre else key
    v = table[key]
    if not isinstance(v, list) or not v:
        add(k, f"expected a non-empty array of integer seeds, got {type_name(v)} {v!r}")
        return None
    for j, s in enumerate(v):
        if isinstance(s, bool) or not isinstance(s, int) or not 0 <= s <= MAX_SEED:
            add(f"{k}[{j}]", f"expected an integer seed in 0..{MAX_SEED}, got {s!r}")
            return None
    if len(set(v)) != len(v):
        add(k, f"expected distinct seeds, got {v}")
        return None
    return tuple(v)


def _scales(table: dict[str, Any], key: str, add: Any, pre: str = "") -> tuple[float, ...] | None:
    k = f"{pre}.{key}" if pre else key
    v = table[key]
    if not isinstance(v, list) or not v:
        add(k, f"expected a non-empty array of positive factors, got {type_name(v)} {v!r}")
        return None
    for j, s in enumerate(v):
        why = scale_problem(None, s)
        if why is not None:
            add(f"{k}[{j}]", why)
            return None
    out = tuple(float(s) for s in v)
    if len(set(out)) != len(out):
        add(k, f"expected distinct factors, got {v}")
        return None
    return out


def validate_suite(path: str | Path) -> list[Problem]:
    """Every problem of the suite and of the manifests it references."""
    return list(check_suite(path).problems)


def load_suite(path: str | Path | None = None) -> Suite:
    """Load a suite (default: `default_suite_path()`); raise InputError on the first problem."""
    report = check_suite(default_suite_path() if path is None else path)
    if report.problems:
        raise report.problems[0].to_error()
    if report.suite is None:  # unreachable: no problems means a suite was built
        raise InputError(str(path), None, "suite could not be read")
    return report.suite


def find_scenario(name_or_path: str | Path, roots: Sequence[Path] | None = None) -> Path:
    """The manifest file of a scenario given as a folder, a scenario.toml, or a scenario name.

    Names are looked up in every scenario.toml under `roots` (default: the sumo_scenarios
    package folder). Raises InputError(None, "scenario", ...) when nothing or more than one matches.
    """
    p = Path(name_or_path)
    if p.is_dir():
        if (p / MANIFEST_NAME).is_file():
            return (p / MANIFEST_NAME).resolve()
        raise InputError(p, "scenario", f"folder has no {MANIFEST_NAME}; expected a scenario folder")
    if p.is_file():
        return p.resolve()
    name = str(name_or_path)
    search = [PACKAGE_DIR] if roots is None else list(roots)
    hits: list[Path] = []
    known: list[str] = []
    for root in search:
        for f in sorted(Path(root).rglob(MANIFEST_NAME)):
            data, _ = read_toml(f)
            n = data.get("name") if data else None
            if isinstance(n, str):
                known.append(n)
                if n == name:
                    hits.append(f.resolve())
    if len(hits) == 1:
        return hits[0]
    if hits:
        raise InputError(None, "scenario", f"name {name!r} is used by several manifests: "
                         + ", ".join(str(h) for h in hits))
    roots_txt = ", ".join(str(r) for r in search)
    names = ", ".join(sorted(set(known))[:20]) or "none"
    raise InputError(None, "scenario", f"{name!r} is neither a scenario folder, a {MANIFEST_NAME}, nor a "
                     f"scenario name under {roots_txt} (known names: {names})")
