// The triangle that last blocked a shadow ray towards each light, kept by each
// worker thread. A pixel's samples, and neighbouring pixels, send nearly parallel
// shadow rays towards a light, which mostly meet the same triangle: it is tested
// before the BVH is traversed. A shadow query asks whether any triangle blocks
// the segment, and the traversal finds one wherever one does (its box tests are
// conservative), so the answer is the same whichever triangle is tried first:
// the cache changes the work, never the image, whatever the thread count.
#pragma once

#include <cstdint>

#include "scene.h"

namespace tracer {

struct BlockerCache {
    int32_t triangle[kMaxLights];  // by light; -1: none yet

    BlockerCache() {
        for (int32_t &t : triangle) t = -1;
    }
};

}  // namespace tracer
