// The direct-light term of the model at one hit, light by light: Lambert's cosine,
// the 1 / (pi r^2) falloff and the hard shadow of the segment to the light.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "blocker_cache.h"
#include "scene.h"
#include "spawn.h"

namespace tracer {

// Direct light from light i at a front-side hit p with shading normal n, added to
// `sum` unless the light faces away from p or its open segment to p is occluded
// (then bit i of `blocked` is set). r^2 is bounded below by floor^2 (light_floor).
TRACER_INLINE void light_term(const Scene &scene, int i, PrimRef hit, Vec3 p, Vec3 n, double floor,
                              Vec3 &sum, uint32_t &blocked, uint32_t &traced,
                              BlockerCache *blockers) {
    const Faults &f = scene.faults;
    const PointLight &light = scene.lights[i];
    Vec3 to_light = light.position - p;
    double r2 = std::max(dot(to_light, to_light), floor * floor);
    double cos_theta = dot(n, to_light) / std::sqrt(r2);
    if (!(cos_theta > 0.0)) return;  // facing away: no light, no shadow ray
    // Step 1: the shadow segment from just off the surface to just before the
    // light, unless the scene holds nothing that could block it.
    if (scene.settings.shadow_rays) {
        Spawned shadow = spawn_segment(scene, hit, p, n, light.position);
        ++traced;
        // Every segment ends at the light: its grid lists what can lie on it.
        Candidates only;
        const bool listed =
            !scene.light_grids.empty() && scene.light_grids[i].candidates(-shadow.ray.d, only);
        if (scene.occluded(shadow.ray, shadow.range, shadow.skip, shadow.clear_of_triangles,
                           listed ? &only : nullptr, blockers ? &blockers->triangle[i] : nullptr)) {
            blocked |= 1u << i;
            return;
        }
    }
    // Step 2: Lambert's cosine, with the radiometric 1 / (pi r^2) unless falloff = none.
    double falloff = 1.0;
    if (scene.settings.inverse_square)
        falloff = f.no_inverse_square ? 1.0 / M_PI : 1.0 / (M_PI * r2);
    sum += light.intensity * (cos_theta * falloff * f.light_scale);
}

// A light closer to the surface than a spawned ray's offset sits on it: its
// distance is floored there, so 1 / r^2 stays finite (a light at the hit point
// would otherwise give infinite radiance).
inline double light_floor(Vec3 p) { return kRelativeOffset * std::max(1.0, max_abs_component(p)); }

}  // namespace tracer
