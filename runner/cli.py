"""The `gbmp` console script: argument parsing and dispatch only.

Each subcommand lives in the module that owns it and has the signature `cmd_x(args) -> int`.
Bad input raises `InputError`; it becomes one line on stderr and exit code 2 here.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from importlib import import_module

from runner.args import DEFAULT_TIMEOUT_S, OneLineParser, number
from sumo_scenarios.errors import InputError

PARAMS_HELP = "TOML file of [planner] and [observer] parameters (runner/sim/params_file.py)"
TIMEOUT_HELP = f"wall-clock limit per run, seconds (default {DEFAULT_TIMEOUT_S:g}); a run over it is killed"


def _lazy(target: str) -> Callable[[argparse.Namespace], int]:
    """Import the command's module only when it runs, so `gbmp --help` stays fast."""
    module, func = target.split(":")

    def run(args: argparse.Namespace) -> int:
        return int(getattr(import_module(module), func)(args) or 0)

    return run


def build_parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="gbmp", description="Graph-based motion planning in SUMO co-simulation")
    sub = p.add_subparsers(dest="command", required=True)
    _add_run(sub)
    _add_batch(sub)
    _add_report(sub)
    _add_replay(sub)
    _add_bench(sub)
    _add_scenarios(sub)
    return p


def _add_run(sub: argparse._SubParsersAction) -> None:
    """`gbmp run`: one scenario in closed loop."""
    run = sub.add_parser("run", help="run one scenario in closed loop")
    run.add_argument("scenario", help="scenario folder, its scenario.toml, or a scenario name")
    run.add_argument("--variant", default=None, help="a built-in planner or sumo (default proposed)")
    run.add_argument(
        "--planner", action="append", default=None, metavar="MODULE:CALLABLE",
        help="your planner (planner.api): the callable, given a parameters mapping, returns it",
    )
    run.add_argument("--label", action="append", default=None, help="runs.csv variant of --planner (default: the spec)")
    run.add_argument("--params", default=None, metavar="FILE", help=PARAMS_HELP)
    run.add_argument("--seed", type=number("--seed"), default=None, help="default: the manifest's seed")
    run.add_argument("--gui", action="store_true", help="run sumo-gui instead of libsumo")
    run.add_argument("--out", default=None, help="output folder (default results/run-<timestamp>)")
    run.add_argument(
        "--planning-period",
        type=number("--planning-period"),
        default=0.1,
        help="seconds between planning cycles",
    )
    run.add_argument("--timeout", type=number("--timeout"), default=None, help=TIMEOUT_HELP)
    run.add_argument(
        "--traffic-scale",
        type=number("--traffic-scale"),
        default=1.0,
        help="demand factor as in suites (traffic_scales); the run is named <scenario>@x<scale> as "
        "in a suite's runs.csv (default 1)",
    )
    run.set_defaults(func=_lazy("runner.batch.commands:cmd_run"))


def _add_batch(sub: argparse._SubParsersAction) -> None:
    """`gbmp batch`: a suite of scenarios x seeds x variants."""
    batch = sub.add_parser("batch", help="run a suite of scenarios x seeds x variants")
    batch.add_argument("suite", nargs="?", default=None, help="suite file (default: the default suite)")
    batch.add_argument(
        "--variants", default=None,
        help="comma-separated variant names (built-ins, sumo, the suite's [[planners]]); default: the suite's",
    )
    batch.add_argument(
        "--planner", action="append", default=None, metavar="MODULE:CALLABLE",
        help="also run this planner (repeatable); without --variants: these planners and sumo",
    )
    batch.add_argument("--label", action="append", default=None, help="runs.csv variant of each --planner, in order")
    batch.add_argument("--params", default=None, metavar="FILE", help=PARAMS_HELP + "; default: the suite's params")
    batch.add_argument("--workers", type=number("--workers"), default=None, help="default: the CPU count")
    batch.add_argument("--backend", choices=("local", "ray"), default="local")
    batch.add_argument("--out", default=None)
    batch.add_argument(
        "--resume",
        action="store_true",
        help="continue OUT (default: the newest results/<suite>-*): runs with a result (ok, collision) "
        "in OUT/runs.csv are skipped; runs of the suite whose row is error or timeout (an exception, a "
        "killed worker, the wall-clock limit) are run again and their row is replaced; missing runs "
        "are run. runs.csv keeps one row per run",
    )
    batch.add_argument("--timeout", type=number("--timeout"), default=None, help=TIMEOUT_HELP)
    batch.add_argument(
        "--limit", type=number("--limit"), default=None, help="only the first N runs of the suite"
    )
    batch.set_defaults(func=_lazy("runner.batch.commands:cmd_batch"))


