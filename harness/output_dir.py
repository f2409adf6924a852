"""Output folders: a folder the tool writes is claimed only when it holds nothing of others.

A folder is accepted when it is absent or empty, or when every file in it (in
its subfolders too) is listed in its manifest `.tracer-manifest.json` with the
size and sha256 a tracer command wrote; the tool's own temporaries (see
`tracer.atomic`) are accepted too, and empty subfolders. Anything else, a file
given as the folder included, is refused with one line naming the folder and
one such file (a `UsageError`: exit 2). The manifest records, per file, the
command that wrote it, so a command replaces and removes only its own files.

A file is installed in three steps that each leave the folder claimable when
interrupted: its data is written into a staging folder of the tool's naming,
the manifest is rewritten to accept both its old and new contents, the file is
renamed into place, and the manifest is rewritten with the new contents only.
A file that is already there is replaced only when the manifest lists it with
its present contents (`not_ours`); entries of files that are gone are dropped.

Every read-change-save of a manifest holds an exclusive `flock` on the folder
itself (`manifest_lock`), so two processes writing into one folder (a bench
and a hard-case table, two renders) both stay listed. The lock is on the
folder, not on a lock file: it adds no file, and nothing stale is left when a
process dies holding it. Where the filesystem has no locks the update goes on
unlocked: a lost entry then only makes the tool refuse, later, to replace a
file it wrote (exit 2), never replace one it did not.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import stat
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from tracer.atomic import (
    check_writable,
    file_mode,
    is_temporary,
    make_folder,
    quote,
    sweep_stale,
    temporary_folder,
    write_bytes_atomic,
)
from tracer.errors import OutputError

from .errors import UsageError

MANIFEST = ".tracer-manifest.json"
SCHEMA = "tracer-manifest"
SCHEMA_VERSION = 1
# What the one line refusing an existing file tells the user to do.
REMEDY = "remove it or choose another name"


def _version(path: Path) -> list:
    """[size, sha256] of a file's bytes, as the manifest lists them."""
    return [path.stat().st_size, hashlib.sha256(path.read_bytes()).hexdigest()]


@contextmanager
def manifest_lock(folder: Path) -> Iterator[None]:
    """Hold an exclusive flock on `folder` for the block (see the module docstring)."""
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        yield  # no folder to lock: the write that follows says why
        return
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:
            pass  # a filesystem without locks: an entry may be lost, never a file
        yield
    finally:
        os.close(fd)  # releases the lock


def not_ours(path: Path, listed: dict | None) -> str | None:
    """Why the file at `path` may not be replaced, or None (absent, or listed as it is).

    `listed` is its manifest entry (None: not listed). A link or a special file
    is never the tool's: it writes regular files only.
    """
    try:
        st = os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    if listed is None or not stat.S_ISREG(st.st_mode):
        return f"exists and tracer did not write it (it is not in the {MANIFEST} beside it)"
    if _version(path) not in listed["versions"]:
        return "changed since tracer wrote it"
    return None


class OutputFolder:
    """A claimed output folder and its manifest (relative POSIX path -> entry)."""

    def __init__(self, path: Path, option: str, files: dict[str, dict]) -> None:
        self.path = path
        self.option = option
        self.files = files

    @property
    def label(self) -> str:
        return f"{self.option} {quote(self.path)}"

    def _save(self) -> None:
        record = {"schema": SCHEMA, "schema_version": SCHEMA_VERSION, "files": self.files}
        text = json.dumps(record, indent=1, sort_keys=True) + "\n"
        write_bytes_atomic(self.path / MANIFEST, text.encode(), self.option)

    def write_files(self, files: Mapping[str, bytes], writer: str) -> list[Path]:
        """Write `files` (relative path -> bytes) into the folder, in order; record them."""
        with self.staging() as staging:
            staged = {}
            for i, (rel, data) in enumerate(files.items()):
                staged[rel] = staging / str(i)
                try:
                    staged[rel].write_bytes(data)
                except OSError as err:
                    why = err.strerror or err
                    raise OutputError(f"{self.label}: cannot write: {why}") from None
            return self.install(staged, writer)

    def staging(self):
        """A staging folder inside this one for files to `install` (removed on exit)."""
        return temporary_folder(self.path, "staging")

    def install(self, staged: Mapping[str, Path], writer: str) -> list[Path]:
        """Rename staged files into place (in the mapping's order) and record them.

        UsageError (nothing installed) when a target is there and not `not_ours`-free.
        """
        with manifest_lock(self.path):
            self.files = read_manifest(self.path, self.label)  # what others added meanwhile
            for rel in staged:
                why = not_ours(self.path / rel, self.files.get(rel))
                if why is not None:
                    raise UsageError(f"{self.option} {quote(self.path / rel)}: {why}; {REMEDY}")
            self.files = {
                rel: e
                for rel, e in self.files.items()
                if rel in staged or os.path.lexists(self.path / rel)
            }
            return self._install(staged, writer)

    def _install(self, staged: Mapping[str, Path], writer: str) -> list[Path]:
        versions = {rel: _version(src) for rel, src in staged.items()}
        for rel, version in versions.items():
            entry = self.files.get(rel, {"versions": []})
            old = [v for v in entry["versions"] if v != version]
            self.files[rel] = {"writer": writer, "versions": [*old, version]}
        self._save()
        targets = []
        try:
            for rel, src in staged.items():
                target = self.path / rel
                target.parent.mkdir(parents=True, exist_ok=True)
                os.chmod(src, file_mode())
                os.replace(src, target)
                targets.append(target)
        except OSError as err:
            raise OutputError(f"{self.label}: cannot write: {err.strerror or err}") from None
        for rel, version in versions.items():
            self.files[rel] = {"writer": writer, "versions": [version]}
        self._save()
        return targets

    def remove_stale(self, writer: str, keep: Iterable[str]) -> list[str]:
        """Remove files `writer` wrote here before that are not in `keep`, if unchanged."""
        keep = set(keep)
        with manifest_lock(self.path):
            self.files = read_manifest(self.path, self.label)
            removed = []
            for rel, entry in sorted(self.files.items()):
                if entry.get("writer") != writer or rel in keep:
                    continue
                path = self.path / rel
                if path.is_file() and not path.is_symlink():
                    if _version(path) not in entry["versions"]:
                        continue  # changed by someone else since: not ours to remove
                    path.unlink()
                del self.files[rel]
                removed.append(rel)
            if removed:
                self._save()
        return removed


