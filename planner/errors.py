"""User-input errors: every one names the file, the key and what was expected.

The CLI turns an `InputError` into one line on stderr and exit code 2; library code never
calls sys.exit.
"""

from __future__ import annotations

from pathlib import Path


class InputError(Exception):
    """Bad user input (manifest, suite, network, route, OSM file, CLI value)."""

    def __init__(self, file: str | Path | None, key: str | None, expected: str) -> None:
        self.file = str(file) if file is not None else None
        self.key = key
        self.expected = expected
        super().__init__(self.describe())

    def describe(self) -> str:
        where = self.file or "<input>"
        if self.key:
            where += f": {self.key}"
        return f"{where}: {self.expected}"
