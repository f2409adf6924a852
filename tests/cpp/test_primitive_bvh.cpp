// The kinds' BVHs (primitive_bvh.h) find what the kinds' loops find: the same
// nearest hit (primitive, part and t) and the same any-hit answer, for rays
// grazing spheres and finite cylinders at gaps from 1e-16 to 1e-3 of their size,
// in crowds placed up to 1e6 from the origin.
#include <cmath>

#include "check.h"
#include "random.h"
#include "scene.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

// A crowd of `n` spheres and `n` finite cylinders of sizes 1e-2 to 10 within
// `spread` of `centre`; every fifth sphere has a twin at the same place.
Scene crowd(Random &random, Vec3 centre, double spread, int n) {
    Scene s;
    auto next = [&] { return random.next(); };
    for (int i = 0; i < n; ++i) {
        const double r = spread * std::pow(10.0, -2.0 - 2.0 * next());
        const Vec3 c = centre + random.unit() * (spread * next());
        s.spheres.push_back(Sphere::at(c, r));
        if (i % 5 == 0) s.spheres.push_back(Sphere::at(c, r));
        const Vec3 p0 = centre + random.unit() * (spread * next());
        s.finite_cylinders.push_back(
            FiniteCylinder::between(p0, p0 + random.unit() * (2 * r + spread * 0.05 * next()),
                                    r * (0.2 + next()), i % 2 == 0));
    }
    s.camera.position = centre - Vec3{0, 0, 3 * spread};
    return s;
}

// Rays that graze a random primitive of the crowd, from up to 3 spreads away.
Ray grazing_ray(Random &random, const Scene &s, double spread) {
    auto next = [&] { return random.next(); };
    const double gap = std::pow(10.0, -16.0 + 13.0 * next());
    Vec3 target, d = random.unit();
    double r;
    if (next() < 0.5) {
        const Sphere &p = s.spheres[size_t(next() * double(s.spheres.size()))];
        target = p.center, r = p.radius;
    } else {
        const FiniteCylinder &c =
            s.finite_cylinders[size_t(next() * double(s.finite_cylinders.size()))];
        // Past a cap's rim or the side's edge, at one end or the other.
        target = c.p0 + c.axis * (next() < 0.5 ? 0.0 : c.height), r = c.radius;
        if (next() < 0.5) d = normalize(cross(c.axis, random.unit()));
    }
    const Vec3 across = normalize(cross(d, random.unit()));
    return {target + across * (r * (1.0 + gap)) - d * (spread * 3.0 * next() + r),
            d * (0.5 + next())};
}

// Mismatches between the loops and the BVHs over `rays` grazing rays.
int mismatches(uint64_t seed, double place, int rays) {
    Random random{seed};
    const double spread = std::pow(10.0, -1.0 + 3.0 * random.next());
    Scene loops = crowd(random, random.unit() * place, spread, 120);
    Scene bvhs = loops;
    bvhs.settings.primitive_bvh_min = 1;
    bvhs.build_primitive_bvhs();
    CHECK(bvhs.sphere_bvh.built() && bvhs.cylinder_bvh.built(), "the BVHs were not built");
    int bad = 0;
    for (int i = 0; i < rays; ++i) {
        const Ray ray = grazing_ray(random, loops, spread);
        const Interval range{0.0, random.next() < 0.5 ? kInfinity : 4.0 * spread * random.next()};
        double ta = 0, tb = 0;
        PrimRef a, b;
        const bool hit_a = loops.intersect(ray, range, ta, a),
                   hit_b = bvhs.intersect(ray, range, tb, b);
        if (hit_a != hit_b || (hit_a && (!(a.is(b.kind, b.index)) || a.part != b.part || ta != tb)))
            ++bad;
        if (loops.occluded(ray, range) != bvhs.occluded(ray, range)) ++bad;
    }
    return bad;
}

}  // namespace

// Rays per crowd: the case runs under valgrind in CI too (about 50 times slower).
constexpr int kRays = 15000;

TEST(primitive_bvh_agrees_with_the_loops_on_grazing_rays) {
    for (double place : {0.0, 1e3, 1e6}) {
        const int bad = mismatches(uint64_t(place) + 11, place, kRays);
        CHECK(bad == 0, "%d of %d grazing rays differ at %g from the origin", bad, kRays, place);
    }
}

TEST(primitive_bvh_is_not_built_for_the_tutorials_tests) {
    Random random{5};
    Scene s = crowd(random, {0, 0, 0}, 1.0, 30);
    s.settings.primitive_bvh_min = 1;
    s.numerics.tutorial_intersect = true;
    s.build_primitive_bvhs();
    CHECK(!s.sphere_bvh.built() && !s.cylinder_bvh.built(), "built for the tutorial's tests");
    s.numerics.tutorial_intersect = false;
    s.settings.primitive_bvh_min = 31;
    s.build_primitive_bvhs();
    CHECK(s.sphere_bvh.built() && !s.cylinder_bvh.built(), "36 spheres and 30 cylinders, min 31");
}
