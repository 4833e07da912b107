// glint/vec3.hpp — 3-vectors, dot products, normalisation by reciprocal square root, reflection, half vector.
//
// Conventions
//   - Vec3<T> for a Fixed format T. Directions are Vec3<q2_30> (exact path) or Vec3<q2_14> (32-bit products only).
//     A unit vector has components in [-1, 1]; the 2-bit integer part gives headroom for sums such as L + V.
//   - dot() forms each product exactly in the wide type, drops two bits so three products can never overflow
//     the sum, then rounds once: error <= 1 LSB of T for any inputs, and the result saturates.
//   - normalize() scales the vector so its largest component has F significant bits (exact, a shift), takes the
//     reciprocal square root of the squared length by a 48-entry seed and Newton steps y <- y(3 - m·y^2)/2
//     (3 steps for F = 30, 2 for F = 14), then multiplies. Each component is within 4 LSB of T of the
//     exact unit vector (measured in tests/test_vec3.cpp).
//     The zero vector normalises to the zero vector (callers treat it as "no direction").
//   - Costs: for q2_30 every product is 64-bit (about 15 of them per normalize); for q2_14 all are 32-bit.
//   - Length is a block-floating length: mant · 2^exp scene units with 30 significant bits, so a distance from
//     10^-3 to 10^6 units keeps its relative precision (attenuation needs d and d^2 precisely, see attenuation.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/detail/ctmath.hpp"
#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"

