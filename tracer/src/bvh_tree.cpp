#include "bvh_tree.h"

#include <array>
#include <bitset>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "sampler.h"

namespace tracer {

namespace {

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
    float lo[3], hi[3];  // bounds, rounded outward from the double-precision boxes
    int32_t first;       // leaf: first primitive; inner: index of the second child
    uint16_t count;      // leaf: primitives in it (> 0); inner: 0 (first child follows)
    uint16_t axis;       // inner: the split axis
};

struct Builder {
    const std::vector<Box> &boxes;
    std::vector<Vec3> centroids;
    std::vector<int32_t> order;
    std::vector<BuildNode> nodes;

    Builder(const std::vector<Box> &b, std::vector<int32_t> o) : boxes(b), order(std::move(o)) {
        centroids.resize(boxes.size());
        for (size_t i = 0; i < boxes.size(); ++i) centroids[i] = (boxes[i].lo + boxes[i].hi) * 0.5;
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
        // Step 1: bin the primitives by centroid.
        std::array<Box, BvhTree::kBins> bin_box;
        std::array<int, BvhTree::kBins> bin_count{};
        auto bin_of = [&](int prim) {
            int b = int((centroids[prim][axis] - lo) / width * BvhTree::kBins);
            return std::clamp(b, 0, BvhTree::kBins - 1);
        };
        for (int i = begin; i < end; ++i) {
            int b = bin_of(order[i]);
            bin_count[b]++;
            bin_box[b].add(boxes[order[i]]);
        }
        // Step 2: sweep from the right to get the cost of every split plane.
        std::array<double, BvhTree::kBins> right_cost{};
        Box acc;
        int count = 0;
        for (int b = BvhTree::kBins - 1; b > 0; --b) {
            acc.add(bin_box[b]);
            count += bin_count[b];
            right_cost[b] = acc.area() * count;
        }
        acc = Box();
        count = 0;
        double best = kInfinity;
        int best_bin = -1;
        for (int b = 0; b < BvhTree::kBins - 1; ++b) {
            acc.add(bin_box[b]);
            count += bin_count[b];
            double cost = acc.area() * count + right_cost[b + 1];
            if (count > 0 && count < end - begin && cost < best) best = cost, best_bin = b;
        }
        // Step 3: split only if a box test plus the children beat testing every primitive.
        double leaf_cost = bounds.area() * (end - begin);
        double split_cost = bounds.area() * BvhTree::kTraversalCost + best;
        if (best_bin < 0 || (split_cost >= leaf_cost && end - begin <= BvhTree::kMaxLeafSize))
            return false;
        plane = lo + width * (best_bin + 1) / BvhTree::kBins;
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
        bool split = end - begin > 1 && depth < BvhTree::kMaxDepth &&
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

}  // namespace

std::vector<int32_t> BvhTree::build(const std::vector<Box> &boxes, std::vector<int32_t> order) {
    nodes_.clear();
    root_count_ = 0;
    avx_ = avx_available();
    if (order.empty()) return order;
    Builder b(boxes, std::move(order));
    b.build(0, int(b.order.size()), 0);
    // The built tree as nodes holding their children's boxes; a lone leaf as no node.
    const BuildNode &root = b.nodes[0];
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 2; ++k) root_lo_[a][k] = root.lo[a], root_hi_[a][k] = root.hi[a];
    if (root.count > 0)
        root_count_ = root.count;
    else
        flatten(b.nodes, 0, nodes_);
    nodes_.shrink_to_fit();
    return std::move(b.order);
}

size_t BvhTree::node_count() const {
    if (nodes_.empty()) return root_count_ > 0;
    size_t boxes = 1;  // the root's
    for (const BvhNode &n : nodes_) boxes += std::bitset<4>(n.slots).count();
    return boxes;
}

uint64_t BvhTree::shape_digest() const {
    uint64_t h = mix64(uint64_t(root_count_));
    auto add = [&](const void *data, size_t bytes) {
        const unsigned char *p = static_cast<const unsigned char *>(data);
        for (size_t i = 0; i < bytes; i += 8) {
            uint64_t word = 0;
            std::memcpy(&word, p + i, std::min<size_t>(8, bytes - i));
            h = mix64(h ^ word);
        }
    };
    add(root_lo_, sizeof root_lo_);
    add(root_hi_, sizeof root_hi_);
    for (const BvhNode &n : nodes_) {
        add(n.lo, sizeof n.lo), add(n.hi, sizeof n.hi), add(n.child, sizeof n.child);
        add(n.count, sizeof n.count), add(n.axis, sizeof n.axis), add(&n.slots, 1);
    }
    return h;
}

bool BvhTree::avx_available() {
    const char *off = std::getenv("TRACER_NO_AVX");
    return cpu_has_avx() && !(off && *off);
}

const char *BvhTree::box_test(bool avx) {
#if defined(__SSE2__)
    return avx ? "avx" : "sse2";
#else
    return avx ? "avx" : "scalar";
#endif
}

}  // namespace tracer
