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
//   - Interpolation is linear in screen space, as in the lecture: each attribute is a plane over the screen,
//     stepped down a column from row to row and then along the scanline, one 32-bit addition per attribute
//     per pixel. Stepped values carry 14 fraction bits below their raw unit and half a unit added (attributes
//     within 0 .. 2^16 raw units: depth, colours in the pixel format's levels). The steps are rounded once
//     per triangle, and in the 32-bit walk every value is the one at vertex 0's pixel plus whole steps,
//     modulo 2^32: within 0.07 raw units of the exact one, so rounded to its raw unit it stays within its
//     vertices' range (no clamping per pixel). Accumulators are unsigned, so the steps wrap without
//     undefined behaviour.
//   - Weights (for attributes that are not stepped): λ1 = n1/A, λ2 = n2/A in q2_30, where n1, n2 are twice the
//     sub-triangles' areas (exact integers, stepped per pixel) and A twice the triangle's; one reciprocal per
//     triangle, two products per pixel.
//   - Depth: 16-bit, z = 0 at the near plane, 0xFFFF at the far plane; a pixel is drawn when its z is strictly
//     less than the stored one. A null depth buffer disables the test.
//   - Bands: only rows [row_begin, row_end) of the window are drawn, and the depth buffer holds those rows
//     only; a frame drawn in bands equals the frame drawn whole, bit for bit (every value is a function of
//     the pixel and the triangle, not of where the walk started).
//   - Range: the geometry stage clips to a guard band, so |x|, |y| < 2^20 and every product here fits int64.
//   - Costs per triangle: a reciprocal (one 32-bit division and two Newton steps; none when nothing is
//     interpolated, as for flat shading without a depth buffer, which steps no plane at all), up to six 32-bit
//     divisions (the edges) and two scalings per attribute (its steps); per row two edge steps (one edge
//     after the other, for up to 16 rows) and one multiply-add per attribute; per pixel the depth test and
//     one addition per stepped attribute.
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
    std::uint16_t z;             // depth; 0 when the depth test is not compiled in (no depth plane stepped)
    std::uint32_t value[static_cast<std::size_t>(Stepped > 0 ? Stepped : 1)];  // the stepped attributes, with 14 fraction bits
                                                                                // below their raw units and half a unit added:
                                                                                // rounded to a raw unit, v >> 14
};
using Fragment = BasicFragment<0>;

