"""`tracer compare A B`: the metrics of two images against the default gates."""

from __future__ import annotations

from pathlib import Path

import tracer

from ..errors import UsageError
from ..gates import Limits
from ..metrics import compare_images


def compare(a: str | Path, b: str | Path, exposure: float = 1.0) -> bool:
    """Print SSIM and Delta E of two image files; True when within the default gates."""
    if not exposure > 0:
        raise UsageError(f"--exposure: expected a positive number, got {exposure}")
    try:
        image_a, image_b = tracer.read_image(a), tracer.read_image(b)
    except (OSError, ValueError) as err:
        raise UsageError(str(err)) from None
    if image_a.shape != image_b.shape:
        raise UsageError(f"{a} is {image_a.shape[:2]} but {b} is {image_b.shape[:2]}")
    limits = Limits()
    m = compare_images(image_a, image_b, exposure).metrics()
    failures = limits.failures(m)
    print(f"SSIM          {m.ssim:.6f}  (gate >= {limits.ssim_min})")
    print(f"Delta E mean  {m.delta_e_mean:.5f}  (gate <= {limits.delta_e_mean_max})")
    print(f"Delta E p99   {m.delta_e_p99:.4f}  (gate <= {limits.delta_e_p99_max})")
    print(f"Delta E max   {m.delta_e_max:.4f}")
    print("PASS" if not failures else "FAIL: " + "; ".join(failures))
    return not failures
