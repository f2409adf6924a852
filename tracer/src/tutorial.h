// The tutorial's algorithms, as it wrote them: single precision, the textbook
// quadratic, no guard for rays parallel to a plane or a cylinder's axis, and a
// range test that lets NaN through. Kept only so the hard-case suite can show
// where they fail beside the robust versions; never the default.
#pragma once

#include <cmath>

#include "ray.h"

namespace tracer {
namespace tutorial {

struct FVec {
    float x, y, z;
};
inline FVec f(Vec3 v) { return {float(v.x), float(v.y), float(v.z)}; }
inline float fdot(FVec a, FVec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline FVec fsub(FVec a, FVec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline FVec fcross(FVec a, FVec b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// "Discard intersections at negative t": written as t < lo, so NaN passes.
inline bool accept(float t, Interval range) { return !(t <= range.lo) && !(t >= range.hi); }

// A t^2 + B t + C = 0 by the textbook formula, nearer positive root first.
inline bool textbook_roots(float a, float b, float c, Interval range, double &t_hit) {
    float disc = b * b - 4.0f * a * c;
    if (disc < 0.0f) return false;
    float s = std::sqrt(disc);
    float t0 = (-b - s) / (2.0f * a), t1 = (-b + s) / (2.0f * a);
    if (accept(t0, range)) return t_hit = t0, true;
    if (accept(t1, range)) return t_hit = t1, true;
    return false;
}

inline bool sphere(const Ray &ray, Vec3 center, double radius, Interval range, double &t_hit) {
    FVec d = f(ray.d), oc = fsub(f(ray.o), f(center));
    float r = float(radius);
    return textbook_roots(fdot(d, d), 2.0f * fdot(oc, d), fdot(oc, oc) - r * r, range, t_hit);
}

// The tutorial's cylinder: the sphere with the axis' terms removed.
inline bool cylinder(const Ray &ray, Vec3 center, double radius, int axis, Interval range,
                     double &t_hit) {
    int u = (axis + 1) % 3, v = (axis + 2) % 3;
    float du = float(ray.d[u]), dv = float(ray.d[v]);
    float ou = float(ray.o[u] - center[u]), ov = float(ray.o[v] - center[v]);
    float r = float(radius);
    return textbook_roots(du * du + dv * dv, 2.0f * (du * ou + dv * ov), ou * ou + ov * ov - r * r,
                          range, t_hit);
}

inline bool plane(const Ray &ray, Vec3 n, double d, Interval range, double &t_hit) {
    FVec fn = f(n);
    float t = -(fdot(fn, f(ray.o)) + float(d)) / fdot(fn, f(ray.d));
    if (!accept(t, range)) return false;
    t_hit = t;
    return true;
}

// Moller and Trumbore (1997) in single precision.
inline bool triangle(const Ray &ray, Vec3 v0d, Vec3 v1d, Vec3 v2d, Interval range, double &t_hit) {
    FVec v0 = f(v0d), e1 = fsub(f(v1d), v0), e2 = fsub(f(v2d), v0), d = f(ray.d);
    FVec p = fcross(d, e2);
    float det = fdot(e1, p);
    if (det == 0.0f) return false;
    float inv = 1.0f / det;
    FVec s = fsub(f(ray.o), v0);
    float u = fdot(s, p) * inv;
    if (u < 0.0f || u > 1.0f) return false;
    FVec q = fcross(s, e1);
    float w = fdot(d, q) * inv;
    if (w < 0.0f || u + w > 1.0f) return false;
    float t = fdot(e2, q) * inv;
    if (!accept(t, range)) return false;
    t_hit = t;
    return true;
}

}  // namespace tutorial
}  // namespace tracer
