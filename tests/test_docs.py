"""The documentation: the README's commands are what CI runs, its size, history labels, and that
every path the docs and docstrings name exists (docs/design/docs-layout.md)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SELF = Path(__file__).resolve().relative_to(ROOT).as_posix()
README_MAX_BYTES = 12_000
INSTALL_AND_RUN = "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && gbmp batch"
INSTALL_AND_TEST = (
    'python3 -m venv .venv && . .venv/bin/activate && pip install -e ".[test]" && python -m pytest -q'
)

# Files a link to which is accepted while they are absent (none at present).
PENDING: set[str] = set()

TOP = ("planner/", "runner/", "sumo_scenarios/", "docs/", "results/", "tests/", ".ci/")
EXPERIMENT_DATA = (".md", ".toml", ".patch", ".csv", ".py", ".jsonl")
FILE_ENDINGS = (".md", ".py", ".toml", ".csv", ".patch", ".jsonl", ".gz", ".xml", ".txt", ".json", ".png")
# placeholders: <scenario>, *.toml, {name}, $SUMO_HOME, ..., YYYY-MM-DD
PLACEHOLDER = re.compile(r"[<>*{}$]|\.\.\.|YYYY")
MD_TOKEN = re.compile(r"`([^`\s]+)`|\]\(([^)\s]+)\)")
# `git show COMMIT:path`: a file as it was at a commit (history, not a pointer into the tree)
AT_COMMIT = re.compile(r"^[0-9a-f]{7,40}:")
PY_TOKEN = re.compile(
    r"(?<![\w./-])((?:planner|runner|sumo_scenarios|docs|results|tests)/[\w./-]*[\w/])(?![\w<{*-])"
)


def _tracked() -> list[str]:
    """The repository's files: git's list where there is one, else every file under the root."""
    if shutil.which("git") and (ROOT / ".git").exists():
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True)
        return [f for f in out.stdout.splitlines() if (ROOT / f).is_file()]
    # without git: the tree minus what git ignores (run folders under results/ among it)
    skip = {".venv", ".git", "__pycache__", "build", ".hypothesis", ".pytest_cache", "results"}
    rels = (p.relative_to(ROOT) for p in ROOT.rglob("*") if p.is_file())
    return [r.as_posix() for r in rels if not skip & set(r.parts) and not r.parts[0].endswith(".egg-info")]


def _md_refs(rel: str, text: str) -> list[str]:
    """Paths a markdown file points to: every link, every backticked path under a top-level
    folder or under a folder beside the file, and the sibling files a record or decision names."""
    here = (ROOT / rel).parent
    refs = []
    for m in MD_TOKEN.finditer(text):
        link, tok = m.group(2), m.group(1)
        t = (link or tok).split("#")[0].rstrip(".,;:")
        if not t or t.startswith(("http:", "https:", "mailto:")) or PLACEHOLDER.search(t):
            continue
        if t.startswith(".") and not t.startswith(("./", "../", ".ci/")):
            continue  # a file ending such as `.osm.pbf`
        if AT_COMMIT.match(t):
            refs.append(t)
            continue
        # a record names its suites, patches and rows by their file names; a decision its siblings
        sibling = "/" not in t and (
            (rel.startswith("docs/experiments/") and t.endswith(EXPERIMENT_DATA))
            or (rel.startswith("docs/design/") and t.endswith(".md"))
        )
        beside = "/" in t and (here / t.split("/")[0]).is_dir()
        if link or t.startswith(TOP) or sibling or beside:
            refs.append(t)
    return refs


def _py_refs(text: str) -> list[str]:
    return [t for t in PY_TOKEN.findall(text) if t.endswith(FILE_ENDINGS) or t.endswith("/")]


def _history() -> bool:
    """Whether the repository's whole history is here (not an exported tree, not a shallow clone)."""
    if not shutil.which("git") or not (ROOT / ".git").exists():
        return False
    out = subprocess.run(
        ["git", "rev-parse", "--is-shallow-repository"], cwd=ROOT, capture_output=True, text=True
    )
    return out.stdout.strip() == "false"


def _at_commit_exists(ref: str) -> bool:
    """`COMMIT:path` names a file of the history; checked where the history is there."""
    if not _history():
        return True
    return subprocess.run(["git", "cat-file", "-e", ref], cwd=ROOT, capture_output=True).returncode == 0


def _from_root(p: Path) -> str:
    try:
        return p.resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(p)


def _missing() -> list[str]:
    missing = []
    for rel in _tracked():
        if rel == SELF:  # its examples name missing files on purpose
            continue
        if rel.endswith(".md"):
            refs = _md_refs(rel, (ROOT / rel).read_text(encoding="utf-8"))
        elif rel.endswith(".py"):
            refs = _py_refs((ROOT / rel).read_text(encoding="utf-8"))
        else:
            continue
        here = (ROOT / rel).parent
        for t in refs:
            if AT_COMMIT.match(t):
                if not _at_commit_exists(t):
                    missing.append(f"{rel}: {t}")
                continue
            if (ROOT / t).exists() or (here / t).exists():
                continue
            if {t, _from_root(here / t)} & PENDING:
                continue
            missing.append(f"{rel}: {t}")
    return missing


def test_readme_starts_with_the_two_commands_and_ci_runs_the_second():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert lines[2:6] == ["```bash", INSTALL_AND_RUN, INSTALL_AND_TEST, "```"]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert 'pip install -q -e ".[test]"' in ci
    assert re.search(r"^python -m pytest -q\b", ci, re.MULTILINE)


def test_readme_is_at_most_12_kb():
    assert README.stat().st_size <= README_MAX_BYTES


def test_no_history_labelled_by_work_periods():
    label = re.compile(r"session[ -]?[0-9]+", re.IGNORECASE)
    named = [f for f in _tracked() if "session" in f.lower()]
    assert named == []
    hits = []
    for rel in _tracked():
        try:
            text = (ROOT / rel).read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue  # binary data (networks, plots)
        hits += [f"{rel}:{text.count(chr(10), 0, m.start()) + 1}" for m in label.finditer(text)]
    assert hits == []


def test_every_path_named_in_docs_and_docstrings_exists():
    assert _missing() == []


def test_the_link_check_finds_a_missing_file():
    text = "see [the notes](docs/design/no-such-decision.md), `runner/sim/no_such_module.py`, [up](../x.md)"
    refs = ["docs/design/no-such-decision.md", "runner/sim/no_such_module.py", "../x.md"]
    assert _md_refs("docs/design/README.md", text) == refs
    if _history():
        assert _at_commit_exists("214f365:planner/kernel.py")
        assert not _at_commit_exists("214f365:planner/no_such_module.py")
    assert _py_refs('"""see docs/formats.md and results/<suite>-<timestamp>/"""') == ["docs/formats.md"]


@pytest.mark.sumo
def test_experiment_suites_validate():
    suites = sorted((ROOT / "docs" / "experiments").glob("*.toml"))
    assert len(suites) == 7
    out = subprocess.run(
        [sys.executable, "-m", "runner.cli", "scenarios", "validate", *map(str, suites)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "7 suite(s)" in out.stdout + out.stderr
