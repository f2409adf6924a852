// A plain C++ driver of the core, for AddressSanitizer, UndefinedBehaviorSanitizer
// and valgrind: every primitive kind, a mesh in a BVH, every numerics mode, a
// multi-threaded render with reflections, and batch queries. Exits non-zero when
// an image is not finite or two thread counts disagree.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "direction_grid.h"
#include "mirror_grid.h"
#include "offset.h"
#include "queries.h"
#include "render.h"
#include "sampler.h"
#include "slab_test.h"

using namespace tracer;

namespace {

void add_icosahedron(Scene &s, Vec3 c, double r, int group) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    int base = int(s.triangles.vertices.size());
    for (auto &p : v) s.triangles.vertices.push_back(c + normalize({p[0], p[1], p[2]}) * r);
    for (auto &tri : f) {
        for (int k = 0; k < 3; ++k) s.triangles.indices.push_back(base + tri[k]);
        s.triangles.group.push_back(group);
    }
}

Scene make_scene(Numerics numerics) {
    Scene s;
    s.spheres.push_back(Sphere::at({0, 1, 0}, 1.0));
    s.info[kSphere].push_back({1, 0});
    s.planes.push_back(Plane::from_coefficients({0, 2, 0}, 0.0));
    s.info[kPlane].push_back({0, 1});
    s.infinite_cylinders.push_back({{3, 0, 3}, 0.4, 1});
    s.info[kCylinderInfinite].push_back({0, 2});
    s.finite_cylinders.push_back(FiniteCylinder::between({-2, 0, -1}, {-2, 1.5, -1}, 0.4, true));
    s.info[kCylinderFinite].push_back({0, 3});
    s.triangles.groups.push_back({0, 4, kMesh});
    add_icosahedron(s, {2, 0.7, -1}, 0.7, 0);
    s.bvh.build(s.triangles);
    s.materials.push_back({{0.7, 0.7, 0.7}, 0.2, {1, 1, 1}, false});
    s.materials.push_back({{0, 0, 0}, 1.0, {0.9, 0.8, 0.5}, true});
    s.lights.push_back({{-4, 6, -4}, {100, 90, 80}});
    s.lights.push_back({{4, 4, -2}, {40, 50, 60}});
    s.camera = Camera::look_at({0, 2.5, -8}, {0, 0.8, 0}, {0, 1, 0}, 50, 48, 36);
    s.settings.spp = 4;
    s.settings.max_depth = 5;
    s.settings.background = {0.1, 0.1, 0.2};
    s.numerics = numerics;
    if (numerics.tutorial_intersect) s.triangle_test = TriangleTest::kTutorial;
    return s;
}

bool render(const Scene &s, int threads, std::vector<float> &image) {
    RenderJob job(s, threads);
    job.start();
    while (!job.wait(0.01)) {
    }
    const RenderOutput out = job.take_output();
    image.assign(out.image.data(), out.image.data() + out.image.size());
    for (float x : image)
        if (!std::isfinite(x)) return false;
    return true;
}

