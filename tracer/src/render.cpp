#include "render.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sampler.h"
#include "scratch.h"
#include "shape.h"

namespace tracer {

RenderJob::RenderJob(Scene scene, int threads) : scene_(std::move(scene)) {
    if (scene_.settings.virtual_dispatch) scene_.shapes = make_shapes(scene_);
    int w = scene_.camera.width, h = scene_.camera.height;
    threads_ = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    strip_count_ = (h + kStripRows - 1) / kStripRows;
    n_ = int(std::lround(std::sqrt(double(scene_.settings.spp))));
    // A pilot only pays when the final pass takes more samples than it does.
    passes_ = scene_.settings.adaptive && n_ >= kAdaptiveMinStrata ? 2 : 1;
    size_t pixels = size_t(w) * h;
    static_assert(kFull == 0, "a zero decision is a plain render's");
    out_ = {ZeroBuffer<float>(pixels * 3), ZeroBuffer<int32_t>(pixels), ZeroBuffer<uint8_t>(pixels),
            ZeroBuffer<uint32_t>(pixels),  ZeroBuffer<uint8_t>(pixels), ZeroBuffer<int32_t>(pixels),
            ZeroBuffer<int64_t>(pixels),   ZeroBuffer<uint8_t>(pixels)};
}

RenderJob::~RenderJob() {
    cancel();
    if (driver_.joinable()) driver_.join();
}

void RenderJob::start() {
    driver_ = std::thread([this] {
        drive();
        std::lock_guard<std::mutex> lock(done_mutex_);
        finished_ = true;
        done_.notify_all();
    });
}

bool RenderJob::wait(double timeout_seconds) {
    // Blocks on the driver's signal for at most the timeout: the caller holds the
    // GIL released and polls, so the timeout bounds how soon a Ctrl-C in Python
    // is seen, while the end of the render wakes it at once.
    {
        std::unique_lock<std::mutex> lock(done_mutex_);
        const auto done = [this] { return finished_; };
        // An infinite (or absurd) timeout would overflow the clock: wait unbounded.
        if (!(timeout_seconds < kLongestTimedWait))
            done_.wait(lock, done);
        else if (!done_.wait_for(
                     lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)), done))
            return false;
    }
    if (driver_.joinable()) driver_.join();
    return true;
}

RenderOutput RenderJob::take_output() {
    {
        std::lock_guard<std::mutex> lock(done_mutex_);
        if (!finished_) throw std::logic_error("the render has not finished");
    }
    if (taken_) throw std::logic_error("the render's outputs were already taken");
    taken_ = true;
    return std::move(out_);
}

void RenderJob::drive() {
    const int full = n_ * n_;
    if (passes_ == 1 && full == 1) {
        // Every kRowBatch-th pixel traces itself and the next ones of its row (a
        // strip is whole rows, so one worker holds them all).
        const int w = scene_.camera.width;
        run_pass([&](int x, int y, BlockerCache &b) {
            if (x % kRowBatch == 0) trace_row(x, y, std::min(kRowBatch, w - x), b);
        });
        return;
    }
    if (passes_ == 1) {
        run_pass(
            [&](int x, int y, BlockerCache &b) { store(x, y, trace_pixel(x, y, n_, 0, b), full); });
        return;
    }
    const size_t w = scene_.camera.width, h = scene_.camera.height;
    corners_ = ZeroBuffer<CornerSample>((w + 1) * (h + 1));
    centre_signature_ = ZeroBuffer<uint64_t>(w * h);
    // Step 1: the pilot, every corner and every centre.
    run_pass([&](int x, int y, BlockerCache &b) { trace_pilot(x, y, b); });
    if (cancelled_) return;
    // Step 2: the pilot's quadrature where it holds, else the full spp. A pixel
    // that agrees with itself but not with a neighbour is first verified with
    // fewer jittered samples: only if one of them sees another path does it
    // take the full spp.
    const int verify = std::max(1, n_ / kVerifyDivisor);
    run_pass([&](int x, int y, BlockerCache &blockers) {
        Vec3 value;
        size_t p = size_t(y) * w + x;
        Pilot verdict = judge_pilot(x, y, value);
        PixelDecision decision = kKept;
        if (verdict == Pilot::kSoftEdge || verdict == Pilot::kVerify) {
            PixelSum check = trace_pixel(x, y, verify, kVerifyStream, blockers);
            if (verdict == Pilot::kSoftEdge && soft(check, verify * verify)) {
                out_.decision[p] = kSoftEdge;
                return store(x, y, check, verify * verify);
            }
            out_.samples[p] += verify * verify;
            out_.rays[p] += check.rays;
            bool same = check.uniform && check.signature == centre_signature_[p];
            verdict = verdict == Pilot::kVerify && same ? Pilot::kKeep : Pilot::kRefine;
            decision = kVerified;
        }
        if (verdict == Pilot::kKeep) {
            out_.decision[p] = decision;
            for (int c = 0; c < 3; ++c) out_.image[p * 3 + c] = float(value[c]);
        } else {
            out_.decision[p] = kRefined;
            store(x, y, trace_pixel(x, y, n_, 0, blockers), full);
        }
    });
}

