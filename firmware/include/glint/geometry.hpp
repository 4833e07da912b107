// glint/geometry.hpp — from view-space triangles to snapped screen triangles: projection, clipping against
// the near and far planes and an x/y guard band, back-face culling, viewport mapping.
//
// Conventions
//   - View space: camera at the origin looking down -z, y up, positions in q16_16. d = -z is the view depth.
//   - Perspective: x_c = sx·x, y_c = sy·y, w = d (sx = f/aspect, sy = f, f = 1/tan(fov_y/2)).
//     Orthographic: x_c = sx·x, y_c = sy·y, w = 1 (sx = 2/width, sy = 2/height of the view volume).
//     Inside: near <= d <= far and |x_c|, |y_c| <= G·w with the guard band G = 8 (the visible screen is
//     |x_c|, |y_c| <= w). Clipping to the guard band instead of the screen keeps almost every visible
//     triangle unclipped while bounding screen coordinates: |x|, |y| < 9 · 4096 · 8 < 2^19 sub-pixels for
//     images up to 4096 pixels wide, so the rasterizer's products fit 64 bits.
//   - Clipping is Sutherland-Hodgman against the six planes, exact in 64-bit integers; every output vertex
//     carries its barycentric weights (q2_30) with respect to the source triangle's corners, so any attribute
//     can be interpolated to it, in fixed point here or in double precision by the reference renderer.
//   - Viewport: X = 8W·(1 + x_c/w), Y = 8H·(1 - y_c/w) in sub-pixels (4 fraction bits), rounded once.
//     Depth: z = far·(d - near) / (d·(far - near)) (perspective; affine in screen space, so it interpolates
//     linearly) or (d - near) / (far - near) (orthographic), as 16 bits.
//   - Back faces are culled when asked (render.hpp) from the mesh alone, before any of a triangle's vertices
//     is transformed: the eye is brought into the object's space once per object and frame (object_eye: the
//     point the model-view transform takes to the view-space origin, or with an orthographic projection the
//     direction it takes to +z), and a triangle faces away when the eye is on or behind the plane of its
//     face normal (counter-clockwise front, as the mesh's winding; a mirroring transform reverses it). That
//     is the view-space winding test done in object space, so the vertices of back faces (about half of a
//     closed mesh's) are never transformed. A front face whose snapped screen triangle comes out reversed (an
//     edge-on sliver) is drawn in that winding; both renderers share the test (for_each_screen_triangle).
//   - Costs: per vertex three divisions, 32-bit ones whenever the values allow (on screen they do): two for
//     the screen position, one for the depth (screen_depth), which is then within 4.5 of the exact 16-bit
//     value (render.hpp maps each vertex once, only vertices of faces that are not culled, and takes the
//     depth only of vertices of drawn triangles); per triangle three 32 x 32-bit products for culling (and
//     per object and frame object_eye's divisions, unless baked). Clipping costs divisions only for the
//     edges it cuts.
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/raster.hpp"
#include "glint/transform.hpp"
#include "glint/vec3.hpp"

