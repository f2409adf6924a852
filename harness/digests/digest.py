"""The digest of one render: every output array, and where they changed.

A render's entry holds a digest per output array (so a change names the array),
one over all of them (the figure commits quote), its ray count, and a one-byte
fingerprint of every band of rows and every band of columns across all arrays
(a band is one line up to `MAX_BANDS` lines, then wider): a change lies inside
the changed row bands x column bands, which bounds the pixels it touched, to
exactly one pixel where one row and one column changed.
"""

from __future__ import annotations

import base64
import hashlib
import math
from dataclasses import dataclass

import numpy as np

from tracer import RenderResult

# The output arrays of a render (tracer/render.py RenderResult), in file order.
ARRAYS = ("image", "object", "kinds", "shadowed", "reflected", "samples", "decision")
# sha256 truncated: 16 hex digits for the whole render, the figure quoted in commits;
# 8 for each array, enough to say which one changed (a miss chance of 2^-32).
DIGEST_HEX = 16
ARRAY_HEX = 8
# One byte per band: a changed band goes unseen with chance 1/256, so pixel counts
# are bounds, never the reason a change is missed (the digests are that).
BAND_BYTES = 1
# Bands per axis: every line of the CI grid's images (long side 64), and at most
# this many for a full-size one, so an entry stays a few hundred bytes.
MAX_BANDS = 64


@dataclass(frozen=True)
class RenderDigest:
    """What the digest file keeps of one render."""

    digest: str
    arrays: dict[str, str]
    rays: int
    height: int
    width: int
    rows: bytes  # a fingerprint per band of rows
    cols: bytes

    def to_json(self) -> dict:
        return {
            "digest": self.digest,
            "arrays": " ".join(self.arrays[n] for n in ARRAYS),
            "rays": self.rays,
            "size": [self.height, self.width],
            "rows": base64.b64encode(self.rows).decode(),
            "cols": base64.b64encode(self.cols).decode(),
        }

    @classmethod
    def from_json(cls, d: dict) -> RenderDigest:
        arrays = dict(zip(ARRAYS, d["arrays"].split(), strict=True))
        height, width = d["size"]
        rows, cols = base64.b64decode(d["rows"]), base64.b64decode(d["cols"])
        return cls(d["digest"], arrays, int(d["rays"]), height, width, rows, cols)


def _arrays(result: RenderResult) -> dict[str, np.ndarray]:
    return {name: np.ascontiguousarray(getattr(result, name)) for name in ARRAYS}


def _array_digest(name: str, a: np.ndarray) -> str:
    h = hashlib.sha256(f"{name}|{a.dtype.str}|{a.shape}|".encode())
    h.update(a.tobytes())
    return h.hexdigest()


def _pixel_bytes(arrays: dict[str, np.ndarray]) -> np.ndarray:
    """(H, W, n) uint8: every array's bytes of each pixel side by side."""
    h, w = arrays["object"].shape
    return np.concatenate([a.reshape(h, w, -1).view(np.uint8) for a in arrays.values()], axis=2)


def band_width(lines: int) -> int:
    """Lines per band for an axis of `lines` lines."""
    return max(1, math.ceil(lines / MAX_BANDS))


def _band_prints(pixels: np.ndarray) -> bytes:
    """One byte of blake2b per band of the first axis of `pixels`."""
    step = band_width(len(pixels))
    return b"".join(
        hashlib.blake2b(pixels[i : i + step].tobytes(), digest_size=BAND_BYTES).digest()
        for i in range(0, len(pixels), step)
    )


def digest_render(result: RenderResult) -> RenderDigest:
    """The digest entry of `result` (its image and every mask and output array)."""
    arrays = _arrays(result)
    full = {name: _array_digest(name, a) for name, a in arrays.items()}
    whole = hashlib.sha256("".join(f"{n}={d}\n" for n, d in full.items()).encode())
    whole.update(f"rays={result.rays}\n".encode())
    pixels = _pixel_bytes(arrays)
    h, w = pixels.shape[:2]
    return RenderDigest(
        digest=whole.hexdigest()[:DIGEST_HEX],
        arrays={n: d[:ARRAY_HEX] for n, d in full.items()},
        rays=int(result.rays),
        height=h,
        width=w,
        rows=_band_prints(pixels),
        cols=_band_prints(np.ascontiguousarray(pixels.transpose(1, 0, 2))),
    )


@dataclass(frozen=True)
class Change:
    """How a render differs from its approved digest."""

    arrays: tuple[str, ...]  # the arrays whose digests differ
    rays: tuple[int, int] | None  # (approved, now) where the ray count changed
    rows: int  # row bands whose fingerprint differs
    cols: int
    height: int
    width: int
    size: tuple[int, int] | None = None  # the approved (height, width) where it changed

    def pixels(self) -> str:
        """The changed pixels, as exact as the band fingerprints allow."""
        total = self.height * self.width
        if self.size:
            return f"size {self.size[0]}x{self.size[1]} -> {self.height}x{self.width}"
        if not self.arrays:
            return "no pixel changed"
        if self.rows * self.cols == 0:
            return (
                f"pixels not located (their row and column fingerprints match by chance) of {total}"
            )
        bh, bw = band_width(self.height), band_width(self.width)
        lo = max(self.rows, self.cols)
        hi = min(self.rows * bh, self.height) * min(self.cols * bw, self.width)
        if lo == hi:
            return f"{lo} of {total} pixels"
        lines = "rows" if bh == 1 else f"bands of {bh} rows"
        cols = "columns" if bw == 1 else f"bands of {bw} columns"
        return f"{lo} to {hi} of {total} pixels ({self.rows} {lines} x {self.cols} {cols})"

    def describe(self) -> str:
        parts = [f"changed {', '.join(self.arrays)}" if self.arrays else "arrays unchanged"]
        parts.append(self.pixels())
        if self.rays:
            parts.append(f"rays {self.rays[0]} -> {self.rays[1]}")
        return "; ".join(parts)


def _differing(a: bytes, b: bytes) -> int:
    return sum(x != y for x, y in zip(a, b, strict=True))


def compare(approved: RenderDigest, now: RenderDigest) -> Change | None:
    """None where `now` has `approved`'s bytes; else what changed."""
    if approved.digest == now.digest:
        return None
    arrays = tuple(n for n in ARRAYS if approved.arrays.get(n) != now.arrays.get(n))
    rays = (approved.rays, now.rays) if approved.rays != now.rays else None
    old_size = (approved.height, approved.width)
    if old_size != (now.height, now.width):
        return Change(arrays, rays, 0, 0, now.height, now.width, old_size)
    rows, cols = _differing(approved.rows, now.rows), _differing(approved.cols, now.cols)
    return Change(arrays, rays, rows, cols, now.height, now.width)


def pixels_differing(a: RenderResult, b: RenderResult) -> tuple[tuple[str, ...], int]:
    """The arrays that differ between two renders of one size, and the pixels where any does."""
    xa, xb = _arrays(a), _arrays(b)
    names = tuple(n for n in ARRAYS if xa[n].tobytes() != xb[n].tobytes())
    if xa["object"].shape != xb["object"].shape:
        return names, -1
    differs = (_pixel_bytes(xa) != _pixel_bytes(xb)).any(axis=2)
    return names, int(differs.sum())
