// The scene most C++ tests render: every primitive kind, a mesh in a BVH, two
// coloured lights, a mirror; and a helper that renders it to a float image.
#pragma once

#include <cmath>
#include <vector>

#include "render.h"

namespace tracer::testing {

inline void add_icosahedron(Scene &s, Vec3 c, double r, int group) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    int base = int(s.triangles.vertices.size());
    for (auto &p : v) s.triangles.vertices.push_back(c + normalize({p[0], p[1], p[2]}) * r);
    for (auto &tri : f) {
        for (int k = 0; k < 3; ++k) s.triangles.indices.push_back(base + tri[k]);
        s.triangles.group.push_back(group);
    }
}

inline Scene make_scene(Numerics numerics) {
    Scene s;
    s.spheres.push_back(Sphere::at({0, 1, 0}, 1.0));
    s.info[kSphere].push_back({1, 0});
    s.planes.push_back(Plane::from_coefficients({0, 2, 0}, 0.0));
    s.info[kPlane].push_back({0, 1});
    s.infinite_cylinders.push_back({{3, 0, 3}, 0.4, 1});
    s.info[kCylinderInfinite].push_back({0, 2});
    s.finite_cylinders.push_back(FiniteCylinder::between({-2, 0, -1}, {-2, 1.5, -1}, 0.4, true));
    s.info[kCylinderFinite].push_back({0, 3});
    s.triangles.groups.push_back({0, 4, kMesh});
    add_icosahedron(s, {2, 0.7, -1}, 0.7, 0);
    s.bvh.build(s.triangles);
    s.materials.push_back({{0.7, 0.7, 0.7}, 0.2, {1, 1, 1}, false});
    s.materials.push_back({{0, 0, 0}, 1.0, {0.9, 0.8, 0.5}, true});
    s.lights.push_back({{-4, 6, -4}, {100, 90, 80}});
    s.lights.push_back({{4, 4, -2}, {40, 50, 60}});
    s.camera = Camera::look_at({0, 2.5, -8}, {0, 0.8, 0}, {0, 1, 0}, 50, 48, 36);
    s.settings.spp = 4;
    s.settings.max_depth = 5;
    s.settings.background = {0.1, 0.1, 0.2};
    s.numerics = numerics;
    if (numerics.tutorial_intersect) s.triangle_test = TriangleTest::kTutorial;
    return s;
}

// Renders `s` with `threads` workers into `image`; false when a value is not finite.
inline bool render(const Scene &s, int threads, std::vector<float> &image) {
    RenderJob job(s, threads);
    job.start();
    while (!job.wait(0.01)) {
    }
    const RenderOutput out = job.take_output();
    image.assign(out.image.data(), out.image.data() + out.image.size());
    for (float x : image)
        if (!std::isfinite(x)) return false;
    return true;
}

}  // namespace tracer::testing
