"""Mutation sites of the C++ core: where an operator, a constant or a statement can change.

A site is found on the source text as clang-format leaves it (binary operators have a
space on each side, so `a < b` is a comparison and `std::array<float, 3>` is not).
Comments, strings, preprocessor lines and the planted-fault switches are never sites:
the faults break things on purpose, so mutating them measures nothing.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path

# The planted faults' fields (tracer/src/faults.h); a line that reads one is fault code.
FAULTS_HEADER = "faults.h"

# operator class -> {original token: its replacements}
BINARY = {
    "arithmetic": {"+": ("-",), "-": ("+",), "*": ("/",), "/": ("*",)},
    "relational": {
        "<": ("<=", ">"),
        "<=": ("<", ">="),
        ">": (">=", "<"),
        ">=": (">", "<="),
        "==": ("!=",),
        "!=": ("==",),
    },
    "logical": {"&&": ("||",), "||": ("&&",)},
    "assignment": {"+=": ("-=",), "-=": ("+=",), "*=": ("/=",), "/=": ("*=",)},
}
_TOKEN = {t: cls for cls, table in BINARY.items() for t in table}
# A binary operator with a space on each side (clang-format's layout of an expression).
_BINARY_RE = re.compile(r"(?<= )(\+=|-=|\*=|/=|<=|>=|==|!=|&&|\|\||[-+*/<>])(?= )")
_NUMBER_RE = re.compile(
    r"(?<![\w.])(\d+\.\d*|\d*\.\d+|\d+)([eE][-+]?\d+)?([fF]|[uU]?[lL]{0,2})?(?![\w.])"
)
_NOT_RE = re.compile(r"(?<![\w)\]!=<>])!(?!=)")
# A statement alone on its line that can go without breaking the build: an assignment,
# a call, a return, break or continue (a declaration's deletion would not compile).
_STATEMENT_RE = re.compile(
    r"^\s*(return\b[^;]*|break|continue|[A-Za-z_][\w.\[\]]*(->\w+)*\s*(=|\+=|-=|\*=|/=|\|=|&=)\s*[^=].*"
    r"|[A-Za-z_][\w:.]*(->\w+)*\(.*\))\s*;\s*$"
)
_FUNCTION_RE = re.compile(
    r"^ {0,4}(?!(?:if|for|while|switch|return|else|case)\b)"
    r"[A-Za-z_~][^;]*?\b(operator\S+?|~?\w+)\s*\("
)

_TYPE_RE = re.compile(r"^\s*(?:struct|class)\s+(\w+)")


@dataclass(frozen=True)
class Mutant:
    """One change of one line: `key` names it stably (file, function, operator, original
    token, replacement, a hash of the line and which occurrence on it)."""

    file: str  # relative to the source folder
    line: int  # 1-based
    function: str
    operator: str
    original: str
    replacement: str
    column: int  # 0-based start of `original` on the line
    text: str  # the line as it was, stripped
    occurrence: int = 1  # the same line, token and function seen before in the file

    @property
    def line_hash(self) -> str:
        return hashlib.sha256(self.text.encode()).hexdigest()[:10]

    @property
    def key(self) -> str:
        return (
            f"{self.file}:{self.function}:{self.operator}:{self.original}->{self.replacement}"
            f":{self.line_hash}:{self.column}"
            + ("" if self.occurrence == 1 else f"#{self.occurrence}")
        )

    def apply(self, source: str) -> str:
        """`source` (the whole file) with this mutant's change made."""
        lines = source.split("\n")
        old = lines[self.line - 1]
        if old.strip() != self.text:
            raise ValueError(f"{self.key}: line {self.line} of {self.file} has changed")
        if self.operator == "delete":
            lines[self.line - 1] = old[: len(old) - len(old.lstrip())] + ";  // mutant: deleted"
        else:
            end = self.column + len(self.original)
            lines[self.line - 1] = old[: self.column] + self.replacement + old[end:]
        return "\n".join(lines)


