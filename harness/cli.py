"""The `tracer` command: parses, dispatches, and turns errors and stops into exit statuses.

Exit status: 0 success; 1 a gate failed; 2 bad input or usage; 3 an internal error
(a bug of ours); 124 a render ran past its `--timeout`; 130 interrupted (SIGINT);
128 + N ended by signal N (143 SIGTERM, 129 SIGHUP; 141 when stdout's reader is
gone, `| head`). A run over many scenes exits with the highest of 130 > 3 > 1 > 0.

Only light modules are imported here: numpy, the core and Mitsuba are imported
inside `main`'s handlers, so a Ctrl-C during their import ends as any other.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from collections.abc import Sequence

from .define_option import add_define, parse_defines
from .errors import BadInputs, Terminated, UsageError, terminations_raise

EXIT_OK, EXIT_GATE_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR = 0, 1, 2, 3
# As GNU timeout(1): the work was stopped at the budget its caller gave it.
EXIT_TIMEOUT = 124
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own exits with 2 too; keep one line
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


class _Version(argparse.Action):
    """`--version`: the version and the commit it was built from (`harness.build_info`),
    asked only when the option is given (in a checkout that runs git)."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        import tracer

        from .build_info import build_commit

        print(f"tracer {tracer.__version__} ({build_commit() or 'commit unknown'})")
        parser.exit(EXIT_OK)


def _sub(sub, name: str, command: str | None = None, **kwargs) -> argparse.ArgumentParser:
    """A subcommand's parser: its epilog (`harness.cli_help`), and -v/-q (`harness.log`)."""
    from .cli_help import HelpFormatter, epilog

    p = sub.add_parser(
        name, epilog=epilog(command or name), formatter_class=HelpFormatter, **kwargs
    )
    loud = p.add_mutually_exclusive_group()
    loud.add_argument(
        "-v", "--verbose", dest="verbosity", action="store_const", const=1, default=0,
        help="say more: debug messages on stderr",
    )  # fmt: skip
    loud.add_argument(
        "-q", "--quiet", dest="verbosity", action="store_const", const=-1,
        help="say less: only warnings and errors on stderr",
    )  # fmt: skip
    return p


def _add_render(sub) -> None:
    p = _sub(sub, "render", help="render one scene to .png, .exr or .npy")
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
    add_define(p)
    p.add_argument(
        "--timeout",
        type=float,
        metavar="S",
        help="wall-clock budget of the render in seconds (default none): past it the render"
        f" stops, nothing is written, and the exit status is {EXIT_TIMEOUT}",
    )


def _add_validate(sub) -> None:
    p = _sub(sub, "validate", help="check scene files without rendering")
    p.add_argument("scenes", nargs="+", help="scene files or folders (their *.toml and *.xml)")
    p.add_argument("--allow-outside", action="store_true")
    add_define(p)


def _add_compare(sub) -> None:
    from .flip import DEFAULT_PPD

    p = _sub(
        sub,
        "compare",
        help="SSIM, Delta E and FLIP of two images against gates",
        description="Exit status: 0 every gate holds, 1 a gate failed, 2 bad input or usage."
        " Gates: the built-in SSIM >= 0.999, Delta E mean <= 0.05 and p99 <= 1.0, each"
        " replaced by a user's gate on the same figure and side. See docs/compare.md.",
    )
    p.add_argument("a", help="the image judged")
    p.add_argument("b", help="the reference image")
    p.add_argument("--exposure", type=float, default=1.0, help="both images scaled by this")
    p.add_argument("--ssim-min", type=float, metavar="X", help="gate: SSIM >= X")
    p.add_argument("--de-mean-max", type=float, metavar="X", help="gate: Delta E mean <= X")
    p.add_argument("--de-p99-max", type=float, metavar="X", help="gate: Delta E p99 <= X")
    p.add_argument("--flip-max", type=float, metavar="X", help="gate: mean FLIP <= X")
    p.add_argument(
        "--gate",
        action="append",
        default=[],
        metavar="EXPR",
        help="gate: FIGURE<=X or FIGURE>=X (figures: ssim, delta_e_mean, delta_e_p99,"
        " delta_e_max, flip, flip_p99, abs_error_mean, abs_error_max); repeatable",
    )
    p.add_argument("--gates", metavar="FILE", help="gates from a TOML file's [gate] table")
    p.add_argument("--no-default-gates", action="store_true", help="drop the built-in gates")
    p.add_argument("--flip-hdr", action="store_true", help="HDR-FLIP (default LDR-FLIP)")
    p.add_argument(
        "--ppd", type=float, default=DEFAULT_PPD, help=f"FLIP's pixels per degree ({DEFAULT_PPD:g})"
    )
    p.add_argument("--layer", help="the OpenEXR layer to read (diffuse for diffuse.R, ...)")
    p.add_argument("--diff", metavar="DIR", help="write the error maps (PNG and EXR) here")
    p.add_argument("--json", metavar="FILE", help="write the figures and the verdict here")


