"""The source model `tracer export` embeds in its XML, so that import gives it back.

Exported XML cannot say everything the model does (a plane is a large mesh
stand-in, the title and features have no Mitsuba form), so export writes the
scene's tree as JSON in one comment, ``<!-- tracer:model sha256=... {...} -->``,
with the SHA-256 of the file without that comment. Import takes the model from
the comment only while the digest matches: a file edited after export is read
from its Mitsuba body instead, with a warning. JSON never holds ``--`` outside a
string, and inside one it is written ``-\\u002d``, so the comment stays well formed.
"""

from __future__ import annotations

import hashlib
import json
import re
import warnings
from pathlib import Path
from typing import Any

_MARK = "tracer:model"
_COMMENT = re.compile(rb"<!-- tracer:model sha256=([0-9a-f]{64}) (\{.*?\}) -->\n?", re.DOTALL)


def model_comment(tree: dict[str, Any], body: bytes) -> bytes:
    """The comment to insert into XML `body` (the file without it) for `tree`."""
    text = json.dumps(tree, sort_keys=True, allow_nan=False).replace("--", "-\\u002d")
    digest = hashlib.sha256(body).hexdigest()
    return f"<!-- {_MARK} sha256={digest} {text} -->\n".encode()


def with_model(body: bytes, tree: dict[str, Any]) -> bytes:
    """`body` with the model comment after its first line (the XML declaration)."""
    head, _, rest = body.partition(b"\n")
    return head + b"\n" + model_comment(tree, body) + rest


def embedded_tree(data: bytes, path: str | Path = "") -> dict[str, Any] | None:
    """The tree embedded in exported XML `data` (the file `path`), or None (none, or
    the file was edited)."""
    match = _COMMENT.search(data)
    if match is None:
        return None
    body = data[: match.start()] + data[match.end() :]
    if hashlib.sha256(body).hexdigest() != match.group(1).decode():
        where = f"{path}: " if str(path) else ""
        warnings.warn(
            f"{where}the file was edited after tracer export wrote it: its Mitsuba body is"
            " read, not the embedded model",
            stacklevel=3,
        )
        return None
    try:
        tree = json.loads(match.group(2))
    except ValueError:
        return None
    return tree if isinstance(tree, dict) else None
