// Bounding spheres (a shape's, a BVH's) reject only rays the shapes miss.
#include <cmath>

#include "check.h"
#include "cylinder.h"
#include "random.h"
#include "sphere.h"
#include "triangle.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

// A bounding sphere rejects only rays that the shape's own test misses: rays
// grazing a sphere of the same size and a finite cylinder inside it, from origins
// up to 1e6 away. Returns the number of rejected rays that the shape's test hits.
int bound_violations() {
    Random random{7};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    for (int i = 0; i < 200000; ++i) {
        const double scale = std::pow(10.0, 6.0 * next()),
                     radius = std::pow(10.0, 3.0 * next() - 2.0);
        const Vec3 centre = unit() * (scale * next());
        // A ray passing the centre at radius (1 + gap), gap from 1e-16 to 1e-3.
        Vec3 d = unit(), across = normalize(cross(d, unit()));
        const double gap = std::pow(10.0, -16.0 + 13.0 * next());
        Vec3 o = centre + across * (radius * (1.0 + gap)) - d * (scale * next() + radius);
        Ray ray{o, d * (0.5 + next())};
        Interval range{0.0, next() < 0.5 ? kInfinity : 2.0 * scale * next()};
        double t;
        const BoundingSphere bound{centre, radius};
        if (bound.clearly_missed_by(ray, range) &&
            Sphere::at(centre, radius).intersect(ray, range, t))
            ++bad;
        const Vec3 axis = unit();
        const FiniteCylinder c = FiniteCylinder::between(
            centre - axis * (0.6 * radius), centre + axis * (0.6 * radius), 0.8 * radius, true);
        FiniteCylinder unbounded = c;
        unbounded.bound.radius = kInfinity;
        int part;
        bool culled = !c.intersect_part(ray, range, t, part);
        if (culled && unbounded.intersect_part(ray, range, t, part)) ++bad;
    }
    return bad;
}

// The BVH's bounding sphere (Bvh::bound) holds every triangle: rays grazing each
// mesh's triangles just inside their corners, the corners that lie farthest out,
// are never rejected where the triangle's own test hits. Meshes of random
// triangles between random points at radii 0.5 to 1 of a random scale, at up to
// 1e6 from the origin. Returns the number of rejected rays that a triangle hits.
int mesh_bound_violations() {
    Random random{13};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    for (int m = 0; m < 200; ++m) {
        const double scale = std::pow(10.0, 4.0 * next() - 2.0);
        const Vec3 centre = unit() * (std::pow(10.0, 6.0 * next()) * next());
        TriangleSet tris = random_mesh(random, centre, scale, 24, 16);
        Bvh bvh;
        bvh.build(tris);
        const BoundingSphere &bound = bvh.bound();
        for (size_t tri = 0; tri < tris.size(); ++tri)
            for (int corner = 0; corner < 3; ++corner) {
                // A point just inside the corner, towards the triangle's centroid,
                // and a ray through it across the sphere's radius there.
                const Vec3 v = tris.vertex(tri, corner);
                const Vec3 centroid =
                    (tris.vertex(tri, 0) + tris.vertex(tri, 1) + tris.vertex(tri, 2)) * (1.0 / 3.0);
                const Vec3 q = v + (centroid - v) * std::pow(10.0, -15.0 + 9.0 * next());
                const Vec3 d = normalize(cross(q - bound.center, unit()));
                const Ray ray{q - d * (scale * (1.0 + 4.0 * next())), d};
                const Interval range{0.0, kInfinity};
                double t;
                if (bound.clearly_missed_by(ray, range) &&
                    intersect_watertight(ray, ShearedRay(ray), tris.vertex(tri, 0),
                                         tris.vertex(tri, 1), tris.vertex(tri, 2), range, t))
                    ++bad;
            }
    }
    return bad;
}

}  // namespace

TEST(bounding_sphere_rejects_only_misses) {
    const int bad = bound_violations();
    CHECK(bad == 0, "%d rejected rays hit the shape", bad);
}

TEST(bvh_bound_holds_every_triangle) {
    const int bad = mesh_bound_violations();
    CHECK(bad == 0, "%d rejected rays hit a triangle", bad);
}
