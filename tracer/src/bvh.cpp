#include "bvh.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "slab_test.h"
#include "tutorial.h"

namespace tracer {

namespace {

// Covers the rounding of a vertex's distance from the bounding sphere's centre:
// the difference, the squares, their sum and the square root each round by half
// an ulp, so the computed distance is within 4 ulps of the true one; 16 is ample.
constexpr double kVertexDistanceRounding = 1.0 + 16.0 * DBL_EPSILON;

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

float round_down(double x) {
    float f = float(x);
    return double(f) > x ? std::nextafter(f, -FLT_MAX) : f;
}
float round_up(double x) {
    float f = float(x);
    return double(f) < x ? std::nextafter(f, FLT_MAX) : f;
}

// A node of the binary tree as built, before its children's boxes move into it.
struct BuildNode {
    float lo[3], hi[3];  // bounds, rounded outward from the double-precision vertices
    int32_t first;       // leaf: first triangle; inner: index of the second child
    uint16_t count;      // leaf: triangles in it (> 0); inner: 0 (first child follows)
    uint16_t axis;       // inner: the split axis
};

struct Builder {
    const TriangleSet &tris;
    std::vector<Box> boxes;
    std::vector<Vec3> centroids;
    std::vector<int32_t> order;
    std::vector<BuildNode> nodes;

    explicit Builder(const TriangleSet &t) : tris(t) {
        size_t n = tris.size();
        boxes.resize(n);
        centroids.resize(n);
        order.resize(n);
        std::iota(order.begin(), order.end(), 0);
        for (size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) boxes[i].add(tris.vertex(i, c));
            centroids[i] = (boxes[i].lo + boxes[i].hi) * 0.5;
        }
    }

    void set_bounds(BuildNode &node, const Box &b) {
        for (int a = 0; a < 3; ++a)
            node.lo[a] = round_down(b.lo[a]), node.hi[a] = round_up(b.hi[a]);
    }

    // Best SAH split of order[begin, end): returns false when a leaf is cheaper.
    bool find_split(int begin, int end, const Box &bounds, int &axis, double &plane) {
        Box cb;
        for (int i = begin; i < end; ++i) cb.add(centroids[order[i]]);
        Vec3 extent = cb.hi - cb.lo;
        axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
        double lo = cb.lo[axis], width = extent[axis];
        if (!(width > 0.0)) return false;  // all centroids coincide: no plane separates them
        // Step 1: bin the triangles by centroid.
        std::array<Box, Bvh::kBins> bin_box;
        std::array<int, Bvh::kBins> bin_count{};
        auto bin_of = [&](int tri) {
            int b = int((centroids[tri][axis] - lo) / width * Bvh::kBins);
            return std::clamp(b, 0, Bvh::kBins - 1);
        };
        for (int i = begin; i < end; ++i) {
            int b = bin_of(order[i]);
            bin_count[b]++;
            bin_box[b].add(boxes[order[i]]);
        }
        // Step 2: sweep from the right to get the cost of every split plane.
        std::array<double, Bvh::kBins> right_cost{};
        Box acc;
        int count = 0;
        for (int b = Bvh::kBins - 1; b > 0; --b) {
            acc.add(bin_box[b]);
            count += bin_count[b];
            right_cost[b] = acc.area() * count;
        }
        acc = Box();
        count = 0;
        double best = kInfinity;
        int best_bin = -1;
        for (int b = 0; b < Bvh::kBins - 1; ++b) {
            acc.add(bin_box[b]);
            count += bin_count[b];
            double cost = acc.area() * count + right_cost[b + 1];
            if (count > 0 && count < end - begin && cost < best) best = cost, best_bin = b;
        }
        // Step 3: split only if a box test plus the children beat testing every triangle.
        double leaf_cost = bounds.area() * (end - begin);
        double split_cost = bounds.area() * Bvh::kTraversalCost + best;
        if (best_bin < 0 || (split_cost >= leaf_cost && end - begin <= Bvh::kMaxLeafSize))
            return false;
        plane = lo + width * (best_bin + 1) / Bvh::kBins;
        return true;
    }