void RenderJob::run_pass(const PixelFn &pixel) {
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    for (int i = 0; i < threads_; ++i)
        pool.emplace_back([&] {
            BlockerCache blockers;
            for (int strip; !cancelled_ && (strip = next++) < strip_count_;) {
                for_strip(strip, pixel, blockers);
                ++strips_done_;
            }
        });
    for (auto &t : pool) t.join();
}

void RenderJob::for_strip(int strip, const PixelFn &pixel, BlockerCache &blockers) {
    const int y0 = strip * kStripRows, y1 = std::min(y0 + kStripRows, scene_.camera.height);
    // Cancellation is polled per pixel: at the highest spp a strip takes seconds.
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < scene_.camera.width; ++x) {
            if (cancelled_.load(std::memory_order_relaxed)) return;
            pixel(x, y, blockers);
        }
}

// The camera ray through film point (fx, fy), shifted half a pixel by the planted fault.
Ray RenderJob::film_ray(double fx, double fy) const {
    const double shift = scene_.faults.half_pixel_camera ? 0.5 : 0.0;
    return scene_.camera.generate(fx + shift, fy);
}

Ray RenderJob::camera_ray(double fx, double fy) const {
    Ray ray = film_ray(fx, fy);
    // The tutorial's single-precision tests run as the tutorial runs them, on unit
    // rays: their rounding, and so what the hard-case suite shows of them, depends
    // on the length.
    if (scene_.numerics.tutorial_intersect) ray.d = normalize(ray.d);
    return ray;
}

uint64_t RenderJob::key_of(int x, int y) const {
    return pixel_key(scene_.settings.seed, uint64_t(y) * scene_.camera.width + x);
}

// Sample s of pixel (x, y) covers stratum (s % strata, s / strata), of `width`
// 1 / strata, jittered within it from the pixel's key and `stream`.
TRACER_INLINE Ray RenderJob::sample_ray(int x, int y, uint64_t key, int strata, double width,
                                        uint64_t stream, int s) const {
    double u, v;
    jitter(key, stream + uint64_t(s), u, v);
    return camera_ray(x + (s % strata + u) * width, y + (s / strata + v) * width);
}

// The camera grid's list for every ray through pixel (x, y), where the rays
// through its four corners fall in one cell: a ray's direction is affine in its
// film point, so every ray of the pixel lies in the cone of the corner rays.
bool RenderJob::pixel_cell(int x, int y, Candidates &cell) const {
    Vec3 corners[4];
    for (int k = 0; k < 4; ++k) corners[k] = film_ray(x + (k & 1), y + (k >> 1)).d;
    return scene_.camera_grid.candidates_of_cone(corners, 4, cell);
}

