"""The tracer's numerical modes: the robust default and the textbook ones it replaces.

| mode               | intersections                         | spawned rays                      |
|--------------------|---------------------------------------|-----------------------------------|
| robust (default)   | double; stable quadratic; watertight  | projected, offset by 1e-9 of |p|  |
|                    | triangles; parallel rays miss         | along the normal                  |
| tutorial           | the tutorial's: float, textbook       | fixed epsilon 1e-4 in t           |
|                    | quadratic, Moller-Trumbore, NaN passes|                                   |
| tutorial-skip-self | as tutorial                           | skip the primitive hit (the       |
|                    |                                       | tutorial's IsShadowed)            |
| robust-epsilon     | robust                                | fixed epsilon 1e-4 in t           |

Only `robust` is meant for images; the others exist so the hard-case suite can
show where each breaks.
"""

from __future__ import annotations

# mode -> (tutorial intersections, offset code of the core's Offset enum)
_MODES = {
    "robust": (False, 0),
    "robust-epsilon": (False, 1),
    "tutorial": (True, 1),
    "tutorial-skip-self": (True, 2),
}
NUMERICS: tuple[str, ...] = tuple(_MODES)


def numerics_flags(mode: str) -> tuple[bool, int]:
    """The core's (tutorial_intersect, offset) for a mode name; ValueError if unknown."""
    if mode not in _MODES:
        raise ValueError(f"unknown numerics '{mode}'; expected one of {', '.join(NUMERICS)}")
    return _MODES[mode]
