"""The names of the bench's configurations, and what each is.

Mitsuba's side of the bench is its best for the tracer's image, the anchor
(`reference.anchor`: the plain Whitted integrator without mask AOVs, in llvm,
the scene loaded optimised), with each sampler, and its stock `path` where it
renders the same image. The project's conformance integrator, which also
computes the masks, is timed beside it as `AOV_RENDERER`, shown apart and never
the anchor of a figure (`harness.bench_analysis`). The order of `RENDERERS` is
the order of a record's runs; the record carries it (`bench.renderers`).
"""

from __future__ import annotations

# The Mitsuba configuration the tracer's throughput at equal spp is measured against.
ANCHOR_RENDERER = "mitsuba-stratified"
# The project's conformance integrator, with its mask AOVs: a weaker configuration
# for the same image, shown apart from the anchor.
AOV_RENDERER = "mitsuba-aov-stratified"
# Each renderer name of the runs, in the record's order, and what it is.
RENDERERS = {
    "tracer": "the tracer",
    "tracer-adaptive": "the tracer, adaptive sampling",
    **{
        f"mitsuba-{s}": f"anchor: Mitsuba plain Whitted integrator, no AOVs, llvm, {s} sampler"
        for s in ("independent", "stratified", "multijitter")
    },
    "mitsuba-path": "anchor: Mitsuba stock path integrator, max_depth 2 (no reflection)",
    AOV_RENDERER: "not the anchor: the conformance integrator with mask AOVs, stratified sampler",
}


def is_anchor(renderer: str) -> bool:
    """Whether `renderer` is one of Mitsuba's anchor configurations (not the AOV integrator)."""
    return renderer.startswith("mitsuba-") and renderer != AOV_RENDERER
