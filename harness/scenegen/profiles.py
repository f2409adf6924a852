"""What a generated population may contain: the `small` and `bench` profiles.

| field            | small        | bench          | meaning                                  |
|------------------|--------------|----------------|------------------------------------------|
| width            | 16..160      | 320..1920      | image width in pixels                    |
| height           | 16..120      | 240..1080      | image height in pixels                   |
| spp_sides        | 4..8         | 4..32          | spp = n x n, so 16..64 and 16..1024      |
| objects          | 1..12        | 1..2000        | analytic primitives (planes included)    |
| triangles        | 10,000       | 1,000,000      | mesh triangles per scene, at most        |
| lights           | 1..8         | 1..32          | point lights                             |
| max_depth        | 8            | 8              | deepest mirror path (surfaces)           |

`small` is for populations rendered hundreds at a time (false-alarm runs,
sweeps); `bench` for the speed population. Every range stays inside
`tracer/limits.py`.
"""

from __future__ import annotations

from dataclasses import dataclass

from tracer import limits


@dataclass(frozen=True)
class Profile:
    """Ranges a profile draws from; each pair is inclusive (lo, hi)."""

    name: str
    width: tuple[int, int]
    height: tuple[int, int]
    spp_sides: tuple[int, int]
    objects: tuple[int, int]
    max_triangles: int
    lights: tuple[int, int]
    max_depth: int
    # At most this many pixels are probed for masks; larger images are probed
    # at a proportional smaller size (see harness.scenegen.features).
    probe_pixels: int


SMALL = Profile(
    name="small",
    width=(16, 160),
    height=(16, 120),
    spp_sides=(4, 8),
    objects=(1, 12),
    max_triangles=10_000,
    lights=(1, 8),
    max_depth=8,
    probe_pixels=160 * 120,
)

BENCH = Profile(
    name="bench",
    width=(320, 1920),
    height=(240, 1080),
    spp_sides=(4, 32),
    objects=(1, 2_000),
    max_triangles=1_000_000,
    lights=(1, 32),
    max_depth=8,
    probe_pixels=192 * 144,
)

PROFILES: dict[str, Profile] = {p.name: p for p in (SMALL, BENCH)}

assert all(
    p.objects[1] <= limits.MAX_OBJECTS
    and p.max_triangles <= limits.MAX_TRIANGLES
    and p.lights[1] <= limits.MAX_LIGHTS
    and p.spp_sides[1] ** 2 <= limits.MAX_SPP
    and p.max_depth <= limits.MAX_DEPTH
    and p.width[1] * p.height[1] <= limits.MAX_IMAGE_PIXELS
    for p in PROFILES.values()
)
