// Whole renders (render.h): finite images, the same bytes at every thread count in
// every numerics mode and with adaptive sampling, ray queries, a job cancelled
// mid-render; dispatch by virtual call (shape.h) gives the image dispatch by kind does.
#include <cmath>

#include "check.h"
#include "queries.h"
#include "scene_fixture.h"

using namespace tracer;
using namespace tracer::testing;

namespace {

const Numerics kModes[] = {{false, Offset::kRobust},
                           {false, Offset::kEpsilon},
                           {true, Offset::kEpsilon},
                           {true, Offset::kSkipSelf}};

void same_at_one_and_three_threads(const Scene &s, const char *what) {
    std::vector<float> one, three;
    CHECK(render(s, 1, one) && render(s, 3, three), "%s: non-finite image", what);
    CHECK(one == three, "%s: thread counts disagree", what);
}

}  // namespace

TEST(render_is_the_same_at_any_thread_count) {
    const char *names[] = {"robust", "robust-epsilon", "tutorial", "tutorial-skip-self"};
    for (int m = 0; m < 4; ++m) same_at_one_and_three_threads(make_scene(kModes[m]), names[m]);
}

TEST(adaptive_render_is_the_same_at_any_thread_count) {
    // The pilot's corner grid and the refinement pass, on an image whose sides are
    // not multiples of the tile size.
    Scene s = make_scene({});
    s.settings.spp = 16;
    s.settings.adaptive = true;
    s.camera = Camera::look_at({0, 2.5, -8}, {0, 0.8, 0}, {0, 1, 0}, 50, 37, 21);
    same_at_one_and_three_threads(s, "adaptive");
}

TEST(ray_queries_run_in_every_mode) {
    for (const Numerics &mode : kModes) {
        const Scene s = make_scene(mode);
        int hits = 0;
        for (int i = 0; i < 200; ++i) {
            const double a = i * 0.1;
            const Ray ray{{0, 2.5, -8}, {std::sin(a), -0.3, std::cos(a)}};
            hits += shadow_query(s, ray, {0, 6, 0}) >= 0;
            bounce_query(s, ray, 8);
        }
        CHECK(hits > 0, "no camera ray of the 200 hits the scene");
    }
}

TEST(virtual_dispatch_gives_the_same_image) {
    Scene s = make_scene({});
    std::vector<float> kind, virt;
    CHECK(render(s, 2, kind), "non-finite image");
    s.settings.virtual_dispatch = true;
    CHECK(render(s, 2, virt), "non-finite image by virtual dispatch");
    CHECK(kind == virt, "virtual dispatch differs");
}

TEST(a_cancelled_job_stops_and_joins) {
    // Destroyed mid-render, the job must stop and join its workers cleanly (the
    // sanitizers and valgrind watch this one).
    Scene s = make_scene({});
    s.settings.spp = 1024;
    RenderJob job(s, 2);
    job.start();
    job.wait(0.02);
    job.cancel();
}
