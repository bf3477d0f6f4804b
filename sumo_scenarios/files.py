"""Input paths: the one place that decides whether a path names a file the project may read.

A path given by a user can be a symlink loop, a folder, a FIFO (reading it blocks forever), a
device such as /dev/zero (reading it never ends) or a file the user may not read. Each of these
must become one message naming the path and what was found, before anything opens it.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def file_kind(mode: int) -> str:
    """What a non-regular file is, for messages ("a folder", "a FIFO (named pipe)", ...)."""
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def resolve(path: str | Path) -> tuple[Path, str | None]:
    """(absolute path, None) or (the path as given made absolute, why it cannot be resolved).

    Path.resolve raises RuntimeError (Python < 3.13) or OSError on a symlink loop; both become
    a reason here.
    """
    p = Path(path)
    try:
        return p.resolve(), None
    except (RuntimeError, OSError) as e:
        reason = getattr(e, "strerror", None) or str(e)
        return Path(os.path.abspath(p)), f"cannot resolve the path: {reason}"


def regular_file_problem(path: str | Path) -> str | None:
    """Why `path` is not a readable regular file, or None if it is.

    Follows symlinks; never opens the file (a FIFO would block the caller).
    """
    p, why = resolve(path)
    if why is not None:
        return why
    try:
        st = os.stat(p)
    except FileNotFoundError:
        return "file not found"
    except OSError as e:
        return f"cannot read: {e.strerror or e}"
    if not stat.S_ISREG(st.st_mode):
        return f"expected a regular file, found {file_kind(st.st_mode)}"
    if not os.access(p, os.R_OK):
        return "cannot read: permission denied"
    return None
