// Panel drivers against the emulators: every driver x rotation, a rendered frame through driver -> byte
// stream -> emulator gives the frame in the panel's format, placed as the rotation says; partial updates
// give the same glass as full ones and send the bytes they report; band streaming (with a bus that reads
// late, as DMA does) equals the whole frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "baked_standard.hpp"
#include "glint/baked.hpp"
#include "glint/panel/bus.hpp"
#include "glint/panel/stream.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"
#include "glint_sim/scene.hpp"
#include "support/report.hpp"

using namespace glint;
using panel::PanelSpec;
using panel::Rotation;

namespace {

constexpr Rotation rotations[] = {Rotation::r0, Rotation::r90, Rotation::r180, Rotation::r270};
int degrees(Rotation r) { return 90 * static_cast<int>(r); }

// Where logical pixel (u, v) of a w x h logical frame appears in the viewer's picture of the glass
// (gw x gh at rotation 0): the picture turned counter-clockwise by the rotation. Written out here on its
// own, not taken from the driver's code.
void viewer_position(Rotation r, int u, int v, int gw, int gh, int& x, int& y) {
    switch (r) {
        case Rotation::r90: x = v, y = gh - 1 - u; break;
        case Rotation::r180: x = gw - 1 - u, y = gh - 1 - v; break;
        case Rotation::r270: x = gw - 1 - v, y = u; break;
        default: x = u, y = v; break;
    }
}

// The viewer's picture a panel frame should give: each pixel in the panel's format expanded to 8 bits.
std::vector<std::uint8_t> expected_glass(const sim::PanelFrame& f) {
    const PanelSpec& s = *f.spec;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(s.glass_width * s.glass_height * 3), 0);
    const panel::Wire wire = panel::wire_of(s.controller);
    for (int v = 0; v < f.height; ++v)
        for (int u = 0; u < f.width; ++u) {
            const std::uint8_t* p = &f.pixels[static_cast<std::size_t>((v * f.width + u) * f.bytes)];
            std::uint8_t c[3];
            if (wire == panel::Wire::rgb565) {
                const unsigned w = p[0] | (p[1] << 8u);
                c[0] = static_cast<std::uint8_t>(((w >> 11) * 255 + 15) / 31);
                c[1] = static_cast<std::uint8_t>((((w >> 5) & 63) * 255 + 31) / 63);
                c[2] = static_cast<std::uint8_t>(((w & 31) * 255 + 15) / 31);
            } else if (wire == panel::Wire::grey4) {
                c[0] = c[1] = c[2] = static_cast<std::uint8_t>(p[0] * 17);
            } else {
                c[0] = c[1] = c[2] = p[0] != 0 ? 255 : 0;
            }
            int x = 0, y = 0;
            viewer_position(f.rotation, u, v, s.glass_width, s.glass_height, x, y);
            std::memcpy(&rgb[static_cast<std::size_t>((y * s.glass_width + x) * 3)], c, 3);
        }
    return rgb;
}

// A frame where every pixel differs from its neighbours and from its transposed twin.
sim::PanelFrame pattern(const PanelSpec& s, Rotation r, unsigned seed) {
    const panel::Orientation o = panel::Orientation::of(s, r);
    sim::PanelFrame f;
    f.spec = &s;
    f.rotation = r;
    f.width = o.width;
    f.height = o.height;
    const panel::Wire wire = panel::wire_of(s.controller);
    f.bytes = wire == panel::Wire::rgb565 ? 2 : 1;
    f.pixels.resize(static_cast<std::size_t>(f.width * f.height * f.bytes));
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < f.pixels.size(); ++i) {
        const auto b = static_cast<std::uint8_t>(rng());
        f.pixels[i] = wire == panel::Wire::rgb565 ? b : wire == panel::Wire::grey4 ? static_cast<std::uint8_t>(b & 15) : static_cast<std::uint8_t>(b & 1);
    }
    return f;
}

// Where two glass pictures first differ, for the failure message.
std::string first_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int width) {
    if (a.size() != b.size()) return "sizes differ";
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i]) return "first at (" + std::to_string(i / 3 % static_cast<std::size_t>(width)) + ", " + std::to_string(i / 3 / static_cast<std::size_t>(width)) + ")";
    return "none";
}

sim::Scene scene(const char* name) { return sim::load_scene(std::string(GLINT_SCENES) + "/" + name); }

}  // namespace

