"""The expected figure of every hard case in every column, each with its reason.

One row per case, in table order: tracer, tutorial, tutorial-skip-self,
robust-epsilon, Mitsuba (`record.COLUMNS`). `gates.check` fails the run on any
figure outside its entry, so a change in any numerics mode, or a different
Mitsuba, shows as a failure naming case, column, figure and range.

Where the entries come from, in order of preference:

- the model: the tracer's column is the case's own tolerance (zero where the
  truth is exact, else derived from the precision of the query in the case's
  module); closed forms (every ray, no ray, the chord count of a mirror);
- measured on the correct tracer, gated exactly (`measured`): the textbook
  modes compute in IEEE float32/float64 in a fixed order on fixed seeded rays,
  with no contraction into FMA (-ffp-contract=off in CMakeLists.txt), so the
  same count comes out on every run and machine; any change is a change of
  an algorithm, and is approved by editing the entry with its reason;
- Mitsuba's column, measured with `MITSUBA_MEASURED`: exactly where it is 0,
  else within `MITSUBA_CPU_BAND` (its kernels depend on the host CPU); a
  different Mitsuba fails the gate as a whole until it is re-measured.

No entry is ever widened to make a run pass.
"""

from __future__ import annotations

import numpy as np

from . import cylinders, mirrors
from .gates import WITHIN_CASE_TOLERANCE, Expect, exactly, no_figure
from .record import COLUMNS, per_million

# The Mitsuba (version, variant) the Mitsuba column was measured with.
MITSUBA_MEASURED = ("3.9.1", "llvm_ad_rgb")
# The fixed epsilon of the tutorial and robust-epsilon modes, in t of a unit
# direction: `kTutorialEpsilon` of tracer/src/spawn.h.
TUTORIAL_EPSILON = 1e-4

_DETERMINISTIC = (
    "gated exactly: fixed seeded rays, IEEE arithmetic in a fixed order without FMA "
    "contraction, so the figure repeats bit for bit"
)


def measured(value: float, why: str) -> Expect:
    """A figure measured on the correct tracer in a textbook mode, gated exactly."""
    return exactly(value, f"measured: {why}; {_DETERMINISTIC}")


# Mitsuba's LLVM kernels and Embree's are chosen by the host CPU's instruction set, so
# on another CPU a few of its rays land otherwise: its nonzero figures hold within this
# relative band; where it is right on every ray (0), it must stay so. The reference's
# column, never the tracer's. Measured on two machines of this workplace: the values
# below (an earlier CPU) and, on an AMD EPYC with AVX2 and no AVX-512, coplanar-floors
# 1.667e-07 (+15.8%) and occluder-near-light-1e-3 1.35 (-12.9%), every other figure the
# same; 10% failed there, so the band covers the spread seen with room to spare.
MITSUBA_CPU_BAND = 0.25


def mitsuba(value: float, why: str = "right on every ray") -> Expect:
    """A figure measured with Mitsuba `MITSUBA_MEASURED`: exactly 0, else within
    `MITSUBA_CPU_BAND` of the measured value."""
    version, variant = MITSUBA_MEASURED
    reason = f"Mitsuba {version} ({variant}) measured: {why}"
    if value == 0:
        return exactly(value, reason)
    lo, hi = sorted((value * (1 - MITSUBA_CPU_BAND), value * (1 + MITSUBA_CPU_BAND)))
    return Expect(float(lo), float(hi), f"{reason}; within {MITSUBA_CPU_BAND:.0%} (CPU kernels)")


def closed(value: float, why: str) -> Expect:
    """A figure the model gives in closed form."""
    return exactly(value, f"closed form: {why}")


def _chord_escapes(o: np.ndarray, d: np.ndarray, centre, radius: float, across) -> float:
    """Escapes per million of a fixed-epsilon mode: rays whose chord is under the epsilon.

    A spawned ray ignores t < epsilon / |d|, so when the next wall is nearer
    than that (`mirrors.chords`: the same chord at every bounce) the ray leaves.
    """
    chord = mirrors.chords(o, d, centre, radius, across)
    return per_million(int((chord * np.linalg.norm(d, axis=1) <= TUTORIAL_EPSILON).sum()), len(o))


def _sphere_escapes(offset: float) -> float:
    sphere, o, d = mirrors.sphere_rays(offset)
    return _chord_escapes(o, d, sphere.center, sphere.radius, (0, 1, 2))


