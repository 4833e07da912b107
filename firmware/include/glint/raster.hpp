// glint/raster.hpp — the scanline rasterizer: coverage by the top-left rule, interpolation along the edges
// and the scanlines, and the 16-bit depth test.
//
// Conventions
//   - Screen coordinates are sub-pixel integers, 4 fraction bits (1 pixel = 16). Row 0 is the top; the centre
//     of pixel (c, r) is (16c + 8, 16r + 8). Vertices are snapped to this grid once, by the geometry stage.
//   - Coverage: a pixel belongs to a triangle when its centre is inside, by exact integer arithmetic, with the
//     top-left rule for centres on an edge: left and top edges are in, right and bottom edges are out. Every
//     edge is evaluated from its upper end, so two triangles sharing an edge split its pixels exactly: no gap,
//     no pixel drawn twice.
//   - The triangle is walked top to bottom; on each scanline the span between the left and the right edge is
//     walked left to right. An edge's crossing with a scanline is ceil(((x_top - 8)·dy + (y - y_top)·dx) /
//     16dy), exact, stepped from row to row by a quotient-and-remainder walk: one division per edge, none per
//     row. A triangle whose bounding box is under 1024 pixels on each side is walked in 32-bit integers
//     relative to its box (one instruction per division on Cortex-M3); wider ones, which only clipping to the
//     guard band produces, in 64-bit (the `Wide` path, compiled only when the scene can have them).
//   - Interpolation is linear in screen space, as in the lecture: stepped along the left edge from row to row,
//     then along the scanline, one 32-bit addition per attribute per pixel. Stepped values carry 14 fraction
//     bits below their raw unit (attributes within 0 .. 2^16 raw units: depth, u1_15 colours); a span that
//     starts clipped at the left border starts from the exact value, and the walk takes the exact values again
//     every 16 rows. The steps are rounded once per triangle: across an image up to 4096 pixels wide the
//     drift stays below 0.4 raw units, so a value rounded to its raw unit stays within its vertices' range
//     (no clamping per pixel). Accumulators are
//     unsigned, so the steps wrap without undefined behaviour.
//   - Weights (for attributes that are not stepped): λ1 = n1/A, λ2 = n2/A in q2_30, where n1, n2 are twice the
//     sub-triangles' areas (exact integers, stepped per pixel) and A twice the triangle's; one reciprocal per
//     triangle, two products per pixel.
//   - Depth: 16-bit, z = 0 at the near plane, 0xFFFF at the far plane; a pixel is drawn when its z is strictly
//     less than the stored one. A null depth buffer disables the test.
//   - Bands: only rows [row_begin, row_end) of the window are drawn, and the depth buffer holds those rows
//     only; a frame drawn in bands whose first rows are multiples of 16 equals the frame drawn whole, bit for
//     bit (the stepped values restart from exact ones on rows that are multiples of 16, so every value is a
//     function of the pixel and the triangle, not of where the walk started).
//   - Range: the geometry stage clips to a guard band, so |x|, |y| < 2^20 and every product here fits int64.
//   - Costs per triangle: a reciprocal (one 32-bit division and two Newton steps) and up to six 32-bit
//     divisions (the edges); per row two edge steps and one addition per attribute, every 16th row the
//     exact values; per pixel the depth test and one addition per stepped attribute.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"

