// Mirror grids (mirror_grid.h): they list every sphere a reflected camera ray can hit.
#include <cmath>

#include "cell_edge.h"
#include "check.h"
#include "mirror_grid.h"
#include "offset.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

// A mirror grid (mirror_grid.h) must list every sphere a reflected camera ray can
// hit. Around each of 200 random planes, through points up to 3e3 from the
// origin (where the spawn offset, relative to the hit point, outgrows a grid's
// own slack), and cameras in front of them, 32 spheres are set in front of the
// plane tangent to a cell edge's plane through the camera's image, within
// 1e-16..1e-3 of their radius on either side (within and past the grid's own
// margins and its reach); lines from the image along the
// edge, nudged by 1e-16..1e-10, are traced as the integrator traces them: the
// camera ray to where the line crosses the plane, reflected there and spawned
// off the plane, and every other one moved off that path. Returns the number of
// sphere hits the grid leaves out; `vouched` counts the unmoved rays it listed
// candidates for.
int mirror_violations(int &vouched) {
    Random random{19};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    vouched = 0;
    for (int k = 0; k < 200; ++k) {
        // Step 1: the plane, the camera and its image.
        const Vec3 n = unit(), base = unit() * std::pow(10.0, 3.5 * next());
        const double scale = 0.5 + next();
        const Plane plane = Plane::from_coefficients(n * scale, -dot(n, base) * scale);
        const Vec3 camera = base + n * (0.5 + 5.0 * next()) + cross(n, unit()) * (4.0 * next());
        const Vec3 image = camera - plane.n * (2.0 * (dot(plane.n, camera) + plane.d));
        auto height = [&](Vec3 x) { return dot(plane.n, x) + plane.d; };
        // Step 2: spheres tangent to cell-edge planes, wholly in front of the plane.
        std::vector<BoundingSphere> spheres;
        std::vector<CellEdge> edges;
        while (spheres.size() < 32) {
            const CellEdge edge = cell_edge(random);
            const double far = 2.0 + 20.0 * next(),
                         radius = far * std::pow(10.0, -2.0 * next() - 1.0);
            const double side = next() < 0.5 ? -1.0 : 1.0;
            const double gap = std::pow(10.0, -16.0 + 13.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
            const Vec3 c = image + edge.along * far + edge.across * (side * radius * (1.0 + gap));
            if (!(height(c) > 1.5 * radius)) continue;
            spheres.push_back({c, radius}), edges.push_back(edge);
        }
        const MirrorGrid grid(plane, camera, GridBounds{spheres, {}, {}, {}});
        for (int j = 0; j < 32; ++j)
            for (int r = 0; r < 8; ++r) {
                // Step 3: a line from the image along the edge, nudged to either
                // side, and where it crosses the plane.
                const double nudge =
                    std::pow(10.0, -16.0 + 6.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
                const Vec3 g = edges[j].along + edges[j].across * nudge;
                const double s = -height(image) / dot(plane.n, g);
                if (!(s > 0.0)) continue;
                // Step 4: the camera ray to that point, reflected and spawned.
                const Vec3 cross_at = image + g * s;
                const Vec3 dir = normalize(cross_at - camera);
                const Vec3 p = plane.project(camera + dir * length(cross_at - camera));
                const Vec3 out = dir - plane.n * (2.0 * dot(dir, plane.n));
                // Every other ray is moved off that path by 1e-6..1e-2, as a deeper
                // bounce would be: the grid must refuse it or still list the sphere.
                const bool moved = r % 2 == 1;
                const Vec3 shift = moved ? unit() * std::pow(10.0, -6.0 + 4.0 * next()) : Vec3{};
                const Ray ray{offset_origin(p, plane.n, out) + shift, out};
                Candidates only;
                if (!grid.candidates(ray, only)) continue;
                vouched += !moved;
                double t;
                if (!lists(only.spheres(), only.sphere_count(), j) &&
                    Sphere::at(spheres[j].center, spheres[j].radius)
                        .intersect(ray, {0.0, kInfinity}, t))
                    ++bad;
            }
    }
    return bad;
}

}  // namespace

TEST(mirror_grids_list_every_hit) {
    int vouched = 0;
    const int bad = mirror_violations(vouched);
    CHECK(bad == 0, "%d sphere hits left out", bad);
    // Enough rays must reach the grid's lists for the test to mean anything.
    CHECK(vouched >= 20000, "the grids vouched for only %d rays", vouched);
}
