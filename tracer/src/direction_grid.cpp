#include "direction_grid.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tracer {

namespace {

// The rectangle of one cell on its cube face, inflated by kCellInflation: the
// face's axis direction ea (outwards), the directions eu and ev across it, and
// the cell's bounds u[0..1], v[0..1] in face coordinates (from -1 to 1).
struct CellFrame {
    Vec3 ea, eu, ev;
    double u[2], v[2];
};
CellFrame cell_frame(int face, int iu, int iv) {
    const int a = face / 2;
    const double width = 2.0 / DirectionGrid::kCells, e = DirectionGrid::kCellInflation;
    return {axis_vector(a, face % 2 ? -1.0 : 1.0),
            axis_vector((a + 1) % 3, 1.0),
            axis_vector((a + 2) % 3, 1.0),
            {-1.0 + iu * width - e, -1.0 + (iu + 1) * width + e},
            {-1.0 + iv * width - e, -1.0 + (iv + 1) * width + e}};
}

// The five half-spaces through the apex whose intersection is the cell's
// pyramid: in front of the face, and between the cell's edges in u and in v.
// Normals point inwards; they need not be unit.
std::array<Vec3, 5> cell_half_spaces(const CellFrame &f) {
    // A direction w lies in the cell when s w_a > 0 and u0 <= w_u / (s w_a) <= u1,
    // and likewise in v: five linear conditions n . w >= 0.
    return {f.ea, f.eu - f.ea * f.u[0], f.ea * f.u[1] - f.eu, f.ev - f.ea * f.v[0],
            f.ea * f.v[1] - f.ev};
}

// The four edge directions of the cell's pyramid: ea + u eu + v ev at the
// corners of its rectangle.
std::array<Vec3, 4> cell_edges(const CellFrame &f) {
    std::array<Vec3, 4> edges;
    for (int k = 0; k < 4; ++k) edges[k] = f.ea + f.eu * f.u[k & 1] + f.ev * f.v[k >> 1];
    return edges;
}

// The two coordinates of w across a cylinder's axis.
struct Across {
    double p, q;
};
Across across(Vec3 w, const InfiniteCylinder &c) { return {w[c.u()], w[c.v()]}; }
double cross(Across a, Across b) { return a.p * b.q - a.q * b.p; }

// Whether hypot(x, y) <= r, as std::hypot decides it, calling it only where the
// sum of squares is within 1e-12 of r^2 (hypot rounds within an ulp): the grid
// build tested every cell edge of every cylinder, and hypot was a fifth of it.
// (Squares far from under- and overflow only; else hypot decides alone.)
bool within(double x, double y, double r) {
    const double s = x * x + y * y, r2 = r * r;
    if (r2 > 1e-280 && r2 < 1e280 && s < 1e280) {
        if (s <= r2 * (1.0 - 1e-12)) return true;
        if (s > r2 * (1.0 + 1e-12)) return false;
    }
    return std::hypot(x, y) <= r;
}

// An infinite cylinder as a grid's build tests it: its disc's centre across the
// axis, from the apex, and its radius with BoundingSphere's slack.
struct Disc {
    Across c;
    double reach;
};
Disc disc_of(const InfiniteCylinder &b, Vec3 apex) {
    const Across c = across(b.center - apex, b);
    return {c, b.radius + BoundingSphere::kSlack * (b.radius + std::hypot(c.p, c.q))};
}

// Whether an infinite cylinder (its disc `d`) reaches into a pyramid with these
// edges. The cylinder is the same all along its axis, so it meets the pyramid
// exactly where the pyramid's shadow across the axis, the 2D cone of its
// projected edges, meets the cylinder's disc: where the disc's centre lies in
// that cone or within its reach of one of its edge rays.
bool reaches_across(const std::array<Vec3, 4> &edges, const InfiniteCylinder &b, const Disc &d) {
    const Across c = d.c;
    const double reach = d.reach;
    Across q[4];
    for (int k = 0; k < 4; ++k) q[k] = across(edges[k], b);
    // Step 1: the centre inside the cone of some pair of edges (in 2D any point of
    // a cone lies in the cone of two of its generators): c left of q_i, right of
    // q_j, with q_j left of q_i. (cross(c, q) is exactly -cross(q, c).)
    double side[4];
    for (int i = 0; i < 4; ++i) side[i] = cross(q[i], c);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (side[i] >= 0.0 && side[j] <= 0.0 && cross(q[i], q[j]) > 0.0) return true;
    // Step 2: else the nearest point of the cone is on an edge ray.
    for (const Across &e : q) {
        const double ee = e.p * e.p + e.q * e.q;
        const double t = ee > 0.0 ? std::max(0.0, (c.p * e.p + c.q * e.q) / ee) : 0.0;
        if (within(c.p - t * e.p, c.q - t * e.q, reach)) return true;
    }
    return false;
}

// A bound as a grid's build tests it: its centre from the apex, and its radius
// with BoundingSphere's slack.
struct Reach {
    Vec3 w;
    double reach;
};
Reach reach_of(const BoundingSphere &b, Vec3 apex) {
    const Vec3 w = b.center - apex;
    return {w, b.radius + BoundingSphere::kSlack * (b.radius + length(w))};
}

// A cell's half-spaces with their normals' lengths, computed once per cell.
struct HalfSpaces {
    std::array<Vec3, 5> n;
    double length[5];
};

// Whether a bound reaches into every half-space. It is tested against each on its
// own (never a false miss, sometimes a false hit at a pyramid's edge).
bool reaches(const HalfSpaces &h, const Reach &b) {
    for (int k = 0; k < 5; ++k)
        if (dot(h.n[k], b.w) < -b.reach * h.length[k]) return false;
    return true;
}

}  // namespace