namespace detail {

// ceil(n / d) and floor(n / d) for d > 0, each one division (which truncates toward zero) and a correction.
template <typename I>
constexpr I ceil_div(I n, I d) {
    const I q = n / d;
    return q * d < n ? q + 1 : q;
}
template <typename I>
constexpr I floor_div(I n, I d) {
    const I q = n / d;
    return q * d > n ? q - 1 : q;
}

// 1/a for 0 < a < 2^62, as m · 2^-shift with m in (2^31, 2^32), within 2^-30: one 32-bit division and two
// Newton steps per triangle, then scale() is two 32 x 32 -> 64-bit products (UMULL on Cortex-M3).
struct Reciprocal {
    std::uint32_t m = 0;  // in [2^31, 2^32)
    int shift = 0;
    constexpr Reciprocal() = default;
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
        m = r > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(r);
        shift = 31 + b;  // 1/a ≈ m / 2^(31 + b)
    }
    // round(g · 2^bits / a) within one unit, for results below 2^62 in magnitude.
    constexpr std::int64_t scale(std::int64_t g, int bits) const {
        const std::uint64_t u = magnitude(g);
        // u·m = hi·2^32 + lo; most numerators are below 2^32, and then hi costs nothing (ARMv6-M calls a
        // library routine for each 64-bit product).
        const std::uint64_t hi = (u >> 32) != 0 ? mul_wide(static_cast<std::uint32_t>(u >> 32), m) : 0,
                            lo = mul_wide(static_cast<std::uint32_t>(u), m);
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
    // scale(sign · g, bits), the same value, where |g| < 2^31 and shift - bits is within [1, 31] (the narrow
    // walk's gradients): one 32 x 32-bit product and 32-bit shifts, where scale() cannot know that its
    // numerator's high word is zero and its shift below 32 (on Cortex-M3 about a quarter of the instructions).
    constexpr std::int64_t scale_narrow(std::int32_t g, std::int32_t sign, int bits) const {
        const int s = shift - bits;
        const std::uint64_t p = mul_wide(magnitude(g), m) + (std::uint32_t{1} << (s - 1));
        std::int64_t v;
        if constexpr (sizeof(void*) >= 8) {
            v = static_cast<std::int64_t>(p >> s);  // one instruction on a 64-bit core
        } else {  // the halves, each shifted by less than 32 (a 64-bit shift by a variable is a branchy sequence)
            const auto lo = static_cast<std::uint32_t>(p), hi = static_cast<std::uint32_t>(p >> 32);
            v = static_cast<std::int64_t>((std::uint64_t{hi >> s} << 32) | ((lo >> s) | (hi << (32 - s))));
        }
        return (g < 0) != (sign < 0) ? -v : v;
    }
};

// A sub-pixel point of the walk.
struct EdgePoint {
    std::int32_t x, y;
};

// The first pixel column whose centre is at or right of an edge, ceil(N(y) / D), on successive scanlines, exact,
// without a division per row: N(y) = (x_top - 8)·dy + (y - y_top)·dx and D = 16·dy grow by 16·dx = qs·D + rs per
// row, so the quotient steps by qs or qs + 1 and the remainder r = q·D - N stays in [0, D).
template <typename I>
struct EdgeWalker {
    I q, r, d, qs, rs;  // all set by start() (no initialisers: nothing stored before it)
    // q is offset by ox (the walk's coordinates are relative to a box; its columns are not).
    template <typename Point>  // ScreenVertex or EdgePoint
    constexpr void start(const Point& top, const Point& bottom, I y, I ox = 0) {
        const I dx = I{bottom.x} - I{top.x}, dy = I{bottom.y} - I{top.y};
        d = 16 * dy;
        const I n = (I{top.x} - 8) * dy + (y - I{top.y}) * dx;
        q = ceil_div(n, d);
        r = q * d - n;
        q += ox;
        const I inc = 16 * dx;
        qs = floor_div(inc, d);
        rs = inc - qs * d;
    }
    constexpr void next() {  // N grows by qs·D + rs: r = q·D - N drops by rs, and below 0 the quotient steps once more
        r -= rs;
        q += qs;
#if defined(__x86_64__)
        // Without a branch: whether the remainder wraps follows the edge's slope, as good as random to a
        // predictor, and a mispredicted branch costs more than three instructions.
        const I wrap = r >> (8 * sizeof(I) - 1);  // -1 or 0
        q -= wrap;
        r += d & wrap;
#else
        if (r < 0) {
            ++q;
            r += d;
        }
#endif
    }
};

// Spans are clamped to the window's columns as the edges are walked when optimising for size; else
// afterwards, only for a triangle whose box reaches past the window's sides (few do).
#if defined(__OPTIMIZE_SIZE__)
inline constexpr bool clamp_while_walking = true;
#else
inline constexpr bool clamp_while_walking = false;
#endif

// Columns where an edge crosses rows [from, to) of a chunk, as out[2i] (out: the spans' left or right column;
// clamped to [0, width] when clamp_while_walking, which leaves an empty span empty), the walker stepped past
// each row. One edge at a time: its state stays in registers.
template <typename I>
GLINT_INLINE_UNLESS_SIZE constexpr void walk_edge(EdgeWalker<I>& e, I* out, int from, int to, I width) {
    for (int i = from; i < to; ++i) {
        const I c = e.q;
        out[2 * i] = clamp_while_walking ? (c < 0 ? 0 : (c > width ? width : c)) : c;
        e.next();
    }
}

inline constexpr int step_bits = 14;
inline constexpr std::uint32_t step_round = 1u << (step_bits - 1);  // in every stepped value: a raw unit is acc >> step_bits
inline constexpr int chunk_rows = 16;  // rows whose spans rasterize_in notes at once

// What rasterize() measures of a triangle once, for rasterize_in: twice its signed area (sub-pixel units) and
// its bounding box's columns.
struct TriangleBox {
    std::int64_t area_signed = 0;
    std::int32_t minx = 0, maxx = 0, miny = 0, maxy = 0;
    bool narrow = false;  // the 32-bit walk fits: coordinates relative to the box below 2^14 (products below 2^29)
    // 1/|area_signed| (not zero).
    constexpr Reciprocal reciprocal() const { return Reciprocal(static_cast<std::uint64_t>(area_signed < 0 ? -area_signed : area_signed)); }
};
// A box with its reciprocal, formed once for several users (Phong: the attribute planes and the walk's depth).
struct BoxWithReciprocal : TriangleBox {
    Reciprocal inv;
    constexpr explicit BoxWithReciprocal(const TriangleBox& box) : TriangleBox(box), inv(box.reciprocal()) {}
};
// Wide = false: the area only of a narrow triangle (0 for a wider one, which is then not drawn).
template <bool Wide = true>
constexpr TriangleBox measure(const ScreenVertex (&v)[3]) {
    const std::int32_t minx = min3(v[0].x, v[1].x, v[2].x), maxx = max3(v[0].x, v[1].x, v[2].x);
    const std::int32_t miny = min3(v[0].y, v[1].y, v[2].y), maxy = max3(v[0].y, v[1].y, v[2].y);
    constexpr std::uint32_t lim = (1u << 14) - 32;
    // (Unsigned differences: exact for max >= min, whatever the coordinates.)
    const bool narrow = static_cast<std::uint32_t>(maxx) - static_cast<std::uint32_t>(minx) < lim &&
                        static_cast<std::uint32_t>(maxy) - static_cast<std::uint32_t>(miny) < lim;
    const std::int64_t ux = std::int64_t{v[1].x} - v[0].x, uy = std::int64_t{v[1].y} - v[0].y;
    const std::int64_t wx = std::int64_t{v[2].x} - v[0].x, wy = std::int64_t{v[2].y} - v[0].y;
    std::int64_t area = 0;
    if (narrow) {  // differences below 2^14: 32-bit products (on ARMv6-M no library call)
        area = static_cast<std::int32_t>(ux) * static_cast<std::int32_t>(wy) - static_cast<std::int32_t>(wx) * static_cast<std::int32_t>(uy);
    } else if constexpr (Wide) {
        area = ux * wy - wx * uy;
    }
    // (Every member given: a TriangleBox formed member by member was zeroed first, by a call to memset.)
    return TriangleBox{area, minx, maxx, miny, maxy, narrow};
}

// Attributes as planes over the screen, for shading that needs more precision than the stepped values carry
// (Phong's normals and positions). The plane of attribute k is base + gx·x + gy·y at pixel (x, y), with
// `frac` fraction bits below its raw unit and the rounding bias included, in modulo-2^64 arithmetic (the
// terms may be far larger than the sums they make inside the triangle); a value is read as the plane shifted
// right by shifts[k] (frac: the raw unit; less: that many fraction bits kept, for an attribute the caller has
// scaled down). Only for narrow triangles (TriangleBox::narrow: every pixel centre within 2^14 sub-pixels
// of vertex 0), which with attribute differences below 2^32 bounds each gradient's numerator below 2^47.
// Along a row the reader takes the exact values (exact()) every `anchor` columns and adds the rounded 32-bit
// step[] per pixel in between. Error: each gradient is within 2^-frac raw units per sub-pixel, so the exact
// values are within 1 raw unit before their final rounding; each step adds at most half a unit of the value
// read. Cost per triangle: a reciprocal and two scalings per attribute; every `anchor` pixels two 64 x 32-bit
// products per attribute, and per pixel a 32-bit addition per attribute. A reader of near() alone can have
// them formed for that only (the near_only constructor: fewer instructions on Cortex-M3, within a unit).
template <int N>
struct AttributePlanes {
    static constexpr int frac = 15, anchor = 16;
    static constexpr std::size_t n = static_cast<std::size_t>(N);
    // The planes are kept scaled so that every value is read as bits 16 to 47 (shifts[k] folded in): one
    // constant shift per read instead of a variable 64-bit one.
    static constexpr int read_shift = frac + 1;
    // (Every member set by the constructor: the planes past `count` zeroed there, not all of them first.)
    std::uint64_t base[n], gx[n], gy[n];
    std::int32_t step[n];
    // The values in 32 bits (modulo 2^32): exact at pixel (ox, oy), the box's first, and stepped from there by
    // `step` per column and `step_y` per row, each within half a unit: a pixel (dx, dy) from it is within
    // (|dx| + |dy| + 1) / 2 units of exact (near(); a narrow triangle is below 1024 pixels across). Formed
    // near-only (form_near): from vertex 0's pixel, each within a unit, so within |dx| + |dy| + 1.
    std::int32_t at_o[n], step_y[n];
    int ox = 0, oy = 0;

