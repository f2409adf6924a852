"""The mutant's side of a stage, run through `isolated.py` against the mutant's build.

    probe conform BASELINE [--spp N] [--record]   # the suite's conform verdicts
    probe digests BASELINE [--record]             # suite digests; variants must agree
    probe generated BASELINE --folder D [--record]  # generated scenes' digests

With --record the unmutated build writes BASELINE (each render's digest). Without it,
a render whose digest equals the baseline's is known to give the baseline's verdict
(conform is a function of the images), so only changed scenes are judged. Exit 1 and
one line `KILLED <why>` when the mutant fails; the last line is always a JSON summary
(`changed`: the scenes or modes whose bytes moved).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import tracer
from harness.conform import NOISE_SEED, SUITE_SEED, conform_scene
from harness.digests.digest import digest_render
from harness.digests.grid import REDUCED_SIDE, scene_key, suite_scenes
from harness.digests.run import render_scene
from tracer.render import RenderTimeout

SUITE = Path(__file__).resolve().parents[2] / "scenes"
# A scene may take this many times its unchanged time (plus the floor) before the
# mutant is judged to hang there: a slow mutant is stopped at the scene it slows,
# not after the whole stage's time-out.
SCENE_TIMEOUT_FACTOR, SCENE_TIMEOUT_FLOOR_S = 5.0, 20.0


def _render_digest(scene: tracer.Scene, spp: int | None, seed: int, timeout=None) -> str:
    return digest_render(tracer.render(scene, spp=spp, seed=seed, timeout=timeout)).digest


def _scene_timeout(baseline: dict, name: str) -> float | None:
    seconds = baseline.get(name, {}).get("seconds")
    return None if not seconds else SCENE_TIMEOUT_FLOOR_S + SCENE_TIMEOUT_FACTOR * seconds


def _conform(baseline: dict, spp: int | None, record: bool) -> tuple[dict, str | None]:
    """Each suite scene's digests at conform's two seeds; the first failing verdict."""
    seen, order = {}, sorted(baseline, key=lambda k: baseline[k]["seconds"]) or None
    paths = sorted(SUITE.glob("*.toml"))
    if order:
        paths.sort(key=lambda p: order.index(p.name) if p.name in order else -1)
    for path in paths:
        start, scene = time.perf_counter(), tracer.load_scene(path)
        limit = None if record else _scene_timeout(baseline, path.name)
        try:
            digests = [_render_digest(scene, spp, s, limit) for s in (SUITE_SEED, NOISE_SEED)]
            seen[path.name] = {"digests": digests, "seconds": 0.0}
            if record or baseline.get(path.name, {}).get("digests") != digests:
                result = conform_scene(scene, spp=spp, timeout=limit)
                if not result.passed:
                    return seen, f"conform {path.name}: {result.failures[0]}"
        except RenderTimeout:
            return seen, f"conform {path.name}: over {limit:.0f} s (the unchanged core's x5)"
        seen[path.name]["seconds"] = time.perf_counter() - start
    return seen, None


def _digests(baseline: dict, record: bool) -> tuple[dict, str | None]:
    """The golden-digest grid (every mode, every variant) of the suite; a variant that
    disagrees with its mode's reference variant breaks bit-identity and kills."""
    seen = {}
    for path in suite_scenes():
        for mode, r in render_scene(path, REDUCED_SIDE).items():
            seen[f"{scene_key(path)} {mode}"] = r.digest.digest
            if r.disagreements:
                return seen, f"digests {scene_key(path)} {mode}: {r.disagreements[0].describe()}"
    return seen, None


def _generated(folder: Path) -> tuple[dict, str | None]:
    seen = {}
    for path in sorted(folder.glob("*.toml")):
        scene = tracer.load_scene(path)
        seen[path.name] = [_render_digest(scene, None, s) for s in (SUITE_SEED, NOISE_SEED)]
    return seen, None


def _changed(baseline: dict, seen: dict) -> list[str]:
    def bytes_of(v: object) -> object:
        return v["digests"] if isinstance(v, dict) else v

    return sorted(k for k in seen if bytes_of(baseline.get(k)) != bytes_of(seen[k]))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="probe")
    p.add_argument("stage", choices=["conform", "digests", "generated"])
    p.add_argument("baseline", type=Path)
    p.add_argument("--spp", type=int)
    p.add_argument("--folder", type=Path)
    p.add_argument("--record", action="store_true")
    args = p.parse_args(argv)
    baseline = {} if args.record else json.loads(args.baseline.read_text())
    if args.stage == "conform":
        seen, killed = _conform(baseline, args.spp, args.record)
    elif args.stage == "digests":
        seen, killed = _digests(baseline, args.record)
    else:
        seen, killed = _generated(args.folder)
    if args.record:
        if killed:
            print(f"BASELINE FAILS {killed}")
            return 3
        args.baseline.write_text(json.dumps(seen, indent=1, sort_keys=True))
    elif killed:
        print(f"KILLED {killed}")
    print(json.dumps({"changed": [] if args.record else _changed(baseline, seen)}))
    return 1 if killed else 0


if __name__ == "__main__":
    sys.exit(main())
