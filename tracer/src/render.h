// Renders a scene on all cores, strip by strip, into an image and per-pixel masks.
// Each pixel is a pure function of the scene, the seed and its coordinates, so
// the output is bit-identical for any thread count or strip order.
//
// Adaptive mode renders in two passes (Whitted's own adaptive supersampling,
// 1980, with path signatures in place of colour differences).
//
// Step 1, the pilot, traces one sample at every pixel corner (a corner is
// shared by four pixels) and one at every pixel centre, each at its exact point,
// without jitter, and records each path's signature (integrator.h).
// Step 2 keeps a pixel at the pilot when its five samples share one signature:
// they then saw the same surfaces and the same lights at every bounce, so the
// radiance is smooth over the pixel (any straight edge through the pixel would
// separate its corners). Its value is the quadrature (corner mean + 2 x centre)
// / 3, exact for the quadratic part of the radiance. The difference between the
// corner mean and the centre estimates the error of that rule's parts; where it
// exceeds kSmoothTolerance the region is smooth but steep (a plane near its
// horizon) and the pixel is refined. A pixel next to one whose samples disagree
// may hold a feature thinner than the pilot's spacing: it is verified with
// (n / kVerifyDivisor)^2 jittered samples and refined only if one of them saw
// another path. A pixel whose own samples disagree but whose values differ by
// less than kSoftEdgeContrast (neighbouring facets of a mesh, say) takes those
// (n / kVerifyDivisor)^2 samples as its value if they stay within that bound.
// Refined pixels, at edges, shadow boundaries and reflected edges, get the full
// spp of stratified jittered samples: exactly the samples a plain render traces
// there.
// The decisions read only the finished pilot and the pixel's own samples, so
// they too are independent of threads.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "integrator.h"
#include "scene.h"
#include "zero_buffer.h"

namespace tracer {

// Zero until written; a finished render has written every pixel's image and object.
struct RenderOutput {
    ZeroBuffer<float> image;        // H x W x 3, linear RGB
    ZeroBuffer<int32_t> object;     // H x W, object hit by the central sample, -1 on a miss
    ZeroBuffer<uint8_t> kinds;      // H x W, bit per kind first hit by any sample
    ZeroBuffer<uint32_t> shadowed;  // H x W, bit per light occluded at any sample's first hit
    ZeroBuffer<uint8_t> reflected;  // H x W, 1 if any sample took a reflected ray
    ZeroBuffer<int32_t> samples;    // H x W, samples traced for the pixel
    ZeroBuffer<int64_t> rays;       // H x W, rays traced for the pixel
    ZeroBuffer<uint8_t> decision;   // H x W, a PixelDecision (kFull is 0)
};

// How the adaptive mode settled a pixel (kFull everywhere in a plain render).
enum PixelDecision : uint8_t {
    kFull,      // plain render: the full spp
    kKept,      // the pilot's quadrature
    kVerified,  // the pilot's quadrature, after the verify samples saw its path
    kSoftEdge,  // the verify samples' mean, over an edge of little contrast
    kRefined,   // the full spp, after the pilot
};
constexpr int kDecisionCount = 5;
// Their names, in code order: tracer.DECISIONS (exported by bindings.cpp).
constexpr const char *kDecisionNames[kDecisionCount] = {"full", "kept", "verified", "soft-edge",
                                                        "refined"};

// A render running on worker threads. start() returns at once; wait() blocks until
// it ends or for at most a timeout, so the caller can poll for progress and cancellation.
class RenderJob {
  public:
    // Rows per unit of work: whole rows, so that workers on neighbouring strips
    // share an output's cache line only where one strip ends and the next begins.
    // 16 x 16 tiles side by side shared a line of every output in every row (of the
    // byte-wide masks, four tiles did): at 1 spp, where a pixel's work is short,
    // two threads ran 1.3-1.6 times faster than one instead of 1.8-1.9. A 480-row
    // image is 240 strips, enough to balance 2..64 cores.
    static constexpr int kStripRows = 2;
    // From this many strata per axis a pixel's camera rays share one grid lookup:
    // its four corners' (pixel_cell), which cost less than the samples' own lookups.
    static constexpr int kSharedCellMinStrata = 3;
    // Camera samples handed to trace_paths at once.
    static constexpr int kBatch = 16;
    // At one sample per pixel, this many neighbouring pixels' samples are traced
    // together instead: one at a time they would overlap with nothing.
    static constexpr int kRowBatch = 4;
    // Verification samples draw from their own random stream, apart from the full pass's.
    static constexpr uint64_t kVerifyStream = uint64_t(1) << 40;
    // Largest difference between a pixel's corner mean and its centre, relative
    // to the pixel's value, of a pixel kept at the pilot. The kept quadrature
    // cancels the second-order term that this difference measures, so its own
    // error is a small fraction of it: 0.2% keeps it far under a Delta E of 0.01.
    static constexpr double kSmoothTolerance = 0.002;
    // Radiance below which differences are ignored: invisible after 8-bit sRGB encoding.
    static constexpr double kSmoothFloor = 1e-4;
    // A pixel beside a disagreeing neighbour is verified with (n / this)^2 samples.
    // Measured on the showcase bench scene at 256 spp: keeping such pixels
    // unchecked leaves a worst pixel of Delta E 10.4, refining them all gives 3.8
    // at 30 samples per pixel on average, verifying them 3.8 at 19.
    static constexpr int kVerifyDivisor = 2;
    // Widest spread of a pixel's sample values, relative to their mean, at which an
    // edge (samples that saw different paths) is soft enough to take the verify
    // count of samples instead of the full spp: neighbouring facets of a mesh, a
    // shadow edge on a dim surface. Measured on mirrors-and-mesh at 64 spp, the
    // mean spp needed for a Delta E mean of 0.005 against a 4096-spp Mitsuba
    // reference: 8.95 without soft edges, 7.60 at 0.02, 7.27 at 0.05, 7.43 at 0.1.
    static constexpr double kSoftEdgeContrast = 0.05;
    // The fewest strata per axis at which the pilot (about 2 samples per pixel) pays.
    static constexpr int kAdaptiveMinStrata = 2;
    // wait() timeouts from this many seconds on (a year; inf included) mean no
    // timeout: converted to the clock's ticks they could overflow.
    static constexpr double kLongestTimedWait = 3.2e7;

