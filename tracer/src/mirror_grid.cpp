#include "mirror_grid.h"

#include <algorithm>

namespace tracer {

MirrorGrid::MirrorGrid(const Plane &plane, Vec3 camera, const GridBounds &bounds) {
    // Step 1: the camera's image across the plane (unit normal n, offset d).
    image_ = camera - plane.n * (2.0 * (dot(plane.n, camera) + plane.d));
    // Step 2: how far the scene extends around the image, the camera included,
    // which sets the reach and bounds where a vouched-for ray may start.
    double extent = std::max(1.0, length(camera - image_));
    bounds.for_each_far_side(image_, [&](double d) { extent = std::max(extent, d); });
    const double reach = kRelativeReach * extent;
    origins_ = kOriginRange * extent;
    check_ = 0.5 * reach;
    // Step 3: the grid around the image over every bound widened by the reach.
    grid_ = DirectionGrid(image_, bounds.widened(reach), false);
}

}  // namespace tracer
