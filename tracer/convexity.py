"""Whether a mesh lies behind each of its own facets.

Then no segment that leaves one of its front faces towards a point in front of
that face can meet it again, so a shadow ray from it need not test it ("no
shadow ray where no occluder can lie", `tracer.plan`). True of any convex mesh
wound outwards, open or closed, and of any flat one.
"""

from __future__ import annotations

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


def lies_behind_its_facets(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """Whether every vertex lies on or behind the plane of every face, by its winding.

    A degenerate face (no normal) makes the answer False, as does a mesh too large
    to check within `BEHIND_CHECK_LIMIT`.
    """
    if len(faces) == 0 or len(faces) * len(vertices) > BEHIND_CHECK_LIMIT:
        return False
    v = np.asarray(vertices, np.float64)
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
