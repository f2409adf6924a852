"""`tracer compare A B`: the figures of two images (B the reference) against gates.

Reads both images (`tracer.image_read`: what each file was and what reading
did is printed), checks every output before the work, computes SSIM, Delta E,
FLIP and the absolute error (`harness.compare_figures`), judges them by the
gates in force (`harness.compare_gates`), and writes the difference images
(``--diff DIR``, `harness.diff_images`) and the figures and verdict
(``--json FILE``, schema `SCHEMA` version `SCHEMA_VERSION`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tracer.atomic import quote
from tracer.image_read import DecodedImage, decode_image, image_size
from tracer.outputs import refuse_inputs

from ..compare_figures import CompareMaps, compare_maps
from ..compare_gates import (
    FIGURES,
    SHORTHANDS,
    Gate,
    combine,
    parse_gate,
    read_gate_file,
    shorthand_gate,
)
from ..diff_images import diff_files
from ..errors import UsageError
from ..flip import DEFAULT_PPD, check_ppd
from ..output_dir import OutputFolder, claim_folder
from ..output_file import OutputFile, claim_file
from ..results import write_json

SCHEMA, SCHEMA_VERSION = "tracer-compare", 1
WRITER = "tracer compare"
# How each figure is printed: SSIM to the sixth decimal, as it always was.
_FORMATS = {
    "ssim": ".6f", "delta_e_mean": ".5f", "delta_e_p99": ".4f", "delta_e_max": ".4f",
    "flip": ".5f", "flip_p99": ".4f", "abs_error_mean": ".6f", "abs_error_max": ".4f",
}  # fmt: skip
# Width of the printed label column.
_LABEL_WIDTH = 14


def gates_of(args) -> list[Gate]:
    """The gates the command line names: the shorthand options, then each ``--gate``."""
    shorthands = [shorthand_gate(name, getattr(args, name)) for name in SHORTHANDS
                  if getattr(args, name) is not None]  # fmt: skip
    return [*shorthands, *(parse_gate(text) for text in args.gate)]


def _read(path: str | Path, layer: str | None) -> DecodedImage:
    try:
        return decode_image(path, layer)
    except (OSError, ValueError) as err:
        raise UsageError(str(err)) from None


def _check_sizes(a: str | Path, b: str | Path) -> None:
    try:
        (wa, ha), (wb, hb) = image_size(a), image_size(b)
    except (OSError, ValueError) as err:
        raise UsageError(str(err)) from None
    if (wa, ha) != (wb, hb):
        raise UsageError(f"{quote(a)} is {wa} x {ha} pixels but {quote(b)} is {wb} x {hb}")


def _nonfinite(image: np.ndarray) -> tuple[np.ndarray, int]:
    """The image with NaN and infinite pixels set to 0, and how many pixels were."""
    bad = ~np.isfinite(image).all(axis=2)
    return (np.where(bad[..., None], 0.0, image).astype(np.float32), int(bad.sum()))


def _claim_outputs(
    inputs: list[Path], diff: str | Path | None, json_path: str | Path | None
) -> tuple[OutputFolder | None, OutputFile | None]:
    """Both outputs checked before the work: none is an input, each can be written."""
    diff_folder = None
    if diff is not None:
        for name in ("delta_e.png", "ssim.png", "flip.png", "abs_error.png", "maps.exr"):
            refuse_inputs(Path(diff) / name, inputs, "--diff")
        diff_folder = claim_folder(diff, "--diff")
    json_out = None if json_path is None else claim_file(json_path, "--json", WRITER, inputs)
    return diff_folder, json_out


def _gates(gates: list[Gate], gates_file: str | Path | None, defaults: bool) -> list[Gate]:
    if gates_file is None:
        return combine(gates, defaults)
    from_file, file_defaults = read_gate_file(gates_file)
    return combine([*from_file, *gates], defaults and file_defaults)


def _failures(figures: dict[str, float], gates: list[Gate], nonfinite: dict) -> list[str]:
    out = [f"{p} has {n} NaN or infinite pixels (compared as 0)" for p, n in nonfinite.items() if n]
    for g in gates:
        value = figures[g.figure]
        if not g.holds(value):
            broken = "<" if g.op == ">=" else ">"
            out.append(f"{FIGURES[g.figure]} {value:.5g} {broken} {g.limit:g}")
    return out


def _print(images, figures, gates, flip_mode: str, failures: list[str]) -> None:
    for tag, (path, d) in zip("AB", images, strict=True):
        print(f"{tag}: {quote(path)}: {d.summary}; {'; '.join(d.notes)}")
    for name, label in FIGURES.items():
        limits = [f"{g.op} {g.limit:g}" for g in gates if g.figure == name]
        gate = f"  (gate {', '.join(limits)})" if limits else ""
        mode = f"  ({flip_mode})" if name == "flip" else ""
        print(f"{label:<{_LABEL_WIDTH}}{figures[name]:{_FORMATS[name]}}{gate}{mode}")
    if failures:
        print("FAIL: " + "; ".join(failures))
    else:
        print("PASS" if gates else "PASS (no gates in force)")


def _record(images, exposure, flip, figures, gates, nonfinite, failures) -> dict:
    def image(path, d):
        return {"path": str(path), "summary": d.summary, "notes": list(d.notes),
                "nonfinite_pixels": nonfinite[str(path)]}  # fmt: skip

    return {
        "schema": SCHEMA, "schema_version": SCHEMA_VERSION,
        "a": image(*images[0]), "b": image(*images[1]), "exposure": exposure, "flip": flip,
        "figures": {k: (None if math.isnan(v) else v) for k, v in figures.items()},
        "gates": [g.as_dict(figures[g.figure]) for g in gates],
        "passed": not failures, "failures": failures,
    }  # fmt: skip


def _write(maps: CompareMaps, diff_folder, json_out, record) -> None:
    if diff_folder is not None:
        files = diff_files(maps)
        diff_folder.write_files(files, WRITER)
        print(f"difference images: {quote(diff_folder.path)} ({', '.join(files)})")
    if json_out is not None:
        print(f"figures and verdict: {quote(write_json(record, json_out))}")


def compare(
    a: str | Path,
    b: str | Path,
    exposure: float = 1.0,
    *,
    gates: list[Gate] = (),
    gates_file: str | Path | None = None,
    defaults: bool = True,
    flip_hdr: bool = False,
    ppd: float = DEFAULT_PPD,
    layer: str | None = None,
    diff: str | Path | None = None,
    json_path: str | Path | None = None,
) -> bool:
    """Print the figures of image `a` against reference `b`; True when every gate holds."""
    if not (math.isfinite(exposure) and exposure > 0):
        raise UsageError(f"--exposure: expected a positive number, got {exposure}")
    check_ppd(ppd)
    in_force = _gates(list(gates), gates_file, defaults)
    _check_sizes(a, b)  # from the headers: a mismatch is refused before decoding either
    decoded = (_read(a, layer), _read(b, layer))
    if layer is not None and layer not in (decoded[0].layer, decoded[1].layer):
        raise UsageError(
            f"--layer {layer}: neither {quote(a)} nor {quote(b)} has a layer '{layer}'"
            " with R, G, B or Y channels"
        )
    diff_folder, json_out = _claim_outputs([Path(a), Path(b)], diff, json_path)
    (image_a, bad_a), (image_b, bad_b) = (_nonfinite(d.image) for d in decoded)
    maps = compare_maps(image_a, image_b, exposure, flip_hdr, ppd)
    figures = maps.figures()
    nonfinite = {str(a): bad_a, str(b): bad_b}
    failures = _failures(figures, in_force, nonfinite)
    flip = {"mode": "HDR" if flip_hdr else "LDR", "ppd": ppd}
    images = ((a, decoded[0]), (b, decoded[1]))
    _print(images, figures, in_force, f"{flip['mode']}-FLIP, {ppd:g} ppd", failures)
    record = _record(images, exposure, flip, figures, in_force, nonfinite, failures)
    _write(maps, diff_folder, json_out, record)
    return not failures
