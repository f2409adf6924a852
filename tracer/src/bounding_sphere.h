#pragma once

#include <algorithm>
#include <cmath>

#include "ray.h"

namespace tracer {

// A sphere around a shape, for rejecting rays before the shape's own test. It
// rejects only segments that pass the sphere by more than a slack that rounding
// cannot bridge, so a rejected ray is one the shape's double-precision test
// would have missed too, and images do not change.
struct BoundingSphere {
    // The slack, relative to the radius plus the ray origin's distance from the
    // centre. The shape's test and this one round at about 1e-16 of those
    // distances (a few ulps, a handful of operations); 1e-9 is seven orders of
    // magnitude above that. Measured (tests/cpp/core_smoke.cpp, 200k grazing rays
    // from up to 1e6 away): no slack rejects 76 rays a sphere's test hits, 1e-14 none.
    static constexpr double kSlack = 1e-9;

    Vec3 center;
    double radius = 0.0;

    bool clearly_missed_by(const Ray &ray, Interval range) const {
        // The point of the segment nearest the centre: the foot of the perpendicular,
        // clamped to the range (so a shadow ray ending before the sphere misses it).
        Vec3 f = ray.o - center;
        double t = std::clamp(-dot(f, ray.d) / dot(ray.d, ray.d), range.lo, range.hi);
        if (!(t < kInfinity)) return false;  // a ray moving towards it, with no end
        Vec3 g = f + ray.d * t;
        // |f| from above by its 1-norm, which spares a square root.
        double reach = std::fabs(f.x) + std::fabs(f.y) + std::fabs(f.z);
        double bound = radius + kSlack * (radius + reach);
        return dot(g, g) > bound * bound;
    }
};

}  // namespace tracer
