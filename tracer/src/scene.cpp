#include "scene.h"

#include "shape.h"
#include "tutorial.h"

namespace tracer {

namespace {

// One analytic primitive's test, robust or the tutorial's.
bool hit_sphere(const Scene &s, int i, const Ray &ray, Interval range, double &t) {
    const Sphere &p = s.spheres[i];
    return s.numerics.tutorial_intersect ? tutorial::sphere(ray, p.center, p.radius, range, t)
                                         : p.intersect(ray, range, t);
}

bool hit_plane(const Scene &s, int i, const Ray &ray, Interval range, double &t) {
    const Plane &p = s.planes[i];
    return s.numerics.tutorial_intersect ? tutorial::plane(ray, p.n, p.d, range, t)
                                         : p.intersect(ray, range, t);
}

bool hit_cylinder(const Scene &s, int i, const Ray &ray, Interval range, double &t) {
    const InfiniteCylinder &c = s.infinite_cylinders[i];
    return s.numerics.tutorial_intersect
               ? tutorial::cylinder(ray, c.center, c.radius, c.axis, range, t)
               : c.intersect(ray, range, t);
}

}  // namespace

bool Scene::intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit,
                      PrimRef skip) const {
    bool found = false;
    double t;
    if (!shapes.empty()) {
        // Object-oriented dispatch: one virtual call per primitive (shape.h).
        PrimRef h;
        for (const auto &shape : shapes)
            if (shape->intersect(*this, ray, range, skip, t, h))
                range.hi = t, hit = h, found = true;
        if (found) t_hit = range.hi;
        return found;
    }
    // Each kind's array in turn; `range.hi` shrinks to the nearest hit so far.
    for (int i = 0; i < int(spheres.size()); ++i)
        if (!skip.is(kSphere, i) && hit_sphere(*this, i, ray, range, t))
            range.hi = t, hit = {kSphere, i, 0}, found = true;
    for (int i = 0; i < int(planes.size()); ++i)
        if (!skip.is(kPlane, i) && hit_plane(*this, i, ray, range, t))
            range.hi = t, hit = {kPlane, i, 0}, found = true;
    for (int i = 0; i < int(infinite_cylinders.size()); ++i)
        if (!skip.is(kCylinderInfinite, i) && hit_cylinder(*this, i, ray, range, t))
            range.hi = t, hit = {kCylinderInfinite, i, 0}, found = true;
    for (int i = 0; i < int(finite_cylinders.size()); ++i) {
        int part;
        if (!skip.is(kCylinderFinite, i) && finite_cylinders[i].intersect_part(ray, range, t, part))
            range.hi = t, hit = {kCylinderFinite, i, part}, found = true;
    }
    int tri;
    int skip_tri = skip.kind == kTriangle || skip.kind == kMesh ? skip.index : -1;
    if (bvh.intersect(triangles, ray, range, triangle_test, skip_tri, t, tri))
        range.hi = t, hit = {triangles.groups[triangles.group[tri]].kind, tri, 0}, found = true;
    if (found) t_hit = range.hi;
    return found;
}

bool Scene::occluded(const Ray &ray, Interval range, PrimRef skip, bool clear_of_triangles) const {
    if (!shapes.empty()) {
        for (const auto &shape : shapes)
            if (shape->occluded(*this, ray, range, skip, clear_of_triangles)) return true;
        return false;
    }
    double t;
    int ignore = faults.shadow_ignores_kind;
    if (ignore != kSphere)
        for (int i = 0; i < int(spheres.size()); ++i)
            if (!skip.is(kSphere, i) && hit_sphere(*this, i, ray, range, t)) return true;
    if (ignore != kPlane)
        for (int i = 0; i < int(planes.size()); ++i)
            if (!skip.is(kPlane, i) && hit_plane(*this, i, ray, range, t)) return true;
    if (ignore != kCylinderInfinite)
        for (int i = 0; i < int(infinite_cylinders.size()); ++i)
            if (!skip.is(kCylinderInfinite, i) && hit_cylinder(*this, i, ray, range, t))
                return true;
    if (ignore != kCylinderFinite)
        for (int i = 0; i < int(finite_cylinders.size()); ++i)
            if (!skip.is(kCylinderFinite, i) && finite_cylinders[i].intersect(ray, range, t))
                return true;
    if (clear_of_triangles) return false;
    int skip_tri = skip.kind == kTriangle || skip.kind == kMesh ? skip.index : -1;
    return bvh.occluded(triangles, ray, range, triangle_test, skip_tri, ignore);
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
