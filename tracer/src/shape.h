// Object-oriented dispatch, kept only to measure what the tutorial says it costs:
// each primitive a heap object behind an abstract Shape with virtual intersection
// tests, the scene a list of pointers to them. Scene::intersect and
// Scene::occluded loop over this list instead of the flat per-kind arrays when
// Settings::virtual_dispatch is set (the benchmark's comparison); normals and
// projections, computed once per hit rather than once per primitive and ray,
// stay dispatched by kind. Robust numerics only, and no planted faults.
#pragma once

#include <memory>
#include <vector>

#include "scene.h"

namespace tracer {

class Shape {
  public:
    virtual ~Shape() = default;
    // Nearest hit in range, not on `skip`: t and the primitive it is on.
    virtual bool intersect(const Scene &scene, const Ray &ray, Interval range, PrimRef skip,
                           double &t, PrimRef &hit) const = 0;
    // Any hit in range, not on `skip`; triangles count none with `clear_of_triangles`.
    virtual bool occluded(const Scene &scene, const Ray &ray, Interval range, PrimRef skip,
                          bool clear_of_triangles) const = 0;
};

// One Shape per analytic primitive and one for all triangles (their BVH), in the
// order of the kind loops, so both dispatches visit primitives in the same order
// and give the same image.
std::vector<std::shared_ptr<const Shape>> make_shapes(const Scene &scene);

// Scene::intersect and Scene::occluded through scene.shapes, one virtual call per
// primitive, kept out of them so the kind loops' code stays as if it were absent.
TRACER_NOINLINE bool intersect_shapes(const Scene &scene, const Ray &ray, Interval range,
                                      double &t_hit, PrimRef &hit, PrimRef skip);
TRACER_NOINLINE bool occluded_shapes(const Scene &scene, const Ray &ray, Interval range,
                                     PrimRef skip, bool clear_of_triangles);

}  // namespace tracer