def read_manifest(folder: Path, label: str) -> dict[str, dict]:
    path = folder / MANIFEST
    if not os.path.lexists(path):
        return {}
    bad = f"{label}: holds {MANIFEST} that is not a tracer manifest; use an empty or new folder"
    if not stat.S_ISREG(os.lstat(path).st_mode):
        raise UsageError(bad)
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        raise UsageError(bad) from None
    files = record.get("files") if isinstance(record, dict) else None
    if (
        record.get("schema") != SCHEMA
        or record.get("schema_version") != SCHEMA_VERSION
        or not isinstance(files, dict)
        or not all(
            isinstance(e, dict) and isinstance(e.get("versions"), list) for e in files.values()
        )
        or not all(_inside(rel) for rel in files)
    ):
        raise UsageError(bad)
    return files


def _inside(rel: str) -> bool:
    """Whether a manifest's name stays inside its folder: relative, no '..', no empty part."""
    parts = rel.split("/")
    return bool(rel) and not rel.startswith("/") and all(p not in ("", ".", "..") for p in parts)


def _foreign(folder: Path, files: dict[str, dict], prefix: str = "") -> str | None:
    """The first entry under `folder` that no tracer command wrote, or None."""
    sweep_stale(folder)
    for entry in sorted(os.scandir(folder), key=lambda e: e.name):
        rel = prefix + entry.name
        if (not prefix and entry.name == MANIFEST) or is_temporary(entry.name):
            continue
        if entry.is_dir(follow_symlinks=False):
            found = _foreign(Path(entry.path), files, rel + "/")
            if found is not None:
                return found
            continue
        listed = files.get(rel)
        if (
            listed is None
            or not entry.is_file(follow_symlinks=False)
            or _version(Path(entry.path)) not in listed["versions"]
        ):
            return rel
    return None


def claim_folder(path: str | Path, option: str) -> OutputFolder:
    """Claim `path` as an output folder (created when absent); UsageError when it is not ours.

    Parameters
    ----------
    path
        The folder.
    option
        The option that named it (``--report``), for the one-line error.
    """
    path = Path(path)
    label = f"{option} {quote(path)}"
    try:
        found = stat.S_ISDIR(os.stat(path).st_mode)
    except (FileNotFoundError, NotADirectoryError):
        found = None
    except OSError as err:
        raise UsageError(f"{label}: {err.strerror}") from None
    if found is False:
        raise UsageError(f"{label}: is a file, not a folder")
    if found is None:
        make_folder(path, option)
    files = read_manifest(path, label)
    try:
        found = _foreign(path, files)
    except OSError as err:
        raise UsageError(f"{label}: cannot read the folder: {err.strerror}") from None
    if found is not None:
        why = "changed since a tracer command wrote it" if found in files else "not in its manifest"
        raise UsageError(
            f"{label}: holds {quote(found)} ({why}); tracer writes only into an empty folder "
            f"or one of its own"
        )
    check_writable(path / MANIFEST, option)
    return OutputFolder(path, option, files)
