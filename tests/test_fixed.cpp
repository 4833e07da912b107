// Fixed-point formats: compile-time conversion, rounding, saturation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>

#include "glint/fixed.hpp"
#include "glint_sim/quantize.hpp"

using namespace glint;

// Conversions happen in the compiler; these are checked there.
static_assert(u1_15::from_real(1.0).raw == 32768);
static_assert(u1_15::from_real(0.5).raw == 16384);
static_assert(q2_30::from_real(-1.0).raw == -(1 << 30));
static_assert(q2_14::from_real(1.0 / 3).raw == 5461);
static_assert(q20_12::from_real(-0.5 / 4096).raw == 0, "halves round up: -0.5 LSB -> 0");
static_assert(q20_12::from_real(-1.5 / 4096).raw == -1, "halves round up: -1.5 LSB -> -1");
static_assert(q20_12::from_real(100000.0).raw == 100000 * 4096);
static_assert(u5_11::from_real(16.0).raw == 16 * 2048, "HDR intensities up to 16 fit");
static_assert(sizeof(q2_14) == 2 && sizeof(u1_15) == 2 && sizeof(q2_30) == 4, "a format costs its Rep only");

TEST(Fixed, RunTimeQuantizeMatchesCompileTime) {
    constexpr double values[] = {0.0, 1.0, 0.1, 0.123456789, 0.999999, 1.0 / 3};
    constexpr u1_15 ct[] = {u1_15::from_real(values[0]), u1_15::from_real(values[1]), u1_15::from_real(values[2]),
                            u1_15::from_real(values[3]), u1_15::from_real(values[4]), u1_15::from_real(values[5])};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(sim::quantize<u1_15>(values[i]), ct[i]) << values[i];
    EXPECT_THROW(sim::quantize<u1_15>(2.0), std::out_of_range);
    EXPECT_THROW(sim::quantize<u1_15>(-0.01), std::out_of_range);
}

TEST(Fixed, AdditionSaturatesInsteadOfWrapping) {
    EXPECT_EQ((q2_30::max() + q2_30::from_raw(1)).raw, INT32_MAX);
    EXPECT_EQ((q2_30::min() - q2_30::from_raw(1)).raw, INT32_MIN);
    EXPECT_EQ((u1_15::from_raw(60000) + u1_15::from_raw(10000)).raw, 65535);
    EXPECT_EQ((u1_15::from_raw(100) - u1_15::from_raw(200)).raw, 0);
    EXPECT_EQ((-q2_14::min()).raw, INT16_MAX);
}

TEST(Fixed, ProductsRoundToNearestAndSaturate) {
    std::mt19937_64 rng(1);
    for (int i = 0; i < 200000; ++i) {
        const auto a = static_cast<std::int32_t>(rng());
        const auto b = static_cast<std::int32_t>(rng());
        const std::int64_t exact = static_cast<std::int64_t>(a) * b;
        // round(exact / 2^30), halves up, computed independently with long double.
        const long double want = std::floor(static_cast<long double>(exact) / 1073741824.0L + 0.5L);
        const long double clamped = std::fmin(std::fmax(want, static_cast<long double>(INT32_MIN)),
                                              static_cast<long double>(INT32_MAX));
        ASSERT_EQ((q2_30::from_raw(a) * q2_30::from_raw(b)).raw, static_cast<std::int32_t>(clamped)) << a << " * " << b;
    }
    // Unsigned 16-bit: exhaustive over a grid of the whole range.
    for (std::uint32_t a = 0; a <= 65535; a += 97)
        for (std::uint32_t b = 0; b <= 65535; b += 89) {
            const std::uint32_t want = std::min<std::uint32_t>((a * b + (1u << 14)) >> 15, 65535);
            ASSERT_EQ((u1_15::from_raw(static_cast<std::uint16_t>(a)) * u1_15::from_raw(static_cast<std::uint16_t>(b))).raw, want);
        }
}

TEST(Fixed, MixedFormatProducts) {
    // u5_11 × u1_15 -> u8_24: the intensity-times-reflectance product of the model, exact (shift of 2 bits).
    const auto ip = u5_11::from_real(16.0);
    const auto k = u1_15::from_real(0.75);
    EXPECT_EQ(mul<u8_24>(ip, k).raw, static_cast<std::uint32_t>(12.0 * (1 << 24)));
    EXPECT_EQ(mul<u1_15>(u1_15::one(), u1_15::one()), u1_15::one());
}

TEST(Fixed, ConvertRoundsAndSaturates) {
    EXPECT_EQ(convert<u1_15>(q2_30::from_raw(-5)).raw, 0);
    EXPECT_EQ(convert<u1_15>(q2_30::one()).raw, 32768);
    EXPECT_EQ(convert<u1_15>(q2_30::from_raw((1 << 14) + (1 << 15))).raw, 2);  // 1.5 LSB -> 2
    EXPECT_EQ(convert<q2_14>(q2_30::max()).raw, INT16_MAX);
    EXPECT_EQ(convert<q2_30>(q2_14::from_raw(-3)).raw, -3 << 16);
    EXPECT_EQ(convert<u1_15>(u8_24::from_raw(0xFFFFFFFFu)).raw, 65535);
    EXPECT_EQ(convert<q2_30>(q20_12::from_real(3.0)).raw, INT32_MAX);
}

