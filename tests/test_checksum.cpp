// glint/checksum.hpp: FNV-1a as published, over the rows of a frame only; and the host's checksum of a scene
// (what `glint-sim render --checksum` prints) is that function over the bytes the pixel format stores.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "glint/checksum.hpp"
#include "glint/pixel_format.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

using namespace glint;

namespace {

std::uint32_t of(const char* s) { return fnv1a(reinterpret_cast<const std::uint8_t*>(s), static_cast<std::uint32_t>(std::strlen(s))); }

}  // namespace

TEST(Checksum, PublishedFnv1aVectors) {
    EXPECT_EQ(of(""), 0x811c9dc5u);
    EXPECT_EQ(of("a"), 0xe40c292cu);
    EXPECT_EQ(of("foobar"), 0xbf9cf968u);
    // A checksum continued over a second piece equals one over the whole.
    EXPECT_EQ(fnv1a(reinterpret_cast<const std::uint8_t*>("bar"), 3, of("foo")), of("foobar"));
}

TEST(Checksum, IsAConstantExpression) {
    constexpr std::uint8_t bytes[] = {'f', 'o', 'o', 'b', 'a', 'r'};
    static_assert(fnv1a(bytes, 6) == 0xbf9cf968u);
}

TEST(Checksum, CoversTheRowsNotTheStridePadding) {
    // 3x2 Rgb565 pixels in rows of 8 bytes: 6 bytes of pixels, 2 of padding each.
    std::uint8_t padded[16], packed[12];
    for (int i = 0; i < 16; ++i) padded[i] = static_cast<std::uint8_t>(i * 37 + 1);
    std::memcpy(packed, padded, 6);
    std::memcpy(packed + 6, padded + 8, 6);
    const FrameView<Rgb565> frame{padded, 3, 2, 8};
    EXPECT_EQ(frame_checksum(frame), fnv1a(packed, 12));
    padded[6] ^= 0xFF;  // padding: no change
    EXPECT_EQ(frame_checksum(frame), fnv1a(packed, 12));
    padded[9] ^= 0x01;  // a pixel: a different checksum
    EXPECT_NE(frame_checksum(frame), fnv1a(packed, 12));
}

TEST(Checksum, HostChecksumIsOverTheStoredFormat) {
    for (const char* name : {"microbit_sphere.toml", "oled_turntable.toml", "standard.toml"}) {
        const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + name);
        const sim::Image img = sim::render_fixed(scene);
        const int bytes = scene.format == sim::PixelFormat::rgb888 ? 3 : scene.format == sim::PixelFormat::rgb565 ? 2 : 1;
        ASSERT_EQ(img.stored.size(), static_cast<std::size_t>(scene.width * scene.height * bytes)) << name;
        EXPECT_EQ(sim::checksum(img), fnv1a(img.stored.data(), static_cast<std::uint32_t>(img.stored.size()))) << name;
        sim::RenderOptions next;
        next.frame = 1;
        EXPECT_NE(sim::checksum(img), sim::checksum(sim::render_fixed(scene, next))) << name << ": the object turns";
    }
}
