// The compile-time math that builds tables: accurate enough that table entries are correctly rounded.
#include <gtest/gtest.h>

#include <cmath>

#include "glint/detail/ctmath.hpp"

namespace ct = glint::detail::ct;

TEST(CtMath, MatchesLibm) {
    for (double x = 1e-6; x < 50; x *= 1.013) {
        EXPECT_NEAR(ct::log(x), std::log(x), 1e-14 * std::fmax(1.0, std::fabs(std::log(x)))) << x;
        EXPECT_NEAR(ct::sqrt(x), std::sqrt(x), 1e-15 * std::sqrt(x)) << x;
    }
    for (double y = -700; y < 700; y += 0.37) EXPECT_NEAR(ct::exp(y) / std::exp(y), 1.0, 1e-13) << y;
    for (double t = 1e-12; t < 1; t *= 1.07) EXPECT_NEAR(ct::log1p(-t), std::log1p(-t), 1e-15 * std::fabs(std::log1p(-t))) << t;
    for (double n : {1.0, 2.5, 32.0, 1024.0, 1e4})
        // std::pow(1 - t, n) would lose t to the rounding of 1 - t: the reference is exp(n log1p(-t)).
        for (double t = 1e-9; t < 1; t *= 1.3) EXPECT_NEAR(ct::pow1m(t, n), std::exp(n * std::log1p(-t)), 1e-14) << t << " " << n;
    for (double d = 0; d <= 90; d += 0.25) EXPECT_NEAR(ct::cos_degrees(d), std::cos(d * M_PI / 180), 1e-15) << d;
}

static_assert(ct::cos_degrees(90.0) == 0.0 && ct::cos_degrees(0.0) == 1.0);
