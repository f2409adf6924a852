// Direction grids (direction_grid.h): they list every primitive a ray of a cell can hit.
#include <cmath>

#include "cell_edge.h"
#include "check.h"
#include "offset.h"
#include "scene_fixture.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

// Direction grids (direction_grid.h) must list every primitive a ray of the cell
// can hit. Around each of 100 apexes, 64 spheres are set tangent to a cell edge's
// plane (or a face edge's) on one side or the other, within 1e-16..1e-9 of their
// radius, and as many infinite cylinders along the axis that lies in that plane,
// and rays from the apex (camera rays) and segments ending there (shadow rays)
// graze them at the tangent point, passing to either side by 1e-16..1e-10 of
// their length. Returns the number of rays that hit a primitive their cell leaves out.
int grid_violations() {
    Random random{11};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    auto misses = [&](const Candidates &c, int j, const Sphere &s, const InfiniteCylinder &cyl,
                      const Ray &ray, Interval range) {
        double t;
        return int(!lists(c.spheres(), c.sphere_count(), j) && s.intersect(ray, range, t)) +
               int(!lists(c.infinite(), c.infinite_count(), j) && cyl.intersect(ray, range, t));
    };
    const int n = DirectionGrid::kCells, spheres = 64;  // per apex
    int bad = 0;
    for (int k = 0; k < 100; ++k) {
        const Vec3 apex = unit() * std::pow(10.0, 4.0 * next() - 1.0);
        std::vector<BoundingSphere> bounds;
        std::vector<InfiniteCylinder> axes;
        std::vector<Vec3> along(spheres), across(spheres);
        for (int j = 0; j < spheres; ++j) {
            // Step 1: an edge of a cell, a direction on it and its plane's normal.
            const CellEdge edge = cell_edge(random);
            along[j] = edge.along, across[j] = edge.across;
            // Step 2: a sphere tangent to that plane, on either side.
            const double far = std::pow(10.0, 3.0 * next() - 1.0);
            const double radius = far * std::pow(10.0, -3.0 * next() - 0.3);
            const double side = next() < 0.5 ? -1.0 : 1.0;
            const double gap = std::pow(10.0, -16.0 + 7.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
            bounds.push_back(
                {apex + along[j] * far + across[j] * (side * radius * (1.0 + gap)), radius});
            // The axis (a + 2) lies in the edge's plane: across it the plane is a
            // line, and the cylinder's disc touches it as the sphere does.
            const Vec3 in_plane = edge.in_plane;
            axes.push_back({apex + in_plane * far + across[j] * (side * radius * (1.0 + gap)),
                            radius, edge.axis});
        }
        const GridBounds all{bounds, {}, axes, {}};
        const DirectionGrid from(apex, all, false);
        const DirectionGrid to(apex, all, true);
        for (int j = 0; j < spheres; ++j) {
            const Sphere sphere = Sphere::at(bounds[j].center, bounds[j].radius);
            const InfiniteCylinder &cylinder = axes[j];
            const double far = length(bounds[j].center - apex);
            for (int r = 0; r < 10; ++r) {
                // Step 3: a ray along the edge, nudged to either side.
                const double nudge =
                    std::pow(10.0, -16.0 + 6.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
                const Vec3 d = (along[j] + across[j] * nudge) * (0.5 + next());
                Candidates only;
                if (from.candidates(d, only))
                    bad += misses(only, j, sphere, cylinder, {apex, d}, {0.0, kInfinity});
                // Step 4: a shadow segment from beyond the sphere, ending at the apex.
                const Vec3 o = apex + d * (far * (2.0 + 8.0 * next()) / length(d));
                const Ray shadow{o, apex - o};
                if (to.candidates(-shadow.d, only))
                    bad += misses(only, j, sphere, cylinder, shadow, {0.0, kShadowSegmentEnd});
            }
        }
    }
    return bad;
}

}  // namespace

TEST(direction_grids_list_every_hit) {
    const int bad = grid_violations();
    CHECK(bad == 0, "%d rays hit a primitive their cell leaves out", bad);
}

TEST(direction_grids_keep_the_image) {
    Scene s = make_scene({});
    std::vector<float> all, listed;
    CHECK(render(s, 2, all), "non-finite image");
    s.settings.direction_grids = true;
    s.build_direction_grids();
    CHECK(!s.camera_grid.empty(), "no camera grid built");
    CHECK(render(s, 2, listed), "non-finite image with grids");
    CHECK(all == listed, "direction grids change the image");
}

// A far-end grid (shadow rays ending at a light) vouches only for rays whose rounded
// end stays within half the cull margin of the apex: no longer than
// 0.5 kSlack nearest / kEndRounding, `nearest` the distance from the apex to the
// nearest bound's far side. Here the sphere's far side is 2 from the apex, so the
// span is about 5.2e6, though the sphere's centre is 1001 from the origin.
TEST(far_end_grids_refuse_rays_past_their_span) {
    const Vec3 apex{1000, 0, 0};
    const GridBounds bounds{{{{1001, 0, 0}, 1.0}}, {}, {}, {}};
    const DirectionGrid to(apex, bounds, true);
    const double span = 0.5 * BoundingSphere::kSlack * 2.0 / DirectionGrid::kEndRounding;
    const Vec3 d = normalize(Vec3{1, 0.2, 0.1});
    Candidates c;
    CHECK(to.candidates(d * (0.9 * span), c), "a ray within the span is refused");
    CHECK(!to.candidates(d * (1.1 * span), c), "a ray past the span is vouched for");
    const DirectionGrid from(apex, bounds, false);  // rays from the apex: any length
    CHECK(from.candidates(d * (1e3 * span), c), "a camera grid refuses a long ray");
}
