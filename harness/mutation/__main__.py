"""`python -m harness.mutation [--count N] [--seed S] [--json FILE]`: the mutation score.

Draws a seed (printed) unless given, takes seeded random mutants of tracer/src until
N of them compiled, builds each in its own folder (never the installed package) and
runs the stages (stages.py) until one kills it. Survivors are rendered on generated
scenes too; those with no visible effect are listed for review as equivalents
(equivalents.toml). Prints a line per mutant and the score with its Wilson 95%
lower bound; exit 0 when score >= 95% and bound >= 90%, 1 otherwise, 2 on bad usage.
"""

from __future__ import annotations

import argparse
import secrets
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from .build import REPO
from .run import Outcome, Run, Session, mutants_checked, sample, save

SCORE_MIN, LOWER_BOUND_MIN = 0.95, 0.90  # the targets
# Judged equivalents may be at most this share of the compiling sample: more would
# say the operators or the sites are wrong, not that the suite is strong.
EQUIVALENT_SHARE_MAX = 0.15
DEFAULT_COUNT = 200


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m harness.mutation", description=__doc__)
    p.add_argument("--count", type=int, default=DEFAULT_COUNT, help="compiling mutants")
    p.add_argument("--seed", type=int, help="the sample's seed (default: drawn, printed)")
    p.add_argument("--json", default=str(REPO / "build" / "mutation.json"), help="results")
    p.add_argument("--work", default=str(REPO / "build" / "mutation"), help="build folder")
    p.add_argument("--key", action="append", help="only this mutant (repeatable)")
    return p


def _line(i: int, n: int, o: Outcome) -> str:
    where = f"{o.file}:{o.line} {o.function}: {o.original or o.operator} -> {o.replacement!r}"
    what = o.status.upper() + (f" by {o.stage}" if o.stage else "")
    tail = f" ({o.reason})" if o.reason else ""
    moved = f" [moved: {', '.join(o.changed[:3])}]" if o.status != "killed" and o.changed else ""
    return f"[{i}/{n}] {what:<20} {where} {o.seconds:.0f} s{tail}{moved}"


def _summary(run: Run) -> list[str]:
    t, (score, low) = run.tally(), run.score()
    lines = [
        f"seed {run.seed}: {t['killed']} killed, {t['survived']} survived, "
        f"{t['equivalent']} equivalent, {t['uncompilable']} did not compile "
        f"({run.sites} sites), {run.seconds / 60:.0f} min",
        f"score {score:.1%} (Wilson 95% lower bound {low:.1%}); "
        f"targets {SCORE_MIN:.0%} and {LOWER_BOUND_MIN:.0%}",
    ]
    lines += [f"  survivor: {o.key}  {o.text}" for o in run.outcomes if o.status == "survived"]
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.count < 1:
        print(f"{_parser().prog}: error: --count {args.count}: at least 1", file=sys.stderr)
        return 2
    try:
        mutants = mutants_checked()
    except ValueError as err:
        print(f"{_parser().prog}: error: {err}", file=sys.stderr)
        return 2
    seed = args.seed if args.seed is not None else secrets.randbits(63)
    print(f"mutation seed {seed} ({len(mutants)} sites)", flush=True)
    print(f"generated scenes for survivors: seed {seed % 1_000_003}", flush=True)
    order = sample(mutants, seed)
    if args.key:
        order = [m for m in mutants if m.key in set(args.key)]
    run = Run(seed, args.count, len(mutants), generated_seed=seed % 1_000_003)
    start = time.perf_counter()
    session = Session(Path(args.work).resolve(), run, lambda s: print(s, flush=True))
    try:
        session.baseline()
        compiled = 0
        for m in order:
            if compiled >= args.count:
                break
            o = session.judge(m)
            run.outcomes.append(o)
            compiled += o.status != "uncompilable"
            run.seconds = time.perf_counter() - start
            if o.status != "uncompilable":
                print(_line(compiled, args.count, o), flush=True)
            save(run, Path(args.json))
    except KeyboardInterrupt:
        print("interrupted: the results so far are saved", file=sys.stderr)
        save(run, Path(args.json))
        return 130
    print("\n".join(_summary(run)))
    print(f"wrote {args.json}")
    score, low = run.score()
    t = run.tally()
    compiled = t["killed"] + t["survived"] + t["equivalent"]
    if compiled and t["equivalent"] > EQUIVALENT_SHARE_MAX * compiled:
        share = t["equivalent"] / compiled
        print(f"equivalents are {share:.0%} of the sample, over {EQUIVALENT_SHARE_MAX:.0%}")
        return 1
    return 0 if score >= SCORE_MIN and low >= LOWER_BOUND_MIN else 1


if __name__ == "__main__":
    sys.exit(main())
