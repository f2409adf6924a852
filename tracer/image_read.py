"""Reading images, ours and other tools', as linear float32 RGB (H, W, 3).

The suffix names the format, and the file must be that format (its magic
number is checked before a decoder sees it). OpenImageIO decodes every format
but `.npy`; the size its header declares (the data window and the display
window) is checked against the image limits (`tracer.limits`) before a pixel
is decoded, and only the channels used are read.

| suffix          | format       | colour as read                                      |
|-----------------|--------------|-----------------------------------------------------|
| `.png`          | PNG 8/16-bit | sRGB-encoded, decoded to linear (see `_transfer`)   |
| `.tif`, `.tiff` | TIFF         | integer samples as PNG; half / float linear         |
| `.exr`          | OpenEXR      | linear, half or float, any channel naming           |
| `.hdr`          | Radiance     | linear (RGBE)                                       |
| `.pfm`          | PFM          | linear                                              |
| `.npy`          | numpy        | (H, W, 3) as stored                                 |

Channels: `tracer.image_channels` (R, G, B; Y is grey, copied to all three;
layers). Alpha: the image is the colour composited over black. Premultiplied
colour (OpenEXR, TIFF with associated alpha) is that already and is read as
stored; straight colour (PNG, TIFF with unassociated alpha) is multiplied by
alpha once linear. A display window larger than the data window is black
outside it; an EXIF orientation other than 1 is applied. Every departure from
a plain RGB file is said in `DecodedImage.notes`.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import limits
from .image_channels import ChannelChoice, choose_channels, describe_ignored
from .regular_file import InputFileError, check_regular, open_regular
from .srgb import srgb_decode

# Bytes read to tell a file's format: PNG's magic number and its IHDR's size fields.
_HEAD_BYTES = 24


@dataclass(frozen=True)
class _Format:
    name: str
    oiio: str  # OpenImageIO's name of the plugin that must read it
    magics: tuple[bytes, ...]
    linear: bool  # colour is linear whatever the sample type

    @property
    def a(self) -> str:
        """The name with its article: "a PNG", "an OpenEXR"."""
        return ("an " if self.name[0] in "AEIOU" else "a ") + self.name


_TIFF = _Format("TIFF", "tiff", (b"II*\0", b"MM\0*", b"II+\0", b"MM\0+"), False)
_FORMATS = {
    ".png": _Format("PNG", "png", (b"\x89PNG\r\n\x1a\n",), False),
    ".exr": _Format("OpenEXR", "openexr", (b"\x76\x2f\x31\x01",), True),
    ".tif": _TIFF,
    ".tiff": _TIFF,
    ".hdr": _Format("Radiance HDR", "hdr", (b"#?",), True),
    ".pfm": _Format("PFM", "pnm", (b"PF\n", b"Pf\n", b"PF ", b"Pf ", b"PF\r", b"Pf\r"), True),
}
READ_SUFFIXES = (*_FORMATS, ".npy")
_INTEGER_TYPES = ("uint8", "int8", "uint16", "int16", "uint32", "int32", "uint", "int")


class ImageReadError(ValueError):
    """An image file that cannot be read; the message names the file."""


@dataclass(frozen=True, eq=False)
class DecodedImage:
    """An image as read: linear float32 (H, W, 3), what the file was, and what reading did."""

    image: np.ndarray
    summary: str  # "320 x 240 OpenEXR R,G,B,A half, linear"
    notes: tuple[str, ...]  # each rule applied: alpha, grey, layer, ignored channels
    layer: str = ""  # the OpenEXR layer the colour came from ("" the top level)


def _check_size(path: Path, width: int, height: int, what: str = "") -> None:
    """Refuse, from a header's declared size, an image beyond the image limits."""
    if width < 1 or height < 1:
        raise ImageReadError(f"{path}: declares an empty image{what} ({width} x {height})")
    if max(width, height) > limits.MAX_IMAGE_SIDE or width * height > limits.MAX_IMAGE_PIXELS:
        raise ImageReadError(
            f"{path}: declares {width} x {height} pixels{what}, beyond the image limits"
            f" ({limits.MAX_IMAGE_SIDE} a side, {limits.MAX_IMAGE_PIXELS} in all)"
        )


