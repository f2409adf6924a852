"""Which Mitsuba variant renders the references, chosen once per process.

`llvm_ad_rgb` is the variant the suite is built for: the Whitted integrator is a
Python plugin, and only a JIT variant runs it at native speed. `scalar_rgb`
needs no LLVM but runs it about 200x slower, so it is a fallback with a warning,
and CI (or `REFERENCE_REQUIRE_LLVM=1`) refuses it rather than crawl.
"""

from __future__ import annotations

import os
import warnings

import mitsuba as mi

PREFERRED_VARIANT = "llvm_ad_rgb"
FALLBACK_VARIANT = "scalar_rgb"

# Values of CI / REFERENCE_REQUIRE_LLVM that mean "yes" (CI services set CI=true or CI=1).
_TRUE_WORDS = frozenset({"1", "true", "yes", "on"})

_chosen: str | None = None


class ReferenceUnavailable(RuntimeError):
    """The reference renderer cannot run in the variant this run needs."""


def llvm_required() -> bool:
    """True when the environment forbids falling back from LLVM to scalar.

    Returns
    -------
    bool
        Whether `CI` or `REFERENCE_REQUIRE_LLVM` holds a true value.
    """
    return any(
        os.environ.get(name, "").strip().lower() in _TRUE_WORDS
        for name in ("CI", "REFERENCE_REQUIRE_LLVM")
    )


def probe_llvm() -> str | None:
    """Try a tiny JIT computation in `llvm_ad_rgb`; return why it failed, or None.

    An old libLLVM imports fine and fails only when a kernel is compiled (for
    example "Cannot select: ... fminimum"), so the probe compiles one: a ray
    against a sphere, which uses min/max, square roots and a vectorised call.
    """
    if PREFERRED_VARIANT not in mi.variants():
        return f"Mitsuba was built without {PREFERRED_VARIANT}"
    try:
        mi.set_variant(PREFERRED_VARIANT)
        import drjit as dr

        shape = mi.load_dict({"type": "sphere"})
        x = dr.linspace(mi.Float, -1.5, 1.5, 16)
        ray = mi.Ray3f(mi.Point3f(x, 0.0, -3.0), mi.Vector3f(0.0, 0.0, 1.0))
        hit = shape.ray_intersect_preliminary(ray).is_valid()
        count = int(dr.count(hit)[0])
    except Exception as exc:  # any failure means "LLVM does not work here"
        return f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
    if count == 0:
        return "the LLVM probe ray missed a sphere it must hit"
    return None


def _set_requested(requested: str) -> str:
    if requested not in mi.variants():
        raise ReferenceUnavailable(
            f"Mitsuba variant {requested!r} is not available; built variants: "
            + ", ".join(mi.variants())
        )
    if requested == PREFERRED_VARIANT:
        reason = probe_llvm()
        if reason is not None:
            raise ReferenceUnavailable(f"Mitsuba variant {requested!r} does not work: {reason}")
    try:
        mi.set_variant(requested)
    except Exception as exc:
        raise ReferenceUnavailable(f"Mitsuba variant {requested!r} failed: {exc}") from exc
    return requested


def _choose_default() -> str:
    reason = probe_llvm()
    if reason is None:
        mi.set_variant(PREFERRED_VARIANT)
        return PREFERRED_VARIANT
    if llvm_required():
        raise ReferenceUnavailable(
            f"{PREFERRED_VARIANT} is required here (CI or REFERENCE_REQUIRE_LLVM set) "
            f"but does not work: {reason}"
        )
    warnings.warn(
        f"{PREFERRED_VARIANT} does not work ({reason}); falling back to {FALLBACK_VARIANT}, "
        "which runs the Python Whitted integrator about 200x slower",
        RuntimeWarning,
        stacklevel=3,
    )
    mi.set_variant(FALLBACK_VARIANT)
    return FALLBACK_VARIANT


def choose_variant(requested: str | None = None) -> str:
    """Set the Mitsuba variant for references and return its name.

    Parameters
    ----------
    requested
        A variant name such as ``"cuda_ad_rgb"``; None chooses ``llvm_ad_rgb``
        when it works, else ``scalar_rgb`` with a warning (refused in CI).

    Returns
    -------
    str
        The variant now set. The default choice is made once per process.

    Raises
    ------
    ReferenceUnavailable
        The requested variant is missing or broken, or LLVM is broken where it
        is required.

    Examples
    --------
    >>> choose_variant() in ("llvm_ad_rgb", "scalar_rgb")
    True
    """
    global _chosen
    if requested is not None:
        if requested != mi.variant():
            _set_requested(requested)
        _quiet()
        return requested
    if _chosen is None:
        _chosen = _choose_default()
    if mi.variant() != _chosen:
        mi.set_variant(_chosen)
    _quiet()
    return _chosen


def _quiet() -> None:
    """Mitsuba's own log down to errors: its warnings (a stand-in's float32 transform
    "shouldn't contain any shearing") came out coloured, between our lines, as a
    second voice; what it refuses still raises, and reaches the user as one line."""
    mi.set_log_level(mi.LogLevel.Error)


def variant_and_version() -> tuple[str, str]:
    """Choose the reference variant (`choose_variant`) and return it with Mitsuba's version.

    Returns
    -------
    tuple[str, str]
        The variant now set and ``mitsuba.__version__``, for the header of a result.
    """
    return choose_variant(), mi.__version__


def reset_choice() -> None:
    """Forget the cached default choice (for tests)."""
    global _chosen
    _chosen = None
