// One analytic primitive's intersection test, robust or the tutorial's, by
// overload on its type: what the kind loops (scene.cpp) and the Shape objects of
// virtual dispatch (shape.cpp) both call.
#pragma once

#include "scene.h"
#include "tutorial.h"

namespace tracer {

// The choice is a template argument, made once per ray, so the robust tests
// inline into the loops that call them.
template <bool kTutorial>
inline bool hit(const Sphere &p, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::sphere(ray, p.center, p.radius, range, t)
                     : p.intersect(ray, range, t);
}

template <bool kTutorial>
inline bool hit(const Plane &p, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::plane(ray, p.n, p.d, range, t) : p.intersect(ray, range, t);
}

template <bool kTutorial>
inline bool hit(const InfiniteCylinder &c, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::cylinder(ray, c.center, c.radius, c.axis, range, t)
                     : c.intersect(ray, range, t);
}

// Finite cylinders have no tutorial version, and their hits a part (side or cap).
template <bool kTutorial>
inline bool hit(const FiniteCylinder &c, const Ray &ray, Interval range, double &t) {
    return c.intersect(ray, range, t);
}

template <bool kTutorial, typename Prim>
inline bool hit_part(const Prim &p, const Ray &ray, Interval range, double &t, int &part) {
    part = 0;
    return hit<kTutorial>(p, ray, range, t);
}

template <bool kTutorial>
inline bool hit_part(const FiniteCylinder &c, const Ray &ray, Interval range, double &t,
                     int &part) {
    return c.intersect_part(ray, range, t, part);
}

}  // namespace tracer
