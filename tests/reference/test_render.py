"""render_reference: orientation, passes, seeds and the shape of what it returns."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_scene

from reference import render as render_module
from reference.render import pass_seed, pass_spp, render_reference
from tracer.scene import KIND_CODE, Sphere

SPHERE = 1 << KIND_CODE["sphere"]


def _sphere_at(x, y):
    return make_scene([Sphere((x, y, 0.0), 0.6, "m")])


def _columns_and_rows(ref):
    rows, cols = np.nonzero(ref.kinds & SPHERE)
    return cols, rows


def test_plus_x_is_on_the_left(variant):
    cols, _ = _columns_and_rows(render_reference(_sphere_at(1.2, 0.0)))
    assert cols.size > 0 and cols.max() < 65 // 2


def test_plus_y_is_at_the_top(variant):
    _, rows = _columns_and_rows(render_reference(_sphere_at(0.0, 1.0)))
    assert rows.size > 0 and rows.max() < 49 // 2


def test_returns_typed_arrays_and_provenance(variant):
    ref = render_reference(_sphere_at(0.0, 0.0), spp=4)
    assert ref.image.shape == (49, 65, 3) and ref.image.dtype == np.float32
    assert ref.kinds.dtype == np.uint8 and ref.kinds.shape == (49, 65)
    assert ref.shadowed.dtype == np.uint32 and ref.reflected.dtype == bool
    assert ref.variant == variant and ref.spp == 4 and ref.passes == 1
    assert ref.mitsuba_version.startswith("3.") and ref.seconds > 0


def test_default_spp_is_the_scenes():
    scene = make_scene([Sphere((0.0, 0.0, 0.0), 0.6, "m")], spp=9)
    assert render_reference(scene).spp == 9


@pytest.mark.parametrize(
    ("spp", "pixels", "sampler", "expected"),
    [(64, 100, "stratified", 64), (1024, 100, "stratified", 256), (8, 100, "stratified", 4),
     (8, 100, "independent", 8), (256, 1 << 20, "stratified", 16)],
)  # fmt: skip
def test_pass_spp_divides_and_respects_limits(spp, pixels, sampler, expected):
    assert pass_spp(spp, pixels, sampler) == expected


def test_passes_average_to_the_full_count(variant, monkeypatch):
    scene = _sphere_at(0.0, 0.0)
    monkeypatch.setattr(render_module, "MAX_PASS_SPP", 4)
    split = render_reference(scene, spp=16)
    assert split.passes == 4 and split.spp == 16
    monkeypatch.setattr(render_module, "MAX_PASS_SPP", 256)
    whole = render_reference(scene, spp=16)
    assert whole.passes == 1
    # Different sample sets, the same estimate: edge pixels differ, the mean not.
    assert abs(split.image.mean() / whole.image.mean() - 1) < 1e-2
    assert np.array_equal(split.kinds, whole.kinds) or (split.kinds != whole.kinds).sum() < 10


def test_seed_changes_samples_but_is_deterministic(variant):
    scene = _sphere_at(0.0, 0.0)
    a, b, c = (render_reference(scene, spp=4, seed=s).image for s in (0, 0, 1))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert pass_seed(5, 0) == 5 and pass_seed(5, 1) != pass_seed(6, 0)


# --- passes on a worker thread: a Ctrl-C lands at once -------------------------------


def _interrupt_soon(seconds: float) -> None:
    import _thread
    import threading

    threading.Timer(seconds, _thread.interrupt_main).start()


def test_ctrl_c_lands_while_a_pass_still_runs_and_stops_the_next():
    import threading
    import time

    released, started = threading.Event(), []

    def work(stop):
        started.append(time.monotonic())
        released.wait(10.0)  # a pass that takes long and ignores everything
        return {"next pass skipped": stop.is_set()}

    _interrupt_soon(0.2)
    begin = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        render_module._on_worker(work)
    assert time.monotonic() - begin < 1.0  # not the 10 s the pass would take
    assert render_module.pass_in_flight()  # abandoned, still running
    released.set()
    deadline = time.monotonic() + 5.0
    while render_module.pass_in_flight() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert not render_module.pass_in_flight()


def test_a_worker_error_reaches_the_caller():
    def work(stop):
        raise ValueError("bad pass")

    with pytest.raises(ValueError, match="bad pass"):
        render_module._on_worker(work)
    assert not render_module.pass_in_flight()


def test_passes_stop_before_the_next_pass_once_asked(variant):
    import threading

    stop = threading.Event()
    stop.set()
    with pytest.raises(KeyboardInterrupt):
        render_module._passes(None, 0, 3, 1, stop)  # never reaches mi.render
