"""A JSON file from elsewhere, read as untrusted input.

The file must be a regular file (a FIFO or a device is refused before it is
read) of at most `tracer.limits.MAX_REPORT_INPUT_BYTES`, UTF-8 JSON without
NaN or Infinity, and of the shape its reader declares (`harness.json_shape`).
Every refusal is a `tracer.SceneError` naming the file and the key.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

from tracer import SceneError, limits

from .json_shape import Shape, ShapeError


def _check_regular(path: Path, fd: int, limit: int) -> None:
    info = os.fstat(fd)
    if stat.S_ISDIR(info.st_mode):
        raise SceneError(path, "", "is a directory, expected a JSON file")
    if not stat.S_ISREG(info.st_mode):
        raise SceneError(path, "", "is not a regular file")
    if info.st_size > limit:
        raise SceneError(path, "", f"{info.st_size} bytes exceed the limit {limit}")


def _read_bounded(path: Path, limit: int) -> bytes:
    """The bytes of regular file `path`, refused beyond `limit` without reading further."""
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; the check refuses it next.
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as err:
        raise SceneError(path, "", f"cannot read: {err.strerror}") from None
    try:
        _check_regular(path, fd, limit)
        data = b""
        while len(data) <= limit:  # a regular file never blocks; stop past the limit
            chunk = os.read(fd, limit + 1 - len(data))
            if not chunk:
                break
            data += chunk
    except OSError as err:
        raise SceneError(path, "", f"cannot read: {err.strerror}") from None
    finally:
        os.close(fd)
    if len(data) > limit:  # it grew since it was checked
        raise SceneError(path, "", f"grew past the limit {limit} bytes while read")
    return data


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not a JSON number")


def _parse(path: Path, data: bytes) -> Any:
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise SceneError(path, "", f"not UTF-8 (byte {err.start})") from None
    try:
        return json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as err:
        raise SceneError(path, f"line {err.lineno} column {err.colno}", err.msg) from None
    except RecursionError:
        raise SceneError(path, "", "nested too deeply to be one of our JSON files") from None
    except ValueError as err:  # NaN or Infinity, an integer of too many digits
        raise SceneError(path, "", f"not valid JSON here: {err}") from None


def read_json_input(
    path: str | Path, shape: Shape, limit: int = limits.MAX_REPORT_INPUT_BYTES
) -> Any:
    """The document in `path`, checked against `shape`.

    Raises
    ------
    tracer.SceneError
        The file is not a regular file, is larger than `limit`, is not UTF-8
        JSON, or a value does not fit `shape` (the error names its key).
    """
    path = Path(path)
    document = _parse(path, _read_bounded(path, limit))
    try:
        return shape.check(document)
    except ShapeError as err:
        raise SceneError(path, err.key, err.message) from None
