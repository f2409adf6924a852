// Spawning shadow and reflected rays from a hit, by the scene's offset policy.
#pragma once

#include <cmath>

#include "offset.h"
#include "scene.h"

namespace tracer {

// The fixed epsilon of Offset::kEpsilon, in scene units: a typical textbook value,
// which the hard-case suite shows failing once coordinates reach 1e3..1e4.
constexpr double kTutorialEpsilon = 1e-4;

// A spawned ray, the part of it that counts, the primitive it must ignore and,
// for a shadow segment, whether no triangle can block it (Scene::triangles_behind).
struct Spawned {
    Ray ray;
    Interval range;
    PrimRef skip;
    bool clear_of_triangles = false;
};

// The shading point of a hit at parameter t: on the surface in robust mode.
inline Vec3 hit_point(const Scene &scene, PrimRef hit, const Ray &ray, double t) {
    Vec3 p = ray.at(t);
    return scene.numerics.offset == Offset::kRobust ? scene.project(hit, p) : p;
}

// A ray leaving p (on `hit`, normal n) in direction dir.
inline Spawned spawn_towards(const Scene &scene, PrimRef hit, Vec3 p, Vec3 n, Vec3 dir) {
    switch (scene.numerics.offset) {
        case Offset::kEpsilon:
            return {{p, dir}, {kTutorialEpsilon / length(dir), kInfinity}, {}};
        case Offset::kSkipSelf:
            return {{p, dir}, {0.0, kInfinity}, hit};
        default:
            return {{offset_origin(p, n, dir), dir}, {0.0, kInfinity}, {}};
    }
}

// The open shadow segment from p (on `hit`, normal n) to `target`; t runs 0..1.
inline Spawned spawn_segment(const Scene &scene, PrimRef hit, Vec3 p, Vec3 n, Vec3 target) {
    Vec3 d = target - p;
    switch (scene.numerics.offset) {
        case Offset::kEpsilon:
            return {{p, d}, {kTutorialEpsilon / length(d), 1.0}, {}};
        case Offset::kSkipSelf:
            return {{p, d}, {0.0, 1.0}, hit};
        default: {
            Vec3 o = offset_origin(p, n, d);
            bool clear = scene.triangles_behind(hit, n) && dot(n, d) > 0.0;
            return {{o, target - o}, {0.0, kShadowSegmentEnd}, {}, clear};
        }
    }
}

}  // namespace tracer
