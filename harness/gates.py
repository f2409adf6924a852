"""Gates: the limits a comparison must meet, the suite's defaults and per-scene overrides."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from tracer.scene import Gate as SceneGate

from .metrics import Metrics
from .noise_gate import BIAS_REL_MAX

# The suite's default gates (docs/gates.md). Calibration at 320x240: two Mitsuba
# renders at 1024 spp with different seeds differ by Delta E mean 0.002 and p99
# 0.05; lights 1% too bright give Delta E mean 0.13 but SSIM 0.99999; a
# half-pixel camera shift gives SSIM 0.990. Neither metric alone is a gate.
DEFAULT_SSIM_MIN = 0.999
DEFAULT_DELTA_E_MEAN_MAX = 0.05
DEFAULT_DELTA_E_P99_MAX = 1.0


@dataclass(frozen=True)
class Limits:
    ssim_min: float = DEFAULT_SSIM_MIN
    delta_e_mean_max: float = DEFAULT_DELTA_E_MEAN_MAX
    delta_e_p99_max: float = DEFAULT_DELTA_E_P99_MAX
    bias_max: float = BIAS_REL_MAX  # mean relative bias inside a mask (harness.noise_gate)
    # The whole image's mean LDR-FLIP at most this; None (the default): FLIP gates nothing.
    flip_max: float | None = None
    reason: str | None = None  # why a scene overrides the defaults

    def as_dict(self) -> dict:
        return asdict(self)

    def failures(self, m: Metrics) -> list[str]:
        """What `m` breaks against the fixed limits, one phrase each; empty when it passes.

        These are the verdict of two images of unknown noise (`tracer compare`).
        The conformance run knows both renderers' noise and judges by
        `harness.noise_gate` instead, with `delta_e_mean_max` as its margin and
        `bias_max` as its largest bias.
        """
        if m.pixels == 0 or math.isnan(m.delta_e_mean):
            return ["no pixels to compare"]
        out = []
        if not m.ssim >= self.ssim_min:
            out.append(f"SSIM {m.ssim:.5f} < {self.ssim_min}")
        if not m.delta_e_mean <= self.delta_e_mean_max:
            out.append(f"Delta E mean {m.delta_e_mean:.4f} > {self.delta_e_mean_max}")
        if not m.delta_e_p99 <= self.delta_e_p99_max:
            out.append(f"Delta E p99 {m.delta_e_p99:.3f} > {self.delta_e_p99_max}")
        return out


def limits_for(gate: SceneGate) -> Limits:
    """The scene's limits: its overrides where given, else the defaults."""
    return Limits(
        ssim_min=DEFAULT_SSIM_MIN if gate.ssim_min is None else gate.ssim_min,
        delta_e_mean_max=(
            DEFAULT_DELTA_E_MEAN_MAX if gate.delta_e_mean_max is None else gate.delta_e_mean_max
        ),
        delta_e_p99_max=(
            DEFAULT_DELTA_E_P99_MAX if gate.delta_e_p99_max is None else gate.delta_e_p99_max
        ),
        bias_max=BIAS_REL_MAX if gate.bias_max is None else gate.bias_max,
        flip_max=gate.flip_max,
        reason=gate.reason,
    )
