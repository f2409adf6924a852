// Shadow queries (blocker_cache.h): the blocker tried first never changes the answer.
#include "check.h"
#include "random.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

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

}  // namespace

TEST(blocker_hints_keep_shadows) {
    const int bad = blocker_disagreements();
    CHECK(bad == 0, "%d shadow queries change with their hint", bad);
}
