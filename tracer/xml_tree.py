"""A bounded, safe XML reader: elements with their attributes and line numbers.

The standard library's expat parser is driven directly (ElementTree keeps no
line numbers). A document type declaration is refused outright, so no entity
can be declared: no billion-laughs expansion, no external entity, no DTD is
ever fetched. Elements are counted and their nesting measured as they open
(`MAX_XML_ELEMENTS`, `MAX_XML_DEPTH` in tracer.limits), so a hostile file is
stopped before it is held; the caller bounds the bytes (`MAX_SCENE_BYTES`).
Text between elements is ignored (Mitsuba's format carries none), comments are
kept only for `tracer:` markers (`tracer.embedded_model`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

from . import limits
from .errors import SceneError


@dataclass
class XmlNode:
    """One element: its tag, attributes (in file order), line and children."""

    tag: str
    attrs: dict[str, str]
    line: int
    file: Path
    children: list[XmlNode] = field(default_factory=list)


class _Refused(Exception):
    """Raised inside an expat handler to stop the parse; carries the reason."""


@dataclass
class XmlCount:
    """Elements read so far across a scene and its includes."""

    elements: int = 0


def parse_xml(path: Path, data: bytes, count: XmlCount | None = None) -> XmlNode:
    """The root element of XML `data` read from `path`; SceneError on bad or hostile XML.

    `count` carries the element count across the files of one scene (its includes).
    """
    count = count if count is not None else XmlCount()
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[XmlNode] = []
    roots: list[XmlNode] = []

    def refuse(message: str) -> None:
        raise _Refused(f"line {parser.CurrentLineNumber}: {message}")

    def doctype(*_args) -> None:
        refuse("a document type declaration (<!DOCTYPE>) is refused: no entities are expanded")

    def start(tag: str, attrs: dict[str, str]) -> None:
        count.elements += 1
        if count.elements > limits.MAX_XML_ELEMENTS:
            refuse(f"more than {limits.MAX_XML_ELEMENTS} elements (the limit)")
        if len(stack) >= limits.MAX_XML_DEPTH:
            refuse(f"elements nested deeper than the limit {limits.MAX_XML_DEPTH}")
        node = XmlNode(tag, dict(attrs), parser.CurrentLineNumber, path)
        (stack[-1].children if stack else roots).append(node)
        stack.append(node)

    def end(_tag: str) -> None:
        stack.pop()

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = lambda *_a: refuse("an entity declaration is refused")
    parser.ExternalEntityRefHandler = lambda *_a: refuse("an external entity is refused")
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except _Refused as err:
        raise SceneError(path, "", str(err)) from None
    except expat.ExpatError as err:
        raise SceneError(
            path, f"line {err.lineno}", f"XML syntax error: {expat.ErrorString(err.code)}"
        ) from None
    return roots[0]
