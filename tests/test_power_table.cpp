// Specular power tables: exhaustive accuracy against std::pow, monotonicity, size, compile-time generation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "glint/power_table.hpp"
#include "glint_sim/accuracy.hpp"
#include "glint_sim/exponents.hpp"
#include "glint_sim/quantize.hpp"
#include "support/report.hpp"

using namespace glint;

static_assert(sizeof(PowerTable<>) <= 300, "the aim: at most 300 bytes per exponent");

namespace {

// Every table is made by the compiler, as firmware makes them.
template <std::size_t N>
consteval std::array<PowerTable<>, N> tables_for(const std::array<double, N>& ns) {
    std::array<PowerTable<>, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = power_table(ns[i]);
    return out;
}
constexpr auto listed = tables_for(sim::listed_exponents);
constexpr auto random_n = tables_for(sim::random_exponents);
constexpr auto extreme = tables_for(sim::extreme_exponents);

static_assert(listed[0](q2_30::one()) == u1_15::one(), "x = 1 gives exactly 1");
static_assert(listed[7](q2_30::zero()) == u1_15::zero());

std::string row(const sim::TableAccuracy& r) {
    char b[160];
    std::snprintf(b, sizeof b, "  n = %10.4f: max error %.4f LSB at x = %.8f, monotone %s, %llu classes", r.n,
                  r.max_error_lsb, r.worst_x, r.monotone ? "yes" : "NO", static_cast<unsigned long long>(r.classes));
    return b;
}

template <std::size_t N>
double check_all(const std::array<PowerTable<>, N>& tabs, const std::array<double, N>& ns, double bound, const char* title) {
    double worst = 0;
    std::string text = std::string("Specular tables, ") + title + " (exhaustive over every q2_30 input in [0, 1], " +
                       std::to_string(sizeof(PowerTable<>)) + " bytes each):";
    for (std::size_t i = 0; i < N; ++i) {
        const auto r = sim::measure_table(tabs[i], ns[i]);
        text += "\n" + row(r);
        EXPECT_TRUE(r.monotone) << "n = " << ns[i];
        EXPECT_TRUE(r.classes_constant) << "n = " << ns[i];
        EXPECT_LE(r.max_error_lsb, bound) << "n = " << ns[i];
        worst = std::fmax(worst, r.max_error_lsb);
    }
    char tail[96];
    std::snprintf(tail, sizeof tail, "\n  max over these exponents: %.4f LSB (bound asserted: %.2f LSB)", worst, bound);
    test::report("power_table", text + tail);
    return worst;
}

}  // namespace

TEST(PowerTable, ListedExponentsWithinHalfLsb) { check_all(listed, sim::listed_exponents, 0.5, "listed n"); }
TEST(PowerTable, RandomRealExponentsWithinHalfLsb) { check_all(random_n, sim::random_exponents, 0.5, "20 seeded random real n in [1, 1024]"); }
TEST(PowerTable, ExponentsUpTo1e4BoundedAndMonotone) { check_all(extreme, sim::extreme_exponents, 0.5, "n beyond 1024"); }

TEST(PowerTable, RunTimeBuilderIsBitIdenticalToCompileTime) {
    for (std::size_t i = 0; i < listed.size(); ++i) {
        const PowerTable<> rt = sim::power_table_at_run_time(sim::listed_exponents[i]);
        EXPECT_EQ(rt.scale, listed[i].scale);
        EXPECT_EQ(rt.shift, listed[i].shift);
        EXPECT_EQ(rt.tk_end, listed[i].tk_end);
        for (int e = 0; e <= 128; ++e) ASSERT_EQ(rt.entry[e], listed[i].entry[e]) << "n " << sim::listed_exponents[i] << " entry " << e;
    }
}

// Independent of the class argument in measure_table: random inputs straight through the lookup.
TEST(PowerTable, RandomInputsAgreeWithPow) {
    std::mt19937_64 rng(6);
    for (std::size_t i = 0; i < random_n.size(); ++i) {
        const double n = sim::random_exponents[i];
        const double x0 = std::pow(2.0, -20.0 / n);
        std::uniform_real_distribution<double> u(x0, 1.0);
        for (int k = 0; k < 20000; ++k) {
            const q2_30 x = sim::quantize<q2_30>(u(rng));
            const double got = random_n[i](x).raw / 32768.0;
            ASSERT_NEAR(got, std::pow(sim::real(x), n), 0.5 / 255) << "n " << n << " x " << sim::real(x);
        }
    }
}

TEST(PowerTable, InputsOutsideZeroOneAreClamped) {
    const auto& t = listed[7];  // n = 32
    EXPECT_EQ(t(q2_30::from_raw(-5)).raw, 0);
    EXPECT_EQ(t(q2_30::min()).raw, 0);
    EXPECT_EQ(t(q2_30::max()), u1_15::one());
    EXPECT_EQ(t(q2_30::from_raw((1 << 30) + 1)), u1_15::one());
}

// Beyond the required exponents: 512 log-spaced real n over [1, 1024] (tables built at run time, which
// RunTimeBuilderIsBitIdenticalToCompileTime shows are the compiler's tables), each checked exhaustively.
TEST(PowerTable, DenseSweepOfRealExponents) {
    double worst = 0, worst_n = 0;
    bool monotone = true;
    for (int i = 0; i < 512; ++i) {
        const double n = std::pow(1024.0, i / 511.0);
        const auto r = sim::measure_table(sim::power_table_at_run_time(n), n);
        monotone = monotone && r.monotone && r.classes_constant;
        if (r.max_error_lsb > worst) {
            worst = r.max_error_lsb;
            worst_n = n;
        }
    }
    char b[160];
    std::snprintf(b, sizeof b, "Dense sweep, 512 log-spaced n in [1, 1024], exhaustive: max error %.4f LSB (at n = %.4f), monotone %s",
                  worst, worst_n, monotone ? "yes" : "NO");
    test::report("power_table", b);
    EXPECT_TRUE(monotone);
    EXPECT_LE(worst, 0.5);
}
