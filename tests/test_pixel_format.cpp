// Pixel formats (glint/pixel_format.hpp): Grey4's 16 levels, the host's grey4 images, stepping in levels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>

#include "glint/pixel_format.hpp"
#include "glint/raster.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

using namespace glint;

namespace {

std::uint8_t grey4(Rgb<u1_15> c) {
    std::uint8_t p = 0xAA;
    Grey4::store(&p, c);
    return p;
}

Rgb<u1_15> grey(std::uint16_t raw) { return {u1_15::from_raw(raw), u1_15::from_raw(raw), u1_15::from_raw(raw)}; }

}  // namespace

TEST(Grey4, LevelIsRound15TimesLuma) {
    EXPECT_EQ(grey4(grey(0)), 0);
    EXPECT_EQ(grey4(grey(32768)), 15);
    EXPECT_EQ(grey4(grey(40000)), 15);  // above 1: clamped
    // Every luma value: the level is round(15 * luma) with Grey8's luma, and one byte holds it.
    for (std::uint32_t raw = 0; raw <= 32768; raw += 7) {
        const Rgb<u1_15> c{u1_15::from_raw(static_cast<std::uint16_t>(raw)), u1_15::from_raw(static_cast<std::uint16_t>(raw / 2)),
                           u1_15::from_raw(static_cast<std::uint16_t>(32768 - raw))};
        const std::uint32_t y = Grey8::luma(c).raw;
        EXPECT_EQ(grey4(c), (y * 15 + 16384) >> 15) << raw;
    }
}

TEST(Grey4, LoadGivesTheLevelBack) {
    for (std::uint8_t level = 0; level < 16; ++level) {
        const Rgb<u1_15> c = Grey4::load(&level);
        EXPECT_EQ(c.r.raw, c.g.raw);
        EXPECT_EQ(c.g.raw, c.b.raw);
        EXPECT_EQ(grey4(c), level);
    }
}

TEST(Grey4, HostImagesShowLevelITimes0x11) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/oled_turntable.toml");
    ASSERT_EQ(scene.format, sim::PixelFormat::grey4);
    const sim::Image img = sim::render_fixed(scene);
    int levels_seen = 0;
    bool seen[16] = {};
    for (std::size_t i = 0; i < img.stored.size(); ++i) {
        const std::uint8_t level = img.stored[i];
        ASSERT_LT(level, 16);
        EXPECT_EQ(img.pixels[3 * i], 0x11 * level);
        EXPECT_EQ(img.pixels[3 * i + 1], 0x11 * level);
        EXPECT_EQ(img.pixels[3 * i + 2], 0x11 * level);
        levels_seen += seen[level] ? 0 : 1;
        seen[level] = true;
    }
    EXPECT_GE(levels_seen, 10) << "the shading should use most of the 16 greys";
}

// Stepping in a format's own levels (Gouraud): a colour taken as a stepped value and stored from the
// accumulator is the format's rounding of that colour, or one level off where the two roundings part (the
// u1_15 colour itself is already rounded); over many colours almost always the same.
template <typename Format>
void stepped_matches_store() {
    std::mt19937 rng(5);
    int same = 0, total = 0;
    for (int i = 0; i < 100000; ++i) {
        const Rgb<u1_15> c{u1_15::from_raw(static_cast<std::uint16_t>(rng() % 32769)), u1_15::from_raw(static_cast<std::uint16_t>(rng() % 32769)),
                           u1_15::from_raw(static_cast<std::uint16_t>(rng() % 32769))};
        std::uint32_t acc[Format::stepped_channels];
        for (int k = 0; k < Format::stepped_channels; ++k) acc[k] = (Format::stepped_value(k, c) << 14) + glint::detail::step_round;
        std::uint8_t a[Format::bytes], b[Format::bytes];
        Format::store_stepped(a, acc);
        Format::store(b, c);
        const Rgb<u1_15> la = Format::load(a), lb = Format::load(b);
        for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::abs(int{la[k].raw} - int{lb[k].raw}), 32768 / 15 + 1) << Format::name;
        same += std::equal(a, a + Format::bytes, b);
        ++total;
    }
    EXPECT_GT(same, total * 99 / 100) << Format::name;
}

TEST(PixelFormat, SteppedLevelsAgreeWithStore) {
    stepped_matches_store<Rgb565>();
    stepped_matches_store<Rgb888>();
    stepped_matches_store<Grey8>();
    stepped_matches_store<Grey4>();
}
