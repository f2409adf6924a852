"""Atomic file writes: a temporary name beside the target, then a rename.

A crash, a full disk or a Ctrl-C never leaves a half-written file, and an
existing file is replaced whole or not at all. Every temporary is named
``.NAME.tracer-tmp.PID.RANDOM[.SUFFIX]`` (NAME cut to `NAME_PART_MAX`
characters, PID the writing process), so that:

- `remove_live_temporaries` removes this process's own (the signal handlers
  call it; an exception removes them through the context managers too);
- `sweep_stale` removes those a killed process left, found by their dead PID;
- an output folder check can tell them from other people's files.

Files are created 0666 and folders 0777, less the umask, like any other
tool's output (not mkstemp's private 0600). `check_writable` runs every check
a write will meet (the path is not a folder, nor under a file, its name fits,
the folder is writable) before the work that produces the data starts; a
missing parent folder is created.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import OutputError

TMP_MARKER = ".tracer-tmp."
# The part of the target's name kept in a temporary's name: enough to recognise
# it, short enough that any valid name still fits once the marker, the PID and
# the random part are added (40 characters are at most 160 UTF-8 bytes).
NAME_PART_MAX = 40
# A temporary is swept only when its owner is dead AND it is this old: a PID seen
# dead here may be a live writer in another PID namespace sharing the folder.
STALE_MIN_AGE_S = 600.0
# POSIX's NAME_MAX where the folder does not say.
DEFAULT_NAME_MAX = 255

_TMP_NAME = re.compile(r"\..*\.tracer-tmp\.(\d+)\.[a-z0-9_]+(\.[^/]*)?", re.DOTALL)
_live: set[Path] = set()
_swept: set[Path] = set()


def quote(text: str | Path) -> str:
    """`text` as is when printable, else as a Python literal (newlines, ANSI escapes shown)."""
    text = str(text)
    return text if text.isprintable() else repr(text)


def _label(path: Path, option: str | None) -> str:
    return f"{option} {quote(path)}" if option else quote(path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def file_mode() -> int:
    """The mode a plain open() gives a new file: 0666 less the umask."""
    return 0o666 & ~_umask()


def is_temporary(name: str) -> bool:
    """Whether a file name is one of this tool's temporaries."""
    return _TMP_NAME.fullmatch(name) is not None


def _owner(name: str) -> int | None:
    match = _TMP_NAME.fullmatch(name)
    return int(match.group(1)) if match else None


def _alive(pid: int) -> bool:
    if pid <= 0:
        return True  # not a PID we wrote: leave it
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove(path: Path) -> None:
    """Remove a temporary: a file, or a staging folder of plain files."""
    try:
        if path.is_dir() and not path.is_symlink():
            for entry in path.iterdir():
                entry.unlink(missing_ok=True)
            path.rmdir()
        else:
            path.unlink(missing_ok=True)
    except FileNotFoundError:
        pass
    _live.discard(path)


def remove_live_temporaries() -> None:
    """Remove every temporary this process has open (on SIGTERM, SIGHUP, or at exit)."""
    for path in list(_live):
        try:
            _remove(path)
        except OSError:
            pass


def sweep_stale(folder: str | Path, min_age_s: float = STALE_MIN_AGE_S) -> list[Path]:
    """Remove temporaries in `folder` whose writer no longer runs and are `min_age_s` old.

    Only names of this tool's temporaries are touched; returns what was removed.
    """
    folder = Path(folder)
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    now = time.time()
    for entry in entries:
        pid = _owner(entry.name)
        if pid is None or pid == os.getpid() or _alive(pid):
            continue
        try:
            if now - entry.stat(follow_symlinks=False).st_mtime < min_age_s:
                continue
            _remove(Path(entry.path))
        except OSError:
            continue
        removed.append(Path(entry.path))
    return removed


def _sweep_once(folder: Path) -> None:
    key = folder.absolute()
    if key not in _swept:
        _swept.add(key)
        sweep_stale(folder)


def _name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return DEFAULT_NAME_MAX


# Folders `_prepare_folder` created in this process.
_created_folders: list[Path] = []


def _first_existing(folder: Path) -> Path:
    while not os.path.lexists(folder) and folder != folder.parent:
        folder = folder.parent
    return folder


def _prepare_folder(folder: Path, label: str) -> Path:
    """`folder`, created when missing; OutputError when it cannot be."""
    found = _first_existing(folder)
    if os.path.lexists(found) and not found.is_dir():
        raise OutputError(f"{label}: {quote(found)} is a file, not a folder")
    missing = []
    at = folder
    while at != found and at != at.parent:
        missing.append(at)
        at = at.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputError(
            f"{label}: cannot create the folder {quote(folder)}: {_why(err)}"
        ) from None
    _created_folders.extend(missing)
    return folder


