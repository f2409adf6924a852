"""The `tracer` command: parses, dispatches, and turns user errors into one line.

Exit status: 0 success; 1 a gate failed; 2 bad input or usage; 130 interrupted.
"""

from __future__ import annotations

import argparse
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


def _add_validate(sub) -> None:
    p = sub.add_parser("validate", help="check scene files without rendering")
    p.add_argument("scenes", nargs="+")
    p.add_argument("--allow-outside", action="store_true")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tracer", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"tracer {tracer.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_render(sub)
    _add_validate(sub)
    return parser


def _dispatch(args: argparse.Namespace) -> int:
    if args.command == "render":
        from .commands.render import render_scene

        render_scene(
            args.scene, args.output, args.renderer, args.spp, args.seed, args.threads, args.variant
        )
        return EXIT_OK
    if args.command == "validate":
        from .commands.validate import validate

        validate(args.scenes, args.allow_outside)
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
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
