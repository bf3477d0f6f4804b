"""The compiled planner's disk cache is keyed by every planner source: numba itself checks only
the file of the function it loads, and a compiled caller kept a changed callee's old code."""

from __future__ import annotations

from pathlib import Path

import pytest

import planner
from planner.jit import HAVE_NUMBA, JIT, _source_cache_dir


def _tree(root: Path, callee: str) -> None:
    (root / "search").mkdir(parents=True, exist_ok=True)
    (root / "caller.py").write_text("from search.callee import f\n")
    (root / "search" / "callee.py").write_text(callee)


def test_a_change_in_any_source_file_gives_another_cache_directory(tmp_path: Path) -> None:
    _tree(tmp_path, "def f(x):\n    return x + 1\n")
    first = _source_cache_dir(tmp_path)
    assert first is not None and first.is_dir() and first.parent == tmp_path / "__pycache__"
    assert _source_cache_dir(tmp_path) == first  # the same sources, the same cache
    _tree(tmp_path, "def f(x):\n    return x + 2\n")  # only the callee's module changes
    second = _source_cache_dir(tmp_path)
    assert second is not None and second != first


def test_numba_caches_the_planner_under_its_source_digest() -> None:
    if not (HAVE_NUMBA and JIT):
        pytest.skip("numba is missing or disabled: nothing is compiled, no cache to key")
    import os

    import numba

    root = Path(planner.__file__).resolve().parent
    if os.environ.get("NUMBA_CACHE_DIR"):
        assert numba.config.CACHE_DIR == os.environ["NUMBA_CACHE_DIR"]
    else:
        assert Path(numba.config.CACHE_DIR) == _source_cache_dir(root)