def _cylinder_escapes(radius: float, length: float = 1.0) -> float:
    cyl, o, d = mirrors.cylinder_rays(radius, length)
    return _chord_escapes(o, d, cyl.center, cyl.radius, (0, 2))


# Reasons shared by many cells.
INTERSECT_ONLY = (
    "the case only intersects (no spawned ray), so the offset policies of tutorial-skip-self "
    "and robust-epsilon are not run"
)
NO_TUTORIAL_FINITE = "finite cylinders have no tutorial intersection"
FLOAT_QUADRATIC = "the tutorial's float32 textbook quadratic loses r^2 against |f|^2"
FLOAT_RESOLVES = "float32 resolves this geometry: no ray wrong"
FIXED_EPSILON = "the fixed epsilon 1e-4 is below the float32 hit point's error, or grazing"
SKIP_NEIGHBOURS = "skipping only the triangle hit lets its neighbours shadow the point"
SKIP_ALONE = "the one primitive is the one skipped, so nothing can block the ray"
SKIP_MIRROR = "the mirror is the one primitive and it is skipped: every ray escapes at once"
ROBUST_EPSILON = (
    "robust intersections leave the double-precision hit within ~1e-10 of the surface, "
    "far under the fixed epsilon's reach (1e-4 of t times the lowest cosine), and every "
    "occluder or wall lies beyond it: no wrong ray"
)
CHORD = "a fixed epsilon loses exactly the rays whose chord is under it (mirrors.chords)"
MOLLER_TRUMBORE = "Moller-Trumbore in float32 lets rays slip through shared edges and vertices"
NEAR_LIGHT_FLOAT = "the tutorial's float32 quadratic on a small occluder far from the origin"
SHADOW_EPSILON = "its ShadowEpsilon ends the segment short of an occluder this near the light"
STANDIN_PLANE = "the plane is a triangle mesh stand-in (float32 t, Embree)"

# Cells that recur: the intersect-only cases have no offset columns.
_NONE = no_figure(INTERSECT_ONLY)


def _row(tutorial: Expect, skip: Expect, epsilon: Expect, reference: Expect) -> dict[str, Expect]:
    return dict(
        zip(COLUMNS, (WITHIN_CASE_TOLERANCE, tutorial, skip, epsilon, reference), strict=True)
    )


def _hits(tutorial: Expect, reference: Expect) -> dict[str, Expect]:
    """An intersect-only case: tracer, tutorial and Mitsuba figures."""
    return _row(tutorial, _NONE, _NONE, reference)


def _m(value: float, why: str) -> Expect:
    return measured(value, why)


