"""Golden digests: the bytes of every suite scene x mode, checked by the tests.

Every scene of `scenes/` and `scenes/bench/` is rendered in 16 image modes
(each numerics mode x plain, adaptive x 9, 25 spp; `grid.py`), and in every
variant that must keep the bytes (1 and 2 threads, each BVH box test, virtual
dispatch, specialisations). Each scene x mode's digest (`digest.py`: the image,
every mask and output array, the ray count) is kept in `tests/golden/digests.json`
(long side 64, what CI checks) and `digests-full.json` (each scene's own size,
`--full`, TRACER_GOLDEN_FULL=1 for the tests) by `library.py`.

    python -m harness.digests                    # check; exit 1 naming what changed
    python -m harness.digests --update --reason TEXT   # approve, keeping the note
    python -m pytest tests/golden --update-digests --digest-reason TEXT
"""
