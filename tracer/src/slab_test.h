// The ray-box slab test of the BVH's traversal, two boxes at a time, against a
// node's float bounds in double precision: SSE2 (part of every x86-64) where the compiler targets
// it, plain C++ elsewhere. Both give the same answer for every ray and box, NaN included: each
// scalar comparison is the one the SSE2 min/max instructions make.
#pragma once

#include <cfloat>

#include "ray.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// AVX code compiled for its own functions (the target attribute) and run only
// where the CPU has it (cpu_has_avx), whatever the build's baseline.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TRACER_SLAB_AVX 1
#include <immintrin.h>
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

// Whether the ray meets two boxes within range, box k given by lo[axis][first + k]
// and hi[axis][first + k] (W boxes a row): bit k of the result is set where it
// meets box k, and entry[first + k] receives where it enters it (the entry bound
// of the test). An origin exactly on
// a slab of a box the ray runs parallel to gives 0 * inf = NaN: that axis then
// leaves the entry bound unchanged and may close the exit bound, which only loses
// triangles lying in the ray's own plane, which the triangle test would miss anyway.
template <int W>
int slab_hit_pair_scalar(const float (&lo)[3][W], const float (&hi)[3][W], const SlabRay &r,
                         Interval range, double *entry, int first = 0) {
    int hits = 0;
    for (int j = 0; j < 2; ++j) {
        const int k = first + j;
        double t0 = range.lo, t1 = range.hi;
        for (int axis = 0; axis < 3; ++axis) {
            double a = (double(lo[axis][k]) - r.o[axis]) * r.inv[axis];
            double b = (double(hi[axis][k]) - r.o[axis]) * r.inv[axis];
            double near = b < a ? b : a, far = a > b ? a : b;
            t0 = near > t0 ? near : t0;
            t1 = far < t1 ? far : t1;
        }
        entry[k] = t0;
        if (t0 <= t1 * kSlabWiden) hits |= 1 << j;
    }
    return hits;
}

// The same test with SSE2 where the compiler targets it (tests/cpp/core_smoke.cpp
// checks that the two agree, NaN cases included).
template <int W>
int slab_hit_pair(const float (&lo)[3][W], const float (&hi)[3][W], const SlabRay &r,
                  Interval range, double *entry, int first = 0) {
#if defined(__SSE2__)
    // One lane per box, the axes in turn.
    __m128d t0 = _mm_set1_pd(range.lo), t1 = _mm_set1_pd(range.hi);
    for (int axis = 0; axis < 3; ++axis) {
        const __m128d o = _mm_set1_pd(r.o[axis]), inv = _mm_set1_pd(r.inv[axis]);
        const __m128 l =
            _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(lo[axis] + first)));
        const __m128 h =
            _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(hi[axis] + first)));
        __m128d a = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(l), o), inv);
        __m128d b = _mm_mul_pd(_mm_sub_pd(_mm_cvtps_pd(h), o), inv);
        t0 = _mm_max_pd(_mm_min_pd(b, a), t0);
        t1 = _mm_min_pd(_mm_max_pd(a, b), t1);
    }
    _mm_storeu_pd(entry + first, t0);
    return _mm_movemask_pd(_mm_cmple_pd(t0, _mm_mul_pd(t1, _mm_set1_pd(kSlabWiden))));
#else
    return slab_hit_pair_scalar(lo, hi, r, range, entry, first);
#endif
}

// Four boxes lo[axis][0..3], as two pairs: bit k of the result for box k.
inline int slab_hit_quad(const float (&lo)[3][4], const float (&hi)[3][4], const SlabRay &r,
                         Interval range, double entry[4]) {
    const int first = slab_hit_pair(lo, hi, r, range, entry, 0);
    return first | slab_hit_pair(lo, hi, r, range, entry, 2) << 2;
}

#if TRACER_SLAB_AVX
// The same four in one AVX register: the same operations as the pairs' (min and
// max take their second operand where either is NaN, as SSE2's), so the same
// bits and entries for every ray and box.
__attribute__((target("avx"))) inline int slab_hit_quad_avx(const float (&lo)[3][4],
                                                            const float (&hi)[3][4],
                                                            const SlabRay &r, Interval range,
                                                            double entry[4]) {
    __m256d t0 = _mm256_set1_pd(range.lo), t1 = _mm256_set1_pd(range.hi);
    for (int axis = 0; axis < 3; ++axis) {
        const __m256d o = _mm256_set1_pd(r.o[axis]), inv = _mm256_set1_pd(r.inv[axis]);
        __m256d a = _mm256_mul_pd(_mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(lo[axis])), o), inv);
        __m256d b = _mm256_mul_pd(_mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(hi[axis])), o), inv);
        t0 = _mm256_max_pd(_mm256_min_pd(b, a), t0);
        t1 = _mm256_min_pd(_mm256_max_pd(a, b), t1);
    }
    _mm256_storeu_pd(entry, t0);
    return _mm256_movemask_pd(
        _mm256_cmp_pd(t0, _mm256_mul_pd(t1, _mm256_set1_pd(kSlabWiden)), _CMP_LE_OQ));
}

// Whether this CPU (and its OS) runs AVX instructions.
inline bool cpu_has_avx() { return __builtin_cpu_supports("avx"); }
#else
inline bool cpu_has_avx() { return false; }
#endif

}  // namespace tracer
