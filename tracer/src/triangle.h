// Triangle by Moller and Trumbore (1997), one-sided by its normal but never culled.
#pragma once

#include <cmath>

#include "ray.h"

namespace tracer {

struct Triangle {
    Vec3 v0, e1, e2;  // first vertex and the edges v1 - v0, v2 - v0
    Vec3 n;           // unit (v1 - v0) x (v2 - v0): the tutorial's (V1 - V2) x (V1 - V3)

    bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        // Step 1: determinant; zero when the ray is parallel to the triangle's plane.
        Vec3 p = cross(ray.d, e2);
        double det = dot(e1, p);
        if (det == 0.0) return false;
        double inv_det = 1.0 / det;
        // Step 2: barycentric u, v, rejected outside the triangle.
        Vec3 s = ray.o - v0;
        double u = dot(s, p) * inv_det;
        if (u < 0.0 || u > 1.0) return false;
        Vec3 q = cross(s, e1);
        double v = dot(ray.d, q) * inv_det;
        if (v < 0.0 || u + v > 1.0) return false;
        // Step 3: distance; negative t is behind the origin (the tutorial's warning).
        double t = dot(e2, q) * inv_det;
        if (!range.contains(t)) return false;
        t_hit = t;
        return true;
    }

    Vec3 normal(Vec3) const { return n; }

    // Moves a point onto the triangle's plane.
    Vec3 project(Vec3 p) const { return p - n * dot(n, p - v0); }
};

}  // namespace tracer
