"""Every hard case, in table order, and the runner that measures them all.

Each entry is a family function and its parameter; calling it with
`mitsuba=False` skips the Mitsuba column (its figure is then None).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import partial

from . import (
    closed_mesh,
    cylinders,
    mirrors,
    near_light,
    planes,
    reintersect,
    self_shadow,
    spheres,
    triangles,
)
from .record import CaseRecord

Case = Callable[..., CaseRecord]

CASES: tuple[Case, ...] = (
    *(partial(spheres.far_sphere, ratio) for ratio in (1e3, 1e4, 1e5)),
    *(partial(spheres.tiny_sphere, radius) for radius in (1e-4, 1e-6)),
    *(partial(spheres.grazing_sphere, k) for k in (3, 5, 7)),
    spheres.tangent_at_surface,
    spheres.huge_sphere,
    *(partial(spheres.concentric_spheres, gap) for gap in (1e-3, 1e-5, 1e-7)),
    *(partial(mirrors.mirror_sphere, offset) for offset in (0.0, 1e4)),
    *(partial(mirrors.mirror_cylinder, radius) for radius in (1.0, 1e-4)),
    partial(mirrors.mirror_cylinder, 1e-4, length=4.0),
    *(
        partial(f, offset)
        for offset in (0.0, 1e3, 1e4, 1e5)
        for f in (self_shadow.mesh_self_shadow, self_shadow.sphere_self_shadow)
    ),
    closed_mesh.at_vertices,
    closed_mesh.at_edges,
    closed_mesh.random_rays,
    triangles.shared_diagonal,
    triangles.exact_edges,
    triangles.degenerate_triangles,
    planes.coplanar_floors,
    *(partial(near_light.occluder_near_light, 10.0**-k) for k in range(1, 8)),
    cylinders.parallel_infinite,
    cylinders.parallel_capped,
    cylinders.end_on_capped,
    cylinders.capped_occluder,
    *(partial(cylinders.thin_cylinder, radius) for radius in (1e-4, 1e-5, 1e-6)),
    *(partial(planes.grazing_plane, k) for k in (1, 3, 5, 7)),
    planes.parallel_plane,
    planes.origins_on_plane,
    *(partial(reintersect.reintersect, shape) for shape in reintersect.SHAPES),
)


@dataclass(frozen=True)
class Run:
    """The records of one run and the Mitsuba it was measured with (None: skipped)."""

    records: tuple[CaseRecord, ...]
    mitsuba_version: str | None
    variant: str | None


def run_all(
    mitsuba: bool = True,
    cases: Iterable[Case] = CASES,
    on_record: Callable[[CaseRecord], None] | None = None,
) -> Run:
    """Measure every case; `on_record` sees each record as it comes."""
    version = variant = None
    if mitsuba:
        from reference import variant_and_version

        variant, version = variant_and_version()
    records = []
    for case in cases:
        record = case(mitsuba=mitsuba)
        records.append(record)
        if on_record:
            on_record(record)
    return Run(tuple(records), version, variant)
