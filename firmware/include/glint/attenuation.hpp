// glint/attenuation.hpp — distance attenuation f_att = min(1 / (a + b·d + c·d^2), 1).
//
// Conventions
//   - a, b, c >= 0 in u16_16 (0 to 65535.99998, step 2^-16); d is a block-floating Length in scene units, so
//     the formula is well defined for every d: d = 0 gives min(1/a, 1), a = b = c = 0 gives 1 (1/0 -> min),
//     and very large d saturates the denominator instead of overflowing d^2.
//   - The denominator D is formed in U16.16 from d's 30-bit mantissa (b·d and c·d^2 each rounded once, 64-bit
//     products) and saturates at 2^16; then f = 1 when D <= 1, else round(2^15 / D) — a 32/32 division, so
//     call this once per vertex or per light, not per pixel, on Cortex-M0.
//   - Error: |f - f_exact| <= 2^-16 (rounding of f) + 3·2^-17/D^2 (rounding of D) < 4e-5 = 0.01 LSB (8-bit);
//     D >= 2^16 returns 0, which is the rounded value of every f < 2^-16.
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/vec3.hpp"

namespace glint {

struct Attenuation {
    u16_16 a = u16_16::one();
    u16_16 b = u16_16::zero();
    u16_16 c = u16_16::zero();

    // Constant 1: what directional lights use, and the test for "this scene needs no attenuation code".
    constexpr bool is_none() const { return a == u16_16::one() && b.raw == 0 && c.raw == 0; }
    friend constexpr bool operator==(const Attenuation&, const Attenuation&) = default;
};

consteval Attenuation attenuation_coefficients(double a, double b, double c) {
    if (a < 0 || b < 0 || c < 0) detail::compile_time_error_invalid_parameter();
    return {u16_16::from_real(a), u16_16::from_real(b), u16_16::from_real(c)};
}

namespace detail {
// p · 2^s rounded to nearest, saturated to 2^32 - 1 ("too large").
constexpr std::uint64_t shift_saturate(std::uint64_t p, int s) {
    constexpr std::uint64_t cap = 0xFFFFFFFFu;
    if (p == 0) return 0;
    if (s >= 0) {
        if (s >= 32 || p > (cap >> s)) return cap;
        return p << s;
    }
    if (s <= -64) return 0;
    const std::uint64_t q = p >> (-s);
    const std::uint64_t half_bit = (p >> (-s - 1)) & 1u;
    return q + half_bit > cap ? cap : q + half_bit;
}
}  // namespace detail

// Not inlined: one call per light and vertex (or pixel), and a symbol of its own, so the size checks can
// tell whether a firmware image contains attenuation at all.
[[gnu::noinline]] constexpr u1_15 attenuation(const Attenuation& k, Length d) {
    // D · 2^16 = a_raw + b_raw · d + c_raw · d^2 with d = mant · 2^exp.
    std::uint64_t den = k.a.raw;
    if (!d.is_zero()) {
        den += detail::shift_saturate(static_cast<std::uint64_t>(k.b.raw) * d.mant, d.exp);
        const std::uint64_t m2 = (static_cast<std::uint64_t>(d.mant) * d.mant + (std::uint64_t{1} << 30)) >> 31;
        den += detail::shift_saturate(static_cast<std::uint64_t>(k.c.raw) * m2, 2 * d.exp + 31);
    }
    if (den <= (std::uint64_t{1} << 16)) return u1_15::one();
    if (den > 0xFFFFFFFFu) return u1_15::zero();
    const auto d32 = static_cast<std::uint32_t>(den);
    return u1_15::from_raw(static_cast<std::uint16_t>(((std::uint32_t{1} << 31) + (d32 >> 1)) / d32));
}

}  // namespace glint