RenderJob::PixelSum RenderJob::trace_pixel(int x, int y, int strata, uint64_t stream,
                                           BlockerCache &blockers) const {
    const uint64_t key = key_of(x, y);
    const int central = (strata / 2) * strata + strata / 2;  // stratum nearest the centre
    PixelSum sum;
    // Sample s covers stratum (s % n, s / n), jittered within it; the samples are
    // summed in a fixed order so the result never depends on scheduling. Scaling
    // by 1 / n is the division exactly where n is a power of two (spp 1, 4, 16,
    // 64, 256) and within an ulp elsewhere, without a division per sample.
    const double width = 1.0 / strata;
    Candidates cell;
    const bool shared = strata >= kSharedCellMinStrata && pixel_cell(x, y, cell);
    // Samples are traced a batch at a time (trace_paths), their records summed in
    // sample order.
    const int count = strata * strata;
    Scratch<Ray, kBatch> rays;
    Scratch<PathRecord, kBatch> recs;
    for (int s = 0; s < count; ++s) {
        if (s % kBatch == 0) {
            const int n = std::min(kBatch, count - s);
            for (int k = 0; k < n; ++k)
                rays.set(k, sample_ray(x, y, key, strata, width, stream, s + k));
            trace_paths(scene_, rays.data(), n, shared ? &cell : nullptr, signatures(), &blockers,
                        recs.data());
        }
        sum.add(recs[s % kBatch], s, central, signatures());
    }
    return sum;
}

void RenderJob::PixelSum::add(const PathRecord &rec, int s, int central, bool signatures) {
    radiance += rec.radiance;
    rays += rec.rays;
    if (rec.first.kind >= 0) kinds |= uint8_t(1u << rec.first.kind);
    if (s == central) object = rec.first_object;
    shadowed |= rec.shadowed;
    reflected = reflected || rec.reflected;
    if (!signatures) return;  // the rest only adaptive sampling reads
    if (s == 0) signature = rec.signature;
    uniform = uniform && rec.signature == signature;
    lo = min(lo, rec.radiance), hi = max(hi, rec.radiance);
}

void RenderJob::trace_row(int x, int y, int count, BlockerCache &blockers) {
    // Each pixel's one sample as trace_pixel takes it: 1 stratum, stream 0.
    Scratch<Ray, kRowBatch> rays;
    Scratch<PathRecord, kRowBatch> recs;
    for (int k = 0; k < count; ++k)
        rays.set(k, sample_ray(x + k, y, key_of(x + k, y), 1, 1.0, 0, 0));
    trace_paths(scene_, rays.data(), count, nullptr, signatures(), &blockers, recs.data());
    for (int k = 0; k < count; ++k) {
        PixelSum sum;
        sum.add(recs[k], 0, 0, signatures());
        store(x + k, y, sum, 1);
    }
}

void RenderJob::store(int x, int y, const PixelSum &sum, int samples) {
    size_t p = size_t(y) * scene_.camera.width + x;
    double inv = 1.0 / samples;
    out_.image[p * 3 + 0] = float(sum.radiance.x * inv);
    out_.image[p * 3 + 1] = float(sum.radiance.y * inv);
    out_.image[p * 3 + 2] = float(sum.radiance.z * inv);
    out_.object[p] = sum.object;
    // A refined pixel keeps what its pilot saw in the masks as well.
    out_.kinds[p] |= sum.kinds;
    out_.shadowed[p] |= sum.shadowed;
    out_.reflected[p] |= sum.reflected;
    out_.samples[p] += samples;
    out_.rays[p] += sum.rays;
}

void RenderJob::trace_pilot(int x, int y, BlockerCache &blockers) {
    const int w = scene_.camera.width, h = scene_.camera.height;
    size_t p = size_t(y) * w + x;
    // The centre, then the corners this pixel owns: its top-left one, and on the
    // last column or row the ones beyond, so that every corner is traced once and
    // counted once. Traced together (trace_paths).
    constexpr int kMost = 5;  // the centre and, at the last pixel, four corners
    Scratch<Ray, kMost> rays;
    size_t corner[kMost];  // the index of ray k's corner, from k = 1
    int count = 0;
    rays.set(count++, camera_ray(x + 0.5, y + 0.5));
    for (int cy = y; cy <= y + (y == h - 1); ++cy)
        for (int cx = x; cx <= x + (x == w - 1); ++cx) {
            corner[count] = size_t(cy) * (w + 1) + cx;
            rays.set(count++, camera_ray(cx, cy));
        }
    Scratch<PathRecord, kMost> recs;
    trace_paths(scene_, rays.data(), count, nullptr, signatures(), &blockers, recs.data());
    // The centre's record fills the masks and, for now, the image.
    PixelSum sum;
    sum.add(recs[0], 0, 0, signatures());
    store(x, y, sum, 1);
    centre_signature_[p] = recs[0].signature;
    for (int k = 1; k < count; ++k) {
        CornerSample &c = corners_[corner[k]];
        for (int i = 0; i < 3; ++i) c.radiance[i] = float(recs[k].radiance[i]);
        c.signature = recs[k].signature;
        out_.samples[p] += 1;
        out_.rays[p] += recs[k].rays;
    }
}

