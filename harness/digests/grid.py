"""What the golden digests cover: the suite's scenes, at what size, in which modes.

An *image mode* is a way of rendering that may change the bytes (numerics,
plain or adaptive sampling, spp): each scene x image mode has one entry in the
digest file. A *variant* is a way of rendering that must not change them (thread
count, BVH box test, dispatch, specialisations): every variant of an image mode
is rendered and must reproduce that one entry.

| axis          | values                                    | kind           |
|---------------|-------------------------------------------|----------------|
| numerics      | every `tracer.NUMERICS` mode              | image mode     |
| sampling      | plain, adaptive                           | image mode     |
| spp           | 9, 25                                     | image mode     |
| threads       | 1, 2                                      | variant        |
| box test      | each this CPU runs (`TRACER_NO_AVX`)      | variant        |
| dispatch      | kind, virtual (robust numerics only)      | variant        |
| specialise    | all, none, all but each one (robust only) | variant        |
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import tracer
from tracer import _core
from tracer.plan import SPECIALISATIONS

REPO = Path(__file__).resolve().parents[2]
SUITE_GLOBS = ("scenes/*.toml", "scenes/bench/*.toml")
# 9 spp is where a pixel's camera rays start sharing one direction-grid cell
# (README, Speed); 25 is the next square, a second stratification of the pixel.
SPPS = (9, 25)
THREADS = (1, 2)
# The CI grid renders each scene with its long side cut to this many pixels,
# same camera (position, look_at, up, fov across the width): 31 scenes x 16 image
# modes x their variants then fit the CI budget of about 60 s on 2 cores.
REDUCED_SIDE = 64
NO_AVX_ENV = "TRACER_NO_AVX"  # read by the core at each BVH build (tracer/src/bvh.cpp)
ROBUST = "robust"


@dataclass(frozen=True)
class ImageMode:
    """A way of rendering with its own bytes: one digest entry per scene."""

    numerics: str
    adaptive: bool
    spp: int

    @property
    def name(self) -> str:
        return f"{self.numerics}/{'adaptive' if self.adaptive else 'plain'}/{self.spp}spp"


@dataclass(frozen=True)
class Variant:
    """A way of rendering that must give an image mode's bytes unchanged.

    `same_rays` is False where the variant legitimately traces other rays (a
    specialisation that drops shadow rays): then only the arrays must agree.
    """

    threads: int = 2
    box_test: str = ""  # "" for the CPU's default; else the box test forced
    dispatch: str = "kind"
    specialise: bool | tuple[str, ...] = True

    @property
    def name(self) -> str:
        parts = [
            f"{self.threads} thread{'s' if self.threads > 1 else ''}",
            self.box_test or "default box test",
        ]
        if self.dispatch != "kind":
            parts.append(f"dispatch={self.dispatch}")
        if self.specialise is not True:
            parts.append(f"specialise={_specialise_name(self.specialise)}")
        return ", ".join(parts)

    @property
    def same_rays(self) -> bool:
        return self.specialise is True


def _specialise_name(specialise: bool | tuple[str, ...]) -> str:
    if specialise is False:
        return "none"
    return "+".join(specialise) if specialise else "none"


def image_modes() -> tuple[ImageMode, ...]:
    """Every numerics mode x plain and adaptive x `SPPS`, in a fixed order."""
    return tuple(ImageMode(n, a, s) for n in tracer.NUMERICS for a in (False, True) for s in SPPS)


def box_tests() -> tuple[str, ...]:
    """The BVH box tests this CPU can run: AVX where it has it, then the one without."""
    with forced_box_test(""):
        default = _core.box_test()
    with forced_box_test("no-avx"):
        fallback = _core.box_test()
    return (default,) if default == fallback else (default, fallback)


def variants(mode: ImageMode) -> tuple[Variant, ...]:
    """The variants of `mode`, the reference one (what the file records) first."""
    boxes = box_tests()
    out = [Variant(t, b) for b in boxes for t in sorted(THREADS, reverse=True)]
    if mode.numerics == ROBUST:
        others = [tuple(s for s in SPECIALISATIONS if s != off) for off in SPECIALISATIONS]
        out += [Variant(dispatch="virtual"), Variant(specialise=False)]
        out += [Variant(dispatch="virtual", specialise=False)]
        out += [Variant(specialise=s) for s in others]
    return tuple(out)


@contextmanager
def forced_box_test(box_test: str) -> Iterator[None]:
    """Set `TRACER_NO_AVX` for the BVHs built inside: "" keeps the CPU's default.

    Any box test but "avx" is the one without AVX; the caller checks the core's
    `box_test()` names what it asked for.
    """
    old = os.environ.get(NO_AVX_ENV)
    if box_test in ("", "avx"):
        os.environ.pop(NO_AVX_ENV, None)
    else:
        os.environ[NO_AVX_ENV] = "1"
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(NO_AVX_ENV, None)
        else:
            os.environ[NO_AVX_ENV] = old


def suite_scenes(root: Path = REPO) -> tuple[Path, ...]:
    """The suite's scene files, in the file's order (scenes/ then scenes/bench/)."""
    return tuple(p for pattern in SUITE_GLOBS for p in sorted(root.glob(pattern)))


def scene_key(path: Path, root: Path = REPO) -> str:
    """A scene's name in the digest file: its path under the repository, e.g. scenes/blend.toml."""
    return path.resolve().relative_to(root.resolve()).as_posix()


def reduced(scene: tracer.Scene, side: int | None) -> tracer.Scene:
    """`scene` with its long side cut to `side` pixels (None: its own size), same camera."""
    cam = scene.camera
    if side is None or max(cam.width, cam.height) <= side:
        return scene
    scale = side / max(cam.width, cam.height)
    size = {"width": max(1, round(cam.width * scale)), "height": max(1, round(cam.height * scale))}
    return dataclasses.replace(scene, camera=dataclasses.replace(cam, **size))
