"""The HTML diff report: what a rendering engineer opens when CI goes red.

`write_report` turns a conformance run into a folder: index.html (one page, no
network, a little plain JavaScript for the slider, filters and keys),
results.json, and images/ with each scene's two renders, its Delta E, SSIM
and FLIP maps and a zoom on its worst region, named by the scene's id
(`harness.scene_ids`). The folder is a claimed output folder
(`harness.output_dir`): files of others in it are refused, never replaced, and
each file is written atomically.

Every string on the page comes from a file someone else wrote (a scene, a
bench record, a hard-case table), so the page is built by Jinja2 with
autoescape and no `|safe` on any of it, and control characters (newlines,
terminal escapes) are shown as escapes instead of reaching the page raw. The
page embeds no JSON data in a script: the only script is templates/report.js.
"""

from __future__ import annotations

import base64
import io
import json
import re
from dataclasses import asdict
from pathlib import Path

import numpy as np

from tracer.errors import OutputError
from tracer.image_io import srgb_encode

from .colormap import (
    DELTA_E_SCALE_MAX,
    SSIM_SCALE_MIN,
    colour_bar,
    delta_e_heatmap,
    flip_heatmap,
    ssim_heatmap,
)
from .conform import SceneResult, SuiteResult
from .flip import DEFAULT_PPD
from .output_dir import OutputFolder, claim_folder
from .report_data import MatrixCell, MetricRow, Report, ScenePage
from .report_inputs import ReportInputs

TEMPLATES = Path(__file__).parent / "templates"
TONE_MAPPING = (
    "Both renders are multiplied by the scene's exposure, clipped to [0, 1] and "
    "sRGB-encoded (IEC 61966-2-1), identically for the tracer and Mitsuba."
)
# The zoom shows the worst window magnified this many times, pixels kept square.
ZOOM_FACTOR = 4


def _png_bytes(rgb8: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgb8, "RGB").save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def tone_map(image: np.ndarray, exposure: float) -> np.ndarray:
    """Linear radiance to displayable 8-bit sRGB, as TONE_MAPPING says."""
    return np.round(srgb_encode(np.asarray(image, np.float64) * exposure) * 255).astype(np.uint8)


