// Cylinders: infinite along a coordinate axis (the tutorial's), and finite
// between two points, open or capped. Outward normals.
#pragma once

#include "bounding_sphere.h"
#include "quadratic.h"
#include "ray.h"

namespace tracer {

// Nearest t in `range` where a ray, given by its components across the axis
// (origin relative to the axis fo, direction fd), meets a circle of `radius`.
// Returns both roots, for callers that clip along the axis; roots that cannot lie
// in `range` may be skipped (false).
inline bool intersect_circle_2d(double fo0, double fo1, double fd0, double fd1, double radius,
                                Interval range, double &t0, double &t1) {
    double a = fd0 * fd0 + fd1 * fd1;
    // A ray parallel to the axis has a = 0: it never crosses the side (no 0/0).
    if (a == 0.0) return false;
    double b = fo0 * fd0 + fo1 * fd1;
    double c = fo0 * fo0 + fo1 * fo1 - radius * radius;
    // From outside (c > 0) moving away (b > 0) both roots are negative: no range
    // starting at t >= 0 holds them.
    if (c > 0.0 && b > 0.0 && range.lo >= 0.0) return false;
    // Closest approach across the axis, as for the sphere.
    double l0 = fo0 - fd0 * (b / a), l1 = fo1 - fd1 * (b / a);
    double l = std::sqrt(l0 * l0 + l1 * l1);
    double disc = a * (radius - l) * (radius + l);
    return solve_quadratic(a, b, c, disc, t0, t1);
}

struct InfiniteCylinder {
    Vec3 center;  // the coordinate along the axis is ignored
    double radius;
    int axis;  // 0 = x, 1 = y, 2 = z

    int u() const { return (axis + 1) % 3; }
    int v() const { return (axis + 2) % 3; }

    bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        double t0, t1;
        if (!intersect_circle_2d(ray.o[u()] - center[u()], ray.o[v()] - center[v()], ray.d[u()],
                                 ray.d[v()], radius, range, t0, t1))
            return false;
        if (range.contains(t0)) return t_hit = t0, true;
        if (range.contains(t1)) return t_hit = t1, true;
        return false;
    }

    Vec3 across(Vec3 p) const {
        Vec3 r = p - center;
        if (axis == 0) r.x = 0;
        if (axis == 1) r.y = 0;
        if (axis == 2) r.z = 0;
        return r;
    }

    Vec3 normal(Vec3 p) const { return across(p) / radius; }

    Vec3 project(Vec3 p) const {
        Vec3 r = across(p);
        double len = length(r);
        return len > 0 ? p + r * (radius / len - 1.0) : p;
    }
};

struct FiniteCylinder {
    Vec3 p0;        // centre of the first end
    Vec3 axis;      // unit vector from p0 to p1
    Vec3 e1, e2;    // unit vectors across the axis; (e1, e2, axis) is orthonormal
    double height;  // |p1 - p0|
    double radius;
    bool caps;
    BoundingSphere bound;  // centre mid-axis, radius sqrt(radius^2 + height^2 / 4)

    // The cylinder of `radius` from p0 to p1 (distinct points), with its frame and bound.
    static FiniteCylinder between(Vec3 p0, Vec3 p1, double radius, bool caps) {
        FiniteCylinder c;
        c.p0 = p0;
        c.height = length(p1 - p0);
        c.axis = (p1 - p0) / c.height;
        // Any unit vector across the axis, from the coordinate axis least aligned with it.
        Vec3 helper = std::fabs(c.axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        c.e1 = normalize(cross(helper, c.axis));
        c.e2 = cross(c.axis, c.e1);
        c.radius = radius;
        c.caps = caps;
        c.bound = {p0 + c.axis * (0.5 * c.height),
                   std::sqrt(radius * radius + 0.25 * c.height * c.height)};
        return c;
    }

    // Which part a hit is on: the side, the cap at p0, the cap at p1.
    enum Part { kSide = 0, kCap0 = 1, kCap1 = 2 };

    bool intersect(const Ray &ray, Interval range, double &t_hit) const {
        int part;
        return intersect_part(ray, range, t_hit, part);
    }

    TRACER_INLINE bool intersect_part(const Ray &ray, Interval range, double &t_hit,
                                      int &part) const {
        // Step 0: rays passing clearly beside the bounding sphere miss, with no
        // frame change and no division by the axis components.
        if (bound.clearly_missed_by(ray, range)) return false;
        // Step 1: the ray in the cylinder's frame.
        Vec3 o = ray.o - p0;
        double ou = dot(o, e1), ov = dot(o, e2), ow = dot(o, axis);
        double du = dot(ray.d, e1), dv = dot(ray.d, e2), dw = dot(ray.d, axis);
        bool found = false;
        // Step 2: the side, clipped to 0 <= w <= height.
        double t0, t1;
        if (intersect_circle_2d(ou, ov, du, dv, radius, range, t0, t1)) {
            for (double t : {t0, t1}) {
                double w = ow + t * dw;
                if (range.contains(t) && w >= 0.0 && w <= height) {
                    t_hit = t, part = kSide, found = true;
                    range.hi = t;
                    break;
                }
            }
        }
        // Step 3: the caps, discs of `radius` at w = 0 and w = height.
        if (caps && dw != 0.0) {
            for (int end = 0; end < 2; ++end) {
                double t = ((end ? height : 0.0) - ow) / dw;
                double pu = ou + t * du, pv = ov + t * dv;
                if (range.contains(t) && pu * pu + pv * pv <= radius * radius) {
                    t_hit = t, part = end ? kCap1 : kCap0, found = true;
                    range.hi = t;
                }
            }
        }
        return found;
    }

    Vec3 normal(Vec3 p, int part) const {
        if (part == kCap0) return -axis;
        if (part == kCap1) return axis;
        Vec3 r = p - p0;
        return (r - axis * dot(r, axis)) / radius;
    }

    Vec3 project(Vec3 p, int part) const {
        Vec3 r = p - p0;
        double w = dot(r, axis);
        if (part == kCap0) return p - axis * w;
        if (part == kCap1) return p - axis * (w - height);
        Vec3 across = r - axis * w;
        double len = length(across);
        return len > 0 ? p + across * (radius / len - 1.0) : p;
    }
};

}  // namespace tracer