def _add_conform(sub) -> None:
    from .conform import SCENE_TIMEOUT_SECONDS

    p = _sub(
        sub,
        "conform",
        help="the conformance suite: tracer against Mitsuba",
        description="Exit status: the highest of 130 (interrupted) > 3 (a scene's internal"
        " error or timeout) > 1 (a gate failed) > 0; 2 when a scene is refused (all are checked"
        " before any renders).",
    )
    p.add_argument(
        "scenes",
        nargs="*",
        help="scene files or folders, their *.toml and *.xml (default: the packaged suite)",
    )
    p.add_argument("--suite", metavar="DIR", help="a folder of one's own scenes as the suite")
    p.add_argument("--feature", help="only the scenes that declare this feature")
    add_define(p)
    p.add_argument("-j", "--jobs", type=int, default=1, help="scenes rendered at once")
    p.add_argument("--report", help="write the HTML report and results.json into this folder")
    p.add_argument("--json", help="write the results JSON to this file")
    p.add_argument(
        "--junit", metavar="FILE", help="write JUnit XML: a testcase per scene and per feature"
    )
    p.add_argument(
        "--github",
        action="store_true",
        help="GitHub Actions: an ::error annotation per failed scene, and a step summary"
        " appended to $GITHUB_STEP_SUMMARY when it is set",
    )
    p.add_argument("--failures-only", action="store_true", help="report only failing scenes")
    p.add_argument("--bench", metavar="FILE", help="show this tracer bench --json file")
    p.add_argument("--hard-cases", metavar="FILE", help="show this harness.hardcases --json table")
    p.add_argument("--mutation", metavar="FILE", help="show this harness.mutation --json record")
    p.add_argument(
        "--shard",
        metavar="I/N",
        help="run only part I of N of the selected scenes (disjoint, covering: a CI matrix)",
    )
    p.add_argument(
        "--store",
        metavar="DIR",
        help="keep each scene's result and images in this results store as it finishes;"
        " scenes already judged there under the same settings are not rendered again"
        " (tracer report STORE... builds a report from stores, merging shards)",
    )
    p.add_argument(
        "--bench-history",
        metavar="DIR",
        help="plot the benches of this history folder over commits (tracer bench --history)",
    )
    p.add_argument("--refresh", action="store_true", help="re-render cached references")
    p.add_argument(
        "--refs",
        metavar="DIR",
        help="read the references from this store (tracer refs save), with no Mitsuba;"
        " a missing or stale entry is refused (exit 2) naming what changed",
    )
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
    p.add_argument(
        "--scene-timeout",
        type=float,
        default=SCENE_TIMEOUT_SECONDS,
        metavar="S",
        help=f"wall-clock budget of each scene, both renders (default {SCENE_TIMEOUT_SECONDS:g} s):"
        " a scene past it is recorded as an ERROR (exit status 3) and the others go on",
    )


