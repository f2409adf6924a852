"""The layering, read from the source: Mitsuba only in reference/, commands only from
the command line, the tracer on its own.

Each rule scans every import statement of the source tree (those inside functions
included) with `ast`, so a lazy import breaks it as surely as one at the top.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# The packages of the source tree, and the tests (tests/reference tests Mitsuba itself).
SOURCE = ("tracer", "harness", "reference", "tests")
MITSUBA_MODULES = ("mitsuba", "drjit")
# Modules of the reference renderer: the only ones that may import Mitsuba.
REFERENCE_PARTS = (("reference",), ("tests", "reference"))
# Entry points, which dispatch to the command modules; every other module is a library.
ENTRY_POINTS = ("cli.py", "__main__.py")


def _module_name(path: Path, root: Path) -> tuple[str, ...]:
    parts = path.relative_to(root).with_suffix("").parts
    return parts[:-1] if parts[-1] == "__init__" else parts


def imported(path: Path, root: Path = ROOT) -> Iterator[str]:
    """Every module `path` imports, by absolute dotted name: for `from A import b`
    both A and A.b (b may be a module); relative imports resolved."""
    module = _module_name(path, root)
    package = module if path.name == "__init__.py" else module[:-1]
    for node in ast.walk(ast.parse(path.read_bytes(), filename=str(path))):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else ()
            name = ".".join([*base, *([node.module] if node.module else [])])
            yield name
            yield from (f"{name}.{alias.name}" for alias in node.names)
        elif (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")
            and node.args
            and isinstance(node.args[0], ast.Constant)
        ):
            yield str(node.args[0].value)


def _sources(root: Path = ROOT) -> list[Path]:
    return sorted(p for top in SOURCE for p in (root / top).rglob("*.py"))


def _within(name: str, top: str) -> bool:
    return name == top or name.startswith(top + ".")


def _offences(paths: list[Path], allowed, forbidden: tuple[str, ...], root: Path) -> list[str]:
    out = []
    for path in paths:
        if allowed(path.relative_to(root).parts):
            continue
        for name in imported(path, root):
            if any(_within(name, top) for top in forbidden):
                out.append(f"{path.relative_to(root)} imports {name}")
    return sorted(set(out))


def mitsuba_offences(root: Path = ROOT) -> list[str]:
    """Imports of Mitsuba or Dr.Jit outside the reference renderer."""

    def allowed(parts: tuple[str, ...]) -> bool:
        return any(parts[: len(r)] == r for r in REFERENCE_PARTS)

    return _offences(_sources(root), allowed, MITSUBA_MODULES, root)


def command_offences(root: Path = ROOT) -> list[str]:
    """Imports of harness.commands by a library module of the harness."""

    def allowed(parts: tuple[str, ...]) -> bool:
        return parts[:2] == ("harness", "commands") or parts[-1] in ENTRY_POINTS

    paths = [p for p in _sources(root) if p.relative_to(root).parts[0] == "harness"]
    return _offences(paths, allowed, ("harness.commands",), root)


def tracer_offences(root: Path = ROOT) -> list[str]:
    """Imports of the harness or the reference renderer by the tracer."""
    paths = [p for p in _sources(root) if p.relative_to(root).parts[0] == "tracer"]
    return _offences(paths, lambda parts: False, ("harness", "reference"), root)


def test_only_the_reference_renderer_imports_mitsuba():
    assert mitsuba_offences() == []


def test_no_library_module_imports_a_command_module():
    assert command_offences() == []


def test_the_tracer_imports_neither_the_harness_nor_the_reference():
    assert tracer_offences() == []


@pytest.fixture
def planted(tmp_path: Path) -> Path:
    """A tree with one offence of each rule, each written a different way."""
    files = {
        "harness/__init__.py": "",
        "harness/bench.py": "def f():\n    import mitsuba as mi\n",
        "harness/hardcases/__init__.py": "",
        "harness/hardcases/rays.py": "from drjit import cuda\n",
        "harness/report.py": "def f():\n    from .commands.bench import plots\n",
        "harness/report_data.py": "from . import commands\n",
        "harness/hardcases/table.py": "from ..commands import bench\n",
        "harness/cli.py": "from .commands import bench\n",
        "harness/commands/__init__.py": "",
        "harness/commands/bench.py": "import importlib\nimportlib.import_module('mitsuba')\n",
        "reference/__init__.py": "import mitsuba\nimport drjit\n",
        "tests/reference/test_x.py": "import mitsuba\n",
        "tracer/__init__.py": "from harness.gates import Limits\n",
    }
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return tmp_path


def test_the_scans_find_planted_imports_wherever_they_sit(planted):
    assert mitsuba_offences(planted) == [
        "harness/bench.py imports mitsuba",
        "harness/commands/bench.py imports mitsuba",
        "harness/hardcases/rays.py imports drjit",
        "harness/hardcases/rays.py imports drjit.cuda",
    ]
    assert command_offences(planted) == [
        "harness/hardcases/table.py imports harness.commands",
        "harness/hardcases/table.py imports harness.commands.bench",
        "harness/report.py imports harness.commands.bench",
        "harness/report.py imports harness.commands.bench.plots",
        "harness/report_data.py imports harness.commands",
    ]
    assert tracer_offences(planted) == [
        "tracer/__init__.py imports harness.gates",
        "tracer/__init__.py imports harness.gates.Limits",
    ]
