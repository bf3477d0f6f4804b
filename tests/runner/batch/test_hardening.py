"""Issue 24: no hang, no orphan worker, the lock before the work, write errors named, nothing lost.

Real libsumo runs on the committed tiny network (tests/sumo_scenarios/nets); disk-full is the
real ENOSPC of /dev/full behind a symlink, a read-only folder a real EACCES (as an unprivileged
user when the tests run as root).
"""

from __future__ import annotations

import contextlib
import errno
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest

from runner.cli import main as gbmp
from runner.eval.metrics import empty_row
from runner.eval.store import RunsCsv, read_rows
from tests.conftest import repo_env
from tests.sumo_scenarios.conftest import CORPUS, NETS

GOOD = CORPUS / "good_basic"  # tiny net, 20 s, 600 vehicles/h
KEY = "tiny_straight__1__sumo"


def _suite(tmp_path: Path, seeds: list[int], variant: str = "sumo") -> Path:
    p = tmp_path / "suite.toml"
    p.write_text(
        f'format = 1\nname = "tiny"\nvariants = ["{variant}"]\n[[scenarios]]\npath = "{GOOD}"\n'
        f"seeds = {seeds}\n"
    )
    return p


# ---------------------------------------------------------------- processes


def _proc_table() -> dict[int, tuple[str, int, int]]:
    """pid -> (state, parent pid, session id)."""
    out = {}
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                stat = Path(f"/proc/{name}/stat").read_text()
            except OSError:
                continue
            f = stat[stat.rindex(")") + 2 :].split()
            out[int(name)] = (f[0], int(f[1]), int(f[3]))
    return out


def _tree(root: int, table: dict[int, tuple[str, int, int]]) -> set[int]:
    """`root`, its descendants, and every process of its session (the batch starts one)."""
    found = {root} | {p for p, (_, _, sid) in table.items() if sid == root}
    grew = True
    while grew:
        new = {p for p, (_, pp, _) in table.items() if pp in found} - found
        found |= new
        grew = bool(new)
    return found


def _alive(pids: set[int]) -> set[int]:
    table = _proc_table()
    return {p for p in pids if p in table and table[p][0] not in "ZX"}


def _start_batch(
    tmp_path: Path, extra: list[str], min_procs: int
) -> tuple[subprocess.Popen[bytes], set[int]]:
    """A batch in its own session, once at least `min_procs` processes of it run (workers busy)."""
    suite = _suite(tmp_path, list(range(1, 9)), "proposed")
    cmd = [
        sys.executable,
        "-m",
        "runner.cli",
        "batch",
        str(suite),
        "--out",
        str(tmp_path / "out"),
        "--workers",
        "2",
        *extra,
    ]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=repo_env(),
        cwd=tmp_path,
        start_new_session=True,
    )
    deadline = time.monotonic() + 240
    tree: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None:
        tree = _tree(proc.pid, _proc_table())
        if len(_alive(tree)) >= min_procs:
            return proc, tree
        time.sleep(0.2)
    proc.kill()
    raise AssertionError(f"the batch never ran {min_procs} processes (had {len(tree)})")


@pytest.mark.sumo
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_no_process_outlives_a_killed_batch(tmp_path: Path, sig: signal.Signals) -> None:
    # the batch, the resource tracker, the forkserver and two workers
    proc, tree = _start_batch(tmp_path, [], min_procs=5)
    time.sleep(1.0)  # the workers are inside their runs (libsumo open)
    tree |= _tree(proc.pid, _proc_table())
    proc.send_signal(sig)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 5.0
    while _alive(tree) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _alive(tree) == set(), [Path(f"/proc/{p}/cmdline").read_bytes()[:80] for p in _alive(tree)]
    runs = tmp_path / "out" / "runs.csv"
    assert runs.read_text().endswith("\n")  # only complete rows, whatever was written
    if sig == signal.SIGTERM:  # handled like Ctrl-C: exit 143, summary written
        assert proc.returncode == 143 and (tmp_path / "out" / "summary.csv").stat().st_size > 0


