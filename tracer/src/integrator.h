// The Whitted integrator: the tutorial's model of direct light from every
// point light with hard shadows and the Lambert cosine, plus one mirror ray per hit.
#pragma once

#include <cstdint>

#include "blocker_cache.h"
#include "scene.h"

namespace tracer {

// What one camera sample found: its radiance and what the per-pixel masks record.
struct PathRecord {
    Vec3 radiance;
    PrimRef first;           // kind -1 on a miss
    int first_object = -1;   // scene object of the first hit
    uint32_t shadowed = 0;   // bit i: light i occluded at the first, front-facing hit
    bool reflected = false;  // a reflected ray was traced
    // What the path met: a hash of each surface hit (kind, index, part, side) and
    // each light's visibility there. Two samples with equal signatures saw the same
    // primitives and shadows, so the radiance between them varies smoothly. Only
    // adaptive sampling reads it: 0 unless asked for.
    uint64_t signature = 0;
    uint32_t rays = 0;  // rays traced: the camera ray, shadow rays, reflected rays
};

// The paths of `count` camera rays, constructed in out[0..count) (which may be
// unconstructed storage, as a Scratch is). They start at
// scene.camera.position: the camera's direction grid (direction_grid.h) lists
// what they can meet from there, in `camera_cell` where the caller holds that list
// for all of them, else looked up per ray. Shadow rays try the blockers in
// `blockers` first, where the caller keeps them (blocker_cache.h); `signature`
// asks for PathRecord::signature. A few paths are traced together (integrator.cpp
// says why), and each record is what its ray gives alone.
void trace_paths(const Scene &scene, const Ray *camera_rays, int count,
                 const Candidates *camera_cell, bool signature, BlockerCache *blockers,
                 PathRecord *out);

}  // namespace tracer
