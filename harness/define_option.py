"""``-D name=value``: a ``$name`` parameter of a Mitsuba XML scene, as Mitsuba's own ``-D``."""

from __future__ import annotations

import re
from collections.abc import Sequence

from .errors import UsageError

# A parameter name as ``$name`` in a Mitsuba XML file can spell it.
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def add_define(parser) -> None:
    """Add ``-D/--define NAME=VALUE`` (repeatable) to `parser`."""
    parser.add_argument(
        "-D",
        "--define",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="give an XML scene's $NAME parameter this value (as mitsuba -D; it wins over"
        " the file's <default>)",
    )


def parse_defines(items: Sequence[str]) -> dict[str, str]:
    """``["spp=16", ...]`` as ``{"spp": "16"}``; a bad or repeated name is a UsageError."""
    out: dict[str, str] = {}
    for item in items:
        name, equals, value = item.partition("=")
        if not equals or not _NAME.fullmatch(name):
            raise UsageError(
                f"-D: expected NAME=VALUE (NAME: a letter or _, then letters, digits"
                f" or _), got {item!r}"
            )
        if name in out:
            raise UsageError(f"-D: {name} is given twice")
        out[name] = value
    return out
