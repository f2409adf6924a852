#include "render.h"

#include <chrono>
#include <cmath>

#include "integrator.h"
#include "sampler.h"

namespace tracer {

RenderJob::RenderJob(Scene scene, int threads) : scene_(std::move(scene)) {
    int w = scene_.camera.width, h = scene_.camera.height;
    threads_ = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    tiles_x_ = (w + kTileSize - 1) / kTileSize;
    tile_count_ = tiles_x_ * ((h + kTileSize - 1) / kTileSize);
    n_ = int(std::lround(std::sqrt(double(scene_.settings.spp))));
    size_t pixels = size_t(w) * h;
    out_.image.assign(pixels * 3, 0.0f);
    out_.object.assign(pixels, -1);
    out_.kinds.assign(pixels, 0);
    out_.shadowed.assign(pixels, 0);
    out_.reflected.assign(pixels, 0);
}

RenderJob::~RenderJob() {
    cancel();
    for (auto &t : pool_)
        if (t.joinable()) t.join();
}

void RenderJob::start() {
    workers_running_ = threads_;
    for (int i = 0; i < threads_; ++i) pool_.emplace_back([this] { worker(); });
}

bool RenderJob::wait(double timeout_seconds) {
    // Poll rather than block on a condition: the caller holds no lock and the
    // poll interval bounds how soon a Ctrl-C in Python is seen.
    using clock = std::chrono::steady_clock;
    auto deadline = clock::now() + std::chrono::duration<double>(timeout_seconds);
    while (workers_running_ > 0 && clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (workers_running_ > 0) return false;
    for (auto &t : pool_)
        if (t.joinable()) t.join();
    return true;
}

void RenderJob::worker() {
    for (int tile; !cancelled_ && (tile = next_tile_++) < tile_count_;) {
        render_tile(tile);
        ++tiles_done_;
    }
    --workers_running_;
}

void RenderJob::render_tile(int tile) {
    int x0 = (tile % tiles_x_) * kTileSize, y0 = (tile / tiles_x_) * kTileSize;
    int x1 = std::min(x0 + kTileSize, scene_.camera.width);
    int y1 = std::min(y0 + kTileSize, scene_.camera.height);
    // Cancellation is polled per pixel: at the highest spp a tile takes seconds.
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            if (cancelled_.load(std::memory_order_relaxed)) return;
            render_pixel(x, y);
        }
}

void RenderJob::render_pixel(int x, int y) {
    const int w = scene_.camera.width;
    const uint64_t pixel = uint64_t(y) * w + x;
    const int central = (n_ / 2) * n_ + n_ / 2;  // stratum nearest the pixel centre
    const double shift = scene_.faults.half_pixel_camera ? 0.5 : 0.0;
    Vec3 sum;
    uint8_t kinds = 0;
    uint32_t shadowed = 0;
    bool reflected = false;
    // Sample s covers stratum (s % n, s / n), jittered within it; the samples are
    // summed in a fixed order so the result never depends on scheduling.
    for (int s = 0; s < n_ * n_; ++s) {
        double u, v;
        jitter(scene_.settings.seed, pixel, uint64_t(s), u, v);
        double fx = x + ((s % n_) + u) / n_ + shift, fy = y + ((s / n_) + v) / n_;
        PathRecord rec = trace_path(scene_, scene_.camera.generate(fx, fy));
        sum += rec.radiance;
        if (rec.first.kind >= 0) kinds |= uint8_t(1u << rec.first.kind);
        if (s == central) out_.object[pixel] = rec.first_object;
        shadowed |= rec.shadowed;
        reflected = reflected || rec.reflected;
    }
    double inv = 1.0 / (n_ * n_);
    out_.image[pixel * 3 + 0] = float(sum.x * inv);
    out_.image[pixel * 3 + 1] = float(sum.y * inv);
    out_.image[pixel * 3 + 2] = float(sum.z * inv);
    out_.kinds[pixel] = kinds;
    out_.shadowed[pixel] = shadowed;
    out_.reflected[pixel] = reflected;
}

}  // namespace tracer
