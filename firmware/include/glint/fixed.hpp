// glint/fixed.hpp — fixed-point numbers whose format is part of the type.
//
// Conventions
//   - Fixed<Rep, F> holds the integer `raw` and means raw / 2^F. The aliases below name the formats glint uses;
//     "qI_F" is signed with I integer bits (sign included), "uI_F" unsigned.
//   - Real numbers enter only at compile time: from_real is consteval and rejects a value that does not fit,
//     so no floating-point code can reach the target through this header.
//   - Arithmetic rounds to nearest (halves up) and saturates at the format's limits: nothing wraps.
//   - Products are formed exactly in wide_t<Rep> (int16 -> int32, int32 -> int64), then rounded once. Products
//     of 16-bit formats therefore cost one 32-bit multiply on any Cortex-M; products of 32-bit formats are a
//     64-bit multiply (inline SMULL on M3, __aeabi_lmul on M0).
//
// Formats and what they carry
//   q2_30   unit-vector components, dot products, 1 - x for the specular table. 2^-30 resolution: the slope of
//           x^n is n at the highlight's peak, so inputs must be far finer than 2^-16 for n up to 10^4.
//   q2_14   compact unit vectors for per-pixel work restricted to 32-bit products (error ~2^-15 per component).
//   u1_15   factors in [0, 1] with 1.0 exact: reflectances ka kd ks, N·L, x^n, f_att, spot factor.
//   u5_11   light intensities Ia, Ip per channel; HDR up to 31.9995, step 1/2048.
//   q20_12  positions in scene units: ±524288, step 1/4096 (a light 10^5 units away fits).
//   u20_12  distances.
//   u16_16  attenuation coefficients a, b, c: up to 65535, step 1/65536.
//   q16_16  transform matrix elements (rotation, scale, projection scale factors).
//   u8_24   per-channel accumulator of the illumination sum, saturating at 256.
#pragma once

#include <compare>
#include <cstdint>
#include <type_traits>

#include "glint/detail/integer.hpp"

namespace glint {

template <typename Rep, int F>
struct Fixed {
    static_assert(std::is_integral_v<Rep> && (sizeof(Rep) == 2 || sizeof(Rep) == 4),
                  "Fixed<Rep, F>: Rep must be a 16- or 32-bit integer (products are formed in the next wider type)");
    static_assert(F >= 0 && F < static_cast<int>(8 * sizeof(Rep)), "Fixed<Rep, F>: F must be in [0, bits of Rep)");

    using rep = Rep;
    static constexpr int frac_bits = F;
    static constexpr bool is_signed = std::is_signed_v<Rep>;

    Rep raw{};

    static constexpr Fixed from_raw(Rep r) { return Fixed{r}; }
    static constexpr Fixed zero() { return Fixed{0}; }
    static constexpr Fixed max() { return Fixed{std::numeric_limits<Rep>::max()}; }
    static constexpr Fixed min() { return Fixed{std::numeric_limits<Rep>::min()}; }
    static constexpr Fixed one() {
        static_assert(F < static_cast<int>(8 * sizeof(Rep)) - (is_signed ? 1 : 0), "this format cannot hold 1.0");
        return Fixed{static_cast<Rep>(Rep{1} << F)};
    }

    // Nearest representable value; a compile error if v lies outside the format.
    static consteval Fixed from_real(double v) {
        const double scaled = v * static_cast<double>(std::int64_t{1} << F);
        const double lo = static_cast<double>(std::numeric_limits<Rep>::min()) - 0.5;
        const double hi = static_cast<double>(std::numeric_limits<Rep>::max()) + 0.5;
        if (!(scaled >= lo && scaled < hi)) detail::compile_time_error_value_out_of_range_for_fixed_point_format();
        const double r = scaled + 0.5;  // floor(scaled + 1/2): halves round up, as everywhere else
        auto i = static_cast<std::int64_t>(r);
        if (static_cast<double>(i) > r) --i;
        return Fixed{static_cast<Rep>(i)};
    }

