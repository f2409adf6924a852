"""A private build of the core for mutants: its own source copy, build folder and package.

The tree under `root` holds a copy of the core's sources (the one file a mutant changes
is rewritten there, never in the repository), a CMake build folder configured once and
rebuilt incrementally, and `pkg/tracer`: the Python package with the freshly built
extension, which `isolated.py` imports in place of the installed one.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .sites import Mutant

REPO = Path(__file__).resolve().parents[2]
# A build that takes longer than this is stuck (a template recursion a mutant started).
BUILD_TIMEOUT_S = 900


@dataclass(frozen=True)
class BuildResult:
    ok: bool
    seconds: float
    log: str  # the compiler's last lines when it failed


class MutantBuild:
    """One build folder: `build(mutant)` compiles the core with `mutant` applied (None:
    unchanged) and installs it into `package`; with `sanitize`, only the C++ test driver,
    under AddressSanitizer and UndefinedBehaviorSanitizer (as `make sanitize` builds it)."""

    def __init__(self, root: Path, repo: Path = REPO, sanitize: bool = False) -> None:
        self.root, self.repo, self.sanitize = root, repo, sanitize
        self.tree, self.out = root / "tree", root / "cmake"
        self.package = root / "pkg"
        self.src = self.tree / "tracer" / "src"

    def prepare(self) -> None:
        """Copy the sources and the Python package, configure once."""
        if self.tree.exists():
            shutil.rmtree(self.tree)
        (self.tree / "tests").mkdir(parents=True)
        shutil.copy2(self.repo / "CMakeLists.txt", self.tree)
        shutil.copytree(self.repo / "tracer" / "src", self.src)
        shutil.copytree(self.repo / "tests" / "cpp", self.tree / "tests" / "cpp")
        pkg = self.package / "tracer"
        if self.package.exists():
            shutil.rmtree(self.package)
        pkg.mkdir(parents=True)
        for f in (self.repo / "tracer").glob("*.py"):
            shutil.copy2(f, pkg)
        subprocess.run(self._configure(), check=True, capture_output=True, text=True)

    def _configure(self) -> list[str]:
        cmd = ["cmake", "-S", str(self.tree), "-B", str(self.out), "-G", "Ninja"]
        kind = "RelWithDebInfo" if self.sanitize else "Release"
        cmd += [f"-DCMAKE_BUILD_TYPE={kind}", "-DTRACER_BUILD_TESTS=ON", "-DTRACER_IPO=OFF"]
        cmd += [f"-DTRACER_SANITIZE={'ON' if self.sanitize else 'OFF'}"]
        cmd += [f"-DPython_EXECUTABLE={sys.executable}"]
        if shutil.which("ccache"):
            cmd.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
        return cmd

    def build(self, mutant: Mutant | None) -> BuildResult:
        """Compile with `mutant` applied; the source copy is restored afterwards."""
        start = time.perf_counter()
        path = self.src / mutant.file if mutant else None
        original = path.read_text() if path else ""
        try:
            if path and mutant:
                path.write_text(mutant.apply(original))
            done = self._compile()
        finally:
            if path:
                path.write_text(original)
        seconds = time.perf_counter() - start
        if done.returncode != 0:
            return BuildResult(False, seconds, "\n".join(done.stdout.splitlines()[-20:]))
        if not self.sanitize:
            shutil.copy2(next(self.out.glob("_core*.so")), self.package / "tracer")
        return BuildResult(True, seconds, "")

    def _compile(self) -> subprocess.CompletedProcess:
        env = dict(os.environ, CCACHE_DIR=str(self.root / "ccache"), CCACHE_NOHASHDIR="1")
        try:
            target = ["--target", "core_tests"] if self.sanitize else []
            return subprocess.run(
                ["cmake", "--build", str(self.out), *target],
                capture_output=True,
                text=True,
                env=env,
                timeout=BUILD_TIMEOUT_S,
            )
        except subprocess.TimeoutExpired:
            return subprocess.CompletedProcess([], 1, "build timed out", "")

    @property
    def smoke(self) -> Path:
        """The C++ test driver of this build."""
        return self.out / "core_tests"
