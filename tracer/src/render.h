// Renders a scene on all cores, tile by tile, into an image and per-pixel masks.
// Each pixel is a pure function of the scene, the seed and its coordinates, so
// the output is bit-identical for any thread count or tile order.
//
// Adaptive mode renders in two passes. The pilot pass traces 2 x 2 stratified
// samples per pixel and records each path's signature (integrator.h). A pixel
// whose pilot samples agree, in signature and within kPilotContrast in radiance,
// and whose 8 neighbours agree with it, lies inside one smooth region of a
// Whitted image: its pilot mean is kept. (The contrast test catches smooth but
// steep regions, such as a plane near its horizon.) Every other
// pixel, at an edge, a shadow boundary or a reflected edge, gets the full spp.
// The decision reads only the finished pilot pass, so it too is independent of
// threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include "integrator.h"
#include "scene.h"

namespace tracer {

struct RenderOutput {
    std::vector<float> image;        // H x W x 3, linear RGB
    std::vector<int32_t> object;     // H x W, object hit by the central sample, -1 on a miss
    std::vector<uint8_t> kinds;      // H x W, bit per kind first hit by any sample
    std::vector<uint32_t> shadowed;  // H x W, bit per light occluded at any sample's first hit
    std::vector<uint8_t> reflected;  // H x W, 1 if any sample took a reflected ray
    std::vector<int32_t> samples;    // H x W, samples traced for the pixel
    std::vector<int64_t> rays;       // H x W, rays traced for the pixel
};

// A render running on worker threads. start() returns at once; wait() blocks for
// at most a timeout so the caller can poll for progress and cancellation.
class RenderJob {
  public:
    static constexpr int kTileSize = 16;    // pixels; small enough to balance 2..64 cores
    static constexpr int kPilotStrata = 2;  // adaptive pilot: 2 x 2 samples per pixel
    // Largest spread of the pilot samples, relative to their mean, of a pixel kept
    // at the pilot: 1% keeps the pilot mean's error far under a Delta E of 0.1.
    static constexpr double kPilotContrast = 0.01;
    // Radiance below which spreads are ignored: invisible after 8-bit sRGB encoding.
    static constexpr double kPilotFloor = 1e-4;

    RenderJob(Scene scene, int threads);
    ~RenderJob();
    RenderJob(const RenderJob &) = delete;
    RenderJob &operator=(const RenderJob &) = delete;

    void start();
    bool wait(double timeout_seconds);  // true once the render has finished or stopped
    void cancel() { cancelled_ = true; }
    bool cancelled() const { return cancelled_; }
    double progress() const { return double(tiles_done_) / (tile_count_ * passes_); }
    const RenderOutput &output() const { return out_; }
    const Scene &scene() const { return scene_; }

  private:
    // Accumulated samples of one pixel.
    struct PixelSum {
        Vec3 radiance;
        uint8_t kinds = 0;
        uint32_t shadowed = 0;
        bool reflected = false;
        int object = -1;
        bool uniform = true;  // every sample had the same signature
        uint64_t signature = 0;
        int64_t rays = 0;
        Vec3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
    };

    void drive();
    void run_pass(const std::function<void(int, int)> &pixel);
    void for_tile(int tile, const std::function<void(int, int)> &pixel);
    PixelSum trace_pixel(int x, int y, int strata, uint64_t stream) const;
    void store(int x, int y, const PixelSum &sum, int samples);
    bool needs_refinement(int x, int y) const;

    Scene scene_;
    int threads_;
    int tiles_x_, tile_count_;
    int n_;  // strata per axis: spp = n * n
    int passes_;
    RenderOutput out_;
    std::vector<uint8_t> pilot_uniform_;
    std::vector<uint64_t> pilot_signature_;
    std::thread driver_;
    std::atomic<int> tiles_done_{0};
    std::atomic<bool> finished_{false};
    std::atomic<bool> cancelled_{false};
};

}  // namespace tracer
