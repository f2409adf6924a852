"""Variant choice: LLVM when it works, scalar with a warning, never a fallback in CI."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import mitsuba as mi
import pytest

from reference import variant as variant_module
from reference.variant import ReferenceUnavailable, choose_variant, llvm_required

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture
def broken_llvm(monkeypatch):
    """LLVM probe fails; the cached choice is forgotten and restored afterwards."""
    before = (variant_module._chosen, mi.variant())
    monkeypatch.setattr(variant_module, "probe_llvm", lambda: "Cannot select: fminimum (planted)")
    variant_module.reset_choice()
    yield
    variant_module._chosen = before[0]
    if before[1] is not None:
        mi.set_variant(before[1])


@pytest.mark.parametrize("name", ["CI", "REFERENCE_REQUIRE_LLVM"])
def test_required_llvm_refuses_fallback(broken_llvm, monkeypatch, name):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.delenv("REFERENCE_REQUIRE_LLVM", raising=False)
    monkeypatch.setenv(name, "1" if name != "CI" else "true")
    with pytest.raises(ReferenceUnavailable, match="fminimum"):
        choose_variant()
    assert variant_module._chosen is None


def test_false_ci_value_is_not_required(monkeypatch):
    monkeypatch.setenv("CI", "false")
    monkeypatch.delenv("REFERENCE_REQUIRE_LLVM", raising=False)
    assert not llvm_required()


def test_unknown_variant_is_refused_clearly():
    with pytest.raises(ReferenceUnavailable, match="not available"):
        choose_variant("no_such_variant_rgb")


def test_default_choice_is_cached(variant):
    assert choose_variant() == variant
    assert mi.variant() == variant


def test_scalar_fallback_warns_and_renders_the_closed_form():
    """In a fresh process (scalar would change this one's variant): warn, then render."""
    script = textwrap.dedent(
        """
        import math, sys, warnings
        sys.path.insert(0, "tests/reference")
        from conftest import make_scene, centre
        from reference import variant
        from reference.render import render_reference
        from tracer.scene import Sphere
        variant.probe_llvm = lambda: "planted failure"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ref = render_reference(make_scene([Sphere((0, 0, 0), 1.0, "m")]), spp=4)
        assert ref.variant == "scalar_rgb", ref.variant
        assert any("200x slower" in str(w.message) for w in caught), caught
        expected = 0.8 * 10.0 / (math.pi * 16.0)
        value = float(centre(ref.image)[0])
        assert abs(value / expected - 1) < 1e-3, (value, expected)
        print("ok")
        """
    )
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "REFERENCE_REQUIRE_LLVM")}
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().endswith("ok")