def _npy_header(path: Path, f) -> tuple[tuple[int, ...], bool, np.dtype]:
    """The shape, order and dtype a .npy header declares, checked; `f` is left at the data."""
    fmt = np.lib.format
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
    return shape, fortran, dtype


def _read_npy(path: Path) -> np.ndarray:
    with open_regular(path) as f:
        shape, fortran, dtype = _npy_header(path, f)
        count = shape[0] * shape[1] * 3
        data = f.read(count * dtype.itemsize + 1)
    if len(data) != count * dtype.itemsize:
        raise ImageReadError(
            f"{path}: holds {len(data)} bytes of data, its header declares {count * dtype.itemsize}"
        )
    image = np.frombuffer(data, dtype).reshape(shape[::-1] if fortran else shape)
    return image.transpose() if fortran else image


def _check_head(path: Path, fmt: _Format) -> None:
    """The magic number; for PNG also the size in its IHDR, before libpng sees it (it
    refuses some oversized headers itself, in words that name no limit)."""
    with open_regular(path) as f:
        head = f.read(_HEAD_BYTES)
    if not any(head.startswith(m) for m in fmt.magics):
        raise ImageReadError(f"{path}: not {fmt.a} file (no {fmt.name} magic number)")
    if fmt.oiio == "png" and len(head) == _HEAD_BYTES and head[12:16] == b"IHDR":
        _check_size(path, int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big"))


def _one_line(text: str) -> str:
    """The first line of a library's message (OpenImageIO repeats libpng's in a second)."""
    lines = [" ".join(line.split()) for line in text.splitlines()]
    return next((line for line in lines if line), "no reason given")


@contextlib.contextmanager
def _native_stderr_silenced() -> Iterator[None]:
    """Keep the C libraries' own messages (libpng prints its errors) off the terminal:
    OpenImageIO reports them again through `geterror`, which the one-line error quotes."""
    with tempfile.TemporaryFile() as sink:
        saved = os.dup(2)
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)


@contextlib.contextmanager
def _opened(path: Path, fmt: _Format):
    """An OpenImageIO ImageInput on `path` (header read, no pixels), closed on exit."""
    try:
        import OpenImageIO as oiio
    except ImportError:
        raise ImageReadError(
            f"{path}: reading {fmt.a} file needs OpenImageIO (pip install openimageio)"
        ) from None

    config = oiio.ImageSpec()
    # Straight alpha as stored: OpenImageIO would otherwise premultiply PNG and TIFF.
    config.attribute("oiio:UnassociatedAlpha", 1)
    with _native_stderr_silenced():
        inp = oiio.ImageInput.open(str(path), config)
    if inp is None:
        raise ImageReadError(f"{path}: cannot read as {fmt.name} ({_one_line(oiio.geterror())})")
    try:
        if inp.format_name() != fmt.oiio:
            raise ImageReadError(f"{path}: not {fmt.a} file (reads as {inp.format_name()})")
        yield inp
    finally:
        inp.close()


def _check_header(path: Path, spec) -> None:
    if spec.deep:
        raise ImageReadError(f"{path}: a deep image (samples per pixel), which is not read")
    if spec.depth > 1:
        raise ImageReadError(f"{path}: a volume image ({spec.depth} slices), which is not read")
    _check_size(path, spec.width, spec.height, " (data window)")
    _check_size(path, spec.full_width, spec.full_height, " (display window)")


def _runs(indices: list[int]) -> list[tuple[int, int]]:
    """Sorted channel indices as [begin, end) runs of consecutive channels."""
    runs: list[tuple[int, int]] = []
    for i in sorted(set(indices)):
        if runs and runs[-1][1] == i:
            runs[-1] = (runs[-1][0], i + 1)
        else:
            runs.append((i, i + 1))
    return runs


