"""Run `tracer ARGS...` in a process where Mitsuba and Dr.Jit cannot be imported.

An import hook refuses both (as on a machine that never installed them), so any
import of them on the path under test ends the command with an internal error.
Usage: python tests/harness/without_mitsuba.py ARGS...
"""

import sys


class _Refuse:
    """A meta path finder that refuses mitsuba and drjit, and their submodules."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("mitsuba", "drjit"):
            raise ModuleNotFoundError(f"No module named {name!r} (refused by without_mitsuba)")
        return None


sys.meta_path.insert(0, _Refuse())

from harness.cli import main  # noqa: E402  (after the hook, which must see every import)

sys.exit(main(sys.argv[1:]))
