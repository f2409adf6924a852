"""Image files written the way other tools write them, for the reader's tests.

PNG (16-bit RGB, gAMA), PFM and Radiance HDR are encoded here by hand, byte by byte
from their specifications, so that the reader under test (OpenImageIO) meets files
it did not write; the other formats are written by Pillow, OpenEXR and tifffile.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np


def _chunk(kind: bytes, data: bytes) -> bytes:
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


def png_bytes(codes: np.ndarray, gamma: float | None = None) -> bytes:
    """A PNG of (H, W, C) uint8 or uint16 codes (C = 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA),
    with a gAMA chunk when `gamma` (the decoding exponent, 1.0 for linear) is given."""
    height, width, channels = codes.shape
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    depth = 16 if codes.dtype == np.uint16 else 8
    rows = codes.astype(">u2" if depth == 16 else "u1")
    raw = b"".join(b"\0" + rows[y].tobytes() for y in range(height))  # filter type 0
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    gama = b"" if gamma is None else _chunk(b"gAMA", struct.pack(">I", round(1e5 / gamma)))
    return (
        b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + gama
        + _chunk(b"IDAT", zlib.compress(raw)) + _chunk(b"IEND", b"")
    )  # fmt: skip


def pfm_bytes(image: np.ndarray, little_endian: bool = True) -> bytes:
    """A PFM of an (H, W, 3) or (H, W) float image: rows bottom to top, the scale's sign the
    byte order (negative: little-endian)."""
    height, width = image.shape[:2]
    kind = b"PF" if image.ndim == 3 else b"Pf"
    scale = b"-1.0" if little_endian else b"1.0"
    data = np.ascontiguousarray(image[::-1], "<f4" if little_endian else ">f4")
    return kind + b"\n%d %d\n" % (width, height) + scale + b"\n" + data.tobytes()


def rgbe(image: np.ndarray) -> np.ndarray:
    """Radiance's shared-exponent encoding of linear RGB: (H, W, 4) bytes."""
    peak = image.max(axis=2)
    lit = peak > 1e-32
    exponent = np.where(lit, np.floor(np.log2(np.where(lit, peak, 1.0))) + 1, 0)
    scale = np.where(lit, 256.0 / np.exp2(exponent), 0.0)
    out = np.zeros((*image.shape[:2], 4), np.uint8)
    out[..., :3] = np.clip(np.floor(image * scale[..., None]), 0, 255)
    out[..., 3] = np.where(lit, exponent + 128, 0)
    return out


def hdr_bytes(image: np.ndarray) -> bytes:
    """A Radiance HDR of an (H, W, 3) linear image, flat (not run-length) scanlines."""
    height, width = image.shape[:2]
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width)
    return header + rgbe(image).tobytes()


def rgbe_bounds(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The interval of `hdr_bytes(image)`'s codes, per channel: (low, high), the values
    each code's floor and ceiling stand for (readers decode to the floor or the centre)."""
    codes = rgbe(image).astype(np.float64)
    step = np.where(codes[..., 3] > 0, np.exp2(codes[..., 3] - 136), 0.0)[..., None]
    return codes[..., :3] * step, (codes[..., :3] + 1) * step


def write_exr(path: Path, channels: dict[str, np.ndarray], **header) -> Path:
    """An OpenEXR file of these channels (name -> (H, W) array, its dtype the sample type)."""
    import OpenEXR

    head = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage, **header}
    with OpenEXR.File(head, channels) as f:
        f.write(str(path))
    return path