def _add_report(sub: argparse._SubParsersAction) -> None:
    """`gbmp report`: tables and plots of a run folder."""
    report = sub.add_parser("report", help="tables and plots of a batch run folder")
    report.add_argument("run_dir")
    report.set_defaults(func=_lazy("runner.eval.commands:cmd_report"))


def _add_replay(sub: argparse._SubParsersAction) -> None:
    """`gbmp replay`: one trace animated."""
    rp = sub.add_parser("replay", help="animate one run's trace (GIF or MP4) with the road drawn")
    rp.add_argument("trace", help="a steps/<scenario>__<seed>__<variant>.parquet (or .csv) trace")
    rp.add_argument("-o", "--out", required=True, help="FILE.gif (Pillow) or FILE.mp4 (imageio-ffmpeg)")
    rp.add_argument("--fps", type=float, default=5.0, help="frames per simulated second, real-time playback")
    rp.add_argument("--follow", action="store_true", help="a view that follows the ego (default: whole path)")
    rp.add_argument("--net", default=None, help="the SUMO network if the trace names none (older CSV)")
    rp.set_defaults(func=_lazy("runner.eval.replay:cmd_replay"))


def _add_bench(sub: argparse._SubParsersAction) -> None:
    """`gbmp bench`: the planner-only benchmark."""
    bench = sub.add_parser("bench", help="planner-only benchmark on recorded planning problems")
    bench.add_argument("--variants", default=None, help="comma-separated (default: all planner variants)")
    bench.add_argument("--problems", default=None, help="problem file (default: the committed set)")
    bench.add_argument("--limit", type=number("--limit"), default=None)
    bench.add_argument("--csv", default=None, help="also write per-problem figures to this CSV")
    bench.add_argument("--params", default=None, metavar="FILE", help=PARAMS_HELP)
    bench.add_argument(
        "--deadline-ms",
        type=number("--deadline-ms"),
        default=None,
        help="search deadline per problem (default: 10000 ms)",
    )
    bench.set_defaults(func=_lazy("runner.bench.bench:cmd_bench"))


def _add_scenarios(sub: argparse._SubParsersAction) -> None:
    """`gbmp scenarios list|validate|new|import-osm`."""
    sc = sub.add_parser("scenarios", help="list, validate, author and import scenarios")
    scs = sc.add_subparsers(dest="scenarios_command", required=True)
    ls = scs.add_parser("list", help="list the scenarios of a suite")
    ls.add_argument("suite", nargs="?", default=None)
    ls.set_defaults(func=_lazy("sumo_scenarios.commands:cmd_list"))
    val = scs.add_parser("validate", help="validate scenario manifests or suites")
    val.add_argument("paths", nargs="+")
    val.set_defaults(func=_lazy("sumo_scenarios.commands:cmd_validate"))
    new = scs.add_parser("new", help="write a manifest template for a network")
    new.add_argument("dir")
    new.add_argument("--net", required=True)
    new.add_argument("--from", dest="from_edge", default=None)
    new.add_argument("--to", dest="to_edge", default=None)
    new.add_argument("--category", default="lane_change")
    new.set_defaults(func=_lazy("sumo_scenarios.authoring:cmd_new"))
    osm = scs.add_parser("import-osm", help="convert an OSM file into a SUMO network for car scenarios")
    osm.add_argument("file")
    osm.add_argument("-o", "--out", required=True)
    osm.set_defaults(func=_lazy("sumo_scenarios.osm:cmd_import_osm"))


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as e:  # --help (0) and usage errors (2, one line printed): a return code here
        return e.code if isinstance(e.code, int) else 2
    try:
        return args.func(args)
    except InputError as e:
        print(f"error: {e.describe()}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
