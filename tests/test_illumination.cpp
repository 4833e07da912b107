// The whole illumination model against the double-precision judge, over 10^6 seeded random cases.
#include <gtest/gtest.h>

#include <cstdio>

#include "glint_sim/accuracy.hpp"
#include "support/report.hpp"

using namespace glint;

TEST(Illumination, MillionRandomCasesWithinHalfLsbBeforeRounding) {
    sim::ModelOptions o;  // 10^6 cases, every light type, 1-8 lights, n <= 1024, Ip <= 1.5
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Illumination model (q2_30 directions) vs the double judge, " + std::to_string(o.cases) +
                                     " cases, every light type, 1-8 lights, n <= 1024, Ip <= 1.5:\n" + s.summary());
    EXPECT_EQ(s.samples, 3 * o.cases);
    EXPECT_LE(s.max_lsb, 0.5);
}

// Phong shading's per-pixel model under directional lights (render.hpp): the same bound as illuminate().
TEST(Illumination, DirectionalPhongForPhongShading) {
    sim::ModelOptions o;
    o.cases = 300000;
    o.seed = 7;
    o.directional_phong = true;
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Phong shading's model under directional lights (detail::DirectionalPhong) vs the double judge, " +
                                     std::to_string(o.cases) + " cases, 1-8 lights, n <= 1024, Ip <= 1.5:\n" + s.summary());
    EXPECT_EQ(s.samples, 3 * o.cases);
    EXPECT_LE(s.max_lsb, 0.5);
}

TEST(Illumination, HdrIntensitiesUpTo16) {
    sim::ModelOptions o;
    o.cases = 200000;
    o.seed = 16;
    o.max_intensity = 16;
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Illumination model (q2_30), HDR Ip <= 16, " + std::to_string(o.cases) + " cases:\n" + s.summary());
    // Roundings of the u1_15 factors are multiplied by Ip: the 0.5 LSB target is for Ip <= 1.5; this is the
    // bound measured for Ip <= 16.
    EXPECT_LE(s.max_lsb, 1.0);
}

// The 32-bit-products variant: no accuracy target of its own. Its direction error (~2^-15) is amplified by n
// near a highlight and flips the N·L > 0 gate at grazing light; the figures are printed and a bound on the
// bulk of the distribution is kept so that a regression shows.
TEST(Illumination, FastDirectionsQ2_14) {
    for (double n : {32.0, 1024.0}) {
        sim::ModelOptions o;
        o.cases = 200000;
        o.fast_directions = true;
        o.spots = false;
        o.max_n = n;
        const sim::ErrorStats s = sim::compare_model(o);
        test::report("illumination", "Illumination model, q2_14 directions (32-bit products only), directional and point "
                                     "lights, n <= " + std::to_string(static_cast<int>(n)) + ":\n" + s.summary());
        std::uint64_t within_1 = 0;
        for (std::size_t i = 0; i < 11; ++i) within_1 += s.histogram[i];
        const double share = static_cast<double>(within_1) / static_cast<double>(s.samples);
        std::printf("share within 1 LSB: %.5f\n", share);
        EXPECT_GE(share, n <= 32 ? 0.999 : 0.95);  // measured: 0.9996 and 0.957
    }
}