    int build(int begin, int end, int depth) {
        int index = int(nodes.size());
        nodes.push_back({});
        Box bounds;
        for (int i = begin; i < end; ++i) bounds.add(boxes[order[i]]);
        set_bounds(nodes[index], bounds);
        int axis = 0;
        double plane = 0.0;
        bool split = end - begin > 1 && depth < Bvh::kMaxDepth &&
                     find_split(begin, end, bounds, axis, plane);
        int mid = begin;
        if (split) {
            mid = int(std::partition(order.begin() + begin, order.begin() + end,
                                     [&](int t) { return centroids[t][axis] < plane; }) -
                      order.begin());
            split = mid > begin && mid < end;
        }
        if (!split && end - begin > 0xffff) {  // a leaf's count must fit: split in the middle
            mid = (begin + end) / 2;
            split = true;
        }
        if (!split) {
            nodes[index].first = begin;
            nodes[index].count = uint16_t(end - begin);
            return index;
        }
        build(begin, mid, depth + 1);
        int second = build(mid, end, depth + 1);
        nodes[index].first = second;
        nodes[index].count = 0;
        nodes[index].axis = uint16_t(axis);
        return index;
    }
};

// Inner node `i` of the built tree, with its children's children, as one node
// holding their boxes, then the inner nodes below them, depth first; returns the
// index of node i's copy.
int flatten(const std::vector<BuildNode> &built, int i, std::vector<BvhNode> &out) {
    const int index = int(out.size());
    out.emplace_back();
    BvhNode node{};
    node.axis[0] = uint8_t(built[i].axis);
    const int children[2] = {i + 1, built[i].first};
    int slot_node[4] = {-1, -1, -1, -1};  // the built node in each slot
    for (int j = 0; j < 2; ++j) {
        const BuildNode &c = built[children[j]];
        if (c.count > 0) {
            slot_node[2 * j] = children[j];
            continue;
        }
        node.axis[1 + j] = uint8_t(c.axis);
        slot_node[2 * j] = children[j] + 1, slot_node[2 * j + 1] = c.first;
    }
    for (int k = 0; k < 4; ++k) {
        for (int a = 0; a < 3; ++a) node.lo[a][k] = kInfinity, node.hi[a][k] = -kInfinity;
        if (slot_node[k] < 0) continue;
        const BuildNode &c = built[slot_node[k]];
        for (int a = 0; a < 3; ++a) node.lo[a][k] = c.lo[a], node.hi[a][k] = c.hi[a];
        node.count[k] = c.count;
        node.slots |= uint8_t(1 << k);
    }
    out[index] = node;
    for (int k = 0; k < 4; ++k)
        if (slot_node[k] >= 0)
            out[index].child[k] = built[slot_node[k]].count > 0 ? built[slot_node[k]].first
                                                                : flatten(built, slot_node[k], out);
    return index;
}

// A sphere around every triangle: centred in the root's box, out to the farthest
// vertex (a triangle lies in the hull of its vertices). Half the box's diagonal
// would do too, but for a round mesh that sphere is sqrt(3) times wider: three
// times the cross-section, through which rays would reach the BVH and grid cells
// would list it. The farthest vertex's distance is rounded up by
// kVertexDistanceRounding, so the sphere holds every vertex exactly.
BoundingSphere bounding_sphere(const TriangleSet &tris, const BuildNode &root) {
    Vec3 lo{root.lo[0], root.lo[1], root.lo[2]}, hi{root.hi[0], root.hi[1], root.hi[2]};
    const Vec3 center = (lo + hi) * 0.5;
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
    nodes_.clear();
    root_count_ = 0;
    avx_ = avx_available();
    Builder b(tris);
    // Triangles with an exactly zero cross product (collinear or repeated vertices)
    // have no plane and no normal: left out, so no ray can hit one. The watertight
    // test alone would not refuse them, since its rounded edge functions need not
    // sum to exactly zero for them.
    b.order.erase(std::remove_if(b.order.begin(), b.order.end(),
                                 [&](int t) {
                                     Vec3 v0 = tris.vertex(t, 0);
                                     Vec3 c = cross(tris.vertex(t, 1) - v0, tris.vertex(t, 2) - v0);
                                     return !(dot(c, c) > 0.0);
                                 }),
                  b.order.end());
    if (b.order.empty()) {
        tris.indices.clear();
        tris.group.clear();
        tris.normals.clear();
        return;
    }
    b.build(0, int(b.order.size()), 0);
    // Put the triangles in leaf order so each leaf is a contiguous range.
    std::vector<int32_t> indices(3 * b.order.size()), group(b.order.size());
    for (size_t i = 0; i < b.order.size(); ++i) {
        int src = b.order[i];
        for (int c = 0; c < 3; ++c) indices[3 * i + c] = tris.indices[3 * src + c];
        group[i] = tris.group[src];
    }
    tris.indices.swap(indices);
    tris.group.swap(group);
    tris.source = b.order;
    tris.compute_normals();
    // The built tree as nodes holding their children's boxes; a lone leaf as no node.
    const BuildNode &root = b.nodes[0];
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 2; ++k) root_lo_[a][k] = root.lo[a], root_hi_[a][k] = root.hi[a];
    if (root.count > 0)
        root_count_ = root.count;
    else
        flatten(b.nodes, 0, nodes_);
    nodes_.shrink_to_fit();
    bound_ = bounding_sphere(tris, root);
}

