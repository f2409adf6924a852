"""Writing images: .exr (linear float), .png (sRGB-encoded, clipped), .npy (raw).

Every write is atomic (`tracer.atomic`): a crash or Ctrl-C never leaves a
half-written file, and an existing file is replaced whole or not at all.
"""

from __future__ import annotations

import errno
import io
import warnings
from pathlib import Path

import numpy as np

from . import limits
from .atomic import atomic_path, quote
from .regular_file import InputFileError, open_regular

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


class ImageReadError(ValueError):
    """An image file that cannot be read; the message names the file."""


def _check_size(path: Path, width: int, height: int) -> None:
    """Refuse, from a header's declared size, an image beyond the image limits."""
    if width < 1 or height < 1:
        raise ImageReadError(f"{path}: declares an empty image ({width} x {height})")
    if max(width, height) > limits.MAX_IMAGE_SIDE or width * height > limits.MAX_IMAGE_PIXELS:
        raise ImageReadError(
            f"{path}: declares {width} x {height} pixels, beyond the image limits"
            f" ({limits.MAX_IMAGE_SIDE} a side, {limits.MAX_IMAGE_PIXELS} in all)"
        )


def _read_npy(path: Path) -> np.ndarray:
    fmt = np.lib.format
    with open_regular(path) as f:
        try:
            version = fmt.read_magic(f)
            read_header = {(1, 0): fmt.read_array_header_1_0, (2, 0): fmt.read_array_header_2_0}
            if version not in read_header:
                raise ValueError(f"format version {version} is not 1.0 or 2.0")
            shape, fortran, dtype = read_header[version](f)
        except (ValueError, SyntaxError, EOFError) as err:
            raise ImageReadError(f"{path}: not a .npy array file ({err})") from None
        if dtype.kind not in "fiu" or dtype.fields is not None or dtype.subdtype is not None:
            raise ImageReadError(f"{path}: expected a float array, got dtype {dtype}")
        if len(shape) != 3 or shape[2] != 3:
            raise ImageReadError(f"{path}: expected an (H, W, 3) RGB image, got shape {shape}")
        _check_size(path, shape[1], shape[0])
        count = shape[0] * shape[1] * 3
        data = f.read(count * dtype.itemsize + 1)
    if len(data) != count * dtype.itemsize:
        raise ImageReadError(
            f"{path}: holds {len(data)} bytes of data, its header declares {count * dtype.itemsize}"
        )
    image = np.frombuffer(data, dtype).reshape(shape[::-1] if fortran else shape)
    return image.transpose() if fortran else image


_EXR_MAGIC = b"\x76\x2f\x31\x01"


def _read_exr(path: Path) -> np.ndarray:
    import OpenEXR

    with open_regular(path) as f:
        if f.read(4) != _EXR_MAGIC:
            raise ImageReadError(f"{path}: not an OpenEXR file (no EXR magic number)")
        try:
            f.seek(0)
            with OpenEXR.File(f, header_only=True) as exr:
                (x0, y0), (x1, y1) = exr.header()["dataWindow"]
        except (RuntimeError, OSError, KeyError, TypeError, ValueError) as err:
            raise ImageReadError(f"{path}: cannot read the OpenEXR header ({err})") from None
        _check_size(path, int(x1) - int(x0) + 1, int(y1) - int(y0) + 1)
        try:
            f.seek(0)
            with OpenEXR.File(f) as exr:
                channels = exr.channels()
                if "RGB" in channels:
                    return channels["RGB"].pixels
                return np.stack([channels[c].pixels for c in "RGB"], axis=-1)
        except (RuntimeError, OSError, KeyError, TypeError, ValueError) as err:
            raise ImageReadError(f"{path}: cannot read as OpenEXR RGB ({err})") from None


# 8-bit sRGB code to linear float32, one table instead of float64 temporaries per pixel.
_SRGB_TO_LINEAR = srgb_decode(np.arange(256) / 255.0).astype(np.float32)


def _read_png(path: Path) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    with open_regular(path) as f:
        try:
            # Lazy: the header only. PIL's own bomb limits lie above the image limits,
            # so its warning is moot and its error is refused like ours.
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", Image.DecompressionBombWarning)
                im = Image.open(f, formats=("PNG",))
        except Image.DecompressionBombError:
            raise ImageReadError(f"{path}: declares more pixels than the image limits") from None
        except UnidentifiedImageError:
            raise ImageReadError(f"{path}: not a PNG file") from None
        except (OSError, SyntaxError, ValueError) as err:
            raise ImageReadError(f"{path}: cannot read as PNG ({err})") from None
        with im:
            _check_size(path, *im.size)
            try:
                codes = np.asarray(im.convert("RGB"))
            except (OSError, SyntaxError, ValueError) as err:
                raise ImageReadError(f"{path}: cannot read as PNG ({err})") from None
    return _SRGB_TO_LINEAR[codes]


_READERS = {".npy": _read_npy, ".exr": _read_exr, ".png": _read_png}


def read_image(path: str | Path) -> np.ndarray:
    """Read an image as linear float32 (H, W, 3): .npy and .exr as stored, .png decoded.

    Only regular files are read, and the size a header declares is checked
    against the image limits (tracer.limits) before any pixel is decoded; any
    bad file raises ImageReadError (a ValueError) naming it.
    """
    path = Path(path)
    reader = _READERS.get(path.suffix.lower())
    if reader is None:
        raise ImageReadError(f"{path}: expected a .png, .exr or .npy image")
    try:
        image = np.asarray(reader(path), dtype=np.float32)
    except InputFileError as err:
        raise ImageReadError(f"{path}: {err}") from None
    if image.ndim != 3 or image.shape[2] != 3:
        raise ImageReadError(f"{path}: expected an (H, W, 3) RGB image, got shape {image.shape}")
    return image