def _add_bench(sub) -> None:
    p = _sub(sub, "bench", help="speed against error, the tracer beside Mitsuba")
    p.add_argument("scenes", nargs="*", help="scene files (default: scenes/bench/)")
    p.add_argument("--spp", type=int, nargs="+", help="spp list (default 1 4 16 64 256)")
    p.add_argument(
        "--reference-spp",
        type=int,
        metavar="N",
        help="spp of the converged Mitsuba reference (default 4096; cached)",
    )
    p.add_argument("--json", help="write the results JSON to this file")
    p.add_argument("--report", help="write bench.json into this folder (for conform --bench)")
    p.add_argument(
        "--generate",
        type=int,
        metavar="N",
        help="also time N scenes drawn by the scene generator (profile bench), at --spp"
        " (default 16): figures per scene, median and worst",
    )
    p.add_argument("--seed", type=int, help="the population's seed (default: drawn, printed)")
    p.add_argument(
        "--history",
        metavar="DIR",
        help="the bench history folder (default: $TRACER_BENCH_HISTORY, else .cache/bench-history)",
    )
    p.add_argument("--no-history", action="store_true", help="do not add this run to the history")
    p.add_argument(
        "--compare",
        nargs=2,
        metavar=("A", "B"),
        help="compare two benches (bench JSON files, or commits in the history); runs nothing",
    )


def _add_refs(sub) -> None:
    p = _sub(
        sub,
        "refs",
        help="the reference store: save the suite's references, or diff two stores",
        description="A folder of Mitsuba references that tracer conform --refs reads without"
        " Mitsuba; commit it, cache it or upload it as a CI artifact.",
    )
    verbs = p.add_subparsers(dest="refs_command", required=True, parser_class=_Parser)
    save = _sub(
        verbs,
        "save",
        "refs save",
        help="write the references conform reads (cached, else rendered) into DIR",
        description="Exit status: 0 saved; 2 bad input (a refused scene, DIR holds files"
        " tracer did not write); 3 an internal error.",
    )
    save.add_argument("dir", metavar="DIR", help="the store folder (new, empty or a store)")
    save.add_argument("scenes", nargs="*", help="scene files or folders (default: the suite)")
    save.add_argument("--suite", metavar="DIR", help="a folder of one's own scenes as the suite")
    save.add_argument("--allow-outside", action="store_true")
    diff = _sub(
        verbs,
        "diff",
        "refs diff",
        help="per scene, what changed between two stores",
        description="Exit status: 0 no difference, 1 a difference, 2 bad input.",
    )
    diff.add_argument("old", metavar="OLD")
    diff.add_argument("new", metavar="NEW")


def _add_approve(sub) -> None:
    p = _sub(
        sub,
        "approve",
        help="render chosen references and golden digests again and approve them",
        description="Re-renders the references of each SCENE into the store --refs DIR and"
        " its golden digests into --digests FILE (default DIR/digests.json), printing what"
        " changed. Exit status: 0 approved; 2 bad input (a digest change without --reason);"
        " 3 an internal error.",
    )
    p.add_argument("scenes", nargs="+", metavar="SCENE", help="scene files or suite scene names")
    p.add_argument("--refs", required=True, metavar="DIR", help="the reference store to write")
    p.add_argument("--digests", metavar="FILE", help="the digest file (default DIR/digests.json)")
    p.add_argument("--reason", default="", help="why the digests changed (needed when they did)")
    p.add_argument("--allow-outside", action="store_true")


def _add_report(sub) -> None:
    p = _sub(sub, "report", help="build the HTML report of results stores (conform --store)")
    p.add_argument("stores", nargs="+", help="results stores, such as the shards of one suite")
    p.add_argument("-o", "--output", required=True, help="the report's folder")
    p.add_argument("--failures-only", action="store_true", help="report only failing scenes")


def _add_sweep(sub) -> None:
    p = _sub(sub, "sweep", help="judge a generated population of scenes (conform --store)")
    p.add_argument("--generate", type=int, required=True, metavar="N", help="scenes to draw")
    p.add_argument("--seed", type=int, help="the population's seed (default: drawn, printed)")
    p.add_argument("--profile", default="small", help="small (default) or bench")
    p.add_argument("--out", required=True, metavar="DIR", help="writes DIR/scenes and DIR/store")
    p.add_argument("-j", "--jobs", type=int, default=1, help="scenes rendered at once")
    p.add_argument("--report", help="write the HTML report and results.json into this folder")
    p.add_argument("--json", help="write the results JSON to this file")
    p.add_argument("--junit", metavar="FILE", help="write JUnit XML")
    p.add_argument("--refs", metavar="DIR", help="read the references from this store")


