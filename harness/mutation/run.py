"""A mutation run: sample mutants, build each, run the stages until one kills it."""

from __future__ import annotations

import json
import math
import platform
import random
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from tracer.atomic import write_bytes_atomic

from . import equivalents as eq
from .build import REPO, MutantBuild
from .score import wilson_lower
from .sites import Mutant, all_mutants
from .stages import EVIDENCE, SANITIZE, STAGES, Stages

SCHEMA, SCHEMA_VERSION = "tracer-mutation", 1
# Generated scenes every survivor is rendered on before it may count as equivalent.
GENERATED_SCENES = 50


@dataclass
class Outcome:
    """What happened to one mutant."""

    key: str
    file: str
    line: int
    function: str
    operator: str
    original: str
    replacement: str
    text: str
    status: str  # killed, survived, equivalent, uncompilable
    stage: str = ""  # the stage that killed it
    reason: str = ""
    changed: list[str] = field(default_factory=list)  # what its bytes moved in
    build_seconds: float = 0.0
    seconds: float = 0.0


@dataclass
class Run:
    seed: int
    count: int
    sites: int
    generated_seed: int
    outcomes: list[Outcome] = field(default_factory=list)
    baseline_seconds: dict[str, float] = field(default_factory=dict)
    seconds: float = 0.0

    def tally(self) -> dict[str, int]:
        out = {s: 0 for s in ("killed", "survived", "equivalent", "uncompilable")}
        for o in self.outcomes:
            out[o.status] += 1
        return out

    def score(self) -> tuple[float, float]:
        t = self.tally()
        judged = t["killed"] + t["survived"]
        return (t["killed"] / judged if judged else float("nan")), wilson_lower(t["killed"], judged)

    def to_json(self) -> dict:
        score, low = (None if math.isnan(x) else x for x in self.score())
        return {
            "schema": SCHEMA,
            "schema_version": SCHEMA_VERSION,
            "seed": self.seed,
            "count": self.count,
            "sites": self.sites,
            "generated_seed": self.generated_seed,
            "machine": f"{platform.node()} {platform.processor() or platform.machine()}",
            "tally": self.tally(),
            "score": score,
            "wilson_lower_95": low,
            "baseline_seconds": self.baseline_seconds,
            "seconds": self.seconds,
            "mutants": [asdict(o) for o in self.outcomes],
        }


def _outcome(m: Mutant, status: str, **kw) -> Outcome:
    return Outcome(
        m.key,
        m.file,
        m.line,
        m.function,
        m.operator,
        m.original,
        m.replacement,
        m.text,
        status,
        **kw,
    )


def _generate(folder: Path, seed: int) -> None:
    cmd = [sys.executable, "-m", "harness.scenegen", "--seed", str(seed), "--quiet"]
    cmd += ["--count", str(GENERATED_SCENES), "--out", str(folder), "--profile", "small"]
    subprocess.run(cmd, check=True, capture_output=True, cwd=REPO)


class Session:
    """The build, the stages and the equivalents of one run in `work`."""

    def __init__(self, work: Path, run: Run, say: Callable[[str], None]) -> None:
        self.work, self.run, self.say = work, run, say
        self.build = MutantBuild(work / "build")
        self.sanitized = MutantBuild(work / "sanitize", sanitize=True)
        self.stages = Stages(self.build, work, work / "generated", self.sanitized)
        self.equivalents = eq.load()

    def baseline(self) -> None:
        """Build the unchanged core, record every stage's figures and time limits."""
        self.say("building the unchanged core (its own copy, no LTO) ...")
        self.build.prepare()
        first = self.build.build(None)
        if not first.ok:
            raise RuntimeError(f"the unchanged core does not build:\n{first.log}")
        self.sanitized.prepare()
        if not self.sanitized.build(None).ok:
            raise RuntimeError("the unchanged core does not build with the sanitizers")
        if not (self.work / "generated").exists():
            _generate(self.work / "generated", self.run.generated_seed)
        for stage in (*STAGES, SANITIZE, *EVIDENCE):
            r = self.stages.run(stage, record=True)
            if r.killed:
                raise RuntimeError(f"the unchanged core fails stage {stage}: {r.reason}")
            self.run.baseline_seconds[stage] = round(r.seconds, 1)
            self.say(f"  baseline {stage}: {r.seconds:.1f} s")
        self.say(f"  the unchanged core gives the committed digests: {self._golden_entries()}")

    def _golden_entries(self) -> int:
        """How many committed golden digests this build reproduces (all, or an error):
        a build without LTO must give the installed build's bytes for the run to mean
        anything about the installed core."""
        from harness.digests.library import default_file, load

        golden = load(default_file(full=False)).digests
        recorded = json.loads((self.stages.baseline / "digests.json").read_text())
        for scene, modes in golden.items():
            for mode, d in modes.items():
                if recorded.get(f"{scene} {mode}") != d.digest:
                    raise RuntimeError(
                        f"the unchanged core's build changes the digest {scene} {mode}"
                    )
        return sum(len(m) for m in golden.values())

    def judge(self, m: Mutant) -> Outcome:
        start = time.perf_counter()
        built = self.build.build(m)
        if not built.ok:
            return _outcome(m, "uncompilable", build_seconds=built.seconds)
        changed: list[str] = []
        for stage in STAGES:
            r = self.stages.run(stage)
            changed += r.changed
            if r.killed:
                return _outcome(
                    m,
                    "killed",
                    stage=stage,
                    reason=r.reason,
                    changed=changed,
                    build_seconds=built.seconds,
                    seconds=time.perf_counter() - start,
                )
        if self.sanitized.build(m).ok:
            r = self.stages.run(SANITIZE)
            if r.killed:
                return _outcome(
                    m, "killed", stage=SANITIZE, reason=r.reason, changed=changed,
                    build_seconds=built.seconds, seconds=time.perf_counter() - start,
                )  # fmt: skip
        for stage in EVIDENCE:
            changed += self.stages.run(stage).changed
        status = "survived"
        if m.key in self.equivalents:
            if changed:
                raise ValueError(
                    f"{eq.FILE}: {m.key} is listed as equivalent but changes {changed[0]}"
                )
            status = "equivalent"
        return _outcome(
            m,
            status,
            reason="" if changed else "no visible effect: review for equivalence",
            changed=changed,
            build_seconds=built.seconds,
            seconds=time.perf_counter() - start,
        )


def sample(mutants: list[Mutant], seed: int) -> list[Mutant]:
    """Every mutant in the seed's order (the run takes them until enough compiled)."""
    order = list(mutants)
    random.Random(seed).shuffle(order)
    return order


def mutants_checked(src: Path = REPO / "tracer" / "src") -> list[Mutant]:
    """Today's mutants, after checking that every judged equivalent still names one."""
    mutants = all_mutants(src)
    stale = eq.stale(eq.load(), {m.key for m in mutants})
    if stale:
        raise ValueError(f"{eq.FILE}: stale key (no such mutant today): {stale[0]}")
    return mutants


def save(run: Run, path: Path) -> None:
    write_bytes_atomic(path, (json.dumps(run.to_json(), indent=1) + "\n").encode())
