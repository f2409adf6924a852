"""Renders from several Python threads at once are safe and give the same bytes."""

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import tracer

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