def worst_region(delta_e: np.ndarray) -> tuple[int, int, int, int]:
    """The square window (x, y, w, h) with the highest mean Delta E."""
    h, w = delta_e.shape
    size = max(8, min(h, w) // 6)
    size = min(size, h, w)
    integral = np.pad(np.nan_to_num(delta_e), ((1, 0), (1, 0))).cumsum(0).cumsum(1)
    sums = (
        integral[size:, size:]
        - integral[:-size, size:]
        - integral[size:, :-size]
        + integral[:-size, :-size]
    )
    y, x = np.unravel_index(int(np.argmax(sums)), sums.shape)
    return int(x), int(y), size, size


def _zoom(rgb8: np.ndarray, region: tuple[int, int, int, int]) -> np.ndarray:
    x, y, w, h = region
    crop = rgb8[y : y + h, x : x + w]
    return crop.repeat(ZOOM_FACTOR, axis=0).repeat(ZOOM_FACTOR, axis=1)


def _rows(s: SceneResult) -> tuple[MetricRow, ...]:
    def row(name, m, passed, failures=()):
        nan_free = {k: (None if v != v else v) for k, v in asdict(m).items()}
        return MetricRow(name, passed, failures=tuple(failures), **nan_free)

    image_failures = [f for f in s.failures if f.startswith("image:")]
    rows = [row("whole image", s.overall, not image_failures, image_failures)]
    rows += [row(f, v.metrics, v.passed, v.failures) for f, v in s.verdicts.items()]
    return tuple(rows)


def _scene_page(s: SceneResult, scene_id: str, images_dir: Path) -> ScenePage:
    region = worst_region(s.images["delta_e"])
    renders = {
        "tracer": tone_map(s.images["tracer"], s.exposure),
        "reference": tone_map(s.images["reference"], s.exposure),
    }
    pictures = {
        **renders,
        "delta_e": delta_e_heatmap(s.images["delta_e"]),
        "ssim": ssim_heatmap(s.images["ssim"]),
        "flip": flip_heatmap(s.images["flip"]),
        "zoom_tracer": _zoom(renders["tracer"], region),
        "zoom_reference": _zoom(renders["reference"], region),
    }
    paths = {}
    for role, rgb8 in pictures.items():
        name = f"{scene_id}.{role}.png"
        (images_dir / name).write_bytes(_png_bytes(rgb8))
        paths[role] = f"images/{name}"
    return ScenePage(
        id=scene_id,
        path=s.path,
        title=s.title,
        description=s.description,
        features=s.features,
        passed=s.passed,
        failures=s.failures,
        warnings=s.warnings,
        gate={**s.limits.as_dict(), "exposure": s.exposure},
        rows=_rows(s),
        images=paths,
        size=(renders["tracer"].shape[1], renders["tracer"].shape[0]),
        worst_region=region,
        tracer_seconds=s.tracer_seconds,
        reference_seconds=s.reference_seconds,
        reference_cached=s.reference_cached,
        spp=s.spp,
        reference_spp=s.reference_spp,
        worst_delta_e=s.overall.delta_e_mean,
    )


def _matrix(scenes: list[tuple[SceneResult, str]]) -> dict[str, dict[str, MatrixCell]]:
    features = sorted({f for s, _ in scenes for f in s.features})
    matrix: dict[str, dict[str, MatrixCell]] = {f: {} for f in features}
    for s, scene_id in scenes:
        for f in features:
            v = s.verdicts.get(f)
            if v is None:
                matrix[f][scene_id] = MatrixCell("", "")
            else:
                worst = f"dE {v.metrics.delta_e_mean:.3f}" if v.metrics.pixels else "empty"
                matrix[f][scene_id] = MatrixCell("pass" if v.passed else "fail", worst)
    return matrix


def build_report(
    suite: SuiteResult,
    record: dict,
    images_dir: Path,
    failures_only: bool = False,
    bench: dict | None = None,
    hard_cases: dict | None = None,
    mutation: dict | None = None,
    bench_history: list[dict] | None = None,
) -> Report:
    """The report's data, writing each scene's images into `images_dir`.

    `record` is the run's results (`harness.results.conform_record`), whose
    scene ids the page uses; `bench` and `hard_cases` are records already
    checked against their schemas (`harness.report_inputs`), None when not run.
    """
    ids = [r["id"] for r in record["scenes"]]
    shown = [(s, i) for s, i in zip(suite.scenes, ids, strict=True)]
    shown = [(s, i) for s, i in shown if not (failures_only and s.passed)]
    pages = tuple(_scene_page(s, i, images_dir) for s, i in shown)
    bar = base64.b64encode(_png_bytes(colour_bar())).decode()
    return Report(
        created=record["created"],
        passed=record["counts"]["passed"],
        failed=record["counts"]["failed"],
        seconds=suite.seconds,
        environment=record["environment"],
        faults=suite.faults,
        tone_mapping=TONE_MAPPING,
        features=tuple(sorted({f for s, _ in shown for f in s.features})),
        matrix=_matrix(shown),
        feature_passed={f: v["passed"] for f, v in record["features"].items()},
        scenes=pages,
        failures_only=failures_only,
        colour_bar=f"data:image/png;base64,{bar}",
        delta_e_scale_max=DELTA_E_SCALE_MAX,
        ssim_scale_min=SSIM_SCALE_MIN,
        flip_ppd=DEFAULT_PPD,
        bench=_bench_plots(bench),
        bench_specialisations=bench["bench"]["specialisations"] if bench else None,
        hard_cases=hard_cases,
        mutation=mutation,
        bench_history=bench_history,
    )


# The name the report's files carry in the folder's manifest.
REPORT_WRITER = "tracer conform --report"


def _bench_plots(bench: dict | None) -> list[dict] | None:
    if bench is None:
        return None
    from .bench_report import bench_plots

    return bench_plots(bench)


# Control characters but newline and tab: shown as escapes wherever text is rendered.
_CONTROLS = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")
# Also newline and tab: for the text of one line (a title, a path, a failure).
_LINE_CONTROLS = re.compile(r"[\x00-\x1f\x7f-\x9f]")


def _escape_controls(text: str, pattern: re.Pattern = _CONTROLS) -> str:
    """`text` with each character `pattern` matches written as a Python escape (\\x1b, \\n)."""
    return pattern.sub(lambda m: repr(m.group())[1:-1], text)


def _visible(value):
    """Jinja2's finalize: every rendered string with its control characters visible.

    Markup (text already escaped, or our own CSS and JavaScript) stays Markup:
    the escapes add no markup.
    """
    if isinstance(value, str):
        return type(value)(_escape_controls(value)) if _CONTROLS.search(value) else value
    return value


def render_html(report: Report) -> str:
    """The page: every string escaped by Jinja2's autoescape, control characters made visible."""
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        finalize=_visible,
    )
    env.filters["line"] = lambda text: _escape_controls(str(text), _LINE_CONTROLS)
    env.filters["num"] = lambda x, fmt="%.4f": "n/a" if x is None else fmt % x
    # Hard-case figures: numbers, None (not measured) or a string such as "inf".
    env.filters["figure"] = lambda x: (
        "-" if x is None else (x if isinstance(x, str) else f"{x:.4g}")
    )
    css = (TEMPLATES / "report.css").read_text()
    js = (TEMPLATES / "report.js").read_text()
    return env.get_template("report.html.j2").render(r=report, css=css, js=js)


def write_report(
    suite: SuiteResult,
    record: dict,
    out_dir: Path | OutputFolder,
    failures_only: bool = False,
    inputs: ReportInputs | None = None,
) -> Path:
    """Write the report into the output folder `out_dir`; returns the path of its index.html.

    `inputs` are the bench record and the hard-case table named on the command
    line (`harness.report_inputs`); a section with no input says "not run".
    Nothing else in `out_dir` is read. The folder is claimed
    (`harness.output_dir`): a folder holding files no tracer command wrote is
    refused. Each file is written atomically, index.html last; this command's
    files of an older report that are not rewritten are removed, and files of
    other tracer commands there (a hard-case table) stay.
    """
    if isinstance(out_dir, OutputFolder):  # claimed before the run: checked again now
        folder = claim_folder(out_dir.path, out_dir.option)
    else:
        folder = claim_folder(out_dir, "--report")
    inputs = inputs or ReportInputs()
    with folder.staging() as staging:
        try:
            report = build_report(
                suite,
                record,
                staging,
                failures_only,
                inputs.bench,
                inputs.hard_cases,
                inputs.mutation,
                inputs.bench_history,
            )
            (staging / "results.json").write_text(json.dumps(record, indent=1, allow_nan=False))
            (staging / "index.html").write_text(render_html(report), encoding="utf-8")
        except OSError as err:
            raise OutputError(f"{folder.label}: cannot write: {err.strerror}") from None
        staged = {f"images/{p.name}": p for p in sorted(staging.glob("*.png"))}
        staged["results.json"] = staging / "results.json"
        staged["index.html"] = staging / "index.html"  # last: it names the others
        folder.install(staged, REPORT_WRITER)
    folder.remove_stale(REPORT_WRITER, staged)
    return folder.path / "index.html"
