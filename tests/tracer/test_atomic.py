"""The one atomic writer: its temporaries' naming, modes, cleanup and early checks."""

from __future__ import annotations

import errno
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import tracer
from tracer import atomic
from tracer.atomic import (
    atomic_path,
    check_writable,
    is_temporary,
    remove_live_temporaries,
    sweep_stale,
    write_bytes_atomic,
)
from tracer.errors import OutputError


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_temporaries_carry_the_marker_and_files_follow_the_umask(tmp_path):
    old = os.umask(0o002)
    try:
        with atomic_path(tmp_path / "out.png") as tmp:
            assert is_temporary(tmp.name) and f".tracer-tmp.{os.getpid()}." in tmp.name
            assert tmp.stat().st_mode & 0o777 == 0o664  # reserved with its final mode
            tmp.write_bytes(b"x")
    finally:
        os.umask(old)
    assert (tmp_path / "out.png").stat().st_mode & 0o777 == 0o664
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


def test_a_name_that_fits_alone_fits_with_the_temporary_suffix(tmp_path):
    name = "a" * 251 + ".png"  # 255 bytes: the most a name may have
    write_bytes_atomic(tmp_path / name, b"x")
    assert (tmp_path / name).read_bytes() == b"x"


def test_sweep_removes_only_old_temporaries_of_dead_writers(tmp_path):
    dead, old = _dead_pid(), time.time() - 2 * atomic.STALE_MIN_AGE_S
    stale = tmp_path / f".out.png.tracer-tmp.{dead}.abc123.png"
    young = tmp_path / f".out.png.tracer-tmp.{dead}.young1.png"
    live = tmp_path / f".out.png.tracer-tmp.{os.getppid()}.live12.png"
    others = tmp_path / f".out.png.{dead}.tmp"  # not of our naming
    for p in (stale, young, live, others):
        p.write_bytes(b"half")
    for p in (stale, live, others):
        os.utime(p, (old, old))
    assert sweep_stale(tmp_path) == [stale]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        p.name for p in (young, live, others)
    )


def test_a_write_sweeps_its_folder_first(tmp_path):
    stale = tmp_path / f".a.npy.tracer-tmp.{_dead_pid()}.abc123.npy"
    stale.write_bytes(b"half")
    old = time.time() - 2 * atomic.STALE_MIN_AGE_S
    os.utime(stale, (old, old))
    tracer.write_image(np.zeros((2, 2, 3)), tmp_path / "a.npy")
    assert [p.name for p in tmp_path.iterdir()] == ["a.npy"]


def test_remove_live_temporaries_removes_this_process_open_ones(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(tmp_path / "a.bin") as tmp:
            tmp.write_bytes(b"half")
            remove_live_temporaries()  # what the SIGTERM handler calls
            assert not tmp.exists()
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_a_full_disk_is_one_line_and_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "a.npy"
    target.write_bytes(b"old")

    def full(image, path):
        path.write_bytes(b"half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setitem(tracer.image_io._WRITERS, ".npy", full)
    with pytest.raises(OutputError, match="a.npy: cannot write: No space left on device"):
        tracer.write_image(np.zeros((2, 2, 3)), target)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.npy"]


@pytest.mark.parametrize(
    ("make", "name", "message"),
    [
        (lambda d: (d / "x.png").mkdir(), "x.png", "-o {}: is a folder, not a file"),
        (
            lambda d: (d / "f.txt").write_text("mine"),
            "f.txt/x.png",
            "f.txt is a file, not a folder",
        ),
        (lambda d: None, "a" * 252 + ".png", "too long"),
    ],
    ids=["folder", "under-a-file", "too-long"],
)
def test_check_writable_refuses_before_any_work(tmp_path, make, name, message):
    make(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(OutputError) as err:
        check_writable(tmp_path / name, "-o")
    assert message.format(tmp_path / name) in str(err.value) and "\n" not in str(err.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_check_writable_refuses_a_read_only_folder(tmp_path, monkeypatch):
    def denied(*args, **kwargs):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    if os.geteuid() != 0:  # root writes anyway: stand in for the kernel's refusal
        (tmp_path / "ro").mkdir(mode=0o555)
    else:
        (tmp_path / "ro").mkdir()
        monkeypatch.setattr(atomic.tempfile, "mkstemp", denied)
    with pytest.raises(OutputError, match="cannot write in .*ro: Permission denied"):
        check_writable(tmp_path / "ro" / "x.png", "-o")


def test_check_writable_creates_a_missing_parent_with_the_umask(tmp_path, umask_022):
    check_writable(tmp_path / "new" / "deeper" / "x.png", "-o")
    assert (tmp_path / "new" / "deeper").stat().st_mode & 0o777 == 0o755
    assert list((tmp_path / "new" / "deeper").iterdir()) == []
