"""GitHub Actions output of a conformance run (`tracer conform --github`).

Each scene that failed or could not be judged prints one ``::error`` workflow
command on stdout, pointing at its scene file, with its failure lines and the
command that reproduces it; GitHub shows these as annotations. When
`SUMMARY_ENV` is set (the runner sets it for each step) a Markdown table of the
run is appended to that file, the runner's own protocol: the file holds the
summaries of the steps before, so it is appended to, never replaced. Values are
escaped as the workflow commands require (``%``, CR and LF everywhere, ``:`` and
``,`` in properties too) and as HTML in the table.
"""

from __future__ import annotations

import html
import os
from pathlib import Path

from tracer.errors import OutputError

from .conform import SceneResult, SuiteResult
from .reproduce import reproduce_command

SUMMARY_ENV = "GITHUB_STEP_SUMMARY"


def _data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _property(text: str) -> str:
    return _data(text).replace(":", "%3A").replace(",", "%2C")


def annotation(scene: SceneResult) -> str:
    """The ``::error`` command of a failed scene."""
    lines = [*scene.failures, f"reproduce: {reproduce_command(scene)}"]
    title = f"tracer conform: {Path(scene.path).name} " + (
        "could not be judged" if scene.error is not None else "failed"
    )
    where = f"file={_property(scene.path)},title={_property(title)}"
    return f"::error {where}::{_data(chr(10).join(lines))}"


def _cell(text: object) -> str:
    return html.escape(" ".join(str(text).split())).replace("|", "&#124;")


def summary_markdown(result: SuiteResult) -> str:
    """The step summary: counts, then one row per scene."""
    failed = [s for s in result.scenes if not s.passed]
    rows = [
        f"### tracer conform: {len(result.scenes) - len(failed)} passed, {len(failed)} failed"
        f" ({len(result.errors)} could not be judged)",
        "",
        "| verdict | scene | SSIM | Delta E mean | failures |",
        "| --- | --- | --- | --- | --- |",
    ]
    for s in result.scenes:
        verdict = "ERROR" if s.error is not None else "pass" if s.passed else "FAIL"
        o = s.overall
        rows.append(
            f"| {verdict} | {_cell(Path(s.path).name)} | {o.ssim:.5f} | {o.delta_e_mean:.4f}"
            f" | {'<br>'.join(_cell(f) for f in s.failures)} |"
        )
    return "\n".join(rows) + "\n\n"


def summary_path() -> Path | None:
    """Where the step summary goes: `SUMMARY_ENV`, or None when unset."""
    value = os.environ.get(SUMMARY_ENV)
    return Path(value) if value else None


def append_summary(result: SuiteResult, path: Path) -> None:
    """Append the step summary to `path` in one write (OutputError when it cannot)."""
    data = summary_markdown(result).encode("utf-8", "backslashreplace")
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            while data:
                data = data[os.write(fd, data) :]
        finally:
            os.close(fd)
    except OSError as err:
        raise OutputError(f"{SUMMARY_ENV} {path}: cannot append: {err.strerror or err}") from None


def print_annotations(result: SuiteResult) -> None:
    for s in result.scenes:
        if not s.passed:
            print(annotation(s), flush=True)