def _add_export(sub) -> None:
    p = _sub(sub, "export", help="write the scene as a Mitsuba XML file")
    p.add_argument("scene")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--spp", type=int)
    p.add_argument(
        "--integrator",
        default="path",
        choices=["path", "whitted_ref"],
        help="path (default): stock Mitsuba's, which says where it is not the model;"
        " whitted_ref: the project's exact Python plugin, RGB only (needs registering)",
    )
    add_define(p)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tracer", description=__doc__.split("\n\n")[1])
    parser.add_argument("--version", action=_Version, nargs=0, help="print the version and commit")
    parser.add_argument(
        "--debug",
        action="store_true",
        help="on an internal error (exit status 3) print the traceback too (before the command)",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_render(sub)
    _add_validate(sub)
    _add_compare(sub)
    _add_conform(sub)
    _add_export(sub)
    _add_bench(sub)
    _add_refs(sub)
    _add_approve(sub)
    _add_report(sub)
    _add_sweep(sub)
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
            timeout=args.timeout,
            parameters=parse_defines(args.define),
        )
        return EXIT_OK
    if args.command == "validate":
        from .commands.validate import validate

        errors = validate(args.scenes, args.allow_outside, parse_defines(args.define))
        return EXIT_BAD_INPUT if errors else EXIT_OK
    if args.command == "compare":
        from .commands.compare import compare, gates_of

        passed = compare(
            args.a,
            args.b,
            args.exposure,
            gates=gates_of(args),
            gates_file=args.gates,
            defaults=not args.no_default_gates,
            flip_hdr=args.flip_hdr,
            ppd=args.ppd,
            layer=args.layer,
            diff=args.diff,
            json_path=args.json,
        )
        return EXIT_OK if passed else EXIT_GATE_FAILED
    if args.command == "conform":
        import tracer

        from .commands.conform import run_conform
        from .shards import parse_shard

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
            scene_timeout=args.scene_timeout,
            debug=args.debug,
            bench=args.bench,
            hard_cases=args.hard_cases,
            mutation=args.mutation,
            bench_history=args.bench_history,
            suite=args.suite,
            junit=args.junit,
            github=args.github,
            parameters=parse_defines(args.define),
            refs=args.refs,
            shard=parse_shard(args.shard) if args.shard else None,
            store=args.store,
        )
        return _suite_status(suite)
    if args.command == "refs":
        from .commands import refs

        if args.refs_command == "save":
            refs.save(args.dir, args.scenes, args.suite, args.allow_outside)
            return EXIT_OK
        return EXIT_GATE_FAILED if refs.diff(args.old, args.new) else EXIT_OK
    if args.command == "approve":
        from .commands.approve import approve

        approve(args.scenes, args.refs, args.reason, args.digests, args.allow_outside)
        return EXIT_OK
    if args.command == "bench":
        from .bench import REFERENCE_SPP, SPPS
        from .bench_history import history_dir
        from .bench_population import POPULATION_SPP
        from .commands.bench import run_bench

        if args.compare:
            from .commands.bench import compare_benches

            if args.scenes or args.generate is not None:
                raise UsageError("--compare: compares two stored benches and runs none")

            return EXIT_GATE_FAILED if compare_benches(*args.compare, args.history) else EXIT_OK
        reference_spp = REFERENCE_SPP if args.reference_spp is None else args.reference_spp
        run_bench(
            args.scenes,
            args.spp or SPPS,
            args.json,
            args.report,
            reference_spp,
            generate=args.generate,
            seed=args.seed,
            population_spps=args.spp or (POPULATION_SPP,),
            history=None if args.no_history else history_dir(args.history),
        )
        return EXIT_OK
    if args.command == "sweep":
        from .commands.sweep import run_sweep

        suite = run_sweep(
            args.generate,
            args.out,
            args.seed,
            args.profile,
            args.jobs,
            args.report,
            args.json,
            args.junit,
            args.refs,
        )
        return _suite_status(suite)
    if args.command == "report":
        from .commands.report import run_report

        return _suite_status(run_report(args.stores, args.output, args.failures_only))
    if args.command == "export":
        from .commands.export import export

        export(args.scene, args.output, args.spp, args.integrator, parse_defines(args.define))
        return EXIT_OK
    raise UsageError(f"unknown command {args.command}")


