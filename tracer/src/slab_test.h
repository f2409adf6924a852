// The ray-box slab test of the BVH's traversal, against a node's float bounds in
// double precision: SSE2 (part of every x86-64) where the compiler targets it,
// plain C++ elsewhere. Both give the same answer for every ray and box, NaN
// included: each scalar comparison is the one the SSE2 min/max instructions make.
#pragma once

#include <cfloat>

#include "ray.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tracer {

// A ray prepared once for the slab tests of a traversal.
struct SlabRay {
    double o[3], inv[3];  // origin and reciprocal direction

    explicit SlabRay(const Ray &ray)
        : o{ray.o.x, ray.o.y, ray.o.z}, inv{1.0 / ray.d.x, 1.0 / ray.d.y, 1.0 / ray.d.z} {}
};

// Widened by a few ulps so the rounding of the two products never drops a box the
// ray grazes (pbrt-v4's 1 + 2 gamma(3) argument, in double).
constexpr double kSlabWiden = 1.0 + 4.0 * DBL_EPSILON;

// Whether the ray meets box [lo, hi] within range, axis by axis. An origin exactly
// on a slab of a box the ray runs parallel to gives 0 * inf = NaN: that axis then
// leaves the entry bound unchanged and may close the exit bound, which only loses
// triangles lying in the ray's own plane, which the triangle test would miss anyway.
inline bool slab_hit_scalar(const float lo[3], const float hi[3], const SlabRay &r,
                            Interval range) {
    double t0 = range.lo, t1 = range.hi;
    for (int axis = 0; axis < 3; ++axis) {
        double a = (double(lo[axis]) - r.o[axis]) * r.inv[axis];
        double b = (double(hi[axis]) - r.o[axis]) * r.inv[axis];
        double near = b < a ? b : a, far = a > b ? a : b;
        t0 = near > t0 ? near : t0;
        t1 = far < t1 ? far : t1;
    }
    return t0 <= t1 * kSlabWiden;
}

// The same test with SSE2 where the compiler targets it (tests/cpp/core_smoke.cpp
// checks that the two agree, NaN cases included).
inline bool slab_hit(const float lo[3], const float hi[3], const SlabRay &r, Interval range) {
#if defined(__SSE2__)
    // Step 1: the x and y slabs in one register, z in another. (_mm_loadl_epi64
    // reads two floats through a type that may alias them.)
    const __m128 lo_xy = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(lo)));
    const __m128 hi_xy = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(hi)));
    const __m128d o_xy = _mm_loadu_pd(r.o), inv_xy = _mm_loadu_pd(r.inv);
    __m128d a = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(lo_xy), o_xy), inv_xy);
    __m128d b = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(hi_xy), o_xy), inv_xy);
    __m128d az = _mm_set_sd((double(lo[2]) - r.o[2]) * r.inv[2]);
    __m128d bz = _mm_set_sd((double(hi[2]) - r.o[2]) * r.inv[2]);
    // Step 2: near = b < a ? b : a, far = a > b ? a : b (what MINPD and MAXPD compute).
    __m128d near = _mm_min_pd(b, a), far = _mm_max_pd(a, b);
    __m128d near_z = _mm_min_sd(bz, az), far_z = _mm_max_sd(az, bz);
    // Step 3: the entry is the largest near, the exit the smallest far; a NaN
    // leaves the bound as it was.
    __m128d t0 = _mm_max_pd(near, _mm_set1_pd(range.lo));
    __m128d t1 = _mm_min_pd(far, _mm_set1_pd(range.hi));
    t0 = _mm_max_sd(_mm_max_sd(near_z, t0), _mm_unpackhi_pd(t0, t0));
    t1 = _mm_min_sd(_mm_min_sd(far_z, t1), _mm_unpackhi_pd(t1, t1));
    return _mm_comile_sd(t0, _mm_mul_sd(t1, _mm_set_sd(kSlabWiden)));
#else
    return slab_hit_scalar(lo, hi, r, range);
#endif
}

// The test above for two boxes at once, box k given by lo[axis][k] and
// hi[axis][k]: bit k of the result is set where the ray meets box k, and
// entry[k] receives where it enters it (the entry bound of the test).
inline int slab_hit_pair_scalar(const float lo[3][2], const float hi[3][2], const SlabRay &r,
                                Interval range, double entry[2]) {
    int hits = 0;
    for (int k = 0; k < 2; ++k) {
        double t0 = range.lo, t1 = range.hi;
        for (int axis = 0; axis < 3; ++axis) {
            double a = (double(lo[axis][k]) - r.o[axis]) * r.inv[axis];
            double b = (double(hi[axis][k]) - r.o[axis]) * r.inv[axis];
            double near = b < a ? b : a, far = a > b ? a : b;
            t0 = near > t0 ? near : t0;
            t1 = far < t1 ? far : t1;
        }
        entry[k] = t0;
        if (t0 <= t1 * kSlabWiden) hits |= 1 << k;
    }
    return hits;
}

inline int slab_hit_pair(const float lo[3][2], const float hi[3][2], const SlabRay &r,
                         Interval range, double entry[2]) {
#if defined(__SSE2__)
    // One lane per box, the axes in turn.
    __m128d t0 = _mm_set1_pd(range.lo), t1 = _mm_set1_pd(range.hi);
    for (int axis = 0; axis < 3; ++axis) {
        const __m128d o = _mm_set1_pd(r.o[axis]), inv = _mm_set1_pd(r.inv[axis]);
        const __m128 l =
            _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(lo[axis])));
        const __m128 h =
            _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(hi[axis])));
        __m128d a = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(l), o), inv);
        __m128d b = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(h), o), inv);
        t0 = _mm_max_pd(_mm_min_pd(b, a), t0);
        t1 = _mm_min_pd(_mm_max_pd(a, b), t1);
    }
    _mm_storeu_pd(entry, t0);
    return _mm_movemask_pd(_mm_cmple_pd(t0, _mm_mul_pd(t1, _mm_set1_pd(kSlabWiden))));
#else
    return slab_hit_pair_scalar(lo, hi, r, range, entry);
#endif
}

}  // namespace tracer
