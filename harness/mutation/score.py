"""The mutation score and its Wilson 95% interval."""

from __future__ import annotations

import math

# Two-sided 95%: the bound the issue asks for (score >= 95%, lower bound >= 90%).
Z_95 = 1.959963984540054


def wilson_lower(killed: int, total: int, z: float = Z_95) -> float:
    """The lower end of the Wilson score interval of `killed` out of `total`."""
    if total == 0:
        return float("nan")
    p = killed / total
    centre = p + z * z / (2 * total)
    spread = z * math.sqrt(p * (1 - p) / total + z * z / (4 * total * total))
    return (centre - spread) / (1 + z * z / total)
