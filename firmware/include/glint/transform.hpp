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
//   - A rigid pose (object_space): M a rotation or reflection times one scale, and the normal matrix the same
//     orthogonal matrix scaled. Every angle is then the same in object space, so shading can take the mesh's
//     normals as they are and bring the lights and the eye into object space instead (once per object and
//     frame: some sixty 64-bit products and one 64-bit division per eye coordinate).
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

// Where a pose is rigid (see above): the view's origin (the eye) in object space, M^-1 (0 - t). Found rigid
// where the normal matrix N's columns are orthogonal and of one length to 2^-20, and N M^T is a multiple k > 0
// of the identity to 2^-15 of k plus what rounding M's q16_16 elements (to 2^-17) can add: N M^T = c·s·I for
// N = c·Q, M = s·Q. The eye is then -Q^T t / s = -N^T t / k: from N (2^-30) and k (the mean of N M^T's
// diagonal), not from M's rounded elements, whose 2^-17 times |t| would move it more. (It differs from the
// eye of the exact inverse of the rounded M by about 3 · 2^-17 |t| / s²: tests/test_transform.cpp. Seen from
// the object, |t| / s away, that is an angle of 3 · 2^-17 / s.) Only for scales s >= 1/4, |t| < 4096 units
// and an eye inside q16_16: else not rigid (shading stays in view space, where every pose works).
struct ObjectSpace {
    bool rigid = false;
    Vec3<q16_16> eye{};
};

constexpr ObjectSpace object_space(const Affine& a, const NormalMatrix& n) {
    auto within = [](std::int64_t x, std::int64_t bound) { return (x < 0 ? -x : x) <= bound; };
    // The Gram matrix of N's columns and N M^T, each product >> 2 (no sum of three can overflow): 2^-58 and
    // 2^-44 units.
    std::int64_t g[3][3] = {}, p[3][3] = {};
    std::int64_t n_max = 0;
    for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
            const std::int64_t x = n.m[j][k].raw;
            n_max = x > n_max ? x : -x > n_max ? -x : n_max;
            for (int i = 0; i < 3; ++i) {
                g[j][k] += detail::mul_wide(n.m[i][j].raw, n.m[i][k].raw) >> 2;
                p[j][k] += detail::mul_wide(n.m[j][i].raw, a.m[k][i].raw) >> 2;
            }
        }
    }
    if (g[0][0] <= 0 || p[0][0] <= 0) return {};  // (k < 0: N would turn normals against M's faces)
    // What M's rounding (half a raw unit per element) can move an element of N M^T by: 3 · n_max / 2 / 4.
    const std::int64_t rounding = n_max / 2;
    for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
            const bool diagonal = j == k;
            if (!within(diagonal ? g[j][k] - g[0][0] : g[j][k], g[0][0] >> 20)) return {};
            if (!within(diagonal ? p[j][k] - p[0][0] : p[j][k], (p[0][0] >> 15) + (diagonal ? 2 : 1) * rounding)) return {};
        }
    }
    // s² = |M's first row|² in 2^-30 units: s >= 1/4 (less 2^-8 of it, for the rounding of a scale of 1/4).
    std::int64_t s2 = 0;
    for (int i = 0; i < 3; ++i) s2 += detail::mul_wide(a.m[0][i].raw, a.m[0][i].raw) >> 2;
    if (s2 < (std::int64_t{1} << 26) - (std::int64_t{1} << 19)) return {};
    // k in 2^-44 units; at least 2^40 (k >= 2^-4), so that k >> 12 keeps 28 bits.
    const std::int64_t k = (p[0][0] + p[1][1] + p[2][2]) / 3;
    if (k < (std::int64_t{1} << 40)) return {};
    const std::int32_t t[3] = {a.t.x.raw, a.t.y.raw, a.t.z.raw};
    for (std::int32_t c : t)
        if (c <= -(1 << 28) || c >= (1 << 28)) return {};
    ObjectSpace out{true, {}};
    q16_16* e[3] = {&out.eye.x, &out.eye.y, &out.eye.z};
    const std::int64_t d = k >> 12;
    for (int j = 0; j < 3; ++j) {
        // (N^T t)_j in 2^-44 units, below 3 · 2^57 (|t| < 2^28); times 2^4 over k / 2^12: e_j · 2^16.
        std::int64_t nt = 0;
        for (int i = 0; i < 3; ++i) nt += detail::mul_wide(n.m[i][j].raw, t[i]) >> 2;
        const std::int64_t num = -nt * 16;
        const std::int64_t q = (num + (num < 0 ? -d / 2 : d / 2)) / d;
        if (q <= -(std::int64_t{1} << 31) || q >= (std::int64_t{1} << 31)) return {};
        *e[j] = q16_16::from_raw(static_cast<std::int32_t>(q));
    }
    return out;
}

// A view-space direction (unit, q2_30) in the object space of a rigid pose: N^T d, made unit.
constexpr Vec3<q2_30> to_object(const NormalMatrix& n, const Vec3<q2_30>& d) {
    std::int64_t v[3] = {};
    for (int j = 0; j < 3; ++j)
        v[j] = (detail::mul_wide(n.m[0][j].raw, d.x.raw) >> 2) + (detail::mul_wide(n.m[1][j].raw, d.y.raw) >> 2) + (detail::mul_wide(n.m[2][j].raw, d.z.raw) >> 2);
    return detail::normalize_raw<q2_30, false>(v[0], v[1], v[2], 58).direction;
}

}  // namespace glint
