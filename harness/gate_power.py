"""How the verdict does on scenes nobody tuned it to: false alarms and caught faults.

    python -m harness.gate_power [--seed S] [--count N] [--spp 16 64 256] [--faults]

draws a population of the scene generator's `small` profile (the seed is drawn
when not given, and printed first, so the figures can be reproduced), runs the
correct tracer through the conformance verdict at each spp and counts the
verdicts that fail (each one a false alarm: the tracer is correct), then with
`--faults` plants every fault on every scene it changes (`harness.fault_catch`)
and counts the ones caught. Exit 1 on any false alarm or missed fault.
"""

from __future__ import annotations

import argparse
import secrets
import sys
import tempfile
from collections.abc import Sequence

import tracer

from .conform import conform_scene
from .fault_catch import summary, trials
from .scenegen import generate


def false_alarms(scenes: Sequence[tracer.Scene], spps: Sequence[int]) -> list[tuple[str, list]]:
    """(scene, spp, failures) for every pair whose correct render fails, printed as found."""
    alarms = []
    for scene in scenes:
        for spp in spps:
            result = conform_scene(scene, spp=spp)
            if not result.passed:
                alarms.append((f"{scene.path.name} at {spp} spp", list(result.failures)))
                print(f"FALSE ALARM {alarms[-1][0]}: " + "; ".join(result.failures), flush=True)
    return alarms


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.gate_power", description=__doc__)
    parser.add_argument("--seed", type=int, help="the population's seed (default: drawn)")
    parser.add_argument("--count", type=int, default=300)
    parser.add_argument("--spp", type=int, nargs="+", default=[16, 64, 256])
    parser.add_argument("--faults", action="store_true", help="also plant every fault")
    args = parser.parse_args(argv)
    seed = secrets.randbits(63) if args.seed is None else args.seed
    print(f"seed {seed} (profile small, {args.count} scenes, spp {args.spp})", flush=True)
    with tempfile.TemporaryDirectory(prefix="gate-power-") as folder:
        paths = generate(seed, args.count, "small", folder)
        scenes = [tracer.load_scene(p) for p in paths]
        alarms = false_alarms(scenes, args.spp)
        pairs = len(scenes) * len(args.spp)
        print(f"false alarms: {len(alarms)} of {pairs} correct (scene, spp) verdicts")
        missed = 0
        if args.faults:
            results = trials(scenes, args.spp)
            for line in summary(results):
                print(line)
            affected = [t for t in results if t.affected]
            missed = sum(not t.caught for t in affected)
            print(f"faults caught: {len(affected) - missed} of {len(affected)} affected trials")
    return 1 if alarms or missed else 0


if __name__ == "__main__":
    sys.exit(main())
