#include "scene.h"

#include "primitive_hit.h"
#include "shape.h"

namespace tracer {

namespace {

// The nearest hit in one kind's array, shrinking `range.hi` to it. The array's
// data and size are read once: the writes through `hit_ref` could otherwise
// alias them and reload them on every iteration.
template <bool kTutorial, typename Prim>
bool nearest_of(const std::vector<Prim> &prims, int kind, PrimRef skip, const Ray &ray,
                Interval &range, PrimRef &hit_ref) {
    const Prim *p = prims.data();
    const int n = int(prims.size()), skip_index = skip.index_in(kind);
    bool found = false;
    for (int i = 0; i < n; ++i) {
        double t;
        int part;
        if (i != skip_index && hit_part<kTutorial>(p[i], ray, range, t, part))
            range.hi = t, hit_ref = {kind, i, part}, found = true;
    }
    return found;
}

// Whether any primitive of one kind's array blocks the ray.
template <bool kTutorial, typename Prim>
bool any_of(const std::vector<Prim> &prims, int kind, PrimRef skip, const Ray &ray,
            Interval range) {
    const Prim *p = prims.data();
    const int n = int(prims.size()), skip_index = skip.index_in(kind);
    for (int i = 0; i < n; ++i) {
        double t;
        if (i != skip_index && hit<kTutorial>(p[i], ray, range, t)) return true;
    }
    return false;
}

// Nearest hit among the analytic primitives and the triangles, kind by kind.
template <bool kTutorial>
bool intersect_kinds(const Scene &s, const Ray &ray, Interval range, double &t_hit,
                     PrimRef &hit_ref, PrimRef skip) {
    bool found = nearest_of<kTutorial>(s.spheres, kSphere, skip, ray, range, hit_ref);
    found |= nearest_of<kTutorial>(s.planes, kPlane, skip, ray, range, hit_ref);
    found |=
        nearest_of<kTutorial>(s.infinite_cylinders, kCylinderInfinite, skip, ray, range, hit_ref);
    found |= nearest_of<kTutorial>(s.finite_cylinders, kCylinderFinite, skip, ray, range, hit_ref);
    int tri;
    double t;
    if (s.bvh.intersect(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), t, tri))
        range.hi = t, hit_ref = {s.triangles.groups[s.triangles.group[tri]].kind, tri, 0},
        found = true;
    if (found) t_hit = range.hi;
    return found;
}

// Whether anything blocks the ray, kind by kind; a planted fault may ignore one kind.
template <bool kTutorial>
bool occluded_kinds(const Scene &s, const Ray &ray, Interval range, PrimRef skip,
                    bool clear_of_triangles) {
    const int ignore = s.faults.shadow_ignores_kind;
    if (ignore != kSphere && any_of<kTutorial>(s.spheres, kSphere, skip, ray, range)) return true;
    if (ignore != kPlane && any_of<kTutorial>(s.planes, kPlane, skip, ray, range)) return true;
    if (ignore != kCylinderInfinite &&
        any_of<kTutorial>(s.infinite_cylinders, kCylinderInfinite, skip, ray, range))
        return true;
    if (ignore != kCylinderFinite &&
        any_of<kTutorial>(s.finite_cylinders, kCylinderFinite, skip, ray, range))
        return true;
    if (clear_of_triangles) return false;
    return s.bvh.occluded(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), ignore);
}

}  // namespace

bool Scene::intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit,
                      PrimRef skip) const {
    if (!shapes.empty()) return intersect_shapes(*this, ray, range, t_hit, hit, skip);
    return numerics.tutorial_intersect
               ? intersect_kinds<true>(*this, ray, range, t_hit, hit, skip)
               : intersect_kinds<false>(*this, ray, range, t_hit, hit, skip);
}

bool Scene::occluded(const Ray &ray, const Interval &range, PrimRef skip,
                     bool clear_of_triangles) const {
    if (!shapes.empty()) return occluded_shapes(*this, ray, range, skip, clear_of_triangles);
    return numerics.tutorial_intersect
               ? occluded_kinds<true>(*this, ray, range, skip, clear_of_triangles)
               : occluded_kinds<false>(*this, ray, range, skip, clear_of_triangles);
}

bool Scene::triangles_behind(PrimRef from, Vec3 n) const {
    if (!settings.triangles_behind_facets || faults.flip_winding ||
        triangle_test != TriangleTest::kWatertight ||
        (from.kind != kTriangle && from.kind != kMesh))
        return false;
    // A front face: the shading normal is the facet's own, not one turned to the viewer.
    return dot(n, triangles.normal(from.index)) > 0.0;
}

Vec3 Scene::normal(PrimRef ref, Vec3 p) const {
    switch (ref.kind) {
        case kSphere:
            return spheres[ref.index].normal(p);
        case kPlane:
            return planes[ref.index].normal(p);
        case kCylinderInfinite:
            return infinite_cylinders[ref.index].normal(p);
        case kCylinderFinite:
            return finite_cylinders[ref.index].normal(p, ref.part);
        default: {
            Vec3 n = triangles.normal(ref.index);
            return faults.flip_winding ? -n : n;
        }
    }
}

Vec3 Scene::project(PrimRef ref, Vec3 p) const {
    switch (ref.kind) {
        case kSphere:
            return spheres[ref.index].project(p);
        case kPlane:
            return planes[ref.index].project(p);
        case kCylinderInfinite:
            return infinite_cylinders[ref.index].project(p);
        case kCylinderFinite:
            return finite_cylinders[ref.index].project(p, ref.part);
        default:
            return triangles.project(ref.index, p);
    }
}

}  // namespace tracer
