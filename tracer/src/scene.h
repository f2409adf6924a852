// The scene as the core sees it: primitives stored by kind in flat arrays and
// dispatched by kind (the tutorial's switch, not virtual calls), materials,
// lights, camera and settings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "bvh.h"
#include "camera.h"
#include "cylinder.h"
#include "direction_grid.h"
#include "faults.h"
#include "mirror_grid.h"
#include "plane.h"
#include "primitive_bvh.h"
#include "sphere.h"
#include "triangle.h"

namespace tracer {

// Codes of the primitive kinds; tracer.scene.PRIMITIVE_KINDS lists them in this order.
enum Kind : int { kSphere = 0, kPlane, kCylinderInfinite, kCylinderFinite, kTriangle, kMesh };
constexpr int kKindCount = 6;
// The kinds' names, in code order: the feature words of docs/scene-format.md, and
// what the Python package reads as tracer.PRIMITIVE_KINDS (exported by bindings.cpp).
constexpr const char *kKindNames[kKindCount] = {"sphere",          "plane",    "cylinder-infinite",
                                                "cylinder-finite", "triangle", "mesh"};

struct Material {
    Vec3 color;         // diffuse albedo
    double k;           // reflectivity
    Vec3 mirror_color;  // tint of the reflected term
    bool two_sided;

    // Whether direct light shows on it at all: its term color * (1 - k) is not
    // exactly zero (a black surface, or a perfect mirror, shows none).
    bool shows_direct_light() const {
        return 1.0 - k != 0.0 && (color.x != 0.0 || color.y != 0.0 || color.z != 0.0);
    }
};

// Lights a scene may hold: PathRecord::shadowed keeps a bit per light.
constexpr int kMaxLights = 32;

struct PointLight {
    Vec3 position;
    Vec3 intensity;  // radiant intensity per channel: intensity * color
};

struct Settings {
    int spp = 64;  // a perfect square
    int max_depth = 4;
    Vec3 background;
    bool inverse_square = true;
    uint64_t seed = 0;
    bool adaptive = false;          // spp only where a pilot pass finds pixels that differ
    bool shadow_rays = true;        // false only where no surface can occlude a light (plan.py)
    bool virtual_dispatch = false;  // intersect through Shape objects (shape.h), to measure it
    // The triangles are one mesh lying behind each of its facets (plan.py): a shadow
    // ray leaving one of its front faces cannot meet it.
    bool triangles_behind_facets = false;
    // Camera and shadow rays test only the primitives a grid lists in their
    // direction (direction_grid.h); plan.py says when.
    bool direction_grids = false;
    // Trace each camera ray alone through trace_path, the model's statement
    // (trace_path.h), instead of the integrator's lanes: to check their bytes.
    bool specification = false;
    // A kind of bounded analytic primitive (spheres, finite cylinders) with at
    // least this many goes into a BVH of its own (primitive_bvh.h); 0: none.
    int primitive_bvh_min = 0;
};

// The fewest spheres (or finite cylinders) worth a BVH, where plan.py allows one:
// below it the kind's loop is as fast (tracer/plan.py reads this, exported).
constexpr int kPrimitiveBvhMin = 16;

// Which primitive a hit is on: its kind, its index within that kind's array and,
// for finite cylinders, the part (side or cap).
struct PrimRef {
    int kind = -1;
    int index = -1;
    int part = 0;

