"""How the verdict does on scenes nobody tuned it to: false alarms and caught faults.

    python -m harness.gate_power [--seed S] [--count N] [--spp 16 64 256] [--faults]

draws a population of the scene generator's `small` profile (the seed is drawn
when not given, and printed first, so the figures can be reproduced), runs the
correct tracer through the conformance verdict at each spp and counts the
scenes whose verdict fails. Each failing scene is then put to the float64
oracle (`harness.arbiter`: the verdict's own tests, tracer against oracle and
reference against oracle, inside the failed features' masks): where the
oracle sides with the tracer, the reference diverges there (Mitsuba's own
floor, such as its float32 ray offset far from the origin or leaking light
into contact shadows) and the failure is a true one, of the reference; every
other failure is a false alarm. With
`--faults` it also plants every fault on every scene it changes
(`harness.fault_catch`) and counts the ones caught. Exit 1 on any false alarm
or missed fault.
"""

from __future__ import annotations

import argparse
import secrets
import sys
import tempfile
from collections.abc import Sequence

import tracer

from .arbiter import IMAGE, Arbitration, arbitrate, verdict
from .conform import SceneResult, conform_scene
from .fault_catch import summary, trials
from .scenegen import generate


def _failed_spps(scene: tracer.Scene, spps: Sequence[int]) -> dict[int, SceneResult]:
    """spp -> the failed verdict, for each spp whose verdict fails."""
    out = {}
    for spp in spps:
        result = conform_scene(scene, spp=spp)
        if not result.passed:
            out[spp] = result
    return out


def _failed_features(result: SceneResult) -> list[str]:
    image = [IMAGE] if any(f.startswith(f"{IMAGE}: ") for f in result.failures) else []
    return image + result.failed_features


def _describe(name: str, arbitrations: Sequence[Arbitration], outcome: str) -> str:
    label = "REFERENCE DIVERGES" if outcome == "tracer" else "FALSE ALARM"
    parts = []
    for a in arbitrations:
        tracer_side = "; ".join(a.tracer_failures) or "passes"
        reference_side = "; ".join(a.reference_failures) or "passes"
        parts.append(
            f"{a.spp} spp, {', '.join(a.features)} failed; against the oracle the tracer "
            f"{tracer_side[:200]}, the reference {reference_side[:200]}"
        )
    return f"{label} {name} (oracle sides with: {outcome}): " + " | ".join(parts)


def false_alarms(scenes: Sequence[tracer.Scene], spps: Sequence[int]) -> tuple[list, list]:
    """(false alarms, reference divergences): failed verdicts, told apart by the oracle
    judging each side alone inside the failed features' masks (`harness.arbiter`)."""
    alarms, divergences = [], []
    for i, scene in enumerate(scenes):
        failed = _failed_spps(scene, spps)
        if not failed:
            print(f"pass {scene.path.name} ({i + 1} of {len(scenes)})", flush=True)
            continue
        arbitrations = arbitrate(scene, {spp: _failed_features(r) for spp, r in failed.items()})
        outcome = verdict(arbitrations)
        which = divergences if outcome == "tracer" else alarms
        which.append((scene.path.name, sorted(failed), arbitrations))
        print(_describe(scene.path.name, arbitrations, outcome), flush=True)
    return alarms, divergences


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
        alarms, divergences = false_alarms(scenes, args.spp)
        print(
            f"false alarms: {len(alarms)} of {len(scenes)} scenes at spp {args.spp}; "
            f"{len(divergences)} more failed where the oracle sides with the tracer "
            "(the reference diverges)"
        )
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