TEST(Panels, EveryPanelHasAUniqueNameAndConsistentGeometry) {
    std::vector<std::string> names;
    for (const PanelSpec* s : panel::all_panels) {
        names.emplace_back(s->name);
        EXPECT_LE(s->x_offset + s->glass_width, s->ram_width) << s->name;
        EXPECT_LE(s->y_offset + s->glass_height, s->ram_height) << s->name;
        EXPECT_EQ(sim::find_panel(s->name), s);
    }
    std::sort(names.begin(), names.end());
    EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
    EXPECT_EQ(sim::find_panel("no_such_panel"), nullptr);
}

TEST(Panels, EveryDriverAndRotationPlacesEveryPixel) {
    for (const PanelSpec* s : panel::all_panels)
        for (Rotation r : rotations) {
            sim::PanelFrame f = pattern(*s, r, 7u + static_cast<unsigned>(degrees(r)));
            std::vector<std::uint8_t> glass;
            ASSERT_NO_THROW(glass = sim::show_on_panel(f)) << s->name << " at " << degrees(r);
            const std::vector<std::uint8_t> want = expected_glass(f);
            EXPECT_TRUE(glass == want) << s->name << " at " << degrees(r) << ": " << first_difference(glass, want, s->glass_width);
        }
}

TEST(Panels, RenderedSceneRoundTripsOnEveryPanel) {
    const sim::Scene sphere = scene("standard.toml");
    for (const PanelSpec* s : panel::all_panels)
        for (Rotation r : {Rotation::r0, Rotation::r90}) {
            sim::PanelOptions po;
            po.rotation = r;
            sim::PanelFrame f = sim::render_for_panel(sphere, *s, po);
            // Not a blank frame: the object is there.
            EXPECT_GT(std::count_if(f.pixels.begin(), f.pixels.end(), [](std::uint8_t b) { return b != 0; }), 100) << s->name;
            std::unique_ptr<sim::PanelEmulator> emu = sim::PanelEmulator::make(*s);
            sim::init_panel(*emu, *s, r);
            emu->reset_stats();
            sim::send_frame(*emu, f);
            ASSERT_NO_THROW(emu->finish()) << s->name;
            const std::vector<std::uint8_t> want = expected_glass(f);
            EXPECT_TRUE(emu->glass() == want) << s->name << " at " << degrees(r) << ": " << first_difference(emu->glass(), want, s->glass_width);
            EXPECT_EQ(emu->stats().pixels, static_cast<std::uint64_t>(f.width * f.height)) << s->name;
        }
}

namespace {
const char* wire_name(panel::Wire w) {
    return w == panel::Wire::rgb565 ? "RGB565 big-endian" : w == panel::Wire::grey4 ? "4-bit grey, 2 px/byte" : "1 bit, pages of 8 rows";
}
std::string fps(std::uint64_t hz, std::uint64_t bytes) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", static_cast<double>(hz) / (8.0 * static_cast<double>(bytes)));
    return b;
}
std::string mhz(std::uint64_t hz) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", static_cast<double>(hz) / 1e6);
    return b;
}
}  // namespace

// The README's panel table: bytes per full frame (window included) as the emulator counted them, the frame
// rates they allow at three clocks, and partial updates on the turning sphere (frames 1..11 after frame 0).
TEST(Panels, ReadmeTable) {
    const sim::Scene sphere = scene("standard.toml");
    std::string md =
        "| panel | glass | wire format | bytes per frame | frames/s at 10 MHz | at 40 MHz | at the rated clock | "
        "partial updates, turning sphere: bytes per frame (saved) |\n|---|---|---|---|---|---|---|---|\n";
    for (const PanelSpec* s : panel::all_panels) {
        std::unique_ptr<sim::PanelEmulator> emu = sim::PanelEmulator::make(*s);
        sim::init_panel(*emu, *s, Rotation::r0);
        std::vector<sim::PanelFrame> frames;
        for (int k = 0; k <= 11; ++k) {
            sim::RenderOptions ro;
            ro.frame = k;
            frames.push_back(sim::render_for_panel(sphere, *s, {}, ro));
        }
        emu->reset_stats();
        sim::send_frame(*emu, frames[0]);
        const std::uint64_t full = emu->stats().command_bytes + emu->stats().data_bytes;
        std::uint64_t partial = 0;
        for (std::size_t k = 1; k < frames.size(); ++k) partial += sim::send_update(*emu, frames[k - 1], frames[k]).bytes;
        partial /= frames.size() - 1;
        const panel::Wire w = panel::wire_of(s->controller);
        md += "| " + std::string(s->name) + " | " + std::to_string(s->glass_width) + "x" + std::to_string(s->glass_height) + " | " + wire_name(w) +
              " | " + std::to_string(full) + " | " + fps(10'000'000, full) + " | " + fps(40'000'000, full) + " | " + fps(s->max_spi_hz, full) +
              " (" + mhz(s->max_spi_hz) + " MHz) | " +
              std::to_string(partial) + " (" + std::to_string((100 * (full - partial) + full / 2) / full) + " %) |\n";
    }
    md.pop_back();
    glint::test::report("panels", md);
}

