// Candidate primitives by direction from one point, for the rays that all pass
// through it: camera rays start at the camera, and every shadow segment of a
// light ends at that light. A cube map of cells around the point lists, per cell,
// the primitives (spheres, finite cylinders, the triangles' BVH by their bounding
// spheres, and infinite cylinders) that reach into the cell's pyramid; a ray
// through the point in a cell's direction can meet no other. This is Haines and
// Greenberg's light buffer (1986), kept conservative: a primitive left out of a
// cell is one that the double-precision test would have missed on every ray of
// the cell, so the images do not change. Planes are never culled.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "cylinder.h"

namespace tracer {

// One cell's candidates: `spheres` sphere indices from `first` in the grid's id
// list, then `cylinders` finite-cylinder and `infinite` infinite-cylinder
// indices, and whether the BVH can be met.
struct GridCell {
    uint32_t first = 0;
    uint16_t spheres = 0, cylinders = 0, infinite = 0;
    bool triangles = false;
};

// What a query tests of the cullable primitives: a grid cell's, whose ids start
// at `ids` (the cell's first). Two pointers, written by every camera, shadow and
// mirror lookup: the lists' own pointers and counts, copied out, were seven
// stores per lookup that the query then loaded back.
struct Candidates {
    const int32_t *ids;
    const GridCell *cell;

    const int32_t *spheres() const { return ids; }
    const int32_t *cylinders() const { return ids + cell->spheres; }
    const int32_t *infinite() const { return cylinders() + cell->cylinders; }
    int sphere_count() const { return cell->spheres; }
    int cylinder_count() const { return cell->cylinders; }
    int infinite_count() const { return cell->infinite; }
    bool triangles() const { return cell->triangles; }
};

// The cullable bounds a grid lists: spheres, finite cylinders by their bounding
// spheres, infinite cylinders, and the triangles' bounding sphere if any.
struct GridBounds {
    std::vector<BoundingSphere> spheres, cylinders;
    std::vector<InfiniteCylinder> infinite;
    std::optional<BoundingSphere> triangles;

    // The same bounds, each radius grown by `reach`.
    GridBounds widened(double reach) const {
        GridBounds out = *this;
        for (auto *set : {&out.spheres, &out.cylinders})
            for (BoundingSphere &b : *set) b.radius += reach;
        for (InfiniteCylinder &c : out.infinite) c.radius += reach;
        if (out.triangles) out.triangles->radius += reach;
        return out;
    }

    // Calls f with the distance from p to the far side of each bound (of an
    // infinite cylinder, across its axis).
    template <typename F>
    void for_each_far_side(Vec3 p, F f) const {
        for (const auto *set : {&spheres, &cylinders})
            for (const BoundingSphere &b : *set) f(b.radius + length(b.center - p));
        for (const InfiniteCylinder &c : infinite) f(c.radius + length(c.across(p)));
        if (triangles) f(triangles->radius + length(triangles->center - p));
    }
};

class DirectionGrid {
  public:
    // Cells along each edge of a cube face: 6 x 32 x 32 cells of about 3 degrees.
    static constexpr int kCells = 32;
    // Each cell's edges are pushed out by this much in face coordinates (from -1 to
    // 1), so that the rounding of a ray's cell lookup (a few 1e-16) always lands
    // in a cell whose pyramid holds the ray.
    static constexpr double kCellInflation = 1e-9;
    // The most cullable analytic primitives (spheres, finite and infinite
    // cylinders) a grid takes: its build tests each in every cell (6 x kCells^2),
    // about 0.1 s per grid for 2,000 (one thread, this project's 2-core VM: 2,000
    // spheres and 4 lights build in 0.22 s, with 32 lights in 1.2 s), which the
    // 1080p render of such a scene repays many times over (python -m
    // harness.speed_targets). tracer/plan.py reads it (_core.GRID_MAX_PRIMITIVES).
    static constexpr int kMaxPrimitives = 2048;
    // How far, relative to its length, a rounded shadow ray's end can lie from the
    // light: o + (L - o) rounds once per component, sqrt(3) x 2^-53.
    static constexpr double kEndRounding = 1.93e-16;

    DirectionGrid() = default;

    // The grid around `apex`. With `far_end`, rays end at the apex instead of
    // starting there (shadow segments, d = apex - o rounded): a ray is then looked
    // up only while the rounding of its end stays under half the cull margin.
    DirectionGrid(Vec3 apex, const GridBounds &bounds, bool far_end);

    bool empty() const { return cells_.empty(); }

    // The candidates of the cell of direction d from the apex (for far-end grids,
    // the ray's direction negated); false where the grid cannot vouch for the
    // ray: an empty grid, a zero or non-finite direction, a ray too long for the
    // cull margin.
    // Inlined into the integrator: it runs for every camera and shadow ray, and
    // called it passed its result through memory.
    TRACER_INLINE bool candidates(Vec3 d, Candidates &out) const {
        const GridCell *c = cell_of(d);
        if (c) fill(*c, out);
        return c;
    }

    // The candidates for every ray whose direction lies in the convex cone of the
    // `count` directions `corners`: their common cell's, where all fall in one.
    // A cell's pyramid is convex, so it holds every direction between its corners,
    // and the rounding of a ray computed between them (a few 1e-16 of its length)
    // stays far inside the cell's kCellInflation. For rays that start at the apex.
    bool candidates_of_cone(const Vec3 *corners, int count, Candidates &out) const {
        const GridCell *c = count > 0 ? cell_of(corners[0]) : nullptr;
        for (int i = 1; c && i < count; ++i)
            if (cell_of(corners[i]) != c) return false;
        if (!c) return false;
        fill(*c, out);
        return true;
    }

  private:
    TRACER_INLINE void fill(const GridCell &c, Candidates &out) const {
        out = {ids_.data() + c.first, &c};
    }

    // Face 2a + (d_a < 0) for the dominant axis a; on it u runs along axis a + 1
    // and v along a + 2 (mod 3), as cell_half_spaces (direction_grid.cpp) has them.
    TRACER_INLINE const GridCell *cell_of(Vec3 d) const {
        const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
        double m, du, dv;
        int face;
        if (ax >= ay && ax >= az)
            m = ax, du = d.y, dv = d.z, face = d.x < 0.0;
        else if (ay >= az)
            m = ay, du = d.z, dv = d.x, face = 2 + (d.y < 0.0);
        else
            m = az, du = d.x, dv = d.y, face = 4 + (d.z < 0.0);
        if (!(m > 0.0 && m <= max_span_)) return nullptr;
        const double scale = 0.5 * kCells / m;
        // |du|, |dv| <= m, so u and v lie in [0, kCells] up to an ulp (the clamp
        // below takes kCells to the last cell); only NaN fails this.
        const double u = du * scale + 0.5 * kCells, v = dv * scale + 0.5 * kCells;
        if (!(u >= 0.0 && v >= 0.0)) return nullptr;
        const int iu = std::min(int(u), kCells - 1), iv = std::min(int(v), kCells - 1);
        return &cells_[(face * kCells + iv) * kCells + iu];
    }

    std::vector<GridCell> cells_;
    std::vector<int32_t> ids_;
    double max_span_ = 0.0;  // largest |d|_inf a lookup vouches for; none in an empty grid
};

}  // namespace tracer