    friend constexpr bool operator==(Fixed, Fixed) = default;
    friend constexpr auto operator<=>(Fixed a, Fixed b) { return a.raw <=> b.raw; }
};

using q2_30 = Fixed<std::int32_t, 30>;
using q2_14 = Fixed<std::int16_t, 14>;
using u1_15 = Fixed<std::uint16_t, 15>;
using u5_11 = Fixed<std::uint16_t, 11>;
using q20_12 = Fixed<std::int32_t, 12>;
using u20_12 = Fixed<std::uint32_t, 12>;
using u16_16 = Fixed<std::uint32_t, 16>;
using q16_16 = Fixed<std::int32_t, 16>;
using u8_24 = Fixed<std::uint32_t, 24>;

template <typename T> struct is_fixed : std::false_type {};
template <typename R, int F> struct is_fixed<Fixed<R, F>> : std::true_type {};
template <typename T> inline constexpr bool is_fixed_v = is_fixed<T>::value;

// Re-express a value in another format: rounded to nearest, saturated.
template <typename To, typename R, int F>
constexpr To convert(Fixed<R, F> v) {
    static_assert(is_fixed_v<To>);
    using W = std::int64_t;  // every 16/32-bit raw shifted by < 32 fits
    constexpr int d = To::frac_bits - F;
    W x = v.raw;
    if constexpr (d >= 0) {
        // Saturate before shifting so the shift cannot overflow.
        constexpr W limit_hi = static_cast<W>(std::numeric_limits<typename To::rep>::max()) >> d;
        constexpr W limit_lo = -(static_cast<W>(-static_cast<W>(std::numeric_limits<typename To::rep>::min())) >> d);
        if (x > limit_hi) return To::max();
        if (x < limit_lo) return To::min();
        x = x * (W{1} << d);
    } else {
        x = detail::round_shift(x, -d);
    }
    return To::from_raw(detail::saturate<typename To::rep>(x));
}

// Saturating sum and difference in one format.
template <typename R, int F>
constexpr Fixed<R, F> operator+(Fixed<R, F> a, Fixed<R, F> b) {
    using W = detail::wide_t<R>;
    return Fixed<R, F>::from_raw(detail::saturate<R>(static_cast<W>(a.raw) + static_cast<W>(b.raw)));
}
template <typename R, int F>
constexpr Fixed<R, F> operator-(Fixed<R, F> a, Fixed<R, F> b) {
    using W = std::conditional_t<std::is_signed_v<R>, detail::wide_t<R>, std::make_signed_t<detail::wide_t<R>>>;
    return Fixed<R, F>::from_raw(detail::saturate<R>(static_cast<W>(a.raw) - static_cast<W>(b.raw)));
}
template <typename R, int F>
constexpr Fixed<R, F> operator-(Fixed<R, F> a) {
    static_assert(std::is_signed_v<R>, "negating an unsigned format");
    return Fixed<R, F>::zero() - a;
}

// Product of two values, exact in the wide type of the larger representation, rounded once into Out.
template <typename Out, typename Ra, int Fa, typename Rb, int Fb>
constexpr Out mul(Fixed<Ra, Fa> a, Fixed<Rb, Fb> b) {
    using Big = std::conditional_t<(sizeof(Ra) > sizeof(Rb)), Ra, Rb>;
    static_assert(!(sizeof(Big) == 4 && std::is_signed_v<Ra> != std::is_signed_v<Rb>),
                  "mul: mixing a signed and an unsigned 32-bit format can overflow the 64-bit product");
    using W = std::conditional_t<std::is_signed_v<Ra> || std::is_signed_v<Rb>,
                                 std::make_signed_t<detail::wide_t<std::make_unsigned_t<Big>>>,
                                 detail::wide_t<std::make_unsigned_t<Big>>>;
    W p;
    if constexpr (sizeof(Big) == 4) p = static_cast<W>(detail::mul_wide(a.raw, b.raw));
    else p = static_cast<W>(a.raw) * static_cast<W>(b.raw);
    constexpr int s = Fa + Fb - Out::frac_bits;
    static_assert(s >= 0, "mul: the output format has more fraction bits than the exact product");
    if constexpr (s == 0) {
        return Out::from_raw(detail::saturate<typename Out::rep>(p));
    } else {
        // Halve first when the rounding increment could overflow W (only for products at W's very top).
        const W half = W{1} << (s - 1);
        const W q = (p > std::numeric_limits<W>::max() - half) ? (p >> s) : ((p + half) >> s);
        return Out::from_raw(detail::saturate<typename Out::rep>(q));
    }
}

template <typename R, int F>
constexpr Fixed<R, F> operator*(Fixed<R, F> a, Fixed<R, F> b) {
    return mul<Fixed<R, F>>(a, b);
}

}  // namespace glint
