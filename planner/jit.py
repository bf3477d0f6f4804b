"""The compiler shim of the planner: numba where it is installed and enabled, plain Python otherwise.

Every compiled function of the planner is written once, in a numba-compilable style, and is
usable from Python: with numba it is compiled on first call (cached on disk); without numba, or
with numba's own switch NUMBA_DISABLE_JIT=1, the same source runs as Python (slow, for
debugging: breakpoints and prints work). A compiled function's Python source is its `py_func`.

- `njit`: numba.njit, or the identity.
- `leaf`: njit(cache=True) for helpers that allocate nothing and only read and write arrays
  their caller owns, compiled without numba's reference counting (its `_nrt=False`). A compiled
  function increfs and decrefs every array argument it binds, with atomic instructions; numba's
  refcount pruning removes few of those pairs in functions with early returns, so the search
  spent ~16 % of its time in NRT_incref / NRT_decref (perf, 2026-12) and h_all ~30 % of its
  own. Without the option (a numba that drops it) this is plain njit(cache=True).
- `now`: time.perf_counter() callable from compiled code (the search's deadline).
- The disk cache is keyed by the planner's sources (`_source_cache_dir`): numba checks only
  the file of the function it loads, so a compiled search kept the old code of a changed
  callee in another module (a test passed against a fix that had been stashed away).
- `to_record`: frozen parameter dataclasses as numpy structured scalars ("records") that
  compiled code reads by reference, nested like the dataclasses (PlannerParams.idm.a_max_mps2
  is record.idm.a_max_mps2).
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["HAVE_NUMBA", "JIT", "leaf", "njit", "now", "record_dtype", "to_record"]

def _source_cache_dir(root: Path = Path(__file__).resolve().parent) -> Path | None:
    """planner/__pycache__/numba-<digest of every planner source file>, if writable: the cache
    of one version of the sources, whatever file changed. None (numba's own locations) where
    the package directory is read-only."""
    h = hashlib.blake2b(digest_size=8)
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    d = root / "__pycache__" / f"numba-{h.hexdigest()}"
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return d if os.access(d, os.W_OK) else None


try:
    import numba

    HAVE_NUMBA = True
    JIT = not numba.config.DISABLE_JIT
    if JIT and not numba.config.CACHE_DIR:  # NUMBA_CACHE_DIR, if set, is the user's choice
        _dir = _source_cache_dir()
        if _dir is not None:
            numba.config.CACHE_DIR = str(_dir)
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None
    HAVE_NUMBA = False
    JIT = False


def njit(*args: Any, **kwargs: Any) -> Any:
    """numba.njit (with its options), or the identity without numba."""
    if numba is not None:
        return numba.njit(*args, **kwargs)
    if args and callable(args[0]):
        return args[0]
    return lambda f: f


def _leaf_decorator() -> Any:
    if not JIT:
        return njit
    try:
        numba.njit(_nrt=False)(lambda: 0)()
        return numba.njit(cache=True, _nrt=False)
    except Exception:  # pragma: no cover - a numba without the private option
        return numba.njit(cache=True)


_LEAF = _leaf_decorator()


def leaf(f: Any) -> Any:
    """Compile a helper that allocates nothing (module docstring)."""
    return _LEAF(f)


def _perf_counter() -> float:
    return time.perf_counter()


if JIT:

    @numba.njit(cache=True)
    def now() -> float:
        """time.perf_counter() [s], from compiled code."""
        with numba.objmode(t="float64"):
            t = _perf_counter()
        return t

else:
    now = _perf_counter


# ---- parameter records ----------------------------------------------------------------------


def _field(name: str, v: Any) -> tuple:
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return (name, record_dtype(v))
    if isinstance(v, (bool, int)):
        return (name, np.int64)
    if isinstance(v, tuple):
        return (name, np.float64, (len(v),))
    return (name, np.float64)


def record_dtype(obj: Any) -> np.dtype:
    """The structured dtype of a parameter dataclass instance (`to_record`): one field per
    dataclass field, nested dataclasses nested, tuples of numbers as float sub-arrays."""
    return np.dtype([_field(f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj)])


def _fill(rec: Any, obj: Any) -> None:
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            _fill(rec[f.name], v)
        else:
            rec[f.name] = v


# {id(obj): (obj, record)}: a planner converts its one parameter object once (the object is
# kept, so that its id stays unique while cached)
_CONVERTED: dict[int, tuple[Any, Any]] = {}


def to_record(obj: Any) -> Any:
    """A frozen parameter dataclass as a numpy record (structured scalar) that compiled code reads by
    reference (a namedtuple would be copied into every call): nested like the dataclass
    (PlannerParams.idm.a_max_mps2 is record.idm.a_max_mps2), floats as float64, ints and bools
    as int64, tuples of numbers as float64 sub-arrays. Cached per object."""
    hit = _CONVERTED.get(id(obj))
    if hit is not None and hit[0] is obj:
        return hit[1]
    out = np.zeros(1, dtype=record_dtype(obj)).view(np.recarray)[0]  # np.record: fields as attributes
    _fill(out, obj)
    if len(_CONVERTED) > 256:  # many short-lived parameter objects (tests, sweeps): start over
        _CONVERTED.clear()
    _CONVERTED[id(obj)] = (obj, out)
    return out