// The SSE2 slab test, the AVX one (where the CPU has it) and the scalar one agree,
// on hits and entry distances, on random boxes and rays and on the NaN cases:
// origins exactly on a slab of a box the ray runs parallel to, with +0 and -0
// direction components. Four boxes: two as the pairs give them, one flat in x,
// one wide. Returns the number of disagreements.
int slab_disagreements() {
    const float lo[3][4] = {
        {-1.0f, 0.5f, 0.25f, -3.0f}, {0.0f, -1.0f, -1.0f, -3.0f}, {2.0f, 2.0f, 1.0f, -3.0f}};
    const float hi[3][4] = {
        {1.0f, 1.0f, 0.25f, 3.0f}, {0.5f, 0.0f, 1.0f, 3.0f}, {3.0f, 2.5f, 4.0f, 3.0f}};
    const double edges[] = {-1.0, 0.0, 0.5, 1.0, 2.0, 3.0, -0.0, 0.25};
    const double dirs[] = {0.0, -0.0, 1.0, -1.0, 0.3, -2.5};
    const bool avx = cpu_has_avx();
    int bad = 0;
    auto check = [&](Vec3 o, Vec3 d, Interval range) {
        SlabRay r(Ray{o, d});
        double entry[4], entry_scalar[4];
        const int hits = slab_hit_quad(lo, hi, r, range, entry);
        const int hits_scalar = slab_hit_pair_scalar(lo, hi, r, range, entry_scalar, 0) |
                                slab_hit_pair_scalar(lo, hi, r, range, entry_scalar, 2) << 2;
        if (hits != hits_scalar) ++bad;
        for (int k = 0; k < 4; ++k)
            if (entry[k] != entry_scalar[k]) ++bad;
#if TRACER_SLAB_AVX
        if (!avx) return;
        double entry_avx[4];
        if (slab_hit_quad_avx(lo, hi, r, range, entry_avx) != hits_scalar) ++bad;
        for (int k = 0; k < 4; ++k)
            if (entry_avx[k] != entry_scalar[k]) ++bad;
#endif
    };
    for (double ox : edges)
        for (double oy : edges)
            for (double dx : dirs)
                for (double dy : dirs)
                    for (double dz : dirs) check({ox, oy, -4.0}, {dx, dy, dz}, {0.0, kInfinity});
    uint64_t z = 1;
    auto next = [&] { return to_unit(z = mix64(z)) * 8.0 - 4.0; };
    for (int i = 0; i < 100000; ++i) {
        Vec3 o{next(), next(), next()}, d{next(), next(), next()};
        double hi_t = std::fabs(next());
        check(o, d, {0.0, hi_t});
    }
    return bad;
}

// Uniform numbers in [0, 1) and unit vectors (not uniform on the sphere: enough
// for directions in every octant), from a seed.
struct Random {
    uint64_t z;
    double next() { return to_unit(z = mix64(z)); }
    Vec3 unit() {
        Vec3 v{next() - 0.5, next() - 0.5, next() - 0.5};
        return normalize(v);
    }
};

// A bounding sphere rejects only rays that the shape's own test misses: rays
// grazing a sphere of the same size and a finite cylinder inside it, from origins
// up to 1e6 away. Returns the number of rejected rays that the shape's test hits.
int bound_violations() {
    Random random{7};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    for (int i = 0; i < 200000; ++i) {
        const double scale = std::pow(10.0, 6.0 * next()),
                     radius = std::pow(10.0, 3.0 * next() - 2.0);
        const Vec3 centre = unit() * (scale * next());
        // A ray passing the centre at radius (1 + gap), gap from 1e-16 to 1e-3.
        Vec3 d = unit(), across = normalize(cross(d, unit()));
        const double gap = std::pow(10.0, -16.0 + 13.0 * next());
        Vec3 o = centre + across * (radius * (1.0 + gap)) - d * (scale * next() + radius);
        Ray ray{o, d * (0.5 + next())};
        Interval range{0.0, next() < 0.5 ? kInfinity : 2.0 * scale * next()};
        double t;
        const BoundingSphere bound{centre, radius};
        if (bound.clearly_missed_by(ray, range) &&
            Sphere::at(centre, radius).intersect(ray, range, t))
            ++bad;
        const Vec3 axis = unit();
        const FiniteCylinder c = FiniteCylinder::between(
            centre - axis * (0.6 * radius), centre + axis * (0.6 * radius), 0.8 * radius, true);
        FiniteCylinder unbounded = c;
        unbounded.bound.radius = kInfinity;
        int part;
        bool culled = !c.intersect_part(ray, range, t, part);
        if (culled && unbounded.intersect_part(ray, range, t, part)) ++bad;
    }
    return bad;
}

// `faces` triangles between random ones of `vertices` points at 0.5 to 1 times
// `scale` from `centre`, alternately in a mesh group and a lone-triangle group.
TriangleSet random_mesh(Random &random, Vec3 centre, double scale, int vertices, int faces) {
    TriangleSet tris;
    for (int v = 0; v < vertices; ++v)
        tris.vertices.push_back(centre + random.unit() * (scale * (0.5 + 0.5 * random.next())));
    for (int f = 0; f < faces; ++f) {
        for (int c = 0; c < 3; ++c)
            tris.indices.push_back(int(vertices * random.next()) % vertices);
        tris.group.push_back(f % 2);
    }
    tris.groups = {{0, 0, kMesh}, {0, 1, kTriangle}};
    return tris;
}

