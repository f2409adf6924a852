"""Where the conformance suite lies: the checkout's scenes/, or the copy inside a wheel.

The repository keeps one copy of the suite, `scenes/` (scene files, their meshes
and `scenes/bench/`). Building a wheel installs it as package data, into
`harness/suite/` (CMakeLists.txt), so an installed `tracer conform` and `tracer
bench` need no checkout. Run from a checkout (the package's parent holds
pyproject.toml and scenes/), the checkout's own scenes are the suite, so an edit
there is what runs.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
# The suite inside an installed wheel (CMakeLists.txt installs scenes/ here).
PACKAGED_SUITE = _PACKAGE / "suite"
CHECKOUT = _PACKAGE.parent


class SuiteMissing(RuntimeError):
    """Neither a checkout's scenes/ nor a packaged suite: the install is broken (exit 3)."""


def in_checkout() -> bool:
    """Whether this package runs from the project's own checkout (not an installed wheel)."""
    return (CHECKOUT / "pyproject.toml").is_file() and (CHECKOUT / "scenes").is_dir()


def suite_dir() -> Path:
    """The folder of the suite's scene files: the checkout's scenes/, else the packaged one."""
    if in_checkout():
        return CHECKOUT / "scenes"
    if PACKAGED_SUITE.is_dir():
        return PACKAGED_SUITE
    raise SuiteMissing(
        f"no conformance suite: neither {CHECKOUT / 'scenes'} nor {PACKAGED_SUITE} exists"
        " (reinstall the package)"
    )


def bench_dir() -> Path:
    """The benchmark scenes, `bench/` inside the suite."""
    return suite_dir() / "bench"
