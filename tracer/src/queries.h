// Batch queries beyond nearest hits, for tests and the hard-case suite: what a
// shadow ray from a hit sees, and how many mirror bounces a ray survives.
#pragma once

#include <cstdint>

#include "scene.h"

namespace tracer {

// From the nearest hit of `ray`, is the segment to `light` blocked? -1 when the
// ray misses, 0 when the light is visible, 1 when something occludes it. The
// shadow ray leaves on the side the ray arrived from.
int shadow_query(const Scene &scene, const Ray &ray, Vec3 light);

// Follows mirror reflections about the geometric normal: the number of
// successive surfaces hit, up to `max_bounces` (a ray inside a closed mirror
// must reach it every time).
int bounce_query(const Scene &scene, Ray ray, int max_bounces);

}  // namespace tracer
