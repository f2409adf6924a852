// The tree of a BVH, over boxes of any primitive: binned SAH build (Wald 2007) of
// a binary tree, float bounds rounded outward, then collapsed two levels at a
// time into nodes of four children. Depth-first traversal visits children in the
// binary tree's order (near child first along each split axis), so a ray meets
// its leaves in the order the binary tree would give, with the inner boxes
// between them left out. Each 128-byte node holds its children's boxes, which one
// AVX slab test checks (two SSE2 ones where the CPU lacks AVX). Built once per
// scene on one thread, so it is the same whatever the render's thread count.
// What a leaf holds and how it is tested is the user's (bvh.h: triangles;
// primitive_bvh.h: spheres and finite cylinders).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "slab_test.h"

namespace tracer {

// An axis-aligned box in double precision, as the build sees a primitive.
struct Box {
    Vec3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};

    void add(Vec3 p) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    void add(const Box &b) {  // union; an empty box (lo > hi) adds nothing
        lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y), std::min(lo.z, b.lo.z)};
        hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y), std::max(hi.z, b.hi.z)};
    }
    double area() const {
        Vec3 e = hi - lo;
        if (!(e.x >= 0)) return 0.0;
        return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

// An inner node: a binary node and its children's children. Slots 2j and 2j+1
// hold the children of binary child j, or that child alone in slot 2j where it
// is a leaf (slot 2j+1 then empty). Bounds are axis by axis so one register
// holds one slab of two children.
struct alignas(64) BvhNode {
    float lo[3][4], hi[3][4];  // [axis][slot], rounded outward from the double boxes
    int32_t child[4];          // inner child: its node index; leaf: its first primitive
    uint16_t count[4];         // leaf: primitives in it (> 0); inner child: 0
    // Split axes of the binary node (0) and of its children (1, 2): the second
    // of two children comes first where the ray runs down the axis.
    uint8_t axis[3];
    uint8_t slots;  // bit k: slot k holds a child
};
static_assert(sizeof(BvhNode) == 128, "nodes stay two cache lines");

class BvhTree {
  public:
    static constexpr int kMaxLeafSize = 4;  // primitives; beyond this SAH always splits
    static constexpr int kBins = 16;        // SAH candidate planes per axis
    static constexpr int kMaxDepth = 60;    // bounded by the traversal stack below
    // Cost of one box test against one primitive test, in the SAH (Wald 2007 uses ~1).
    static constexpr double kTraversalCost = 1.0;

    // Builds the tree over boxes[order[i]]; returns `order` rearranged into leaf
    // order, so a leaf's primitives are a contiguous range of it.
    std::vector<int32_t> build(const std::vector<Box> &boxes, std::vector<int32_t> order);

    bool empty() const { return nodes_.empty() && root_count_ == 0; }
    // The root's box, its float bounds (rounded outward) as doubles.
    Box root_box() const {
        Box b;
        b.lo = {root_lo_[0][0], root_lo_[1][0], root_lo_[2][0]};
        b.hi = {root_hi_[0][0], root_hi_[1][0], root_hi_[2][0]};
        return b;
    }
    // Primitives in the root when it is a leaf (no node to test), else 0.
    int root_leaf() const { return root_count_; }
    // Whether the ray meets the root's box within range (when the root is no leaf).
    bool enters(const SlabRay &ray, Interval range) const {
        double entry[2];
        return slab_hit_pair(root_lo_, root_hi_, ray, range, entry) != 0;
    }

    // The leaves the ray meets, nearest first, until `leaf(first, count, range)`
    // returns true (an any-hit query has its answer); a leaf narrows range.hi to
    // a hit it finds, and leaves entered beyond it are skipped. Returns whether
    // the last leaf call returned true, or else `leaf.found`.
    template <bool kAnyHit, typename Leaf>
    bool descend(const SlabRay &slab, const Ray &ray, Interval &range, Leaf &leaf) const;

    size_t node_count() const;  // boxes: the root's and each filled slot's
    // A digest of the tree's shape (every node's boxes, children and axes, and the
    // root's): the same on every machine for the same input, and it changes with
    // any change to the build, whose tree the tutorial's float tests can see.
    uint64_t shape_digest() const;
    size_t bytes() const { return nodes_.size() * sizeof(BvhNode); }
    // Whether this tree tests a node's four boxes in one AVX register: where the
    // CPU has AVX and the environment does not set TRACER_NO_AVX. Else they are
    // tested as two SSE2 pairs (plain C++ off x86); the same leaves either way.
    static bool avx_available();
    bool avx() const { return avx_; }
    // The box test's name, with AVX or without: "avx", "sse2" or "scalar".
    static const char *box_test(bool avx);

  private:
    std::vector<BvhNode> nodes_;                     // empty when the root is a leaf
    float root_lo_[3][2] = {}, root_hi_[3][2] = {};  // the root's box, in both lanes
    int root_count_ = 0;                             // see root_leaf()
    bool avx_ = false;
};

namespace bvh_detail {

// The inner nodes from the root down, depth first; kAvx tests a node's four boxes
// in one AVX register (called only from descend_avx, where the CPU has AVX).
template <bool kAnyHit, bool kAvx, typename Leaf>
inline bool descend(const BvhNode *nodes, const SlabRay &slab, const Ray &ray, Interval &range,
                    Leaf &leaf) {
    // Children whose boxes the ray meets wait on the stack with their entry
    // distance, pushed so they come off in the binary tree's order; one is skipped
    // once a nearer hit has been found. That is the test its box would have given
    // then, so the leaves visited, and their order, are those of testing each box
    // when its turn comes. They are the binary tree's: a child's float box lies in
    // its parent's and rounding is monotone, so a ray that meets a child's box
    // meets the parent's the binary traversal would have tested between them.
    struct Waiting {
        int32_t child;
        int count;
        double entry;
    } stack[3 * (BvhTree::kMaxDepth / 2 + 1) + 4];  // a node pops one and pushes at most three
    int top = 0;
    int node = 0;
    const int backwards[3] = {ray.d.x < 0.0, ray.d.y < 0.0, ray.d.z < 0.0};
    for (;;) {
        // Step 1: the four children's boxes. The first child visited is not
        // pushed: an inner one is entered, a leaf tested, at once; the others
        // are pushed last visited first. A pair's far slot is its near slot ^ 1.
        const BvhNode &n = nodes[node];
        double entry[4];
        int hits;
#if TRACER_SLAB_AVX
        if constexpr (kAvx)
            hits = slab_hit_quad_avx(n.lo, n.hi, slab, range, entry);
        else
#endif
            hits = slab_hit_quad(n.lo, n.hi, slab, range, entry);
        hits &= n.slots;
        const int first = backwards[n.axis[0]], second = 1 - first;
        const int near_first = 2 * first + backwards[n.axis[1 + first]];
        const int near_second = 2 * second + backwards[n.axis[1 + second]];
        const int order[4] = {near_second ^ 1, near_second, near_first ^ 1, near_first};
        int next = -1;
        for (int k : order) {
            if (!(hits & (1 << k))) continue;
            if (next >= 0) stack[top++] = {n.child[next], n.count[next], entry[next]};
            next = k;
        }
        if (next >= 0) {
            if (n.count[next] == 0) {
                node = n.child[next];
                continue;
            }
            if (leaf(n.child[next], n.count[next], range)) return true;
        }
        // Step 2: the next waiting child still nearer than the nearest hit.
        int child = -1;
        for (;;) {
            if (top == 0) return leaf.found;
            const Waiting w = stack[--top];
            if (!(w.entry <= range.hi * kSlabWiden)) continue;
            if (w.count == 0) {
                child = w.child;
                break;
            }
            if (leaf(w.child, w.count, range)) return true;
        }
        node = child;
    }
}

#if TRACER_SLAB_AVX
// descend with every call in it inlined and compiled for AVX (VEX encodings of
// the same scalar operations: no FMA, so the same roundings).
template <bool kAnyHit, typename Leaf>
__attribute__((target("avx"), flatten)) bool descend_avx(const BvhNode *nodes, const SlabRay &slab,
                                                         const Ray &ray, Interval &range,
                                                         Leaf &leaf) {
    return descend<kAnyHit, true>(nodes, slab, ray, range, leaf);
}
#endif

}  // namespace bvh_detail

template <bool kAnyHit, typename Leaf>
bool BvhTree::descend(const SlabRay &slab, const Ray &ray, Interval &range, Leaf &leaf) const {
#if TRACER_SLAB_AVX
    if (avx_) return bvh_detail::descend_avx<kAnyHit>(nodes_.data(), slab, ray, range, leaf);
#endif
    return bvh_detail::descend<kAnyHit, false>(nodes_.data(), slab, ray, range, leaf);
}

}  // namespace tracer
