"""Writing images: .exr (linear float), .png (sRGB-encoded, clipped), .npy (raw).

Every write is atomic (`tracer.atomic`): a crash or Ctrl-C never leaves a
half-written file, and an existing file is replaced whole or not at all.
Reading, of these and of what other tools write, is `tracer.image_read`.
"""

from __future__ import annotations

import errno
import io
from pathlib import Path

import numpy as np

from .atomic import atomic_path, quote
from .srgb import srgb_decode, srgb_encode

IMAGE_SUFFIXES = (".png", ".exr", ".npy")
__all__ = ["IMAGE_SUFFIXES", "check_image_path", "srgb_decode", "srgb_encode", "write_image"]


def _write_png(image: np.ndarray, path: Path) -> None:
    from PIL import Image

    bytes8 = np.round(srgb_encode(image) * 255.0).astype(np.uint8)
    Image.fromarray(bytes8, "RGB").save(path, format="PNG")


def _write_exr(image: np.ndarray, path: Path) -> None:
    """Encode in memory, then write with Python, whose OSError says when the disk is full.

    Written to a file name, OpenEXR leaves an empty file on a full disk and reports
    nothing; bindings older than the stream API (3.5) write by name and read it back.
    """
    import OpenEXR

    rgb = np.ascontiguousarray(image, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": rgb}) as f:
        buf = io.BytesIO()
        try:
            f.write(buf)
        except TypeError:
            f.write(str(path))
            _check_exr_written(path, rgb.shape)
            return
    path.write_bytes(buf.getvalue())


def _check_exr_written(path: Path, shape: tuple[int, ...]) -> None:
    import OpenEXR

    try:
        with OpenEXR.File(str(path)) as f:
            whole = f.channels()["RGB"].pixels.shape == shape
    except Exception:  # the library's own errors name no errno
        whole = False
    if not whole:
        raise OSError(errno.EIO, "the EXR file was not written whole (is the disk full?)")


def _write_npy(image: np.ndarray, path: Path) -> None:
    with open(path, "wb") as f:
        np.save(f, image)


_WRITERS = {".png": _write_png, ".exr": _write_exr, ".npy": _write_npy}


def check_image_path(path: str | Path) -> Path:
    """The path as a Path, or ValueError when its suffix names no image format."""
    path = Path(path)
    if path.suffix.lower() not in _WRITERS:
        raise ValueError(f"{quote(path)}: expected a .png, .exr or .npy output file")
    return path


def write_image(image: np.ndarray, path: str | Path) -> None:
    """Write a linear float (H, W, 3) image atomically, by the path's suffix."""
    path = check_image_path(path)
    with atomic_path(path) as tmp:
        write_image_file(image, tmp, path.suffix)


def write_image_file(image: np.ndarray, path: Path, suffix: str) -> None:
    """Write the image to `path` in the format of `suffix`, in place (not atomically).

    For a caller that writes a temporary file and renames it itself.
    """
    _WRITERS[suffix.lower()](np.asarray(image, dtype=np.float32), Path(path))
