"""Renders from several Python threads at once are safe and give the same bytes."""

import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import tracer
from tracer import _core
from tracer.core_scene import build_core_scene

SCENE = Path(__file__).parents[2] / "scenes" / "shadows-every-kind.toml"


def test_concurrent_renders_equal_a_lone_one():
    scene = tracer.load_scene(SCENE)
    alone = tracer.render(scene, spp=4).image.tobytes()
    with ThreadPoolExecutor(max_workers=4) as pool:
        images = list(
            pool.map(lambda _: tracer.render(scene, spp=4, threads=2).image.tobytes(), range(6))
        )
    assert all(image == alone for image in images)


def test_the_gil_is_released_while_rendering():
    # While one render runs, the calling thread's peers keep running Python.
    import threading
    import time

    scene = tracer.load_scene(SCENE)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    try:
        result = tracer.render(scene, spp=64, threads=1)
    finally:
        done.set()
        t.join()
    assert result.seconds > 0.2
    assert len(ticks) > 50


def test_a_job_hands_its_outputs_over_once_and_only_when_finished():
    job = _core.RenderJob(build_core_scene(tracer.load_scene(SCENE), spp=1), 2)
    with pytest.raises(RuntimeError, match="not finished"):
        job.outputs()
    job.start()
    assert job.wait(math.inf)  # an unbounded wait ends with the render
    image = job.outputs()[0]
    assert image.shape[2] == 3 and image.any()
    with pytest.raises(RuntimeError, match="already taken"):
        job.outputs()
