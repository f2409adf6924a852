#include "bvh.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numeric>

#include "tutorial.h"

namespace tracer {

namespace {

// Covers the rounding of a vertex's distance from the bounding sphere's centre:
// the difference, the squares, their sum and the square root each round by half
// an ulp, so the computed distance is within 4 ulps of the true one; 16 is ample.
constexpr double kVertexDistanceRounding = 1.0 + 16.0 * DBL_EPSILON;

// A sphere around every triangle: centred in the root's box, out to the farthest
// vertex (a triangle lies in the hull of its vertices). Half the box's diagonal
// would do too, but for a round mesh that sphere is sqrt(3) times wider: three
// times the cross-section, through which rays would reach the BVH and grid cells
// would list it. The farthest vertex's distance is rounded up by
// kVertexDistanceRounding, so the sphere holds every vertex exactly.
BoundingSphere bounding_sphere(const TriangleSet &tris, const Box &root) {
    const Vec3 center = (root.lo + root.hi) * 0.5;
    double farthest = 0.0;
    for (size_t tri = 0; tri < tris.size(); ++tri)
        for (int c = 0; c < 3; ++c) {
            const Vec3 r = tris.vertex(tri, c) - center;
            farthest = std::max(farthest, dot(r, r));
        }
    return {center, std::sqrt(farthest) * kVertexDistanceRounding};
}

}  // namespace

void Bvh::build(TriangleSet &tris) {
    std::vector<Box> boxes(tris.size());
    for (size_t i = 0; i < tris.size(); ++i)
        for (int c = 0; c < 3; ++c) boxes[i].add(tris.vertex(i, c));
    std::vector<int32_t> order(tris.size());
    std::iota(order.begin(), order.end(), 0);
    // Triangles with an exactly zero cross product (collinear or repeated vertices)
    // have no plane and no normal: left out, so no ray can hit one. The watertight
    // test alone would not refuse them, since its rounded edge functions need not
    // sum to exactly zero for them.
    order.erase(std::remove_if(order.begin(), order.end(),
                               [&](int t) {
                                   Vec3 v0 = tris.vertex(t, 0);
                                   Vec3 c = cross(tris.vertex(t, 1) - v0, tris.vertex(t, 2) - v0);
                                   return !(dot(c, c) > 0.0);
                               }),
                order.end());
    order = tree_.build(boxes, std::move(order));
    // Put the triangles in leaf order so each leaf is a contiguous range.
    std::vector<int32_t> indices(3 * order.size()), group(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
        int src = order[i];
        for (int c = 0; c < 3; ++c) indices[3 * i + c] = tris.indices[3 * src + c];
        group[i] = tris.group[src];
    }
    tris.indices.swap(indices);
    tris.group.swap(group);
    tris.source = order;
    tris.compute_normals();
    bound_ = order.empty() ? BoundingSphere() : bounding_sphere(tris, tree_.root_box());
}

namespace {

// The triangles of leaves in range, for BvhTree::descend: nearest first, or any.
template <bool kAnyHit>
struct TriangleLeaf {
    const TriangleSet &tris;
    const Ray &ray;
    const ShearedRay &sheared;
    TriangleTest test;
    int skip_tri, skip_kind;
    int &tri;
    bool found = false;

    // True once an any-hit query has its answer.
    bool operator()(int first, int count, Interval &range) {
        for (int i = first; i < first + count; ++i) {
            if (i == skip_tri) continue;
            if (kAnyHit && tris.groups[tris.group[i]].kind == skip_kind) continue;
            Vec3 v0 = tris.vertex(i, 0), v1 = tris.vertex(i, 1), v2 = tris.vertex(i, 2);
            // A tie at equal t goes to the triangle first in the scene's order, whatever
            // order the traversal takes: one before the nearest so far may also hit at
            // range.hi.
            Interval r = range;
            if (!kAnyHit && found && tris.rank(i) < tris.rank(tri))
                r.hi = std::nextafter(range.hi, kInfinity);
            double t;
            bool hit = test == TriangleTest::kWatertight
                           ? intersect_watertight(ray, sheared, v0, v1, v2, r, t)
                           : tutorial::triangle(ray, v0, v1, v2, r, t);
            if (!hit) continue;
            found = true;
            tri = i;
            if (kAnyHit) return true;
            range.hi = t;
        }
        return false;
    }
};

}  // namespace

template <bool kAnyHit>
bool Bvh::traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                   int skip_tri, int skip_kind, int &tri) const {
    if (tree_.empty()) return false;
    // The bounding sphere's margin covers the double-precision test, not the
    // tutorial's single-precision one, whose misses are part of what it shows.
    if (test == TriangleTest::kWatertight && bound_.clearly_missed_by(ray, range)) return false;
    // A tree of one leaf (a handful of triangles) skips its box: the triangle tests
    // decide alone, and the reciprocal direction is not needed.
    if (tree_.root_leaf() > 0) {
        const ShearedRay sheared(ray);
        TriangleLeaf<kAnyHit> leaf{tris, ray, sheared, test, skip_tri, skip_kind, tri};
        leaf(0, tree_.root_leaf(), range);
        return leaf.found;
    }
    const SlabRay slab_ray(ray);
    if (!tree_.enters(slab_ray, range)) return false;
    const ShearedRay sheared(ray);
    TriangleLeaf<kAnyHit> leaf{tris, ray, sheared, test, skip_tri, skip_kind, tri};
    return tree_.descend<kAnyHit>(slab_ray, ray, range, leaf);
}

bool Bvh::intersect(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                    int skip_tri, double &t_hit, int &tri) const {
    if (!traverse<false>(tris, ray, range, test, skip_tri, -1, tri)) return false;
    t_hit = range.hi;
    return true;
}

bool Bvh::occluded(const TriangleSet &tris, const Ray &ray, Interval range, TriangleTest test,
                   int skip_tri, int skip_kind, int32_t *last) const {
    if (test != TriangleTest::kWatertight) last = nullptr;
    // Step 1: the last blocker, under the skips the traversal would apply to it.
    if (last && *last >= 0 && *last != skip_tri &&
        tris.groups[tris.group[*last]].kind != skip_kind) {
        const int i = *last;
        double t;
        if (intersect_watertight(ray, ShearedRay(ray), tris.vertex(i, 0), tris.vertex(i, 1),
                                 tris.vertex(i, 2), range, t))
            return true;
    }
    // Step 2: the tree, remembering what blocked the ray.
    int tri = -1;
    const bool blocked = traverse<true>(tris, ray, range, test, skip_tri, skip_kind, tri);
    if (last && blocked) *last = tri;
    return blocked;
}

}  // namespace tracer
