// 1-bit dithering (glint/panel/dither.hpp): grey kept as a density of lit pixels, bands equal to the whole
// frame, the extremes exact, no overflow on any input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "glint/panel/dither.hpp"
#include "support/report.hpp"

using namespace glint;
using glint::panel::Dither;
using glint::panel::Ditherer;

namespace {

constexpr Dither all_modes[] = {Dither::threshold, Dither::bayer, Dither::diffusion};
const char* name(Dither m) { return m == Dither::threshold ? "threshold" : m == Dither::bayer ? "bayer" : "diffusion"; }

using Pixels = std::vector<std::uint8_t>;

// The recursive construction M(2n) = [[4M, 4M+2], [4M+3, 4M+1]], at compile time.
constexpr int bayer_rank(int x, int y, int n) {
    if (n == 1) return 0;
    const int h = n / 2;
    constexpr int corner[2][2] = {{0, 2}, {3, 1}};  // [y][x]
    return 4 * bayer_rank(x % h, y % h, h) + corner[y / h][x / h];
}
constexpr bool table_is_recursive_bayer() {
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            if (panel::bayer8x8[8 * y + x] != bayer_rank(x, y, 8)) return false;
    return true;
}
static_assert(table_is_recursive_bayer());
// Least lighting levels: index 0 (at 0,0) from 2, index 32 (at 1,0) from 130, index 63 (at 0,7) from 254.
static_assert(panel::detail::bayer_thresholds.level[0] == 2 && panel::detail::bayer_thresholds.level[1] == 130 &&
              panel::detail::bayer_thresholds.level[56] == 254);
static_assert(panel::error_row_size(128) == 130);

// Dithering is constexpr: a row of mid grey, diffused at compile time, alternates.
constexpr bool diffuses_at_compile_time() {
    std::int16_t err[panel::error_row_size(8)] = {};
    std::uint8_t row[8] = {128, 128, 128, 128, 128, 128, 128, 128};
    Ditherer d{Dither::diffusion, err, 8};
    d.row(row, 0);
    return row[0] == 1 && row[1] == 0 && row[2] == 1 && row[3] == 0;
}
static_assert(diffuses_at_compile_time());

// A whole small frame in every mode at compile time, where any out-of-bounds access or overflow would be an
// error: both scan directions, the pads, the fold at the row ends, extremes and near-extremes.
constexpr bool whole_frame_at_compile_time(Dither mode, int w) {
    std::int16_t err[panel::error_row_size(7)] = {};
    std::uint8_t frame[4 * 7] = {1,   254, 128, 0,   255, 3,   250,  //
                                 254, 1,   254, 1,   254, 1,   254,  //
                                 200, 100, 50,  25,  12,  6,   3,    //
                                 127, 128, 127, 128, 127, 128, 127};
    Ditherer d{mode, mode == Dither::diffusion ? err : nullptr, w};
    d.band(frame, 7, 0, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < w; ++x)
            if (frame[7 * y + x] > 1) return false;
    return frame[3] == 0 && frame[4] == 1;
}
static_assert(whole_frame_at_compile_time(Dither::threshold, 7) && whole_frame_at_compile_time(Dither::bayer, 7));
static_assert(whole_frame_at_compile_time(Dither::diffusion, 7) && whole_frame_at_compile_time(Dither::diffusion, 5));

// Dithers a w x h Grey8 image, whole (band_rows 0) or in bands of band_rows rows; rows `stride` bytes apart.
Pixels dither(Dither mode, Pixels img, int w, int h, int band_rows = 0, int stride = 0) {
    if (stride == 0) stride = w;
    if (stride != w) {  // the same image with padding bytes after each row
        Pixels padded(static_cast<std::size_t>(stride * h), 0xEE);
        for (int y = 0; y < h; ++y) std::copy_n(img.begin() + y * w, w, padded.begin() + y * stride);
        img = padded;
    }
    std::vector<std::int16_t> err(static_cast<std::size_t>(panel::error_row_size(w)), 0x5A5A);  // the constructor clears it
    Ditherer d{mode, mode == Dither::diffusion ? err.data() : nullptr, w};
    d.begin_frame();
    if (band_rows == 0) band_rows = h;
    for (int first = 0; first < h; first += band_rows) {
        const FrameView<Grey8> band{img.data() + first * stride, w, std::min(band_rows, h - first), stride};
        const FrameView<panel::Mono1> mono = d.band(band, first);
        EXPECT_EQ(mono.pixels, band.pixels);
        EXPECT_EQ(mono.height, band.height);
    }
    if (stride != w) {
        Pixels out(static_cast<std::size_t>(w * h));
        for (int y = 0; y < h; ++y) {
            std::copy_n(img.begin() + y * stride, w, out.begin() + y * w);
            for (int x = w; x < stride; ++x) EXPECT_EQ(img[static_cast<std::size_t>(y * stride + x)], 0xEE) << "padding written";
        }
        return out;
    }
    return img;
}

Pixels flat(int w, int h, int level) { return Pixels(static_cast<std::size_t>(w * h), static_cast<std::uint8_t>(level)); }

// 0 at the left column, 255 at the right one.
Pixels gradient(int w, int h) {
    Pixels img(static_cast<std::size_t>(w * h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img[static_cast<std::size_t>(y * w + x)] = static_cast<std::uint8_t>((255 * x + (w - 1) / 2) / (w - 1));
    return img;
}

Pixels random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    Pixels img(static_cast<std::size_t>(w * h));
    for (auto& p : img) p = static_cast<std::uint8_t>(rng() & 0xFF);
    return img;
}

// Smooth shading on black, with some full white: what a rendered frame looks like.
Pixels shaded_blob(int w, int h) {
    Pixels img(static_cast<std::size_t>(w * h), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int dx = x - w / 2, dy = 2 * (y - h / 2), r2 = dx * dx + dy * dy, R2 = (h / 2 - 2) * (h / 2 - 2) * 4;
            if (r2 < R2) img[static_cast<std::size_t>(y * w + x)] = static_cast<std::uint8_t>(std::min(255, 40 + 300 * (R2 - r2) / R2));
        }
    return img;
}

bool only_zero_one(const Pixels& out) {
    return std::all_of(out.begin(), out.end(), [](std::uint8_t p) { return p <= 1; });
}

// Lit share x 255 minus the mean level.
double mean_error(const Pixels& in, const Pixels& out) {
    double lit = 0, level = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        lit += out[i];
        level += in[i];
    }
    return (255.0 * lit - level) / static_cast<double>(in.size());
}

}  // namespace

