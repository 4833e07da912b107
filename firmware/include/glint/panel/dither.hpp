// glint/panel/dither.hpp — from Grey8 shading to 1-bit pixels for monochrome panels (SSD1306), so the
// shading survives as a density of lit pixels.
//
// Conventions
//   - In: rows of Grey8 levels, 0..255, one byte per pixel (the renderer's Grey8 frame or band). Out: the
//     same bytes, rewritten in place, 0 or 1 (1 = lit): a Mono1 frame. The SSD1306 driver packs 8 such rows
//     into page bytes; a one-byte pixel lets the renderer and the ditherer address pixels without shifts.
//   - Rows are whole frame rows (x from 0) and carry their absolute frame row y, so a frame dithered as
//     bands of rows equals the frame dithered whole, in every mode.
//   - threshold: lit iff level >= 128. Exact only at 0 and 255; the shading is lost.
//   - bayer: the standard 8x8 ordered-dither index matrix, tiled from the frame origin; a pixel is lit iff
//     its index < round(64 L / 255) = floor((64 L + 127) / 255), i.e. iff L >= ceil((255 index + 128) / 64)
//     (a 64-byte threshold table). A flat field of level L lights exactly round(64 L / 255) of the 64 cells
//     of every 8x8 tile: 0 none, 255 (and 254) all; its mean, lit share x 255, is within 255/128 = 1.99
//     levels of L. The pattern is fixed in the glass: it does not crawl when the picture moves.
//   - diffusion: Floyd-Steinberg, 7/16 to the next pixel in scan order, 3/16, 5/16, 1/16 to the row below
//     (behind, under, ahead), serpentine: even frame rows left to right, odd rows right to left. The value
//     a pixel is judged by, its level plus the errors it received, is kept in 1/16 level: lit iff it is
//     >= 127.5 levels. Its error (value - 0 or 255) is split into shares of 7, 3 and 5/16 rounded to 1/16
//     level, the 1/16 share takes the rest: the shares sum to the error exactly. The 7/16 and 1/16 of a
//     row's last pixel, which would leave the side, go to the pixel below it (the next row's first, which
//     receives no 7/16); the 3/16 of a row's first pixel leaves the frame (the pad behind it holds it until
//     the row after next writes there again). Nothing else is lost and nothing drifts: 16 x (sum of levels)
//     = 16 x 255 x (lit pixels) + (sum of the error row after the last row) + (the first pixels' 3/16),
//     exactly. A frame's mean is off by those two, at most ((w - 1) 1150 + 1787 + 383 h) / 16 / (w h)
//     levels (1.31 for 128x64, 1.51 for 64x64); measured over flat fields at most 1.12 (64x64, level 239);
//     levels 1 and 254 are off by 1: their 64 rows never gather the 127.5 levels that flip a first pixel.
//     Pixels of level 0 and 255 are exact and pass no error on (what reaches them is dropped, the one
//     exception to the sum): a black background gets no speckles beside a shaded object, a white area no
//     holes.
//     Bounds, in 1/16 level: an error is within 2040 (127.5 levels), a 7/16 share within 893, a stored
//     next-row entry (the 1, 5 and 3/16 of three errors, rounding included) within 1150, the one under a
//     row's last pixel within 1787 (it is the next row's first pixel, which takes no 7/16), the value within
//     [-2027, 6107]. The value is clamped to [-2048, 6128] ([-128, 383] levels) all the same: the clamp never
//     acts on state this code wrote, but an error row holding anything (any int16) stays harmless, and the
//     bounds hold again after two rows. int16 state and int32 arithmetic (products below 2^15) cannot
//     overflow, whatever the input. The next row's errors live in a caller-supplied int16 array of width + 2
//     (a pad either side, so the edge pixels need no branch): bands handed over in frame order carry the
//     error across band boundaries.
//   - Costs per pixel: threshold a compare and a store (6 Thumb instructions on Cortex-M0+, gcc -Os);
//     bayer a table load, a compare and a store (16; 64 bytes of rodata); diffusion about 20 integer
//     operations, a load and a store of the error row, the clamp, three small products, four shares (about
//     50 instructions), and 2 (width + 2) bytes of caller state (260 for 128 columns). No heap, no float, no
//     division, no libc.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/color.hpp"
#include "glint/fixed.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel {

// A 1-bit frame, one byte per pixel: 0 dark, 1 lit. store() thresholds a colour's Grey8 level at 128 (the
// threshold mode's rule, without dithering); load() gives 0 or full scale.
struct Mono1 {
    static constexpr int bytes = 1;
    static constexpr const char* name = "mono1";
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) {
        std::uint8_t level = 0;
        Grey8::store(&level, c);
        p[0] = level >= 128 ? 1 : 0;
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        const u1_15 v = u1_15::from_raw(p[0] != 0 ? std::uint16_t{32768} : std::uint16_t{0});
        return {v, v, v};
    }
};

enum class Dither : std::uint8_t { threshold, bayer, diffusion };

// The standard 8x8 Bayer index matrix, [y][x]: M(2n) = [[4 M(n), 4 M(n) + 2], [4 M(n) + 3, 4 M(n) + 1]]
// from M(1) = [0]. Each 2x2, 4x4 and 8x8 prefix of the ranks is spread as evenly as it can be.
inline constexpr std::uint8_t bayer8x8[64] = {
    0,  32, 8,  40, 2,  34, 10, 42,  //
    48, 16, 56, 24, 50, 18, 58, 26,  //
    12, 44, 4,  36, 14, 46, 6,  38,  //
    60, 28, 52, 20, 62, 30, 54, 22,  //
    3,  35, 11, 43, 1,  33, 9,  41,  //
    51, 19, 59, 27, 49, 17, 57, 25,  //
    15, 47, 7,  39, 13, 45, 5,  37,  //
    63, 31, 55, 23, 61, 29, 53, 21,  //
};