DirectionGrid::DirectionGrid(Vec3 apex, const GridBounds &bounds, bool far_end) {
    // Step 1: for rays ending at the apex, the longest ray whose rounded end stays
    // within half the smallest cull margin of the apex; rays from it are exact.
    max_span_ = kInfinity;
    if (far_end) {
        double nearest = kInfinity;
        bounds.for_each_far_side(apex, [&](double d) { nearest = std::min(nearest, d); });
        max_span_ = 0.5 * BoundingSphere::kSlack * nearest / kEndRounding;
    }
    // Step 2: what each primitive brings to every cell's test.
    auto reaches_from_apex = [&](const std::vector<BoundingSphere> &set) {
        std::vector<Reach> out;
        for (const BoundingSphere &b : set) out.push_back(reach_of(b, apex));
        return out;
    };
    const std::vector<Reach> sphere_reach = reaches_from_apex(bounds.spheres),
                             cylinder_reach = reaches_from_apex(bounds.cylinders);
    const std::vector<InfiniteCylinder> &infinite = bounds.infinite;
    std::vector<Disc> discs;
    for (const InfiniteCylinder &c : infinite) discs.push_back(disc_of(c, apex));
    const bool triangles = bounds.triangles.has_value();
    const Reach triangle_reach = triangles ? reach_of(*bounds.triangles, apex) : Reach{};
    // Step 3: every cell's candidates, spheres, finite then infinite cylinders, each
    // in index order (the order the full loops test them in, so ties resolve as
    // they do there).
    cells_.resize(6 * kCells * kCells);
    for (int face = 0; face < 6; ++face)
        for (int iv = 0; iv < kCells; ++iv)
            for (int iu = 0; iu < kCells; ++iu) {
                const CellFrame frame = cell_frame(face, iu, iv);
                HalfSpaces h{cell_half_spaces(frame), {}};
                for (int k = 0; k < 5; ++k) h.length[k] = length(h.n[k]);
                const auto edges = cell_edges(frame);
                auto list = [&](const std::vector<Reach> &bounds, uint16_t &count) {
                    for (int i = 0; i < int(bounds.size()); ++i)
                        if (reaches(h, bounds[i])) ids_.push_back(i), ++count;
                };
                GridCell &cell = cells_[(face * kCells + iv) * kCells + iu];
                cell.first = uint32_t(ids_.size());
                list(sphere_reach, cell.spheres);
                list(cylinder_reach, cell.cylinders);
                for (int i = 0; i < int(infinite.size()); ++i)
                    if (reaches_across(edges, infinite[i], discs[i]))
                        ids_.push_back(i), ++cell.infinite;
                cell.triangles = triangles && reaches(h, triangle_reach);
            }
}

}  // namespace tracer
