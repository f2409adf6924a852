// Triangles, stored as indices into one shared vertex array so that triangles
// sharing an edge test it with the same numbers (what makes a mesh watertight).
// One-sided by their normal (v2 - v1) x (v3 - v1), but never culled.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "ray.h"

namespace tracer {

// A ray prepared once for the watertight test of Woop, Benthin and Wald (2013):
// the axis kz of the largest direction component and the shear that maps the
// direction onto +z.
struct ShearedRay {
    int kx, ky, kz;
    double sx, sy, sz;

    explicit ShearedRay(const Ray &ray) {
        Vec3 a{std::fabs(ray.d.x), std::fabs(ray.d.y), std::fabs(ray.d.z)};
        kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (ray.d[kz] < 0.0) std::swap(kx, ky);  // keep the winding of the sheared triangle
        sx = ray.d[kx] / ray.d[kz];
        sy = ray.d[ky] / ray.d[kz];
        sz = 1.0 / ray.d[kz];
    }
};

// Watertight ray-triangle test: edge functions of the triangle's vertices in
// the ray's sheared frame, so a ray through a shared edge or vertex is counted
// by at least one of the triangles meeting there.
inline bool intersect_watertight(const Ray &ray, const ShearedRay &s, Vec3 v0, Vec3 v1, Vec3 v2,
                                 Interval range, double &t_hit) {
    // Step 1: vertices relative to the origin, sheared so the ray runs along +z.
    // (Arrays, so the ray's axes index them without a chain of selects.)
    const double a[3] = {v0.x - ray.o.x, v0.y - ray.o.y, v0.z - ray.o.z};
    const double b[3] = {v1.x - ray.o.x, v1.y - ray.o.y, v1.z - ray.o.z};
    const double c[3] = {v2.x - ray.o.x, v2.y - ray.o.y, v2.z - ray.o.z};
    double ax = a[s.kx] - s.sx * a[s.kz], ay = a[s.ky] - s.sy * a[s.kz];
    double bx = b[s.kx] - s.sx * b[s.kz], by = b[s.ky] - s.sy * b[s.kz];
    double cx = c[s.kx] - s.sx * c[s.kz], cy = c[s.ky] - s.sy * c[s.kz];
    // Step 2: the edge functions; mixed signs mean the ray passes outside.
    double u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
    double det = u + v + w;
    if (det == 0.0) return false;  // ray in the triangle's plane, or a degenerate triangle
    // Step 3: the distance, scaled by det until the final division.
    double t = (u * s.sz * a[s.kz] + v * s.sz * b[s.kz] + w * s.sz * c[s.kz]) / det;
    if (!range.contains(t)) return false;
    t_hit = t;
    return true;
}

// Which material, scene object and kind (triangle or mesh) a group of triangles has.
struct TriangleGroup {
    int material;
    int object;
    int kind;
};

struct TriangleSet {
    std::vector<Vec3> vertices;
    std::vector<int32_t> indices;  // 3 per triangle
    std::vector<int32_t> group;    // per triangle, into `groups`
    std::vector<TriangleGroup> groups;
    std::vector<Vec3> normals;  // per triangle, from compute_normals()
    // Per triangle, its index in the scene's order before an acceleration structure
    // reordered them (empty: not reordered); ties at equal t go to the lowest.
    std::vector<int32_t> source;

    size_t size() const { return group.size(); }
    int32_t rank(size_t tri) const { return source.empty() ? int32_t(tri) : source[tri]; }
    Vec3 vertex(size_t tri, int corner) const { return vertices[indices[3 * tri + corner]]; }

    // The unit normal (v2 - v1) x (v3 - v1) of every triangle, stored once: a hit
    // on a triangle needs it twice and would otherwise pay a square root and a
    // division for it each time, on the path to every shadow ray.
    void compute_normals() {
        normals.resize(size());
        for (size_t tri = 0; tri < size(); ++tri) {
            Vec3 v0 = vertex(tri, 0);
            normals[tri] = normalize(cross(vertex(tri, 1) - v0, vertex(tri, 2) - v0));
        }
    }

    Vec3 normal(size_t tri) const { return normals[tri]; }

    // Moves a point onto the triangle's plane.
    Vec3 project(size_t tri, Vec3 p) const {
        Vec3 n = normal(tri);
        return p - n * dot(n, p - vertex(tri, 0));
    }
};

}  // namespace tracer