    bool is(int k, int i) const { return kind == k && index == i; }
    // Its index in kind k's array, or -1 if it is not of kind k.
    int index_in(int k) const { return kind == k ? index : -1; }
    // Its index among the triangles (explicit or in meshes), or -1.
    int triangle_index() const { return kind == kTriangle || kind == kMesh ? index : -1; }
};

// Writes `from` over `to` with kind and index in one 8-byte store. Field by field,
// GCC stored the 4-byte kind and index apart and the caller's copy of the record
// read them back as one 8-byte load: a failed store forward on every camera ray.
inline void store_whole(PrimRef &to, const PrimRef &from) {
    static_assert(offsetof(PrimRef, kind) == 0 && offsetof(PrimRef, index) == 4);
    const uint64_t head = uint64_t(uint32_t(from.kind)) | uint64_t(uint32_t(from.index)) << 32;
    std::memcpy(static_cast<void *>(&to), &head, sizeof head);  // trivially copyable
    to.part = from.part;
}

// How spawned rays (shadow and reflection) leave a surface.
enum class Offset {
    kRobust,    // project the hit onto its surface, offset relative to |p| (offset.h)
    kEpsilon,   // the raw hit point, rays start at a fixed t epsilon (a common textbook fix)
    kSkipSelf,  // the raw hit point, the primitive hit is skipped (the tutorial's IsShadowed)
};

// The numerical choices; the defaults are the robust ones, the others exist to
// show in the hard-case suite what they cost.
struct Numerics {
    bool tutorial_intersect = false;  // the tutorial's single-precision textbook intersections
    Offset offset = Offset::kRobust;
};

// Per-primitive attributes shared by every kind.
struct PrimInfo {
    int material;
    int object;  // index of the scene object (a mesh's triangles share one)
};

class Shape;

struct Scene {
    std::vector<Sphere> spheres;
    std::vector<Plane> planes;
    std::vector<InfiniteCylinder> infinite_cylinders;
    std::vector<FiniteCylinder> finite_cylinders;
    TriangleSet triangles;  // explicit triangles and meshes, in one BVH
    Bvh bvh;
    TriangleTest triangle_test = TriangleTest::kWatertight;
    // With settings.primitive_bvh_min, the kinds' BVHs (empty ones otherwise).
    PrimitiveBvh<Sphere> sphere_bvh;
    PrimitiveBvh<FiniteCylinder> cylinder_bvh;
    Numerics numerics;
    // PrimInfo per analytic primitive, one array per kind; triangles carry theirs in groups.
    std::vector<PrimInfo> info[kCylinderFinite + 1];
    std::vector<Material> materials;
    std::vector<PointLight> lights;
    Camera camera;
    Settings settings;
    Faults faults;
    // With settings.virtual_dispatch, the primitives again as Shape objects (shape.h).
    std::vector<std::shared_ptr<const Shape>> shapes;
    // With settings.direction_grids: candidates by direction from the camera, and
    // towards each light (empty grids otherwise: every lookup then fails).
    DirectionGrid camera_grid;
    std::vector<DirectionGrid> light_grids;
    // With them, per plane, the grid of its reflections of camera rays, for the
    // first kMaxMirrorGrids reflective planes (an empty one for any other plane;
    // an empty vector where there are none).
    static constexpr int kMaxMirrorGrids = 8;  // exported: _core.MIRROR_GRID_MAX_PLANES
    std::vector<MirrorGrid> mirror_grids;

    // Builds the grids where settings.direction_grids asks for them, the robust
    // tests run (the tutorial's float tests can hit outside a bound's slack) and
    // no spawned ray skips the primitive it leaves (cell lists never skip one).
    void build_direction_grids();
    // Builds the kinds' BVHs where settings.primitive_bvh_min asks for them and the
    // robust tests run (their boxes hold what those tests can hit, not the
    // tutorial's float tests).
    void build_primitive_bvhs();

    PrimInfo info_of(PrimRef ref) const {
        if (ref.kind == kTriangle || ref.kind == kMesh) {
            const TriangleGroup &g = triangles.groups[triangles.group[ref.index]];
            return {g.material, g.object};
        }
        return info[ref.kind][ref.index];
    }

    // Nearest hit in range, never on primitive `skip`; returns false on a miss.
    // With `only`, the cullable primitives tested are those it lists (a grid cell's).
    bool intersect(const Ray &ray, Interval range, double &t_hit, PrimRef &hit, PrimRef skip = {},
                   const Candidates *only = nullptr) const;

    // Whether anything but `skip` blocks the ray within range (any hit, not the
    // nearest); with `clear_of_triangles`, triangles are known not to (see below).
    // The range comes by reference: passed by value (two registers), GCC stored
    // its halves apart and reloaded them as one, a failed store-to-load forward
    // on every shadow ray (perf: a third of this function's samples on it).
    // With `last_triangle`, the triangle that blocked the last such query is tried
    // first and replaced by this one's blocker (Bvh::occluded, blocker_cache.h).
    bool occluded(const Ray &ray, const Interval &range, PrimRef skip = {},
                  bool clear_of_triangles = false, const Candidates *only = nullptr,
                  int32_t *last_triangle = nullptr) const;

    // Whether a segment leaving a front face of `from` (shading normal n) towards a
    // point in front of it is clear of every triangle: `from` is a face of the
    // scene's one mesh and the mesh lies behind each of its facets (plan.py).
    bool triangles_behind(PrimRef from, Vec3 n) const;

    // Geometric (unflipped) unit normal, and the hit point moved onto the surface.
    Vec3 normal(PrimRef ref, Vec3 p) const;
    Vec3 project(PrimRef ref, Vec3 p) const;
};

}  // namespace tracer
