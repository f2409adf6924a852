"""Progress of long work: a bar on a terminal, a line a minute off one (issue 23)."""

from __future__ import annotations

import io

from harness import progress as progress_module
from harness.progress import LOG_INTERVAL_S, Progress


class _Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def test_off_a_terminal_a_line_a_minute_and_none_for_short_work(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(progress_module.time, "monotonic", clock)
    log = io.StringIO()
    p = Progress("scene.toml: reference", log)
    for step in range(1, 11):
        clock.now += LOG_INTERVAL_S / 4  # 10 steps of 15 s: 150 s in all
        p(step / 10)
    lines = log.getvalue().splitlines()
    assert lines == [
        "scene.toml: reference: 40% after 60 s",
        "scene.toml: reference: 80% after 120 s",
    ]
    quick = io.StringIO()
    q = Progress("quick", quick)
    for step in range(1, 101):
        clock.now += 0.5
        q(step / 100)
    assert quick.getvalue() == ""