// A pixel's four pilot corners: top left, top right, bottom left, bottom right.
std::array<const RenderJob::CornerSample *, 4> RenderJob::corners_of(int x, int y) const {
    const size_t top = size_t(y) * (scene_.camera.width + 1) + x;
    const size_t bottom = top + scene_.camera.width + 1;
    return {&corners_[top], &corners_[top + 1], &corners_[bottom], &corners_[bottom + 1]};
}

bool RenderJob::pilot_agrees(int x, int y) const {
    const uint64_t centre = centre_signature_[size_t(y) * scene_.camera.width + x];
    for (const CornerSample *c : corners_of(x, y))
        if (c->signature != centre) return false;
    return true;
}

// Whether values from lo to hi, of mean `mean`, differ by at most kSoftEdgeContrast.
bool RenderJob::within_soft_contrast(double lo, double hi, double mean) {
    return !(hi - lo > kSoftEdgeContrast * mean + kSmoothFloor);
}

// Whether the pilot's five values (the centre is in the image until the second
// pass) differ by less than kSoftEdgeContrast of their mean, in every channel.
bool RenderJob::pilot_is_soft(int x, int y) const {
    const int w = scene_.camera.width;
    const size_t p = size_t(y) * w + x;
    for (int k = 0; k < 3; ++k) {
        double lo = out_.image[p * 3 + k], hi = lo, sum = lo;
        for (const CornerSample *c : corners_of(x, y)) {
            double v = c->radiance[k];
            lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
        }
        if (!within_soft_contrast(lo, hi, sum / 5.0)) return false;
    }
    return true;
}

// Whether the verify samples of a soft edge stayed within its contrast bound.
bool RenderJob::soft(const PixelSum &check, int samples) const {
    for (int k = 0; k < 3; ++k)
        if (!within_soft_contrast(check.lo[k], check.hi[k], check.radiance[k] / samples))
            return false;
    return true;
}

RenderJob::Pilot RenderJob::judge_pilot(int x, int y, Vec3 &value) const {
    const int w = scene_.camera.width, h = scene_.camera.height;
    // Step 1: the pixel's own five samples saw one path signature.
    if (!pilot_agrees(x, y)) return pilot_is_soft(x, y) ? Pilot::kSoftEdge : Pilot::kRefine;
    // Step 2: the quadrature, unless the corners and the centre differ too much.
    const size_t p = size_t(y) * w + x;
    const auto c = corners_of(x, y);
    double v[3];
    for (int k = 0; k < 3; ++k) {
        double mid = out_.image[p * 3 + k];
        double mean = (double(c[0]->radiance[k]) + c[1]->radiance[k] + c[2]->radiance[k] +
                       c[3]->radiance[k]) /
                      4.0;
        v[k] = (mean + 2.0 * mid) / 3.0;
        if (std::abs(mean - mid) > kSmoothTolerance * v[k] + kSmoothFloor) return Pilot::kRefine;
    }
    value = Vec3{v[0], v[1], v[2]};
    // Step 3: a neighbour whose samples disagree may hold a feature thinner than
    // the pilot's spacing that slipped between this pixel's samples.
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int nx = x + dx, ny = y + dy;
            if (nx >= 0 && ny >= 0 && nx < w && ny < h && !pilot_agrees(nx, ny))
                return Pilot::kVerify;
        }
    return Pilot::kKeep;
}

}  // namespace tracer
