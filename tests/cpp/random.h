// Seeded random numbers, directions and triangle soups for the C++ tests.
#pragma once

#include <vector>

#include "sampler.h"
#include "scene.h"

namespace tracer::testing {

// Uniform numbers in [0, 1) and unit vectors (not uniform on the sphere: enough
// for directions in every octant), from a seed.
struct Random {
    uint64_t z;
    double next() { return to_unit(z = mix64(z)); }
    Vec3 unit() {
        Vec3 v{next() - 0.5, next() - 0.5, next() - 0.5};
        return normalize(v);
    }
};

// `faces` triangles between random ones of `vertices` points at 0.5 to 1 times
// `scale` from `centre`, alternately in a mesh group and a lone-triangle group.
inline TriangleSet random_mesh(Random &random, Vec3 centre, double scale, int vertices, int faces) {
    TriangleSet tris;
    for (int v = 0; v < vertices; ++v)
        tris.vertices.push_back(centre + random.unit() * (scale * (0.5 + 0.5 * random.next())));
    for (int f = 0; f < faces; ++f) {
        for (int c = 0; c < 3; ++c)
            tris.indices.push_back(int(vertices * random.next()) % vertices);
        tris.group.push_back(f % 2);
    }
    tris.groups = {{0, 0, kMesh}, {0, 1, kTriangle}};
    return tris;
}

}  // namespace tracer::testing
