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
//   - Back faces (seen from the eye, by the view-space winding) are culled when asked (render.hpp): a
//     triangle that needs no clipping by its snapped screen winding, which in front of the eye is the
//     view-space one; one that does by its plane: with perspective it faces away when N·P0 >= 0.
//   - Costs: per vertex three divisions, 32-bit ones whenever the values allow (on screen they do): two for
//     the screen position, one for the depth (screen_depth), which is then within 4.5 of the exact 16-bit
//     value (render.hpp maps each vertex once, and takes the depth only of vertices of drawn triangles); per triangle the screen winding (or, clipped, a 64-bit cross product) for
//     culling. Clipping costs divisions only for the edges it cuts.
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/raster.hpp"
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
    return q >= 0 ? (q + r / 2) / r : -((-q + r / 2) / r);
}

}  // namespace detail

// Inside the view volume: on the inner side of all six planes (near, far, the guard band's four).
constexpr bool in_view_volume(const Projection& p, const ClipPoint& c) {
    // plane_distance() >= 0 for all six, with the guard band's bound formed once (once per vertex).
    const std::int64_t g = guard_band * c.w;
    return c.d >= p.near.raw && c.d <= p.far.raw && c.x <= g && -c.x <= g && c.y <= g && -c.y <= g;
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

}  // namespace glint
