// Rays along the edges of direction-grid cells, where a grid's lists are tightest.
#pragma once

#include <algorithm>

#include "direction_grid.h"
#include "random.h"

namespace tracer::testing {

// An edge of a direction grid's cell, at u = -1 + 2 b / n in the coordinates of
// a random cube face: a direction on it, the normal of its plane through the
// apex, and the coordinate axis lying in that plane with its direction there.
struct CellEdge {
    Vec3 along, across, in_plane;
    int axis;
};
inline CellEdge cell_edge(Random &random) {
    const int n = DirectionGrid::kCells;
    const int face = int(6 * random.next()) % 6, a = face / 2;
    const int b = int((n + 1) * random.next()) % (n + 1);
    const double s = face % 2 ? -1.0 : 1.0, ub = -1.0 + 2.0 * b / n, v = 2.0 * random.next() - 1.0;
    return {
        normalize(axis_vector(a, s) + axis_vector((a + 1) % 3, ub) + axis_vector((a + 2) % 3, v)),
        normalize(axis_vector((a + 1) % 3, 1.0) - axis_vector(a, s * ub)),
        normalize(axis_vector(a, s) + axis_vector((a + 1) % 3, ub)), (a + 2) % 3};
}

// Whether a grid's list of `count` ids holds `id`.
inline bool lists(const int32_t *ids, int count, int id) {
    return std::find(ids, ids + count, id) != ids + count;
}

}  // namespace tracer::testing