namespace glint {

struct Projection {
    bool perspective = true;
    q16_16 sx = q16_16::one(), sy = q16_16::one();
    q16_16 near = q16_16::from_raw(1 << 14), far = q16_16::from_raw(100 << 16);
};

// A view-space point in clip space.
struct ClipPoint {
    std::int64_t x = 0, y = 0;  // clip space, q16_16 units
    std::int64_t w = 0;         // q16_16 units
    std::int64_t d = 0;         // view depth, q16_16 units
};

// ... and, as clipping makes it, with its weights of the source triangle's corners.
struct ClipVertex : ClipPoint {
    q2_30 b[3] = {};
};

// A triangle ready for rasterize(): snapped vertices plus their source weights (row k = vertex k).
struct ScreenTriangle {
    ScreenVertex v[3];
    q2_30 b[3][3];
};

inline constexpr std::int64_t guard_band = 8;

// View depth d = -z and clip-space w of a view-space point (q16_16 units).
constexpr std::int64_t view_depth(const Vec3<q16_16>& v) { return -std::int64_t{v.z.raw}; }
constexpr std::int64_t clip_w(const Projection& p, const Vec3<q16_16>& v) { return p.perspective ? view_depth(v) : std::int64_t{1} << 16; }

namespace detail {
// round(a · b / 2^16), exact (one function of its own at -Os: both clip-space coordinates call it).
GLINT_INLINE_UNLESS_SIZE constexpr std::int64_t mul_q16(std::int32_t a, std::int32_t b) { return round_shift(mul_wide(a, b), 16); }
}  // namespace detail

constexpr ClipPoint clip_point(const Projection& p, const Vec3<q16_16>& v) {
    return {detail::mul_q16(p.sx.raw, v.x.raw), detail::mul_q16(p.sy.raw, v.y.raw), clip_w(p, v), view_depth(v)};
}

constexpr ClipVertex to_clip(const Projection& p, const Vec3<q16_16>& v, int corner) {
    ClipVertex c;
    static_cast<ClipPoint&>(c) = clip_point(p, v);
    c.b[corner] = q2_30::one();
    return c;
}

namespace detail {

// round(a · t / 2^30) for |a| < 2^46 and |t| <= 2^31, exact, with 64-bit products only.
constexpr std::int64_t mul_q30(std::int64_t a, std::int64_t t) {
    const std::int64_t ah = a >> 16, al = a & 0xFFFF;
    const std::int64_t hi = ah * t, lo = al * t;
    const std::int64_t q = hi >> 14, r = hi & 0x3FFF;
    return q + ((r * 65536 + lo + (std::int64_t{1} << 29)) >> 30);
}

// sa / (sa - sb) as q2_30 for sa, sb of opposite signs (or sb = 0 < sa): the crossing of edge a -> b.
constexpr std::int64_t crossing(std::int64_t sa, std::int64_t sb) {
    std::int64_t num = sa, den = sa - sb;
    if (den < 0) { num = -num; den = -den; }
    while (den >= (std::int64_t{1} << 32)) { num >>= 1; den >>= 1; }
    return (num * (std::int64_t{1} << 30)) / den;
}

constexpr ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, std::int64_t t) {
    ClipVertex r;
    r.x = a.x + mul_q30(b.x - a.x, t);
    r.y = a.y + mul_q30(b.y - a.y, t);
    r.w = a.w + mul_q30(b.w - a.w, t);
    r.d = a.d + mul_q30(b.d - a.d, t);
    for (int k = 0; k < 3; ++k)
        r.b[k] = q2_30::from_raw(static_cast<std::int32_t>(a.b[k].raw + mul_q30(std::int64_t{b.b[k].raw} - a.b[k].raw, t)));
    return r;
}

// Signed distance to plane k (>= 0 inside).
constexpr std::int64_t plane_distance(const ClipPoint& v, int k, std::int64_t near, std::int64_t far) {
    switch (k) {
        case 0: return v.d - near;
        case 1: return far - v.d;
        case 2: return guard_band * v.w - v.x;
        case 3: return guard_band * v.w + v.x;
        case 4: return guard_band * v.w - v.y;
        default: return guard_band * v.w + v.y;
    }
}

// q / r rounded to nearest for r > 0. In 32 bits when both fit, as they do on screen (the same quotient: one
// instruction on Cortex-M3 instead of a 64-bit division, a short call instead of a long one on M0).
GLINT_INLINE_UNLESS_SIZE constexpr std::int64_t round_div(std::int64_t q, std::int64_t r) {
    constexpr std::int64_t lim = std::int64_t{1} << 30;
    if (!optimise_size && q > -lim && q < lim && r < lim) {  // (when optimising for size, the 64-bit division alone)
        const auto q32 = static_cast<std::int32_t>(q), r32 = static_cast<std::int32_t>(r);
        return q32 >= 0 ? (q32 + r32 / 2) / r32 : -((-q32 + r32 / 2) / r32);
    }
    const bool negative = q < 0;  // (one division for both signs: the smaller code)
    const std::int64_t v = ((negative ? -q : q) + (r >> 1)) / r;
    return negative ? -v : v;
}

}  // namespace detail

// Inside the view volume: on the inner side of all six planes (near, far, the guard band's four).
constexpr bool in_view_volume(const Projection& p, const ClipPoint& c) {
    // plane_distance() >= 0 for all six, with the guard band's bound g formed once (once per vertex). Each
    // two-sided bound as one unsigned comparison: a <= v <= b exactly when v - a <= b - a as unsigned, for a
    // <= b (near <= far, validate.hpp; g >= 0 once d >= near > 0, or w = 1).
    const std::int64_t g = guard_band * c.w;
    auto within = [](std::int64_t v, std::int64_t a, std::int64_t b) { return static_cast<std::uint64_t>(v - a) <= static_cast<std::uint64_t>(b - a); };
    return within(c.d, p.near.raw, p.far.raw) && g >= 0 && within(c.x, -g, g) && within(c.y, -g, g);
}