def _read_channels(path: Path, inp, wanted: list[int]) -> dict[int, np.ndarray]:
    """The wanted channels as float32 (H, W) planes, each run of neighbours read at once."""
    planes = {}
    for begin, end in _runs(wanted):
        with _native_stderr_silenced():
            pixels = inp.read_image(0, 0, begin, end, "float")
        if pixels is None:
            raise ImageReadError(f"{path}: cannot decode its pixels ({_one_line(inp.geterror())})")
        pixels = np.asarray(pixels, np.float32).reshape(inp.spec().height, inp.spec().width, -1)
        for c in range(begin, end):
            planes[c] = pixels[..., c - begin]
    return planes


def _transfer(fmt: _Format, spec, integer: bool) -> tuple[str, Callable[[np.ndarray], np.ndarray]]:
    """How the file's colour values become linear: its name and the function.

    EXR, HDR, PFM and float samples are linear. Integer samples (8/16-bit PNG
    and TIFF) are sRGB-encoded, unless the file says otherwise: a PNG gAMA
    chunk of 1.0 (OpenImageIO's colour space `lin_*`) is linear, another gAMA
    a pure power law; an sRGB or iCCP chunk, or none, is sRGB.
    """
    if fmt.linear or not integer:
        return "linear", lambda x: x
    space = spec.get_string_attribute("oiio:ColorSpace", "")
    gamma = spec.get_float_attribute("oiio:Gamma", 0.0)
    if space.startswith("lin"):
        return "linear (the file says gamma 1.0)", lambda x: x
    if gamma > 0 and not space.startswith("srgb"):
        return f"gamma {gamma:g} (the file's gAMA)", lambda x: np.power(np.clip(x, 0, 1), gamma)
    return "sRGB-encoded", srgb_decode


# The EXIF orientations that swap width and height (a transpose in `_orient`).
_TRANSPOSING = (5, 6, 7, 8)


def _orient(image: np.ndarray, orientation: int) -> np.ndarray:
    """Stored rows as displayed, for EXIF orientations 1-8 (TIFF, HDR)."""
    turns = {
        2: lambda a: a[:, ::-1],
        3: lambda a: a[::-1, ::-1],
        4: lambda a: a[::-1],
        5: lambda a: a.transpose(1, 0, 2),
        6: lambda a: np.rot90(a, -1),
        7: lambda a: a[::-1, ::-1].transpose(1, 0, 2),
        8: lambda a: np.rot90(a, 1),
    }
    return turns[orientation](image) if orientation in turns else image


def _in_display_window(image: np.ndarray, spec) -> np.ndarray:
    """The data window placed in the display window, black where it holds no data."""
    out = np.zeros((spec.full_height, spec.full_width, image.shape[2]), np.float32)
    x0, y0 = spec.x - spec.full_x, spec.y - spec.full_y
    sx, sy = max(0, -x0), max(0, -y0)  # first source pixel inside the display window
    dx, dy = max(0, x0), max(0, y0)
    w = min(image.shape[1] - sx, out.shape[1] - dx)
    h = min(image.shape[0] - sy, out.shape[0] - dy)
    if w > 0 and h > 0:
        out[dy : dy + h, dx : dx + w] = image[sy : sy + h, sx : sx + w]
    return out


def _alpha_note(straight: bool, name: str) -> str:
    if straight:
        return f"alpha {name}: composited over black (straight colour, multiplied by alpha)"
    return f"alpha {name}: ignored (premultiplied colour is already over black)"


def _colour(path: Path, fmt: _Format, inp, choice: ChannelChoice) -> tuple[np.ndarray, list[str]]:
    """Linear RGB of the chosen channels, alpha applied; and the notes of what was done."""
    spec = inp.spec()
    wanted = [*choice.colour, *(() if choice.alpha is None else (choice.alpha,))]
    planes = _read_channels(path, inp, wanted)
    integer = str(spec.channelformat(choice.colour[0])) in _INTEGER_TYPES
    transfer, to_linear = _transfer(fmt, spec, integer)
    rgb = np.stack([planes[c] for c in choice.colour] * (3 if choice.grey else 1), axis=-1)
    rgb = to_linear(rgb).astype(np.float32)
    notes = [transfer]
    names = spec.channelnames
    if choice.grey:
        notes.append(f"grey {names[choice.colour[0]]}: copied to R, G, B")
    if choice.layer:
        notes.append(f"layer '{choice.layer}'")
    if choice.alpha is not None:
        straight = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 1
        if straight:
            rgb = rgb * planes[choice.alpha][..., None]
        notes.append(_alpha_note(straight, names[choice.alpha]))
    if choice.ignored:
        notes.append(f"ignored channels: {describe_ignored(choice.ignored)}")
    return rgb, notes


