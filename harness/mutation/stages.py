"""The checks a mutant must survive, cheapest and most likely to kill first.

Each stage runs in its own process against the mutant's build, under a timeout scaled
from the unmutated build's time. A stage that fails, crashes or times out kills the
mutant (a crash or a hang is a failure CI would see; a mutant caught only by undefined
behaviour is killed, never equivalent).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .build import REPO, MutantBuild

# A stage may take this many times the unmutated build's time (plus the floor below)
# before the mutant is judged to hang: loaded machines vary by 2-3x between runs.
TIMEOUT_FACTOR = 4.0
TIMEOUT_FLOOR_S = 60.0
# The Python modules each stage runs (through isolated.py); None: the C++ test driver.
STAGES = ("smoke", "conform16", "hardcases", "digests", "conform", "unit")
# Run only for survivors, to tell an equivalent from a mutant nothing looks at.
EVIDENCE = ("generated",)
# For survivors too, a killer: the C++ test driver built with the sanitizers (its own
# build folder), so undefined behaviour no image shows still kills (never equivalent).
SANITIZE = "sanitize"
SANITIZER_ENV = {
    "ASAN_OPTIONS": "detect_leaks=0",
    "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1",
}


@dataclass(frozen=True)
class StageResult:
    stage: str
    killed: bool
    seconds: float
    reason: str  # why it killed, else ""
    changed: tuple[str, ...]  # what moved (scenes, modes, hard-case figures)


class Stages:
    """The commands of each stage for one build; `baseline/` holds the unmutated figures."""

    def __init__(
        self, build: MutantBuild, work: Path, generated: Path, sanitized: MutantBuild | None = None
    ) -> None:
        self.build, self.work, self.generated = build, work, generated
        self.sanitized = sanitized
        self.baseline = work / "baseline"
        self.baseline.mkdir(parents=True, exist_ok=True)
        self.limits: dict[str, float] = {}

    def _isolated(self, module: str, *args: str) -> list[str]:
        isolated = [sys.executable, "-m", "harness.mutation.isolated", str(self.build.package)]
        return [*isolated, module, *args]

    def command(self, stage: str, record: bool) -> list[str]:
        rec = ["--record"] if record else []
        probe = "harness.mutation.probe"
        match stage:
            case "smoke":
                return [str(self.build.smoke)]
            case "sanitize":
                return [str(self.sanitized.smoke)]
            case "conform16":
                return self._isolated(
                    probe, "conform", str(self.baseline / "conform16.json"), "--spp", "16", *rec
                )
            case "conform":
                return self._isolated(probe, "conform", str(self.baseline / "conform.json"), *rec)
            case "digests":
                return self._isolated(probe, "digests", str(self.baseline / "digests.json"), *rec)
            case "generated":
                base = str(self.baseline / "generated.json")
                return self._isolated(
                    probe, "generated", base, "--folder", str(self.generated), *rec
                )
            case "hardcases":
                out = self.baseline / "hardcases.json" if record else self.work / "hardcases.json"
                return self._isolated("harness.hardcases", "--no-mitsuba", "--json", str(out))
            case "unit":
                tests = str(REPO / "tests" / "tracer")
                return self._isolated("pytest", tests, "-x", "-q", "-p", "no:cacheprovider")
        raise ValueError(stage)

    def run(self, stage: str, record: bool = False) -> StageResult:
        timeout = None if record else self.limits.get(stage)
        env = dict(os.environ, PYTHONPATH=str(REPO), OMP_NUM_THREADS="1", **SANITIZER_ENV)
        start = time.perf_counter()
        try:
            done = subprocess.run(
                self.command(stage, record),
                capture_output=True,
                text=True,
                timeout=timeout,
                cwd=REPO if stage == "unit" else self.work,  # as pytest runs them
                env=env,
            )
        except subprocess.TimeoutExpired:
            return StageResult(stage, True, time.perf_counter() - start, "timed out", ())
        seconds = time.perf_counter() - start
        if record:
            self.limits[stage] = TIMEOUT_FLOOR_S + TIMEOUT_FACTOR * seconds
        return self._judge(stage, done, seconds)

    def _judge(self, stage: str, done: subprocess.CompletedProcess, seconds: float) -> StageResult:
        lines = (done.stdout + done.stderr).strip().splitlines() or [""]
        changed: tuple[str, ...] = ()
        if stage.startswith(("conform", "digests", "generated")) and lines[-1].startswith("{"):
            changed = tuple(json.loads(lines[-1])["changed"])
        if stage == "hardcases" and done.returncode in (0, 1):
            changed = self._hardcase_changes()
        if done.returncode == 0:
            return StageResult(stage, False, seconds, "", changed)
        killing = [ln for ln in lines if ln.startswith("KILLED ")]
        if done.returncode < 0:
            reason = f"crashed (signal {-done.returncode})"
        elif killing:
            reason = killing[0].removeprefix("KILLED ")
        else:
            reason = f"exit {done.returncode}: {_last_words(lines)}"
        return StageResult(stage, True, seconds, reason[:300], changed)

    def _hardcase_changes(self) -> tuple[str, ...]:
        try:
            old = json.loads((self.baseline / "hardcases.json").read_text())
            new = json.loads((self.work / "hardcases.json").read_text())
        except (OSError, ValueError):
            return ("hardcases.json unreadable",)
        return tuple(_json_differences(old, new, "hardcases"))


def _last_words(lines: list[str]) -> str:
    useful = [ln for ln in lines if ln.strip() and not ln.startswith(" ")]
    return (useful or lines)[-1].strip()


def _json_differences(old: object, new: object, where: str) -> list[str]:
    """The paths at which two JSON values differ (timings ignored)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for k in sorted(set(old) | set(new)):
            if "second" not in k and k not in ("started", "time", "machine"):
                out += _json_differences(old.get(k), new.get(k), f"{where}.{k}")
        return out
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        return [
            d
            for i, (a, b) in enumerate(zip(old, new, strict=True))
            for d in _json_differences(a, b, f"{where}[{i}]")
        ]
    return [] if old == new else [where]
