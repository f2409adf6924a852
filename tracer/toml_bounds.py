"""Bounds on TOML text checked before `tomllib` parses it (the limits in tracer.limits).

`tomllib` takes time and memory quadratic in a dotted key's parts, recurses per
nesting level until Python's stack overflows, and turns a 4,300-digit integer into
a ValueError. Those inputs are refused here, from a cheap look at the text: strings
and comments are blanked first (their dots, brackets and ``=`` are not structure),
then the text's structure is measured with regular expressions and numpy, so the
check costs a few passes over the bytes whatever their shape. The measures are
conservative: a key's parts are counted as the dots between two of ``= , [ ] { }``
or a line end, so they also cover inline tables and headers (a number has at most
one dot, so values never reach the limit).
"""

from __future__ import annotations

import re
import tomllib

import numpy as np

from . import limits

# Strings (multi-line first) and comments, as TOML 1.0 delimits them; then a quote that
# opens no string, with all the text after it. tomllib stops with a syntax error at such
# a quote, so only the text before it needs measuring, and taking the rest in one match
# keeps the scan linear (retrying an unclosed string at every later quote was quadratic:
# 160 KB of lines of '"\' took 11 s).
_STRING_OR_COMMENT = re.compile(
    r'"""(?:[^"\\]|\\[\s\S]|"(?!""))*""""{0,2}'
    r"|'''(?:[^']|'(?!''))*''''{0,2}"
    r'|"(?:[^"\\\n]|\\.)*"'
    r"|'[^'\n]*'"
    r"|#[^\n]*"
    r"""|(?P<unclosed>["'][\s\S]*)"""
)
_HEADER = re.compile(r"^[ \t]*\[", re.MULTILINE)
_OPEN = np.frombuffer(b"[{", np.uint8)
_CLOSE = np.frombuffer(b"]}", np.uint8)
_DELIMITERS = np.frombuffer(b"=,[]{}\n", np.uint8)


def _blank(match: re.Match) -> str:
    """A string becomes one bare character (and keeps its line breaks); a comment, or an
    unclosed string and everything after it, nothing."""
    text = match.group()
    if text.startswith("#") or match.group("unclosed") is not None:
        return ""
    return "s" + "\n" * text.count("\n")


def _line_of(codes: np.ndarray, offset: int) -> int:
    return int(np.count_nonzero(codes[:offset] == ord("\n"))) + 1


def toml_bound_violation(text: str) -> str | None:
    """Why `text` exceeds a TOML bound (a one-line reason naming the line), or None."""
    longest = max(text.split("\n"), key=len)
    if len(longest) > limits.MAX_TOML_LINE_CHARS:
        line = text.split("\n").index(longest) + 1
        return (
            f"line {line}: {len(longest)} characters exceed the line limit"
            f" {limits.MAX_TOML_LINE_CHARS}"
        )
    bare = _STRING_OR_COMMENT.sub(_blank, text)
    codes = np.frombuffer(bare.encode("utf-8", "surrogatepass"), np.uint8)
    depth = np.cumsum(np.isin(codes, _OPEN).astype(np.int32) - np.isin(codes, _CLOSE))
    if depth.size and depth.max() > limits.MAX_TOML_NESTING:
        return (
            f"line {_line_of(codes, int(np.argmax(depth > limits.MAX_TOML_NESTING)))}: arrays"
            f" or tables nested deeper than the limit {limits.MAX_TOML_NESTING}"
        )
    # Dots per piece: the running count of dots, differenced at each delimiter.
    dots = np.concatenate([[0], np.cumsum(codes == ord("."))])
    ends = np.concatenate([np.flatnonzero(np.isin(codes, _DELIMITERS)), [codes.size]])
    per_piece = np.diff(dots[ends], prepend=0)
    if per_piece.size and per_piece.max() + 1 > limits.MAX_TOML_KEY_PARTS:
        worst = int(np.argmax(per_piece))
        return (
            f"line {_line_of(codes, int(ends[worst]))}: a key of {per_piece[worst] + 1}"
            f" dotted parts exceeds the limit {limits.MAX_TOML_KEY_PARTS}"
        )
    keys = bare.count("=") + len(_HEADER.findall(bare))
    if keys > limits.MAX_TOML_KEYS:
        return f"{keys} keys and table headers exceed the limit {limits.MAX_TOML_KEYS}"
    return None


def parse_bounded_toml(text: str) -> dict:
    """`tomllib.loads(text)` for text held to these bounds; ValueError with one line else.

    Every TOML file the tool reads (scenes, gates files) goes through here, so a
    bomb gets the same refusal wherever it is handed in.
    """
    violation = toml_bound_violation(text)
    if violation:
        raise ValueError(violation)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"TOML syntax error: {' '.join(str(err).split())}") from None
    except ValueError:  # int() past Python's digit limit (sys.get_int_max_str_digits)
        raise ValueError("an integer with more digits than Python converts (4300)") from None
    except RecursionError:  # a second guard behind MAX_TOML_NESTING
        raise ValueError("nested too deeply to parse") from None
