"""Gates: the limits a comparison must meet, the suite's defaults and per-scene overrides."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from tracer.scene import Gate as SceneGate

from .metrics import Metrics
from .noise_gate import BIAS_REL_MAX

# The suite's default gates (DESIGN.md). Calibration at 320x240: two Mitsuba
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
    reason: str | None = None  # why a scene overrides the defaults

    def as_dict(self) -> dict:
        return asdict(self)

    def failures(self, m: Metrics, predicted: Metrics | None = None) -> list[str]:
        """What `m` breaks, one phrase each; empty when it passes.

        With `predicted` (the figures the two renderers' noise alone gives,
        `harness.noise_gate`), each limit is a margin over that prediction:
        SSIM may fall short of the predicted SSIM by ``1 - ssim_min``, Delta E
        exceed the predicted mean and p99 by the two maxima. Without it, the
        limits are absolute, as for two images of unknown noise (`tracer compare`).
        """
        if m.pixels == 0 or math.isnan(m.delta_e_mean):
            return ["no pixels to compare"]
        p = predicted if predicted is not None and predicted.pixels else _NOISELESS
        ssim_min = p.ssim - (1.0 - self.ssim_min)
        de_mean_max = p.delta_e_mean + self.delta_e_mean_max
        de_p99_max = p.delta_e_p99 + self.delta_e_p99_max
        said = (lambda v: "") if p is _NOISELESS else (lambda v: f" (noise predicts {v})")
        out = []
        if not m.ssim >= ssim_min:
            out.append(f"SSIM {m.ssim:.5f} < {ssim_min:.5f}" + said(f"{p.ssim:.5f}"))
        if not m.delta_e_mean <= de_mean_max:
            out.append(
                f"Delta E mean {m.delta_e_mean:.4f} > {de_mean_max:.4f}"
                + said(f"{p.delta_e_mean:.4f}")
            )
        if not m.delta_e_p99 <= de_p99_max:
            out.append(
                f"Delta E p99 {m.delta_e_p99:.3f} > {de_p99_max:.3f}" + said(f"{p.delta_e_p99:.3f}")
            )
        return out


# The prediction of two noiseless images: the limits are then the margins alone.
_NOISELESS = Metrics(pixels=1, ssim=1.0, delta_e_mean=0.0, delta_e_p99=0.0, delta_e_max=0.0)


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
        reason=gate.reason,
    )
