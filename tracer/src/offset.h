// Where a spawned ray (shadow or reflected) starts: off the surface, on the
// side it leaves towards, so it cannot hit the surface it starts on.
#pragma once

#include "vec3.h"

namespace tracer {

// Offset along the normal relative to the hit point's magnitude. The hit point
// is first projected onto its surface, which leaves an error of a few ulps of
// its largest coordinate (~1e-16 relative in double); 1e-9 clears that by seven
// orders of magnitude while staying far below the size of anything a scene
// places at that distance. The floor of 1 keeps points near the origin from
// getting a vanishing offset.
constexpr double kRelativeOffset = 1e-9;

inline Vec3 offset_origin(Vec3 p, Vec3 n, Vec3 dir) {
    double eps = kRelativeOffset * std::max(1.0, max_abs_component(p));
    return dot(n, dir) >= 0 ? p + n * eps : p - n * eps;
}

// Shadow segments end this fraction of their length before the light, so the
// light's own position is excluded (the open segment) while an occluder closer
// to the light than 1e-9 of the distance is the only one that can be missed.
constexpr double kShadowSegmentEnd = 1.0 - 1e-9;

}  // namespace tracer