    // values[k][0..2] at the vertices; shifts[k] in [0, frac + 1] (frac + 1: read halved). Only the first
    // `count` planes are formed: the others read 0.
    [[gnu::always_inline]] constexpr AttributePlanes(const ScreenVertex (&v)[3], const TriangleBox& box, const std::int32_t (&values)[n][3], const int (&shifts)[n],
                              std::size_t count = n) {
        form_exact(v, box, values, shifts, count, box.reciprocal());
    }

    // For near() alone (Phong's runs): at_o, step and step_y from the vertices' weights, whose gradients per
    // pixel and values at the origin are formed once per triangle, each attribute's then by two 32 x 32-bit
    // products apiece; base, gx and gy are not formed, and exact() must not be read. The origin (ox, oy) is
    // the pixel whose centre is nearest vertex 0 (near() steps modulo 2^32 from any pixel). Error: with w the
    // largest of the six weights' numerators (twice the sub-triangles' areas, at most 2^19; taken as their
    // magnitudes' OR, which is at least that) and A twice the triangle's area, each weight is within
    // 2^-29 · w/A (the reciprocal's 2^-30 and the rounding to 31 bits), so where (|d1| + |d2|) · w <= 2^28 · A
    // and |d1| + |d2| < 2^31 (d: the attribute's differences from vertex 0 as read; checked per triangle)
    // each of at_o, step and step_y is within half a unit before its rounding and a unit after it, and a
    // pixel (dx, dy) from the origin within |dx| + |dy| + 1 units (test_raster measures about half). Formed
    // as by the other constructor instead where that does not hold (slivers with far-apart values), where a
    // value read is not below 2^30 in magnitude, or is read halved. Cost: 42 products of 32 x 32 bits per
    // triangle of six attributes (`tests/mcu/profile.py` on bench_phong's image: some 410 instructions on
    // Cortex-M3; more on ARMv6-M, which forms each product from 16-bit halves). Every core takes the same
    // form: each must draw the host's pixels.
    // near_only: formed so where the bounds above hold (else as by the other constructor).
    [[gnu::always_inline]] constexpr AttributePlanes(const ScreenVertex (&v)[3], const BoxWithReciprocal& box, const std::int32_t (&values)[n][3],
                                                     const int (&shifts)[n], std::size_t count, bool near_only) {
        if (!near_only || !form_near(v, box, values, shifts, count)) form_exact(v, box, values, shifts, count, box.inv);
    }