TEST(Panels, PartialUpdatesShowWhatFullUpdatesShow) {
    const sim::Scene sphere = scene("standard.toml");
    for (const PanelSpec* s : panel::all_panels)
        for (Rotation r : {Rotation::r0, Rotation::r270}) {
            sim::PanelOptions po;
            po.rotation = r;
            std::vector<sim::PanelFrame> frames;
            for (int k = 0; k < 3; ++k) {
                sim::RenderOptions ro;
                ro.frame = k;
                frames.push_back(sim::render_for_panel(sphere, *s, po, ro));
            }
            std::unique_ptr<sim::PanelEmulator> partial = sim::PanelEmulator::make(*s), full = sim::PanelEmulator::make(*s);
            sim::init_panel(*partial, *s, r);
            sim::send_frame(*partial, frames[0]);
            for (int k = 1; k < 3; ++k) {
                partial->reset_stats();
                const panel::UpdateStats st = sim::send_update(*partial, frames[static_cast<std::size_t>(k - 1)], frames[static_cast<std::size_t>(k)]);
                // The bytes reported are the bytes sent, and fewer than a full frame's.
                EXPECT_EQ(st.bytes, partial->stats().command_bytes + partial->stats().data_bytes) << s->name;
                EXPECT_LT(st.bytes, st.full_bytes) << s->name << ": the turning sphere changes only part of the frame";
            }
            sim::init_panel(*full, *s, r);
            sim::send_frame(*full, frames[2]);
            EXPECT_TRUE(partial->glass() == full->glass()) << s->name << " at " << degrees(r) << ": " << first_difference(partial->glass(), full->glass(), s->glass_width);
        }
}

TEST(Panels, PartialUpdatesOfScatteredChanges) {
    // Random pixels changed, from one to thousands: the algorithm's merges and its span limit are exercised.
    std::mt19937 rng(42);
    for (const PanelSpec* s : {&panel::st7789_240x240, &panel::ssd1306_128x64, &panel::ssd0323_128x64, &panel::ssd1351_128x128})
        for (Rotation r : {Rotation::r0, Rotation::r90})
            for (int changes : {1, 17, 300, 5000}) {
                sim::PanelFrame a = pattern(*s, r, 1), b = a;
                const panel::Wire wire = panel::wire_of(s->controller);
                for (int i = 0; i < changes; ++i) {
                    const std::size_t px = rng() % static_cast<std::size_t>(b.width * b.height);
                    for (int k = 0; k < b.bytes; ++k) {
                        std::uint8_t& byte = b.pixels[px * static_cast<std::size_t>(b.bytes) + static_cast<std::size_t>(k)];
                        byte = wire == panel::Wire::rgb565 ? static_cast<std::uint8_t>(byte ^ 0x5A) : wire == panel::Wire::grey4 ? static_cast<std::uint8_t>(byte ^ 9) : static_cast<std::uint8_t>(byte ^ 1);
                    }
                }
                std::unique_ptr<sim::PanelEmulator> emu = sim::PanelEmulator::make(*s);
                sim::init_panel(*emu, *s, r);
                sim::send_frame(*emu, a);
                emu->reset_stats();
                const panel::UpdateStats st = sim::send_update(*emu, a, b);
                EXPECT_NO_THROW(emu->finish());
                EXPECT_TRUE(emu->glass() == expected_glass(b)) << s->name << " at " << degrees(r) << ", " << changes << " changes";
                EXPECT_EQ(st.bytes, emu->stats().command_bytes + emu->stats().data_bytes);
                if (changes == 1) {
                    EXPECT_EQ(st.rects, 1u) << s->name;
                }
            }
    // No change: nothing sent.
    sim::PanelFrame a = pattern(panel::st7789_240x240, Rotation::r0, 3);
    panel::CountingBus bus;
    const panel::UpdateStats st = sim::send_update(bus, a, a);
    EXPECT_EQ(st.rects, 0u);
    EXPECT_EQ(bus.bytes(), 0u);
}

