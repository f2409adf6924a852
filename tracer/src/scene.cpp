#include "scene.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "primitive_hit.h"
#include "shape.h"

// Scene::intersect, occluded, normal and project are defined here and inlined
// into the integrator by link-time optimisation (TRACER_INLINE_LTO); not being declared
// inline, they draw GCC's note that they "might not be inlinable" (without LTO
// they are not, and are called).
#pragma GCC diagnostic ignored "-Wattributes"

namespace tracer {

namespace {

// The indices a kind loop visits: all of an array's, or a grid cell's list.
struct Every {
    int n;
    int size() const { return n; }
    int operator[](int k) const { return k; }
};
struct Listed {
    const int32_t *ids;
    int n;
    int size() const { return n; }
    int operator[](int k) const { return ids[k]; }
};

// Whether a kind loop over `Ids` must test for the skipped primitive: a grid
// cell's list never holds it, since grids exist only where no ray skips the
// primitive it leaves (Scene::build_direction_grids).
template <typename Ids>
constexpr bool kMaySkip = !std::is_same_v<Ids, Listed>;

// The nearest hit among one kind's primitives `which`, shrinking `range.hi` to
// it. The array's data is read once: the writes through `hit_ref` could
// otherwise alias it and reload it on every iteration.
template <bool kTutorial, typename Prim, typename Ids = Every>
bool nearest_of(const std::vector<Prim> &prims, int kind, PrimRef skip, const Ray &ray,
                Interval &range, PrimRef &hit_ref, Ids which = {}) {
    const Prim *p = prims.data();
    if constexpr (std::is_same_v<Ids, Every>) which.n = int(prims.size());
    const int n = which.size(), skip_index = kMaySkip<Ids> ? skip.index_in(kind) : -1;
    bool found = false;
    for (int k = 0; k < n; ++k) {
        const int i = which[k];
        double t;
        int part;
        if ((!kMaySkip<Ids> || i != skip_index) && hit_part<kTutorial>(p[i], ray, range, t, part))
            range.hi = t, hit_ref = {kind, i, part}, found = true;
    }
    return found;
}

// Whether any of one kind's primitives `which` blocks the ray.
template <bool kTutorial, typename Prim, typename Ids = Every>
bool any_of(const std::vector<Prim> &prims, int kind, PrimRef skip, const Ray &ray, Interval range,
            Ids which = {}) {
    const Prim *p = prims.data();
    if constexpr (std::is_same_v<Ids, Every>) which.n = int(prims.size());
    const int n = which.size(), skip_index = kMaySkip<Ids> ? skip.index_in(kind) : -1;
    for (int k = 0; k < n; ++k) {
        const int i = which[k];
        double t;
        if ((!kMaySkip<Ids> || i != skip_index) && hit<kTutorial>(p[i], ray, range, t)) return true;
    }
    return false;
}

// The leaves of a kind's BVH, tested as the kind's loop tests its primitives:
// the nearest (nearest_of) or any (any_of) hit, never on primitive `skip`.
template <bool kAnyHit, typename Prim>
struct KindLeaf {
    const Prim *prims;
    const int32_t *order;
    const Ray &ray;
    int kind, skip;
    PrimRef &best;
    bool found = false;

