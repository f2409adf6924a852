"""A single-file output (`-o`, `--json`): it replaces only a file the tool wrote.

The one rule for every file a command writes under a name the user gave: the
name may be new, or a file that a tracer command wrote there and that is
unchanged since, as the `.tracer-manifest.json` of its folder records it (its
size and sha256; `harness.output_dir`). Anything else there (a file of
others, one edited since, a link) is refused, before the work and again under
the manifest's lock just before the rename, with exit 2 and one line:

    -o out.png: exists and tracer did not write it (it is not in the
    .tracer-manifest.json beside it); remove it or choose another name

Every write records the file in that manifest (created on the first), so the
same command run again replaces what it wrote before. The output must also be
none of the run's inputs and be writable (`tracer.outputs.check_output`).
The Python API (`tracer.write_image`, `reference.export_xml`) writes where it
is told, as `open` does; the rule is the command line's.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from tracer.atomic import quote
from tracer.errors import OutputError
from tracer.outputs import check_output

from .errors import UsageError
from .output_dir import REMEDY, OutputFolder, not_ours, read_manifest


class OutputFile:
    """One checked output file; `write_bytes` or `write_with` write it and record it."""

    def __init__(self, path: str | Path, option: str, writer: str) -> None:
        self.path = Path(path)
        self.option = option
        self.writer = writer

    @property
    def label(self) -> str:
        return f"{self.option} {quote(self.path)}"

    def _folder(self) -> OutputFolder:
        files = read_manifest(self.path.parent, f"{self.label}: its folder")
        return OutputFolder(self.path.parent, self.option, files)

    def check(self) -> None:
        """UsageError when a file that is not the tool's own is at the path."""
        why = not_ours(self.path, self._folder().files.get(self.path.name))
        if why is not None:
            raise UsageError(f"{self.label}: {why}; {REMEDY}")

    def write_with(self, write: Callable[[Path], None]) -> Path:
        """`write(tmp)` writes the data to a temporary path, which then becomes the file."""
        folder = self._folder()
        with folder.staging() as staging:
            staged = staging / f"data{self.path.suffix}"
            try:
                write(staged)
            except OSError as err:
                why = err.strerror or err
                raise OutputError(f"{self.label}: cannot write: {why}") from None
            folder.install({self.path.name: staged}, self.writer)
        return self.path

    def write_bytes(self, data: bytes) -> Path:
        return self.write_with(lambda tmp: tmp.write_bytes(data))


def claim_file(
    path: str | Path, option: str, writer: str, inputs: Iterable[str | Path] = ()
) -> OutputFile:
    """`path` checked as a single-file output before any work (see the module docstring).

    Parameters
    ----------
    path
        The file the user named.
    option
        The option that named it (``-o``, ``--json``), for the one-line error.
    writer
        The command recorded as its writer in the manifest.
    inputs
        The run's input files: the output may be none of them.
    """
    check_output(path, inputs, option)
    out = OutputFile(path, option, writer)
    out.check()
    return out


def write_output_file(path: str | Path, data: bytes, writer: str, option: str) -> Path:
    """Check and write one single-file output at once; returns its path."""
    return claim_file(path, option, writer).write_bytes(data)
