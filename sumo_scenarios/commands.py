"""`gbmp scenarios validate` and `gbmp scenarios list`.

validate: each argument is a scenario.toml, a scenario folder, a suite file (a .toml with
[[scenarios]]) or a folder searched recursively for scenario.toml. Prints one `file: key: message`
line per problem and a final count; returns 2 if anything is invalid, else 0 (`ok: N manifests`).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from pathlib import Path

from sumo_scenarios.files import regular_file_problem, resolve
from sumo_scenarios.manifest import MANIFEST_NAME, Problem, load_manifest, read_toml, validate_manifest
from sumo_scenarios.network import load_network, route_length_m
from sumo_scenarios.suite import RunSpec, Suite, check_suite, load_suite


def _targets(paths: Iterable[str]) -> tuple[list[Path], list[Path], list[Problem]]:
    """Sort the arguments into manifest files and suite files; unusable arguments become problems."""
    manifests: list[Path] = []
    suites: list[Path] = []
    problems: list[Problem] = []
    for arg in paths:
        p = Path(arg)
        if p.is_dir():
            if (p / MANIFEST_NAME).is_file():
                manifests.append(p / MANIFEST_NAME)
                continue
            found = sorted(f for f in p.rglob(MANIFEST_NAME) if f.is_file())
            if not found:
                problems.append(Problem(str(p), "", f"no {MANIFEST_NAME} found in this folder or below"))
            manifests.extend(found)
        elif p.is_file():
            if p.name != MANIFEST_NAME and p.suffix == ".toml":
                data, _ = read_toml(p)
                if data is not None and "scenarios" in data:
                    suites.append(p)
                    continue
            manifests.append(p)
        else:
            why = regular_file_problem(p)
            why = "not found" if why == "file not found" else why
            problems.append(Problem(str(p), "", f"{why}; expected a scenario.toml, a scenario folder, "
                                    "a suite file or a folder of scenarios"))
    return manifests, suites, problems


def _same_key(p: Problem) -> tuple[Path, str, str]:
    return resolve(p.file)[0], p.key, p.message


def cmd_validate(args: argparse.Namespace) -> int:
    manifests, suites, problems = _targets(args.paths)
    checked: set[Path] = set()
    invalid: set[Path] = set()
    for f in manifests:
        key = resolve(f)[0]
        if key in checked:
            continue
        checked.add(key)
        found = validate_manifest(f)
        if found:
            invalid.add(key)
        problems.extend(found)
    bad_suites = 0
    for f in suites:
        report = check_suite(f)
        if report.problems:
            bad_suites += 1
        for m in report.manifests:
            checked.add(resolve(m)[0])
        for p in report.problems:
            if p.file != str(f):
                invalid.add(resolve(p.file)[0])
            if _same_key(p) not in {_same_key(q) for q in problems}:
                problems.append(p)  # a manifest named directly and by a suite is reported once
    for p in problems:
        print(p.describe())
    n = len(checked)
    suites_txt = f", {len(suites)} suite(s)" if suites else ""
    if problems:
        print(f"{len(problems)} problem(s): {len(invalid)} of {n} manifest(s) invalid"
              + (f", {bad_suites} of {len(suites)} suite(s) invalid" if suites else ""))
        return 2
    print(f"ok: {n} manifests{suites_txt}")
    return 0


def _fmt_list(values: Iterable[float | int]) -> str:
    return ",".join(f"{v:g}" for v in values)


def _clip(text: str, width: int) -> str:
    return text if len(text) <= width else text[: width - 1] + "~"


def format_suite(suite: Suite) -> list[str]:
    """The lines `gbmp scenarios list` prints: one per base scenario, then totals per category."""
    groups: dict[Path, list[RunSpec]] = {}
    for run in suite.runs:
        groups.setdefault(run.scenario_path, []).append(run)
    nvar = len(suite.variants)
    lines = [f"suite {suite.name} ({suite.path}): {len(groups)} scenarios, {len(suite.runs)} runs "
             f"x {nvar} variants = {len(suite.runs) * nvar} runs",
             f"variants: {', '.join(suite.variants)}",
             "",
             f"{'scenario':<28} {'category':<13} {'seeds':<14} {'scales':<10} {'route_m':>8}  location"]
    per_cat: dict[str, list[int]] = {}
    for path, runs in groups.items():
        s = load_manifest(path)
        length = route_length_m(load_network(s.network), s.ego.route)
        seeds = sorted({r.seed for r in runs})
        scales = sorted({r.traffic_scale for r in runs})
        lines.append(f"{_clip(s.name, 28):<28} {s.category:<13} {_clip(_fmt_list(seeds), 14):<14} "
                     f"{_clip(_fmt_list(scales), 10):<10} {length:>8.1f}  {_clip(s.location or '-', 80)}")
        c = per_cat.setdefault(s.category, [0, 0])
        c[0] += 1
        c[1] += len(runs)
    lines += ["", f"{'category':<13} {'scenarios':>9} {'runs':>6} {'x variants':>10}"]
    for cat in sorted(per_cat):
        n_s, n_r = per_cat[cat]
        lines.append(f"{cat:<13} {n_s:>9} {n_r:>6} {n_r * nvar:>10}")
    lines.append(f"{'total':<13} {len(groups):>9} {len(suite.runs):>6} {len(suite.runs) * nvar:>10}")
    return lines


def cmd_list(args: argparse.Namespace) -> int:
    suite = load_suite(getattr(args, "suite", None))
    for line in format_suite(suite):
        print(line)
    return 0
