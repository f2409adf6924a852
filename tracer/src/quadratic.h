// Roots of a t^2 + 2 b t + c = 0 without catastrophic cancellation.
#pragma once

#include <cmath>

namespace tracer {

// Solves a t^2 + 2 b t + c = 0 given the reduced discriminant `disc` = b^2 - a c,
// computed by the caller in whatever stable form its geometry allows. Returns
// false when there is no real root. The root of larger magnitude comes from
// q = -(b + sign(b) sqrt(disc)), which adds numbers of the same sign; the other
// is c / q (Vieta), so neither subtracts nearly equal values.
inline bool solve_quadratic(double a, double b, double c, double disc, double &t0, double &t1) {
    if (!(disc >= 0.0) || !(a > 0.0)) return false;  // also rejects NaN
    double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) {  // b == 0 and disc == 0: a double root at 0
        t0 = t1 = 0.0;
        return true;
    }
    t0 = c / q;
    t1 = q / a;
    if (t0 > t1) std::swap(t0, t1);
    return true;
}

}  // namespace tracer
