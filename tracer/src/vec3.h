// A 3-vector of doubles and the few operations the tracer needs.
#pragma once

#include <algorithm>
#include <cmath>

// Forced inline where the compiler would otherwise call it: a Vec3 argument (24
// bytes) travels through the stack in a call, which costs more than the body.
// TRACER_NOINLINE keeps a function out of its callers. TRACER_INLINE_LTO marks a
// function defined in one .cpp that link-time optimisation must inline into its
// callers in others (without LTO it is an ordinary call): GCC's own limits kept
// the scene's queries out of the integrator, whose size they would grow.
#if defined(__GNUC__)
#define TRACER_INLINE inline __attribute__((always_inline))
#define TRACER_NOINLINE __attribute__((noinline))
#define TRACER_INLINE_LTO __attribute__((always_inline))
#else
#define TRACER_INLINE inline
#define TRACER_NOINLINE
#define TRACER_INLINE_LTO
#endif

namespace tracer {

struct Vec3 {
    double x = 0, y = 0, z = 0;

    double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(double s, Vec3 a) { return a * s; }
inline Vec3 operator*(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline Vec3 operator/(Vec3 a, double s) { return a * (1.0 / s); }
inline Vec3 &operator+=(Vec3 &a, Vec3 b) { return a = a + b; }

inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
TRACER_INLINE double length(Vec3 a) { return std::sqrt(dot(a, a)); }
TRACER_INLINE Vec3 normalize(Vec3 a) { return a / length(a); }
inline Vec3 min(Vec3 a, Vec3 b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 max(Vec3 a, Vec3 b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
// The vector of `length` along coordinate axis 0 (x), 1 (y) or 2 (z).
inline Vec3 axis_vector(int axis, double length) {
    Vec3 v{0, 0, 0};
    (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = length;
    return v;
}
inline double max_abs_component(Vec3 a) {
    return std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)});
}

}  // namespace tracer
