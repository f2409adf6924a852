"""Planted faults: a testing aid that breaks the tracer on purpose.

The conformance suite must be able to fail; each fault here breaks one thing
so a test can show that the suite catches it and names the right feature. A
fault is set only through `render(..., faults=...)` (and the CLI's
``--plant-fault``), never from a scene file, and every result that used one
records it.

| name                         | what breaks                                   |
|------------------------------|-----------------------------------------------|
| flip-winding                 | triangle normals reversed                     |
| no-inverse-square            | direct light loses its 1/r^2                  |
| half-pixel-camera            | camera rays shifted half a pixel to the right |
| shadow-ignores-KIND          | shadow rays skip one primitive kind           |
| wrong-cylinder-axis          | infinite cylinders run along the next axis    |
| unmirrored-reflection        | the reflected ray continues straight on       |
| lights-2pct-bright           | every light 2% too bright                     |
"""

from __future__ import annotations

from collections.abc import Iterable

from . import _core
from .scene import KIND_CODE

# The brightness error of the `lights-2pct-bright` fault: twice the 1% that
# the calibration in harness/gates.py shows the Delta E gate catches.
LIGHT_FAULT_SCALE = 1.02

FAULTS: tuple[str, ...] = (
    "flip-winding",
    "no-inverse-square",
    "half-pixel-camera",
    *(f"shadow-ignores-{kind}" for kind in KIND_CODE),
    "wrong-cylinder-axis",
    "unmirrored-reflection",
    "lights-2pct-bright",
)


def core_faults(names: Iterable[str]) -> _core.Faults:
    """The core's fault switches for the given fault names; raises ValueError on an unknown one."""
    faults = _core.Faults()
    for name in names:
        if name not in FAULTS:
            raise ValueError(f"unknown fault '{name}'; expected one of {', '.join(FAULTS)}")
        if name.startswith("shadow-ignores-"):
            faults.shadow_ignores_kind = KIND_CODE[name.removeprefix("shadow-ignores-")]
        elif name == "lights-2pct-bright":
            faults.light_scale = LIGHT_FAULT_SCALE
        else:
            setattr(faults, name.replace("-", "_"), True)
    return faults
