"""The one error type for bad input: it names the file, the key and what was expected."""

from __future__ import annotations

from pathlib import Path


class SceneError(ValueError):
    """A scene (or another input file) that breaks the format.

    ``str(err)`` is the one line a user sees: ``file: key: message``.
    """

    def __init__(self, file: Path | str, key: str, message: str) -> None:
        self.file = str(file)
        self.key = key
        self.message = message
        where = f"{self.file}: {key}" if key else self.file
        super().__init__(f"{where}: {message}")


class OutputError(OSError):
    """An output that cannot or must not be written: a folder, an input, a full disk.

    ``str(err)`` is the one line a user sees: ``option path: reason``. It is an
    OSError, so callers of the Python API that caught the plain OSError still do.
    """

    def __init__(self, message: str) -> None:
        super().__init__(message)

    def __str__(self) -> str:
        return str(self.args[0])
