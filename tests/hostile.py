"""Hostile inputs for the tests: special files, bombs, and a guard that keeps a test
which would hang or read forever (as on code without the checks) from taking the
suite or the machine with it."""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import socket
import struct
import zlib
from collections.abc import Iterator
from pathlib import Path

import numpy as np

# How long one hostile input may take before the guard fails the test: loose, a
# refused input takes milliseconds.
GUARD_SECONDS = 10
# Address space a guarded call may add: a refusal allocates nothing; reading
# /dev/zero without a bound reaches this in about a second and fails with MemoryError.
GUARD_BYTES = 1 << 30


class GuardExpired(Exception):
    """A guarded call ran past its time (not an OSError, so no reader can take it for a
    read error and report it as a clean refusal)."""


def _address_space() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")


@contextlib.contextmanager
def guard(seconds: float = GUARD_SECONDS) -> Iterator[None]:
    """Fail with GuardExpired after `seconds` (a blocked open of a FIFO is interrupted)
    and with MemoryError past GUARD_BYTES more address space."""

    def expire(signum, frame):
        raise GuardExpired(f"still running after {seconds} s")

    old_handler = signal.signal(signal.SIGALRM, expire)
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = _address_space() + GUARD_BYTES
    if hard == resource.RLIM_INFINITY or cap < hard:
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old_handler)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def special_file(kind: str, path: Path) -> Path:
    """Make `path` a special file of `kind`: fifo, folder, socket, or zero (a link to
    /dev/zero, which reads forever). Returns the path."""
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "socket":
        sock = socket.socket(socket.AF_UNIX)
        sock.bind(str(path))
        sock.close()  # the socket file stays
    elif kind == "zero":
        path.symlink_to("/dev/zero")
    else:
        raise ValueError(kind)
    return path


SPECIAL_KINDS = ("fifo", "folder", "socket", "zero")


def png_declaring(width: int, height: int) -> bytes:
    """A PNG whose header declares `width` x `height` RGB pixels, with a small
    compressed start of its data: a few hundred bytes that would decode to gigabytes."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    idat = zlib.compress(b"\0" * min(3 * width + 1, 1 << 16), 9)  # the first row's start
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def npy_declaring(shape: tuple[int, ...], dtype: str = "<f4") -> bytes:
    """A .npy header declaring `shape`, with no data after it."""
    header = {"descr": dtype, "fortran_order": False, "shape": shape}
    text = repr(header).encode("latin1")
    pad = 64 - (10 + len(text) + 1) % 64
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(text) + pad + 1) + text + b" " * pad + b"\n"


def exr_declaring(path: Path, width: int, height: int) -> Path:
    """A small EXR written by OpenEXR, its header's dataWindow then patched to declare
    `width` x `height` pixels."""
    import OpenEXR

    image = np.zeros((2, 2, 3), np.float32)
    header = {"compression": OpenEXR.NO_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": image}) as f:
        f.write(str(path))
    data = bytearray(path.read_bytes())
    at = data.index(b"dataWindow\0box2i\0") + len(b"dataWindow\0box2i\0") + 4
    data[at : at + 16] = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    path.write_bytes(bytes(data))
    return path
