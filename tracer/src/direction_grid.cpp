#include "direction_grid.h"

#include <algorithm>
#include <array>

namespace tracer {

namespace {

// The five half-spaces through the apex whose intersection is one cell's pyramid
// (inflated by kCellInflation): in front of the face, and between the cell's
// edges in u and in v. Normals point inwards; they need not be unit.
std::array<Vec3, 5> cell_half_spaces(int face, int iu, int iv) {
    const int a = face / 2;
    const double s = face % 2 ? -1.0 : 1.0;
    const double width = 2.0 / DirectionGrid::kCells, e = DirectionGrid::kCellInflation;
    const double u0 = -1.0 + iu * width - e, u1 = -1.0 + (iu + 1) * width + e;
    const double v0 = -1.0 + iv * width - e, v1 = -1.0 + (iv + 1) * width + e;
    const Vec3 ea = axis_vector(a, s), eu = axis_vector((a + 1) % 3, 1.0),
               ev = axis_vector((a + 2) % 3, 1.0);
    // A direction w lies in the cell when s w_a > 0 and u0 <= w_u / (s w_a) <= u1,
    // and likewise in v: five linear conditions n . w >= 0.
    return {ea, eu - ea * u0, ea * u1 - eu, ev - ea * v0, ea * v1 - ev};
}

// Whether a bound, its centre at w from the apex, reaches into every half-space.
// It is tested against each on its own (never a false miss, sometimes a false
// hit at a pyramid's edge), with BoundingSphere's slack on its radius.
bool reaches(const std::array<Vec3, 5> &half_spaces, Vec3 w, double radius) {
    const double reach = radius + BoundingSphere::kSlack * (radius + length(w));
    for (const Vec3 &n : half_spaces)
        if (dot(n, w) < -reach * length(n)) return false;
    return true;
}

}  // namespace

DirectionGrid::DirectionGrid(Vec3 apex, const std::vector<BoundingSphere> &spheres,
                             const std::vector<BoundingSphere> &cylinders,
                             const BoundingSphere *triangles, bool far_end) {
    // Step 1: for rays ending at the apex, the longest ray whose rounded end stays
    // within half the smallest cull margin of the apex; rays from it are exact.
    max_span_ = kInfinity;
    if (far_end) {
        double nearest = kInfinity;
        for (const auto *set : {&spheres, &cylinders})
            for (const BoundingSphere &b : *set)
                nearest = std::min(nearest, b.radius + length(b.center - apex));
        if (triangles)
            nearest = std::min(nearest, triangles->radius + length(triangles->center - apex));
        max_span_ = 0.5 * BoundingSphere::kSlack * nearest / kEndRounding;
    }
    // Step 2: every cell's candidates, spheres then cylinders in index order (the
    // order the full loops test them in, so ties resolve as they do there).
    cells_.resize(6 * kCells * kCells);
    for (int face = 0; face < 6; ++face)
        for (int iv = 0; iv < kCells; ++iv)
            for (int iu = 0; iu < kCells; ++iu) {
                const auto half_spaces = cell_half_spaces(face, iu, iv);
                auto meets = [&](const BoundingSphere &b) {
                    return reaches(half_spaces, b.center - apex, b.radius);
                };
                auto list = [&](const std::vector<BoundingSphere> &bounds, uint16_t &count) {
                    for (int i = 0; i < int(bounds.size()); ++i)
                        if (meets(bounds[i])) ids_.push_back(i), ++count;
                };
                GridCell &cell = cells_[(face * kCells + iv) * kCells + iu];
                cell.first = uint32_t(ids_.size());
                list(spheres, cell.spheres);
                list(cylinders, cell.cylinders);
                cell.triangles = triangles && meets(*triangles);
            }
}

}  // namespace tracer