TEST(Dither, ExtremesAreExactInEveryMode) {
    for (Dither m : all_modes)
        for (auto [w, h] : {std::pair{64, 64}, std::pair{128, 64}, std::pair{1, 9}, std::pair{3, 2}}) {
            const Pixels dark = dither(m, flat(w, h, 0), w, h), lit = dither(m, flat(w, h, 255), w, h);
            EXPECT_TRUE(std::all_of(dark.begin(), dark.end(), [](std::uint8_t p) { return p == 0; })) << name(m) << " " << w;
            EXPECT_TRUE(std::all_of(lit.begin(), lit.end(), [](std::uint8_t p) { return p == 1; })) << name(m) << " " << w;
        }
}

TEST(Dither, ZeroAndFullStayExactInsideAnyImage) {
    // No speckle in the black around shaded pixels, no hole in their white, whatever the neighbours pass on.
    Pixels img = random_image(128, 64, 11);
    std::mt19937 rng(12);
    for (auto& p : img)
        if (rng() % 3 == 0) p = rng() % 2 ? 255 : 0;
    const Pixels blob = shaded_blob(128, 64);
    for (const Pixels* in : {static_cast<const Pixels*>(&img), &blob})
        for (Dither m : all_modes) {
            const Pixels out = dither(m, *in, 128, 64);
            ASSERT_TRUE(only_zero_one(out)) << name(m);
            for (std::size_t i = 0; i < out.size(); ++i) {
                if ((*in)[i] == 0) {
                    ASSERT_EQ(out[i], 0) << name(m) << " at " << i;
                }
                if ((*in)[i] == 255) {
                    ASSERT_EQ(out[i], 1) << name(m) << " at " << i;
                }
            }
        }
}

TEST(Dither, ThresholdIsLitFrom128) {
    for (int level = 0; level < 256; ++level) {
        const Pixels out = dither(Dither::threshold, flat(64, 64, level), 64, 64);
        ASSERT_TRUE(only_zero_one(out));
        const int expect = level >= 128 ? 1 : 0;
        EXPECT_TRUE(std::all_of(out.begin(), out.end(), [&](std::uint8_t p) { return p == expect; })) << level;
    }
    // The mean is only right at the ends: at 127 everything is dark, at 128 everything lit.
    EXPECT_NEAR(mean_error(flat(64, 64, 127), dither(Dither::threshold, flat(64, 64, 127), 64, 64)), -127.0, 1e-9);
    EXPECT_NEAR(mean_error(flat(64, 64, 128), dither(Dither::threshold, flat(64, 64, 128), 64, 64)), 127.0, 1e-9);
}

