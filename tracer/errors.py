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
