#include "shape.h"

#include "primitive_hit.h"

namespace tracer {

namespace {

// An analytic primitive owning a copy of its geometry, as an object would.
template <typename Geometry, int kKind>
class AnalyticShape final : public Shape {
  public:
    AnalyticShape(const Geometry &g, int index) : g_(g), index_(index) {}

    bool intersect(const Scene &, const Ray &ray, Interval range, PrimRef skip, double &t,
                   PrimRef &hit) const override {
        int part;
        if (skip.is(kKind, index_) || !hit_part<false>(g_, ray, range, t, part)) return false;
        hit = {kKind, index_, part};
        return true;
    }

    bool occluded(const Scene &, const Ray &ray, Interval range, PrimRef skip,
                  bool) const override {
        double t;
        return !skip.is(kKind, index_) && hit<false>(g_, ray, range, t);
    }

  private:
    Geometry g_;
    int index_;
};

// Every triangle, through the scene's BVH: an aggregate is one object, as in pbrt.
class TrianglesShape final : public Shape {
  public:
    bool intersect(const Scene &s, const Ray &ray, Interval range, PrimRef skip, double &t,
                   PrimRef &hit) const override {
        int tri;
        if (!s.bvh.intersect(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), t,
                             tri))
            return false;
        hit = {s.triangles.groups[s.triangles.group[tri]].kind, tri, 0};
        return true;
    }

    bool occluded(const Scene &s, const Ray &ray, Interval range, PrimRef skip,
                  bool clear_of_triangles) const override {
        return !clear_of_triangles &&
               s.bvh.occluded(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), -1);
    }
};

template <typename Wrapper, typename Geometry>
void add_each(std::vector<std::shared_ptr<const Shape>> &shapes, const std::vector<Geometry> &v) {
    for (int i = 0; i < int(v.size()); ++i) shapes.push_back(std::make_shared<Wrapper>(v[i], i));
}

}  // namespace

bool intersect_shapes(const Scene &scene, const Ray &ray, Interval range, double &t_hit,
                      PrimRef &hit, PrimRef skip) {
    bool found = false;
    double t;
    PrimRef h;
    for (const auto &shape : scene.shapes)
        if (shape->intersect(scene, ray, range, skip, t, h)) range.hi = t, hit = h, found = true;
    if (found) t_hit = range.hi;
    return found;
}

bool occluded_shapes(const Scene &scene, const Ray &ray, Interval range, PrimRef skip,
                     bool clear_of_triangles) {
    for (const auto &shape : scene.shapes)
        if (shape->occluded(scene, ray, range, skip, clear_of_triangles)) return true;
    return false;
}

std::vector<std::shared_ptr<const Shape>> make_shapes(const Scene &scene) {
    std::vector<std::shared_ptr<const Shape>> shapes;
    add_each<AnalyticShape<Sphere, kSphere>>(shapes, scene.spheres);
    add_each<AnalyticShape<Plane, kPlane>>(shapes, scene.planes);
    add_each<AnalyticShape<InfiniteCylinder, kCylinderInfinite>>(shapes, scene.infinite_cylinders);
    add_each<AnalyticShape<FiniteCylinder, kCylinderFinite>>(shapes, scene.finite_cylinders);
    if (scene.triangles.size() > 0) shapes.push_back(std::make_shared<TrianglesShape>());
    return shapes;
}

}  // namespace tracer