TEST(Dither, BayerLightsRound64LOver255CellsOfEveryTile) {
    double worst = 0;
    for (auto [w, h] : {std::pair{64, 64}, std::pair{128, 64}})
        for (int level = 0; level < 256; ++level) {
            const Pixels in = flat(w, h, level), out = dither(Dither::bayer, in, w, h);
            ASSERT_TRUE(only_zero_one(out));
            const int cells = (64 * level + 127) / 255;  // round(64 L / 255): never a tie
            ASSERT_EQ(cells, static_cast<int>(std::lround(64.0 * level / 255.0)));
            for (int ty = 0; ty < h; ty += 8)
                for (int tx = 0; tx < w; tx += 8) {
                    int lit = 0;
                    for (int y = ty; y < ty + 8; ++y)
                        for (int x = tx; x < tx + 8; ++x) lit += out[static_cast<std::size_t>(y * w + x)];
                    ASSERT_EQ(lit, cells) << "level " << level << " tile " << tx << "," << ty;
                }
            const double e = mean_error(in, out);
            worst = std::max(worst, std::abs(e));
            EXPECT_LE(std::abs(e), 255.0 / 128 + 1e-9) << level;
        }
    test::report("dither", "bayer 8x8: flat fields 0..255 on 64x64 and 128x64, worst mean error " + std::to_string(worst) +
                               " levels (bound 255/128 = 1.992)");
}

// What the frame's mean can be off by (the header's bound): the error row left below the last row, and the
// 3/16 of every row's first pixel, which leaves the frame.
double diffusion_mean_bound(int w, int h) { return ((w - 1) * 1150.0 + 1787 + 383.0 * h) / 16 / (w * h); }

TEST(Dither, DiffusionKeepsTheMeanOfFlatFields) {
    // Within the bound (1.51 levels on 64x64, 1.31 on 128x64); measured 1.12 and 1.09, held to 1.2 so that a
    // change for the worse shows.
    constexpr double measured_tolerance = 1.2;
    for (auto [w, h] : {std::pair{64, 64}, std::pair{128, 64}}) {
        double worst = 0;
        int worst_level = 0;
        for (int level = 0; level < 256; ++level) {
            const Pixels in = flat(w, h, level), out = dither(Dither::diffusion, in, w, h);
            ASSERT_TRUE(only_zero_one(out));
            const double e = mean_error(in, out);
            if (std::abs(e) > worst) worst = std::abs(e), worst_level = level;
            EXPECT_LE(std::abs(e), diffusion_mean_bound(w, h)) << level;
            EXPECT_LE(std::abs(e), measured_tolerance) << level;
        }
        test::report("dither", "diffusion: flat fields 0..255 on " + std::to_string(w) + "x" + std::to_string(h) + ", worst mean error " +
                                   std::to_string(worst) + " levels (at level " + std::to_string(worst_level) + "; bound " +
                                   std::to_string(diffusion_mean_bound(w, h)) + ")");
    }
}

TEST(Dither, DiffusionConservesTheSumExactly) {
    // 16 x (sum of levels) = 16 x 255 x (lit) + (error row after the last row) + (first pixels' 3/16), with
    // the 3/16 read from the pad behind each row's first pixel. Levels 1..254: 0 and 255 drop what reaches them.
    for (auto [w, h] : {std::pair{128, 64}, std::pair{64, 64}, std::pair{7, 13}, std::pair{1, 5}, std::pair{2, 3}})
        for (unsigned seed = 0; seed < 8; ++seed) {
            Pixels img = random_image(w, h, 100 + seed);
            for (auto& p : img) p = static_cast<std::uint8_t>(1 + p % 254);
            if (seed == 0 && w > 1) {  // the ramp, 1..254
                img = gradient(w, h);
                for (auto& p : img) p = std::clamp<std::uint8_t>(p, 1, 254);
            }
            std::int64_t in = 0, lit = 0, lost = 0, left = 0;
            for (auto p : img) in += p;
            std::vector<std::int16_t> err(static_cast<std::size_t>(panel::error_row_size(w)));
            Ditherer d{Dither::diffusion, err.data(), w};
            for (int y = 0; y < h; ++y) {
                d.row(img.data() + y * w, y);
                lost += y % 2 == 0 ? err.front() : err.back();
            }
            for (auto p : img) lit += p;
            for (int x = 1; x <= w; ++x) left += err[static_cast<std::size_t>(x)];
            EXPECT_EQ(16 * in, 16 * 255 * lit + left + lost) << w << "x" << h << " seed " << seed;
        }
}

