"""Three opinions of one scene: the tracer, Mitsuba and the float64 oracle, at one small size.

`python -m harness.oracle SCENES... [--size 64x48] [--spp 16] [--mitsuba] [--offset X]` renders
each scene with the oracle (`harness.oracle`), with the tracer on a copy of the
scene resized to the same size (same camera, fov across the width kept) and,
with `--mitsuba`, with Mitsuba (`reference.cached_reference`, cached in
.cache/reference), all at the same spp. It prints the Delta E mean of each pair,
the oracle's own noise (two oracle renders of independent seeds) and, where the
tracer and Mitsuba disagree by more than that noise, which one the oracle sides
with. Scenes outside the oracle's scope (over `harness.oracle.MAX_TRIANGLES`
triangles) are skipped and counted. `--offset X` first moves every scene X units
along each axis (`harness.translate`): the model's image stays, the numerics' errors
grow (Mitsuba's float32 ray offset among them).

Exit status 0 (a measurement, not a gate), 2 on bad usage or a bad scene file
(one line on stderr, nothing rendered), 130 when interrupted.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

import tracer
from tracer.atomic import quote
from tracer.scene import Scene

from .errors import UsageError
from .metrics import delta_e_map
from .oracle import MAX_TRIANGLES, in_scope, render_oracle, triangle_count
from .translate import translated

DEFAULT_SIZE = (64, 48)
DEFAULT_SPP = 16
# The oracle's noise is the Delta E mean between renders of these two seeds.
NOISE_SEEDS = (0, 1)
# Two correct renderers at equal spp differ by about the oracle's two-seed figure: over
# the 27 suite scenes that agree (all but hard-occluder-near-light), at 64x48, each pair
# over the oracle's noise ranged 0.82-1.34 at 16 spp and 0.72-1.27 at 256 spp. So a
# renderer agrees with the oracle, and two renderers agree, up to this multiple of it.
NOISE_MARGIN = 1.5


@dataclass(frozen=True)
class ThreeWay:
    """Delta E means between the three renders of one scene, and the oracle's time."""

    scene: str
    oracle_seconds: float
    oracle_noise: float  # Delta E mean between two oracle seeds
    tracer_oracle: float
    mitsuba_oracle: float | None = None
    tracer_mitsuba: float | None = None
    offset: float = 0.0  # the scene moved this far along each axis first

    @property
    def sides_with(self) -> str:
        """Which renderer the oracle sides with ("-" without Mitsuba)."""
        return sides_with(self)


def sides_with(r: ThreeWay) -> str:
    """'agree', 'tracer', 'mitsuba', 'neither' or 'undecided'; '-' without Mitsuba.

    The tracer and Mitsuba disagree when their Delta E mean exceeds NOISE_MARGIN
    times the oracle's noise; the oracle then sides with the one it agrees with.
    """
    if r.mitsuba_oracle is None or r.tracer_mitsuba is None:
        return "-"
    limit = NOISE_MARGIN * r.oracle_noise
    if r.tracer_mitsuba <= limit:
        return "agree"
    tracer_ok, mitsuba_ok = r.tracer_oracle <= limit, r.mitsuba_oracle <= limit
    if tracer_ok != mitsuba_ok:
        return "tracer" if tracer_ok else "mitsuba"
    return "undecided" if tracer_ok else "neither"


def resized(scene: Scene, width: int, height: int) -> Scene:
    """`scene` with its camera at width x height (the frozen model copied)."""
    return replace(scene, camera=replace(scene.camera, width=width, height=height))


def _delta_e(a: np.ndarray, b: np.ndarray, exposure: float) -> float:
    return float(delta_e_map(a, b, exposure).mean())