    // The near-only form (above) into at_o, step, step_y, ox and oy; false where its bounds do not hold
    // (nothing written). (A function of its own: its registers are not the triangle loop's.)
    [[gnu::noinline]] constexpr bool form_near(const ScreenVertex (&v)[3], const BoxWithReciprocal& box, const std::int32_t (&values)[n][3],
                                               const int (&shifts)[n], std::size_t count) {
        const Reciprocal& inv = box.inv;
        // The values as read (times 2^e), below 2^30 in magnitude: differences below 2^31.
        std::int32_t r[n][3];
        std::uint32_t d_most = 0;  // the largest |d1| + |d2|
        for (std::size_t a = 0; a < count; ++a) {
            const int e = frac - shifts[a];
            if (e < 0) return false;
            const std::uint32_t most = magnitude(values[a][0]) | magnitude(values[a][1]) | magnitude(values[a][2]);
            if (most >= (std::uint32_t{1} << 30) >> e) return false;
            for (int k = 0; k < 3; ++k) r[a][k] = static_cast<std::int32_t>(static_cast<std::uint32_t>(values[a][k]) << e);
            const std::uint32_t sum = magnitude(r[a][1] - r[a][0]) + magnitude(r[a][2] - r[a][0]);
            d_most = sum > d_most ? sum : d_most;
        }
        const std::int32_t sign = box.area_signed > 0 ? 1 : -1;
        const auto area = static_cast<std::uint32_t>(box.area_signed * sign);  // narrow: below 2^29
        // The edges times the area's sign (narrow: below 2^14); the origin's centre from vertex 0 (within 8).
        const std::int32_t dx10 = sign * (v[1].x - v[0].x), dy10 = sign * (v[1].y - v[0].y);
        const std::int32_t dx20 = sign * (v[2].x - v[0].x), dy20 = sign * (v[2].y - v[0].y);
        const std::int32_t px = v[0].x >> 4, py = v[0].y >> 4;
        const std::int32_t cx = px * 16 + 8 - v[0].x, cy = py * 16 + 8 - v[0].y;
        // The weights of vertices 1 and 2 times the area (below 2^19): per pixel along x, along y, at the origin.
        const std::int32_t w[3][2] = {{16 * dy20, -16 * dy10}, {-16 * dx20, 16 * dx10}, {dy20 * cx - dx20 * cy, dx10 * cy - dy10 * cx}};
        std::uint32_t w_max = 1;
        for (const auto& wk : w)
            for (const std::int32_t x : wk) w_max |= magnitude(x);  // (within twice the largest)
        // (|d1| + |d2| below 2^31 too: a value's sum of two products, below 2^62, and its rounding bias then
        // fit a signed 64-bit sum.)
        if (d_most >= 1u << 31 || std::uint64_t{d_most} * w_max > std::uint64_t{area} << 28) return false;
        // Over the area: q = round(w · m / 2^k), below 2^31; the weight is q · 2^(k - inv.shift).
        const int k = bit_length(w_max) + 1;
        std::int32_t q[3][2];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 2; ++j) {
                const auto x = static_cast<std::int32_t>(bits_from(mul_wide(magnitude(w[i][j]), inv.m) + (std::uint64_t{1} << (k - 1)), k));
                q[i][j] = w[i][j] < 0 ? -x : x;
            }
        // A value's sum of products is read from bit u on (u in [11, 58]), rounded: bits u.. of sum + half,
        // modulo 2^32 (on a 32-bit core from the high word alone where u >= 32, the common case).
        const int u = inv.shift - k;
        const auto half = static_cast<std::int64_t>(std::uint64_t{1} << (u - 1));
        auto form = [&](auto read) __attribute__((always_inline)) {
            for (std::size_t a = 0; a < n; ++a) {
                if (a >= count) {  // (not formed: zero, without the products)
                    step[a] = step_y[a] = at_o[a] = 0;
                    continue;
                }
                const std::int32_t d1 = r[a][1] - r[a][0], d2 = r[a][2] - r[a][0];
                auto at = [&](int i) { return mul_wide(d1, q[i][0]) + mul_wide(d2, q[i][1]) + half; };
                step[a] = read(at(0));
                step_y[a] = read(at(1));
                at_o[a] = static_cast<std::int32_t>(static_cast<std::uint32_t>(r[a][0]) + static_cast<std::uint32_t>(read(at(2))));
            }
        };
        if (u >= 32) {
            form([t = u - 32](std::int64_t x) { return static_cast<std::int32_t>(static_cast<std::uint64_t>(x) >> 32) >> t; });
        } else {
            form([u](std::int64_t x) { return static_cast<std::int32_t>(bits_from(static_cast<std::uint64_t>(x), u)); });
        }
        ox = px;
        oy = py;
        return true;
    }

  private:
    [[gnu::always_inline]] constexpr void form_exact(const ScreenVertex (&v)[3], const TriangleBox& box, const std::int32_t (&values)[n][3], const int (&shifts)[n],
                                                     std::size_t count, const Reciprocal& inv) {
        const std::int64_t sign = box.area_signed > 0 ? 1 : -1;
        // The edges' components times the area's sign (once, not per attribute).
        const std::int64_t dx10 = sign * (std::int64_t{v[1].x} - v[0].x), dy10 = sign * (std::int64_t{v[1].y} - v[0].y);
        const std::int64_t dx20 = sign * (std::int64_t{v[2].x} - v[0].x), dy20 = sign * (std::int64_t{v[2].y} - v[0].y);
        ox = box.minx < 0 ? 0 : box.minx >> 4;  // (pixels drawn are on the screen: right of and below it)
        oy = box.miny < 0 ? 0 : box.miny >> 4;
        const std::uint32_t sox = static_cast<std::uint32_t>(ox) << 4, soy = static_cast<std::uint32_t>(oy) << 4;  // in sub-pixels
#pragma GCC unroll 8
        for (std::size_t k = 0; k < count; ++k) {
            const std::int64_t d1 = std::int64_t{values[k][1]} - values[k][0], d2 = std::int64_t{values[k][2]} - values[k][0];
            // Per sub-pixel: the weights' gradients (twice the sub-triangle areas over twice the triangle's).
            const std::int64_t sx = inv.scale(d1 * dy20 - d2 * dy10, frac), sy = inv.scale(d2 * dx10 - d1 * dx20, frac);
            const auto ux = static_cast<std::uint64_t>(sx), uy = static_cast<std::uint64_t>(sy);
            const int shift = shifts[k];
            // At pixel (0, 0)'s centre (8, 8), from vertex 0; the bias rounds the value read.
            const std::uint32_t half = shift > 0 ? std::uint32_t{1} << (shift - 1) : 0;
            const std::uint64_t b = (static_cast<std::uint64_t>(std::int64_t{values[k][0]}) << frac) + half +
                                    ux * static_cast<std::uint64_t>(8 - std::int64_t{v[0].x}) + uy * static_cast<std::uint64_t>(8 - std::int64_t{v[0].y});
            // Modulo 2^32, as the values read: those inside the triangle are in range (bits_from: the low word
            // of the rounded shift, whatever the sign).
            step[k] = static_cast<std::int32_t>(bits_from((ux << 4) + half, shift));
            step_y[k] = static_cast<std::int32_t>(bits_from((uy << 4) + half, shift));
            // exact(ox, oy) while the plane is in registers: bits shift.. of b + ux·16·ox + uy·16·oy.
            at_o[k] = static_cast<std::int32_t>(bits_from(b + ux * sox + uy * soy, shift));
            // Scaled by 2^(read_shift - shift), modulo 2^64: bits shift.. of the sum become bits 16.. .
            const int up = read_shift - shift;
            base[k] = shift_left(b, up);
            gx[k] = shift_left(ux, 4 + up);
            gy[k] = shift_left(uy, 4 + up);
        }
#pragma GCC unroll 8
        for (std::size_t k = count; k < n; ++k) {
            base[k] = gx[k] = gy[k] = 0;
            step[k] = step_y[k] = at_o[k] = 0;
        }
    }

