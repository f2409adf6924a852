// The triangles' BVH (bvh_tree.h's tree, leaves of up to four triangles) and
// their nearest-hit and any-hit queries, watertight or the tutorial's test.
#pragma once

#include <cstdint>
#include <vector>

#include "bounding_sphere.h"
#include "bvh_tree.h"
#include "triangle.h"

namespace tracer {

// kWatertight: Woop, Benthin and Wald (2013) in double, the default.
// kTutorial: Moller and Trumbore (1997) in single precision, as the tutorial.
enum class TriangleTest { kWatertight, kTutorial };

class Bvh {
  public:
    // Reorders `tris` into leaf order, computes their normals and builds the tree.
    void build(TriangleSet &tris);

    // Nearest triangle hit in range, never triangle `skip_tri`; `tri` receives its index.
    bool intersect(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                   int skip_tri, double &t_hit, int &tri) const;

    // Any triangle hit in range, skipping triangle `skip_tri` and triangles whose
    // group kind is `skip_kind` (a planted fault). With `last`, the triangle it
    // holds (-1: none) is tested first, and it receives the blocker found
    // (blocker_cache.h); only the watertight test, which the traversal's bounds
    // are conservative for, uses it.
    bool occluded(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                  int skip_tri, int skip_kind, int32_t *last = nullptr) const;

    bool avx() const { return tree_.avx(); }  // this tree's box test (BvhTree::avx)
    size_t node_count() const { return tree_.node_count(); }
    uint64_t shape_digest() const { return tree_.shape_digest(); }
    size_t bytes() const { return tree_.bytes(); }
    const BoundingSphere &bound() const { return bound_; }  // of every triangle

  private:
    template <bool kAnyHit>
    bool traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                  int skip_tri, int skip_kind, int &tri) const;

    BvhTree tree_;
    BoundingSphere bound_;  // around every triangle: most rays miss a small mesh outright
};

}  // namespace tracer