namespace glint {

template <typename T>
struct Vec3 {
    T x{}, y{}, z{};
    friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

template <typename T>
constexpr Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <typename T>
constexpr Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <typename T>
constexpr Vec3<T> operator-(const Vec3<T>& a) { return {-a.x, -a.y, -a.z}; }

template <typename T>
constexpr bool is_zero(const Vec3<T>& v) { return v.x.raw == 0 && v.y.raw == 0 && v.z.raw == 0; }

template <typename T>
constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
    using W = detail::wide_t<typename T::rep>;
    const W s = (detail::mul_rep(a.x.raw, b.x.raw) >> 2) + (detail::mul_rep(a.y.raw, b.y.raw) >> 2) + (detail::mul_rep(a.z.raw, b.z.raw) >> 2);
    return T::from_raw(detail::saturate<typename T::rep>(detail::round_shift(s, T::frac_bits - 2)));
}

// Unit length as glint takes it: |n|^2 within 16 raw units of 1 (2^-26 in q2_30; a rotation keeps unit
// normals unit to a few 2^-30), one dot product instead of a normalisation.
template <typename T>
constexpr bool is_unit(const Vec3<T>& n) {
    const std::int32_t n2 = dot(n, n).raw, one = std::int32_t{1} << T::frac_bits;
    return n2 > one - 16 && n2 < one + 16;
}

// Each component times a scalar of the same format, rounded and saturated.
template <typename T>
constexpr Vec3<T> scale(const Vec3<T>& v, T k) { return {v.x * k, v.y * k, v.z * k}; }

// Distance or length in scene units: mant · 2^exp, mant in [2^29, 2^31) or 0.
struct Length {
    std::uint32_t mant = 0;
    std::int32_t exp = 0;
    constexpr bool is_zero() const { return mant == 0; }
};

template <typename T>
struct DirectionAndLength {
    Vec3<T> direction;
    Length length;
};

namespace detail {

// Seeds for inverse roots: 1/sqrt(m) at the centre of each of N sub-intervals of [1, 4) of width 3/N, as
// Q0.16, computed by the compiler. rsqrt_seed (rsqrt_1_4, illumination.hpp's rsqrt31): 48 entries, relative
// error below 1/65 at the sub-intervals' ends, 96 bytes. fine_rsqrt_seed: 384 entries, below 2^-9 (one Newton
// step then gives 2^-17.4), 768 bytes, referenced only by the Phong runs' coarse root (rsqrt31_coarse).
template <std::size_t N>
struct RsqrtSeed {
    std::uint16_t v[N];
};
template <std::size_t N>
consteval RsqrtSeed<N> make_rsqrt_seed() {
    RsqrtSeed<N> t{};
    constexpr double w = static_cast<double>(N) / 3.0;  // sub-intervals per unit of m
    for (std::size_t i = 0; i < N; ++i) t.v[i] = static_cast<std::uint16_t>(65536.0 / ct::sqrt((w + static_cast<double>(i) + 0.5) / w) + 0.5);
    return t;
}
inline constexpr RsqrtSeed<48> rsqrt_seed = make_rsqrt_seed<48>();
inline constexpr RsqrtSeed<384> fine_rsqrt_seed = make_rsqrt_seed<384>();

// 1/sqrt(m) for m in [1, 4) given as unsigned Q.F (m_raw in [2^F, 2^(F+2))); result Q.F in (0.5, 1].
// Each Newton step squares the relative error (times 1.5): 2^-6 from the seed, 2^-11.4, 2^-22.3, 2^-44, then
// F's rounding.
template <int F, int Steps = (F > 15 ? 3 : 2)>
constexpr std::uint32_t rsqrt_1_4(std::uint32_t m_raw) {
    using W = std::conditional_t<(F > 15), std::uint64_t, std::uint32_t>;
    const std::uint32_t idx = (m_raw >> (F - 4)) - 16;
    W y = rsqrt_seed.v[idx];
    if constexpr (F >= 16) y <<= (F - 16); else y >>= (16 - F);
    // Every factor fits 32 bits (y < 2^(F+1), y2 < 2^(F+1), m_raw < 2^(F+2), t < 3·2^F), so each product is a
    // 32 x 32 -> 64-bit one: a single UMULL on Cortex-M3 rather than a full 64-bit multiplication.
    auto mul = [](W a, W b) { return static_cast<W>(mul_wide(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b))); };
    for (int i = 0; i < Steps; ++i) {
        const W y2 = mul(y, y) >> F;
        const W my2 = mul(m_raw, y2) >> F;
        const W t = (W{3} << F) - my2;  // > 0: the seed is within 1.6 % of the root
        y = (mul(y, t) + (W{1} << F)) >> (F + 1);
    }
    return static_cast<std::uint32_t>(y);
}

// Direction of (x, y, z), whose raw integers are in units of 2^-in_frac, into format T; and its length
// (WithLength; otherwise the length is left zero, which saves the root and its normalisation).
template <typename T, bool WithLength = true>
constexpr DirectionAndLength<T> normalize_raw(std::int64_t x, std::int64_t y, std::int64_t z, int in_frac) {
    constexpr int F = T::frac_bits;
    using W = wide_t<typename T::rep>;
    using UW = std::make_unsigned_t<W>;
    const std::uint64_t m = max_magnitude(x, y, z);
    if (m == 0) return {};
    // Shift so the largest component has exactly F significant bits: exact for a left shift, rounded otherwise.
    const int sh = F - bit_length(m);
    auto adjust = [sh](std::int64_t c) -> W {
        if (sh >= 0) return static_cast<W>(static_cast<W>(c) * (W{1} << sh));
        return static_cast<W>(round_shift(c, -sh));
    };
    const W cx = adjust(x), cy = adjust(y), cz = adjust(z);
    auto square = [](W c) -> UW {  // |c| <= 2^F: a 32-bit operand
        if constexpr (sizeof(W) == 8) return static_cast<UW>(mul_wide(static_cast<std::int32_t>(c), static_cast<std::int32_t>(c)));
        else return static_cast<UW>(c * c);
    };
    const UW s = square(cx) + square(cy) + square(cz);
    // s / 2^(2F) lies in [1/4, 3]; bring it into [1, 4) as Q.F.
    const bool small = s < (UW{1} << (2 * F));
    const std::uint32_t m_raw = static_cast<std::uint32_t>(small ? (s >> (F - 2)) : (s >> F));
    const std::uint32_t y_raw = rsqrt_1_4<F>(m_raw);
    const UW y_eff = small ? (UW{y_raw} << 1) : UW{y_raw};  // 1/sqrt(s / 2^2F), Q.F
    auto apply = [&](W c) {
        return T::from_raw(saturate<typename T::rep>(round_shift(static_cast<W>(c * static_cast<W>(y_eff)), F)));
    };
    if constexpr (!WithLength) return {{apply(cx), apply(cy), apply(cz)}, Length{}};
    // sqrt(m) = m / sqrt(m); halved again when m was scaled by 4.
    const UW root = static_cast<UW>(mul_wide(m_raw, y_raw)) >> (small ? F + 1 : F);  // sqrt(s)/2^F as Q.F
    Length len{};
    // |v| = root · 2^-F · 2^F · 2^-sh raw units = root · 2^(-sh - in_frac) scene units; keep 30+ bits in mant.
    UW mant = root;
    int e = -sh - in_frac;
    while (mant >= (UW{1} << 31)) { mant >>= 1; ++e; }
    while (mant != 0 && mant < (UW{1} << 29)) { mant <<= 1; --e; }
    len.mant = static_cast<std::uint32_t>(mant);
    len.exp = e;
    return {{apply(cx), apply(cy), apply(cz)}, len};
}

}  // namespace detail

