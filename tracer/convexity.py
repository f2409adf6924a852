"""Whether a mesh lies behind each of its own facets.

Then no segment that leaves one of its front faces towards a point in front of
that face can meet it again, so a shadow ray from it need not test it ("no
shadow ray where no occluder can lie", `tracer.plan`). True of any convex mesh
wound outwards, open or closed, and of any flat one.
"""

from __future__ import annotations

import hashlib

import numpy as np

# Largest height of a vertex in front of a facet's plane, relative to the mesh's
# scale (its largest coordinate, at least 1), for the mesh to count as lying behind
# the facet. The heights round to ~1e-15 of the scale, and a spawned ray starts
# 1e-9 of it in front of its surface (offset.h): three orders of magnitude clear.
BEHIND_TOLERANCE = 1e-12
# Most facet-vertex heights the check computes (facets x vertices) before it gives
# up and answers False. The plan runs it once per render: measured 3 ms for the
# 1280-face icosphere, 22 ms for a convex mesh of 8 million heights, so about 55 ms
# at this limit.
BEHIND_CHECK_LIMIT = 20_000_000
# Facets per block of the height matrix, to bound its memory.
_BLOCK = 256
# Meshes whose answer is remembered, by a digest of their arrays: the plan asks
# on every render, and the bench renders one mesh hundreds of times (3 ms each
# for the 1280-face icosphere, 10% of a 1-spp 640 x 480 render of it).
_REMEMBERED = 64
_answers: dict[bytes, bool] = {}


def lies_behind_its_facets(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """Whether every vertex lies on or behind the plane of every face, by its winding.

    A degenerate face (no normal) makes the answer False, as does a mesh too large
    to check within `BEHIND_CHECK_LIMIT`.
    """
    if len(faces) == 0 or len(faces) * len(vertices) > BEHIND_CHECK_LIMIT:
        return False
    v = np.ascontiguousarray(vertices, np.float64)
    f = np.ascontiguousarray(faces, np.int64)
    key = _digest(v, f)
    if key not in _answers:
        if len(_answers) >= _REMEMBERED:
            _answers.pop(next(iter(_answers)))  # the oldest
        _answers[key] = _check(v, f)
    return _answers[key]


def _digest(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    """A digest of both arrays, shapes included (a few microseconds for the icosphere)."""
    h = hashlib.blake2b(digest_size=20)
    for a in (vertices, faces):
        h.update(np.asarray(a.shape, np.int64).tobytes())
        h.update(a.tobytes())
    return h.digest()


def _check(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """The answer, computed: every facet-vertex height, a block of facets at a time."""
    v = vertices
    tolerance = BEHIND_TOLERANCE * max(1.0, float(np.abs(v).max()))
    v0, v1, v2 = (v[faces[:, k]] for k in range(3))
    normals = np.cross(v1 - v0, v2 - v0)
    lengths = np.linalg.norm(normals, axis=1)
    if not np.all(lengths > 0):
        return False
    normals /= lengths[:, None]
    for start in range(0, len(faces), _BLOCK):
        n = normals[start : start + _BLOCK]
        heights = n @ v.T - np.einsum("ij,ij->i", n, v0[start : start + _BLOCK])[:, None]
        if not np.all(heights <= tolerance):
            return False
    return True
