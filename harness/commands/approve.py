"""`tracer approve SCENE... --refs DIR`: render chosen references again and approve them.

The one approval path. For each scene named (a file, or a suite scene's name), the
tracer's golden digests are rendered (`harness.digests`: every image mode and variant)
and its Mitsuba references rendered again (the cache entry replaced), then written:
the references into the store DIR (`harness.reference_store`), the digests into
`--digests FILE` (default DIR/digests.json), keeping the other scenes' entries. What
changed is printed first: each digest entry, and each reference half's settings and
pixels. Nothing is written outside the folders the user names, and never into the
installed package; a digest change needs `--reason`, kept in the file's note.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from tracer.atomic import quote

from ..conform import REFERENCE_SAMPLER, reference_halves, select_scenes
from ..errors import UsageError
from ..output_dir import OutputFolder, claim_folder
from ..reference_store import WRITER, ReferenceStore, entry_files, read_existing
from ..suite import suite_dir
from .refs import entry_names, half_lines, render_halves, write_entries

DIGEST_FILE = "digests.json"
# The folders of the installed packages: approval never writes into them.
_PACKAGES = [Path(__file__).resolve().parents[2] / n for n in ("tracer", "reference", "harness")]


def resolve_scenes(names: Sequence[str]) -> list[Path]:
    """Each SCENE as a file: a path, else the suite scene (scenes/ or bench/) of that name."""
    suite = sorted(suite_dir().glob("*.toml")) + sorted((suite_dir() / "bench").glob("*.toml"))
    out = []
    for name in names:
        if Path(name).is_file():
            out.append(Path(name))
            continue
        match = [p for p in suite if name in (p.name, p.stem)]
        if not match:
            raise UsageError(f"SCENE '{name}': no such file and no suite scene of that name")
        out += match
    return out


def _digest_key(path: Path, name: str) -> str:
    """The scene's name in a digest file: its path in the checkout, else its store name."""
    from ..digests.grid import scene_key

    try:
        return scene_key(path)
    except ValueError:
        return name


def _digest_target(folder: OutputFolder, digests: str | Path | None) -> Path:
    path = Path(digests) if digests is not None else folder.path / DIGEST_FILE
    target = path.resolve()
    if any(target.is_relative_to(p) for p in _PACKAGES):
        raise UsageError(f"--digests {quote(path)}: inside the installed package; name a folder")
    from ..digests.library import check_library

    check_library(path)  # a file there that is no digest file is refused before the renders
    return path


def _digest_changes(paths, names, target: Path, reason: str):
    """The approved digest file's content (None: unchanged), after printing what changed."""
    from ..digests.check import Scan, approved_library, disagreement_lines, long_side, pending
    from ..digests.library import note_lines
    from ..digests.run import render_scene

    scan = Scan()
    for path, name in zip(paths, names, strict=True):
        results = render_scene(path, long_side(False))
        scan.digests[_digest_key(path, name)] = {m: r.digest for m, r in results.items()}
        scan.disagreements += [(name, m, d) for m, r in results.items() for d in r.disagreements]
    for line in disagreement_lines(scan):
        print(line)
    changes, digests = pending(scan, target, False, partial=True)
    for line in note_lines(changes):
        print(f"digest {line}")
    return approved_library(changes, digests, False, reason), len(changes)


def _reference_lines(old: ReferenceStore | None, name: str, record: dict, refs) -> list[str]:
    if old is None or name not in old.entries:
        return [f"reference {name}: new entry"]
    lines = []
    for i, (a, b) in enumerate(zip(old.entries[name]["halves"], record["halves"], strict=False)):
        lines += half_lines(i, a, b, old.read_half(a), refs[i])
    return [f"reference {name}: {line}" for line in lines] or [f"reference {name}: unchanged"]


def approve(
    scenes: Sequence[str],
    refs: str | Path,
    reason: str = "",
    digests: str | Path | None = None,
    allow_outside: bool = False,
) -> int:
    """Approve `scenes`: references into the store `refs`, digests into `digests`.

    Returns how many digest entries and reference halves changed."""
    paths = resolve_scenes(scenes)
    loaded = select_scenes(paths, allow_outside=allow_outside)
    folder = claim_folder(refs, "--refs")
    target = _digest_target(folder, digests)
    entries = read_existing(folder.path)
    old = ReferenceStore(folder.path) if entries else None
    names = [
        (old.find(p) if old else None) or n for p, n in zip(paths, entry_names(paths), strict=True)
    ]
    library, digest_count = _digest_changes(paths, names, target, reason)  # before Mitsuba
    files, changed = {}, 0
    for name, scene in zip(names, loaded, strict=True):
        halves = render_halves(scene, refresh=True)
        record, data = entry_files(name, scene, reference_halves(scene), halves, REFERENCE_SAMPLER)
        lines = _reference_lines(old, name, record, halves)
        changed += sum(not line.endswith("unchanged") for line in lines)
        for line in lines:
            print(line)
        entries[name], files = record, files | data
    write_entries(folder, entries, files)
    print(f"store {quote(folder.path)}: {len(names)} entries approved")
    if library is not None:
        _write_digests(folder, target, library)
        print(f"wrote {quote(target)} ({digest_count} digest entries changed)")
    else:
        print("no digest changed")
    return changed + digest_count


def _write_digests(folder: OutputFolder, target: Path, library) -> None:
    """Into the store through its manifest when the file lies there, else in place."""
    if target.resolve().parent == folder.path.resolve():
        folder.write_files({target.name: library.to_text().encode()}, WRITER)
        return
    from ..digests.library import save

    save(library, target)
