"""A Mitsuba reference's time budget: past it the passes stop, the pass under way is
waited for (the process goes on to other work), and RenderTimeout names the budget."""

import threading
import time

import pytest

from reference import render as render_module
from tracer.render import RenderTimeout


def _passes_of(seconds: float, log: list):
    """Work that runs passes of `seconds` each until told to stop."""

    def work(stop: threading.Event) -> dict:
        while not stop.is_set():
            time.sleep(seconds)
            log.append(time.monotonic())
        log.append("stopped")
        return {}

    return work


def test_a_budget_stops_the_passes_and_waits_for_the_one_under_way():
    log = []
    begin = time.monotonic()
    with pytest.raises(RenderTimeout, match="time budget of 0.3 s"):
        render_module._on_worker(_passes_of(0.2, log), render_module._deadline(0.3))
    assert 0.3 <= time.monotonic() - begin < 5.0
    assert log[-1] == "stopped"  # the worker had ended when the error was raised
    assert not render_module.pass_in_flight()


def test_the_enclosing_budget_applies_when_it_is_the_sooner():
    with render_module.time_budget(0.2):
        deadline, budget = render_module._deadline(60.0)
        assert budget == 0.2 and deadline - time.monotonic() <= 0.2
        assert render_module._deadline(0.1)[1] == 0.1
    assert render_module._deadline(None) is None


def test_pass_progress_hears_of_each_pass_from_the_worker_thread():
    import tracer

    scene = tracer.load_dict(
        {
            "scene": {"title": "p", "features": ["sphere", "point-light"]},
            "camera": {"position": [0, 0, -5], "look_at": [0, 0, 0], "fov": 40, "width": 8,
                       "height": 8},
            "materials": {"m": {"color": [0.5, 0.5, 0.5]}},
            "lights": [{"position": [0, 2, -4], "intensity": 10.0}],
            "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1.0, "material": "m"}],
        }
    )  # fmt: skip
    heard = []
    with render_module.pass_progress(heard.append):
        render_module.render_reference(scene, spp=4 * render_module.MAX_PASS_SPP)
    assert heard == [0.25, 0.5, 0.75, 1.0]
    render_module.render_reference(scene, spp=16)  # outside the block: no one told
    assert len(heard) == 4
