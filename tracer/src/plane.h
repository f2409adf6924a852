// Plane: n . x + d = 0 with unit n (normalised by the loader); front where n.x + d > 0.
#pragma once

#include "ray.h"

namespace tracer {

struct Plane {
    Vec3 n;    // unit normal
    double d;  // offset: n . x + d = 0

    bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        double denom = dot(n, ray.d);
        // A ray parallel to the plane never meets it (also when it lies in it):
        // no division by zero, no NaN.
        if (denom == 0.0) return false;
        double t = -(dot(n, ray.o) + d) / denom;
        if (!range.contains(t)) return false;
        t_hit = t;
        return true;
    }

    Vec3 normal(Vec3) const { return n; }

    Vec3 project(Vec3 p) const { return p - n * (dot(n, p) + d); }
};

}  // namespace tracer
