// solve_quadratic (quadratic.h): the roots of a t^2 + 2 b t + c = 0, exactly where
// they are representable, on every branch: two roots, a double root at 0, roots of
// either sign, and no root.
#include "check.h"
#include "quadratic.h"

using namespace tracer;

namespace {

struct Case {
    double a, b, c;  // disc = b^2 - a c, exact for these
    bool real;
    double t0, t1;
};

// Chosen so that every step is exact: q = -(b + sign(b) sqrt(disc)) comes out at
// 0 (a double root at 0), at 1 (where a slip in the q == 0 test would show) and
// at other values, with b of both signs.
constexpr Case kCases[] = {
    {1.0, -0.5, 0.0, true, 0.0, 1.0},   // t^2 - t: q = 1
    {1.0, 0.5, 0.0, true, -1.0, 0.0},   // t^2 + t: q = -1
    {1.0, 0.0, 0.0, true, 0.0, 0.0},    // t^2: q = 0, a double root at 0
    {1.0, -1.5, 2.0, true, 1.0, 2.0},   // (t - 1)(t - 2): q = 2
    {2.0, -3.0, 4.0, true, 1.0, 2.0},   // 2 (t - 1)(t - 2): q = 4
    {1.0, 1.0, -3.0, true, -3.0, 1.0},  // (t + 3)(t - 1): q = -3
    {4.0, -2.0, 1.0, true, 0.5, 0.5},   // (2t - 1)^2: a double root, disc 0
    {1.0, 0.0, 1.0, false, 0.0, 0.0},   // t^2 + 1: none
    {0.0, -1.0, 1.0, false, 0.0, 0.0},  // a = 0 is refused
};

}  // namespace

TEST(quadratic_roots_are_exact_on_every_branch) {
    for (const Case &k : kCases) {
        double t0 = -99.0, t1 = -99.0;
        const bool real = solve_quadratic(k.a, k.b, k.c, k.b * k.b - k.a * k.c, t0, t1);
        CHECK(real == k.real, "a %g b %g c %g: real %d", k.a, k.b, k.c, int(real));
        if (real && k.real)
            CHECK(t0 == k.t0 && t1 == k.t1, "a %g b %g c %g: roots %.17g %.17g, expected %g %g",
                  k.a, k.b, k.c, t0, t1, k.t0, k.t1);
    }
}
