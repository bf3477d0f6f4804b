"""`gbmp run --gui` where no display exists: one clear line, exit 2, nothing run."""

from __future__ import annotations

from pathlib import Path

import pytest

from runner.cli import main as gbmp


def test_gui_without_display_is_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "run"
    assert gbmp(["run", "a10kw_onramp_1", "--variant", "sumo", "--gui", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--gui" in err[0] and "display" in err[0] and "gbmp replay" in err[0]
    assert not (out / "runs.csv").exists()