// The BVH's bounding sphere (Bvh::bound) holds every triangle: rays grazing each
// mesh's triangles just inside their corners, the corners that lie farthest out,
// are never rejected where the triangle's own test hits. Meshes of random
// triangles between random points at radii 0.5 to 1 of a random scale, at up to
// 1e6 from the origin. Returns the number of rejected rays that a triangle hits.
int mesh_bound_violations() {
    Random random{13};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    for (int m = 0; m < 200; ++m) {
        const double scale = std::pow(10.0, 4.0 * next() - 2.0);
        const Vec3 centre = unit() * (std::pow(10.0, 6.0 * next()) * next());
        TriangleSet tris = random_mesh(random, centre, scale, 24, 16);
        Bvh bvh;
        bvh.build(tris);
        const BoundingSphere &bound = bvh.bound();
        for (size_t tri = 0; tri < tris.size(); ++tri)
            for (int corner = 0; corner < 3; ++corner) {
                // A point just inside the corner, towards the triangle's centroid,
                // and a ray through it across the sphere's radius there.
                const Vec3 v = tris.vertex(tri, corner);
                const Vec3 centroid =
                    (tris.vertex(tri, 0) + tris.vertex(tri, 1) + tris.vertex(tri, 2)) * (1.0 / 3.0);
                const Vec3 q = v + (centroid - v) * std::pow(10.0, -15.0 + 9.0 * next());
                const Vec3 d = normalize(cross(q - bound.center, unit()));
                const Ray ray{q - d * (scale * (1.0 + 4.0 * next())), d};
                const Interval range{0.0, kInfinity};
                double t;
                if (bound.clearly_missed_by(ray, range) &&
                    intersect_watertight(ray, ShearedRay(ray), tris.vertex(tri, 0),
                                         tris.vertex(tri, 1), tris.vertex(tri, 2), range, t))
                    ++bad;
            }
    }
    return bad;
}

// A shadow query's answer does not depend on the blocker it tries first
// (blocker_cache.h): segments through random meshes, each asked without a hint
// and with a random triangle, the last blocker or the skipped triangle as one.
// Returns the number of queries whose answers differ.
int blocker_disagreements() {
    Random random{17};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    for (int m = 0; m < 100; ++m) {
        TriangleSet tris = random_mesh(random, {0, 0, 0}, 1.0, 30, 40);
        Bvh bvh;
        bvh.build(tris);
        const int count = int(tris.size());
        int32_t last = -1;
        for (int r = 0; r < 200; ++r) {
            const Vec3 o = unit() * (1.0 + 2.0 * next()), target = unit() * (0.3 * next());
            const Ray ray{o, target - o};
            const Interval range{0.0, next() < 0.5 ? 1.0 : kInfinity};
            const int skip_tri = next() < 0.3 ? int(count * next()) % count : -1;
            const int skip_kind = next() < 0.2 ? kTriangle : -1;
            const bool plain =
                bvh.occluded(tris, ray, range, TriangleTest::kWatertight, skip_tri, skip_kind);
            int32_t hints[3] = {int32_t(int(count * next()) % count), last, int32_t(skip_tri)};
            for (int32_t &hint : hints)
                bad += bvh.occluded(tris, ray, range, TriangleTest::kWatertight, skip_tri,
                                    skip_kind, &hint) != plain;
            bvh.occluded(tris, ray, range, TriangleTest::kWatertight, skip_tri, skip_kind, &last);
        }
    }
    return bad;
}