    bool operator()(int first, int count, Interval &range) {
        for (int k = first; k < first + count; ++k) {
            const int i = order[k];
            if (i == skip) continue;
            // A tie at equal t goes to the lowest index, as in the kind's loop,
            // whatever order the traversal takes.
            Interval r = range;
            if (!kAnyHit && found && i < best.index) r.hi = std::nextafter(range.hi, kInfinity);
            double t;
            int part;
            if (!hit_part<false>(prims[i], ray, r, t, part)) continue;
            found = true;
            if (kAnyHit) return true;
            range.hi = t, best = {kind, i, part};
        }
        return false;
    }
};

// One kind's nearest hit or any hit: through its BVH where it has one, else its loop.
template <bool kTutorial, typename Prim, typename Ids>
bool nearest_in(const std::vector<Prim> &prims, const PrimitiveBvh<Prim> &bvh, int kind,
                PrimRef skip, const Ray &ray, Interval &range, PrimRef &best, Ids which) {
    if constexpr (!kTutorial && std::is_same_v<Ids, Every>) {
        if (bvh.built()) {
            KindLeaf<false, Prim> leaf{prims.data(), bvh.order(),         ray,
                                       kind,         skip.index_in(kind), best};
            return bvh.template traverse<false>(ray, range, leaf);
        }
    }
    return nearest_of<kTutorial>(prims, kind, skip, ray, range, best, which);
}

template <bool kTutorial, typename Prim, typename Ids>
bool any_in(const std::vector<Prim> &prims, const PrimitiveBvh<Prim> &bvh, int kind, PrimRef skip,
            const Ray &ray, Interval range, Ids which) {
    if constexpr (!kTutorial && std::is_same_v<Ids, Every>) {
        if (bvh.built()) {
            PrimRef unused;
            KindLeaf<true, Prim> leaf{prims.data(), bvh.order(),         ray,
                                      kind,         skip.index_in(kind), unused};
            return bvh.template traverse<true>(ray, range, leaf);
        }
    }
    return any_of<kTutorial>(prims, kind, skip, ray, range, which);
}

// The cullable primitives a query visits: every one, or a grid cell's candidates.
template <typename Ids>
struct Bounded {
    Ids spheres, cylinders, infinite;
    bool triangles;
};

Bounded<Every> every() { return {{0}, {0}, {0}, true}; }
Bounded<Listed> listed(const Candidates &c) {
    return {{c.spheres(), c.sphere_count()},
            {c.cylinders(), c.cylinder_count()},
            {c.infinite(), c.infinite_count()},
            c.triangles()};
}

// Nearest hit among the analytic primitives and the triangles, kind by kind.
template <bool kTutorial, typename Ids>
bool intersect_kinds(const Scene &s, const Ray &ray, Interval range, double &t_hit,
                     PrimRef &hit_ref, PrimRef skip, Bounded<Ids> which) {
    // The nearest hit so far stays local and is written out once (store_whole).
    PrimRef best;
    bool found = nearest_in<kTutorial>(s.spheres, s.sphere_bvh, kSphere, skip, ray, range, best,
                                       which.spheres);
    found |= nearest_of<kTutorial>(s.planes, kPlane, skip, ray, range, best);
    found |= nearest_of<kTutorial>(s.infinite_cylinders, kCylinderInfinite, skip, ray, range, best,
                                   which.infinite);
    found |= nearest_in<kTutorial>(s.finite_cylinders, s.cylinder_bvh, kCylinderFinite, skip, ray,
                                   range, best, which.cylinders);
    int tri;
    double t;
    if (which.triangles &&
        s.bvh.intersect(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), t, tri))
        range.hi = t, best = {s.triangles.groups[s.triangles.group[tri]].kind, tri, 0},
        found = true;
    if (found) t_hit = range.hi, store_whole(hit_ref, best);
    return found;
}

// Whether anything blocks the ray, kind by kind; a planted fault may ignore one kind.
template <bool kTutorial, typename Ids>
bool occluded_kinds(const Scene &s, const Ray &ray, Interval range, PrimRef skip,
                    bool clear_of_triangles, Bounded<Ids> which, int32_t *last_triangle) {
    const int ignore = s.faults.shadow_ignores_kind;
    if (ignore != kSphere &&
        any_in<kTutorial>(s.spheres, s.sphere_bvh, kSphere, skip, ray, range, which.spheres))
        return true;
    if (ignore != kPlane && any_of<kTutorial>(s.planes, kPlane, skip, ray, range)) return true;
    if (ignore != kCylinderInfinite && any_of<kTutorial>(s.infinite_cylinders, kCylinderInfinite,
                                                         skip, ray, range, which.infinite))
        return true;
    if (ignore != kCylinderFinite &&
        any_in<kTutorial>(s.finite_cylinders, s.cylinder_bvh, kCylinderFinite, skip, ray, range,
                          which.cylinders))
        return true;
    if (clear_of_triangles || !which.triangles) return false;
    return s.bvh.occluded(s.triangles, ray, range, s.triangle_test, skip.triangle_index(), ignore,
                          last_triangle);
}

}  // namespace

// Candidates come only from grids, which exist only with the robust tests and
// without virtual dispatch (build_direction_grids). Inlined into the integrator
// (at link time), as occluded is: trace_lanes outgrew GCC's own limits for it.
TRACER_INLINE_LTO bool Scene::intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit,
                                        PrimRef skip, const Candidates *only) const {
    if (only) return intersect_kinds<false>(*this, ray, range, t_hit, hit, skip, listed(*only));
    if (!shapes.empty()) return intersect_shapes(*this, ray, range, t_hit, hit, skip);
    return numerics.tutorial_intersect
               ? intersect_kinds<true>(*this, ray, range, t_hit, hit, skip, every())
               : intersect_kinds<false>(*this, ray, range, t_hit, hit, skip, every());
}

