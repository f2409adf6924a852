#include "integrator.h"

#include <cmath>
#include <new>

#include "direct_light.h"
#include "sampler.h"
#include "scratch.h"
#include "spawn.h"
#include "trace_path.h"

namespace tracer {

namespace {

// One path between the steps of trace_lanes.
struct Lane {
    PathRecord rec;
    Vec3 throughput{1, 1, 1};
    // The ray of each bounce: the camera's, read where the caller built it (a copy
    // here was read back in wider pieces than it was written: a failed store
    // forward per sample), then each reflected one.
    const Ray *bounce = nullptr;
    Interval range{0.0, kInfinity};
    PrimRef skip;
    // The reflected ray, written only when one is spawned: a Spawned's members
    // zero themselves, ten stores per sample that most paths never read.
    Scratch<Spawned, 1> next;
    bool live = true;
    // This bounce's hit and shading frame.
    PrimRef hit;
    const Material *material = nullptr;
    Vec3 p, n;
    bool lit = false;      // direct light is gathered here
    Vec3 light;            // its sum over the lights
    uint32_t blocked = 0;  // bit i: light i's shadow ray was blocked
};

// Paths traced together. Measured on showcase-640 at 16 spp, one thread, best of
// three, cycling through the builds: one path at a time 610 ms, 2 lanes 562, 4
// lanes 545, 8 lanes 568 (more lanes hold more state than the registers and the
// window take).
constexpr int kLanes = 4;

// The paths of N camera rays, bounce by bounce and, within a bounce, step by step
// for every path before the next step: the paths are independent, so the core's
// out-of-order window overlaps one path's chains of square roots and divisions
// with another's work (one path at a time leaves them exposed). Each path does
// exactly the arithmetic it did alone, so the records do not depend on N.
template <int N>
void trace_lanes(const Scene &scene, const Ray *camera_rays, const Candidates *camera_cell,
                 bool signature, BlockerCache *blockers, PathRecord *out) {
    Lane lanes[N];
    for (int l = 0; l < N; ++l) lanes[l].bounce = &camera_rays[l];
    for (int depth = 0;; ++depth) {
        bool any = false;
        // Step 1: nearest hits; a miss ends its path with the background (after a
        // reflection too).
        for (Lane &lane : lanes) {
            if (!lane.live) continue;
            PathRecord &rec = lane.rec;
            const Ray &ray = *lane.bounce;
            ++rec.rays;
            // Camera rays start at the camera: its grid lists what they can meet.
            Candidates only;
            const Candidates *listed = nullptr;
            // Reflections of it off a mirror plane pass by the camera's image: that
            // plane's mirror grid lists what they can meet (mirror_grid.h).
            if (depth == 0)
                listed = camera_cell
                             ? camera_cell
                             : (scene.camera_grid.candidates(ray.d, only) ? &only : nullptr);
            else if (depth == 1 && rec.first.kind == kPlane && !scene.mirror_grids.empty())
                listed =
                    scene.mirror_grids[rec.first.index].candidates(ray, only) ? &only : nullptr;
            double t;
            PrimRef hit;
            if (!scene.intersect(ray, lane.range, t, hit, lane.skip, listed)) {
                rec.radiance += lane.throughput * scene.settings.background;
                if (signature) rec.signature = mix64(rec.signature ^ 0x5bd1e995u);  // the miss
                lane.live = false;
                continue;
            }
            // Step 2: shading frame. One-sided back faces are black and reflect
            // nothing; two-sided ones face the viewer (so max(0, n.l) holds on both sides).
            const PrimInfo &info = scene.info_of(hit);
            if (depth == 0) rec.first = hit, rec.first_object = info.object;
            const Material &m = scene.materials[info.material];
            Vec3 p = hit_point(scene, hit, ray, t);
            Vec3 n = scene.normal(hit, p);
            bool back = dot(n, ray.d) > 0.0;
            if (signature) {
                uint64_t event = uint64_t(hit.kind) | uint64_t(hit.part) << 4 |
                                 uint64_t(back) << 6 | uint64_t(uint32_t(hit.index)) << 8;
                rec.signature = mix64(rec.signature ^ event);
            }
            if (back) {
                if (!m.two_sided) {
                    lane.live = false;
                    continue;
                }
                n = -n;
            }
            lane.hit = hit, lane.material = &m, lane.p = p, lane.n = n;
            // On a surface that shows no direct light (black, or a perfect mirror)
            // its shadows are invisible: past the first hit, where no mask records
            // them, they are not traced (the term they would add is exactly zero).
            lane.lit = m.shows_direct_light() || depth == 0;
            lane.light = Vec3{}, lane.blocked = 0;
            any = true;
        }
        if (!any) break;
        // Step 3: direct light from every point light, light by light for every path.
        // (light_floor is recomputed per light: kept in the Lane it was 3% slower.)
        const int lights = int(scene.lights.size());
        for (int i = 0; i < lights; ++i)
            for (Lane &lane : lanes)
                if (lane.live && lane.lit)
                    light_term(scene, i, lane.hit, lane.p, lane.n, light_floor(lane.p), lane.light,
                               lane.blocked, lane.rec.rays, blockers);
        // Step 4: the light's term, its shadows in the signature and the mask, and
        // one mirror ray unless the path has hit max_depth surfaces.
        for (Lane &lane : lanes) {
            if (!lane.live) continue;
            PathRecord &rec = lane.rec;
            const Material &m = *lane.material;
            const bool shows = m.shows_direct_light();
            const uint32_t shadowed = lane.blocked;  // 0 where not lit: no light was tried
            if (lane.lit) rec.radiance += lane.throughput * (lane.light * m.color * (1.0 - m.k));
            if (shows && signature) rec.signature = mix64(rec.signature ^ shadowed);
            if (depth == 0) rec.shadowed = shadowed;
            if (!(m.k > 0.0) || depth + 1 >= scene.settings.max_depth) {
                lane.live = false;
                continue;
            }
            const Ray &ray = *lane.bounce;
            Vec3 d = normalize(ray.d);
            Vec3 r = scene.faults.unmirrored_reflection ? d : d - lane.n * (2.0 * dot(d, lane.n));
            lane.throughput = lane.throughput * m.mirror_color * m.k;
            const Spawned &spawned =
                lane.next.set(0, spawn_towards(scene, lane.hit, lane.p, lane.n, r));
            lane.bounce = &spawned.ray, lane.range = spawned.range, lane.skip = spawned.skip;
            rec.reflected = true;
        }
    }
    for (int l = 0; l < N; ++l) new (&out[l]) PathRecord(lanes[l].rec);
}

}  // namespace

void trace_paths(const Scene &scene, const Ray *camera_rays, int count,
                 const Candidates *camera_cell, bool signature, BlockerCache *blockers,
                 PathRecord *out) {
    if (scene.settings.specification) {  // the model's own statement, one ray at a time
        for (int k = 0; k < count; ++k) new (&out[k]) PathRecord(trace_path(scene, camera_rays[k]));
        return;
    }
    int i = 0;
    for (; i + kLanes <= count; i += kLanes)
        trace_lanes<kLanes>(scene, camera_rays + i, camera_cell, signature, blockers, out + i);
    for (; i + 2 <= count; i += 2)
        trace_lanes<2>(scene, camera_rays + i, camera_cell, signature, blockers, out + i);
    for (; i < count; ++i)
        trace_lanes<1>(scene, camera_rays + i, camera_cell, signature, blockers, out + i);
}

}  // namespace tracer
