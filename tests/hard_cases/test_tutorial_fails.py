"""The tutorial's algorithms fail where issue 5 says they do: the suite can tell them apart."""

from __future__ import annotations

import pytest

# (case, column, smallest figure the tutorial reaches), each well below what was
# measured so a small change in sampling cannot flip it, each far above zero.
EXPECTED_FAILURES = [
    ("far-sphere-1e4", "tutorial", 10.0),  # textbook float quadratic: % wrong
    ("tiny-sphere-1e-4", "tutorial", 10.0),
    ("concentric-spheres-gap-1e-7", "tutorial", 50.0),
    ("self-shadow-mesh-at-1e3", "tutorial", 5.0),  # fixed epsilon: % lit points shadowed
    ("self-shadow-mesh-at-1e4", "tutorial", 20.0),
    ("self-shadow-mesh-at-1e4", "tutorial-skip-self", 1.0),  # index skip: neighbours
    ("self-shadow-sphere-at-1e4", "tutorial", 20.0),
    ("closed-mesh-vertices", "tutorial", 1e4),  # Moller-Trumbore: misses per million
    ("closed-mesh-edges", "tutorial", 1e4),
    ("quad-shared-diagonal", "tutorial", 10.0),
    ("cylinder-parallel-to-axis", "tutorial", 2999.0),  # 0/0 = NaN accepted: every ray
    ("mirror-sphere-inside-at-0", "tutorial-skip-self", 9.9e5),  # skips the concave mirror
    ("mirror-sphere-inside-at-1e4", "tutorial", 1e5),
    ("plane-grazing-1e-7", "tutorial", 0.1),  # t relative error
    ("reintersect-triangle", "tutorial", 1e4),  # per million shadow rays hitting again
]


@pytest.mark.parametrize(
    ("name", "column", "least"),
    EXPECTED_FAILURES,
    ids=[f"{n}-{c}" for n, c, _ in EXPECTED_FAILURES],
)
def test_tutorial_fails(records, name, column, least):
    figure = records[name].figures[column]
    assert figure >= least, f"{name} [{column}] = {figure:g}, expected >= {least:g}"
