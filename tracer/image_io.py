"""Writing images: .exr (linear float), .png (sRGB-encoded, clipped), .npy (raw).

Every write is atomic (`tracer.atomic`): a crash or Ctrl-C never leaves a
half-written file, and an existing file is replaced whole or not at all.
"""

from __future__ import annotations

import errno
import io
from pathlib import Path

import numpy as np

from .atomic import atomic_path, quote

IMAGE_SUFFIXES = (".png", ".exr", ".npy")


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """The sRGB transfer function (IEC 61966-2-1) of linear values clipped to [0, 1]."""
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def srgb_decode(encoded: np.ndarray) -> np.ndarray:
    """Inverse of `srgb_encode` on [0, 1]."""
    x = np.clip(encoded, 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, np.power((x + 0.055) / 1.055, 2.4))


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
        _WRITERS[path.suffix.lower()](np.asarray(image, dtype=np.float32), tmp)


def read_image(path: str | Path) -> np.ndarray:
    """Read an image as linear float32 (H, W, 3): .npy and .exr as stored, .png decoded."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        image = np.load(path, allow_pickle=False)
    elif suffix == ".exr":
        import OpenEXR

        with OpenEXR.File(str(path)) as f:
            channels = f.channels()
            image = (
                channels["RGB"].pixels
                if "RGB" in channels
                else np.stack([channels[c].pixels for c in "RGB"], axis=-1)
            )
    elif suffix == ".png":
        from PIL import Image

        with Image.open(path) as im:
            image = srgb_decode(np.asarray(im.convert("RGB"), dtype=np.float64) / 255.0)
    else:
        raise ValueError(f"{path}: expected a .png, .exr or .npy image")
    image = np.asarray(image, dtype=np.float32)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"{path}: expected an (H, W, 3) RGB image, got shape {image.shape}")
    return image
