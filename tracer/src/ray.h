// A ray o + t d and the open interval of t it searches.
#pragma once

#include <limits>

#include "vec3.h"

namespace tracer {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The open interval (lo, hi) of ray parameters that count as hits.
struct Interval {
    double lo = 0.0;
    double hi = kInfinity;

    bool contains(double t) const { return t > lo && t < hi; }
};

struct Ray {
    Vec3 o;  // origin
    Vec3 d;  // direction, not necessarily unit length: t is in units of |d|

    Vec3 at(double t) const { return o + d * t; }
};

}  // namespace tracer