def remove_empty_created_folders() -> None:
    """Remove the folders this process created for outputs that stayed empty, deepest
    first: a run refused, stopped or timed out after its output checks leaves no
    empty folder behind (the CLI calls this as it exits). A folder holding anything,
    whoever put it there, stays."""
    for folder in sorted(set(_created_folders), key=lambda f: len(f.parts), reverse=True):
        try:
            os.rmdir(folder)
        except OSError:
            pass
    _created_folders.clear()


def _why(err: OSError) -> str:
    return err.strerror or str(err)


def _check_target(path: Path, label: str) -> None:
    if "\0" in str(path):
        raise OutputError(f"{label}: the path holds a NUL character")
    if not path.name or path.name in (".", ".."):
        raise OutputError(f"{label}: expected a file name, not a folder")
    try:
        st = os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return
    except OSError as err:
        raise OutputError(f"{label}: {_why(err)}") from None
    if stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{label}: is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise OutputError(f"{label}: is not a regular file")


def _new_temporary(folder: Path, name: str, suffix: str, label: str, directory: bool) -> Path:
    prefix = f".{name[:NAME_PART_MAX]}{TMP_MARKER}{os.getpid()}."
    try:
        if directory:
            tmp = Path(tempfile.mkdtemp(prefix=prefix, suffix=suffix, dir=folder))
        else:
            fd, name_ = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=folder)
            tmp = Path(name_)
            try:
                os.fchmod(fd, file_mode())
            finally:
                os.close(fd)
    except OSError as err:
        raise OutputError(f"{label}: cannot write in {quote(folder)}: {_why(err)}") from None
    _live.add(tmp)
    return tmp


def _preflight(path: Path, option: str | None) -> tuple[Path, str]:
    label = _label(path, option)
    _check_target(path, label)
    folder = _prepare_folder(path.parent, label)
    limit = _name_max(folder)
    if len(os.fsencode(path.name)) > limit:
        raise OutputError(f"{label}: the file name is too long (over {limit} bytes)")
    _sweep_once(folder)
    return folder, label


def check_writable(path: str | Path, option: str | None = None) -> Path:
    """Check, before any work, that `path` can be written; OutputError (one line) if not.

    It meets every check the write will meet: the path is not a folder nor
    under a file, its name fits, and a temporary can be created beside it
    (created, then removed). A missing parent folder is created.
    """
    path = Path(path)
    folder, label = _preflight(path, option)
    _remove(_new_temporary(folder, path.name, path.suffix, label, directory=False))
    return path


def make_folder(folder: str | Path, option: str | None = None) -> Path:
    """Create `folder` and its missing parents (0777 less the umask); OutputError if it cannot."""
    folder = Path(folder)
    return _prepare_folder(folder, _label(folder, option))


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | Path, option: str | None = None) -> Iterator[Path]:
    """Yield a temporary path to write; on success it becomes `path`, else it is removed.

    An OSError while writing (a full disk, say) becomes one OutputError line;
    the old file at `path` is left as it was.
    """
    path = Path(path)
    folder, label = _preflight(path, option)
    tmp = _new_temporary(folder, path.name, path.suffix, label, directory=False)
    try:
        yield tmp
        os.chmod(tmp, file_mode())
        _fsync(tmp)
        os.replace(tmp, path)
        _live.discard(tmp)
    except OutputError:
        _remove(tmp)
        raise
    except OSError as err:
        _remove(tmp)
        if err.errno == errno.ENOENT and not tmp.parent.exists():
            raise OutputError(f"{label}: its folder vanished while writing") from None
        raise OutputError(f"{label}: cannot write: {_why(err)}") from None
    except BaseException:
        _remove(tmp)
        raise


@contextmanager
def temporary_folder(folder: str | Path, name: str) -> Iterator[Path]:
    """A private staging folder of this tool's naming inside `folder`, removed on exit.

    It holds plain files only (what `_remove` can take away); move them out to keep them.
    """
    folder = Path(folder)
    tmp = _new_temporary(folder, name, "", quote(folder), directory=True)
    try:
        yield tmp
    finally:
        _remove(tmp)


def write_bytes_atomic(path: str | Path, data: bytes, option: str | None = None) -> Path:
    """Write `data` to `path` atomically; returns the path."""
    with atomic_path(path, option) as tmp:
        tmp.write_bytes(data)
    return Path(path)
