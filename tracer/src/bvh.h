// A bounding volume hierarchy over triangles: binned SAH build (Wald 2007),
// 32-byte nodes with float bounds rounded outward, depth-first traversal near
// child first. Built once per scene on one thread, so it is the same whatever
// the render's thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "bounding_sphere.h"
#include "triangle.h"

namespace tracer {

struct BvhNode {
    float lo[3], hi[3];  // bounds, rounded outward from the double-precision vertices
    int32_t first;       // leaf: first triangle; inner: index of the second child
    uint16_t count;      // leaf: triangles in it (> 0); inner: 0 (first child follows)
    uint16_t axis;       // inner: the split axis, to visit the near child first
};
static_assert(sizeof(BvhNode) == 32, "nodes stay 32 bytes");

// kWatertight: Woop, Benthin and Wald (2013) in double, the default.
// kTutorial: Moller and Trumbore (1997) in single precision, as the tutorial.
enum class TriangleTest { kWatertight, kTutorial };

class Bvh {
  public:
    static constexpr int kMaxLeafSize = 4;  // triangles; beyond this SAH always splits
    static constexpr int kBins = 16;        // SAH candidate planes per axis
    static constexpr int kMaxDepth = 60;    // bounded by the traversal stack below
    // Cost of one box test against one triangle test, in the SAH (Wald 2007 uses ~1).
    static constexpr double kTraversalCost = 1.0;

    // Reorders `tris` into leaf order and builds the tree over them.
    void build(TriangleSet &tris);

    // Nearest triangle hit in range, never triangle `skip_tri`; `tri` receives its index.
    bool intersect(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                   int skip_tri, double &t_hit, int &tri) const;

    // Any triangle hit in range, skipping triangle `skip_tri` and triangles whose
    // group kind is `skip_kind` (a planted fault).
    bool occluded(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                  int skip_tri, int skip_kind) const;

    size_t node_count() const { return nodes_.size(); }
    size_t bytes() const { return nodes_.size() * sizeof(BvhNode); }

  private:
    template <bool kAnyHit>
    bool traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                  int skip_tri, int skip_kind, int &tri) const;

    std::vector<BvhNode> nodes_;
    BoundingSphere bound_;  // around the root's box: most rays miss a small mesh outright
};

}  // namespace tracer