// Unit vector along v (zero for the zero vector).
template <typename T>
constexpr Vec3<T> normalize(const Vec3<T>& v) {
    return detail::normalize_raw<T, false>(v.x.raw, v.y.raw, v.z.raw, T::frac_bits).direction;
}

// Direction in format Dir from a to b, and the distance |b - a| (WithLength; else zero); positions in signed
// 32-bit formats, not necessarily the same (a surface point in q16_16, a light in q20_12).
template <typename Dir, bool WithLength = true, typename PA, typename PB>
constexpr DirectionAndLength<Dir> direction_between(const Vec3<PA>& a, const Vec3<PB>& b) {
    static_assert(sizeof(typename PA::rep) == 4 && PA::is_signed && sizeof(typename PB::rep) == 4 && PB::is_signed,
                  "positions are signed 32-bit fixed point");
    // Both on the finer scale; the differences (at most 33 + 8 bits) are exact in int64.
    constexpr int f = PA::frac_bits > PB::frac_bits ? PA::frac_bits : PB::frac_bits;
    auto up_a = [](std::int64_t r) { return r * (std::int64_t{1} << (f - PA::frac_bits)); };
    auto up_b = [](std::int64_t r) { return r * (std::int64_t{1} << (f - PB::frac_bits)); };
    return detail::normalize_raw<Dir, WithLength>(up_b(b.x.raw) - up_a(a.x.raw), up_b(b.y.raw) - up_a(a.y.raw),
                                                    up_b(b.z.raw) - up_a(a.z.raw), f);
}

// Mirror of L about N for unit N: R = 2N(N·L) - L.
// 2N(N·L) is formed in the wide type before L is subtracted, so R = N exactly when N = L.
template <typename T>
constexpr Vec3<T> reflect(const Vec3<T>& n, const Vec3<T>& l) {
    using W = detail::wide_t<typename T::rep>;
    const W ndl = dot(n, l).raw;
    auto comp = [ndl](T nc, T lc) {
        const W twice = detail::round_shift(detail::mul_rep(nc.raw, static_cast<typename T::rep>(ndl)), T::frac_bits - 1);  // ndl is a raw T
        return T::from_raw(detail::saturate<typename T::rep>(twice - lc.raw));
    };
    return {comp(n.x, l.x), comp(n.y, l.y), comp(n.z, l.z)};
}

// Unit vector halfway between unit vectors L and V (zero when they are opposite).
template <typename T>
constexpr Vec3<T> half_vector(const Vec3<T>& l, const Vec3<T>& v) { return normalize(l + v); }

// Compile-time unit vector from real components (normalised in double precision, then rounded).
template <typename T>
consteval Vec3<T> unit_vector(double x, double y, double z) {
    const double len = detail::ct::sqrt(x * x + y * y + z * z);
    if (len == 0.0) detail::compile_time_error_invalid_parameter();
    return {T::from_real(x / len), T::from_real(y / len), T::from_real(z / len)};
}

template <typename T>
consteval Vec3<T> vec3(double x, double y, double z) { return {T::from_real(x), T::from_real(y), T::from_real(z)}; }

}  // namespace glint
