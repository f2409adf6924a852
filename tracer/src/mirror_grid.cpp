#include "mirror_grid.h"

#include <algorithm>

namespace tracer {

MirrorGrid::MirrorGrid(const Plane &plane, Vec3 camera, const std::vector<BoundingSphere> &spheres,
                       const std::vector<BoundingSphere> &cylinders,
                       const std::vector<InfiniteCylinder> &infinite,
                       const BoundingSphere *triangles) {
    // Step 1: the camera's image across the plane (unit normal n, offset d).
    image_ = camera - plane.n * (2.0 * (dot(plane.n, camera) + plane.d));
    // Step 2: how far the scene extends around the image, the camera included,
    // which sets the reach and bounds where a vouched-for ray may start.
    double extent = std::max(1.0, length(camera - image_));
    auto extend = [&](const BoundingSphere &b) {
        extent = std::max(extent, length(b.center - image_) + b.radius);
    };
    for (const auto *set : {&spheres, &cylinders})
        for (const BoundingSphere &b : *set) extend(b);
    for (const InfiniteCylinder &c : infinite)
        extent = std::max(extent, length(c.across(image_)) + c.radius);
    if (triangles) extend(*triangles);
    const double reach = kRelativeReach * extent;
    origins_ = kOriginRange * extent;
    check_ = 0.5 * reach;
    // Step 3: the grid around the image over every bound widened by the reach.
    auto widened = [&](std::vector<BoundingSphere> bounds) {
        for (BoundingSphere &b : bounds) b.radius += reach;
        return bounds;
    };
    std::vector<InfiniteCylinder> wide_infinite = infinite;
    for (InfiniteCylinder &c : wide_infinite) c.radius += reach;
    BoundingSphere wide_triangles = triangles ? *triangles : BoundingSphere{};
    wide_triangles.radius += reach;
    grid_ = DirectionGrid(image_, widened(spheres), widened(cylinders), wide_infinite,
                          triangles ? &wide_triangles : nullptr, false);
}

}  // namespace tracer