// Clips a triangle to the view volume; writes the polygon's vertices (at most 9) and returns their count
// (0 when nothing is left).
constexpr int clip_triangle(const Projection& p, const ClipVertex (&in)[3], ClipVertex (&out)[9]) {
    ClipVertex buf[2][9];
    int n = 3;
    for (int i = 0; i < 3; ++i) buf[0][i] = in[i];
    int cur = 0;
    const std::int64_t near = p.near.raw, far = p.far.raw;
    for (int k = 0; k < 6; ++k) {
        bool all_in = true;
        for (int i = 0; i < n; ++i) all_in = all_in && detail::plane_distance(buf[cur][i], k, near, far) >= 0;
        if (all_in) continue;
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const ClipVertex& a = buf[cur][i];
            const ClipVertex& b = buf[cur][(i + 1) % n];
            const std::int64_t sa = detail::plane_distance(a, k, near, far), sb = detail::plane_distance(b, k, near, far);
            if (sa >= 0) buf[1 - cur][m++] = a;
            if ((sa >= 0) != (sb >= 0)) {
                ClipVertex v = detail::lerp(a, b, detail::crossing(sa, sb));
                // On the near or far plane exactly: the interpolation rounds, and with a tiny near (a few raw
                // units) it could land at w = d = 0, which the perspective correction divides by.
                if (k < 2) {
                    v.d = k == 0 ? near : far;
                    if (p.perspective) v.w = v.d;
                }
                buf[1 - cur][m++] = v;
            }
        }
        cur = 1 - cur;
        n = m;
        if (n < 3) return 0;
    }
    for (int i = 0; i < n; ++i) out[i] = buf[cur][i];
    return n;
}

// The 16-bit depth of a point at view depth d (q16_16 units) inside the view volume.
constexpr std::uint16_t screen_depth(const Projection& p, std::int64_t d) {
    // Depth as the ratio num/den in [0, 1]; every factor is below 2^31 (d <= far after clipping), so the
    // products are exact in 64 bits.
    const std::int64_t near = p.near.raw, far = p.far.raw;
    std::int64_t num = d - near, den = far - near;
    if (p.perspective) {
        if (near > 0 && d >= near && d <= far) {
            // The common case, as 32 x 32-bit products (no 64-bit multiplication: a library call on ARMv6-M);
            // then num <= den and den > 0.
            num = static_cast<std::int64_t>(detail::mul_wide(static_cast<std::uint32_t>(num), static_cast<std::uint32_t>(far)));
            den = static_cast<std::int64_t>(detail::mul_wide(static_cast<std::uint32_t>(den), static_cast<std::uint32_t>(d)));
        } else {
            num *= far;
            den *= d;
        }
    }
    if (num < 0) num = 0;
    if (num > den) num = den;
    if (den <= 0) return 0;
    // round(65535 · num / den) in one 32-bit division: both brought below 2^16 (den to [2^15, 2^16), which
    // moves the ratio by at most 2^-14: z within 4.5 of the exact value, tests/test_raster.cpp).
    const int bits = detail::bit_length(static_cast<std::uint64_t>(den));
    const int sh = bits > 16 ? bits - 16 : 0;
    const auto n16 = static_cast<std::uint32_t>(num >> sh), d16 = static_cast<std::uint32_t>(den >> sh);
    return static_cast<std::uint16_t>((n16 * 65535u + d16 / 2) / d16);
}

// Viewport mapping and depth of a vertex inside the view volume (depth 0 without a depth buffer).
template <bool Depth = true>
constexpr ScreenVertex to_screen(const Projection& p, const ClipPoint& c, int width, int height) {
    ScreenVertex s;
    const std::int64_t hw = 8 * std::int64_t{width}, hh = 8 * std::int64_t{height};
    const std::int64_t w = c.w > 0 ? c.w : 1;
    // hw · x: a 32 x 32-bit product where x fits 32 bits (always, on screen).
    auto scaled = [](std::int64_t h, std::int64_t x) {
        return !detail::optimise_size && x == static_cast<std::int32_t>(x) ? detail::mul_wide(static_cast<std::int32_t>(h), static_cast<std::int32_t>(x)) : h * x;
    };
    s.x = static_cast<std::int32_t>(hw + detail::round_div(scaled(hw, c.x), w));
    s.y = static_cast<std::int32_t>(hh - detail::round_div(scaled(hh, c.y), w));
    if constexpr (Depth) s.z = screen_depth(p, c.d);
    return s;
}