def _code_part(line: str, in_comment: bool) -> tuple[str, bool]:
    """The line with comments and string literals blanked (columns kept), and whether
    a block comment is still open at its end."""
    out, i = [], 0
    while i < len(line):
        if in_comment:
            end = line.find("*/", i)
            if end < 0:
                out.append(" " * (len(line) - i))
                return "".join(out), True
            out.append(" " * (end + 2 - i))
            i, in_comment = end + 2, False
        elif line.startswith("//", i):
            out.append(" " * (len(line) - i))
            break
        elif line.startswith("/*", i):
            in_comment = True
        elif line[i] in "\"'":
            end = i + 1
            while end < len(line) and line[end] != line[i]:
                end += 2 if line[end] == "\\" else 1
            out.append(" " * (min(end, len(line) - 1) + 1 - i))
            i = end + 1
        else:
            out.append(line[i])
            i += 1
    return "".join(out), in_comment


def fault_fields(src: Path) -> tuple[str, ...]:
    """The planted faults' field names, read from faults.h."""
    text = (src / FAULTS_HEADER).read_text()
    return tuple(re.findall(r"^\s*(?:bool|int|double)\s+(\w+)\s*=", text, re.M))


def _is_fault_code(code: str, fields: tuple[str, ...]) -> bool:
    return "fault" in code.lower() or any(re.search(rf"\.{f}\b", code) for f in fields)


def _float_replacement(token: str, exponent: str, suffix: str) -> str:
    value = float(token + exponent)
    new = 1.0 if value == 0 else value * 2
    return f"{new!r}{suffix}"


def _line_mutants(code: str) -> Iterator[tuple[str, str, str, int]]:
    """(operator class, original, replacement, column) for every change of one code line."""
    for m in _BINARY_RE.finditer(code):
        for r in BINARY[_TOKEN[m.group(1)]][m.group(1)]:
            yield _TOKEN[m.group(1)], m.group(1), r, m.start(1)
    for m in _NOT_RE.finditer(code):
        yield "logical", "!", "", m.start()
    for m in _NUMBER_RE.finditer(code):
        digits, exponent, suffix = m.group(1), m.group(2) or "", m.group(3) or ""
        if "." in digits or exponent or suffix in ("f", "F"):
            new = _float_replacement(digits, exponent, suffix)
        else:
            n = int(digits)
            new = f"{1 if n == 0 else 0 if n == 1 else n + 1}{suffix}"
        yield "constant", m.group(0), new, m.start()
    if _STATEMENT_RE.match(code):
        stripped = code.strip()
        yield "delete", stripped, "", code.index(stripped)


def file_mutants(src: Path, name: str, fields: tuple[str, ...]) -> Iterator[Mutant]:
    """Every mutant of the file `src / name`."""
    function, in_comment = "<file>", False
    for number, line in enumerate((src / name).read_text().split("\n"), start=1):
        code, in_comment = _code_part(line, in_comment)
        if code.lstrip().startswith("#") or not code.strip():
            continue
        header = _FUNCTION_RE.match(code) or _TYPE_RE.match(code)
        if header and not code.rstrip().endswith(";"):
            function = header.group(1)
        if _is_fault_code(code, fields) or "static_assert" in code:
            continue
        for operator, original, replacement, column in _line_mutants(code):
            yield Mutant(
                name, number, function, operator, original, replacement, column, line.strip()
            )


def all_mutants(src: Path) -> list[Mutant]:
    """Every mutant of the core's sources in `src` (faults.h itself excluded), in file order."""
    fields = fault_fields(src)
    names = sorted(p.name for p in src.iterdir() if p.suffix in (".h", ".cpp"))
    found = [m for n in names if n != FAULTS_HEADER for m in file_mutants(src, n, fields)]
    return _unique(found)


def _unique(mutants: list[Mutant]) -> list[Mutant]:
    """The mutants with their keys made unique: a line repeated word for word in one
    function gets its occurrence number (`#2`, `#3`) in the key."""
    seen: dict[str, int] = {}
    out = []
    for m in mutants:
        n = seen[m.key] = seen.get(m.key, 0) + 1
        out.append(m if n == 1 else replace(m, occurrence=n))
    return out