@pytest.mark.sumo
@pytest.mark.slow
def test_no_ray_process_outlives_a_killed_driver(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    # the driver, gcs, raylet, agents and two task workers
    proc, tree = _start_batch(tmp_path, ["--backend", "ray"], min_procs=9)
    time.sleep(3.0)
    tree |= _tree(proc.pid, _proc_table())
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 5.0
    while _alive(tree) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _alive(tree) == set(), [Path(f"/proc/{p}/cmdline").read_bytes()[:80] for p in _alive(tree)]


# ---------------------------------------------------------------- hangs, limits, the lock


HANG_PROBE = """
import sys
from pathlib import Path
import libsumo
from runner.sim.sumo import SumoConfig, SumoSim
with SumoSim(SumoConfig(Path(sys.argv[1]))) as sim:
    sim.add_ego(["iso"], 0, 5.0, 3.0, controlled=False, desired_speed_mps=float(sys.argv[2]))
    print(round(libsumo.vehicle.getAllowedSpeed("ego"), 2))
"""


@pytest.mark.sumo
def test_sumo_variant_far_above_the_limit_does_not_hang_vehicle_add(tmp_path: Path) -> None:
    # 45 m/s on a 14 m/s road: a speed factor of 3.2, beyond the type's normc(1, 0.1, 0.2, 2)
    script = tmp_path / "probe.py"
    script.write_text(HANG_PROBE)
    done = subprocess.run(
        [sys.executable, str(script), str(NETS / "tiny.net.xml"), "45"],
        capture_output=True,
        text=True,
        timeout=120,
        env=repo_env(),
    )
    assert done.returncode == 0, done.stderr
    assert float(done.stdout.split()[-1]) == pytest.approx(45.0)  # its speed factor is exactly 45 / 14


@pytest.mark.sumo
def test_gbmp_run_wall_clock_limit_gives_a_timeout_row(tmp_path: Path, capsys) -> None:
    out = tmp_path / "t"
    t0 = time.monotonic()
    assert gbmp(["run", str(GOOD), "--variant", "proposed", "--timeout", "0.3", "--out", str(out)]) == 1
    assert time.monotonic() - t0 < 60
    (row,) = read_rows(out / "runs.csv")
    assert row["status"] == "timeout" and "wall-clock limit 0.3 s" in row["reason"]
    assert ": timeout (" in capsys.readouterr().out


@pytest.mark.sumo
def test_gbmp_run_into_a_folder_in_use_fails_before_computing(tmp_path: Path, capsys) -> None:
    out = tmp_path / "busy"
    with RunsCsv(out / "runs.csv"):  # what a running batch holds
        t0 = time.monotonic()
        assert gbmp(["run", str(GOOD), "--variant", "sumo", "--out", str(out)]) == 2
        assert time.monotonic() - t0 < 15  # a run of this scenario takes longer than the refusal
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(out / "runs.csv") in err[0] and "locked" in err[0]
    assert not (out / "steps").exists() and not (out / "logs").exists()
    assert read_rows(out / "runs.csv") == []


# ---------------------------------------------------------------- write errors


@pytest.mark.sumo
def test_full_disk_for_runs_csv_is_refused_before_the_run(tmp_path: Path, capsys) -> None:
    out = tmp_path / "full"
    out.mkdir()
    (out / "runs.csv").symlink_to("/dev/full")
    assert gbmp(["run", str(GOOD), "--variant", "sumo", "--out", str(out)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert str(out / "runs.csv") in line and "No space left on device (ENOSPC)" in line
    assert not (out / "steps").exists()


@pytest.mark.sumo
def test_full_disk_for_the_trace_becomes_a_row_naming_the_file(tmp_path: Path, capsys) -> None:
    out = tmp_path / "trace"
    (out / "steps").mkdir(parents=True)
    (out / "steps" / f"{KEY}.csv").symlink_to("/dev/full")
    assert gbmp(["run", str(GOOD), "--variant", "sumo", "--out", str(out)]) == 1
    (row,) = read_rows(out / "runs.csv")
    assert row["status"] == "error"
    assert f"steps/{KEY}.csv" in row["reason"] and "No space left on device (ENOSPC)" in row["reason"]
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.sumo
def test_full_disk_for_the_summary_keeps_rows_and_the_old_summary(tmp_path: Path, capsys) -> None:
    out = tmp_path / "sum"
    out.mkdir()
    (out / "summary.csv").write_text("the previous summary\n")
    (out / ".summary.csv.tmp").symlink_to("/dev/full")
    assert gbmp(["batch", str(_suite(tmp_path, [1, 2])), "--out", str(out)]) == 2
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert line.startswith(f"error: {out / 'summary.csv'}: cannot write") and "ENOSPC" in line
    assert [r["status"] for r in read_rows(out / "runs.csv")] == ["ok", "ok"]  # nothing lost
    assert (out / "summary.csv").read_text() == "the previous summary\n"  # never a 0-byte file


def test_failed_append_is_cut_back_and_names_the_file(tmp_path: Path) -> None:
    class FullAfter:
        """A file that takes 10 more bytes and then reports a full disk (a real partial write)."""

        def __init__(self, f):
            self.f = f

        def write(self, s):
            self.f.write(s[:10])
            self.f.flush()
            raise OSError(errno.ENOSPC, "No space left on device")

        def __getattr__(self, name):
            return getattr(self.f, name)

    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        out.append(empty_row("s", "lane_change", 1, "sumo", "ok", "goal", 1.0))
        before = p.read_bytes()
        out._f = FullAfter(out._f)
        with pytest.raises(OSError) as e:
            out.append(empty_row("s", "lane_change", 2, "sumo", "ok", "goal", 1.0))
        assert e.value.errno == errno.ENOSPC and e.value.filename == str(p)
    assert p.read_bytes() == before  # the partial row is gone, the complete one kept


def test_runs_csv_fields_never_hold_a_line_break(tmp_path: Path) -> None:
    p = tmp_path / "runs.csv"
    reason = "SUMO: Error: entity 'e' not found\n In file 'x.rou.xml'\r\n At line/column 5/27.\u2028end"
    with RunsCsv(p) as out:
        out.append(empty_row("s", "lane_change", 1, "sumo", "error", reason, 1.0))
    lines = p.read_text().split("\n")
    assert len(lines) == 3 and lines[-1] == ""  # header, one row, the final newline
    (row,) = read_rows(p)
    assert row["reason"] == "SUMO: Error: entity 'e' not found In file 'x.rou.xml' At line/column 5/27. end"
    assert pd.read_csv(p)["reason"].iloc[0] == row["reason"]


@contextlib.contextmanager
def _read_only_folder(base: Path) -> Iterator[tuple[Path, str]]:
    """A folder nobody may write into, and the OS reason writing gives: a mode of 0555 (EACCES),
    or as root, whom modes do not stop, a read-only tmpfs (EROFS)."""
    ro = base / "ro"
    ro.mkdir()
    if os.geteuid() != 0:
        ro.chmod(0o555)
        try:
            yield ro, "Permission denied (EACCES)"
        finally:
            ro.chmod(0o755)
        return
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(ro)], capture_output=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"root without a read-only folder: mount failed ({mounted.stderr.strip()!r})")
    try:
        yield ro, "Read-only file system (EROFS)"
    finally:
        subprocess.run(["umount", str(ro)], check=False)


def test_read_only_output_folder_names_the_path_and_the_reason(tmp_path: Path) -> None:
    with _read_only_folder(tmp_path) as (ro, reason):
        for cmd in (["run", str(GOOD), "--variant", "sumo"], ["batch", str(_suite(tmp_path, [1]))]):
            done = subprocess.run(
                [sys.executable, "-m", "runner.cli", *cmd, "--out", str(ro / "out")],
                capture_output=True,
                text=True,
                timeout=120,
                env=repo_env(),
            )
            lines = done.stderr.strip().splitlines()
            assert done.returncode == 2, done.stderr
            assert len(lines) == 1 and f"{ro / 'out'}: --out:" in lines[0] and reason in lines[0], lines
            assert "Traceback" not in done.stderr


def test_sumolib_has_its_spatial_index() -> None:
    code = textwrap.dedent(f"""
        import sumolib
        net = sumolib.net.readNet({str(NETS / "tiny.net.xml")!r}, withInternal=True)
        print(len(net.getNeighboringEdges(0.0, 0.0, 50.0)))
    """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "rtree" not in done.stderr + done.stdout  # "Module 'rtree' not available" otherwise
