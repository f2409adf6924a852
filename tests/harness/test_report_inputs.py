"""The report's other inputs: only the files named (--bench, --hard-cases), each read as
untrusted input; a bad one is one line naming the file and the key, exit 2, nothing written."""

import json
import os
import subprocess
from pathlib import Path

import pytest

from harness.report import write_report

from .report_fixture import synthetic_suite, write_bench, write_hard_cases

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "sphere-one-light.toml"


def test_files_lying_in_the_report_folder_are_not_read(tmp_path, monkeypatch):
    out = tmp_path / "report"
    out.mkdir()
    write_bench(monkeypatch, report=out)  # tracer bench --report writes out/bench.json
    write_hard_cases(out / "hard-cases.json")
    suite, record = synthetic_suite()
    page = write_report(suite, record, out).read_text()
    # bench, bench history, hard cases, mutation
    assert page.count('<p class="not-run">not run') == 4
    assert "far-sphere-1e4" not in page and "<svg" not in page


def test_named_inputs_are_shown_and_kept_where_they_lie(tmp_path, monkeypatch):
    from harness.report_inputs import read_report_inputs

    out = tmp_path / "report"
    out.mkdir()
    write_bench(monkeypatch, report=out)
    write_hard_cases(out / "hard-cases.json")
    inputs = read_report_inputs(out / "bench.json", out / "hard-cases.json")
    suite, record = synthetic_suite()
    page = write_report(suite, record, out, inputs=inputs).read_text()
    assert page.count("not run") == 2 and "--mutation FILE" in page
    assert "--bench-history DIR" in page
    assert "far-sphere-1e4" in page and page.count("<svg") == 1
    assert "no shadow rays (lone sphere)" in page
    assert {"bench.json", "hard-cases.json"} <= {p.name for p in out.iterdir()}


def test_what_the_writers_write_their_readers_accept(tmp_path, monkeypatch):
    from harness.bench_schema import read_bench
    from harness.hardcases.table import read_table

    record = write_bench(monkeypatch, tmp_path / "bench.json")
    assert read_bench(tmp_path / "bench.json") == json.loads(json.dumps(record))
    table = read_table(write_hard_cases(tmp_path / "hard.json"))
    assert table["cases"][1]["figures"]["tutorial"] == "inf"


RAW = "@raw@"


def _set(path: str, value, raw: str | None = None):
    """A change to a parsed document: the value at dotted `path` (list items by index);
    with `raw`, that text in the file instead (JSON that json.dumps cannot write)."""

    def change(doc):
        *parents, last = path.split(".")
        for key in parents:
            doc = doc[int(key)] if isinstance(doc, list) else doc[key]
        doc[int(last) if isinstance(doc, list) else last] = RAW if raw else value
        return raw

    return change


# (option, change to the valid file or raw text, the key or words the line must name)
BAD = [
    ("--hard-cases", _set("schema_version", True), "schema_version: expected 1"),
    ("--hard-cases", _set("schema", "whitted-harness-results"), "schema: expected"),
    ("--hard-cases", _set("cases.0.samples", 1.5), "cases[0].samples: expected an integer"),
    ("--hard-cases", _set("cases.0.figures.tracer", "<b>"), "cases[0].figures.tracer"),
    ("--hard-cases", _set("cases.1.setup", None), "cases[1].setup: expected a string"),
    ("--hard-cases", _set("extra", 1), "extra: unknown key"),
    ("--bench", _set("kind", "conform"), 'kind: expected "bench"'),
    ("--bench", _set("bench.scenes.0.runs.0.spp", "16"), "bench.scenes[0].runs[0].spp"),
    ("--bench", _set("bench.scenes.0.title", ["x"]), "bench.scenes[0].title"),
    ("--bench", _set("bench.scenes.0.derived.throughput.1.ratio", "x3"), 'throughput["1"].ratio'),
    ("--bench", _set("bench.specialisations.0.same_image", 1), "specialisations[0].same_image"),
    ("--bench", "{", "line 1 column 2"),
    ("--bench", '{"schema": NaN}', "NaN is not a JSON number"),
    ("--bench", _set("seconds", None, raw="1e999"), "seconds: expected a finite number"),
    ("--bench", "[" * 100_000, "nested too deeply"),
    ("--bench", "1" * 5000, "not valid JSON here"),
    ("--bench", b"\xff\xfe", "not UTF-8"),
]


