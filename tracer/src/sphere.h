// Sphere: |x - center| = radius; outward normal.
#pragma once

#include "quadratic.h"
#include "ray.h"

namespace tracer {

// (1 + 1e-6)^2: l^2 beyond r^2 times this is a miss whatever the rounding of l.
constexpr double kMissMargin = 1.000002;

struct Sphere {
    Vec3 center;
    double radius;
    double inv_radius;  // 1 / radius, the factor normal() scales by

    static Sphere at(Vec3 center, double radius) { return {center, radius, 1.0 / radius}; }

    // Nearest t in `range` where the ray meets the sphere.
    TRACER_INLINE bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        // Step 1: quadratic a t^2 + 2 b t + c with f the origin relative to the centre.
        Vec3 f = ray.o - center;
        double a = dot(ray.d, ray.d);
        double b = dot(f, ray.d);
        double c = dot(f, f) - radius * radius;
        // Step 2: a cheap rejection. From outside (c > 0) moving away (b > 0) both
        // roots are negative: no range starting at t >= 0 holds them.
        if (c > 0.0 && b > 0.0 && range.lo >= 0.0) return false;
        // Step 3: discriminant from the ray's closest approach l (Hearn and Baker),
        // which keeps its precision for far and tiny spheres where b^2 - a c does not.
        Vec3 g = f - ray.d * (b / a);
        double l2 = dot(g, g);
        // Passing clearly outside (l > r by a margin that rounding cannot bridge)
        // is a miss before any square root: the disc below would be negative.
        if (l2 > radius * radius * kMissMargin) return false;
        double l = std::sqrt(l2);
        double disc = a * (radius - l) * (radius + l);
        double t0, t1;
        if (!solve_quadratic(a, b, c, disc, t0, t1)) return false;
        // Step 4: the nearer root in range, else the farther (origin inside).
        if (range.contains(t0)) return t_hit = t0, true;
        if (range.contains(t1)) return t_hit = t1, true;
        return false;
    }

    Vec3 normal(Vec3 p) const { return (p - center) * inv_radius; }

    // Moves a computed hit point onto the surface along the radius.
    Vec3 project(Vec3 p) const {
        Vec3 r = p - center;
        double len = length(r);
        return len > 0 ? center + r * (radius / len) : p;
    }
};

}  // namespace tracer
