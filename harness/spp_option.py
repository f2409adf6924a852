"""The check of an ``--spp`` argument: what a scene's ``render.spp`` may be, as usage."""

from __future__ import annotations

import math

from tracer import limits

from .errors import UsageError


def check_spp(spp: int, option: str = "--spp") -> int:
    """`spp` when it is a perfect square in [1, MAX_SPP] (n x n strata); else UsageError."""
    if not 1 <= spp <= limits.MAX_SPP or math.isqrt(spp) ** 2 != spp:
        raise UsageError(
            f"{option}: expected a perfect square (n x n strata) in [1, {limits.MAX_SPP}],"
            f" got {spp}"
        )
    return spp
