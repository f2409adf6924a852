"""The report's mutation section: a `python -m harness.mutation --json` record, named by
`--mutation FILE`, schema-checked and escaped like every other input."""

import json

from harness.cli import main
from harness.mutation.run import Outcome, Run, save
from harness.report import write_report
from harness.report_inputs import read_report_inputs

from .report_fixture import synthetic_suite

HOSTILE = "<script>alert(1)</script>"


def _record(path):
    run = Run(seed=42, count=3, sites=2527, generated_seed=42)
    common = dict(file="sphere.h", line=30, function="intersect", operator="relational")
    run.outcomes = [
        Outcome("k1", **common, original="<", replacement="<=", text="a < b", status="killed",
                stage="conform16", reason="conform x.toml: bias"),
        Outcome("k2", **common, original="+", replacement="-", text=HOSTILE, status="survived",
                changed=["hardcases.cases[3].figures.tutorial"]),
        Outcome("k3", **common, original="1", replacement="0", text="x = 1;",
                status="uncompilable"),
    ]  # fmt: skip
    save(run, path)
    return path


def test_the_section_shows_score_and_survivors_escaped(tmp_path):
    inputs = read_report_inputs(mutation=_record(tmp_path / "m.json"))
    suite, record = synthetic_suite()
    page = write_report(suite, record, tmp_path / "report", inputs=inputs).read_text()
    assert "Mutation score: 0.500" in page and "seed 42: 1 killed, 1 survived" in page
    assert "hardcases.cases[3].figures.tutorial" in page
    assert HOSTILE not in page and "&lt;script&gt;" in page


def test_a_record_not_of_the_schema_is_one_line_and_exit_2(tmp_path, capsys):
    path = _record(tmp_path / "m.json")
    doc = json.loads(path.read_text())
    doc["mutants"][0]["line"] = "30"
    path.write_text(json.dumps(doc))
    scene = tmp_path / "s.toml"
    scene.write_text("")
    argv = ["conform", str(scene), "--report", str(tmp_path / "r"), "--mutation", str(path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mutants[0].line" in err and str(path) in err
    assert not (tmp_path / "r").exists()


def test_mutation_without_report_is_refused(tmp_path, capsys):
    argv = ["conform", "--mutation", str(_record(tmp_path / "m.json"))]
    assert main(argv) == 2
    assert "--mutation: shown only in a report" in capsys.readouterr().err