namespace glint {

struct ScreenVertex {
    std::int32_t x = 0, y = 0;  // sub-pixel, 4 fraction bits
    std::uint16_t z = 0;        // depth
};

// The part of the frame a rasterize() call draws: columns [0, width), rows [row_begin, row_end).
struct RasterWindow {
    int width = 0;
    int row_begin = 0, row_end = 0;
};

// What the rasterizer hands the shading stage for each pixel that passes the depth test.
template <int Stepped = 0>
struct BasicFragment {
    int x, y;                    // pixel
    q2_30 l1, l2;                // screen-space weights of vertices 1 and 2 (vertex 0: 1 - l1 - l2); only
                                 // when the weights were asked for
    std::uint16_t z;
    std::uint32_t value[static_cast<std::size_t>(Stepped > 0 ? Stepped : 1)];  // the stepped attributes, with 14 fraction bits
                                                                                // below their raw units and half a unit added:
                                                                                // rounded to a raw unit, v >> 14
};
using Fragment = BasicFragment<0>;

namespace detail {

template <typename I>
constexpr I ceil_div(I n, I d) {  // d > 0
    return n >= 0 ? (n + d - 1) / d : -((-n) / d);
}

// 1/a for 0 < a < 2^62, as m · 2^-shift with m in (2^31, 2^32), within 2^-30: one 32-bit division and two
// Newton steps per triangle, then scale() is two 32 x 32 -> 64-bit products (UMULL on Cortex-M3).
struct Reciprocal {
    std::uint64_t m = 0;
    int shift = 0;
    explicit constexpr Reciprocal(std::uint64_t a) {
        const int b = bit_length(a);  // a in [2^(b-1), 2^b)
        const std::uint64_t an = b > 32 ? a >> (b - 32) : a << (32 - b);  // in [2^31, 2^32)
        // floor(2^63 / an) to within 2^-30, without a 64-bit division (a library call on Cortex-M): a 32-bit
        // division for 16 bits, then two Newton steps m += m·(2^63 - an·m) / 2^63.
        std::uint64_t r = (0xFFFFFFFFu / static_cast<std::uint32_t>(an >> 16)) << 15;
        for (int i = 0; i < 2; ++i) {
            const auto e = static_cast<std::int64_t>((std::uint64_t{1} << 63) - an * r);  // |e| < 2^50, then 2^36
            const std::int64_t c = static_cast<std::int64_t>(r) * (e >> 24) >> 39;
            r = static_cast<std::uint64_t>(static_cast<std::int64_t>(r) + c);
        }
        m = r > 0xFFFFFFFFu ? 0xFFFFFFFFu : r;
        shift = 31 + b;  // 1/a ≈ m / 2^(31 + b)
    }
    // round(g · 2^bits / a) within one unit, for results below 2^62 in magnitude.
    constexpr std::int64_t scale(std::int64_t g, int bits) const {
        const std::uint64_t u = magnitude(g);
        // u·m = hi·2^32 + lo; most numerators are below 2^32, and then hi costs nothing (ARMv6-M calls a
        // library routine for each 64-bit product).
        const std::uint64_t hi = (u >> 32) != 0 ? (u >> 32) * m : 0, lo = (u & 0xFFFFFFFFu) * m;
        const int s = shift - bits;
        std::uint64_t r;
        if (s >= 32) {
            r = round_shift(hi + (lo >> 32), s - 32);
        } else {
            r = (hi << (32 - s)) + round_shift(lo, s);
        }
        const auto v = static_cast<std::int64_t>(r);
        return g < 0 ? -v : v;
    }
};

// The first pixel column whose centre is at or right of an edge, ceil(N(y) / D), on successive scanlines, exact,
// without a division per row: N(y) = (x_top - 8)·dy + (y - y_top)·dx and D = 16·dy grow by 16·dx = qs·D + rs per
// row, so the quotient steps by qs or qs + 1 (`carry`) and the remainder r = q·D - N stays in [0, D).
template <typename I>
struct EdgeWalker {
    I q = 0, r = 0, d = 1, qs = 0, rs = 0;
    bool carry = false;  // the last step was qs + 1
    constexpr void start(const ScreenVertex& top, const ScreenVertex& bottom, I y) {
        const I dx = I{bottom.x} - I{top.x}, dy = I{bottom.y} - I{top.y};
        d = 16 * dy;
        const I n = (I{top.x} - 8) * dy + (y - I{top.y}) * dx;
        q = ceil_div(n, d);
        r = q * d - n;
        const I inc = 16 * dx;
        qs = inc >= 0 ? inc / d : -ceil_div(-inc, d);  // floor
        rs = inc - qs * d;
    }
    constexpr void next() {
        const I t = rs - r;
        carry = t > 0;
        if (carry) {
            q += qs + 1;
            r = d - t;
        } else {
            q += qs;
            r = -t;
        }
    }
};

inline constexpr int step_bits = 14;
inline constexpr std::uint32_t step_round = 1u << (step_bits - 1);  // in every stepped value: a raw unit is acc >> step_bits
inline constexpr int anchor_rows = 16;  // see rasterize_in: bands of a multiple of it equal the whole frame

// Whether the 32-bit walk fits: coordinates relative to the bounding box below 2^14 (products below 2^29).
constexpr bool fits_narrow_walk(const ScreenVertex (&v)[3]) {
    auto extent = [](std::int32_t a, std::int32_t b, std::int32_t c) {
        const std::int32_t lo = a < b ? (a < c ? a : c) : (b < c ? b : c), hi = a > b ? (a > c ? a : c) : (b > c ? b : c);
        return std::int64_t{hi} - lo;
    };
    return extent(v[0].x, v[1].x, v[2].x) < (1 << 14) - 32 && extent(v[0].y, v[1].y, v[2].y) < (1 << 14) - 32;
}

template <int Stepped, bool Weights, bool Depth, typename I, typename Shade>
constexpr void rasterize_in(const ScreenVertex (&v)[3], const std::int32_t (*values)[3], const RasterWindow& win, std::uint16_t* depth,
                            Shade& shade) {
    const std::int64_t area_signed = (std::int64_t{v[1].x} - v[0].x) * (std::int64_t{v[2].y} - v[0].y) -
                                     (std::int64_t{v[2].x} - v[0].x) * (std::int64_t{v[1].y} - v[0].y);
    const std::int64_t sign = area_signed > 0 ? 1 : -1;
    const std::int64_t area = area_signed * sign;

    // Sort by y (stable on ties, which only decides which horizontal edge is skipped).
    int i0 = 0, i1 = 1, i2 = 2;
    if (v[i1].y < v[i0].y) { const int t = i0; i0 = i1; i1 = t; }
    if (v[i2].y < v[i1].y) { const int t = i1; i1 = i2; i2 = t; }
    if (v[i1].y < v[i0].y) { const int t = i0; i0 = i1; i1 = t; }

    // Rows whose centre y satisfies top.y <= y < bot.y, inside the window.
    std::int64_t first = ceil_div<std::int64_t>(std::int64_t{v[i0].y} - 8, 16);
    std::int64_t last = ceil_div<std::int64_t>(std::int64_t{v[i2].y} - 8, 16);
    if (first < win.row_begin) first = win.row_begin;
    if (last > win.row_end) last = win.row_end;
    if (first >= last) return;
    int row = static_cast<int>(first);  // within the window from here on
    const int row_end = static_cast<int>(last);

    // The walk is relative to the pixel at the bounding box's top-left corner (ox, oy): small numbers.
    const std::int32_t minx = v[0].x < v[1].x ? (v[0].x < v[2].x ? v[0].x : v[2].x) : (v[1].x < v[2].x ? v[1].x : v[2].x);
    const std::int64_t ox = minx >> 4, oy = v[i0].y >> 4;  // floor: whole pixels, so pixel centres stay at 8 mod 16
    ScreenVertex r[3];
    for (int k = 0; k < 3; ++k) r[k] = {static_cast<std::int32_t>(v[k].x - 16 * ox), static_cast<std::int32_t>(v[k].y - 16 * oy), v[k].z};
    const ScreenVertex &top = r[i0], &mid = r[i1], &bot = r[i2];
    const I ox_i = static_cast<I>(ox);

    const std::int64_t dx20 = std::int64_t{r[2].x} - r[0].x, dy20 = std::int64_t{r[2].y} - r[0].y;
    const std::int64_t dx10 = std::int64_t{r[1].x} - r[0].x, dy10 = std::int64_t{r[1].y} - r[0].y;
    // Twice the sub-triangle areas n1 (opposite vertex 1), n2 at sub-pixel point (px, py): their change per
    // pixel to the right and per row down.
    // In the narrow walk every point handed to these is within the box (plus a pixel), so the products fit 32
    // bits (I); the wide walk computes them in 64.
    auto n1_at = [&](std::int64_t px, std::int64_t py) -> std::int64_t {
        const I ax = static_cast<I>(px - r[0].x), ay = static_cast<I>(py - r[0].y);
        return sign * (ax * static_cast<I>(dy20) - static_cast<I>(dx20) * ay);
    };
    auto n2_at = [&](std::int64_t px, std::int64_t py) -> std::int64_t {
        const I ax = static_cast<I>(px - r[0].x), ay = static_cast<I>(py - r[0].y);
        return sign * (static_cast<I>(dx10) * ay - ax * static_cast<I>(dy10));
    };
    const std::int64_t n1_dx = sign * 16 * dy20, n2_dx = -sign * 16 * dy10, n1_dy = -sign * 16 * dx20, n2_dy = sign * 16 * dx10;
    const Reciprocal inv_area(static_cast<std::uint64_t>(area));

    // Depth and the stepped attributes: value at vertex 0, the differences, the change per pixel (as
    // numerators over the area, and stepped with 14 fraction bits).
    constexpr std::size_t N = static_cast<std::size_t>(Stepped) + 1;
    constexpr std::int64_t steep = std::int64_t{1} << 29;  // see `follow` below
    bool steep_x[N] = {};
    std::int32_t d1[N], d2[N];
    std::uint32_t base[N], sx[N];
    std::int64_t gx[N], gy[N];
    for (std::size_t k = 0; k < N; ++k) {
        const std::int32_t a0 = k == 0 ? v[0].z : values[k - 1][0];
        d1[k] = (k == 0 ? v[1].z : values[k - 1][1]) - a0;
        d2[k] = (k == 0 ? v[2].z : values[k - 1][2]) - a0;
        base[k] = (static_cast<std::uint32_t>(a0) << step_bits) + step_round;
        gx[k] = d1[k] * n1_dx + d2[k] * n2_dx;
        gy[k] = d1[k] * n1_dy + d2[k] * n2_dy;
        const std::int64_t s = inv_area.scale(gx[k], step_bits);
        sx[k] = static_cast<std::uint32_t>(s);  // modulo 2^32: the accumulators wrap, the values they reach do not
        steep_x[k] = s >= steep || -s >= steep;
    }
    // The exact value at a pixel centre (relative sub-pixel coordinates), through the q2_30 weights.
    auto exact = [&](std::uint32_t (&acc)[N], std::int64_t px, std::int64_t py) {
        const std::int64_t l1 = inv_area.scale(n1_at(px, py), 30), l2 = inv_area.scale(n2_at(px, py), 30);
        for (std::size_t k = 0; k < N; ++k)
            acc[k] = base[k] + static_cast<std::uint32_t>(round_shift(d1[k] * l1 + d2[k] * l2, 30 - step_bits));
    };

    // Which side the long edge (top -> bottom) is on: left when the middle vertex lies right of it. The
    // walkers are kept as the left and the right edge (the short one changes at the middle vertex).
    const bool long_left = (I{mid.x} - I{top.x}) * (I{bot.y} - I{top.y}) - (I{bot.x} - I{top.x}) * (I{mid.y} - I{top.y}) > 0;
    EdgeWalker<I> lw, rw;
    I y = static_cast<I>(16 * (row - oy) + 8);
    bool upper = y < mid.y;  // the short edge in use: top -> mid, then mid -> bottom
    const ScreenVertex &short_top = upper ? top : mid, &short_bottom = upper ? mid : bot;
    if (long_left) {
        lw.start(top, bot, y);
        rw.start(short_top, short_bottom, y);
    } else {
        lw.start(short_top, short_bottom, y);
        rw.start(top, bot, y);
    }

    // The value at the left edge's pixel, and its change per row for a step of qs and of qs + 1 columns.
    // Each rounded step is within 1.5 units (of 2^-14 raw) while it is below 2^29 units (the qs + 1 step
    // within 3). The walk takes the exact values again on every row that is a multiple of anchor_rows (and
    // at the triangle's first row, the middle vertex and the window's first row), so rows and columns drift
    // less than anchor_rows · 3 + 4096 · 1.5 units, below half a raw unit; and since those rows do not
    // depend on where the window starts, a frame drawn in bands of a multiple of anchor_rows equals the
    // frame drawn whole. An attribute with steeper steps (a sliver: its whole range within a pixel or two)
    // takes its exact value on every row, and its spans are at most three pixels long. Which attributes are
    // steep depends on each one's own gradient only, so an attribute's values (depth above all) do not depend
    // on which others are interpolated with it.
    std::uint32_t left[N], inc[2][N];
    bool steep_row[N] = {};
    bool any_steep = false;
    auto follow = [&](I q, I qs) {  // the left edge's column and its step (by value: the walkers stay in registers)
        exact(left, 16 * std::int64_t{q} + 8, y);
        any_steep = false;
        for (std::size_t k = 0; k < N; ++k) {
            const std::int64_t s = inv_area.scale(gy[k] + std::int64_t{qs} * gx[k], step_bits);
            steep_row[k] = steep_x[k] || s >= steep || -s >= steep;  // the qs + 1 step differs by sx
            any_steep = any_steep || steep_row[k];
            inc[0][k] = static_cast<std::uint32_t>(s);
            inc[1][k] = inc[0][k] + sx[k];
        }
    };
    follow(lw.q, lw.qs);

    // A local copy of the shading functor: what it captures by value can stay in registers across the
    // pixel stores (which, through uint8_t pointers, may alias anything reached by reference).
    Shade pixel = shade;
    std::uint16_t* zrow = Depth && depth != nullptr ? depth + (row - win.row_begin) * win.width : nullptr;
    BasicFragment<Stepped> f;  // filled before each call (l1, l2 only with the weights)
    for (;;) {
        I c0 = lw.q + ox_i;  // |x| < 2^20: fits I
        I c1 = rw.q + ox_i;
        if (c1 > win.width) c1 = static_cast<I>(win.width);
        if (c0 < c1 && c1 > 0) {
            std::uint32_t acc[N];
            if (c0 < 0) {  // clipped at the left border: the exact value at column 0
                c0 = 0;
                exact(acc, 16 * (0 - ox) + 8, std::int64_t{y});
            } else {
#pragma GCC unroll 8
                for (std::size_t k = 0; k < N; ++k) acc[k] = left[k];
            }
            I n1 = 0, n2 = 0;
            if constexpr (Weights) {
                n1 = static_cast<I>(n1_at(16 * (std::int64_t{c0} - ox) + 8, y));
                n2 = static_cast<I>(n2_at(16 * (std::int64_t{c0} - ox) + 8, y));
            }
            f.y = row;
            // The span, with the depth test or without (decided once per span, not per pixel). The steps and
            // accumulators are copied into locals whose address is never taken, so they stay in registers
            // across the pixel stores (which, through uint8_t pointers, may alias anything addressable).
            auto span = [&](auto with_depth) {
                constexpr bool test = decltype(with_depth)::value;
                std::uint32_t a[N], s[N];
#pragma GCC unroll 8
                for (std::size_t k = 0; k < N; ++k) {
                    a[k] = acc[k];
                    s[k] = sx[k];
                }
                std::uint16_t* const z = zrow;
                for (int c = static_cast<int>(c0); c < static_cast<int>(c1); ++c) {
                    const auto z16 = static_cast<std::uint16_t>(a[0] >> step_bits);  // rounding bias included
                    if (!test || z16 < z[c]) {
                        if (test) z[c] = z16;
                        f.x = c;
                        f.z = z16;
                        if constexpr (Weights) {
                            f.l1 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale(n1, 30)));
                            f.l2 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale(n2, 30)));
                        }
#pragma GCC unroll 8
                        for (std::size_t k = 1; k < N; ++k) f.value[k - 1] = a[k];
                        pixel(static_cast<const BasicFragment<Stepped>&>(f));
                    }
#pragma GCC unroll 8
                    for (std::size_t k = 0; k < N; ++k) a[k] += s[k];
                    if constexpr (Weights) {
                        n1 += static_cast<I>(n1_dx);
                        n2 += static_cast<I>(n2_dx);
                    }
                }
            };
            if (Depth && zrow != nullptr) span(std::true_type{});
            else span(std::false_type{});
        }
        if (++row >= row_end) return;
        y += 16;
        if (Depth && zrow != nullptr) zrow += win.width;
        lw.next();
        rw.next();
        if (upper && y >= mid.y) {
            upper = false;
            if (long_left) {
                rw.start(mid, bot, y);
            } else {
                lw.start(mid, bot, y);
                follow(lw.q, lw.qs);
                continue;
            }
        }
        if ((row & (anchor_rows - 1)) == 0) {  // rows >= 0: a multiple of anchor_rows (a power of two)
            exact(left, 16 * std::int64_t{lw.q} + 8, y);
        } else if (any_steep) {
            std::uint32_t e[N];
            exact(e, 16 * std::int64_t{lw.q} + 8, y);
            const std::uint32_t(&step)[N] = inc[lw.carry ? 1 : 0];
            for (std::size_t k = 0; k < N; ++k) left[k] = steep_row[k] ? e[k] : left[k] + step[k];
        } else if (lw.carry) {
#pragma GCC unroll 8
            for (std::size_t k = 0; k < N; ++k) left[k] += inc[1][k];
        } else {
#pragma GCC unroll 8
            for (std::size_t k = 0; k < N; ++k) left[k] += inc[0][k];
        }
    }
}

}  // namespace detail

