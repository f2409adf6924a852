"""Options for the whole test suite: approving golden digests (tests/golden)."""

from __future__ import annotations

import os

import pytest

FULL_ENV = "TRACER_GOLDEN_FULL"


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("golden digests")
    group.addoption(
        "--update-digests",
        action="store_true",
        help="re-render the suite and rewrite tests/golden/digests.json (approves every change; "
        f"with {FULL_ENV}=1 digests-full.json), before the tests run",
    )
    group.addoption("--digest-reason", default="", help="why the digests changed (required)")


def pytest_sessionstart(session: pytest.Session) -> None:
    config = session.config
    if not config.getoption("--update-digests") or hasattr(config, "workerinput"):
        return  # only the controlling process of an -n run writes the file
    from harness.digests.__main__ import main

    argv = ["--update", "--quiet", "--reason", config.getoption("--digest-reason")]
    if os.environ.get(FULL_ENV) == "1":
        argv.append("--full")
    if (status := main(argv)) != 0:
        pytest.exit(f"--update-digests: not updated (status {status})", returncode=status)


@pytest.fixture(autouse=True)
def _bench_history_in_tmp(tmp_path_factory, monkeypatch) -> None:
    """Every test's `tracer bench` adds to a history of its own, never the checkout's."""
    monkeypatch.setenv("TRACER_BENCH_HISTORY", str(tmp_path_factory.mktemp("bench-history")))
