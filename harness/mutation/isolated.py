"""Run a module against a mutant's build: `python -m harness.mutation.isolated PKG MODULE ARGS`.

The installed `tracer` (an editable install's import redirect included) is set aside so
that `import tracer` loads PKG/tracer, the package `build.py` made; the module then runs
as `python -m MODULE ARGS` would.
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path


def _isolate(package: Path) -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if "ScikitBuild" not in type(f).__name__]
    for name in [n for n in sys.modules if n == "tracer" or n.startswith("tracer.")]:
        del sys.modules[name]
    sys.path.insert(0, str(package))
    import tracer._core

    where = Path(tracer._core.__file__).resolve()
    if package.resolve() not in where.parents:
        raise SystemExit(f"isolated: tracer._core came from {where}, not {package}")


def main() -> None:
    package, module, *args = sys.argv[1:]
    _isolate(Path(package))
    sys.argv = [module, *args]
    runpy.run_module(module, run_name="__main__", alter_sys=True)


if __name__ == "__main__":
    main()
