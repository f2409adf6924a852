// Pinhole camera oriented as Mitsuba's look_at: for a camera at (0, 0, -5)
// looking at the origin with up +y, world +x lands in the LEFT half of the
// image and +y in the top half; row 0 is the top row.
#pragma once

#include <cmath>

#include "ray.h"

namespace tracer {

struct Camera {
    Vec3 position;
    Vec3 forward, left, up;  // orthonormal frame, Mitsuba's look_at
    double tan_half_fov_x;   // fov across the image width
    int width, height;       // pixels
    // Precomputed for generate(): film coordinates scale by these instead of
    // dividing by the image size per ray.
    double to_ndc_x, to_ndc_y;  // 2 / width, 2 / height
    double scale_y;             // tan_half_fov_x * height / width

    static Camera look_at(Vec3 position, Vec3 target, Vec3 up_hint, double fov_degrees, int width,
                          int height) {
        Camera c;
        c.position = position;
        c.forward = normalize(target - position);
        c.left = normalize(cross(up_hint, c.forward));
        c.up = cross(c.forward, c.left);
        c.tan_half_fov_x = std::tan(fov_degrees * M_PI / 360.0);
        c.width = width;
        c.height = height;
        c.to_ndc_x = 2.0 / width;
        c.to_ndc_y = 2.0 / height;
        c.scale_y = c.tan_half_fov_x * height / width;
        return c;
    }

    // Ray through film point (fx, fy) in pixels from the top-left corner. Its
    // direction is not unit length (1 on the axis, up to 1 / cos of the corner's
    // angle off it): every robust intersection test takes any length, and the
    // square root and division of normalising sit at the start of each sample.
    Ray generate(double fx, double fy) const {
        double sx = (1.0 - fx * to_ndc_x) * tan_half_fov_x;  // +: towards `left`
        double sy = (1.0 - fy * to_ndc_y) * scale_y;
        return Ray{position, forward + left * sx + up * sy};
    }
};

}  // namespace tracer
