#include "scene.h"

namespace tracer {

bool Scene::intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit) const {
    bool found = false;
    double t;
    // Each kind's array in turn; `range.hi` shrinks to the nearest hit so far.
    for (int i = 0; i < int(spheres.size()); ++i)
        if (spheres[i].intersect(ray, range, t)) range.hi = t, hit = {kSphere, i, 0}, found = true;
    for (int i = 0; i < int(planes.size()); ++i)
        if (planes[i].intersect(ray, range, t)) range.hi = t, hit = {kPlane, i, 0}, found = true;
    for (int i = 0; i < int(infinite_cylinders.size()); ++i)
        if (infinite_cylinders[i].intersect(ray, range, t))
            range.hi = t, hit = {kCylinderInfinite, i, 0}, found = true;
    for (int i = 0; i < int(finite_cylinders.size()); ++i) {
        int part;
        if (finite_cylinders[i].intersect_part(ray, range, t, part))
            range.hi = t, hit = {kCylinderFinite, i, part}, found = true;
    }
    int tri;
    if (bvh.intersect(triangles, ray, range, triangle_test, t, tri))
        range.hi = t, hit = {triangles.groups[triangles.group[tri]].kind, tri, 0}, found = true;
    if (found) t_hit = range.hi;
    return found;
}

bool Scene::occluded(const Ray &ray, Interval range) const {
    double t;
    int skip = faults.shadow_ignores_kind;
    if (skip != kSphere)
        for (const auto &s : spheres)
            if (s.intersect(ray, range, t)) return true;
    if (skip != kPlane)
        for (const auto &p : planes)
            if (p.intersect(ray, range, t)) return true;
    if (skip != kCylinderInfinite)
        for (const auto &c : infinite_cylinders)
            if (c.intersect(ray, range, t)) return true;
    if (skip != kCylinderFinite)
        for (const auto &c : finite_cylinders)
            if (c.intersect(ray, range, t)) return true;
    return bvh.occluded(triangles, ray, range, triangle_test, skip);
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
