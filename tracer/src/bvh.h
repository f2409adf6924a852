// A bounding volume hierarchy over triangles: binned SAH build (Wald 2007) of a
// binary tree, float bounds rounded outward, then collapsed two levels at a time
// into nodes of four children. Depth-first traversal visits children in the
// binary tree's order (near child first along each split axis), so a ray meets
// its leaves in the order the binary tree would give, with the inner boxes
// between them left out. Each 128-byte node holds its children's boxes, which one
// AVX slab test checks (two SSE2 ones where the CPU lacks AVX). Built once per
// scene on one thread, so it is the same whatever the render's thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "bounding_sphere.h"
#include "triangle.h"

namespace tracer {

// An inner node: a binary node and its children's children. Slots 2j and 2j+1
// hold the children of binary child j, or that child alone in slot 2j where it
// is a leaf (slot 2j+1 then empty). Bounds are axis by axis so one register
// holds one slab of two children.
struct alignas(64) BvhNode {
    float lo[3][4], hi[3][4];  // [axis][slot], rounded outward from the double vertices
    int32_t child[4];          // inner child: its node index; leaf: its first triangle
    uint16_t count[4];         // leaf: triangles in it (> 0); inner child: 0
    // Split axes of the binary node (0) and of its children (1, 2): the second
    // of two children comes first where the ray runs down the axis.
    uint8_t axis[3];
    uint8_t slots;  // bit k: slot k holds a child
};
static_assert(sizeof(BvhNode) == 128, "nodes stay two cache lines");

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

    // Whether build() will test a node's four boxes in one AVX register: where the
    // CPU has AVX and the environment does not set TRACER_NO_AVX. Else they are
    // tested as two SSE2 pairs (plain C++ off x86); the same hits either way.
    static bool avx_available();
    bool avx() const { return avx_; }  // this tree's choice
    // The box test's name, with AVX or without: "avx", "sse2" or "scalar".
    static const char *box_test(bool avx);

    size_t node_count() const;  // boxes: the root's and each filled slot's
    size_t bytes() const { return nodes_.size() * sizeof(BvhNode); }
    const BoundingSphere &bound() const { return bound_; }  // of every triangle

  private:
    template <bool kAnyHit>
    bool traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                  int skip_tri, int skip_kind, int &tri) const;

    std::vector<BvhNode> nodes_;                     // empty when the root is a leaf
    float root_lo_[3][2] = {}, root_hi_[3][2] = {};  // the root's box, in both lanes
    int root_count_ = 0;    // triangles in the root when it is a leaf, else 0
    BoundingSphere bound_;  // around every triangle: most rays miss a small mesh outright
    bool avx_ = false;      // the nodes' boxes tested in one AVX register
};

}  // namespace tracer
