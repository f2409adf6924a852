"""Which renderer a failed verdict is wrong about: the oracle judges each side alone.

A verdict that fails says the tracer and the reference differ inside a
feature's mask by more than their noise explains; it does not say which one
is wrong. The float64 oracle (`harness.oracle`) renders the scene at its own
size with two independent seeds, which make an `Estimate` like the other two
(image, noise replica; the masks are the union of the other two sides', so
each feature is judged inside the same pixels as in the failed verdict).
Then the verdict's own tests (`harness.noise_gate`: the bias inside the mask
and the Delta E that noise cannot explain) judge the tracer against the
oracle and the reference against the oracle, feature by feature.

The oracle sides with the tracer when the tracer passes every failed feature
against it and the reference fails at least one: the reference diverges
there (Mitsuba's float32 ray offset leaking light into contact shadows, far
from the origin, ...). Every other outcome leaves the failure standing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

import tracer
from tracer.scene import Mesh, Triangle

from .conform import (
    Estimate,
    judge_feature,
    judge_pair,
    reference_estimate,
    reference_halves,
    tracer_estimate,
)
from .noise_gate import halves_replica
from .oracle import in_scope, render_oracle, triangle_count

# The oracle's spp in each of its two renders, tried in turn while both sides
# pass against it (undecided): its own noise is what hides a small divergence.
# On the three shadow false alarms of the 300-scene run of seed
# 7678975442148637682, 64 decided two (the reference's bias +4.6%, z 15) and
# left a contact shadow undecided (+0.89%), which 256 decided (z 11.5); the
# tracer's bias against the oracle stayed under z 1.1 at both.
ORACLE_SPPS = (64, 256)
# A step past the first of ORACLE_SPPS is taken only while the oracle's work,
# pixels x spp x primitives x max_depth (both renders), stays under this: about
# five minutes of numpy on this project's 2-core machine, loaded. scene-0257 of
# that run (80 x 120 pixels, 2,048 triangles, depth 3) is 3e10 at 256 spp, which
# it needed (332 s); a depth-8 scene of 2,254 triangles at 90 x 120 is 1e11.
ORACLE_WORK_MAX = 4e10
# The seeds of the oracle's two renders.
ORACLE_SEEDS = (0, 1)
# The name a whole-image failure goes by among the failed features.
IMAGE = "image"


@dataclass(frozen=True)
class Arbitration:
    """The failed features of one scene at one spp, judged side by side against the oracle."""

    spp: int
    features: tuple[str, ...]
    tracer_failures: tuple[str, ...]  # the tracer's verdict against the oracle
    reference_failures: tuple[str, ...]  # the reference's verdict against the oracle
    in_scope: bool = True  # False: the oracle cannot render the scene (too many triangles)

    @property
    def sides_with(self) -> str:
        """'tracer', 'reference', 'neither', 'undecided' (both pass), or 'out of scope'."""
        if not self.in_scope:
            return "out of scope"
        if not self.tracer_failures:
            return "tracer" if self.reference_failures else "undecided"
        return "neither" if self.reference_failures else "reference"


def oracle_estimate(renders: tuple[np.ndarray, np.ndarray], sides: Sequence[Estimate]) -> Estimate:
    """The oracle's two renders as an estimate (their mean and replica), with the
    union of the sides' masks."""
    a, b = renders
    image = ((a.astype(np.float64) + b) / 2.0).astype(np.float32)
    first, second = sides
    return Estimate(
        image,
        halves_replica(a, b),
        (a, b),
        first.kinds | second.kinds,
        first.shadowed | second.shadowed,
        first.reflected | second.reflected,
    )


def _failures(scene: tracer.Scene, side: Estimate, oracle: Estimate, features) -> tuple:
    """The verdict of `side` against the oracle on `features` ('image': the whole image)."""
    j = judge_pair(scene, side, oracle, flip=False)
    out: list[str] = []
    for feature in features:
        if feature == IMAGE:
            out += [f"{IMAGE}: {f}" for f in j.judge(None)[-1]]
        else:
            out += judge_feature(feature, j).failures
    return tuple(out)


def arbitrate(
    scene: tracer.Scene,
    failed: dict[int, Sequence[str]],
    oracle_spps: Sequence[int] = ORACLE_SPPS,
) -> list[Arbitration]:
    """For each spp of `failed` (spp -> its failed features, `IMAGE` for the whole
    image), the arbitration, with the oracle at each of `oracle_spps` in turn until
    one decides. The tracer and the reference are the estimates the verdict judged
    (the reference from the cache), made once for every step.
    """
    if not in_scope(scene):
        return [Arbitration(spp, tuple(f), (), (), in_scope=False) for spp, f in failed.items()]
    sides = {
        spp: (
            tracer_estimate(scene, spp)[0],
            reference_estimate(scene, reference_halves(scene, spp))[0],
        )
        for spp in failed
    }
    for step, oracle_spp in enumerate(oracle_spps):
        if step > 0 and oracle_work(scene, oracle_spp) > ORACLE_WORK_MAX:
            break  # left undecided: a failure the oracle could not afford to settle
        out = _arbitrate_at(scene, failed, sides, oracle_spp)
        if verdict(out) != "undecided":
            break
    return out


def oracle_work(scene: tracer.Scene, spp: int) -> float:
    """The oracle's cost of one arbitration at `spp`, in ray-primitive tests (roughly)."""
    pixels = scene.camera.width * scene.camera.height
    analytic = sum(not isinstance(o, Mesh | Triangle) for o in scene.objects)
    primitives = triangle_count(scene) + analytic
    return 2.0 * pixels * spp * primitives * scene.render.max_depth


def _arbitrate_at(
    scene: tracer.Scene, failed: dict[int, Sequence[str]], sides: dict, oracle_spp: int
) -> list[Arbitration]:
    """The arbitrations with the oracle at `oracle_spp`; `sides` holds, per spp, the
    tracer's and the reference's estimates."""
    renders = tuple(
        render_oracle(scene, spp=oracle_spp, seed=s).astype(np.float32) for s in ORACLE_SEEDS
    )
    out = []
    for spp, features in failed.items():
        mine, theirs = sides[spp]
        oracle = oracle_estimate(renders, (mine, theirs))
        out.append(
            Arbitration(
                spp,
                tuple(features),
                _failures(scene, mine, oracle, features),
                _failures(scene, theirs, oracle, features),
            )
        )
    return out


def verdict(arbitrations: Sequence[Arbitration]) -> str:
    """One scene's outcome over its failed spps: 'tracer' only when every one says so."""
    sides = {a.sides_with for a in arbitrations}
    return sides.pop() if len(sides) == 1 else "mixed: " + ", ".join(sorted(sides))
