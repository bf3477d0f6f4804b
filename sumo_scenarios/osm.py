"""OpenStreetMap -> SUMO network for car scenarios (`gbmp scenarios import-osm FILE -o DIR`).

`import_osm` wraps `netconvert --osm-files` with options chosen for passenger-car planning
scenarios (typemap, passenger edges only, guessed roundabouts / ramps / signals, joined
junction clusters, street names kept) and writes `DIR/osm.net.xml.gz` plus `DIR/SOURCE.md`
recording the input and the exact command. `.osm.pbf` input is converted to OSM XML with
pyosmium first (optional dependency: `pip install osmium`).

Bad input (missing, empty, not XML / not OSM, truncated, no road a car may use) raises
`InputError` naming the file; netconvert's stderr is summarised into the message.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import re
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

from sumo_scenarios.errors import InputError

NET_NAME = "osm.net.xml.gz"
OSM_SUFFIXES = (".osm", ".osm.xml", ".osm.gz", ".osm.xml.gz", ".osm.pbf", ".pbf")
NETCONVERT_TIMEOUT_S = 600.0
CAR_FREE = "no road that passenger cars may use (is this a car-free area?)"

# Why each option: see sumo_scenarios/README.md ("Importing OpenStreetMap").
OSM_OPTIONS: tuple[str, ...] = (
    "--keep-edges.by-vclass",
    "passenger",  # the ego and the background traffic are cars
    "--remove-edges.isolated",  # small disconnected fragments make unreachable routes
    "--roundabouts.guess",  # OSM roundabouts without junction=roundabout
    "--ramps.guess",  # acceleration lanes at motorway on-ramps
    "--junctions.join",  # one junction per real intersection (dual carriageways)
    "--tls.guess-signals",  # traffic_signals nodes around a junction -> one TLS
    "--tls.discard-simple",
    "--tls.join",
    "--geometry.remove",  # fewer, longer edges (no effect on lane geometry)
    "--edges.join",
    "--no-turnarounds.except-deadend",  # no U-turns at intersections
    "--junctions.corner-detail",
    "5",
    "--output.street-names",
    "--output.original-names",
    "--proj.utm",
)


def sumo_home() -> Path:
    import sumo  # eclipse-sumo wheel

    return Path(sumo.SUMO_HOME)


def sumo_tool(name: str) -> Path:
    """A SUMO binary (`netconvert`, `sumo`) of the eclipse-sumo wheel, else the one on PATH."""
    exe = sumo_home() / "bin" / name
    if not exe.exists():
        found = shutil.which(name)
        if found is None:
            raise InputError(None, None, f"{name} not found (install eclipse-sumo)")
        return Path(found)
    return exe


def netconvert_binary() -> Path:
    return sumo_tool("netconvert")


def typemap() -> Path:
    return sumo_home() / "data" / "typemap" / "osmNetconvert.typ.xml"


def _is_pbf(path: Path) -> bool:
    return path.name.lower().endswith(".pbf")


def _check_input(path: Path) -> None:
    if not path.exists():
        raise InputError(path, None, "OSM file not found")
    if not path.is_file():
        raise InputError(path, None, "expected an OSM file (.osm, .osm.gz or .osm.pbf), found a folder")
    if path.stat().st_size == 0:
        raise InputError(path, None, "OSM file is empty")
    if _is_pbf(path):
        return
    opener = _open_maybe_gzip(path)
    try:
        with opener as fh:
            for _event, elem in ET.iterparse(fh, events=("start",)):
                if elem.tag != "osm":
                    raise InputError(
                        path, None, f"not an OSM XML file: root element is <{elem.tag}>, expected <osm>"
                    )
                break
    except ET.ParseError as e:
        raise InputError(path, None, f"not an OSM XML file (XML parse error: {e})") from None
    except (OSError, EOFError) as e:
        raise InputError(path, None, f"cannot read OSM file: {e}") from None


def _open_maybe_gzip(path: Path):  # type: ignore[no-untyped-def]
    import gzip

    with open(path, "rb") as fh:
        magic = fh.read(2)
    return gzip.open(path, "rb") if magic == b"\x1f\x8b" else open(path, "rb")


def pbf_to_osm_xml(pbf: Path, out: Path) -> Path:
    """Convert an .osm.pbf to OSM XML with pyosmium (0.1-0.2 s for a city-district extract)."""
    try:
        import osmium
    except ImportError:
        raise InputError(
            pbf, None, "reading .osm.pbf needs pyosmium: `pip install osmium` (or convert to .osm XML first)"
        ) from None
    try:
        with osmium.SimpleWriter(str(out), overwrite=True) as writer:
            for obj in osmium.FileProcessor(str(pbf)):
                writer.add(obj)
    except Exception as e:  # libosmium raises RuntimeError for anything unreadable
        raise InputError(
            pbf, None, f"not a readable OSM PBF file: {str(e).strip() or type(e).__name__}"
        ) from None
    return out


def summarise_stderr(text: str, max_lines: int = 6) -> str:
    """Errors first, then a count of warnings; the harmless PROJ message is dropped."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    lines = [ln for ln in lines if "proj.db" not in ln.lower()]
    errors = [ln for ln in lines if ln.lower().startswith(("error", "fatal")) or "quitting" in ln.lower()]
    warnings = [ln for ln in lines if ln.lower().startswith("warning")]
    others = [ln for ln in lines if ln not in errors and ln not in warnings and not ln.startswith("Success")]
    parts = (errors or others)[:max_lines]
    summary = "; ".join(parts)
    if warnings:
        summary += f"{' ' if summary else ''}({len(warnings)} warnings, first: {warnings[0]})"
    return summary or "no errors, no warnings"