    RenderJob(Scene scene, int threads);
    ~RenderJob();
    RenderJob(const RenderJob &) = delete;
    RenderJob &operator=(const RenderJob &) = delete;

    void start();
    bool wait(double timeout_seconds);  // true once the render has finished or stopped
    void cancel() { cancelled_ = true; }
    bool cancelled() const { return cancelled_; }
    double progress() const { return double(strips_done_) / (strip_count_ * passes_); }
    // The finished render's outputs, moved out: a second call throws, as does a
    // call before wait() has returned true.
    RenderOutput take_output();
    const Scene &scene() const { return scene_; }

  private:
    // Accumulated samples of one pixel.
    struct PixelSum {
        Vec3 radiance;
        uint8_t kinds = 0;
        uint32_t shadowed = 0;
        bool reflected = false;
        int object = -1;
        int64_t rays = 0;
        uint64_t signature = 0;  // of the first sample
        bool uniform = true;     // every sample had the first one's signature
        Vec3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};

        // Adds sample s's record; sample `central` is the one nearest the centre,
        // and with `signatures` the adaptive pass's fields are kept too.
        void add(const PathRecord &rec, int s, int central, bool signatures);
    };
    // What the pilot says of a pixel.
    enum class Pilot { kKeep, kVerify, kSoftEdge, kRefine };
    // One pilot sample at a pixel corner.
    struct CornerSample {
        float radiance[3];
        uint64_t signature;
    };

    void drive();
    // A pass calls `pixel` on every pixel, each worker with its own blocker cache.
    using PixelFn = std::function<void(int, int, BlockerCache &)>;
    void run_pass(const PixelFn &pixel);
    void for_strip(int strip, const PixelFn &pixel, BlockerCache &blockers);
    PixelSum trace_pixel(int x, int y, int strata, uint64_t stream, BlockerCache &blockers) const;
    // The plain pass at one sample per pixel: pixels x..x + count - 1 of row y.
    void trace_row(int x, int y, int count, BlockerCache &blockers);
    Ray film_ray(double fx, double fy) const;
    // The camera ray through film point (fx, fy) as the numerics test it.
    Ray camera_ray(double fx, double fy) const;
    uint64_t key_of(int x, int y) const;  // the pixel's random key
    Ray sample_ray(int x, int y, uint64_t key, int strata, double width, uint64_t stream,
                   int s) const;
    bool pixel_cell(int x, int y, Candidates &cell) const;
    void store(int x, int y, const PixelSum &sum, int samples);
    void trace_pilot(int x, int y, BlockerCache &blockers);
    std::array<const CornerSample *, 4> corners_of(int x, int y) const;
    bool pilot_agrees(int x, int y) const;
    Pilot judge_pilot(int x, int y, Vec3 &value) const;
    bool pilot_is_soft(int x, int y) const;
    bool soft(const PixelSum &check, int samples) const;
    static bool within_soft_contrast(double lo, double hi, double mean);

    Scene scene_;
    int threads_;
    int strip_count_;
    int n_;  // strata per axis: spp = n * n
    int passes_;
    // Paths hash what they met (PathRecord::signature) only for adaptive sampling.
    bool signatures() const { return passes_ > 1; }
    RenderOutput out_;
    ZeroBuffer<CornerSample> corners_;       // (W + 1) x (H + 1), row-major
    ZeroBuffer<uint64_t> centre_signature_;  // W x H
    std::thread driver_;
    std::atomic<int> strips_done_{0};
    // Set by the driver as its last act, under `done_mutex_`, and signalled, so a
    // waiting caller wakes the moment the render ends rather than at its next poll.
    std::mutex done_mutex_;
    std::condition_variable done_;
    bool finished_ = false;
    bool taken_ = false;  // take_output() has moved out_ away
    std::atomic<bool> cancelled_{false};
};

}  // namespace tracer
