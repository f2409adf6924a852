#include "queries.h"

#include "spawn.h"

namespace tracer {

namespace {

// The geometric normal at a hit, turned to face the arriving ray.
Vec3 facing_normal(const Scene &scene, PrimRef hit, Vec3 p, Vec3 d) {
    Vec3 n = scene.normal(hit, p);
    return dot(n, d) > 0.0 ? -n : n;
}

}  // namespace

int shadow_query(const Scene &scene, const Ray &ray, Vec3 light) {
    double t;
    PrimRef hit;
    if (!scene.intersect(ray, Interval{0.0, kInfinity}, t, hit)) return -1;
    Vec3 p = hit_point(scene, hit, ray, t);
    Spawned s = spawn_segment(scene, hit, p, facing_normal(scene, hit, p, ray.d), light);
    return scene.occluded(s.ray, s.range, s.skip, s.clear_of_triangles) ? 1 : 0;
}

int bounce_query(const Scene &scene, Ray ray, int max_bounces) {
    Spawned next{ray, {0.0, kInfinity}, {}};
    for (int bounce = 0; bounce < max_bounces; ++bounce) {
        double t;
        PrimRef hit;
        if (!scene.intersect(next.ray, next.range, t, hit, next.skip)) return bounce;
        Vec3 d = next.ray.d;
        Vec3 p = hit_point(scene, hit, next.ray, t);
        Vec3 n = facing_normal(scene, hit, p, d);
        Vec3 r = d - n * (2.0 * dot(d, n));
        next = spawn_towards(scene, hit, p, n, r);
    }
    return max_bounces;
}

}  // namespace tracer
