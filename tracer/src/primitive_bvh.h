// A BVH over one kind of bounded analytic primitive (spheres, finite cylinders),
// so a ray tests the few whose boxes it meets instead of every one of the kind.
// The kind's loop and this give the same hit: the nearest in range, a tie at
// equal t to the lowest index (scene.cpp's leaf tests), and their boxes hold
// every point the robust tests can return (kBoxSlack below).
#pragma once

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "bvh_tree.h"
#include "cylinder.h"
#include "sphere.h"

namespace tracer {

// How far a box reaches past its primitive, relative to the primitive's size:
// the robust tests decide a hit from rounded quantities (sphere.h's closest
// approach, the cylinders' quadratics and cap discs), a few ulps of the size off
// the exact surface; 1e-5 is ten orders above that.
constexpr double kBoxSlack = 1e-5;
// And relative to the scene's reach (the largest coordinate of the camera, the
// lights and the bounded primitives): a test's rounding grows with the ray
// origin's distance, about 1e-16 of it (bounding_sphere.h); 1e-12 covers rays
// from up to ten thousand times the reach away.
constexpr double kReachSlack = 1e-12;

inline Box bounds_of(const Sphere &s, double margin) {
    const double r = s.radius * (1.0 + kBoxSlack) + margin;
    Box b;
    b.add(s.center - Vec3{r, r, r});
    b.add(s.center + Vec3{r, r, r});
    return b;
}

// The two end discs' boxes: a disc of radius r across unit axis a reaches
// r sqrt(1 - a_i^2) along coordinate i.
inline Box bounds_of(const FiniteCylinder &c, double margin) {
    const double slack = kBoxSlack * (c.radius + c.height) + margin;
    auto reach = [&](double a) {
        return c.radius * std::sqrt(std::fmax(0.0, 1.0 - a * a)) + slack;
    };
    const Vec3 e{reach(c.axis.x), reach(c.axis.y), reach(c.axis.z)};
    const Vec3 p1 = c.p0 + c.axis * c.height;
    Box b;
    for (const Vec3 &p : {c.p0, p1}) b.add(p - e), b.add(p + e);
    return b;
}

template <typename Prim>
class PrimitiveBvh {
  public:
    // Builds over every primitive, `reach` the scene's (kReachSlack).
    void build(const std::vector<Prim> &prims, double reach) {
        std::vector<Box> boxes;
        boxes.reserve(prims.size());
        for (const Prim &p : prims) boxes.push_back(bounds_of(p, kReachSlack * reach));
        std::vector<int32_t> order(prims.size());
        std::iota(order.begin(), order.end(), 0);
        order_ = tree_.build(boxes, std::move(order));
    }
    void clear() { *this = PrimitiveBvh(); }
    bool built() const { return !tree_.empty(); }

    // The leaves the ray meets (BvhTree::descend): leaf(first, count, range)
    // tests primitives order()[first] to order()[first + count - 1].
    template <bool kAnyHit, typename Leaf>
    bool traverse(const Ray &ray, Interval &range, Leaf &leaf) const {
        if (tree_.empty()) return false;
        if (tree_.root_leaf() > 0) {  // a handful of primitives: no box to test
            leaf(0, tree_.root_leaf(), range);
            return leaf.found;
        }
        const SlabRay slab(ray);
        if (!tree_.enters(slab, range)) return false;
        return tree_.descend<kAnyHit>(slab, ray, range, leaf);
    }
    const int32_t *order() const { return order_.data(); }

    size_t node_count() const { return tree_.node_count(); }

  private:
    BvhTree tree_;
    std::vector<int32_t> order_;  // primitive indices in leaf order
};

}  // namespace tracer
