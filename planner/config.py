"""Frozen parameter dataclasses from TOML tables (a `--params` file): nested tables for nested
dataclasses, every value type-checked, unknown keys refused.

`from_table(PlannerParams, table, file, "planner")` returns PlannerParams with the table's values
over the defaults. Every error is an InputError naming the file, the dotted key and what was
expected (a value the dataclass itself rejects, in __post_init__, names the table).

Field types understood: float (a TOML integer is accepted; inf / nan as TOML writes them), int,
bool, str, tuple[float, ...] / tuple[int, ...] (a TOML array) and nested dataclasses (a table).
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

from planner.errors import InputError

__all__ = ["from_table", "to_table"]

T = TypeVar("T")


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _type_name(v: Any) -> str:
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string", list: "an array",
            dict: "a table"}.get(type(v), type(v).__name__)


def _number(v: Any, kind: type, file: str | Path | None, key: str) -> int | float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise InputError(file, key, f"expected {'an integer' if kind is int else 'a number'}, got {_type_name(v)} {v!r}")
    if kind is int:
        if isinstance(v, float):
            raise InputError(file, key, f"expected an integer, got {v!r}")
        return int(v)
    return float(v)


def _value(tp: Any, v: Any, file: str | Path | None, key: str) -> Any:
    if dataclasses.is_dataclass(tp):
        if not isinstance(v, Mapping):
            raise InputError(file, key, f"expected a table [{key}], got {_type_name(v)} {v!r}")
        return from_table(tp, v, file, key)  # type: ignore[arg-type]
    if tp is bool:
        if not isinstance(v, bool):
            raise InputError(file, key, f"expected true or false, got {_type_name(v)} {v!r}")
        return v
    if tp in (int, float):
        return _number(v, tp, file, key)
    if tp is str:
        if not isinstance(v, str):
            raise InputError(file, key, f"expected a string, got {_type_name(v)} {v!r}")
        return v
    if typing.get_origin(tp) is tuple:
        args = typing.get_args(tp)
        item = args[0] if args else float
        if not isinstance(v, list):
            raise InputError(file, key, f"expected an array of numbers, got {_type_name(v)} {v!r}")
        return tuple(_number(x, item, file, f"{key}[{i}]") for i, x in enumerate(v))
    raise InputError(file, key, f"a field of type {tp} cannot be set from a file")


def from_table(cls: type[T], table: Mapping[str, Any], file: str | Path | None = None, prefix: str = "") -> T:
    """`cls(**defaults, **table)` with nested tables for nested dataclass fields (module docstring)."""
    names = [f.name for f in dataclasses.fields(cls)]  # type: ignore[arg-type]
    hints = _hints(cls)
    values: dict[str, Any] = {}
    for k, v in table.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if k not in names:
            raise InputError(file, key, f"unknown key; expected one of: {', '.join(names)}")
        values[k] = _value(hints[k], v, file, key)
    try:
        return cls(**values)
    except (TypeError, ValueError) as e:
        raise InputError(file, prefix or None, f"invalid values: {e}") from None


def to_table(obj: Any) -> dict[str, Any]:
    """The table of a parameter dataclass that `from_table` reads back (tuples as lists, nested
    dataclasses as tables)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            out[f.name] = to_table(v)
        elif isinstance(v, tuple):
            out[f.name] = list(v)
        else:
            out[f.name] = v
    return out