namespace {

// A bus that behaves like DMA: it takes the pointer and reads the bytes only when the next write() or
// wait() comes (as late as bus.hpp allows), then hands them to the emulator.
struct LateReadingBus {
    sim::PanelEmulator& emu;
    panel::Dc dc = panel::Dc::command;
    const std::uint8_t* pending = nullptr;
    std::size_t n = 0;
    std::uint32_t uncopied_writes = 0;
    void drain() {
        if (pending != nullptr) emu.write(dc, pending, n);
        pending = nullptr;
    }
    void write(panel::Dc d, const std::uint8_t* bytes, std::size_t count) {
        drain();
        dc = d;
        pending = bytes;
        n = count;
        ++uncopied_writes;
    }
    void wait() { drain(); }
    void set_reset(bool a) { drain(), emu.set_reset(a); }
    void delay_ms(std::uint32_t ms) { drain(), emu.delay_ms(ms); }
};

// The baked standard scene rendered straight in the wire's byte order.
struct StandardBe : baked_standard {
    using format = Rgb565Be;
};

template <typename Scene>
std::vector<std::uint8_t> streamed_glass(int frame) {
    std::unique_ptr<sim::PanelEmulator> emu = sim::PanelEmulator::make(panel::st7789_240x240);
    LateReadingBus bus{*emu};
    const panel::Dcs<LateReadingBus> driver(panel::st7789_240x240);
    driver.init(bus);
    constexpr int band = 16;
    std::vector<std::uint8_t> a(Scene::width * band * 2), b(a.size());
    std::vector<std::uint16_t> depth(Scene::width * band);
    std::vector<VertexScratch> scratch(Scene::max_vertices);
    std::uint8_t* const buffers[2] = {a.data(), b.data()};
    panel::stream_baked<Scene, band>(driver, bus, frame, buffers, depth.data(), scratch.data());
    emu->finish();
    return emu->glass();
}

}  // namespace

TEST(Panels, BandsStreamedDoubleBufferedEqualTheWholeFrame) {
    static_assert(baked_standard::width == 240 && baked_standard::height == 240);
    for (int frame = 0; frame < baked_standard::frame_count; ++frame) {
        // The whole frame, rendered at once and sent in one piece.
        std::vector<std::uint8_t> pixels(240 * 240 * 2);
        std::vector<std::uint16_t> depth(240 * 240);
        std::vector<VertexScratch> scratch(baked_standard::max_vertices);
        const RenderTarget<Rgb565> target{{pixels.data(), 240, 240, 480}, baked_standard::features.depth_test ? depth.data() : nullptr};
        clear_baked<baked_standard>(target);
        render_baked<baked_standard>(frame, target, scratch.data());
        sim::PanelFrame whole;
        whole.spec = &panel::st7789_240x240;
        whole.width = whole.height = 240;
        whole.bytes = 2;
        whole.pixels = pixels;
        const std::vector<std::uint8_t> want = sim::show_on_panel(whole);
        EXPECT_TRUE(streamed_glass<baked_standard>(frame) == want) << "Rgb565 bands, frame " << frame;
        EXPECT_TRUE(streamed_glass<StandardBe>(frame) == want) << "Rgb565Be bands (uncopied), frame " << frame;
    }
}

TEST(Panels, WireFormatFramesGoToTheBusUncopied) {
    // Rgb565Be rows are handed over as they are: one write per row, the frame's own memory.
    sim::PanelFrame f = pattern(panel::ili9341_240x320, Rotation::r0, 5);
    struct PointerBus : panel::CountingBus {
        const std::uint8_t* lo = nullptr;
        const std::uint8_t* hi = nullptr;
        std::uint32_t inside = 0;
        void write(panel::Dc dc, const std::uint8_t* p, std::size_t n) {
            CountingBus::write(dc, p, n);
            if (dc == panel::Dc::data && p >= lo && p + n <= hi) ++inside;
        }
    } bus;
    bus.lo = f.pixels.data();
    bus.hi = f.pixels.data() + f.pixels.size();
    const panel::Dcs<PointerBus> d(panel::ili9341_240x320);
    d.write(bus, f.view<Rgb565Be>());
    EXPECT_EQ(bus.inside, 320u);
    EXPECT_EQ(bus.data_bytes, 240u * 320u * 2u + 8u);  // pixels, and the CASET/RASET parameters
}
