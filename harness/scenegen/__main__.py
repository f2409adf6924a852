"""`python -m harness.scenegen`: parse, dispatch, one line per scene.

The first line of output is always the seed (drawn when --seed is absent), so
any run can be reproduced. Exit status: 0 written; 2 bad usage (one line on
stderr, nothing written); 130 interrupted (every file is whole: atomic writes).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from harness.errors import UsageError
from tracer.atomic import quote
from tracer.errors import OutputError

from .folder import MANIFEST, claim
from .population import draw_seed, generate
from .profiles import PROFILES
from .scene import GeneratedScene

EXIT_OK, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 2, 130


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m harness.scenegen", description=__doc__.split("\n")[0])
    p.add_argument("--seed", type=int, help="the population's seed (default: drawn, printed)")
    p.add_argument("--count", type=int, default=10, help="scenes 0..N-1 (default 10)")
    p.add_argument("--out", required=True, help="folder to write (new, empty, or ours)")
    p.add_argument("--profile", default="small", choices=sorted(PROFILES))
    p.add_argument("--index", type=int, action="append", help="only scene I (repeatable)")
    p.add_argument("--quiet", action="store_true", help="print only the seed and the summary")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.seed is not None and args.seed < 0:
            raise UsageError(f"--seed: expected an integer >= 0, got {args.seed}")
        if args.count < 1:
            raise UsageError(f"--count: expected at least 1, got {args.count}")
        if args.index and min(args.index) < 0:
            raise UsageError(f"--index: expected an integer >= 0, got {min(args.index)}")
        claim(Path(args.out))  # before the seed is drawn and any scene generated
        seed = draw_seed() if args.seed is None else args.seed
        print(f"seed {seed} (profile {args.profile})", flush=True)

        def show(scene: GeneratedScene) -> None:
            if not args.quiet:
                r = scene.record
                w, h = r["size"]
                print(f"{r['file']}  {w}x{h} {r['spp']} spp  {' '.join(scene.features)}")

        start = time.perf_counter()
        paths = generate(seed, args.count, args.profile, args.out, args.index, show)
        seconds = time.perf_counter() - start
        print(
            f"wrote {len(paths)} scenes to {quote(args.out)} in {seconds:.1f} s "
            f"({seconds / len(paths):.3f} s a scene); manifest {quote(Path(args.out) / MANIFEST)}"
        )
        return EXIT_OK
    except (UsageError, OutputError) as err:
        print(f"python -m harness.scenegen: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
