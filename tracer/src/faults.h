// Planted faults: a testing aid that breaks one thing on purpose so that the
// conformance suite can be shown to fail. Set only through the Python API's
// `faults` argument, never from a scene file; a run that sets one says so.
#pragma once

namespace tracer {

struct Faults {
    bool flip_winding = false;           // triangle normals reversed
    bool no_inverse_square = false;      // direct light without its 1/r^2
    bool half_pixel_camera = false;      // camera rays shifted half a pixel right
    int shadow_ignores_kind = -1;        // a primitive kind code shadow rays skip
    bool wrong_cylinder_axis = false;    // infinite cylinders along the next axis
    bool unmirrored_reflection = false;  // reflected ray continues straight on
    double light_scale = 1.0;            // every light's intensity multiplied
};

}  // namespace tracer
