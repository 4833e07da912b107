// Attenuation f_att = min(1 / (a + b d + c d^2), 1) against the formula in double precision.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "glint/attenuation.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/reference.hpp"
#include "support/report.hpp"

using namespace glint;

namespace {
Length length_of(double d) {
    // The length of a q20_12 vector (d, 0, 0), as the model computes it from positions.
    const Vec3<q20_12> a{};
    const Vec3<q20_12> b{sim::quantize<q20_12>(d), q20_12::zero(), q20_12::zero()};
    return direction_between<q2_30>(a, b).length;
}
double as_double(Length l) { return std::ldexp(static_cast<double>(l.mant), l.exp); }
}  // namespace

TEST(Attenuation, MatchesFormulaOverWideRanges) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (int i = 0; i < 300000; ++i) {
        auto lu = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
        const Attenuation k{sim::quantize<u16_16>(u(rng) < 0.2 ? 0.0 : lu(1e-3, 100)),
                            sim::quantize<u16_16>(u(rng) < 0.3 ? 0.0 : lu(1e-4, 1000)),
                            sim::quantize<u16_16>(u(rng) < 0.3 ? 0.0 : lu(1e-4, 1e4))};
        const Length d = length_of(lu(1e-3, 5e5));
        const double want = ref::attenuation(sim::real(k.a), sim::real(k.b), sim::real(k.c), as_double(d));
        worst = std::fmax(worst, std::fabs(sim::real(attenuation(k, d)) - want) * 255);
    }
    test::report("attenuation", "attenuation: max error " + std::to_string(worst) + " LSB (8-bit) over 3e5 cases, d in [1e-3, 5e5]");
    EXPECT_LE(worst, 0.01);
}

TEST(Attenuation, WellDefinedAtTheEdges) {
    const Length zero{};
    EXPECT_EQ(attenuation({u16_16::zero(), u16_16::zero(), u16_16::zero()}, zero), u1_15::one()) << "a = b = c = 0, d = 0";
    EXPECT_EQ(attenuation({u16_16::zero(), u16_16::zero(), u16_16::zero()}, length_of(1e5)), u1_15::one()) << "a = b = c = 0";
    EXPECT_EQ(attenuation({sim::quantize<u16_16>(4.0), u16_16::one(), u16_16::one()}, zero).raw, 8192) << "d = 0 gives 1/a";
    EXPECT_EQ(attenuation({sim::quantize<u16_16>(0.5), u16_16::zero(), u16_16::zero()}, zero), u1_15::one()) << "min(1/a, 1)";
    // d = 1e5 with c = 1e4: the exact value is 1e-14; d^2 must not overflow into a large f.
    EXPECT_EQ(attenuation({u16_16::one(), u16_16::zero(), sim::quantize<u16_16>(1e4)}, length_of(1e5)).raw, 0);
    EXPECT_EQ(attenuation({u16_16::one(), u16_16::max(), u16_16::max()}, Length{0x7FFFFFFFu, 1000}).raw, 0);
    // Microscopic distances still count: d = 2^-12 with c = 65535 gives 1/(1 + 65535 / 2^24).
    EXPECT_NEAR(sim::real(attenuation({u16_16::one(), u16_16::zero(), u16_16::max()}, length_of(std::ldexp(1.0, -12)))),
                1 / (1 + 65535.99998 / 16777216.0), 4e-5);
    // The constant-1 case the firmware specializes on.
    EXPECT_TRUE(Attenuation{}.is_none());
    EXPECT_EQ(attenuation(Attenuation{}, length_of(12345.0)), u1_15::one());
}