// Entries of the caller's error row for a frame `width` pixels wide.
constexpr int error_row_size(int width) { return width + 2; }

namespace detail {
// The least level that lights a cell of index i: ceil((255 i + 128) / 64), 2..254 (see the conventions).
struct BayerThresholds {
    std::uint8_t level[64] = {};
    constexpr BayerThresholds() {
        for (int i = 0; i < 64; ++i) level[i] = static_cast<std::uint8_t>((255 * bayer8x8[i] + 128 + 63) / 64);
    }
};
inline constexpr BayerThresholds bayer_thresholds{};

// Diffusion's bounds, in 1/16 level (see the conventions).
inline constexpr std::int32_t value_min = -16 * 128;
inline constexpr std::int32_t value_max = 16 * (255 + 128);
inline constexpr std::int32_t lit_from = 16 * 255 / 2;  // 127.5 levels
}  // namespace detail

// Dithers rows in place. error_row: error_row_size(width) entries, needed for diffusion only (may be null
// otherwise: diffusion without one dithers as bayer); it belongs to this ditherer while a frame is being
// dithered. Diffusion's rows must come in frame order, 0, 1, 2, ..., after begin_frame() (the constructor
// calls it for the first frame); threshold and bayer take rows in any order.
class Ditherer {
public:
    constexpr Ditherer(Dither mode, std::int16_t* error_row, int width) : mode_{mode}, error_{error_row}, width_{width} {
        begin_frame();
    }

    // Forgets the errors carried from the previous frame's last row.
    constexpr void begin_frame() {
        if (error_ == nullptr) return;
        for (int i = 0; i < error_row_size(width_); ++i) error_[i] = 0;
    }

    // One frame row: `width` Grey8 levels, frame row y, become 0/1.
    constexpr void row(std::uint8_t* pixels, int y) {
        switch (mode_) {
            case Dither::threshold:
                for (int x = 0, w = width_; x < w; ++x) pixels[x] = pixels[x] >= 128 ? 1 : 0;
                break;
            case Dither::diffusion:
                if (error_ != nullptr) {
                    diffuse(pixels, y);
                    break;
                }
                [[fallthrough]];  // no error row: ordered dither rather than a write through null
            case Dither::bayer: {
                const std::uint8_t* t = detail::bayer_thresholds.level + 8 * (y & 7);
                for (int x = 0, w = width_; x < w; ++x) pixels[x] = pixels[x] >= t[x & 7] ? 1 : 0;
                break;
            }
        }
    }

    // Rows [first_row, first_row + rows) of the frame, `stride` bytes apart.
    constexpr void band(std::uint8_t* pixels, int stride, int first_row, int rows) {
        for (int r = 0; r < rows; ++r) row(pixels + r * stride, first_row + r);
    }
    // A Grey8 band (or frame: first_row 0) of this ditherer's width, returned as the Mono1 frame it becomes.
    constexpr FrameView<Mono1> band(const FrameView<Grey8>& v, int first_row) {
        band(v.pixels, v.stride, first_row, v.height);
        return {v.pixels, v.width, v.height, v.stride};
    }

    constexpr Dither mode() const { return mode_; }
    constexpr int width() const { return width_; }

private:
    // Before a pixel (column x, scan step s = +1 or -1): e[x] holds what the row above passed down to it,
    // `carry` the 7/16 of the pixel before; the next row's column x - s awaits x's 3/16 in `behind`, column x
    // has the 1/16 of x - s in `under`. A column's next-row entry is written once the row above is done with
    // it. Pointers rather than indices, and each share folded in as soon as it is known: Cortex-M0+ has
    // eight low registers.
    constexpr void diffuse(std::uint8_t* pixels, int y) {
        const int width = width_;  // a local: the byte stores below may alias *this, members would be reloaded
        if (width <= 0) return;
        const int s = (y & 1) == 0 ? 1 : -1;
        const int x0 = s > 0 ? 0 : width - 1;
        std::uint8_t* p = pixels + x0;
        std::int16_t* e = error_ + 1 + x0;  // column x's entry; error_[0] and error_[width + 1]: the pads
        std::int32_t carry = 0, behind = 0, under = 0;
        for (int n = width;; p += s, e += s) {  // p and e never step outside the row
            const std::int32_t level = *p;
            std::int32_t err = 0;
            if (level == 0 || level == 255) {
                *p = level != 0 ? 1 : 0;
            } else {
                std::int32_t v = 16 * level + *e + carry;
                v = v < detail::value_min ? detail::value_min : v > detail::value_max ? detail::value_max : v;
                const bool lit = v >= detail::lit_from;
                *p = lit ? 1 : 0;
                err = lit ? v - 16 * 255 : v;
            }
            const std::int32_t behind3 = (3 * err + 8) >> 4;
            e[-s] = static_cast<std::int16_t>(behind + behind3);
            const std::int32_t under5 = (5 * err + 8) >> 4;
            behind = under + under5;
            carry = (7 * err + 8) >> 4;
            under = err - behind3 - under5 - carry;  // the 1/16 share, and the rounding of the other three
            if (--n == 0) break;
        }
        // The last pixel's 7/16 and 1/16 would leave the side: they go to the pixel below it, the next row's
        // first one, which no pixel before it feeds (it takes 14/16 then; more would break the bounds).
        *e = static_cast<std::int16_t>(behind + under + carry);
    }

    Dither mode_;
    std::int16_t* error_;
    int width_;
};

}  // namespace glint::panel
