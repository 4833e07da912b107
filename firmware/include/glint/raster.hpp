// glint/raster.hpp — the scanline rasterizer: coverage by the top-left rule, screen-space interpolation
// weights, and the 16-bit depth test.
//
// Conventions
//   - Screen coordinates are sub-pixel integers, 4 fraction bits (1 pixel = 16). Row 0 is the top; the centre
//     of pixel (c, r) is (16c + 8, 16r + 8). Vertices are snapped to this grid once, by the geometry stage.
//   - Coverage: a pixel belongs to a triangle when its centre is inside, by exact integer arithmetic, with the
//     top-left rule for centres on an edge: left and top edges are in, right and bottom edges are out. Every
//     edge is evaluated from its upper end, so two triangles sharing an edge split its pixels exactly: no gap,
//     no pixel drawn twice.
//   - The triangle is walked top to bottom; on each scanline the span between the two active edges is walked
//     left to right. Each edge's crossing with the scanline is ceil(((x_top - 8)·dy + (y - y_top)·dx) / 16dy),
//     exact, stepped from row to row by a quotient-and-remainder walk (one division per edge, not per row:
//     on Cortex-M0 a 64-bit division costs hundreds of instructions).
//   - Interpolation is linear in screen space, as in the lecture: along each edge to the span's first pixel,
//     then along the scanline. The barycentric numerators n1, n2 (twice the areas of the sub-triangles, exact
//     integers) are stepped along the scanline and the weights λ1 = n1/A, λ2 = n2/A (A = twice the
//     triangle's area) formed in q2_30 with one reciprocal per triangle; an attribute is
//     a0 + λ1·(a1 - a0) + λ2·(a2 - a0). Depth and small attributes (colours) are stepped instead: the exact
//     value at each span's first pixel, then one 32-bit addition per pixel.
//   - Depth: 16-bit, z = 0 at the near plane, 0xFFFF at the far plane; a pixel is drawn when its z is strictly
//     less than the stored one. A null depth buffer disables the test.
//   - Range: the geometry stage clips to a guard band, so |x|, |y| < 2^20 and every product here fits int64.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"