EXPECTED: dict[str, dict[str, Expect]] = {
    "far-sphere-1e3": _hits(_m(0.625, FLOAT_QUADRATIC), mitsuba(0.0)),
    "far-sphere-1e4": _hits(_m(54.15, FLOAT_QUADRATIC), mitsuba(0.0)),
    "far-sphere-1e5": _hits(_m(54.15, FLOAT_QUADRATIC), mitsuba(0.0)),
    "tiny-sphere-1e-4": _hits(_m(57.075, FLOAT_QUADRATIC), mitsuba(0.0)),
    "tiny-sphere-1e-6": _hits(_m(57.075, FLOAT_QUADRATIC), mitsuba(0.0)),
    "grazing-sphere-1e-3": _hits(_m(0.0, FLOAT_RESOLVES), mitsuba(0.0)),
    "grazing-sphere-1e-5": _hits(_m(0.0, FLOAT_RESOLVES), mitsuba(0.0)),
    "grazing-sphere-1e-7": _hits(
        _m(39.875, "float32 cannot tell an approach 1e-7 from the radius"),
        mitsuba(23.025, "float32 cannot tell an approach 1e-7 from the radius"),
    ),
    "tangent-at-surface": _hits(
        _m(0.0, "float32 keeps b = 0 and c = 0 on these integers: t = 0 is out of range too"),
        mitsuba(108.0, "it hits every cylinder ray at t ~ 0 (its stand-in is a cylinder shape)"),
    ),
    "huge-sphere-2^20": _hits(
        _m(0.11085708201877048, "c = |f|^2 - r^2 cancels in float32"),
        mitsuba(0.12108162398143288, "float32 t on a radius of 2^20"),
    ),
    "concentric-spheres-gap-1e-3": _hits(_m(0.0, FLOAT_RESOLVES), mitsuba(0.0)),
    "concentric-spheres-gap-1e-5": _hits(_m(0.0, FLOAT_RESOLVES), mitsuba(0.0)),
    "concentric-spheres-gap-1e-7": _hits(
        _m(100.0, "float32 t cannot separate a gap of 1e-7 at t ~ 4"),
        mitsuba(62.825, "float32 t cannot separate a gap of 1e-7 at t ~ 4"),
    ),
    "mirror-sphere-inside-at-0": _row(
        closed(_sphere_escapes(0.0), CHORD),
        closed(1e6, SKIP_MIRROR),
        closed(_sphere_escapes(0.0), CHORD),
        mitsuba(0.0),
    ),
    "mirror-sphere-inside-at-1e4": _row(
        _m(998750.0, "float32 hit points 1e4 away err by more than the fixed epsilon"),
        closed(1e6, SKIP_MIRROR),
        closed(_sphere_escapes(1e4), CHORD),
        mitsuba(0.0),
    ),
    "mirror-cylinder-inside-r-1e0": _row(
        closed(_cylinder_escapes(1.0), CHORD),
        closed(1e6, SKIP_MIRROR),
        closed(_cylinder_escapes(1.0), CHORD),
        mitsuba(250.0, "one ray of 4000 escapes"),
    ),
    "mirror-cylinder-inside-r-1e-4": _row(
        closed(_cylinder_escapes(1e-4), CHORD),
        closed(1e6, SKIP_MIRROR),
        closed(_cylinder_escapes(1e-4), CHORD),
        mitsuba(250.0, "one ray of 4000 escapes"),
    ),
    "mirror-cylinder-inside-r-1e-4-d-4": _row(
        closed(_cylinder_escapes(1e-4, 4.0), CHORD),
        closed(1e6, SKIP_MIRROR),
        closed(_cylinder_escapes(1e-4, 4.0), CHORD),
        mitsuba(250.0, "one ray of 4000 escapes"),
    ),
    "self-shadow-mesh-at-0": _row(
        _m(5.5, FIXED_EPSILON), _m(0.0, SKIP_NEIGHBOURS), closed(0.0, ROBUST_EPSILON), mitsuba(0.0)
    ),
    "self-shadow-sphere-at-0": _row(
        _m(6.575, FIXED_EPSILON), closed(0.0, SKIP_ALONE), closed(0.0, ROBUST_EPSILON), mitsuba(0.0)
    ),
    "self-shadow-mesh-at-1e3": _row(
        _m(35.825, FIXED_EPSILON),
        _m(1.875, SKIP_NEIGHBOURS),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "self-shadow-sphere-at-1e3": _row(
        _m(36.875, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "self-shadow-mesh-at-1e4": _row(
        _m(45.975, FIXED_EPSILON),
        _m(10.0, SKIP_NEIGHBOURS),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "self-shadow-sphere-at-1e4": _row(
        _m(46.075, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.8, "its RayEpsilon falls short of float32's error 1e4 away"),
    ),
    "self-shadow-mesh-at-1e5": _row(
        _m(44.0, FIXED_EPSILON),
        _m(20.6, SKIP_NEIGHBOURS),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "self-shadow-sphere-at-1e5": _row(
        _m(48.975, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "closed-mesh-vertices": _hits(_m(79625.29274004683, MOLLER_TRUMBORE), mitsuba(0.0)),
    "closed-mesh-edges": _hits(_m(117013.88888888889, MOLLER_TRUMBORE), mitsuba(0.0)),
    "closed-mesh-random": _hits(_m(0.0, "random rays almost never meet an edge"), mitsuba(0.0)),
    "quad-shared-diagonal": _hits(_m(466.0, MOLLER_TRUMBORE), mitsuba(0.0)),
    "triangle-grid-exact-edges": _hits(
        _m(0.0, "Moller-Trumbore's inclusive bounds count a barycentric of exactly 0"),
        mitsuba(0.0),
    ),
    "degenerate-triangles": _hits(
        _m(0.0, "Moller-Trumbore's zero determinant rejects zero-area triangles"),
        mitsuba(47.0, "Embree's robust test reports hits on some zero-area triangles"),
    ),
    "coplanar-floors": _hits(
        _m(2.0034642131509576e-07, "float32 t"), mitsuba(1.439198414361185e-07, "float32 t")
    ),
    "occluder-near-light-1e-1": _row(
        _m(0.0, FLOAT_RESOLVES),
        _m(0.0, FLOAT_RESOLVES),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "occluder-near-light-1e-2": _row(
        _m(0.0, FLOAT_RESOLVES),
        _m(0.0, FLOAT_RESOLVES),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "occluder-near-light-1e-3": _row(
        _m(0.0, FLOAT_RESOLVES),
        _m(0.0, FLOAT_RESOLVES),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(1.55, SHADOW_EPSILON),
    ),
    **{
        f"occluder-near-light-1e-{k}": _row(
            _m(value, NEAR_LIGHT_FLOAT),
            _m(value, NEAR_LIGHT_FLOAT),
            closed(0.0, ROBUST_EPSILON),
            mitsuba(100.0, SHADOW_EPSILON),
        )
        for k, value in ((4, 2.05), (5, 0.3), (6, 48.55), (7, 1.3))
    },
    "cylinder-parallel-to-axis": _hits(
        closed(cylinders.RAYS, "A = 0 gives roots 0/0 = NaN, which the range test passes"),
        mitsuba(0.0),
    ),
    "capped-cylinder-parallel-to-axis": _hits(no_figure(NO_TUTORIAL_FINITE), mitsuba(0.0)),
    "capped-cylinder-end-on": _hits(no_figure(NO_TUTORIAL_FINITE), mitsuba(0.0)),
    "capped-cylinder-occluder": _row(
        _m(0.0, "float32 floor points far from the cylinder's caps: no verdict wrong"),
        closed(0.0, "skipping the floor leaves the cylinder, hit robustly, and nothing else"),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "thin-cylinder-1e-4": _hits(
        _m(50.06666666666667, FLOAT_QUADRATIC),
        mitsuba(51.93333333333333, "float32 across a thin cylinder"),
    ),
    "thin-cylinder-1e-5": _hits(
        _m(50.06666666666667, FLOAT_QUADRATIC),
        mitsuba(50.766666666666666, "float32 across a thin cylinder"),
    ),
    "thin-cylinder-1e-6": _hits(
        _m(50.06666666666667, FLOAT_QUADRATIC),
        mitsuba(48.166666666666664, "float32 across a thin cylinder"),
    ),
    "plane-grazing-1e-1": _hits(
        _m(6.623901562701543e-07, "float32 t"), mitsuba(8.396613288926037e-07, STANDIN_PLANE)
    ),
    "plane-grazing-1e-3": _hits(
        _m(3.9918081604975306e-05, "float32 t"), mitsuba(6.856190313780594e-05, STANDIN_PLANE)
    ),
    "plane-grazing-1e-5": _hits(
        _m(0.003992142754326609, "float32 t"), mitsuba(0.006939060363477839, STANDIN_PLANE)
    ),
    "plane-grazing-1e-7": _hits(
        _m(0.6666668026847188, "float32 t at 1e-7 rad"),
        mitsuba(float("inf"), "some grazing rays miss the stand-in"),
    ),
    "plane-parallel-rays": _hits(
        _m(666.0, "n . d rounds away from 0 in float32: parallel rays hit"),
        mitsuba(1860.0, "Embree hits parallel rays on the stand-in"),
    ),
    "plane-origins-on-plane": _hits(
        _m(0.0, "t = 0 is outside the tutorial's range too"),
        mitsuba(2000.0, "every ray hits the stand-in at t ~ 0"),
    ),
    "reintersect-sphere": _row(
        _m(141066.66666666666, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "reintersect-cylinder-infinite": _row(
        _m(38866.666666666664, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "reintersect-cylinder-finite": _row(
        closed(0.0, f"{NO_TUTORIAL_FINITE}: robust intersections, so {ROBUST_EPSILON}"),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "reintersect-triangle": _row(
        _m(219533.33333333334, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
    "reintersect-plane": _row(
        _m(183965.5172413793, FIXED_EPSILON),
        closed(0.0, SKIP_ALONE),
        closed(0.0, ROBUST_EPSILON),
        mitsuba(0.0),
    ),
}