def _conform(args, capsys, monkeypatch):
    from harness import cli
    from harness.commands import conform

    def no_render(*a, **k):
        raise AssertionError("a scene rendered before the inputs were checked")

    monkeypatch.setattr(conform, "conform_scene", no_render)
    status = cli.main(["conform", str(SCENE), *args])
    err = capsys.readouterr().err
    return status, err


@pytest.mark.parametrize("option,change,words", BAD, ids=[w for _, _, w in BAD])
def test_a_bad_input_is_one_line_naming_the_file_and_key(
    option, change, words, tmp_path, monkeypatch, capsys
):
    path = tmp_path / "input.json"
    if callable(change):
        if option == "--bench":
            write_bench(monkeypatch, path)
        else:
            write_hard_cases(path)
        doc = json.loads(path.read_text())
        raw = change(doc)
        path.write_text(json.dumps(doc).replace(f'"{RAW}"', raw or f'"{RAW}"'))
    else:
        path.write_bytes(change if isinstance(change, bytes) else change.encode())
    capsys.readouterr()
    out = tmp_path / "report"
    status, err = _conform(["--report", str(out), option, str(path)], capsys, monkeypatch)
    assert status == 2 and err.startswith(f"tracer: error: {path}: ") and err.count("\n") == 1
    assert words in err, err
    assert not out.exists()


def _fifo(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    return tmp_path / "fifo"


def _big(tmp_path):
    from tracer.limits import MAX_REPORT_INPUT_BYTES

    (tmp_path / "big.json").write_bytes(b" " * (MAX_REPORT_INPUT_BYTES + 1))
    return tmp_path / "big.json"


SPECIAL = {
    "fifo": (_fifo, "is not a regular file"),
    "device": (lambda tmp: Path("/dev/zero"), "is not a regular file"),
    "folder": (lambda tmp: tmp, "is a directory"),
    "missing": (lambda tmp: tmp / "absent.json", "cannot read: No such file"),
    "too large": (_big, "exceed the limit"),
}


@pytest.mark.parametrize("kind", SPECIAL)
def test_special_and_oversized_files_are_refused_unread(kind, tmp_path, monkeypatch, capsys):
    make, words = SPECIAL[kind]
    path = make(tmp_path)
    out = tmp_path / "report"
    status, err = _conform(["--report", str(out), "--hard-cases", str(path)], capsys, monkeypatch)
    assert status == 2 and err.count("\n") == 1 and str(path) in err and words in err, err
    assert not out.exists()


def test_an_input_without_a_report_is_a_usage_error(tmp_path, monkeypatch, capsys):
    status, err = _conform(["--bench", str(tmp_path / "b.json")], capsys, monkeypatch)
    assert status == 2 and "--bench" in err and "--report" in err


def _make_conform(tmp_path: Path, hard_status: int, *variables: str) -> str:
    """The arguments `make conform` gives tracer conform, with both programs stand-ins
    (the hard-case run exits `hard_status`) and setup taken as done."""
    log = tmp_path / "log"
    # The stand-in python exits `hard_status` for the hard cases and 0 for the report.
    script = (
        f'#!/bin/sh\necho python "$@" >> {log}\n'
        f'case "$2" in harness.hardcases) exit {hard_status};; esac\nexit 0\n'
    )
    (tmp_path / "python").write_text(script)
    (tmp_path / "python").chmod(0o755)
    run = subprocess.run(
        ["make", "-s", "-C", str(ROOT), "-o", "setup", "-o", "build/.setup-done", "conform",
         f"PYTHON={tmp_path / 'python'}", f"REPORT={tmp_path / 'r'}", *variables],
        capture_output=True, text=True, timeout=30,
        env={**os.environ, "PATH": f"{tmp_path}:{os.environ['PATH']}"},
    )  # fmt: skip
    assert (run.returncode == 0) == (hard_status == 0), run.stderr
    return log.read_text().splitlines()[-1]


def test_make_conform_names_the_files_it_shows(tmp_path):
    table = f"--hard-cases {tmp_path / 'r' / 'hard-cases.json'}"
    report = f"python -m harness.cli conform --report {tmp_path / 'r'} {table}"
    assert _make_conform(tmp_path, 0) == report
    assert _make_conform(tmp_path, 1).endswith(table)  # a failed case: the table is written
    assert "--hard-cases" not in _make_conform(tmp_path, 2)  # no table written
    line = _make_conform(tmp_path, 0, "BENCH=b/bench.json")
    assert line.endswith(f"{table} --bench b/bench.json")
