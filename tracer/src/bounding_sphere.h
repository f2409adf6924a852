#pragma once

#include <algorithm>

#include "ray.h"

namespace tracer {

// A sphere around a shape, for rejecting rays before the shape's own test. It
// rejects only rays that stay beyond twice its radius (or start beyond that and
// move away): the factor 2 leaves room for any rounding of the shape's test, so
// a rejected ray is one the test would have missed too, and images do not change.
// (That holds while the rounding of the distances, about 1e-16 of the ray's
// distance from the centre, stays below the radius: any shape wider than 1e-9
// inside the scene's 1e6 bound.)
struct BoundingSphere {
    Vec3 center;
    double radius2 = 0.0;  // radius squared

    bool clearly_missed_by(const Ray &ray, Interval range) const {
        const double bound2 = 4.0 * radius2;
        // The point of the segment nearest the centre: the foot of the perpendicular,
        // clamped to the range (so a shadow ray ending before the sphere misses it).
        Vec3 f = ray.o - center;
        double t = std::clamp(-dot(f, ray.d) / dot(ray.d, ray.d), range.lo, range.hi);
        if (!(t < kInfinity)) return false;  // a ray moving towards it, with no end
        Vec3 g = f + ray.d * t;
        return dot(g, g) > bound2;
    }
};

}  // namespace tracer
