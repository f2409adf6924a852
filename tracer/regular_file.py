"""Opening an input file that must be a regular file, and reading it within a bound.

A path can name a FIFO (an open blocks until a writer comes), a character device
(`/dev/zero` reads forever), a folder or a socket. Each input is therefore
checked with `os.stat` before it is opened, opened with ``O_NONBLOCK`` (so that a
FIFO swapped in after the check cannot block the open) and checked again with
`os.fstat` on the opened descriptor, which is the file actually read. Reads ask
for at most the limit plus one byte: a file that grows while it is read is still
caught, since the size `stat` reports is never trusted alone.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class InputFileError(ValueError):
    """An input path that names no readable regular file, or one over its size limit."""


class InputTooLarge(InputFileError):
    """A regular file that holds more than its size limit (`read_bounded`)."""


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _refuse_special(mode: int) -> None:
    if not stat.S_ISREG(mode):
        raise InputFileError(f"is {_kind(mode)}, expected a regular file")


def check_regular(path: str | Path) -> os.stat_result:
    """`os.stat` of `path` (links followed); InputFileError unless it is a regular file."""
    if "\0" in str(path):
        raise InputFileError("the path contains a NUL character")
    try:
        info = os.stat(path)
    except OSError as err:
        raise InputFileError(f"cannot read: {err.strerror}") from None
    _refuse_special(info.st_mode)
    return info


def open_regular(path: str | Path) -> BinaryIO:
    """Open `path` for binary reading, refusing anything but a regular file."""
    check_regular(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as err:
        raise InputFileError(f"cannot read: {err.strerror}") from None
    try:
        _refuse_special(os.fstat(fd).st_mode)
    except BaseException:
        os.close(fd)
        raise
    return os.fdopen(fd, "rb")


def read_bounded(path: str | Path, limit: int) -> bytes:
    """The bytes of regular file `path`; InputFileError when it holds more than `limit`."""
    size = check_regular(path).st_size
    if size > limit:
        raise InputTooLarge(f"{size} bytes exceed the limit {limit}")
    with open_regular(path) as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise InputTooLarge(f"more than {limit} bytes (the limit)")
    return data