// The eye in an object's own space, for culling back faces from the mesh (see the conventions above), in
// the form the test per face takes: a face with normal n and first corner p0 faces the eye when n · (v +
// corner · p0 / 2) > 0. With perspective v = E / 2 and corner = -1, that is n · (E - p0) > 0 (E the eye's
// position in q16_16 units), or where the transform mirrors (reversing windings) v = -E / 2 and corner = 1;
// orthographic, v is the direction towards the viewer (any positive scale) and corner = 0; a singular
// transform (every face edge-on) has v = 0 and corner = 0: no face faces the eye.
namespace detail {
// The sign of n · d (|n_i| <= 2^30, |d_i| < 2^31) where rough products decide it: 1 or -1, else 0. With
// n_i = 2^23·a_i + (0 .. 2^23) and d_i = 2^9·b_i + (0 .. 2^9), n_i·d_i = 2^32·a_i·b_i + e_i, where |e_i| <
// 2^23·2^7·2^9 + 2^23·|d_i| <= 2^32·(|b_i| + 129); so a rough sum Σ a_i·b_i beyond Σ |b_i| + 387 has the
// exact sum's sign (|a_i| <= 2^7, |b_i| <= 2^22: products below 2^29, their sum within 32 bits). Three
// 32-bit products in place of three 64-bit ones, for all faces but those within about 1/80 of edge-on.
constexpr int rough_dot_sign(std::int32_t nx, std::int32_t ny, std::int32_t nz, std::int32_t dx, std::int32_t dy, std::int32_t dz) {
    const std::int32_t bx = dx >> 9, by = dy >> 9, bz = dz >> 9;
    const std::int32_t rough = (nx >> 23) * bx + (ny >> 23) * by + (nz >> 23) * bz;
    auto mag = [](std::int32_t x) { return x < 0 ? -x : x; };
    const std::int32_t bound = mag(bx) + mag(by) + mag(bz) + 387;
    return rough > bound ? 1 : (rough < -bound ? -1 : 0);
}
}  // namespace detail

struct ObjectEye {
    std::int32_t v[3] = {};
    std::int32_t corner = 0;  // the corner's weight: -1 or 1 (a point), 0 (a direction)

    // Whether a face with normal n (|n_i| <= 2^30, any positive scale) and first corner p0 faces the eye:
    // the three products n_i · d_i (below 2^61: |v| < 2^30, and the corner halved is within 2^30 too), each
    // taken as floor(p / 4) before the sum, as transform.hpp's row_dot_raw sums them, have a positive sum:
    // where size comes first by that function itself (already in every image); else from the exact sum S
    // and R = Σ (p mod 4), from the products' low bits, since the floors sum to (S - R) / 4. (Against S > 0
    // the sign differs only for 0 < S <= 9: the eye within 2^-42 units of the plane.)
    [[gnu::always_inline]] constexpr bool faces(std::int32_t nx, std::int32_t ny, std::int32_t nz, const Vec3<q16_16>& p0) const {
        const std::int32_t dx = v[0] + corner * (p0.x.raw >> 1), dy = v[1] + corner * (p0.y.raw >> 1), dz = v[2] + corner * (p0.z.raw >> 1);
        if constexpr (detail::optimise_size) {
            return detail::row_dot_raw(dx, dy, dz, nx, ny, nz, 0, 2) > 0;  // (saturated: the sign kept)
        } else {
            if constexpr (detail::mul_wide_by_halves) {  // where a 64-bit product costs some 28 instructions
                const int rough = detail::rough_dot_sign(nx, ny, nz, dx, dy, dz);
                if (rough != 0) return rough > 0;
            }
            const std::int64_t sum = detail::mul_wide(nx, dx) + detail::mul_wide(ny, dy) + detail::mul_wide(nz, dz);
            if (sum > 9 || sum <= 0) return sum > 0;  // R <= 9: only a sum of 1 to 9 needs it
            auto low = [](std::int32_t a, std::int32_t b) { return static_cast<std::int32_t>((static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b)) & 3u); };
            return sum > low(nx, dx) + low(ny, dy) + low(nz, dz);
        }
    }
};

