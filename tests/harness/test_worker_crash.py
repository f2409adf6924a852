"""A worker that dies under `conform -j N` costs its own scene at most, not the others'."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from harness.commands import conform as conform_command
from harness.task_pool import CRASH_REASON, run_tasks
from tests.harness import crashing_worker
from tests.harness.stopping import SCENE

CRASHED = "crashed"


def _run(names: list[str], tmp_path, jobs: int = 2) -> list:
    tasks = [(name, i, str(tmp_path)) for i, name in enumerate(names)]
    out: list = []
    run_tasks(crashing_worker.square, tasks, jobs, out.append, lambda _t: CRASHED)
    return out


def test_a_crashing_task_is_the_only_one_lost(tmp_path):
    names = ["a", "b", "crash", "c", "d", "e"]
    assert _run(names, tmp_path) == [0, 1, CRASHED, 9, 16, 25]


def test_a_worker_killed_once_is_retried_and_its_task_finishes(tmp_path):
    assert _run(["a", "crash-once", "b", "c"], tmp_path) == [0, 1, 4, 9]


def test_several_crashing_tasks_each_give_their_own_verdict(tmp_path):
    names = ["crash", "a", "crash", "crash", "b"]
    assert _run(names, tmp_path) == [CRASHED, 1, CRASHED, CRASHED, 16]


def test_a_single_worker_pool_survives_a_crash_too(tmp_path):
    assert _run(["a", "crash", "b"], tmp_path, jobs=1) == [0, CRASHED, 4]


@pytest.mark.parametrize("jobs", [2, 3])
def test_conform_records_only_the_crashing_scene_as_error(tmp_path, monkeypatch, jobs):
    paths = []
    for stem in ("first", "crash", "second", "third"):
        paths.append(tmp_path / f"{stem}.toml")
        shutil.copy(SCENE, paths[-1])
    monkeypatch.setattr(conform_command, "_judge", crashing_worker.judge)
    suite = conform_command.run_conform(paths, jobs=jobs, allow_outside=True)
    errors = {Path(r.path).name: r.error for r in suite.scenes}
    assert errors == {
        "first.toml": "judged first",
        "crash.toml": CRASH_REASON,
        "second.toml": "judged second",
        "third.toml": "judged third",
    }