def _decode(path: Path, fmt: _Format, layer: str | None) -> DecodedImage:
    _check_head(path, fmt)
    with _opened(path, fmt) as inp:
        spec = inp.spec()
        _check_header(path, spec)
        try:
            choice = choose_channels(spec.channelnames, layer)
        except ValueError as err:
            raise ImageReadError(f"{path}: {err}") from None
        rgb, notes = _colour(path, fmt, inp, choice)
        more_parts = inp.seek_subimage(1, 0)
    windows = (spec.x, spec.y, spec.width, spec.height)
    if windows != (spec.full_x, spec.full_y, spec.full_width, spec.full_height):
        rgb = _in_display_window(rgb, spec)
        notes.append("data window inside the display window: black outside it")
    orientation = spec.get_int_attribute("Orientation", 1)
    if orientation != 1:
        rgb = _orient(rgb, orientation)
        notes.append(f"orientation {orientation} applied")
    if more_parts:
        notes.append("only its first part (subimage) is read")
    channels = ",".join(
        spec.channelnames[c] for c in (*choice.colour, choice.alpha) if c is not None
    )
    sample = str(spec.channelformat(choice.colour[0]))
    summary = f"{rgb.shape[1]} x {rgb.shape[0]} {fmt.name} {channels} {sample}"
    return DecodedImage(np.ascontiguousarray(rgb), summary, tuple(notes), choice.layer)


def _format_of(path: Path) -> _Format | None:
    """The format `path` names by its suffix (None: .npy), once it is a regular file."""
    check_regular(path)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        return None
    fmt = _FORMATS.get(suffix)
    if fmt is None:
        raise ImageReadError(f"{path}: expected an image file ({', '.join(READ_SUFFIXES)})")
    return fmt


def decode_image(path: str | Path, layer: str | None = None) -> DecodedImage:
    """Read an image file (see the module's table) with a summary and notes of what was done.

    Only regular files are read, and the size a header declares is checked
    against the image limits before any pixel is decoded; a bad file raises
    ImageReadError (a ValueError) naming it. `layer` chooses an OpenEXR layer
    (``diffuse`` for ``diffuse.R``, ``diffuse.G``, ...).
    """
    path = Path(path)
    try:
        fmt = _format_of(path)
        if fmt is None:
            image = np.asarray(_read_npy(path), dtype=np.float32)
            summary = f"{image.shape[1]} x {image.shape[0]} .npy"
            return DecodedImage(image, summary, ("linear, as stored",))
        return _decode(path, fmt, layer)
    except InputFileError as err:
        raise ImageReadError(f"{path}: {err}") from None


def image_size(path: str | Path) -> tuple[int, int]:
    """(width, height) of the image `decode_image` would give, from the file's header alone.

    For a cheap check before decoding (two images of different sizes are refused
    before either is decoded); raises ImageReadError as `decode_image` does.
    """
    path = Path(path)
    try:
        fmt = _format_of(path)
        if fmt is None:
            with open_regular(path) as f:
                shape = _npy_header(path, f)[0]
            return shape[1], shape[0]
        _check_head(path, fmt)
        with _opened(path, fmt) as inp:
            spec = inp.spec()
            _check_header(path, spec)
        size = spec.full_width, spec.full_height
        transposed = spec.get_int_attribute("Orientation", 1) in _TRANSPOSING
        return size[::-1] if transposed else size
    except InputFileError as err:
        raise ImageReadError(f"{path}: {err}") from None


def read_image(path: str | Path, layer: str | None = None) -> np.ndarray:
    """Read an image file as linear float32 (H, W, 3); see `decode_image`."""
    return decode_image(path, layer).image