namespace detail {
// round(2^16 · n / d) for d != 0 and |n|, |d| < 2^63, saturated to ±2^62: the quotient's integer part by one
// 64-bit division, its 16 fraction bits by long division (n · 2^16 could overflow).
constexpr std::int64_t div_q16(std::int64_t n, std::int64_t d) {
    const bool negative = (n < 0) != (d < 0);
    const std::uint64_t un = magnitude(n), ud = magnitude(d);
    std::uint64_t q = un / ud, r = un % ud;
    if (q >= (std::uint64_t{1} << 46)) return negative ? -(std::int64_t{1} << 62) : std::int64_t{1} << 62;
    for (int i = 0; i < 17; ++i) {  // 16 fraction bits and one more to round: r < ud < 2^63, so 2r fits
        r <<= 1;
        q <<= 1;
        if (r >= ud) {
            r -= ud;
            q |= 1;
        }
    }
    const auto v = static_cast<std::int64_t>((q + 1) >> 1);
    return negative ? -v : v;
}
}  // namespace detail

// The eye of a model-view transform in object space, in fixed point (the same integers on every target, so
// that the host's renderers and firmware cull the same faces): M^-1 (0 - t) from the adjugate, or for an
// orthographic projection the adjugate's column M^-1 ẑ. Once per object and frame: divisions, no table.
constexpr ObjectEye object_eye(const Affine& a, bool perspective) {
    // Cofactors C[r][c] (indices mod 3), each product halved so the difference fits 64 bits for any input, then
    // brought below 2^30 together: the adjugate is their transpose, and only their ratios matter.
    std::int64_t c[3][3];
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
            const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            c[r][k] = (detail::mul_wide(a.m[r1][k1].raw, a.m[r2][k2].raw) >> 1) - (detail::mul_wide(a.m[r1][k2].raw, a.m[r2][k1].raw) >> 1);
        }
    std::uint64_t big = 0;
    for (const auto& row : c) big |= detail::max_magnitude(row[0], row[1], row[2]);
    const int bl = detail::bit_length(big), sh = bl > 30 ? bl - 30 : 0;
    std::int32_t cn[3][3];
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) cn[r][k] = static_cast<std::int32_t>(c[r][k] >> sh);
    // det = Σ m[0][k] C[0][k], each term below 2^61.
    std::int64_t det = 0;
    for (int k = 0; k < 3; ++k) det += detail::mul_wide(a.m[0][k].raw, cn[0][k]);
    ObjectEye e;
    if (det == 0) return e;  // v = 0: nothing faces the eye
    if (!perspective) {
        // Front faces have N · M^-1 ẑ > 0 (the winding's sign det(M) and M^-1's 1/det cancel): the column alone.
        for (int i = 0; i < 3; ++i) e.v[i] = cn[2][i];
        return e;
    }
    // E_i = -Σ_j C[j][i] t_j / det: C in q32, t in q16, det in q48 units, so E in q16_16 is 2^16 times the
    // integers' ratio. Each sum below 3 · 2^61.
    const std::int32_t t[3] = {a.t.x.raw, a.t.y.raw, a.t.z.raw};
    std::int64_t eye[3];
    for (int i = 0; i < 3; ++i) {
        std::int64_t n = 0;
        for (int j = 0; j < 3; ++j) n -= detail::mul_wide(cn[j][i], t[j]);
        eye[i] = detail::div_q16(n, det);
    }
    // Halved, as the face's corner is, so that their difference fits 32 bits (|v| < 2^30). An eye farther
    // than 2^14 units from the object's origin is first moved along its ray to within that distance (every
    // component shifted alike): only faces whose plane passes between the two points, all but edge-on to
    // the eye at that distance, could test otherwise.
    const int eb = detail::excess_bits(eye[0], eye[1], eye[2], 30);
    const int halve = eb > 1 ? eb : 1;
    // Front faces have n · (E - p0) > 0, reversed where the transform mirrors: v = E, corner = -1, or v = -E,
    // corner = 1.
    const bool mirrored = det < 0;
    for (int i = 0; i < 3; ++i) e.v[i] = static_cast<std::int32_t>(mirrored ? -(eye[i] >> halve) : eye[i] >> halve);
    e.corner = mirrored ? 1 : -1;
    return e;
}


}  // namespace glint
