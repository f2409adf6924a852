// A bounding volume hierarchy over triangles: binned SAH build (Wald 2007),
// float bounds rounded outward, depth-first traversal near child first. Each
// 64-byte inner node holds its two children's boxes, so one SSE2 slab test
// checks both. Built once per scene on one thread, so it is the same whatever
// the render's thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "bounding_sphere.h"
#include "triangle.h"

namespace tracer {

// An inner node: its two children's bounds, axis by axis so one register holds
// one slab of both, and what each child is (an inner node or a leaf).
struct alignas(64) BvhNode {
    float lo[3][2], hi[3][2];  // [axis][child], rounded outward from the double vertices
    int32_t child[2];          // inner child: its node index; leaf: its first triangle
    uint16_t count[2];         // leaf: triangles in it (> 0); inner child: 0
    uint16_t axis;             // the split axis: child 1 comes first where the ray runs down it
    uint16_t unused = 0;
};
static_assert(sizeof(BvhNode) == 64, "nodes stay one cache line");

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

    size_t node_count() const {  // boxes: each inner node's two and the root's
        return nodes_.empty() ? (root_count_ > 0) : 2 * nodes_.size() + 1;
    }
    size_t bytes() const { return nodes_.size() * sizeof(BvhNode); }
    const BoundingSphere &bound() const { return bound_; }  // of every triangle

  private:
    template <bool kAnyHit>
    bool traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                  int skip_tri, int skip_kind, int &tri) const;

    // The triangles of one leaf in range; true once an any-hit query has its answer.
    template <bool kAnyHit>
    bool test_leaf(const TriangleSet &tris, const Ray &ray, const ShearedRay &sheared, int first,
                   int count, Interval &range, TriangleTest test, int skip_tri, int skip_kind,
                   int &tri, bool &found) const;

    std::vector<BvhNode> nodes_;                     // empty when the root is a leaf
    float root_lo_[3][2] = {}, root_hi_[3][2] = {};  // the root's box, in both lanes
    int root_count_ = 0;    // triangles in the root when it is a leaf, else 0
    BoundingSphere bound_;  // around every triangle: most rays miss a small mesh outright
};

}  // namespace tracer
