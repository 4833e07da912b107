// glint/transform.hpp — affine transforms of positions and of normals.
//
// Conventions
//   - Affine: p' = M·p + t with M's elements in q16_16 (rotation, scale up to 32767, shear) and t in q16_16.
//     Positions are q16_16; each product is 64-bit and rounded once per component (error <= 1.5 LSB of
//     q16_16 plus M's own rounding, 2^-17 relative). Used once per vertex, never per pixel.
//   - NormalMatrix: normals transform by the inverse transpose of M; only its direction matters, so it is
//     stored scaled to fit q2_30 and the result is renormalised.
//   - The host composes model and view into one Affine (object space -> view space) and quantizes it;
//     firmware gets them as constant aggregates from the baker (glint/baked.hpp), one per turntable frame.
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/vec3.hpp"

namespace glint {

struct Affine {
    q16_16 m[3][3] = {};
    Vec3<q16_16> t{};
};

struct NormalMatrix {
    q2_30 m[3][3] = {};
};

namespace detail {
// One row of a matrix times a vector, on raw 32-bit values: one function for every format (at -Os one copy).
GLINT_INLINE_UNLESS_SIZE constexpr std::int32_t row_dot_raw(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t x, std::int32_t y,
                                                            std::int32_t z, std::int64_t offset_raw, int shift) {
    // Each product >> 2 first, so three of them cannot overflow whatever the inputs (as in dot()). (A loop:
    // where size comes first one product's code, elsewhere unrolled.)
    const std::int32_t m[3] = {a, b, c}, v[3] = {x, y, z};
    std::int64_t s = 0;
#if !defined(__OPTIMIZE_SIZE__)
#pragma GCC unroll 3
#endif
    for (int i = 0; i < 3; ++i) s += mul_wide(m[i], v[i]) >> 2;
    return saturate<std::int32_t>(round_shift(s, shift - 2) + offset_raw);
}
template <typename Out, typename MatT, typename InT>
constexpr Out row_dot(const MatT (&row)[3], const Vec3<InT>& v, std::int64_t offset_raw, int shift) {
    static_assert(sizeof(typename Out::rep) == 4 && Out::is_signed && sizeof(typename MatT::rep) == 4 && sizeof(typename InT::rep) == 4,
                  "row_dot: signed 32-bit formats");
    return Out::from_raw(row_dot_raw(row[0].raw, row[1].raw, row[2].raw, v.x.raw, v.y.raw, v.z.raw, offset_raw, shift));
}
}  // namespace detail

constexpr Vec3<q16_16> apply(const Affine& a, const Vec3<q16_16>& p) {
    return {detail::row_dot<q16_16>(a.m[0], p, a.t.x.raw, 16), detail::row_dot<q16_16>(a.m[1], p, a.t.y.raw, 16),
            detail::row_dot<q16_16>(a.m[2], p, a.t.z.raw, 16)};
}

namespace detail {
// The normal matrix times n, as it comes (not normalised).
constexpr Vec3<q2_30> rotate(const NormalMatrix& a, const Vec3<q2_30>& n) {
    return {row_dot<q2_30>(a.m[0], n, 0, 30), row_dot<q2_30>(a.m[1], n, 0, 30), row_dot<q2_30>(a.m[2], n, 0, 30)};
}
}  // namespace detail

// Direction of the transformed normal (unit length; zero for the zero normal). Renormalize = false: the
// caller knows the result is unit (is_unit) already, and no normalisation is compiled in.
template <bool Renormalize = true>
constexpr Vec3<q2_30> apply(const NormalMatrix& a, const Vec3<q2_30>& n) {
    const Vec3<q2_30> raw = detail::rotate(a, n);
    if constexpr (!Renormalize) return raw;
    else return is_unit(raw) ? raw : normalize(raw);
}

}  // namespace glint