  public:
    // The values at pixel (x, y) from at_o and the steps (see at_o): values First to First + M - 1 (all of them by
    // default).
    template <std::size_t First = 0, std::size_t M = n>
    [[gnu::always_inline]] constexpr void near(int x, int y, std::int32_t (&out)[M]) const {
        static_assert(First + M <= n, "AttributePlanes::near: values beyond the planes");
        const auto dx = static_cast<std::uint32_t>(x - ox), dy = static_cast<std::uint32_t>(y - oy);
#pragma GCC unroll 8
        for (std::size_t k = 0; k < M; ++k)
            out[k] = static_cast<std::int32_t>(static_cast<std::uint32_t>(at_o[First + k]) + dx * static_cast<std::uint32_t>(step[First + k]) +
                                               dy * static_cast<std::uint32_t>(step_y[First + k]));
    }

    // The exact values at pixel (x, y).
    [[gnu::always_inline]] constexpr void exact(int x, int y, std::int32_t (&out)[n]) const {
#pragma GCC unroll 8
        for (std::size_t k = 0; k < n; ++k)
            out[k] = static_cast<std::int32_t>(static_cast<std::uint32_t>((base[k] + gy[k] * static_cast<std::uint32_t>(y) + gx[k] * static_cast<std::uint32_t>(x)) >> read_shift));
    }
};

// One span: pixels [c0, c1) of a row, from the values `start` (accumulators of raw units with 14 fraction
// bits) stepping by `step` per pixel; the accumulators and steps are locals whose address is never taken,
// so they stay in registers across the pixel stores (which, through uint8_t pointers, may alias anything
// addressable).
// The planes a walk steps: depth first when compiled in (Depth), then the Stepped attributes; arrays of them
// have at least one element.
template <int Stepped, bool Depth>
inline constexpr std::size_t plane_count = static_cast<std::size_t>(Stepped) + (Depth ? 1 : 0);
template <int Stepped, bool Depth>
inline constexpr std::size_t plane_array = plane_count<Stepped, Depth> > 0 ? plane_count<Stepped, Depth> : 1;
template <int Stepped, bool Depth, bool Weights, bool Test, typename I, typename Shade>
[[gnu::always_inline]] constexpr void draw_span(const std::uint32_t (&start)[plane_array<Stepped, Depth>],
                                                const std::uint32_t (&step)[plane_array<Stepped, Depth>], int row, int c0,
                                                int c1, std::uint16_t* z, I n1, I n2, I n1_dx, I n2_dx, const Reciprocal& inv_area,
                                                Shade& shade) {
    static_assert(Depth || !Test, "draw_span: the depth test needs the depth plane");
    constexpr std::size_t N = plane_count<Stepped, Depth>, D = Depth ? 1 : 0;
    if constexpr (!Weights && requires { shade.template span<Test>(row, c0, c1, z, start, step); }) {
        if (shade.template span<Test>(row, c0, c1, Test ? z + c0 : z, start, step)) return;  // walked by the shading stage (see rasterize())
    }
    Shade pixel = shade;  // what it captures by value stays in registers across the pixel stores
    std::uint32_t a[plane_array<Stepped, Depth>], st[plane_array<Stepped, Depth>];
#pragma GCC unroll 8
    for (std::size_t k = 0; k < N; ++k) {
        a[k] = start[k];
        st[k] = step[k];
    }
    BasicFragment<Stepped> f;
    f.y = row;
    for (int c = c0; c < c1; ++c) {
        const auto z16 = static_cast<std::uint16_t>(Depth ? a[0] >> step_bits : 0);  // rounding bias included
        if (!Test || z16 < z[c]) {
            if (Test) z[c] = z16;
            f.x = c;
            f.z = z16;
            if constexpr (Weights) {
                // Exact at every pixel: where interpolated normals cancel (nearly opposite vertex normals) they
                // cancel exactly, as stepped weights would not.
                if constexpr (std::is_same_v<I, std::int32_t>) {  // the narrow walk: n1, n2 and the area below 2^28
                    f.l1 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale_narrow(n1, 1, 30)));
                    f.l2 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale_narrow(n2, 1, 30)));
                } else {
                    f.l1 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale(n1, 30)));
                    f.l2 = q2_30::from_raw(static_cast<std::int32_t>(inv_area.scale(n2, 30)));
                }
            }
#pragma GCC unroll 8
            for (std::size_t k = D; k < N; ++k) f.value[k - D] = a[k];
            pixel(static_cast<const BasicFragment<Stepped>&>(f));
        }
#pragma GCC unroll 8
        for (std::size_t k = 0; k < N; ++k) a[k] += st[k];
        if constexpr (Weights) {
            n1 += n1_dx;
            n2 += n2_dx;
        }
    }
}