TRACER_INLINE_LTO bool Scene::occluded(const Ray &ray, const Interval &range, PrimRef skip,
                                       bool clear_of_triangles, const Candidates *only,
                                       int32_t *last_triangle) const {
    if (only)
        return occluded_kinds<false>(*this, ray, range, skip, clear_of_triangles, listed(*only),
                                     last_triangle);
    if (!shapes.empty()) return occluded_shapes(*this, ray, range, skip, clear_of_triangles);
    return numerics.tutorial_intersect
               ? occluded_kinds<true>(*this, ray, range, skip, clear_of_triangles, every(),
                                      last_triangle)
               : occluded_kinds<false>(*this, ray, range, skip, clear_of_triangles, every(),
                                       last_triangle);
}

void Scene::build_direction_grids() {
    camera_grid = {};
    light_grids.clear();
    mirror_grids.clear();
    // Nor where spawned rays skip the primitive they leave (Offset::kSkipSelf): the
    // kind loops over a cell's list do not test for a skipped primitive.
    if (!settings.direction_grids || numerics.tutorial_intersect || settings.virtual_dispatch ||
        numerics.offset == Offset::kSkipSelf)
        return;
    const size_t cullable = spheres.size() + finite_cylinders.size() + infinite_cylinders.size();
    if (int(cullable) > DirectionGrid::kMaxPrimitives) return;
    GridBounds bounds;
    for (const Sphere &p : spheres) bounds.spheres.push_back({p.center, p.radius});
    for (const FiniteCylinder &c : finite_cylinders) bounds.cylinders.push_back(c.bound);
    bounds.infinite = infinite_cylinders;
    if (triangles.size() > 0) bounds.triangles = bvh.bound();
    camera_grid = DirectionGrid(camera.position, bounds, false);
    for (const PointLight &light : lights) light_grids.emplace_back(light.position, bounds, true);
    int mirrors = 0;
    for (size_t i = 0; i < planes.size() && mirrors < kMaxMirrorGrids && settings.max_depth > 1;
         ++i) {
        if (!(materials[info[kPlane][i].material].k > 0.0)) continue;
        if (mirror_grids.empty()) mirror_grids.resize(planes.size());
        mirror_grids[i] = MirrorGrid(planes[i], camera.position, bounds);
        ++mirrors;
    }
}

void Scene::build_primitive_bvhs() {
    sphere_bvh.clear();
    cylinder_bvh.clear();
    const int min = settings.primitive_bvh_min;
    if (min <= 0 || numerics.tutorial_intersect || settings.virtual_dispatch) return;
    const bool spheres_fit = int(spheres.size()) >= min;
    const bool cylinders_fit = int(finite_cylinders.size()) >= min;
    if (!spheres_fit && !cylinders_fit) return;
    // The scene's reach (primitive_bvh.h's kReachSlack): its largest coordinate.
    double reach = 0.0;
    auto add = [&](Vec3 p, double r) {
        reach = std::max({reach, std::fabs(p.x) + r, std::fabs(p.y) + r, std::fabs(p.z) + r});
    };
    add(camera.position, 0.0);
    for (const PointLight &l : lights) add(l.position, 0.0);
    for (const Sphere &p : spheres) add(p.center, p.radius);
    for (const FiniteCylinder &c : finite_cylinders) add(c.bound.center, c.bound.radius);
    if (spheres_fit) sphere_bvh.build(spheres, reach);
    if (cylinders_fit) cylinder_bvh.build(finite_cylinders, reach);
}

bool Scene::triangles_behind(PrimRef from, Vec3 n) const {
    // The kind first: most shadow rays leave something else, and it is in a register.
    if ((from.kind != kTriangle && from.kind != kMesh) || !settings.triangles_behind_facets ||
        faults.flip_winding || triangle_test != TriangleTest::kWatertight)
        return false;
    // A front face: the shading normal is the facet's own, not one turned to the viewer.
    return dot(n, triangles.normal(from.index)) > 0.0;
}

TRACER_INLINE_LTO Vec3 Scene::normal(PrimRef ref, Vec3 p) const {
    switch (ref.kind) {
        case kSphere:
            return spheres[ref.index].normal(p);
        case kPlane:
            return planes[ref.index].normal(p);
        case kCylinderInfinite:
            return infinite_cylinders[ref.index].normal(p);
        case kCylinderFinite:
            return finite_cylinders[ref.index].normal(p, ref.part);
        default: {
            Vec3 n = triangles.normal(ref.index);
            return faults.flip_winding ? -n : n;
        }
    }
}

TRACER_INLINE_LTO Vec3 Scene::project(PrimRef ref, Vec3 p) const {
    switch (ref.kind) {
        case kSphere:
            return spheres[ref.index].project(p);
        case kPlane:
            return planes[ref.index].project(p);
        case kCylinderInfinite:
            return infinite_cylinders[ref.index].project(p);
        case kCylinderFinite:
            return finite_cylinders[ref.index].project(p, ref.part);
        default:
            return triangles.project(ref.index, p);
    }
}

}  // namespace tracer
