"""The difference images `tracer compare --diff DIR` writes.

Each map as a PNG in false colour (`harness.colormap`'s ramp) with a colour bar
and its scale beneath, and the per-pixel values, unscaled, as one EXR:

| file            | shows                                  | scale of the PNG            |
|-----------------|----------------------------------------|-----------------------------|
| `delta_e.png`   | CIEDE2000                              | 0 to `DELTA_E_SCALE_MAX`    |
| `ssim.png`      | 1 - SSIM                               | SSIM 1 down to `SSIM_SCALE_MIN` |
| `flip.png`      | FLIP                                   | 0 to 1 (its whole range)    |
| `abs_error.png` | max over channels of abs(A - B)        | 0 to `ABS_ERROR_SCALE_MAX`  |
| `maps.exr`      | channels `delta_e`, `ssim`, `flip`, `abs_error.R/G/B` (float32) |  |
"""

from __future__ import annotations

import io
import tempfile
from pathlib import Path

import numpy as np

from .colormap import DELTA_E_SCALE_MAX, SSIM_SCALE_MIN, colour_bar, ramp
from .compare_figures import CompareMaps

# The absolute-error PNG saturates at a tenth of display white (linear 1): a difference
# beyond it is plain in the images themselves.
ABS_ERROR_SCALE_MAX = 0.1
# The panel under each map: its height, the bar's height and the margins, in pixels; a
# map narrower than the panel's least width gets the panel's width (its labels fit).
PANEL_HEIGHT, BAR_HEIGHT, MARGIN, PANEL_MIN_WIDTH = 28, 8, 4, 192
_BACKGROUND, _TEXT = (24, 24, 24), (235, 235, 235)


def _png(rgb8: np.ndarray, title: str, low: str, high: str) -> bytes:
    """The map with a colour bar under it: `low` and `high` at its ends, `title` between."""
    from PIL import Image, ImageDraw, ImageFont

    height, width = rgb8.shape[:2]
    canvas = Image.new("RGB", (max(width, PANEL_MIN_WIDTH), height + PANEL_HEIGHT), _BACKGROUND)
    canvas.paste(Image.fromarray(rgb8, "RGB"), (0, 0))
    bar_width = canvas.width - 2 * MARGIN
    canvas.paste(Image.fromarray(colour_bar(bar_width, BAR_HEIGHT), "RGB"), (MARGIN, height + 4))
    draw, font = ImageDraw.Draw(canvas), ImageFont.load_default()
    y = height + 6 + BAR_HEIGHT
    draw.text((MARGIN, y), low, fill=_TEXT, font=font)
    draw.text(((canvas.width - draw.textlength(title, font=font)) / 2, y), title, fill=_TEXT,
              font=font)  # fmt: skip
    draw.text((canvas.width - MARGIN - draw.textlength(high, font=font), y), high, fill=_TEXT,
              font=font)  # fmt: skip
    out = io.BytesIO()
    canvas.save(out, format="PNG")
    return out.getvalue()


def _exr(channels: dict[str, np.ndarray]) -> bytes:
    """An EXR file's bytes; through a temporary file where OpenEXR cannot write to a stream."""
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    planes = {k: np.ascontiguousarray(v, np.float32) for k, v in channels.items()}
    with OpenEXR.File(header, planes) as f:
        buf = io.BytesIO()
        try:
            f.write(buf)
            return buf.getvalue()
        except TypeError:  # bindings older than the stream API (3.5)
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "maps.exr"
                f.write(str(path))
                return path.read_bytes()


def diff_files(maps: CompareMaps) -> dict[str, bytes]:
    """The files of `--diff DIR`: name -> bytes."""
    worst = maps.abs_error.max(axis=2)
    return {
        "delta_e.png": _png(ramp(maps.delta_e / DELTA_E_SCALE_MAX), "Delta E (CIEDE2000)",
                            "0", f"{DELTA_E_SCALE_MAX:g}"),
        "ssim.png": _png(ramp((1.0 - maps.ssim) / (1.0 - SSIM_SCALE_MIN)), "SSIM", "1",
                         f"{SSIM_SCALE_MIN:g}"),
        "flip.png": _png(ramp(maps.flip), "FLIP", "0", "1"),
        "abs_error.png": _png(ramp(worst / ABS_ERROR_SCALE_MAX), "max |A - B|", "0",
                              f"{ABS_ERROR_SCALE_MAX:g}"),
        "maps.exr": _exr({
            "delta_e": maps.delta_e, "ssim": maps.ssim, "flip": maps.flip,
            **{f"abs_error.{c}": maps.abs_error[..., i] for i, c in enumerate("RGB")},
        }),
    }  # fmt: skip