namespace glint {

struct ScreenVertex {
    std::int32_t x = 0, y = 0;  // sub-pixel, 4 fraction bits
    std::uint16_t z = 0;        // depth
};

// What the rasterizer hands the shading stage for each pixel that passes the depth test.
template <int Stepped = 0>
struct BasicFragment {
    int x, y;                    // pixel
    q2_30 l1, l2;                // screen-space weights of vertices 1 and 2 (vertex 0: 1 - l1 - l2); only
                                 // when the weights were asked for
    std::int64_t n1, n2, area;   // the exact numerators and denominator, l = n / area (n1, n2 with the weights)
    std::uint16_t z;
    std::int32_t value[static_cast<std::size_t>(Stepped > 0 ? Stepped : 1)];  // the stepped attributes, in their own raw units
};
using Fragment = BasicFragment<0>;

namespace detail {

constexpr std::int64_t ceil_div(std::int64_t n, std::int64_t d) {  // d > 0
    return n >= 0 ? (n + d - 1) / d : -((-n) / d);
}

// The first pixel column whose centre is at or right of an edge, ceil(N(y) / D), on successive scanlines, exact, without a division per row:
// N(y) = (x_top - 8)·dy + (y - y_top)·dx and D = 16·dy grow by 16·dx = qs·D + rs per row, so the quotient
// steps by qs or qs + 1 and the remainder r = q·D - N stays in [0, D).
struct EdgeWalker {
    std::int64_t q = 0, r = 0, d = 1, qs = 0, rs = 0;
    constexpr void start(const ScreenVertex& top, const ScreenVertex& bottom, std::int64_t y) {
        const std::int64_t dx = std::int64_t{bottom.x} - top.x, dy = std::int64_t{bottom.y} - top.y;
        d = 16 * dy;
        const std::int64_t n = (std::int64_t{top.x} - 8) * dy + (y - top.y) * dx;
        q = ceil_div(n, d);
        r = q * d - n;
        const std::int64_t inc = 16 * dx;
        qs = inc >= 0 ? inc / d : -ceil_div(-inc, d);  // floor
        rs = inc - qs * d;
    }
    constexpr void next() {
        const std::int64_t t = rs - r;
        if (t > 0) {
            q += qs + 1;
            r = d - t;
        } else {
            q += qs;
            r = -t;
        }
    }
};

// Stepped attributes carry 14 fraction bits below their raw unit, in 32 bits: values up to 2^16 raw units
// (depth, u1_15 colours). Each span starts from the exact value; the per-pixel step is rounded once per
// triangle, so across a span of w pixels the drift stays below w · 2^-15 raw units.
inline constexpr int step_bits = 14;

}  // namespace detail

// Walks the pixels of triangle v[0..2] inside [0, width) x [0, height), in either winding. For each pixel
// whose depth passes, calls shade(const BasicFragment<Stepped>&) and stores the depth. Degenerate triangles
// draw nothing.
//   Stepped: how many extra attributes to interpolate incrementally (values[k][0..2] at the vertices, each
//            within 0 .. 2^16): the lecture's method, a start value per span and one addition per pixel.
//   Weights: whether each fragment needs l1, l2 and the exact numerators n1, n2 (two 64-bit products per
//            pixel); without them a pixel costs a few 32-bit additions and the depth test.
template <int Stepped, bool Weights, typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], const std::int32_t (*values)[3], int width, int height,
                         std::uint16_t* depth, Shade&& shade) {
    std::int64_t area = (std::int64_t{v[1].x} - v[0].x) * (std::int64_t{v[2].y} - v[0].y) -
                        (std::int64_t{v[2].x} - v[0].x) * (std::int64_t{v[1].y} - v[0].y);
    if (area == 0) return;
    const std::int64_t sign = area > 0 ? 1 : -1;
    area *= sign;

    // λ = n / area as q2_30 through one reciprocal: area is brought below 2^31 by a shift s (n follows it),
    // then λ = (n >> s) · floor(2^61 / (area >> s)) >> 31. Inside the triangle 0 <= n <= area, so no overflow.
    const int bits = detail::bit_length(static_cast<std::uint64_t>(area));
    const int s = bits > 31 ? bits - 31 : 0;
    const std::int64_t recip = (std::int64_t{1} << 61) / (area >> s);
    auto weight = [&](std::int64_t n) { return q2_30::from_raw(static_cast<std::int32_t>(((n >> s) * recip) >> 31)); };

    // Sort by y (stable on ties, which only decides which horizontal edge is skipped).
    int i0 = 0, i1 = 1, i2 = 2;
    if (v[i1].y < v[i0].y) { const int t = i0; i0 = i1; i1 = t; }
    if (v[i2].y < v[i1].y) { const int t = i1; i1 = i2; i2 = t; }
    if (v[i1].y < v[i0].y) { const int t = i0; i0 = i1; i1 = t; }
    const ScreenVertex &top = v[i0], &mid = v[i1], &bot = v[i2];

    // Rows whose centre y satisfies top.y <= y < bot.y.
    std::int64_t row = detail::ceil_div(std::int64_t{top.y} - 8, 16);
    std::int64_t row_end = detail::ceil_div(std::int64_t{bot.y} - 8, 16);
    if (row < 0) row = 0;
    if (row_end > height) row_end = height;

    const std::int64_t dx20 = std::int64_t{v[2].x} - v[0].x, dy20 = std::int64_t{v[2].y} - v[0].y;
    const std::int64_t dx10 = std::int64_t{v[1].x} - v[0].x, dy10 = std::int64_t{v[1].y} - v[0].y;
    const std::int64_t step1 = sign * 16 * dy20, step2 = -sign * 16 * dy10;  // numerators per pixel

    // Depth and the stepped attributes: value at vertex 0, the differences, the per-pixel step.
    constexpr std::size_t N = static_cast<std::size_t>(Stepped) + 1;
    std::int32_t base[N], d1[N], d2[N], step[N];
    for (std::size_t k = 0; k < N; ++k) {
        const std::int32_t a0 = k == 0 ? v[0].z : values[k - 1][0];
        d1[k] = (k == 0 ? v[1].z : values[k - 1][1]) - a0;
        d2[k] = (k == 0 ? v[2].z : values[k - 1][2]) - a0;
        base[k] = a0;
        const std::int64_t num = (std::int64_t{d1[k]} * step1 + std::int64_t{d2[k]} * step2) * (std::int64_t{1} << detail::step_bits);
        step[k] = static_cast<std::int32_t>(num >= 0 ? (num + area / 2) / area : -((-num + area / 2) / area));
    }

    if (row >= row_end) return;
    detail::EdgeWalker long_edge, short_edge;
    long_edge.start(top, bot, 16 * row + 8);
    bool upper = 16 * row + 8 < mid.y;  // the short edge in use: top -> mid, then mid -> bottom
    if (upper) short_edge.start(top, mid, 16 * row + 8);
    else short_edge.start(mid, bot, 16 * row + 8);
    for (; row < row_end; ++row, long_edge.next(), short_edge.next()) {
        const std::int64_t yc = 16 * row + 8;
        if (upper && yc >= mid.y) {
            upper = false;
            short_edge.start(mid, bot, yc);
        }
        const std::int64_t c_long = long_edge.q, c_short = short_edge.q;
        std::int64_t c0 = c_long < c_short ? c_long : c_short;
        std::int64_t c1 = c_long < c_short ? c_short : c_long;
        if (c0 < 0) c0 = 0;
        if (c1 > width) c1 = width;
        if (c0 >= c1) continue;
        // Numerators at the first centre of the span, then stepped by one pixel (16 sub-pixel units).
        const std::int64_t px = 16 * c0 + 8 - v[0].x, py = yc - v[0].y;
        std::int64_t n1 = sign * (px * dy20 - dx20 * py);
        std::int64_t n2 = sign * (dx10 * py - px * dy10);
        // Exact start values of the stepped attributes, from the weights at the span's first pixel.
        std::int32_t acc[N];
        {
            const std::int64_t l1 = weight(n1).raw, l2 = weight(n2).raw;
            for (std::size_t k = 0; k < N; ++k)
                acc[k] = (base[k] << detail::step_bits) +
                         static_cast<std::int32_t>(detail::round_shift(d1[k] * l1 + d2[k] * l2, 30 - detail::step_bits));
        }
        std::uint16_t* zrow = depth != nullptr ? depth + row * width : nullptr;
        BasicFragment<Stepped> f{};
        f.y = static_cast<int>(row);
        f.area = area;
        for (std::int64_t c = c0; c < c1; ++c) {
            const std::int32_t zr = (acc[0] + (1 << (detail::step_bits - 1))) >> detail::step_bits;
            const auto z16 = static_cast<std::uint16_t>(zr < 0 ? 0 : (zr > 0xFFFF ? 0xFFFF : zr));
            const bool visible = zrow == nullptr || z16 < zrow[c];
            if (visible) {
                if (zrow != nullptr) zrow[c] = z16;
                f.x = static_cast<int>(c);
                f.z = z16;
                if constexpr (Weights) {
                    f.n1 = n1;
                    f.n2 = n2;
                    f.l1 = weight(n1);
                    f.l2 = weight(n2);
                }
                for (std::size_t k = 1; k < N; ++k) f.value[k - 1] = (acc[k] + (1 << (detail::step_bits - 1))) >> detail::step_bits;
                shade(static_cast<const BasicFragment<Stepped>&>(f));
            }
            for (std::size_t k = 0; k < N; ++k) acc[k] += step[k];
            if constexpr (Weights) {
                n1 += step1;
                n2 += step2;
            }
        }
    }
}

// The plain form: depth only, with the weights for every fragment.
template <typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], int width, int height, std::uint16_t* depth, Shade&& shade) {
    rasterize<0, true>(v, nullptr, width, height, depth, static_cast<Shade&&>(shade));
}

}  // namespace glint
