"""The `tracer` command: parses, dispatches, and turns user errors into one line.

Exit status: 0 success; 1 a gate failed; 2 bad input or usage; 130 interrupted.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

import tracer

from .errors import UsageError

EXIT_OK, EXIT_GATE_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own exits with 2 too; keep one line
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _add_render(sub) -> None:
    p = sub.add_parser("render", help="render one scene to .png, .exr or .npy")
    p.add_argument("scene")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--renderer", default="tracer", choices=["tracer", "mitsuba"])
    p.add_argument("--spp", type=int)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int)
    p.add_argument("--variant", help="Mitsuba variant (default llvm_ad_rgb, else scalar_rgb)")
    p.add_argument(
        "--allow-outside", action="store_true", help="let mesh paths leave the scene's folder"
    )
    p.add_argument("--adaptive", action="store_true", help="full spp only at edges (tracer)")
    p.add_argument("--numerics", default="robust", help="robust (default) or a textbook mode")
    p.add_argument("--explain", action="store_true", help="say what the renderer chose, and why")


def _add_validate(sub) -> None:
    p = sub.add_parser("validate", help="check scene files without rendering")
    p.add_argument("scenes", nargs="+")
    p.add_argument("--allow-outside", action="store_true")


def _add_compare(sub) -> None:
    p = sub.add_parser("compare", help="metrics of two images against the default gates")
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--exposure", type=float, default=1.0)


def _add_conform(sub) -> None:
    p = sub.add_parser("conform", help="the conformance suite: tracer against Mitsuba")
    p.add_argument("scenes", nargs="*", help="scene files or folders (default: scenes/)")
    p.add_argument("--feature", help="only the scenes that declare this feature")
    p.add_argument("-j", "--jobs", type=int, default=1, help="scenes rendered at once")
    p.add_argument("--report", help="write the HTML report and results.json into this folder")
    p.add_argument("--json", help="write the results JSON to this file")
    p.add_argument("--failures-only", action="store_true", help="report only failing scenes")
    p.add_argument("--refresh", action="store_true", help="re-render cached references")
    p.add_argument("--variant", help="Mitsuba variant (default llvm_ad_rgb)")
    p.add_argument(
        "--allow-outside", action="store_true", help="let mesh paths leave scene folders"
    )
    p.add_argument(
        "--plant-fault",
        action="append",
        default=[],
        metavar="FAULT",
        help="testing aid: break the tracer on purpose (see tracer.faults)",
    )


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="speed against error, the tracer beside Mitsuba")
    p.add_argument("scenes", nargs="*", help="scene files (default: scenes/bench/)")
    p.add_argument("--spp", type=int, nargs="+", help="spp list (default 1 4 16 64 256)")
    p.add_argument("--json", help="write the results JSON to this file")
    p.add_argument("--report", help="report folder: bench.json there is shown by conform --report")


def _add_export(sub) -> None:
    p = sub.add_parser("export", help="write the scene as a Mitsuba XML file")
    p.add_argument("scene")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--spp", type=int)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tracer", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"tracer {tracer.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_render(sub)
    _add_validate(sub)
    _add_compare(sub)
    _add_conform(sub)
    _add_export(sub)
    _add_bench(sub)
    return parser


def _dispatch(args: argparse.Namespace) -> int:
    if args.command == "render":
        from .commands.render import render_scene

        render_scene(
            args.scene,
            args.output,
            args.renderer,
            args.spp,
            args.seed,
            args.threads,
            args.variant,
            args.allow_outside,
            adaptive=args.adaptive,
            numerics=args.numerics,
            explain=args.explain,
        )
        return EXIT_OK
    if args.command == "validate":
        from .commands.validate import validate

        validate(args.scenes, args.allow_outside)
        return EXIT_OK
    if args.command == "compare":
        from .commands.compare import compare

        return EXIT_OK if compare(args.a, args.b, args.exposure) else EXIT_GATE_FAILED
    if args.command == "conform":
        from .commands.conform import run_conform

        for fault in args.plant_fault:
            if fault not in tracer.FAULTS:
                raise UsageError(f"--plant-fault: unknown fault '{fault}'")
        suite = run_conform(
            args.scenes,
            feature=args.feature,
            jobs=args.jobs,
            report=args.report,
            failures_only=args.failures_only,
            refresh=args.refresh,
            faults=args.plant_fault,
            variant=args.variant,
            json_path=args.json,
            allow_outside=args.allow_outside,
        )
        return EXIT_OK if suite.passed else EXIT_GATE_FAILED
    if args.command == "bench":
        from .bench import SPPS
        from .commands.bench import run_bench

        run_bench(args.scenes, args.spp or SPPS, args.json, args.report)
        return EXIT_OK
    if args.command == "export":
        from .commands.export import export

        export(args.scene, args.output, args.spp)
        return EXIT_OK
    raise UsageError(f"unknown command {args.command}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return _dispatch(args)
    except (tracer.SceneError, UsageError) as err:
        print(f"tracer: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("tracer: interrupted", file=sys.stderr)
        _leave_if_a_pass_runs()
        return EXIT_INTERRUPTED
    except RuntimeError as err:
        if not _reference_unavailable(err):
            raise
        print(f"tracer: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _leave_if_a_pass_runs() -> None:
    """Exit at once when an abandoned Mitsuba pass still runs (see `reference.render`)."""
    render = sys.modules.get("reference.render")
    if render is not None and render.pass_in_flight():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)


def _reference_unavailable(err: BaseException) -> bool:
    """Whether `err` says Mitsuba cannot run here (without importing Mitsuba to ask)."""
    variant = sys.modules.get("reference.variant")
    return variant is not None and isinstance(err, variant.ReferenceUnavailable)


if __name__ == "__main__":
    sys.exit(main())
