// Candidates for the rays a mirror plane reflects from camera rays. Geometrically
// every such ray lies on a line through the camera's mirror image across the
// plane, so a direction grid around that image (direction_grid.h) lists what it
// can meet. A computed ray passes only near the image (the hit point rounds, and
// the ray starts an offset off the plane), so the grid's bounds are widened by
// a reach, and a ray takes the grid's list only if it passes within half that
// reach of the image, starting beyond it and not too far from it: then the ray is the translate, by
// less than the reach, of part of a ray from the image in its own direction, and whatever it can
// meet that ray can meet within the reach. Any other ray (a deeper bounce, a ray far out on the
// plane) is simply not vouched for, so the images do not change.
#pragma once

#include "direction_grid.h"
#include "plane.h"

namespace tracer {

class MirrorGrid {
  public:
    // The reach, relative to the scene's extent around the image (at least 1):
    // spawned rays start 1e-9 of their hit point's magnitude off the plane
    // (offset.h) and their hit points round at 1e-16; 1e-6 is a thousand times
    // the offset, and widens each bound by a millionth of the scene.
    static constexpr double kRelativeReach = 1e-6;
    // How far from the image, in scene extents, a vouched-for ray may start. Its
    // own test rounds at 1e-9 of its distances (BoundingSphere::kSlack), at most
    // about 1e-9 x (100 sqrt(3) + 2) < 2e-7 extents, inside the half reach (5e-7)
    // the check leaves; and its offset off the plane stays under 1e-7 extents.
    static constexpr double kOriginRange = 100.0;

    MirrorGrid() = default;

    // The grid for reflections off `plane` of rays from `camera`, over the same
    // bounds a camera grid takes.
    MirrorGrid(const Plane &plane, Vec3 camera, const GridBounds &bounds);

    // The candidates of `ray`, where it passes close enough to the image; false
    // where the grid cannot vouch for it.
    bool candidates(const Ray &ray, Candidates &out) const {
        const Vec3 w = ray.o - image_;
        if (!(max_abs_component(w) <= origins_) || !(dot(w, ray.d) >= 0.0)) return false;
        const Vec3 off = cross(w, ray.d);  // |w x d| / |d|: the image's distance from the line
        if (!(dot(off, off) <= check_ * check_ * dot(ray.d, ray.d))) return false;
        return grid_.candidates(ray.d, out);
    }

  private:
    DirectionGrid grid_;
    Vec3 image_;            // the camera mirrored across the plane
    double origins_ = 0.0;  // farthest a ray may start from the image, per coordinate
    double check_ = 0.0;    // half the reach: how near the image a ray must pass
};

}  // namespace tracer