// Box: TriangleBox, or BoxWithReciprocal (its reciprocal not formed again).
template <int Stepped, bool Weights, bool Depth, typename I, typename Box, typename Shade>
constexpr void rasterize_in(const ScreenVertex (&v)[3], const Box& box, const std::int32_t (*values)[3], const RasterWindow& win,
                            std::uint16_t* depth, Shade& shade) {
    const std::int64_t sign = box.area_signed > 0 ? 1 : -1;

    // Rows whose centre y satisfies top.y <= y < bot.y, inside the window.
    // ceil((y - 8) / 16) by an arithmetic shift (|y| < 2^21: no overflow, and >> floors negative values too).
    std::int32_t first = (box.miny + 7) >> 4;
    std::int32_t last = (box.maxy + 7) >> 4;
    if (first < win.row_begin) first = win.row_begin;
    if (last > win.row_end) last = win.row_end;
    if (first >= last) return;
    int row = first;  // within the window from here on
    const int row_end = last;

    // The walk is relative to the pixel at the bounding box's top-left corner (ox, oy): small numbers.
    const std::int32_t ox = box.minx >> 4, oy = box.miny >> 4;  // floor: whole pixels, so pixel centres stay at 8 mod 16
    // (Points, not ScreenVertex: no default member initialisers, so not zeroed before the loop fills them.)
    EdgePoint r[3];
    // (In I: the narrow walk's differences are below 2^14, the wide walk's are formed in 64 bits.)
    auto rel = [](std::int32_t c, std::int32_t o) { return static_cast<std::int32_t>(static_cast<I>(c) - 16 * static_cast<I>(o)); };
    for (int k = 0; k < 3; ++k) r[k] = {rel(v[k].x, ox), rel(v[k].y, oy)};
    // Sorted by y (stable on ties, which only decides which horizontal edge is skipped).
    const EdgePoint *pt = &r[0], *pm = &r[1], *pb = &r[2];
    if (pm->y < pt->y) { const EdgePoint* t = pt; pt = pm; pm = t; }
    if (pb->y < pm->y) { const EdgePoint* t = pm; pm = pb; pb = t; }
    if (pm->y < pt->y) { const EdgePoint* t = pt; pt = pm; pm = t; }
    const EdgePoint &top = *pt, &mid = *pm, &bot = *pb;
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
    // Depth (when compiled in) and the stepped attributes as planes over the screen: the change per pixel to
    // the right (sx) and per row down (sy), rounded once per triangle, with 14 fraction bits below the raw
    // unit (and half a unit added: a raw unit is acc >> 14), modulo 2^32. The narrow walk takes every value
    // from one value per plane, at vertex 0's pixel (cv, rv), by those steps: the value at pixel (c, r) is
    // at_v + (c - cv)·sx + (r - rv)·sy modulo 2^32, however the walk gets there (so a frame drawn in bands
    // of any height equals the frame drawn whole, bit for bit). Its error: the steps share the reciprocal's
    // relative error (below 2^-30), which therefore scales the value's distance from a0 (below 2^30 units
    // inside the triangle: 1 unit), and each step adds its rounding (0.5 units, and 2^-12 from the first
    // rounding); at_v is within one unit; so across the box (up to 1024 columns and rows) a value is within
    // 2 + 1024 units (of 2^-14 raw) of the exact one, below 0.07 raw units: rounded to its raw unit it stays
    // within its vertices' range (no clamping per pixel), even where the modulo-2^32 steps wrap (a sliver's
    // steep depth). The wide walk (guard-band triangles, rare, far larger) takes the exact values at every
    // span's start instead, from the differences d1, d2 with one rounding. Without any plane (flat shading
    // without a depth buffer), no reciprocal either.
    constexpr std::size_t N = plane_count<Stepped, Depth>, D = Depth ? 1 : 0, M = plane_array<Stepped, Depth>;
    constexpr bool narrow = std::is_same_v<I, std::int32_t>;
    constexpr int plane_bits = 30;
    Reciprocal inv_area;
    if constexpr (std::is_same_v<Box, BoxWithReciprocal>) inv_area = box.inv;
    else if constexpr (N > 0 || Weights) inv_area = box.reciprocal();
    // Vertex 0's pixel, and its centre's offset from the vertex (sub-pixels, -7 .. 8); r[0] >= 0 in the box.
    const std::int32_t cv = r[0].x >> 4, rv = r[0].y >> 4;
    const std::int32_t fx = 8 - (r[0].x & 15), fy = 8 - (r[0].y & 15);
    // Filled by the loop below for k < N, the only ones read (not zeroed first: on ARMv6-M each array would
    // cost a call to memset per triangle).
    std::uint32_t sx[M], sy[M];
    std::uint32_t at_v[M];  // narrow: the values at vertex 0's pixel
    struct Differences {    // the wide walk's: each plane's differences d1, d2 and its value at vertex 0, a0
        std::int32_t d1[M], d2[M];
        std::uint32_t base[M];
    };
    [[maybe_unused]] std::conditional_t<narrow, char, Differences> wide;
#pragma GCC unroll 8
    for (std::size_t k = 0; k < N; ++k) {
        const std::int32_t a0 = k < D ? v[0].z : values[k - D][0];
        const std::int32_t e1 = (k < D ? v[1].z : values[k - D][1]) - a0, e2 = (k < D ? v[2].z : values[k - D][2]) - a0;
        std::int64_t gx, gy;
        if constexpr (narrow) {
            // Per sub-pixel, 2^-30 raw units: |e| <= 2^16 and |dx|, |dy| < 2^14, so the numerators are below
            // 2^31 (and the gradients below 2^61 even for a triangle of area 1); the area is below 2^28, so
            // the reciprocal's shift less plane_bits is within [2, 29]: scale_narrow's range. Then per pixel
            // (16 sub-pixels), 2^-14 raw units.
            const auto s32 = static_cast<std::int32_t>(sign);
            gx = round_shift(inv_area.scale_narrow(e1 * static_cast<std::int32_t>(dy20) - e2 * static_cast<std::int32_t>(dy10), s32, plane_bits),
                             plane_bits - step_bits - 4);
            gy = round_shift(inv_area.scale_narrow(e2 * static_cast<std::int32_t>(dx10) - e1 * static_cast<std::int32_t>(dx20), s32, plane_bits),
                             plane_bits - step_bits - 4);
            // a0 + round((fx·gx + fy·gy) / 16), modulo 2^32, in 32-bit products: g = 16·(g >> 4) + (g & 15).
            const std::int32_t part = fx * static_cast<std::int32_t>(gx & 15) + fy * static_cast<std::int32_t>(gy & 15) + 8;
            at_v[k] = (static_cast<std::uint32_t>(a0) << step_bits) + step_round +
                      static_cast<std::uint32_t>(fx) * static_cast<std::uint32_t>(static_cast<std::uint64_t>(gx >> 4)) +
                      static_cast<std::uint32_t>(fy) * static_cast<std::uint32_t>(static_cast<std::uint64_t>(gy >> 4)) +
                      static_cast<std::uint32_t>(part >> 4);
        } else {
            wide.d1[k] = e1;
            wide.d2[k] = e2;
            wide.base[k] = (static_cast<std::uint32_t>(a0) << step_bits) + step_round;
            // |n_dx|, |n_dy| < 2^25: 32-bit operands.
            auto grad = [&](std::int64_t n1_d, std::int64_t n2_d) {
                return inv_area.scale(mul_wide(e1, static_cast<std::int32_t>(n1_d)) + mul_wide(e2, static_cast<std::int32_t>(n2_d)), step_bits);
            };
            gx = grad(n1_dx, n2_dx);
            gy = grad(n1_dy, n2_dy);
        }
        sx[k] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(gx));  // modulo 2^32: the accumulators wrap, the values they reach do not
        sy[k] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(gy));
    }
    // The wide walk's exact value at a point (relative sub-pixel coordinates): a0 + (d1·n1 + d2·n2) / A with
    // one rounding. (Generic, so that the narrow walk, which never calls it, does not instantiate it.)
    auto exact = [&](const auto& w, std::uint32_t (&acc)[M], std::int64_t px, std::int64_t py) {
        const std::int64_t n1 = n1_at(px, py), n2 = n2_at(px, py);
#pragma GCC unroll 8
        for (std::size_t k = 0; k < N; ++k) acc[k] = w.base[k] + static_cast<std::uint32_t>(inv_area.scale(w.d1[k] * n1 + w.d2[k] * n2, step_bits));
    };

    // Which side the long edge (top -> bottom) is on: left when the middle vertex lies right of it. The
    // walkers are kept as the left and the right edge (the short one changes at the middle vertex).
    const bool long_left = (I{mid.x} - I{top.x}) * (I{bot.y} - I{top.y}) - (I{bot.x} - I{top.x}) * (I{mid.y} - I{top.y}) > 0;
    EdgeWalker<I> lw, rw;
    I y = static_cast<I>(16 * (row - oy) + 8);
    bool upper = y < mid.y;  // the short edge in use: top -> mid, then mid -> bottom
    const EdgePoint &short_top = upper ? top : mid, &short_bottom = upper ? mid : bot;
    EdgeWalker<I>&long_edge = long_left ? lw : rw, &short_edge = long_left ? rw : lw;
    long_edge.start(top, bot, y, ox_i);
    short_edge.start(short_top, short_bottom, y, ox_i);
    if constexpr (N == 0 && !Weights) {
        // Nothing interpolated (flat shading without a depth buffer): the chunks below exist for the planes'
        // exact values, so here simply one row after the other, both edges stepped per row. Same spans.
        for (; row < row_end; ++row) {
            if (upper && y >= mid.y) {
                short_edge.start(mid, bot, y, ox_i);
                upper = false;
            }
            const I c0 = lw.q < 0 ? 0 : lw.q, c1 = rw.q > static_cast<I>(win.width) ? static_cast<I>(win.width) : rw.q;
            if (c0 < c1) {
                const std::uint32_t none[1] = {0};
                draw_span<Stepped, Depth, Weights, false>(none, none, row, static_cast<int>(c0), static_cast<int>(c1), nullptr, I{0}, I{0}, I{0}, I{0},
                                                          inv_area, shade);
            }
            lw.next();
            rw.next();
            y = static_cast<I>(y + 16);
        }
        return;
    }

    // The values along a column o: the window's column 0 where the box starts left of it (clamped to the
    // box), else the box's first column. A span starts from the value at o plus (c0 - o)·sx, and the value at
    // o steps by sy from row to row (see above: every value is at_v plus whole steps, modulo 2^32).
    const std::int64_t box_w = (box.maxx >> 4) - ox + 1;  // pixels
    const std::int64_t o_rel = ox >= 0 ? 0 : (-ox < box_w ? -ox : box_w);
    const std::uint32_t o_col = static_cast<std::uint32_t>(o_rel);
    std::uint32_t at_o[M];  // narrow: the values at column o of the chunk's first row
    if constexpr (narrow) {
        const auto dc = static_cast<std::uint32_t>(o_rel - cv), dr = static_cast<std::uint32_t>(row - oy - rv);
#pragma GCC unroll 8
        for (std::size_t k = 0; k < N; ++k) at_o[k] = at_v[k] + dc * sx[k] + dr * sy[k];
    }

    const bool test_depth = Depth && depth != nullptr;
    // Edges cross the rows within the box: only a box reaching past the window's sides needs its spans
    // clamped to it.
    const bool clamp_columns = box.minx < 0 || box.maxx > 16 * std::int64_t{win.width};
    // The rows go in chunks of up to chunk_rows: first the edges are walked for the chunk's rows (their
    // spans noted), one edge after the other, then the spans are drawn. Each part keeps its own state in
    // registers, which one loop doing all could not.
    for (;;) {
        I spans[chunk_rows][2];
        const int chunk_row = row;
        const I chunk_y = y;
        const int n = row_end - row < chunk_rows ? row_end - row : chunk_rows;
        // The short edge changes to mid -> bottom on the first row at or below the middle vertex (only where
        // there is such a row to draw: then bottom lies below it): its first m rows are before that.
        int m = n;
        bool change = false;
        I y_change = 0;
        if (upper) {
            const I before = (mid.y - chunk_y + 15) >> 4;  // chunk_y < mid.y
            m = before < n ? static_cast<int>(before) : n;
            y_change = static_cast<I>(chunk_y + 16 * m);
            change = before <= n && chunk_row + m < row_end;  // (then y_change >= mid.y)
        }
        I* const long_out = &spans[0][long_left ? 0 : 1];
        I* const short_out = &spans[0][long_left ? 1 : 0];
        const I width = static_cast<I>(win.width);
        walk_edge(long_edge, long_out, 0, n, width);
        walk_edge(short_edge, short_out, 0, m, width);
        if (change) {
            short_edge.start(mid, bot, y_change, ox_i);
            upper = false;
        }
        walk_edge(short_edge, short_out, m, n, width);
        if (!clamp_while_walking && clamp_columns) {
            for (int i = 0; i < n; ++i) {
                if (spans[i][0] < 0) spans[i][0] = 0;
                if (spans[i][1] > width) spans[i][1] = width;
            }
        }
        row += n;
        y = static_cast<I>(y + 16 * n);
        // The spans' starting values, all at once: a loop with little else live.
        std::uint32_t start[chunk_rows][M];
        if constexpr (N == 0) {
            // nothing to start from
        } else if constexpr (!narrow) {
            for (int i = 0; i < n; ++i)
                if (spans[i][0] < spans[i][1]) exact(wide, start[i], 16 * (std::int64_t{spans[i][0]} - ox) + 8, std::int64_t{chunk_y} + 16 * i);
        } else {
            if constexpr (Depth && !Weights && requires { shade.rows(0, 0, spans, at_o, sx, sy, std::uint32_t{0}, depth, 0); }) {
                // The whole chunk walked by the shading stage (see rasterize()).
                if (test_depth && shade.rows(chunk_row, n, spans, at_o, sx, sy, static_cast<std::uint32_t>(ox_i) + o_col,
                                             depth + (chunk_row - win.row_begin) * win.width, win.width)) {
                    if (row >= row_end) return;
#pragma GCC unroll 8
                    for (std::size_t k = 0; k < N; ++k) at_o[k] += static_cast<std::uint32_t>(n) * sy[k];
                    continue;
                }
            }
            for (int i = 0; i < n; ++i) {
                const std::uint32_t dc = static_cast<std::uint32_t>(spans[i][0] - ox_i) - o_col;  // >= 0 (where drawn)
#pragma GCC unroll 8
                for (std::size_t k = 0; k < N; ++k) {
                    start[i][k] = at_o[k] + dc * sx[k];
                    at_o[k] += sy[k];
                }
            }
        }
        for (int i = 0; i < n; ++i) {
            const I c0 = spans[i][0], c1 = spans[i][1];
            if (c0 >= c1) continue;
            const int y_px = chunk_row + i;
            I n1 = 0, n2 = 0;  // twice the sub-triangle areas at the span's first pixel
            if constexpr (Weights) {
                n1 = static_cast<I>(n1_at(16 * (std::int64_t{c0} - ox) + 8, std::int64_t{chunk_y} + 16 * i));
                n2 = static_cast<I>(n2_at(16 * (std::int64_t{c0} - ox) + 8, std::int64_t{chunk_y} + 16 * i));
            }
            if (test_depth)
                draw_span<Stepped, Depth, Weights, Depth>(start[i], sx, y_px, static_cast<int>(c0), static_cast<int>(c1), depth + (y_px - win.row_begin) * win.width,
                                                  n1, n2, static_cast<I>(n1_dx), static_cast<I>(n2_dx), inv_area, shade);
            else
                draw_span<Stepped, Depth, Weights, false>(start[i], sx, y_px, static_cast<int>(c0), static_cast<int>(c1), nullptr, n1, n2,
                                                   static_cast<I>(n1_dx), static_cast<I>(n2_dx), inv_area, shade);
        }
        if (row >= row_end) return;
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
//   Depth:   whether the depth test is compiled in (then a null `depth` still disables it at run time);
//            without it no depth plane is stepped and fragments carry z = 0.
// Without weights, shade may walk a span itself: shade.span<Test>(row, c0, c1, z, start, step) for pixels
// [c0, c1) of the row, z the depth of pixel c0 when Test, start and step the planes' values at c0 and per
// pixel (depth first when compiled in), drawing a pixel when its depth passes, as above; it returns whether
// it did (false: the span is walked here, a fragment at a time). With the depth test on, shade may walk up to
// chunk_rows rows at once instead: shade.rows(row, n, spans, at, sx, sy, col, z, z_stride) for rows [row,
// row + n), spans[i] = {c0, c1} (clamped to the window; empty when c0 >= c1), at the planes' values at column
// col of the first row, sx and sy their steps per column and per row (the span of row i starts from
// at + i·sy + (c0 - col)·sx, modulo 2^32), z the depth of the first row's column 0 (z_stride per row); it
// returns whether it did.
template <int Stepped, bool Weights, bool Wide = true, bool Depth = true, typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], const std::int32_t (*values)[3], const RasterWindow& win, std::uint16_t* depth,
                         Shade&& shade) {
    const detail::TriangleBox box = detail::measure<Wide>(v);
    // Zero area draws nothing. (Nothing interpolated, as for flat shading without a depth buffer, the walk
    // finds that out itself: the edges of three points on a line cross each row at the same column.)
    if ((Stepped > 0 || Weights || Depth) && box.area_signed == 0) return;
    if (box.narrow) {
        detail::rasterize_in<Stepped, Weights, Depth, std::int32_t>(v, box, values, win, depth, shade);
    } else if constexpr (Wide) {
        detail::rasterize_in<Stepped, Weights, Depth, std::int64_t>(v, box, values, win, depth, shade);
    }
}

// The plain form: the whole window, depth only, with the weights for every fragment.
template <typename Shade>
constexpr void rasterize(const ScreenVertex (&v)[3], int width, int height, std::uint16_t* depth, Shade&& shade) {
    rasterize<0, true>(v, nullptr, RasterWindow{width, 0, height}, depth, static_cast<Shade&&>(shade));
}

}  // namespace glint