def compare_three(
    scene: Scene,
    width: int = DEFAULT_SIZE[0],
    height: int = DEFAULT_SIZE[1],
    spp: int = DEFAULT_SPP,
    mitsuba: bool = False,
    offset: float = 0.0,
) -> ThreeWay:
    """Render `scene` with the oracle, the tracer and (optionally) Mitsuba; compare them.

    Parameters
    ----------
    scene : a loaded scene within the oracle's scope (`harness.oracle.in_scope`).
    width, height, spp : the common size and samples per pixel.
    mitsuba : also render with Mitsuba (needs the `reference` package).
    offset : move the scene this far along each axis first (`harness.translate`).

    Examples
    --------
    >>> compare_three(tracer.load_scene("scenes/blend.toml")).tracer_oracle  # doctest: +SKIP
    0.21
    """
    exposure = scene.gate.exposure
    path, scene = scene.path, translated(scene, offset)
    start = time.perf_counter()
    oracle = render_oracle(scene, width, height, spp, seed=NOISE_SEEDS[0])
    seconds = time.perf_counter() - start
    second = render_oracle(scene, width, height, spp, seed=NOISE_SEEDS[1])
    small = resized(scene, width, height)
    traced = tracer.render(small, spp=spp).image
    result = ThreeWay(
        scene=str(path),
        offset=offset,
        oracle_seconds=seconds,
        oracle_noise=_delta_e(oracle, second, exposure),
        tracer_oracle=_delta_e(traced, oracle, exposure),
    )
    if not mitsuba:
        return result
    from reference import cached_reference  # Mitsuba only on this path

    ref = cached_reference(small, spp=spp).image
    return replace(
        result,
        mitsuba_oracle=_delta_e(ref, oracle, exposure),
        tracer_mitsuba=_delta_e(traced, ref, exposure),
    )


# --- Command line ------------------------------------------------------------------------


def _figure(x: float | None) -> str:
    return "-" if x is None else f"{x:.4f}"


HEADER = (
    f"{'scene':40s} {'oracle s':>8s} {'noise':>7s} {'T-O':>7s} {'M-O':>7s} {'T-M':>7s}  sides with"
)


def format_row(r: ThreeWay) -> str:
    """One line of the table: Delta E means, the oracle's noise and time, the verdict."""
    name = quote(Path(r.scene).stem) + (f" @{r.offset:g}" if r.offset else "")
    return (
        f"{name:40s} {r.oracle_seconds:8.2f} {r.oracle_noise:7.4f} "
        f"{r.tracer_oracle:7.4f} {_figure(r.mitsuba_oracle):>7s} {_figure(r.tracer_mitsuba):>7s}"
        f"  {r.sides_with}"
    )


def parse_size(text: str) -> tuple[int, int]:
    """'64x48' -> (64, 48); a UsageError naming --size otherwise."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise UsageError(f"--size: expected WIDTHxHEIGHT, got '{text}'") from None
    if width < 1 or height < 1:
        raise UsageError(f"--size: both sides must be positive, got '{text}'")
    return width, height


def _scene_files(args: Sequence[str]) -> list[Path]:
    files: list[Path] = []
    for arg in args:
        path = Path(arg)
        files += sorted(path.glob("*.toml")) if path.is_dir() else [path]
    return files


PROG = "python -m harness.oracle"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("scenes", nargs="+", help="scene files or folders")
    p.add_argument("--size", default="x".join(map(str, DEFAULT_SIZE)), help="WIDTHxHEIGHT")
    p.add_argument("--spp", type=int, default=DEFAULT_SPP, help="samples per pixel (n x n)")
    p.add_argument("--mitsuba", action="store_true", help="also render with Mitsuba (cached)")
    p.add_argument("--offset", type=float, default=0.0, help="move each scene X along each axis")
    return p


def run(argv: Sequence[str] | None = None) -> int:
    """Parse, load every scene (errors before any render), then print the table."""
    args = _parser().parse_args(argv)
    width, height = parse_size(args.size)
    if args.spp < 1 or round(args.spp**0.5) ** 2 != args.spp:
        raise UsageError(f"--spp: expected a perfect square, got {args.spp}")
    if not math.isfinite(args.offset):
        raise UsageError(f"--offset: expected a finite number, got {args.offset}")
    scenes = [tracer.load_scene(f) for f in _scene_files(args.scenes)]
    skipped = [s for s in scenes if not in_scope(s)]
    print(f"{width}x{height}, {args.spp} spp; Delta E means (T tracer, M Mitsuba, O oracle)")
    print(HEADER, flush=True)
    for scene in scenes:
        if in_scope(scene):
            row = compare_three(scene, width, height, args.spp, args.mitsuba, args.offset)
            print(format_row(row), flush=True)
    names = ", ".join(f"{quote(s.path.stem)} ({triangle_count(s)})" for s in skipped)
    print(
        f"{len(scenes) - len(skipped)} compared, {len(skipped)} skipped over "
        f"{MAX_TRIANGLES} triangles{': ' + names if names else ''}"
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `python -m harness.oracle`; returns the exit status."""
    try:
        return run(argv)
    except (tracer.SceneError, UsageError) as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except RuntimeError as err:  # Mitsuba unable to run here: a usage matter, one line
        variant = sys.modules.get("reference.variant")
        if variant is None or not isinstance(err, variant.ReferenceUnavailable):
            raise
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