// sub_saturated: the 64-bit difference saturated to 32 bits (saturate()), at the range's ends and over random
// pairs of every magnitude.
TEST(Integer, SubtractionSaturatesAsTheWideDifference) {
    constexpr std::int32_t lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
    auto check = [](std::int32_t a, std::int32_t b) {
        ASSERT_EQ(detail::sub_saturated(a, b), detail::saturate<std::int32_t>(std::int64_t{a} - b)) << a << " - " << b;
    };
    for (const std::int32_t a : {lo, lo + 1, -1, 0, 1, hi - 1, hi})
        for (const std::int32_t b : {lo, lo + 1, -1, 0, 1, hi - 1, hi}) check(a, b);
    std::mt19937 rng(5);
    for (int i = 0; i < 100000; ++i) {
        const auto a = static_cast<std::int32_t>(rng()) >> (rng() % 32), b = static_cast<std::int32_t>(rng()) >> (rng() % 32);
        check(a, b);
    }
    static_assert(detail::sub_saturated(lo, 1) == lo && detail::sub_saturated(hi, -1) == hi && detail::sub_saturated(5, 7) == -2);
}

TEST(Integer, BitLengthAndIsqrt) {
    for (int b = 0; b < 64; ++b)
        for (std::uint64_t v : {std::uint64_t{1} << b, (std::uint64_t{1} << b) | 1u, (std::uint64_t{1} << b) - 1}) {
            int want = 0;
            for (std::uint64_t x = v; x != 0; x >>= 1) ++want;
            ASSERT_EQ(detail::bit_length(v), want) << v;
        }
    for (std::uint32_t v = 0; v < 70000; ++v) {
        int want = 0;
        for (std::uint32_t x = v; x != 0; x >>= 1) ++want;
        ASSERT_EQ(detail::bit_length(v), want) << v;
        const std::uint64_t r = detail::isqrt(v);
        ASSERT_TRUE(r * r <= v && (r + 1) * (r + 1) > v) << v;
    }
}

// The 64 x 16-bit product (ARMv6-M's exact plane values in the rasterizer) equals the plain one modulo 2^64:
// the extremes and 10^6 random pairs.
TEST(Integer, Product64By16IsExact) {
    using glint::detail::mul_u64_u16;
    const std::uint64_t edges[] = {0, 1, 0xFFFFFFFFu, 0x100000000u, 0xFFFFFFFFFFFFFFFFu, 0x8000000000000000u, 0x00000000FFFF0000u, 0x7FFFFFFFFFFFFFFFu};
    for (std::uint64_t a : edges)
        for (std::uint32_t b : {0u, 1u, 2u, 0x8000u, 0xFFFFu}) ASSERT_EQ(mul_u64_u16(a, b), a * b) << a << " * " << b;
    std::mt19937_64 rng(13);
    for (int i = 0; i < 1000000; ++i) {
        const std::uint64_t a = rng();
        const auto b = static_cast<std::uint32_t>(rng() & 0xFFFFu);
        ASSERT_EQ(mul_u64_u16(a, b), a * b) << a << " * " << b;
    }
    static_assert(mul_u64_u16(0xFFFFFFFFFFFFFFFFu, 0xFFFFu) == 0xFFFFFFFFFFFFFFFFu * 0xFFFFu);
}

// The 16-bit-halves product (ARMv6-M's path to 64-bit products) equals the plain one: the extremes and 10^6
// random pairs, signed and unsigned.
TEST(Integer, ProductFromHalvesIsExact) {
    using glint::detail::mul_wide_halves;
    const std::int32_t edges[] = {0, 1, -1, 2, -2, 0xFFFF, -0xFFFF, 0x10000, -0x10000, 0x7FFF, -0x8000, INT32_MAX, INT32_MIN, INT32_MIN + 1};
    for (std::int32_t a : edges)
        for (std::int32_t b : edges) {
            ASSERT_EQ(mul_wide_halves(a, b), std::int64_t{a} * b) << a << " * " << b;
            const auto ua = static_cast<std::uint32_t>(a), ub = static_cast<std::uint32_t>(b);
            ASSERT_EQ(mul_wide_halves(ua, ub), std::uint64_t{ua} * ub) << ua << " * " << ub;
        }
    std::mt19937 rng(11);
    for (int i = 0; i < 1000000; ++i) {
        const auto ua = static_cast<std::uint32_t>(rng()), ub = static_cast<std::uint32_t>(rng());
        ASSERT_EQ(mul_wide_halves(ua, ub), std::uint64_t{ua} * ub);
        const auto a = static_cast<std::int32_t>(ua), b = static_cast<std::int32_t>(ub);
        ASSERT_EQ(mul_wide_halves(a, b), std::int64_t{a} * b);
        ASSERT_EQ(mul_wide_halves(static_cast<std::int16_t>(ua), b), std::int64_t{static_cast<std::int16_t>(ua)} * b);
    }
    static_assert(mul_wide_halves(INT32_MIN, INT32_MIN) == std::int64_t{INT32_MIN} * INT32_MIN);
}
