// Stratified jittered samples whose random numbers are a pure function of
// (seed, pixel, sample index): the image does not depend on threads or tiling.
#pragma once

#include <cstdint>

namespace tracer {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// Uniform double in [0, 1) from the top 53 bits.
inline double to_unit(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

// The key of one pixel's random stream, computed once for all its samples.
inline uint64_t pixel_key(uint64_t seed, uint64_t pixel) { return mix64(mix64(seed) ^ pixel); }

// The jitter (u, v) in [0, 1)^2 for one sample of the pixel with that key.
inline void jitter(uint64_t key, uint64_t sample, double &u, double &v) {
    uint64_t h = mix64(key ^ sample);
    u = to_unit(h);
    v = to_unit(mix64(h));
}

}  // namespace tracer
