"""The mutation test's machinery: its sites, keys, equivalents file, score and isolation.

(The run itself builds the core per mutant: `make mutation`, outside CI.)
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from harness.mutation import equivalents
from harness.mutation.score import wilson_lower
from harness.mutation.sites import all_mutants

SOURCE = textwrap.dedent(
    """\
    #include <array>
    // a comment with a < b and 1 + 2
    double area(double r) {
        std::array<float, 3> a{};  /* x * y */
        const char* s = "a < b";
        if (r < 0.0 && !ok(r)) return -1.0;
        if (f.light_scale > 1.0) r = r * 2.0;
        total += r * r;
        return 3.0 * r * r;
    }
    """
)


def _mutants(tmp_path: Path, text: str = SOURCE) -> list:
    (tmp_path / "faults.h").write_text("struct Faults {\n    double light_scale = 1.0;\n};\n")
    (tmp_path / "area.h").write_text(text)
    return all_mutants(tmp_path)


def test_sites_skip_comments_strings_templates_and_fault_switches(tmp_path):
    found = {(m.line, m.operator, m.original, m.replacement) for m in _mutants(tmp_path)}
    lines = {line for line, *_ in found}
    assert lines == {4, 6, 8, 9}  # the array's size, the condition, the sum, the return
    assert (6, "relational", "<", "<=") in found
    assert (6, "logical", "&&", "||") in found
    assert (6, "logical", "!", "") in found
    assert (8, "assignment", "+=", "-=") in found
    assert (9, "arithmetic", "*", "/") in found
    assert (9, "constant", "3.0", "6.0") in found
    assert (8, "delete", "total += r * r;", "") in found
    assert not any(op == "relational" and line == 4 for line, op, *_ in found)


def test_keys_name_file_function_operator_and_line(tmp_path):
    ms = _mutants(tmp_path)
    assert len({m.key for m in ms}) == len(ms)
    m = next(m for m in ms if m.operator == "relational" and m.replacement == "<=")
    assert m.key.startswith("area.h:area:relational:<-><=:")
    assert "if (r <= 0.0 && !ok(r)) return -1.0;" in m.apply(SOURCE)


def test_a_changed_line_is_a_stale_mutant(tmp_path):
    m = next(m for m in _mutants(tmp_path) if m.line == 9)
    with pytest.raises(ValueError, match="has changed"):
        m.apply(SOURCE.replace("return 3.0", "return 4.0"))
    moved = {x.key for x in _mutants(tmp_path, SOURCE.replace("return 3.0", "return 4.0"))}
    assert m.key not in moved


def test_deleted_statement_keeps_the_line_count(tmp_path):
    m = next(m for m in _mutants(tmp_path) if m.operator == "delete")
    out = m.apply(SOURCE)
    assert out.count("\n") == SOURCE.count("\n") and "total +=" not in out


def test_every_judged_equivalent_names_a_mutant_of_today_with_a_reason():
    keys = {m.key for m in all_mutants(Path("tracer/src"))}
    judged = equivalents.load()
    assert equivalents.stale(judged, keys) == []
    assert all(e.reason for e in judged.values())


def test_the_core_has_sites_of_every_class_and_none_in_fault_code():
    ms = all_mutants(Path("tracer/src"))
    assert {m.operator for m in ms} >= {"arithmetic", "relational", "logical", "constant", "delete"}
    assert not [m for m in ms if "fault" in m.text.lower() or m.file == "faults.h"]


def test_stale_equivalent_is_reported(tmp_path):
    f = tmp_path / "e.toml"
    f.write_text('[[equivalent]]\nkey = "x.h:f:constant:1->0:abc:0"\nreason = "dead"\n')
    assert equivalents.stale(equivalents.load(f), set()) == ["x.h:f:constant:1->0:abc:0"]
    f.write_text('[[equivalent]]\nkey = "x"\nreason = " "\n')
    with pytest.raises(ValueError, match="needs a key and a reason"):
        equivalents.load(f)


def test_wilson_lower_bound():
    assert wilson_lower(190, 200) == pytest.approx(0.9104, abs=1e-4)
    assert wilson_lower(100, 100) == pytest.approx(0.9630, abs=1e-4)
    assert wilson_lower(0, 10) == pytest.approx(0.0, abs=1e-12)


def test_isolated_imports_the_mutants_package_not_the_installed_one(tmp_path):
    pkg = tmp_path / "pkg" / "tracer"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "_core.py").write_text("")
    (tmp_path / "show.py").write_text("import tracer._core\nprint(tracer._core.__file__)\n")
    cmd = [sys.executable, "-m", "harness.mutation.isolated", str(tmp_path / "pkg"), "show"]
    env = dict(os.environ, PYTHONPATH=f"{Path.cwd()}:{tmp_path}")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    assert out.strip() == str(pkg / "_core.py")
