#include "integrator.h"

#include <cmath>
#include <new>

#include "sampler.h"
#include "spawn.h"

namespace tracer {

namespace {

// Direct light at a front-side hit p with shading normal n, from every light whose
// open segment to p is unoccluded. Sets bit i of `shadowed` for an occluded light i.
Vec3 direct_light(const Scene &scene, PrimRef hit, Vec3 p, Vec3 n, const Material &m,
                  uint32_t &shadowed, uint32_t &rays, BlockerCache *blockers) {
    Vec3 sum;
    const Faults &f = scene.faults;
    // The arrays are read once: the compiler cannot tell that the stores below
    // leave them alone, and took their sizes afresh on every light.
    const PointLight *lights = scene.lights.data();
    const int count = int(scene.lights.size());
    const DirectionGrid *grids = scene.light_grids.empty() ? nullptr : scene.light_grids.data();
    // A light closer to the surface than a spawned ray's offset sits on it: its
    // distance is floored there, so 1 / r^2 stays finite (a light at the hit point
    // would otherwise give infinite radiance).
    const double floor = kRelativeOffset * std::max(1.0, max_abs_component(p));
    uint32_t blocked = 0, traced = 0;
    for (int i = 0; i < count; ++i) {
        const PointLight &light = lights[i];
        Vec3 to_light = light.position - p;
        double r2 = std::max(dot(to_light, to_light), floor * floor);
        double cos_theta = dot(n, to_light) / std::sqrt(r2);
        if (!(cos_theta > 0.0)) continue;  // facing away: no light, no shadow ray
        // Step 1: the shadow segment from just off the surface to just before the
        // light, unless the scene holds nothing that could block it.
        if (scene.settings.shadow_rays) {
            Spawned shadow = spawn_segment(scene, hit, p, n, light.position);
            ++traced;
            // Every segment ends at the light: its grid lists what can lie on it.
            Candidates only;
            const bool listed = grids && grids[i].candidates(-shadow.ray.d, only);
            if (scene.occluded(shadow.ray, shadow.range, shadow.skip, shadow.clear_of_triangles,
                               listed ? &only : nullptr,
                               blockers ? &blockers->triangle[i] : nullptr)) {
                blocked |= 1u << i;
                continue;
            }
        }
        // Step 2: Lambert's cosine, with the radiometric 1 / (pi r^2) unless falloff = none.
        double falloff = 1.0;
        if (scene.settings.inverse_square)
            falloff = f.no_inverse_square ? 1.0 / M_PI : 1.0 / (M_PI * r2);
        sum += light.intensity * (cos_theta * falloff * f.light_scale);
    }
    shadowed |= blocked, rays += traced;
    return sum * m.color * (1.0 - m.k);
}

}  // namespace

PathRecord trace_path(const Scene &scene, const Ray &camera_ray, const Candidates *camera_cell,
                      bool signature, BlockerCache *blockers) {
    PathRecord rec;
    Vec3 throughput{1, 1, 1};
    // The ray of each bounce: the camera's, read where the caller built it (a copy
    // here was read back in wider pieces than it was written: a failed store
    // forward per sample), then each reflected one.
    const Ray *bounce = &camera_ray;
    Interval range{0.0, kInfinity};
    PrimRef skip;
    // The reflected ray, written only when one is spawned: a Spawned's members
    // zero themselves, ten stores per sample that most paths never read.
    union NextRay {
        Spawned spawned;
        NextRay() {}
    } next;
    for (int depth = 0;; ++depth) {
        // Step 1: nearest hit; a miss returns the background (after a reflection too).
        double t;
        PrimRef hit;
        const Ray &ray = *bounce;
        ++rec.rays;
        // Camera rays start at the camera: its grid lists what they can meet.
        Candidates only;
        const Candidates *listed = nullptr;
        // Reflections of it off a mirror plane pass by the camera's image: that
        // plane's mirror grid lists what they can meet (mirror_grid.h).
        if (depth == 0)
            listed = camera_cell ? camera_cell
                                 : (scene.camera_grid.candidates(ray.d, only) ? &only : nullptr);
        else if (depth == 1 && rec.first.kind == kPlane && !scene.mirror_grids.empty())
            listed = scene.mirror_grids[rec.first.index].candidates(ray, only) ? &only : nullptr;
        if (!scene.intersect(ray, range, t, hit, skip, listed)) {
            rec.radiance += throughput * scene.settings.background;
            if (signature) rec.signature = mix64(rec.signature ^ 0x5bd1e995u);  // the miss
            return rec;
        }
        const PrimInfo &info = scene.info_of(hit);
        if (depth == 0) rec.first = hit, rec.first_object = info.object;
        const Material &m = scene.materials[info.material];
        // Step 2: shading frame. One-sided back faces are black and reflect nothing;
        // two-sided ones face the viewer (so max(0, n.l) holds on both sides).
        Vec3 p = hit_point(scene, hit, ray, t);
        Vec3 n = scene.normal(hit, p);
        bool back = dot(n, ray.d) > 0.0;
        if (signature) {
            uint64_t event = uint64_t(hit.kind) | uint64_t(hit.part) << 4 | uint64_t(back) << 6 |
                             uint64_t(uint32_t(hit.index)) << 8;
            rec.signature = mix64(rec.signature ^ event);
        }
        if (back) {
            if (!m.two_sided) return rec;
            n = -n;
        }
        // Step 3: direct light from every point light. On a surface that shows none
        // (black, or a perfect mirror) its shadows are invisible: they stay out of
        // the signature, and past the first hit, where no mask records them, they
        // are not traced (the term they would add is exactly zero).
        uint32_t shadowed = 0;
        const bool shows = m.shows_direct_light();
        if (shows || depth == 0)
            rec.radiance +=
                throughput * direct_light(scene, hit, p, n, m, shadowed, rec.rays, blockers);
        if (shows && signature) rec.signature = mix64(rec.signature ^ shadowed);
        if (depth == 0) rec.shadowed = shadowed;
        // Step 4: one mirror ray, unless the path has hit max_depth surfaces.
        if (!(m.k > 0.0) || depth + 1 >= scene.settings.max_depth) return rec;
        Vec3 d = normalize(ray.d);
        Vec3 r = scene.faults.unmirrored_reflection ? d : d - n * (2.0 * dot(d, n));
        throughput = throughput * m.mirror_color * m.k;
        const Spawned &spawned = *new (&next.spawned) Spawned(spawn_towards(scene, hit, p, n, r));
        bounce = &spawned.ray, range = spawned.range, skip = spawned.skip;
        rec.reflected = true;
    }
}

}  // namespace tracer
