"""Which channels of an image file hold its colour, and which its alpha.

OpenEXR lets a file name its channels freely: ``R, G, B, A`` at the top level,
``diffuse.R`` in a layer, ``Y`` for a grey image, anything else for other data
(``Z``, ``albedo.R``). The rules, the same for every format:

- a channel's role comes from the last dot-separated part of its name, in
  either case: ``R``, ``G``, ``B`` (colour), ``Y`` (grey, copied to R, G, B),
  ``A`` (alpha); the part before it is its layer (``""`` at the top level);
- the colour is the top level's when it has R, G, B (or Y); else the layer
  asked for; else the one layer that has them; several such layers and none
  asked for is an error that names them;
- a layer's alpha is its own ``A`` (a layer without one has none: the top
  level's alpha belongs to the top level's colour);
- R, G, B beat Y in the same layer; luminance-chroma files (``Y``, ``RY``,
  ``BY``) are refused rather than read as grey;
- every other channel is ignored, and named as ignored.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

_COLOUR = ("r", "g", "b")
_GREY, _ALPHA = "y", "a"
_CHROMA = ("ry", "by")
# Ignored channels named in a note before it says "and N more".
_NAMED_IGNORED = 6


@dataclass(frozen=True)
class ChannelChoice:
    """The channels read: indices into the file's channel list."""

    colour: tuple[int, ...]  # R, G, B, or one Y (grey)
    alpha: int | None
    layer: str  # "" at the top level
    ignored: tuple[str, ...]  # names of the channels not read

    @property
    def grey(self) -> bool:
        return len(self.colour) == 1


def _split(name: str) -> tuple[str, str]:
    """(layer, role) of a channel name: ``diffuse.R`` is ("diffuse", "r")."""
    layer, _, base = name.rpartition(".")
    return layer, base.lower()


def _roles(names: Sequence[str]) -> dict[str, dict[str, int]]:
    """layer -> role -> index of its first channel of that role."""
    layers: dict[str, dict[str, int]] = {}
    for i, name in enumerate(names):
        layer, role = _split(name)
        layers.setdefault(layer, {}).setdefault(role, i)
    return layers


def _has_colour(roles: dict[str, int]) -> bool:
    return all(c in roles for c in _COLOUR) or _GREY in roles


def _pick_layer(layers: dict[str, dict[str, int]], layer: str | None) -> str:
    # `layer` wins where the file has it. A file with no named layers at all is read as
    # if none was named (a plain RGB reference beside a multi-layer render; the caller
    # checks that some file had it); a file with other layers but not this one is refused.
    if layer is not None:
        have = [name for name, roles in layers.items() if name and _has_colour(roles)]
        if layer in have:
            return layer
        if have:
            raise ValueError(
                f"no layer '{layer}' with R, G, B or Y channels"
                f" (layers that have them: {', '.join(sorted(have))})"
            )
    if "" in layers and _has_colour(layers[""]):
        return ""
    candidates = sorted(name for name, roles in layers.items() if _has_colour(roles))
    if len(candidates) == 1:
        return candidates[0]
    if not candidates:
        raise ValueError("has no R, G, B or Y channels")
    raise ValueError(
        f"has no top-level R, G, B or Y but several layers with them ({', '.join(candidates)});"
        " choose one with --layer"
    )


def choose_channels(names: Sequence[str], layer: str | None = None) -> ChannelChoice:
    """The colour and alpha channels of a file with these channel names (ValueError when none).

    >>> choose_channels(["R", "G", "B", "A", "Z"])
    ChannelChoice(colour=(0, 1, 2), alpha=3, layer='', ignored=('Z',))
    """
    layers = _roles(names)
    chosen = _pick_layer(layers, layer)
    roles = layers[chosen]
    if all(c in roles for c in _COLOUR):
        colour = tuple(roles[c] for c in _COLOUR)
    elif all(c in roles for c in _CHROMA):
        where = f"layer '{chosen}'" if chosen else "the top level"
        raise ValueError(f"{where} is luminance-chroma (Y, RY, BY), which is not read")
    else:
        colour = (roles[_GREY],)
    alpha = roles.get(_ALPHA)
    used = {*colour, *(() if alpha is None else (alpha,))}
    ignored = tuple(n for i, n in enumerate(names) if i not in used)
    return ChannelChoice(colour, alpha, chosen, ignored)


def describe_ignored(ignored: Sequence[str]) -> str:
    """``Z, albedo.R and 3 more``: the ignored channels, a few named."""
    named = ", ".join(ignored[:_NAMED_IGNORED])
    more = len(ignored) - _NAMED_IGNORED
    return named + (f" and {more} more" if more > 0 else "")
