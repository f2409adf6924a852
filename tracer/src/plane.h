// Plane: A x + B y + C z + D = 0; front where A x + B y + C z + D > 0.
#pragma once

#include "ray.h"

namespace tracer {

struct Plane {
    Vec3 abc;  // (A, B, C) exactly as the scene gives it
    double D;
    Vec3 n;    // unit normal (A, B, C) / |(A, B, C)|
    double d;  // D / |(A, B, C)|

    static Plane from_coefficients(Vec3 abc, double D) {
        double len = length(abc);
        return {abc, D, abc / len, D / len};
    }

    bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        // The coefficients as given, not the normalised ones: t does not depend on
        // |(A, B, C)|, and a ray exactly parallel to the plane as written then has
        // denom exactly 0 (rounding in the normalisation would make it tiny instead).
        double denom = dot(abc, ray.d);
        // A ray parallel to the plane never meets it (also when it lies in it):
        // no division by zero, no NaN.
        if (denom == 0.0) return false;
        double t = -(dot(abc, ray.o) + D) / denom;
        if (!range.contains(t)) return false;
        t_hit = t;
        return true;
    }

    Vec3 normal(Vec3) const { return n; }

    Vec3 project(Vec3 p) const { return p - n * (dot(n, p) + d); }
};

}  // namespace tracer