def _suite_status(suite) -> int:
    """A run over many scenes: 3 when a scene hit an error, else 1 when a gate failed."""
    if suite.errors:
        return EXIT_INTERNAL_ERROR
    return EXIT_OK if suite.passed else EXIT_GATE_FAILED


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    command, debug = "tracer", False
    with terminations_raise():
        try:
            args = build_parser().parse_args(argv)
            command, debug = args.command, args.debug
            from .log import setup_logging

            setup_logging(getattr(args, "verbosity", 0))
            return _dispatch(args)
        except (KeyboardInterrupt, Terminated) as stop:
            return _stopped(stop)
        except BrokenPipeError:
            return _reader_gone()
        except Exception as err:  # every other failure is a bug of ours (exit status 3)
            return _failed(err, command, debug)
        finally:
            _remove_empty_created_folders()


# As a shell reports a program that SIGPIPE ended: 128 + 13.
EXIT_BROKEN_PIPE = 141


def _reader_gone() -> int:
    """stdout's reader left (`tracer compare A B | head -3`): end quietly, as `cat` would.
    stdout goes to /dev/null so that Python's own flush at exit does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    return EXIT_BROKEN_PIPE


def _remove_empty_created_folders() -> None:
    """The empty output folders this run created go (`tracer.atomic`); only when it
    was imported: a run that never reached an output created none."""
    atomic = sys.modules.get("tracer.atomic")
    if atomic is not None:
        atomic.remove_empty_created_folders()


# An error line longer than this (a hostile 5,000-character value quoted back) is
# cut in its middle: its start names the file and key, its end the reason.
MAX_ERROR_LINE = 600


def _one_line(text: str) -> str:
    return _bounded(" ".join(str(text).split()) or "(no message)")


def _bounded(line: str) -> str:
    if len(line) <= MAX_ERROR_LINE:
        return line
    half = MAX_ERROR_LINE // 2
    return f"{line[:half]} [... {len(line) - 2 * half} characters ...] {line[-half:]}"


def _failed(err: Exception, command: str, debug: bool) -> int:
    """The exit status of an error: one line on stderr per refused input, or per bug."""
    if isinstance(err, BadInputs):
        for e in err.errors:
            print(f"tracer: error: {_bounded(str(e))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if _user_error(err):
        print(f"tracer: error: {_bounded(str(err))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if _is_timeout(err):
        print(f"tracer: stopped: {err} (--timeout); nothing written", file=sys.stderr)
        return _leave_if_a_pass_runs(EXIT_TIMEOUT)
    if debug:
        traceback.print_exception(err, file=sys.stderr)
    print(
        f"tracer: internal error in {command}: {type(err).__name__}: {_one_line(err)}"
        " (please report; rerun with --debug for the traceback)",
        file=sys.stderr,
    )
    return _leave_if_a_pass_runs(EXIT_INTERNAL_ERROR)


def _stopped(stop: BaseException) -> int:
    """Ctrl-C or a termination signal: say so, remove temporaries, 130 or 128 + N."""
    if isinstance(stop, Terminated):
        print(f"tracer: terminated ({stop})", file=sys.stderr)
        status = stop.exit_status
    else:
        print("tracer: interrupted", file=sys.stderr)
        status = EXIT_INTERRUPTED
    atomic = sys.modules.get("tracer.atomic")
    remove = getattr(atomic, "remove_live_temporaries", None)
    if remove is not None:
        remove()
    return _leave_if_a_pass_runs(status)


def _leave_if_a_pass_runs(status: int) -> int:
    """Exit at once when an abandoned Mitsuba pass still runs (see `reference.render`)."""
    render = sys.modules.get("reference.render")
    if render is not None and render.pass_in_flight():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    return status


def _user_error(err: BaseException) -> bool:
    """Bad input, bad usage, or Mitsuba unable to run here (all exit status 2).

    Asked of the loaded modules only: an error during their import is no user error.
    """
    errors = sys.modules.get("tracer.errors")
    if isinstance(err, UsageError) or (
        errors and isinstance(err, (errors.SceneError, errors.OutputError))
    ):
        return True
    variant = sys.modules.get("reference.variant")
    return variant is not None and isinstance(err, variant.ReferenceUnavailable)


def _is_timeout(err: BaseException) -> bool:
    render = sys.modules.get("tracer.render")
    return render is not None and isinstance(err, render.RenderTimeout)


if __name__ == "__main__":
    sys.exit(main())
