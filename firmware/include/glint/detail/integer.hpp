// glint/detail/integer.hpp — integer helpers for the fixed-point core.
//
// Conventions
//   - Pure integer arithmetic, freestanding: no library headers beyond <cstdint>, <type_traits>, <limits>.
//   - C++20 defines signed right shift as arithmetic (floor division by 2^k); rounding shifts below rely on it.
//   - "wide" of a representation is the type that holds an exact product of two of them: int16 -> int32,
//     int32 -> int64. On Cortex-M0 a 64-bit product is a call to __aeabi_lmul (~59 instructions), on M3 an
//     inline SMULL; 32-bit products are one MULS on both.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

// Inlined where speed is asked for; at -Os a function of its own, called from several places (smaller).
#if defined(__OPTIMIZE_SIZE__)
#define GLINT_INLINE_UNLESS_SIZE __attribute__((noinline))
#else
#define GLINT_INLINE_UNLESS_SIZE __attribute__((always_inline))
#endif

namespace glint::detail {

template <typename T> struct wide;
template <> struct wide<std::int16_t> { using type = std::int32_t; };
template <> struct wide<std::uint16_t> { using type = std::uint32_t; };
template <> struct wide<std::int32_t> { using type = std::int64_t; };
template <> struct wide<std::uint32_t> { using type = std::uint64_t; };
template <typename T> using wide_t = typename wide<T>::type;

// Whether the build optimises for size (-Os): then a few speed-ups that cost code are left out.
#if defined(__OPTIMIZE_SIZE__)
inline constexpr bool optimise_size = true;
#else
inline constexpr bool optimise_size = false;
#endif
// Whether a 32 x 32 -> 64-bit product is an instruction (not on ARMv6-M, where it is a library call or
// four 16-bit products).
#if defined(__ARM_ARCH_6M__)
inline constexpr bool has_long_multiply = false;
#else
inline constexpr bool has_long_multiply = true;
#endif
// Whether mul_wide() forms its product from 16-bit halves inline (ARMv6-M, unless optimising for size: then
// the library call is smaller), much faster than a 64 x 64-bit product.
#if defined(__ARM_ARCH_6M__) && !defined(__OPTIMIZE_SIZE__)
inline constexpr bool mul_wide_by_halves = true;
#else
inline constexpr bool mul_wide_by_halves = false;
#endif

// The exact product of two 32-bit integers, in 64 bits (signed if either is). ARMv7-M and x86 form it in one
// instruction (SMULL, UMULL, IMUL); ARMv6-M multiplies only 32 x 32 -> 32 bits, and for a 64-bit product GCC
// calls __aeabi_lmul, a full 64 x 64 multiplication (about 45 instructions with the call): there the product
// is formed from 16-bit halves, four MULS and a few additions (about 28 instructions; not in -Os builds,
// where the call is smaller). Operands must be
// 32-bit (or narrower) values: callers cast what they know fits.
template <typename A, typename B>
struct MulWide {
    static_assert(std::is_integral_v<A> && std::is_integral_v<B> && sizeof(A) <= 4 && sizeof(B) <= 4, "mul_wide: 32-bit operands");
    static constexpr bool is_signed = std::is_signed_v<A> || std::is_signed_v<B>;
    static_assert(!(is_signed && ((sizeof(A) == 4 && !std::is_signed_v<A>) || (sizeof(B) == 4 && !std::is_signed_v<B>))),
                  "mul_wide: an unsigned 32-bit operand with a signed one");
    using W = std::conditional_t<is_signed, std::int64_t, std::uint64_t>;
    using N = std::conditional_t<is_signed, std::int32_t, std::uint32_t>;
};
// The product from 16-bit halves (what ARMv6-M uses; tested on the host against the plain product): the
// unsigned product's two words from four 16 x 16-bit products with 32-bit carries, then for signed operands
// the two's-complement correction of the high word.
template <typename A, typename B>
constexpr auto mul_wide_halves(A a, B b) {
    using W = typename MulWide<A, B>::W;
    using N = typename MulWide<A, B>::N;
    const auto x = static_cast<std::uint32_t>(static_cast<N>(a)), y = static_cast<std::uint32_t>(static_cast<N>(b));
    const std::uint32_t xl = x & 0xFFFFu, xh = x >> 16, yl = y & 0xFFFFu, yh = y >> 16;
    const std::uint32_t lo = xl * yl, m1 = xh * yl, m2 = xl * yh;
    const std::uint32_t mid = m1 + m2, mid_carry = mid < m1 ? 0x10000u : 0u;
    const std::uint32_t low = lo + (mid << 16);
    std::uint32_t high = xh * yh + (mid >> 16) + mid_carry + (low < lo ? 1u : 0u);
    if constexpr (MulWide<A, B>::is_signed) {
        // x·y as signed = x·y as unsigned - 2^32·(y if x < 0) - 2^32·(x if y < 0), modulo 2^64.
        if (static_cast<std::int32_t>(x) < 0) high -= y;
        if (static_cast<std::int32_t>(y) < 0) high -= x;
    }
    return static_cast<W>((static_cast<std::uint64_t>(high) << 32) | low);
}
template <typename A, typename B>
constexpr auto mul_wide(A a, B b) {
    using W = typename MulWide<A, B>::W;
    using N = typename MulWide<A, B>::N;
    if constexpr (mul_wide_by_halves) {
        if (!std::is_constant_evaluated()) return mul_wide_halves(a, b);
    }
    return static_cast<W>(W{static_cast<N>(a)} * W{static_cast<N>(b)});
}

// a · b modulo 2^64 for b < 2^16: three 32-bit products (where a 64 x 64-bit product is a library call).
constexpr std::uint64_t mul_u64_u16(std::uint64_t a, std::uint32_t b) {
    const auto lo = static_cast<std::uint32_t>(a), hi = static_cast<std::uint32_t>(a >> 32);
    const std::uint32_t t0 = (lo & 0xFFFFu) * b, t1 = (lo >> 16) * b;  // each below 2^32
    const std::uint32_t r = t0 + (t1 << 16);
    return (std::uint64_t{(t1 >> 16) + (r < t0 ? 1u : 0u) + hi * b} << 32) | r;
}

// The exact product of two raw values of one representation in its wide type (mul_wide for 32-bit ones).
template <typename R>
constexpr wide_t<R> mul_rep(R a, R b) {
    if constexpr (sizeof(R) == 4) return mul_wide(a, b);
    else return static_cast<wide_t<R>>(static_cast<wide_t<R>>(a) * b);
}

// a - b, saturated where the difference leaves 32 bits (it then has a's sign): as saturate() of the 64-bit
// difference, from one subtraction and its overflow flag (on Cortex-M3 fewer instructions).
constexpr std::int32_t sub_saturated(std::int32_t a, std::int32_t b) {
    std::int32_t d = 0;
    if (__builtin_sub_overflow(a, b, &d)) return a < 0 ? std::numeric_limits<std::int32_t>::min() : std::numeric_limits<std::int32_t>::max();
    return d;
}

// Clamps a wide value into the range of T (saturation instead of wrap-around).
template <typename T, typename W>
constexpr T saturate(W v) {
    if constexpr (std::is_signed_v<T> && std::is_signed_v<W> && sizeof(W) > sizeof(T)) {
        // In range exactly when the value survives the (modular) conversion: one comparison of the high
        // word with the low one's sign, the common case.
        const auto t = static_cast<T>(v);
        if (static_cast<W>(t) == v) return t;
        return v < 0 ? std::numeric_limits<T>::min() : std::numeric_limits<T>::max();
    } else {
        if (v > static_cast<W>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
        if constexpr (std::is_signed_v<W>) {
            if (v < static_cast<W>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
        }
        return static_cast<T>(v);
    }
}

// round(v / 2^s), halves rounded toward +infinity; s == 0 returns v. Exact for every v that does not overflow
// when the half is added (callers keep one bit of headroom).
template <typename W>
constexpr W round_shift(W v, int s) {
    return s <= 0 ? v : static_cast<W>((v + (static_cast<W>(1) << (s - 1))) >> s);
}

// x · 2^s modulo 2^64 and bits s to s + 31 of x (x >> s modulo 2^32), s in [0, 31]. On Cortex-M3 a 64-bit
// shift by a variable is a branchy sequence of about eight instructions: there the product by 2^s (a shift,
// UMULL, MLA) and the halves shifted by less than 32. Elsewhere the shift: one instruction on a 64-bit core,
// and on ARMv6-M fewer instructions in bench_phong than either form (a 64-bit product is a library call).
constexpr std::uint64_t shift_left(std::uint64_t x, int s) {
    if constexpr (sizeof(void*) >= 8 || mul_wide_by_halves) return x << s;
    else return x * (std::uint32_t{1} << s);
}
constexpr std::uint32_t bits_from(std::uint64_t x, int s) {
    if constexpr (sizeof(void*) >= 8 || mul_wide_by_halves) {
        return static_cast<std::uint32_t>(x >> s);
    } else {
        const auto lo = static_cast<std::uint32_t>(x), hi = static_cast<std::uint32_t>(x >> 32);
        return s == 0 ? lo : (lo >> s) | (hi << (32 - s));
    }
}

// Number of significant bits of v (0 for 0). By binary search where the core has no CLZ (ARMv6-M: the builtin
// would become a call to __clzsi2): a few shifts and compares.
template <typename U>
#if defined(__OPTIMIZE_SIZE__)
__attribute__((noinline))
#endif
constexpr int bit_length(U v) {
    static_assert(std::is_unsigned_v<U>);
#if defined(__ARM_FEATURE_CLZ) || defined(__x86_64__) || defined(__i386__) || defined(__aarch64__)
    // Where the core counts leading zeros in one instruction (ARMv7-M, x86), that is the same number, faster.
    if (!std::is_constant_evaluated()) {
        if (v == 0) return 0;
        if constexpr (sizeof(U) <= sizeof(unsigned)) return 32 - __builtin_clz(static_cast<unsigned>(v));
        else return 64 - __builtin_clzll(static_cast<unsigned long long>(v));
    }
#endif
    int n = 0;
    for (int step = static_cast<int>(4 * sizeof(U)); step > 0; step /= 2) {
        if ((v >> step) != 0) {
            v >>= step;
            n += step;
        }
    }
    return n + (v != 0 ? 1 : 0);
}

template <typename S>
constexpr std::make_unsigned_t<S> magnitude(S v) {
    using U = std::make_unsigned_t<S>;
    return v < 0 ? static_cast<U>(U{0} - static_cast<U>(v)) : static_cast<U>(v);
}

// The least and the greatest of three values.
template <typename T>
constexpr T min3(T a, T b, T c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }
template <typename T>
constexpr T max3(T a, T b, T c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

// The largest magnitude of three values.
constexpr std::uint64_t max_magnitude(std::int64_t x, std::int64_t y, std::int64_t z) {
    std::uint64_t m = magnitude(x);
    if (magnitude(y) > m) m = magnitude(y);
    if (magnitude(z) > m) m = magnitude(z);
    return m;
}

// How far three values must be shifted right so that the largest magnitude fits in `bits` bits (0 if it does).
constexpr int excess_bits(std::int64_t x, std::int64_t y, std::int64_t z, int bits) {
    const int n = bit_length(max_magnitude(x, y, z));
    return n > bits ? n - bits : 0;
}

// Floor of the square root of a 64-bit value, digit by digit (exact; 32 iterations of shifts and compares).
constexpr std::uint32_t isqrt(std::uint64_t v) {
    std::uint64_t root = 0;
    std::uint64_t bit = std::uint64_t{1} << 62;
    while (bit > v) bit >>= 2;
    while (bit != 0) {
        if (v >= root + bit) {
            v -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return static_cast<std::uint32_t>(root);
}

// Called only on a failed compile-time check: it is not constexpr, so reaching it inside a constant evaluation
// is a compile error whose text names the problem (the function name is the message).
void compile_time_error_value_out_of_range_for_fixed_point_format();
void compile_time_error_invalid_parameter();

}  // namespace glint::detail
