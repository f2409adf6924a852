"""What each `tracer` subcommand's `--help` shows below its options: examples, exit status.

Kept apart from `harness/cli.py`, which only parses and dispatches. Every
epilog ends with the exit statuses the subcommand can return (the numbers are
`harness.cli`'s EXIT_* constants; README.md lists them for all commands).
"""

from __future__ import annotations

import argparse

# Statuses every subcommand shares, after its own.
_COMMON = "2 bad input or usage; 3 an internal error (--debug: the traceback); 130 interrupted"

EPILOGS = {
    "render": (
        "Renders one scene with the tracer (or Mitsuba) and writes the image.",
        [
            "tracer render scenes/tutorial-showcase.toml -o out.png",
            "tracer render scenes/blend.toml -o ref.exr --renderer mitsuba --spp 64",
            "tracer render scenes/blend.toml -o out.exr --adaptive --explain --timeout 60",
        ],
        "0 written; 124 past --timeout (nothing written)",
    ),
    "validate": (
        "Loads scene files and checks every key, without rendering.",
        ["tracer validate scenes/*.toml", "tracer validate tests/tracer/xml/ -D res=64"],
        "0 every scene loads; 2 a scene is refused (one line per file and key)",
    ),
    "compare": (
        "Reads two images and judges A against B by SSIM, Delta E and FLIP (docs/compare.md).",
        [
            "tracer compare ours.exr ref.exr",
            "tracer compare ours.png theirs.hdr --flip-max 0.05 --gate 'ssim>=0.98' --diff d",
        ],
        "0 every gate holds; 1 a gate failed",
    ),
    "conform": (
        "Renders each scene with the tracer and judges it against its Mitsuba reference"
        " (the cache, or a store with --refs) by the scene's gates.",
        [
            "tracer conform                                  # the packaged suite",
            "tracer conform scenes/blend.toml --report reports/latest",
            "tracer conform --suite my-scenes/ --junit junit.xml --github -j 2",
            "tracer conform --refs refs/                     # no Mitsuba needed",
        ],
        "the highest of 130 interrupted > 3 (a scene's internal error or timeout)"
        " > 1 (a gate failed) > 0;"
        " 2 a scene refused, or a --refs entry missing or stale (all checked before any render),"
        " or bad usage",
    ),
    "bench": (
        "Times the tracer beside Mitsuba at each spp against a converged reference, and adds"
        " the record to the bench history (docs/bench-history.md).",
        [
            "tracer bench",
            "tracer bench scenes/blend.toml --spp 1 4 --reference-spp 64 --json b.json",
            "tracer bench scenes/bench/showcase-640.toml --generate 20 --seed 7 --spp 16",
            "tracer bench --compare 4026696 HEAD.json    # a commit in the history, or a file",
        ],
        "0 measured (with --compare: no tracer timing significantly slower);"
        " 1 with --compare, a tracer timing significantly slower; 2 bad input",
    ),
    "sweep": (
        "Draws a population of scenes (python -m harness.scenegen), writes it into"
        " OUT/scenes and judges each scene as tracer conform --store OUT/store does:"
        " a sweep that stopped resumes, tracer report OUT/store rebuilds its report.",
        [
            "tracer sweep --generate 300 --out sweep/           # seed drawn and printed",
            "tracer sweep --generate 300 --seed 7 --out sweep/ -j 2 --report sweep/report",
        ],
        "as conform's: 0 every scene passed; 1 a gate failed; 3 a scene could not be judged;"
        " 2 bad usage or a folder that is not ours",
    ),
    "report": (
        "Builds the HTML report and results.json from results stores alone"
        " (tracer conform --store), merging the shards of one suite.",
        [
            "tracer conform --shard 1/2 --store shard1     # one CI job",
            "tracer conform --shard 2/2 --store shard2     # another",
            "tracer report shard1 shard2 -o reports/merged",
        ],
        "0 every stored scene passed; 1 a gate failed; 3 a stored scene could not be judged;"
        " 2 not a store, a damaged entry, or bad usage",
    ),
    "export": (
        "Writes the scene as a Mitsuba 3 XML file (docs/mitsuba-xml.md).",
        ["tracer export scenes/blend.toml -o blend.xml && mitsuba blend.xml"],
        "0 written",
    ),
    "refs": (
        "The reference store (docs/reference-store.md): a folder of the references conform"
        " reads, to commit, cache or upload, read by tracer conform --refs without Mitsuba.",
        ["tracer refs save refs/", "tracer refs diff old-refs/ refs/"],
        "as each subcommand's",
    ),
    "refs save": (
        "Writes the references conform reads of each scene (cached, else rendered with"
        " Mitsuba) into the store DIR, keeping its other entries.",
        ["tracer refs save refs/", "tracer refs save refs/ scenes/blend.toml scenes/bench/"],
        "0 saved; 2 also when DIR holds files tracer did not write",
    ),
    "refs diff": (
        "Lists per scene what changed from store OLD to NEW: entries added or removed, key"
        " parts and Mitsuba, and the pixels of each image and mask that differ.",
        ["tracer refs diff refs-mitsuba-3.9/ refs-mitsuba-3.10/"],
        "0 no difference; 1 a difference",
    ),
    "approve": (
        "Renders the golden digests and the references of each SCENE again, prints what"
        " changed, and writes them: references into --refs DIR, digests into --digests FILE"
        " (default DIR/digests.json). Never into the installed package.",
        [
            "tracer approve blend --refs refs/ --reason 'new shadow epsilon'",
            "tracer approve scenes/blend.toml --refs refs/ --digests tests/golden/digests.json"
            " --reason R",
        ],
        "0 approved; 2 also when digests changed and no --reason is given (nothing written)",
    ),
}


def epilog(command: str) -> str:
    """The text under the options of `tracer COMMAND --help`."""
    what, examples, statuses = EPILOGS[command]
    lines = [what, "", "examples:", *(f"  {e}" for e in examples), ""]
    common = "" if "130" in statuses else f"; {_COMMON}"  # conform states them all itself
    return "\n".join([*lines, f"exit status: {statuses}{common}."])


class HelpFormatter(argparse.HelpFormatter):
    """Wraps each paragraph of a description or epilog on its own; keeps indented lines."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        out = []
        for paragraph in text.split("\n\n"):
            lines = paragraph.split("\n")
            if any(line.startswith("  ") for line in lines):
                out.append("\n".join(indent + line for line in lines))
            else:
                out.append(super()._fill_text(paragraph, width, indent))
        return "\n\n".join(out)
