"""The one error type for bad input: it names the file, the key and what was expected."""

from __future__ import annotations

from pathlib import Path


def one_line(text: str) -> str:
    """`text` with every non-printable character (newline, tab, ANSI escape, NUL, a
    Unicode line separator) written as its Python escape, as `repr` writes it: a
    file name or key from a hostile input can then neither break the error onto two
    lines nor drive the terminal."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)


class SceneError(ValueError):
    """A scene (or another input file) that breaks the format.

    ``str(err)`` is the one line a user sees: ``file: key: message``, with any
    control characters of the three quoted (`one_line`).
    """

    def __init__(self, file: Path | str, key: str, message: str) -> None:
        self.file = str(file)
        self.key = key
        self.message = message
        where = f"{self.file}: {key}" if key else self.file
        super().__init__(one_line(f"{where}: {message}"))


class UnusedParameters(SceneError):
    """Parameters given for an XML scene that no ``$name`` of its files uses (as
    Mitsuba refuses them); `names` lists them, so a caller loading many scenes with
    one set of values can give each file only those it uses."""

    def __init__(self, file: Path | str, names: list[str]) -> None:
        self.names = tuple(names)
        listed = ", ".join(f"${name}" for name in names)
        super().__init__(file, "", f"parameters given but not used in the file: {listed}")


class OutputError(OSError):
    """An output that cannot or must not be written: a folder, an input, a full disk.

    ``str(err)`` is the one line a user sees: ``option path: reason``. It is an
    OSError, so callers of the Python API that caught the plain OSError still do.
    """

    def __init__(self, message: str) -> None:
        super().__init__(one_line(str(message)))

    def __str__(self) -> str:
        return str(self.args[0])
