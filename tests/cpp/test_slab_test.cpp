// The slab tests of slab_test.h: SSE2, AVX and scalar give the same answers.
#include <cmath>

#include "check.h"
#include "sampler.h"
#include "slab_test.h"

using namespace tracer;

namespace {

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

}  // namespace

TEST(slab_tests_agree) {
    const int bad = slab_disagreements();
    CHECK(bad == 0, "%d disagreements (compared: scalar, sse2%s)", bad,
          cpu_has_avx() ? ", avx" : "");
}
