"""`python -m harness.digests [--update --reason TEXT] [--full] [--scene S ...]`.

Renders every suite scene in every image mode and variant (harness/digests/grid.py)
and checks the digests against tests/golden/digests.json (reduced size, what CI
checks) or, with --full, tests/golden/digests-full.json (each scene at its own
size). --update approves the renders: it rewrites the file, and prints and keeps
the note of what changed (scene, mode, arrays, pixels) with the reason.

Exit status: 0 all match (or the file was updated), 1 a digest differs or a
variant changed the bytes, 2 bad usage, 130 interrupted (nothing written).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import tracer
from harness.errors import UsageError
from tracer.atomic import quote

from .check import approve, check_lines, disagreement_lines, pending, scan, select_scenes
from .library import check_library, default_file, grid_digest, load, note_lines


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m harness.digests",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--update", action="store_true", help="approve: rewrite the digest file")
    p.add_argument("--reason", default="", help="why the digests changed (needed to update)")
    p.add_argument("--full", action="store_true", help="each scene at its own size")
    p.add_argument("--scene", nargs="+", default=[], help="only these suite scenes")
    p.add_argument("--file", type=Path, help="the digest file (default: tests/golden/...)")
    p.add_argument(
        "--plant-fault",
        action="append",
        default=[],
        metavar="F",
        help="render with a planted fault (check only): shows a change is caught",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="no line per scene")
    p.add_argument("--times", action="store_true", help="a line per scene x mode: its CPU time")
    return p


def _run(args: argparse.Namespace) -> int:
    if args.plant_fault and args.update:
        raise UsageError("--plant-fault: never with --update (a fault is not approvable)")
    for fault in args.plant_fault:
        if fault not in tracer.FAULTS:
            raise UsageError(f"--plant-fault: unknown fault '{fault}'")
    paths = select_scenes(args.scene)
    path = args.file or default_file(args.full)
    check_library(path)  # before the renders: --update replaces only a digest file

    def on_scene(key, results, seconds):
        if not args.quiet:
            renders = sum(len(r.variants) for r in results.values())
            cpu = sum(r.cpu_seconds for r in results.values())
            print(
                f"{key}: {len(results)} modes, {renders} renders, {seconds:.2f} s, CPU {cpu:.2f} s"
            )
        if args.times:
            for mode, r in results.items():
                print(f"  {mode}: {len(r.variants)} renders, CPU {r.cpu_seconds:.3f} s")
        sys.stdout.flush()

    s = scan(paths, args.full, args.plant_fault, on_scene)
    entries = sum(len(m) for m in s.digests.values())
    print(f"{len(s.digests)} scenes, {s.renders} renders in {s.seconds:.1f} s")
    print(f"grid digest {grid_digest(s.digests)} over {entries} scene x mode entries")
    if args.update:
        for line in disagreement_lines(s):
            print(line)
        changes, digests = pending(s, path, args.full, bool(args.scene))
        for line in note_lines(changes):
            print(line)
        written = approve(changes, digests, path, args.full, args.reason)
        print(
            f"wrote {quote(written)} ({len(changes)} changed)" if written else "no digest changed"
        )
        return 0
    lines = check_lines(s, load(path), args.full)
    for line in lines:
        print(line)
    print("digests match" if not lines else f"FAILED: {len(lines) - 1} problems")
    return 1 if lines else 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _run(args)
    except UsageError as err:
        print(f"python -m harness.digests: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