def netconvert_command(osm_xml: Path, out_file: Path, extra: Sequence[str] = ()) -> list[str]:
    return [
        str(netconvert_binary()),
        "--osm-files",
        str(osm_xml),
        "--type-files",
        str(typemap()),
        *OSM_OPTIONS,
        *extra,
        "--output-file",
        str(out_file),
    ]


def _portable(cmd: Sequence[str], replacements: dict[str, str]) -> str:
    """The command with machine-specific paths replaced by $SUMO_HOME / file names."""
    out = []
    for tok in cmd:
        for src, dst in replacements.items():
            tok = tok.replace(src, dst)
        out.append(tok)
    return " ".join(out)


def passenger_edge_count(net_file: Path) -> int:
    from sumo_scenarios.network import load_network

    net = load_network(net_file, with_internal=False)
    return sum(1 for e in net.getEdges() if e.getFunction() != "internal" and e.allows("passenger"))


def import_osm(file: str | Path, out_dir: str | Path, extra_options: Sequence[str] = ()) -> Path:
    """Convert `file` (.osm / .osm.gz / .osm.pbf) into `out_dir/osm.net.xml.gz`; returns that path.

    Also writes `out_dir/SOURCE.md` with the input's size and sha256 and the netconvert command.
    """
    src = Path(file)
    _check_input(src)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(out, None, "output must be a folder")
    out.mkdir(parents=True, exist_ok=True)
    net_file = out / NET_NAME
    with tempfile.TemporaryDirectory(prefix="gbmp-osm-") as tmp:
        osm_xml = pbf_to_osm_xml(src, Path(tmp) / "input.osm") if _is_pbf(src) else src
        cmd = netconvert_command(osm_xml, net_file, extra_options)
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=NETCONVERT_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise InputError(src, None, f"netconvert took longer than {NETCONVERT_TIMEOUT_S:.0f} s") from None
        if proc.returncode != 0 or not net_file.exists():
            net_file.unlink(missing_ok=True)
            if "no edges loaded" in proc.stderr.lower():  # every way was filtered out
                raise InputError(src, None, CAR_FREE)
            raise InputError(
                src,
                None,
                f"netconvert could not build a network (exit {proc.returncode}): "
                f"{summarise_stderr(proc.stderr)}",
            )
    n_car = passenger_edge_count(net_file) if _has_edges(net_file) else 0
    if n_car == 0:
        net_file.unlink(missing_ok=True)
        raise InputError(src, None, CAR_FREE)
    portable = _portable(
        cmd,
        {
            str(sumo_home()): "$SUMO_HOME",
            str(osm_xml): _xml_name(src),
            str(net_file): NET_NAME,
        },
    )
    _write_source_md(out / "SOURCE.md", src, portable, n_car, summarise_stderr(proc.stderr))
    return net_file


def _xml_name(src: Path) -> str:
    """How SOURCE.md names the OSM XML netconvert read: the input itself, or its .pbf converted."""
    if not _is_pbf(src):
        return src.name
    stem = src.name[: -len(".pbf")]
    return stem if stem.endswith(".osm") else stem + ".osm"


def _has_edges(net_file: Path) -> bool:
    """netconvert writes a valid but edge-free network when every way was filtered out."""
    import gzip

    opener = gzip.open if net_file.name.endswith(".gz") else open
    with opener(net_file, "rt", encoding="utf-8") as fh:  # type: ignore[operator]
        return re.search(r"<edge id=\"[^:]", fh.read()) is not None


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _write_source_md(path: Path, src: Path, command: str, n_car: int, log: str) -> None:
    pbf_note = (
        f"`{src.name}` was converted to OSM XML with pyosmium (`osmium.SimpleWriter` over "
        "`osmium.FileProcessor`, all objects in file order) before netconvert.\n\n"
        if _is_pbf(src)
        else ""
    )
    path.write_text(
        f"# {path.parent.name}: SUMO network imported from OpenStreetMap\n\n"
        f"Built by `gbmp scenarios import-osm` (sumo_scenarios/osm.py) on "
        f"{_dt.date.today().isoformat()}.\n\n"
        f"- input: `{src.name}` ({src.stat().st_size} bytes, sha256 `{_sha256(src)}`)\n"
        f"- output: `{NET_NAME}` ({n_car} edges that allow passenger cars)\n"
        f"- map data: (c) OpenStreetMap contributors, ODbL 1.0\n\n"
        f"{pbf_note}"
        "Command:\n\n```sh\n" + command + "\n```\n\n"
        f"netconvert said: {log}\n",
        encoding="utf-8",
    )


def cmd_import_osm(args: argparse.Namespace) -> int:
    net_file = import_osm(args.file, args.out)
    print(
        f"wrote {net_file} ({passenger_edge_count(net_file)} passenger edges) and {Path(args.out) / 'SOURCE.md'}"
    )
    return 0