// Walks the pixels of triangle v[0..2] inside the window, in either winding. For each pixel whose depth
// passes, calls shade(const BasicFragment<Stepped>&) and stores the depth. Degenerate triangles draw nothing.
//   Stepped: how many extra attributes to interpolate incrementally (values[k][0..2] at the vertices, each
//            within 0 .. 2^16): the lecture's method, stepped along the edges and the scanline; fragments
//            carry them with 14 fraction bits.
//   Weights: whether each fragment needs l1, l2 (two products per pixel); without them a pixel costs the
//            depth test and one 32-bit addition per attribute.
//   Wide:    whether triangles of 1024 pixels or more across can occur (only with clipping to the guard
//            band); without it such a triangle is not drawn.
//   Depth:   whether the depth test is compiled in (then a null `depth` still disables it at run time).
template <int Stepped, bool Weights, bool Wide = true, bool Depth = true, typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], const std::int32_t (*values)[3], const RasterWindow& win, std::uint16_t* depth,
                         Shade&& shade) {
    if ((std::int64_t{v[1].x} - v[0].x) * (std::int64_t{v[2].y} - v[0].y) == (std::int64_t{v[2].x} - v[0].x) * (std::int64_t{v[1].y} - v[0].y))
        return;  // zero area
    if (detail::fits_narrow_walk(v)) {
        detail::rasterize_in<Stepped, Weights, Depth, std::int32_t>(v, values, win, depth, shade);
    } else if constexpr (Wide) {
        detail::rasterize_in<Stepped, Weights, Depth, std::int64_t>(v, values, win, depth, shade);
    }
}

// The plain form: the whole window, depth only, with the weights for every fragment.
template <typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], int width, int height, std::uint16_t* depth, Shade&& shade) {
    rasterize<0, true>(v, nullptr, RasterWindow{width, 0, height}, depth, static_cast<Shade&&>(shade));
}

}  // namespace glint
