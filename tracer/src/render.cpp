#include "render.h"

#include <chrono>
#include <cmath>

#include "sampler.h"

namespace tracer {

namespace {

// Pilot samples draw from their own random stream, apart from the final pass's.
constexpr uint64_t kPilotStream = uint64_t(1) << 40;

}  // namespace

RenderJob::RenderJob(Scene scene, int threads) : scene_(std::move(scene)) {
    int w = scene_.camera.width, h = scene_.camera.height;
    threads_ = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    tiles_x_ = (w + kTileSize - 1) / kTileSize;
    tile_count_ = tiles_x_ * ((h + kTileSize - 1) / kTileSize);
    n_ = int(std::lround(std::sqrt(double(scene_.settings.spp))));
    // A pilot only pays when the final pass takes more samples than it does.
    passes_ = scene_.settings.adaptive && n_ > kPilotStrata ? 2 : 1;
    size_t pixels = size_t(w) * h;
    out_.image.assign(pixels * 3, 0.0f);
    out_.object.assign(pixels, -1);
    out_.kinds.assign(pixels, 0);
    out_.shadowed.assign(pixels, 0);
    out_.reflected.assign(pixels, 0);
    out_.samples.assign(pixels, 0);
    out_.rays.assign(pixels, 0);
}

RenderJob::~RenderJob() {
    cancel();
    if (driver_.joinable()) driver_.join();
}

void RenderJob::start() {
    driver_ = std::thread([this] {
        drive();
        finished_ = true;
    });
}

bool RenderJob::wait(double timeout_seconds) {
    // Poll rather than block on a condition: the caller holds no lock and the
    // poll interval bounds how soon a Ctrl-C in Python is seen.
    using clock = std::chrono::steady_clock;
    auto deadline = clock::now() + std::chrono::duration<double>(timeout_seconds);
    while (!finished_ && clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (!finished_) return false;
    if (driver_.joinable()) driver_.join();
    return true;
}

void RenderJob::drive() {
    const int full = n_ * n_;
    if (passes_ == 1) {
        run_pass([&](int x, int y) { store(x, y, trace_pixel(x, y, n_, 0), full); });
        return;
    }
    // Step 1: the pilot pass, kept where the pixel and its neighbours agree.
    size_t pixels = size_t(scene_.camera.width) * scene_.camera.height;
    pilot_uniform_.assign(pixels, 0);
    pilot_signature_.assign(pixels, 0);
    const int pilot = kPilotStrata * kPilotStrata;
    run_pass([&](int x, int y) {
        PixelSum sum = trace_pixel(x, y, kPilotStrata, kPilotStream);
        size_t p = size_t(y) * scene_.camera.width + x;
        pilot_uniform_[p] = sum.uniform;
        pilot_signature_[p] = sum.signature;
        store(x, y, sum, pilot);
    });
    if (cancelled_) return;
    // Step 2: the full spp where the pilot found a difference.
    run_pass([&](int x, int y) {
        if (needs_refinement(x, y)) store(x, y, trace_pixel(x, y, n_, 0), full);
    });
}

void RenderJob::run_pass(const std::function<void(int, int)> &pixel) {
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    for (int i = 0; i < threads_; ++i)
        pool.emplace_back([&] {
            for (int tile; !cancelled_ && (tile = next++) < tile_count_;) {
                for_tile(tile, pixel);
                ++tiles_done_;
            }
        });
    for (auto &t : pool) t.join();
}

void RenderJob::for_tile(int tile, const std::function<void(int, int)> &pixel) {
    int x0 = (tile % tiles_x_) * kTileSize, y0 = (tile / tiles_x_) * kTileSize;
    int x1 = std::min(x0 + kTileSize, scene_.camera.width);
    int y1 = std::min(y0 + kTileSize, scene_.camera.height);
    // Cancellation is polled per pixel: at the highest spp a tile takes seconds.
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            if (cancelled_.load(std::memory_order_relaxed)) return;
            pixel(x, y);
        }
}

RenderJob::PixelSum RenderJob::trace_pixel(int x, int y, int strata, uint64_t stream) const {
    const uint64_t pixel = uint64_t(y) * scene_.camera.width + x;
    const int central = (strata / 2) * strata + strata / 2;  // stratum nearest the centre
    const double shift = scene_.faults.half_pixel_camera ? 0.5 : 0.0;
    PixelSum sum;
    // Sample s covers stratum (s % n, s / n), jittered within it; the samples are
    // summed in a fixed order so the result never depends on scheduling.
    for (int s = 0; s < strata * strata; ++s) {
        double u, v;
        jitter(scene_.settings.seed, pixel, stream + uint64_t(s), u, v);
        double fx = x + ((s % strata) + u) / strata + shift, fy = y + ((s / strata) + v) / strata;
        PathRecord rec = trace_path(scene_, scene_.camera.generate(fx, fy));
        sum.radiance += rec.radiance;
        sum.rays += rec.rays;
        if (rec.first.kind >= 0) sum.kinds |= uint8_t(1u << rec.first.kind);
        if (s == central) sum.object = rec.first_object;
        sum.shadowed |= rec.shadowed;
        sum.reflected = sum.reflected || rec.reflected;
        if (s == 0) sum.signature = rec.signature;
        sum.uniform = sum.uniform && rec.signature == sum.signature;
        sum.lo = min(sum.lo, rec.radiance);
        sum.hi = max(sum.hi, rec.radiance);
    }
    // Smooth but steep: the samples' spread says the mean is not yet the integral.
    double inv = 1.0 / (strata * strata);
    for (int c = 0; c < 3; ++c)
        if (sum.hi[c] - sum.lo[c] > kPilotContrast * sum.radiance[c] * inv + kPilotFloor)
            sum.uniform = false;
    return sum;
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

bool RenderJob::needs_refinement(int x, int y) const {
    const int w = scene_.camera.width, h = scene_.camera.height;
    size_t p = size_t(y) * w + x;
    if (!pilot_uniform_[p]) return true;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            size_t q = size_t(ny) * w + nx;
            if (!pilot_uniform_[q] || pilot_signature_[q] != pilot_signature_[p]) return true;
        }
    return false;
}

}  // namespace tracer