namespace {

// The triangles of one leaf in range; true once an any-hit query has its answer.
template <bool kAnyHit>
bool test_leaf(const TriangleSet &tris, const Ray &ray, const ShearedRay &sheared, int first,
               int count, Interval &range, TriangleTest test, int skip_tri, int skip_kind, int &tri,
               bool &found) {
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

// One traversal's query: what descend reads, and what it narrows and finds.
struct Query {
    const TriangleSet &tris;
    const Ray &ray;
    const SlabRay &slab;
    const ShearedRay &sheared;
    TriangleTest test;
    int skip_tri, skip_kind;
    Interval &range;
    int &tri;
    bool &found;
};

// The inner nodes from the root down, depth first; kAvx tests a node's four boxes
// in one AVX register (called only from descend_avx, where the CPU has AVX).
template <bool kAnyHit, bool kAvx>
bool descend(const BvhNode *nodes, const Query &q) {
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
    } stack[3 * (Bvh::kMaxDepth / 2 + 1) + 4];  // a node pops one and pushes at most three
    int top = 0;
    int node = 0;
    const Ray &ray = q.ray;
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
            hits = slab_hit_quad_avx(n.lo, n.hi, q.slab, q.range, entry);
        else
#endif
            hits = slab_hit_quad(n.lo, n.hi, q.slab, q.range, entry);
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
            if (test_leaf<kAnyHit>(q.tris, ray, q.sheared, n.child[next], n.count[next], q.range,
                                   q.test, q.skip_tri, q.skip_kind, q.tri, q.found))
                return true;
        }
        // Step 2: the next waiting child still nearer than the nearest hit.
        int child = -1;
        for (;;) {
            if (top == 0) return q.found;
            const Waiting w = stack[--top];
            if (!(w.entry <= q.range.hi * kSlabWiden)) continue;
            if (w.count == 0) {
                child = w.child;
                break;
            }
            if (test_leaf<kAnyHit>(q.tris, ray, q.sheared, w.child, w.count, q.range, q.test,
                                   q.skip_tri, q.skip_kind, q.tri, q.found))
                return true;
        }
        node = child;
    }
}

#if TRACER_SLAB_AVX
// descend with every call in it inlined and compiled for AVX (VEX encodings of
// the same scalar operations: no FMA, so the same roundings).
template <bool kAnyHit>
__attribute__((target("avx"), flatten)) bool descend_avx(const BvhNode *nodes, const Query &q) {
    return descend<kAnyHit, true>(nodes, q);
}
#endif

}  // namespace

template <bool kAnyHit>
bool Bvh::traverse(const TriangleSet &tris, const Ray &ray, Interval &range, TriangleTest test,
                   int skip_tri, int skip_kind, int &tri) const {
    if (nodes_.empty() && root_count_ == 0) return false;
    // The bounding sphere's margin covers the double-precision test, not the
    // tutorial's single-precision one, whose misses are part of what it shows.
    if (test == TriangleTest::kWatertight && bound_.clearly_missed_by(ray, range)) return false;
    bool found = false;
    // A tree of one leaf (a handful of triangles) skips its box: the triangle tests
    // decide alone, and the reciprocal direction is not needed.
    if (nodes_.empty()) {
        test_leaf<kAnyHit>(tris, ray, ShearedRay(ray), 0, root_count_, range, test, skip_tri,
                           skip_kind, tri, found);
        return found;
    }
    const SlabRay slab_ray(ray);
    double root_entry[2];
    if (!slab_hit_pair(root_lo_, root_hi_, slab_ray, range, root_entry)) return false;
    const ShearedRay sheared(ray);
    const Query q{tris, ray, slab_ray, sheared, test, skip_tri, skip_kind, range, tri, found};
#if TRACER_SLAB_AVX
    if (avx_) return descend_avx<kAnyHit>(nodes_.data(), q);
#endif
    return descend<kAnyHit, false>(nodes_.data(), q);
}

size_t Bvh::node_count() const {
    if (nodes_.empty()) return root_count_ > 0;
    size_t boxes = 1;  // the root's
    for (const BvhNode &n : nodes_) boxes += std::bitset<4>(n.slots).count();
    return boxes;
}

bool Bvh::avx_available() {
    const char *off = std::getenv("TRACER_NO_AVX");
    return cpu_has_avx() && !(off && *off);
}

const char *Bvh::box_test(bool avx) {
#if defined(__SSE2__)
    return avx ? "avx" : "sse2";
#else
    return avx ? "avx" : "scalar";
#endif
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
