"""Is every planted fault caught, on every scene it changes, at every spp?

For each scene, spp and planted fault (`tracer.faults`) whose feature the scene
declares, the faulted tracer image is first compared with the correct one: a
fault that changes the feature's mask by less than `AFFECTED_DELTA_E` (a
shadow fault on a scene whose shadows fall on no primitive of that kind, say)
has nothing to catch there. Every other pair is run through the conformance
verdict, and the fault is caught when the feature's verdict fails.

    python -m harness.fault_catch [SCENES...] [--spp 16 64 256] [--fault F ...]

prints one line per fault and spp (caught / affected) and every miss; exit 1
when any fault was missed.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import tracer

from .conform import SUITE_SEED, conform_scene, select_scenes
from .feature_masks import feature_mask
from .metrics import compare_images
from .suite import suite_dir

# fault -> the feature whose verdict must catch it
FAULT_FEATURE: dict[str, str] = {
    "flip-winding": "triangle",
    "no-inverse-square": "point-light",
    "half-pixel-camera": "camera",
    **{f"shadow-ignores-{kind}": "shadow" for kind in tracer.scene.KIND_CODE},
    "wrong-cylinder-axis": "cylinder-infinite",
    "unmirrored-reflection": "reflection",
    "lights-2pct-bright": "point-light",
}
# A fault changes a scene when its image differs from the correct one by at
# least this Delta E mean inside the feature's mask (the harness-power issue's
# threshold: the gate's own 0.05).
AFFECTED_DELTA_E = 0.05
DEFAULT_SPPS = (16, 64, 256)


@dataclass(frozen=True)
class Trial:
    scene: str
    fault: str
    spp: int
    change: float  # Delta E mean of faulted against correct inside the mask
    affected: bool
    caught: bool | None  # None where the fault was not affecting the scene
    failures: tuple[str, ...] = ()


def _change(scene: tracer.Scene, fault: str, spp: int, correct: tracer.RenderResult) -> float:
    faulted = tracer.render(scene, spp=spp, seed=SUITE_SEED, faults=[fault])
    feature = FAULT_FEATURE[fault]
    mask = feature_mask(feature, correct) | feature_mask(feature, faulted)
    metrics = compare_images(faulted.image, correct.image, scene.gate.exposure).metrics(mask)
    return 0.0 if metrics.pixels == 0 else metrics.delta_e_mean


def trials(
    scenes: Iterable[tracer.Scene],
    spps: Sequence[int] = DEFAULT_SPPS,
    faults: Sequence[str] = tuple(FAULT_FEATURE),
    on_trial: Callable[[Trial], None] | None = None,
) -> list[Trial]:
    """Every (scene, spp, fault) whose feature the scene declares, judged."""
    out = []
    for scene in scenes:
        for spp in spps:
            correct = tracer.render(scene, spp=spp, seed=SUITE_SEED)
            for fault in faults:
                feature = FAULT_FEATURE[fault]
                if feature not in scene.info.features:
                    continue
                change = _change(scene, fault, spp, correct)
                caught, failures = None, ()
                if change >= AFFECTED_DELTA_E:
                    verdict = conform_scene(scene, spp=spp, faults=[fault]).verdicts[feature]
                    caught, failures = not verdict.passed, verdict.failures
                trial = Trial(
                    str(scene.path), fault, spp, change, caught is not None, caught, failures
                )
                out.append(trial)
                if on_trial:
                    on_trial(trial)
    return out


def summary(results: Sequence[Trial]) -> list[str]:
    """One line per fault and spp, then one per miss."""
    lines = []
    keys = sorted({(t.fault, t.spp) for t in results})
    for fault, spp in keys:
        mine = [t for t in results if t.fault == fault and t.spp == spp]
        affected = [t for t in mine if t.affected]
        caught = sum(bool(t.caught) for t in affected)
        lines.append(
            f"{fault:34s} {spp:4d} spp: caught {caught}/{len(affected)} affected "
            f"({len(mine) - len(affected)} unaffected)"
        )
    for t in results:
        if t.affected and not t.caught:
            lines.append(f"MISSED {t.fault} at {t.spp} spp on {t.scene} (change dE {t.change:.3f})")
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.fault_catch", description=__doc__)
    parser.add_argument("scenes", nargs="*", help="scene files or folders (default: the suite)")
    parser.add_argument("--spp", type=int, nargs="+", default=list(DEFAULT_SPPS))
    parser.add_argument("--fault", action="append", choices=sorted(FAULT_FEATURE))
    args = parser.parse_args(argv)
    scenes = select_scenes(args.scenes or [suite_dir()])
    results = trials(scenes, args.spp, args.fault or tuple(FAULT_FEATURE))
    for line in summary(results):
        print(line)
    affected = [t for t in results if t.affected]
    caught = sum(bool(t.caught) for t in affected)
    print(f"caught {caught} of {len(affected)} affected trials ({len(results)} in all)")
    return 0 if caught == len(affected) else 1


if __name__ == "__main__":
    sys.exit(main())
