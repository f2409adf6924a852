#include "scene.h"

#include "shape.h"
#include "tutorial.h"

namespace tracer {

namespace {

// One analytic primitive's test, robust or the tutorial's: chosen once per ray
// (kTutorial), so the robust tests inline into the loops below.
template <bool kTutorial>
bool hit(const Sphere &p, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::sphere(ray, p.center, p.radius, range, t)
                     : p.intersect(ray, range, t);
}

template <bool kTutorial>
bool hit(const Plane &p, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::plane(ray, p.n, p.d, range, t) : p.intersect(ray, range, t);
}

template <bool kTutorial>
bool hit(const InfiniteCylinder &c, const Ray &ray, Interval range, double &t) {
    return kTutorial ? tutorial::cylinder(ray, c.center, c.radius, c.axis, range, t)
                     : c.intersect(ray, range, t);
}

// Nearest hit among the analytic primitives and the triangles, by kind.
template <bool kTutorial>
bool intersect_kinds(const Scene &s, const Ray &ray, Interval range, double &t_hit,
                     PrimRef &hit_ref, PrimRef skip) {
    bool found = false;
    double t;
    // Each kind's array in turn; `range.hi` shrinks to the nearest hit so far.
    for (int i = 0; i < int(s.spheres.size()); ++i)
        if (!skip.is(kSphere, i) && hit<kTutorial>(s.spheres[i], ray, range, t))
            range.hi = t, hit_ref = {kSphere, i, 0}, found = true;
    for (int i = 0; i < int(s.planes.size()); ++i)
        if (!skip.is(kPlane, i) && hit<kTutorial>(s.planes[i], ray, range, t))
            range.hi = t, hit_ref = {kPlane, i, 0}, found = true;
    for (int i = 0; i < int(s.infinite_cylinders.size()); ++i)
        if (!skip.is(kCylinderInfinite, i) &&
            hit<kTutorial>(s.infinite_cylinders[i], ray, range, t))
            range.hi = t, hit_ref = {kCylinderInfinite, i, 0}, found = true;
    for (int i = 0; i < int(s.finite_cylinders.size()); ++i) {
        int part;
        if (!skip.is(kCylinderFinite, i) &&
            s.finite_cylinders[i].intersect_part(ray, range, t, part))
            range.hi = t, hit_ref = {kCylinderFinite, i, part}, found = true;
    }
    int tri;
    int skip_tri = skip.kind == kTriangle || skip.kind == kMesh ? skip.index : -1;
    if (s.bvh.intersect(s.triangles, ray, range, s.triangle_test, skip_tri, t, tri))
        range.hi = t, hit_ref = {s.triangles.groups[s.triangles.group[tri]].kind, tri, 0},
        found = true;
    if (found) t_hit = range.hi;
    return found;
}

// Whether anything blocks the ray, by kind; a planted fault may ignore one kind.
template <bool kTutorial>
bool occluded_kinds(const Scene &s, const Ray &ray, Interval range, PrimRef skip,
                    bool clear_of_triangles) {
    double t;
    int ignore = s.faults.shadow_ignores_kind;
    if (ignore != kSphere)
        for (int i = 0; i < int(s.spheres.size()); ++i)
            if (!skip.is(kSphere, i) && hit<kTutorial>(s.spheres[i], ray, range, t)) return true;
    if (ignore != kPlane)
        for (int i = 0; i < int(s.planes.size()); ++i)
            if (!skip.is(kPlane, i) && hit<kTutorial>(s.planes[i], ray, range, t)) return true;
    if (ignore != kCylinderInfinite)
        for (int i = 0; i < int(s.infinite_cylinders.size()); ++i)
            if (!skip.is(kCylinderInfinite, i) &&
                hit<kTutorial>(s.infinite_cylinders[i], ray, range, t))
                return true;
    if (ignore != kCylinderFinite)
        for (int i = 0; i < int(s.finite_cylinders.size()); ++i)
            if (!skip.is(kCylinderFinite, i) && s.finite_cylinders[i].intersect(ray, range, t))
                return true;
    if (clear_of_triangles) return false;
    int skip_tri = skip.kind == kTriangle || skip.kind == kMesh ? skip.index : -1;
    return s.bvh.occluded(s.triangles, ray, range, s.triangle_test, skip_tri, ignore);
}

}  // namespace

bool Scene::intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit,
                      PrimRef skip) const {
    if (!shapes.empty()) {
        // Object-oriented dispatch: one virtual call per primitive (shape.h).
        bool found = false;
        double t;
        PrimRef h;
        for (const auto &shape : shapes)
            if (shape->intersect(*this, ray, range, skip, t, h))
                range.hi = t, hit = h, found = true;
        if (found) t_hit = range.hi;
        return found;
    }
    return numerics.tutorial_intersect
               ? intersect_kinds<true>(*this, ray, range, t_hit, hit, skip)
               : intersect_kinds<false>(*this, ray, range, t_hit, hit, skip);
}

bool Scene::occluded(const Ray &ray, Interval range, PrimRef skip, bool clear_of_triangles) const {
    if (!shapes.empty()) {
        for (const auto &shape : shapes)
            if (shape->occluded(*this, ray, range, skip, clear_of_triangles)) return true;
        return false;
    }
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
