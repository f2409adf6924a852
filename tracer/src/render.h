// Renders a scene on all cores, tile by tile, into an image and per-pixel masks.
// Each pixel is a pure function of the scene, the seed and its coordinates, so
// the output is bit-identical for any thread count or tile order.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "scene.h"

namespace tracer {

struct RenderOutput {
    std::vector<float> image;        // H x W x 3, linear RGB
    std::vector<int32_t> object;     // H x W, object hit by the central sample, -1 on a miss
    std::vector<uint8_t> kinds;      // H x W, bit per kind first hit by any sample
    std::vector<uint32_t> shadowed;  // H x W, bit per light occluded at any sample's first hit
    std::vector<uint8_t> reflected;  // H x W, 1 if any sample took a reflected ray
};

// A render running on worker threads. start() returns at once; wait() blocks for
// at most a timeout so the caller can poll for progress and cancellation.
class RenderJob {
  public:
    static constexpr int kTileSize = 16;  // pixels; small enough to balance 2..64 cores

    RenderJob(Scene scene, int threads);
    ~RenderJob();
    RenderJob(const RenderJob &) = delete;
    RenderJob &operator=(const RenderJob &) = delete;

    void start();
    bool wait(double timeout_seconds);  // true once every worker has finished
    void cancel() { cancelled_ = true; }
    bool cancelled() const { return cancelled_; }
    double progress() const { return double(tiles_done_) / tile_count_; }
    const RenderOutput &output() const { return out_; }
    const Scene &scene() const { return scene_; }

  private:
    void worker();
    void render_tile(int tile);
    void render_pixel(int x, int y);

    Scene scene_;
    int threads_;
    int tiles_x_, tile_count_;
    int n_;  // strata per axis: spp = n * n
    RenderOutput out_;
    std::vector<std::thread> pool_;
    std::atomic<int> next_tile_{0};
    std::atomic<int> tiles_done_{0};
    std::atomic<int> workers_running_{0};
    std::atomic<bool> cancelled_{false};
};

}  // namespace tracer