TEST(Dither, BandsEqualTheWholeFrame) {
    const Pixels images[] = {gradient(128, 64), random_image(128, 64, 7), shaded_blob(128, 64)};
    for (const Pixels& in : images)
        for (Dither m : all_modes) {
            const Pixels whole = dither(m, in, 128, 64);
            ASSERT_TRUE(only_zero_one(whole));
            for (int rows : {8, 16, 1, 5}) EXPECT_EQ(dither(m, in, 128, 64, rows), whole) << name(m) << " bands of " << rows;
            EXPECT_EQ(dither(m, in, 128, 64, 8, 131), whole) << name(m) << " padded rows";
        }
}

TEST(Dither, RowsOfABandInAnyOrderForOrderedModes) {
    // Threshold and Bayer depend on (x, y) only; diffusion needs frame order (its precondition).
    const Pixels in = random_image(128, 64, 3);
    for (Dither m : {Dither::threshold, Dither::bayer}) {
        Pixels out = in;
        Ditherer d{m, nullptr, 128};
        for (int y = 63; y >= 0; --y) d.row(out.data() + y * 128, y);
        EXPECT_EQ(out, dither(m, in, 128, 64)) << name(m);
    }
    // Diffusion without an error row to carry its errors in falls back to Bayer instead of writing through null.
    Pixels out = in;
    Ditherer d{Dither::diffusion, nullptr, 128};
    for (int y = 0; y < 64; ++y) d.row(out.data() + y * 128, y);
    EXPECT_EQ(out, dither(Dither::bayer, in, 128, 64));
}

TEST(Dither, LocalMeanFollowsAGradient) {
    // Horizontal ramp 0..255 over 128 columns (2 levels per column), 8x8 windows on the tile grid. A window
    // spans 14 levels and one pixel in it is 4 levels. Bayer judges each cell by its own column's level, so
    // a window is not a flat tile (measured 4.95 levels: held to 6); diffusion's texture is not periodic, a
    // window may hold a pixel or two too many or few (measured 8.75: held to 12, 3 pixels). Threshold: 119.
    const int w = 128, h = 64;
    const Pixels in = gradient(w, h);
    double worst[3] = {};
    for (Dither m : all_modes) {
        const Pixels out = dither(m, in, w, h);
        ASSERT_TRUE(only_zero_one(out));
        for (int ty = 0; ty < h; ty += 8)
            for (int tx = 0; tx < w; tx += 8) {
                double lit = 0, level = 0;
                for (int y = ty; y < ty + 8; ++y)
                    for (int x = tx; x < tx + 8; ++x) {
                        lit += out[static_cast<std::size_t>(y * w + x)];
                        level += in[static_cast<std::size_t>(y * w + x)];
                    }
                worst[static_cast<int>(m)] = std::max(worst[static_cast<int>(m)], std::abs(255.0 * lit - level) / 64);
            }
    }
    const double bayer = worst[static_cast<int>(Dither::bayer)], diffusion = worst[static_cast<int>(Dither::diffusion)],
                 threshold = worst[static_cast<int>(Dither::threshold)];
    test::report("dither", "gradient 0..255 on 128x64, 8x8 windows: worst local mean error bayer " + std::to_string(bayer) + ", diffusion " +
                               std::to_string(diffusion) + ", threshold " + std::to_string(threshold) + " levels");
    EXPECT_LE(bayer, 6.0);
    EXPECT_LE(diffusion, 12.0);
    EXPECT_GE(threshold, 100.0) << "threshold loses the shading";
}

