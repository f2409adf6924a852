"""The shape of a JSON document from elsewhere: every key known, every value's type checked.

A shape is built from the classes below and `check` walks a parsed document
against it, raising `ShapeError` with the dotted key of the first value that
does not fit (``bench.scenes[0].runs[2].spp``). Objects refuse unknown keys, so
a document that passes holds only what its writer writes; numbers are finite
and never booleans (``true`` is not 1).

>>> Obj({"spp": Int()}).check({"spp": 16})
{'spp': 16}
"""

from __future__ import annotations

import json
import math
from typing import Any

# How much of an offending value an error message quotes.
_QUOTE_CHARS = 40


class ShapeError(ValueError):
    """A value that does not fit its shape; `key` is its dotted path."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.message = message
        super().__init__(f"{key}: {message}")


def _quote(value: Any) -> str:
    """`value` as JSON, shortened; control characters escaped (safe on a terminal)."""
    if isinstance(value, dict | list):
        return "an object" if isinstance(value, dict) else f"a list of {len(value)}"
    text = json.dumps(value)
    return text if len(text) <= _QUOTE_CHARS else text[: _QUOTE_CHARS - 3] + "..."


def _join(key: str, name: str) -> str:
    plain = name.isidentifier() or name.replace("-", "_").isidentifier()
    if plain:
        return f"{key}.{name}" if key else name
    return f"{key}[{_quote(name)}]"


class Shape:
    """A type a JSON value must have."""

    expected = "a value"

    def fits(self, value: Any) -> bool:
        return False

    def check(self, value: Any, key: str = "") -> Any:
        """`value` itself when it fits, else a ShapeError naming `key`."""
        if not self.fits(value):
            raise ShapeError(key or "(top level)", f"expected {self.expected}, got {_quote(value)}")
        return value


class Str(Shape):
    expected = "a string"

    def fits(self, value: Any) -> bool:
        return isinstance(value, str)


class Bool(Shape):
    expected = "true or false"

    def fits(self, value: Any) -> bool:
        return isinstance(value, bool)


class Int(Shape):
    expected = "an integer"

    def fits(self, value: Any) -> bool:
        return isinstance(value, int) and not isinstance(value, bool)


class Num(Shape):
    expected = "a finite number"

    def fits(self, value: Any) -> bool:
        number = isinstance(value, int | float) and not isinstance(value, bool)
        return number and math.isfinite(value)


class Null(Shape):
    expected = "null"

    def fits(self, value: Any) -> bool:
        return value is None


class Const(Shape):
    """Exactly `value`, of its type (a schema name, a version, a word such as "inf")."""

    def __init__(self, value: Any) -> None:
        self.value = value
        self.expected = _quote(value)

    def fits(self, value: Any) -> bool:
        return type(value) is type(self.value) and value == self.value


class Either(Shape):
    """Any one of `shapes` (each a scalar shape)."""

    def __init__(self, *shapes: Shape) -> None:
        self.shapes = shapes
        self.expected = " or ".join(s.expected for s in shapes)

    def fits(self, value: Any) -> bool:
        return any(s.fits(value) for s in self.shapes)


def nullable(shape: Shape) -> Either:
    """`shape` or null."""
    return Either(shape, Null())


class ListOf(Shape):
    """A list whose items all have `item`'s shape (exactly `length` of them if given)."""

    def __init__(self, item: Shape, length: int | None = None) -> None:
        self.item = item
        self.length = length
        self.expected = "a list" if length is None else f"a list of {length}"

    def fits(self, value: Any) -> bool:
        return isinstance(value, list) and self.length in (None, len(value))

    def check(self, value: Any, key: str = "") -> Any:
        super().check(value, key)
        for i, item in enumerate(value):
            self.item.check(item, f"{key}[{i}]")
        return value


class MapOf(Shape):
    """An object of any keys whose values all have `value`'s shape."""

    expected = "an object"

    def __init__(self, value: Shape) -> None:
        self.value = value

    def fits(self, value: Any) -> bool:
        return isinstance(value, dict)

    def check(self, value: Any, key: str = "") -> Any:
        super().check(value, key)
        for name, item in value.items():
            self.value.check(item, _join(key, name))
        return value


class Obj(Shape):
    """An object with these `required` keys, perhaps these `optional` ones, and no other."""

    expected = "an object"

    def __init__(self, required: dict[str, Shape], optional: dict[str, Shape] | None = None):
        self.required = required
        self.optional = optional or {}

    def fits(self, value: Any) -> bool:
        return isinstance(value, dict)

    def check(self, value: Any, key: str = "") -> Any:
        super().check(value, key)
        for name, shape in self.required.items():
            if name not in value:
                raise ShapeError(_join(key, name), "missing")
            shape.check(value[name], _join(key, name))
        for name, item in value.items():
            shape = self.required.get(name) or self.optional.get(name)
            if shape is None:
                raise ShapeError(_join(key, name), "unknown key")
            if name in self.optional:
                shape.check(item, _join(key, name))
        return value
