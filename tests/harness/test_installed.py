"""The package as a wheel installs it: no checkout beside it, inside someone else's repository.

Each test copies the three packages into a site folder inside a fresh git
repository (as a virtual environment inside a user's project would hold them)
and runs Python there with no `.pth` processing (`-S`), so neither an editable
install nor the checkout can answer for the copy. The wheel itself is built,
installed and run in CI (`.ci/wheel-check`).
"""

from __future__ import annotations

import json
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest
import tracer._core

import harness
import reference
import tracer

SCENES = Path(__file__).parents[2] / "scenes"


def _git(repo: Path, *args: str) -> str:
    who = ["-c", "user.name=user", "-c", "user.email=user@example.invalid"]
    out = subprocess.run(["git", "-C", str(repo), *who, *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


@pytest.fixture
def installed(tmp_path: Path) -> Path:
    """The packages copied into user/.venv/site, user/ a git repository with one commit."""
    user = tmp_path / "user"
    (user / "notes.txt").parent.mkdir()
    (user / "notes.txt").write_text("the user's own project\n")
    _git(user, "init", "-q")
    _git(user, "add", "notes.txt")
    _git(user, "commit", "-q", "-m", "the user's commit")
    site_dir = user / ".venv" / "site"
    skip = shutil.ignore_patterns("__pycache__", "*.so", "suite", "_build.json")
    for package in (tracer, reference, harness):
        shutil.copytree(Path(package.__file__).parent, site_dir / package.__name__, ignore=skip)
    shutil.copy(tracer._core.__file__, site_dir / "tracer")
    return site_dir


def _run(site_dir: Path, code: str) -> subprocess.CompletedProcess:
    """`code` run by Python with `site_dir` first on its path, from the user's repository."""
    path = [str(site_dir), *site.getsitepackages()]
    prelude = f"import sys; sys.path[:0] = {path!r}\n"
    return subprocess.run(
        [sys.executable, "-S", "-c", prelude + code],
        cwd=site_dir.parents[1],
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin", "HOME": str(site_dir.parents[1])},
        timeout=120,
    )


COMMIT = "from harness.results import environment; print(environment()['git_commit'])"


def test_an_installed_package_never_stamps_the_users_commit(installed):
    users = _git(installed.parents[1], "rev-parse", "--short", "HEAD")
    out = _run(installed, COMMIT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() != users
    assert out.stdout.strip() == "None"  # no build record: unknown, not a guess


def test_the_commit_recorded_at_build_time_is_the_one_stamped(installed):
    (installed / "harness" / "_build.json").write_text(
        json.dumps({"version": tracer.__version__, "commit": "0123abc"})
    )
    out = _run(installed, COMMIT)
    assert out.stdout.strip() == "0123abc", out.stderr
    out = _run(installed, "from harness.cli import main; main(['--version'])")
    assert out.stdout == f"tracer {tracer.__version__} (0123abc)\n", out.stderr


def test_conform_with_no_arguments_runs_the_packaged_suite(installed):
    shutil.copytree(SCENES, installed / "harness" / "suite")
    # Each scene's work is replaced by a recorded failure: what matters is which scenes ran.
    code = (
        "import harness.commands.conform as c\n"
        "c._judge = lambda task: c.SceneFailure('judged ' + str(task[0]))\n"
        "from harness.cli import main\n"
        "sys.exit(main(['conform', '--feature', 'mesh']))\n"
    )
    out = _run(installed, code)
    assert out.returncode == 3, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.startswith("ERROR ")]
    judged = sorted(line.split(" judged ", 1)[1] for line in rows)
    names = sorted(p.name for p in SCENES.glob("mesh-*.toml"))
    assert [Path(p).name for p in judged] == names
    assert all(Path(p).parent == installed / "harness" / "suite" for p in judged)


def test_bench_specialisation_runs_read_the_packaged_suite(installed):
    shutil.copytree(SCENES, installed / "harness" / "suite")
    # The timing replaced: each render runs once, so only the scenes' paths matter.
    code = (
        "import harness.bench as b, tracer\n"
        "loaded = []\n"
        "real = tracer.load_scene\n"
        "b.tracer.load_scene = lambda p, **k: loaded.append(str(p)) or real(p, **k)\n"
        "def once(renders, **k):\n"
        "    return {n: b.Timed(None, r(), [1.0]) for n, r in renders.items()}\n"
        "b.interleaved = once\n"
        "b.specialisation_runs(spp=1)\n"
        "print('\\n'.join(loaded))\n"
    )
    out = _run(installed, code)
    assert out.returncode == 0, out.stderr
    loaded = [Path(p) for p in out.stdout.split()]
    assert len(loaded) == 5
    assert all((installed / "harness" / "suite") in p.parents for p in loaded)


def test_suite_option_runs_ones_own_folder(tmp_path, monkeypatch, capsys):
    import harness.commands.conform as command
    from harness.cli import main

    monkeypatch.setattr(command, "_judge", lambda task: command.SceneFailure(f"judged {task[0]}"))
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "one.toml").write_text((SCENES / "sphere-one-light.toml").read_text())
    assert main(["conform", "--suite", str(mine)]) == 3
    assert f"judged {mine / 'one.toml'}" in capsys.readouterr().out
    assert main(["conform", "--suite", str(tmp_path / "absent")]) == 2
    assert "--suite" in capsys.readouterr().err
    assert main(["conform", str(mine / "one.toml"), "--suite", str(mine)]) == 2
