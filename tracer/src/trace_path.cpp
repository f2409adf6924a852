#include "trace_path.h"

#include "direct_light.h"
#include "spawn.h"

namespace tracer {

PathRecord trace_path(const Scene &scene, const Ray &camera_ray) {
    PathRecord rec;
    Vec3 throughput{1, 1, 1};  // the product of k * mirror_color along the path
    Spawned ray{camera_ray, {0.0, kInfinity}, {}, false};
    for (int surfaces = 1;; ++surfaces) {
        // The nearest hit; a miss sees the background, after a reflection too.
        ++rec.rays;
        double t;
        PrimRef hit;
        if (!scene.intersect(ray.ray, ray.range, t, hit, ray.skip, nullptr)) {
            rec.radiance += throughput * scene.settings.background;
            return rec;
        }
        const PrimInfo &info = scene.info_of(hit);
        if (surfaces == 1) rec.first = hit, rec.first_object = info.object;
        const Material &m = scene.materials[info.material];
        const Vec3 p = hit_point(scene, hit, ray.ray, t);
        Vec3 n = scene.normal(hit, p);
        // A one-sided back face is black; a two-sided one faces the viewer.
        if (dot(n, ray.ray.d) > 0.0) {
            if (!m.two_sided) return rec;
            n = -n;
        }
        // (1 - k) color times the sum over unoccluded lights of I max(0, n.l) / (pi r^2).
        Vec3 light;
        uint32_t blocked = 0;
        for (int i = 0; i < int(scene.lights.size()); ++i)
            light_term(scene, i, hit, p, n, light_floor(p), light, blocked, rec.rays, nullptr);
        rec.radiance += throughput * (light * m.color * (1.0 - m.k));
        if (surfaces == 1) rec.shadowed = blocked;
        // Plus k mirror_color times the radiance of one mirror ray, until the path
        // has hit max_depth surfaces.
        if (!(m.k > 0.0) || surfaces >= scene.settings.max_depth) return rec;
        const Vec3 d = normalize(ray.ray.d);
        throughput = throughput * m.mirror_color * m.k;
        ray = spawn_towards(scene, hit, p, n, d - n * (2.0 * dot(d, n)));
        rec.reflected = true;
    }
}

}  // namespace tracer