TEST(Dither, DiffusionStateStaysBoundedOnAnyInput) {
    // Checkerboards of the extremes and of their neighbours (1/254 pass the largest errors on), stripes,
    // noise; the caller's error row is inspected after every row against the header's bounds.
    const int w = 128, h = 64;
    std::vector<Pixels> inputs;
    for (auto [a, b] : {std::pair{0, 255}, std::pair{1, 254}, std::pair{127, 128}, std::pair{1, 128}, std::pair{254, 127}}) {
        Pixels checker(static_cast<std::size_t>(w * h)), stripes(checker.size()), columns(checker.size());
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const auto i = static_cast<std::size_t>(y * w + x);
                checker[i] = static_cast<std::uint8_t>((x + y) % 2 ? a : b);
                stripes[i] = static_cast<std::uint8_t>(y % 2 ? a : b);
                columns[i] = static_cast<std::uint8_t>(x % 2 ? a : b);
            }
        inputs.insert(inputs.end(), {checker, stripes, columns});
    }
    for (unsigned seed = 0; seed < 20; ++seed) {
        Pixels img = random_image(w, h, seed);
        if (seed % 2) std::transform(img.begin(), img.end(), img.begin(), [](std::uint8_t p) { return static_cast<std::uint8_t>(p % 2 ? 1 : 254); });
        inputs.push_back(img);
    }
    int worst_entry = 0, worst_last = 0, worst_pad = 0;
    for (const Pixels& in : inputs) {
        Pixels out = in;
        std::vector<std::int16_t> err(static_cast<std::size_t>(panel::error_row_size(w)));
        Ditherer d{Dither::diffusion, err.data(), w};
        for (int y = 0; y < h; ++y) {
            d.row(out.data() + y * w, y);
            const int under_last = y % 2 == 0 ? w : 1;  // the entry under the row's last pixel
            for (int i = 1; i <= w; ++i) {
                const int e = std::abs(int{err[static_cast<std::size_t>(i)]});
                if (i == under_last) {
                    worst_last = std::max(worst_last, e);
                } else {
                    worst_entry = std::max(worst_entry, e);
                }
            }
            worst_pad = std::max({worst_pad, std::abs(int{err.front()}), std::abs(int{err.back()})});
        }
        ASSERT_TRUE(only_zero_one(out));
    }
    EXPECT_LE(worst_entry, 1150);
    EXPECT_LE(worst_last, 1787);
    EXPECT_LE(worst_pad, 383);
    test::report("dither", "diffusion: largest error-row entries " + std::to_string(worst_entry) + ", " + std::to_string(worst_last) +
                               " under a row's last pixel, " + std::to_string(worst_pad) + " in the pads (1/16 level) over " +
                               std::to_string(inputs.size()) + " adversarial images (bounds 1150, 1787, 383)");
}

TEST(Dither, DiffusionSurvivesAGarbageErrorRow) {
    // An error row holding the int16 extremes (never written by the ditherer: begin_frame skipped): the clamp
    // keeps the arithmetic in range, and after two rows the state is back within its bounds.
    const int w = 64;
    for (std::int16_t fill : {std::int16_t{32767}, std::int16_t{-32768}}) {
        std::vector<std::int16_t> err(static_cast<std::size_t>(panel::error_row_size(w)));
        Ditherer d{Dither::diffusion, err.data(), w};
        std::fill(err.begin(), err.end(), fill);
        Pixels img = random_image(w, 8, 5);
        for (int y = 0; y < 8; ++y) {
            d.row(img.data() + y * w, y);
            if (y < 2) continue;
            for (int i = 1; i <= w; ++i) EXPECT_LE(std::abs(int{err[static_cast<std::size_t>(i)]}), i == (y % 2 == 0 ? w : 1) ? 1787 : 1150) << "row " << y;
        }
        EXPECT_TRUE(only_zero_one(img));
    }
}

TEST(Dither, Mono1StoresAtHalfAndLoadsFullScale) {
    for (std::uint32_t raw = 0; raw <= 32768; raw += 3) {
        const u1_15 c = u1_15::from_raw(static_cast<std::uint16_t>(raw));
        std::uint8_t grey = 0, mono = 0xAA;
        Grey8::store(&grey, {c, c, c});
        panel::Mono1::store(&mono, {c, c, c});
        EXPECT_EQ(mono, grey >= 128 ? 1 : 0) << raw;
        EXPECT_EQ(panel::Mono1::load(&mono).g.raw, mono ? 32768 : 0);
    }
    const std::uint8_t one = 1;
    const Rgb<u1_15> full = panel::Mono1::load(&one);
    EXPECT_EQ(full.r.raw, 32768);
    EXPECT_EQ(full.b.raw, 32768);
}
