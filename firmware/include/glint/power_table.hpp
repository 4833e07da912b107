// glint/power_table.hpp — x^n by a windowed lookup table: the specular power (R·V)^n or (N·H)^n and the
// spotlight falloff cos^p.
//
// Conventions
//   - Input x in q2_30, output u1_15 (1.0 = 32768). n is any real in [1, 10^6], fixed when the table is made.
//   - The table covers only the window where x^n >= 2^-15 (x >= 2^(-15/n)); below it the result is 0 (error
//     < 2^-15 = 0.008 LSB of an 8-bit channel). The window is indexed by t = 1 - x, which keeps full precision
//     near the peak x = 1 where the curve is steepest (slope n).
//   - t is rounded to at most 16 significant bits of the window (`shift`), multiplied by `scale` into a
//     position with 24 fraction bits over `Intervals` intervals, and the two neighbouring entries are
//     interpolated linearly with a 16-bit weight. All run-time products are 16 x 16 -> 32 bit (one MULS each).
//   - Error: linear interpolation of e^u over u in [-15 ln 2, 0] with 128 intervals is below
//     (10.4/128)^2 / 8 = 0.21 LSB for every n (the window maps x^n onto that same curve); entry rounding and the
//     16-bit rounding of t add < 0.05 LSB. The exhaustive test in tests/test_power_table.cpp prints the measured
//     maximum for each exponent. Monotone non-decreasing in x by construction (monotone entries, monotone index).
//   - Size: sizeof(PowerTable<128>) = 268 bytes per exponent (129 entries of 2 bytes + 10 bytes of parameters).
//   - Cost: inside the window one rounding shift, two 32-bit multiplies (index, interpolation) and two loads;
//     outside it a compare and a return. Instruction counts on Cortex-M come from the QEMU harness.
//   - Tables are made by the compiler: `constexpr auto t = glint::power_table(32.0);`. The maker evaluates
//     x^n in double precision, so it must only ever run at compile time on the target (host tools may run it
//     at run time for scenes read from files).
#pragma once

#include <cstdint>

#include "glint/detail/ctmath.hpp"
#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"

namespace glint {

template <int Intervals = 128>
struct PowerTable {
    static_assert(Intervals >= 8 && Intervals <= 256, "PowerTable: 8 to 256 intervals (the position has 24 fraction bits)");
    static constexpr int intervals = Intervals;
    static constexpr int pos_frac = 24;
    static constexpr double cutoff_log2 = -15.0;  // the window starts where x^n = 2^-15

    std::uint32_t scale = 0;   // position = round(t / 2^shift) * scale, 24 fraction bits
    std::uint32_t tk_end = 0;  // rounded t at or past which the result is 0
    std::uint16_t shift = 0;
    std::uint16_t entry[static_cast<unsigned>(Intervals) + 1u] = {};  // u1_15 values of x^n at the interval ends, entry[0] = 1.0

    constexpr u1_15 operator()(q2_30 x) const {
        constexpr std::int32_t one = std::int32_t{1} << 30;
        if (x.raw <= 0) return u1_15::zero();
        if (x.raw >= one) return u1_15::from_raw(entry[0]);
        const std::uint32_t t = static_cast<std::uint32_t>(one - x.raw);
        const std::uint32_t tk = shift == 0 ? t : ((t + (std::uint32_t{1} << (shift - 1))) >> shift);
        if (tk >= tk_end) return u1_15::zero();
        const std::uint32_t pos = tk * scale;
        const std::uint32_t i = pos >> pos_frac;
        const std::uint32_t w = (pos >> (pos_frac - 16)) & 0xFFFFu;  // weight of entry[i + 1], Q0.16
        const std::uint32_t hi = entry[i], lo = entry[i + 1];
        return u1_15::from_raw(static_cast<std::uint16_t>(hi - (((hi - lo) * w + 0x8000u) >> 16)));
    }
};

namespace detail {
// The maker behind power_table(). constexpr rather than consteval only so host tools can build tables for
// scenes read at run time (glint::sim::power_table_at_run_time); firmware reaches it through power_table().
template <int Intervals>
constexpr PowerTable<Intervals> make_power_table(double n) {
    PowerTable<Intervals> tab{};
    constexpr double two30 = 1073741824.0;
    // Window [x0, 1] with x0^n = 2^-15, as t = 1 - x in q2_30 units.
    const double t0 = (1.0 - ct::exp(PowerTable<Intervals>::cutoff_log2 * ct::ln2 / n)) * two30;
    int bits = 0;
    while (static_cast<double>(std::uint64_t{1} << bits) <= t0) ++bits;
    const int shift = bits > 16 ? bits - 16 : 0;
    const double window = t0 / static_cast<double>(std::uint64_t{1} << shift);  // <= 2^16 in rounded-t units
    const double full = static_cast<double>(Intervals) * 16777216.0;           // Intervals << 24
    const auto scale = static_cast<std::uint32_t>(full / window + 0.5);
    tab.scale = scale;
    tab.shift = static_cast<std::uint16_t>(shift);
    tab.tk_end = static_cast<std::uint32_t>((static_cast<std::uint64_t>(full) + scale - 1) / scale);
    for (int i = 0; i <= Intervals; ++i) {
        // Entry i sits where position = i << 24, i.e. t = i · 2^24 / scale · 2^shift (exactly, in q2_30 units).
        const double t = (static_cast<double>(i) * 16777216.0 / scale) * static_cast<double>(std::uint64_t{1} << shift) / two30;
        const double v = ct::pow1m(t, n) * 32768.0;
        tab.entry[i] = static_cast<std::uint16_t>(v + 0.5);
        // Never above the entry before (x^n falls with t; the rounding of v could only break that by a unit
        // where two values are within its error): the interpolation then stays between its two entries.
        if (i > 0 && tab.entry[i] > tab.entry[i - 1]) tab.entry[i] = tab.entry[i - 1];
    }
    return tab;
}
}  // namespace detail

// Table for x^n, made by the compiler. A compile error if n is outside [1, 10^6].
template <int Intervals = 128>
consteval PowerTable<Intervals> power_table(double n) {
    if (!(n >= 1.0 && n <= 1e6)) detail::compile_time_error_invalid_parameter();
    return detail::make_power_table<Intervals>(n);
}

}  // namespace glint