// An edge of a direction grid's cell, at u = -1 + 2 b / n in the coordinates of
// a random cube face: a direction on it, the normal of its plane through the
// apex, and the coordinate axis lying in that plane with its direction there.
struct CellEdge {
    Vec3 along, across, in_plane;
    int axis;
};
CellEdge cell_edge(Random &random) {
    const int n = DirectionGrid::kCells;
    const int face = int(6 * random.next()) % 6, a = face / 2;
    const int b = int((n + 1) * random.next()) % (n + 1);
    const double s = face % 2 ? -1.0 : 1.0, ub = -1.0 + 2.0 * b / n, v = 2.0 * random.next() - 1.0;
    return {
        normalize(axis_vector(a, s) + axis_vector((a + 1) % 3, ub) + axis_vector((a + 2) % 3, v)),
        normalize(axis_vector((a + 1) % 3, 1.0) - axis_vector(a, s * ub)),
        normalize(axis_vector(a, s) + axis_vector((a + 1) % 3, ub)), (a + 2) % 3};
}

// Whether a grid's list of `count` ids holds `id`.
bool lists(const int32_t *ids, int count, int id) {
    return std::find(ids, ids + count, id) != ids + count;
}

// Direction grids (direction_grid.h) must list every primitive a ray of the cell
// can hit. Around each of 100 apexes, 64 spheres are set tangent to a cell edge's
// plane (or a face edge's) on one side or the other, within 1e-16..1e-9 of their
// radius, and as many infinite cylinders along the axis that lies in that plane,
// and rays from the apex (camera rays) and segments ending there (shadow rays)
// graze them at the tangent point, passing to either side by 1e-16..1e-10 of
// their length. Returns the number of rays that hit a primitive their cell leaves out.
int grid_violations() {
    Random random{11};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    auto misses = [&](const Candidates &c, int j, const Sphere &s, const InfiniteCylinder &cyl,
                      const Ray &ray, Interval range) {
        double t;
        return int(!lists(c.spheres(), c.sphere_count(), j) && s.intersect(ray, range, t)) +
               int(!lists(c.infinite(), c.infinite_count(), j) && cyl.intersect(ray, range, t));
    };
    const int n = DirectionGrid::kCells, spheres = DirectionGrid::kMaxPrimitives;
    int bad = 0;
    for (int k = 0; k < 100; ++k) {
        const Vec3 apex = unit() * std::pow(10.0, 4.0 * next() - 1.0);
        std::vector<BoundingSphere> bounds;
        std::vector<InfiniteCylinder> axes;
        std::vector<Vec3> along(spheres), across(spheres);
        for (int j = 0; j < spheres; ++j) {
            // Step 1: an edge of a cell, a direction on it and its plane's normal.
            const CellEdge edge = cell_edge(random);
            along[j] = edge.along, across[j] = edge.across;
            // Step 2: a sphere tangent to that plane, on either side.
            const double far = std::pow(10.0, 3.0 * next() - 1.0);
            const double radius = far * std::pow(10.0, -3.0 * next() - 0.3);
            const double side = next() < 0.5 ? -1.0 : 1.0;
            const double gap = std::pow(10.0, -16.0 + 7.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
            bounds.push_back(
                {apex + along[j] * far + across[j] * (side * radius * (1.0 + gap)), radius});
            // The axis (a + 2) lies in the edge's plane: across it the plane is a
            // line, and the cylinder's disc touches it as the sphere does.
            const Vec3 in_plane = edge.in_plane;
            axes.push_back({apex + in_plane * far + across[j] * (side * radius * (1.0 + gap)),
                            radius, edge.axis});
        }
        const GridBounds all{bounds, {}, axes, {}};
        const DirectionGrid from(apex, all, false);
        const DirectionGrid to(apex, all, true);
        for (int j = 0; j < spheres; ++j) {
            const Sphere sphere = Sphere::at(bounds[j].center, bounds[j].radius);
            const InfiniteCylinder &cylinder = axes[j];
            const double far = length(bounds[j].center - apex);
            for (int r = 0; r < 10; ++r) {
                // Step 3: a ray along the edge, nudged to either side.
                const double nudge =
                    std::pow(10.0, -16.0 + 6.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
                const Vec3 d = (along[j] + across[j] * nudge) * (0.5 + next());
                Candidates only;
                if (from.candidates(d, only))
                    bad += misses(only, j, sphere, cylinder, {apex, d}, {0.0, kInfinity});
                // Step 4: a shadow segment from beyond the sphere, ending at the apex.
                const Vec3 o = apex + d * (far * (2.0 + 8.0 * next()) / length(d));
                const Ray shadow{o, apex - o};
                if (to.candidates(-shadow.d, only))
                    bad += misses(only, j, sphere, cylinder, shadow, {0.0, kShadowSegmentEnd});
            }
        }
    }
    return bad;
}

// A mirror grid (mirror_grid.h) must list every sphere a reflected camera ray can
// hit. Around each of 200 random planes, through points up to 3e3 from the
// origin (where the spawn offset, relative to the hit point, outgrows a grid's
// own slack), and cameras in front of them, 32 spheres are set in front of the
// plane tangent to a cell edge's plane through the camera's image, within
// 1e-16..1e-3 of their radius on either side (within and past the grid's own
// margins and its reach); lines from the image along the
// edge, nudged by 1e-16..1e-10, are traced as the integrator traces them: the
// camera ray to where the line crosses the plane, reflected there and spawned
// off the plane, and every other one moved off that path. Returns the number of
// sphere hits the grid leaves out; `vouched` counts the unmoved rays it listed
// candidates for.
int mirror_violations(int &vouched) {
    Random random{19};
    auto next = [&] { return random.next(); };
    auto unit = [&] { return random.unit(); };
    int bad = 0;
    vouched = 0;
    for (int k = 0; k < 200; ++k) {
        // Step 1: the plane, the camera and its image.
        const Vec3 n = unit(), base = unit() * std::pow(10.0, 3.5 * next());
        const double scale = 0.5 + next();
        const Plane plane = Plane::from_coefficients(n * scale, -dot(n, base) * scale);
        const Vec3 camera = base + n * (0.5 + 5.0 * next()) + cross(n, unit()) * (4.0 * next());
        const Vec3 image = camera - plane.n * (2.0 * (dot(plane.n, camera) + plane.d));
        auto height = [&](Vec3 x) { return dot(plane.n, x) + plane.d; };
        // Step 2: spheres tangent to cell-edge planes, wholly in front of the plane.
        std::vector<BoundingSphere> spheres;
        std::vector<CellEdge> edges;
        while (spheres.size() < 32) {
            const CellEdge edge = cell_edge(random);
            const double far = 2.0 + 20.0 * next(),
                         radius = far * std::pow(10.0, -2.0 * next() - 1.0);
            const double side = next() < 0.5 ? -1.0 : 1.0;
            const double gap = std::pow(10.0, -16.0 + 13.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
            const Vec3 c = image + edge.along * far + edge.across * (side * radius * (1.0 + gap));
            if (!(height(c) > 1.5 * radius)) continue;
            spheres.push_back({c, radius}), edges.push_back(edge);
        }
        const MirrorGrid grid(plane, camera, GridBounds{spheres, {}, {}, {}});
        for (int j = 0; j < 32; ++j)
            for (int r = 0; r < 8; ++r) {
                // Step 3: a line from the image along the edge, nudged to either
                // side, and where it crosses the plane.
                const double nudge =
                    std::pow(10.0, -16.0 + 6.0 * next()) * (next() < 0.5 ? -1.0 : 1.0);
                const Vec3 g = edges[j].along + edges[j].across * nudge;
                const double s = -height(image) / dot(plane.n, g);
                if (!(s > 0.0)) continue;
                // Step 4: the camera ray to that point, reflected and spawned.
                const Vec3 cross_at = image + g * s;
                const Vec3 dir = normalize(cross_at - camera);
                const Vec3 p = plane.project(camera + dir * length(cross_at - camera));
                const Vec3 out = dir - plane.n * (2.0 * dot(dir, plane.n));
                // Every other ray is moved off that path by 1e-6..1e-2, as a deeper
                // bounce would be: the grid must refuse it or still list the sphere.
                const bool moved = r % 2 == 1;
                const Vec3 shift = moved ? unit() * std::pow(10.0, -6.0 + 4.0 * next()) : Vec3{};
                const Ray ray{offset_origin(p, plane.n, out) + shift, out};
                Candidates only;
                if (!grid.candidates(ray, only)) continue;
                vouched += !moved;
                double t;
                if (!lists(only.spheres(), only.sphere_count(), j) &&
                    Sphere::at(spheres[j].center, spheres[j].radius)
                        .intersect(ray, {0.0, kInfinity}, t))
                    ++bad;
            }
    }
    return bad;
}

}  // namespace

int main() {
    int failures = 0;
    const Numerics modes[] = {{false, Offset::kRobust},
                              {false, Offset::kEpsilon},
                              {true, Offset::kEpsilon},
                              {true, Offset::kSkipSelf}};
    for (const Numerics &mode : modes) {
        Scene s = make_scene(mode);
        std::vector<float> one, three;
        if (!render(s, 1, one) || !render(s, 3, three)) ++failures, std::puts("non-finite image");
        if (one.size() != three.size() || std::memcmp(one.data(), three.data(), one.size() * 4))
            ++failures, std::puts("thread counts disagree");
        for (int i = 0; i < 200; ++i) {
            double a = i * 0.1;
            Ray ray{{0, 2.5, -8}, {std::sin(a), -0.3, std::cos(a)}};
            shadow_query(s, ray, {0, 6, 0});
            bounce_query(s, ray, 8);
        }
    }
    // Adaptive sampling: the pilot's corner grid and the refinement pass, on an
    // image whose sides are not multiples of the tile size.
    {
        Scene s = make_scene({});
        s.settings.spp = 16;
        s.settings.adaptive = true;
        s.camera = Camera::look_at({0, 2.5, -8}, {0, 0.8, 0}, {0, 1, 0}, 50, 37, 21);
        std::vector<float> one, three;
        if (!render(s, 1, one) || !render(s, 3, three))
            ++failures, std::puts("adaptive: non-finite");
        if (one.size() != three.size() || std::memcmp(one.data(), three.data(), one.size() * 4))
            ++failures, std::puts("adaptive: thread counts disagree");
    }
    // Direction grids (direction_grid.h) leave the image as it is.
    {
        Scene s = make_scene({});
        std::vector<float> all, listed;
        render(s, 2, all);
        s.settings.direction_grids = true;
        s.build_direction_grids();
        if (s.camera_grid.empty() || !render(s, 2, listed) || listed.size() != all.size() ||
            std::memcmp(all.data(), listed.data(), all.size() * 4))
            ++failures, std::puts("direction grids change the image");
    }
    // Virtual dispatch (shape.h) gives the same image as dispatch by kind.
    {
        Scene s = make_scene({});
        std::vector<float> kind, virt;
        render(s, 2, kind);
        s.settings.virtual_dispatch = true;
        if (!render(s, 2, virt) || virt.size() != kind.size() ||
            std::memcmp(kind.data(), virt.data(), kind.size() * 4))
            ++failures, std::puts("virtual dispatch differs");
    }
    // A job destroyed mid-render must stop and join its workers cleanly.
    {
        Scene s = make_scene({});
        s.settings.spp = 1024;
        RenderJob job(s, 2);
        job.start();
        job.wait(0.02);
        job.cancel();
    }
    if (int bad = bound_violations()) ++failures, std::printf("bounds reject hits: %d\n", bad);
    if (int bad = mesh_bound_violations())
        ++failures, std::printf("mesh bound rejects hits: %d\n", bad);
    if (int bad = blocker_disagreements())
        ++failures, std::printf("blocker hints change shadows: %d\n", bad);
    int vouched = 0;
    if (int bad = mirror_violations(vouched))
        ++failures, std::printf("mirror grids leave out hits: %d\n", bad);
    if (vouched < 20000) ++failures, std::printf("mirror grids vouched for %d rays\n", vouched);
    if (int bad = grid_violations()) ++failures, std::printf("grids leave out hits: %d\n", bad);
    if (int bad = slab_disagreements()) ++failures, std::printf("slab tests disagree: %d\n", bad);
    std::printf("slab tests compared: scalar, sse2%s\n", cpu_has_avx() ? ", avx" : "");
    std::printf("core smoke: %s\n", failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
