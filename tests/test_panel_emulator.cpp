// Panel emulators (glint_sim/panel_emulator.hpp): hand-written byte streams per controller family, not a driver's,
// so the emulator is checked against the command sets themselves. Each write lands where the semantics say,
// nothing shows before the display is on, and every malformed stream is an error that names the panel and
// the command.
//
// Conventions
//   - at(e, x, y) reads the viewer's picture; at_physical(e, px, py) reads the viewer pixel that physical RAM
//     position (px, py) is mounted at, so a test states where a write lands in RAM and the spec's offsets and
//     mirrors are applied once, here.
//   - Colours are 8-bit RGB as the glass shows them; RGB565 constants as Adafruit's (red 0xF800 ...).
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "glint/panel/bus.hpp"
#include "glint/panel/panels.hpp"
#include "glint_sim/panel_emulator.hpp"

using glint::panel::Dc;
using glint::panel::PanelSpec;
using glint::sim::PanelEmulator;
using glint::sim::PanelStreamError;
namespace panels = glint::panel;

namespace {

struct Px {
    int r, g, b;
    bool operator==(const Px&) const = default;
};
std::ostream& operator<<(std::ostream& os, const Px& p) { return os << "(" << p.r << ", " << p.g << ", " << p.b << ")"; }

constexpr Px black{0, 0, 0}, white{255, 255, 255}, red{255, 0, 0}, green{0, 255, 0}, blue{0, 0, 255};
constexpr std::uint16_t red565 = 0xF800, green565 = 0x07E0, blue565 = 0x001F, white565 = 0xFFFF;

std::unique_ptr<PanelEmulator> make(const PanelSpec& spec) { return PanelEmulator::make(spec); }

void cmd(PanelEmulator& e, std::initializer_list<std::uint8_t> bytes) {
    const std::vector<std::uint8_t> v(bytes);
    e.write(Dc::command, v.data(), v.size());
}
void dat(PanelEmulator& e, std::initializer_list<std::uint8_t> bytes) {
    const std::vector<std::uint8_t> v(bytes);
    e.write(Dc::data, v.data(), v.size());
}
void pixels(PanelEmulator& e, std::initializer_list<std::uint16_t> rgb565) {
    std::vector<std::uint8_t> v;
    for (const std::uint16_t p : rgb565) {
        v.push_back(static_cast<std::uint8_t>(p >> 8));
        v.push_back(static_cast<std::uint8_t>(p));
    }
    e.write(Dc::data, v.data(), v.size());
}

Px at(const PanelEmulator& e, int x, int y) {
    const std::vector<std::uint8_t> g = e.glass();
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(e.glass_width()) + static_cast<std::size_t>(x)) * 3;
    return {g[i], g[i + 1], g[i + 2]};
}
Px at_physical(const PanelEmulator& e, int px, int py) {
    const PanelSpec& s = e.spec();
    const int gx = px - s.x_offset, gy = py - s.y_offset;
    return at(e, s.mirror_x ? s.glass_width - 1 - gx : gx, s.mirror_y ? s.glass_height - 1 - gy : gy);
}
// Pixels of the viewer's picture that are not black.
int lit(const PanelEmulator& e) {
    const std::vector<std::uint8_t> g = e.glass();
    int n = 0;
    for (std::size_t i = 0; i < g.size(); i += 3) n += (g[i] | g[i + 1] | g[i + 2]) != 0;
    return n;
}

// The stream must fail, with a message holding every one of `parts`.
template <typename F>
testing::AssertionResult fails_with(F&& stream, std::initializer_list<const char*> parts) {
    try {
        stream();
    } catch (const PanelStreamError& err) {
        const std::string what = err.what();
        for (const char* p : parts)
            if (what.find(p) == std::string::npos) return testing::AssertionFailure() << "\"" << what << "\" lacks \"" << p << "\"";
        return testing::AssertionSuccess() << what;
    }
    return testing::AssertionFailure() << "no error";
}

// An init script (panels.hpp format) sent over any Bus with the family's D/C convention and delays.
template <typename Bus>
void send_script(Bus& bus, const PanelSpec& spec) {
    const bool params_low = spec.controller == panels::Controller::ssd1306 || spec.controller == panels::Controller::ssd0323;
    const std::uint8_t* s = spec.init;
    for (std::size_t i = 0; i < spec.init_size;) {
        const std::uint8_t code = s[i++];
        const std::size_t n = s[i] & 0x7F;
        const bool delay = (s[i++] & panels::scripts::delay) != 0;
        bus.write(Dc::command, &code, 1);
        if (n != 0) bus.write(params_low ? Dc::command : Dc::data, s + i, n);
        i += n;
        if (delay) {
            bus.delay_ms(static_cast<std::uint32_t>(s[i] | s[i + 1] << 8));
            i += 2;
        }
    }
}

// ---- MIPI-DCS ----------------------------------------------------------------------------------------------

// Awake, 16-bit pixels, MADCTL as given, display on.
void dcs_on(PanelEmulator& e, std::uint8_t madctl) {
    cmd(e, {0x11});
    e.delay_ms(5);
    cmd(e, {0x3A});
    dat(e, {0x55});
    cmd(e, {0x36});
    dat(e, {madctl});
    cmd(e, {0x29});
}
void dcs_window(PanelEmulator& e, int xs, int xe, int ys, int ye) {
    const auto hi = [](int v) { return static_cast<std::uint8_t>(v >> 8); };
    const auto lo = [](int v) { return static_cast<std::uint8_t>(v); };
    cmd(e, {0x2A});
    dat(e, {hi(xs), lo(xs), hi(xe), lo(xe)});
    cmd(e, {0x2B});
    dat(e, {hi(ys), lo(ys), hi(ye), lo(ye)});
    cmd(e, {0x2C});
}

}  // namespace

TEST(PanelEmulator, MakePicksTheFamilyAndTheGlass) {
    for (const PanelSpec* spec : panels::all_panels) {
        const auto e = make(*spec);
        EXPECT_EQ(e->glass_width(), spec->glass_width) << spec->name;
        EXPECT_EQ(e->glass_height(), spec->glass_height) << spec->name;
        EXPECT_EQ(e->glass().size(), std::size_t{spec->glass_width} * spec->glass_height * 3) << spec->name;
        EXPECT_EQ(lit(*e), 0) << spec->name << ": black at power-on";
    }
    PanelSpec unnamed = panels::st7789_240x240;
    unnamed.name = "my_panel";
    EXPECT_THROW(make(unnamed), std::invalid_argument) << "the vendor command set is unknown";
}

TEST(PanelEmulator, EveryInitScriptIsAcceptedAndLeavesTheDisplayOff) {
    for (const PanelSpec* spec : panels::all_panels) {
        const auto e = make(*spec);
        EXPECT_NO_THROW({
            send_script(*e, *spec);
            e->finish();
        }) << spec->name;
        EXPECT_EQ(lit(*e), 0) << spec->name << ": the scripts leave display-on to the driver";
        // The emulator is a Bus: it counts what CountingBus counts for the same calls.
        panels::CountingBus counted;
        send_script(counted, *spec);
        EXPECT_EQ(e->stats().command_bytes, counted.command_bytes) << spec->name;
        EXPECT_EQ(e->stats().data_bytes, counted.data_bytes) << spec->name;
        EXPECT_EQ(e->stats().writes, counted.writes) << spec->name;
        EXPECT_EQ(e->clock_ms(), counted.delay_total_ms) << spec->name;
    }
}

TEST(Dcs, WindowLandsWhereMadctlMapsIt) {
    // RAM 240x320 shown whole; address (3, 5) and (4, 5) in each address space.
    struct Case {
        std::uint8_t madctl;
        int x0, y0, x1, y1;  // physical positions of the two pixels
    };
    const Case cases[] = {
        {0x00, 3, 5, 4, 5},       {0x40, 236, 5, 235, 5},  // MX: column c at 239-c
        {0x80, 3, 314, 4, 314},   {0xC0, 236, 314, 235, 314},
        {0x20, 5, 3, 5, 4},       // MV: 320 columns x 240 rows, column address along physical rows
        {0x60, 5, 316, 5, 315},   // MV|MX: column c at physical row 319-c
        {0xA0, 234, 3, 234, 4},   // MV|MY: row p at physical column 239-p
    };
    for (const Case& c : cases) {
        const auto e = make(panels::st7789_240x320);
        dcs_on(*e, c.madctl);
        cmd(*e, {0x21});  // INVON on inverted glass: true colours
        dcs_window(*e, 3, 4, 5, 5);
        pixels(*e, {red565, green565});
        EXPECT_EQ(at(*e, c.x0, c.y0), red) << "MADCTL " << int{c.madctl};
        EXPECT_EQ(at(*e, c.x1, c.y1), green) << "MADCTL " << int{c.madctl};
        EXPECT_EQ(lit(*e), 2) << "MADCTL " << int{c.madctl};
        EXPECT_EQ(e->stats().pixels, 2u);
    }
}

TEST(Dcs, TheSpecsOffsetsAndMountingMirrorsPlaceTheGlass) {
    // ST7735 128x160: MX|MY addressing with Adafruit's column/row starts 2 and 1 is the viewer's top left.
    auto e = make(panels::st7735_128x160);
    dcs_on(*e, 0xC0);
    dcs_window(*e, 2, 2, 1, 1);
    pixels(*e, {red565});
    dcs_window(*e, 129, 129, 160, 160);
    pixels(*e, {green565});
    EXPECT_EQ(at(*e, 0, 0), red);
    EXPECT_EQ(at(*e, 127, 159), green);
    EXPECT_EQ(lit(*e), 2);
    // ST7789 135x240 sits at RAM (52, 40); writes outside the glass rectangle do not show.
    e = make(panels::st7789_135x240);
    dcs_on(*e, 0x00);
    cmd(*e, {0x21});
    dcs_window(*e, 52, 52, 40, 40);
    pixels(*e, {red565});
    dcs_window(*e, 186, 186, 279, 279);
    pixels(*e, {blue565});
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {white565});
    EXPECT_EQ(at(*e, 0, 0), red);
    EXPECT_EQ(at(*e, 134, 239), blue);
    EXPECT_EQ(lit(*e), 2);
}

TEST(Dcs, BgrBitSwapsRedAndBlueWhenItDiffersFromTheGlass) {
    auto e = make(panels::st7789_240x320);  // RGB glass
    dcs_on(*e, 0x08);
    cmd(*e, {0x21});
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(at(*e, 0, 0), blue);
    e = make(panels::ili9341_240x320);  // BGR glass, mounted mirrored in x: MX at rotation 0
    dcs_on(*e, 0x48);
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(at(*e, 0, 0), red);
    cmd(*e, {0x36});
    dat(*e, {0x40});
    EXPECT_EQ(at(*e, 0, 0), blue) << "MX alone: the colour order is wrong";
}

TEST(Dcs, InversionIsInvonXorTheGlass) {
    auto e = make(panels::st7789_240x320);  // IPS: inverted glass
    dcs_on(*e, 0x00);
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(at(*e, 0, 0), (Px{0, 255, 255}));
    EXPECT_EQ(at(*e, 1, 0), white) << "black RAM shows white";
    cmd(*e, {0x21});
    EXPECT_EQ(at(*e, 0, 0), red);
    cmd(*e, {0x20});
    EXPECT_EQ(at(*e, 0, 0), (Px{0, 255, 255}));
    e = make(panels::ili9341_240x320);
    dcs_on(*e, 0x48);
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {green565});
    cmd(*e, {0x21});
    EXPECT_EQ(at(*e, 0, 0), (Px{255, 0, 255}));
}

TEST(Dcs, Rgb565WidensWithRounding) {
    const auto e = make(panels::st7789_240x320);
    dcs_on(*e, 0x00);
    cmd(*e, {0x21});
    dcs_window(*e, 0, 0, 0, 0);
    dat(*e, {0x84});  // R 16, G 33, B 15, split over two writes as a driver's chunks may split it
    dat(*e, {0x2F});
    EXPECT_EQ(at(*e, 0, 0), (Px{132, 134, 123}));  // 16*255/31 = 131.6, 33*255/63 = 133.6, 15*255/31 = 123.4
}

TEST(Dcs, BlackUntilAwakeAndOn) {
    const auto e = make(panels::st7789_240x320);
    cmd(*e, {0x3A});
    dat(*e, {0x55});
    cmd(*e, {0x21});
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});  // RAM takes pixels while asleep and off
    EXPECT_EQ(lit(*e), 0);
    cmd(*e, {0x29});
    EXPECT_EQ(lit(*e), 0) << "DISPON while asleep";
    cmd(*e, {0x11});
    e->delay_ms(5);
    EXPECT_EQ(at(*e, 0, 0), red);
    cmd(*e, {0x10});
    EXPECT_EQ(lit(*e), 0) << "SLPIN";
    cmd(*e, {0x11});
    e->delay_ms(5);
    cmd(*e, {0x28});
    EXPECT_EQ(lit(*e), 0) << "DISPOFF";
}

TEST(Dcs, WindowWrapsRowByRowAndBackToItsStart) {
    const auto e = make(panels::st7789_240x320);
    dcs_on(*e, 0x00);
    cmd(*e, {0x21});
    dcs_window(*e, 10, 11, 20, 21);
    pixels(*e, {red565, green565, blue565, white565, green565});
    EXPECT_EQ(at(*e, 10, 20), green) << "the fifth pixel wrapped to the start";
    EXPECT_EQ(at(*e, 11, 20), green);
    EXPECT_EQ(at(*e, 10, 21), blue);
    EXPECT_EQ(at(*e, 11, 21), white);
    EXPECT_EQ(lit(*e), 4);
}

TEST(Dcs, SoftwareAndHardwareResetRestorePowerOnRegistersButKeepRam) {
    auto e = make(panels::st7789_240x320);
    dcs_on(*e, 0x00);
    cmd(*e, {0x21});
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    cmd(*e, {0x01});
    EXPECT_EQ(lit(*e), 0) << "SWRESET: asleep, off";
    e->delay_ms(5);
    EXPECT_TRUE(fails_with([&] { cmd(*e, {0x2C}); dat(*e, {0, 0}); }, {"RAMWR (0x2C)", "before a column/row window"}));

    e = make(panels::st7789_240x320);
    dcs_on(*e, 0x00);
    cmd(*e, {0x21});
    dcs_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    cmd(*e, {0x2A});
    dat(*e, {0, 0});  // a half-sent command is forgotten by the reset
    e->set_reset(true);
    EXPECT_TRUE(fails_with([&] { cmd(*e, {0x00}); }, {"st7789_240x320", "command 0x00 while RESET is asserted"}));
    e->set_reset(false);
    EXPECT_NO_THROW(e->finish());
    EXPECT_EQ(lit(*e), 0);
    cmd(*e, {0x11});
    e->delay_ms(5);
    cmd(*e, {0x29, 0x21});
    EXPECT_EQ(at(*e, 0, 0), red) << "RAM survives";
    dcs_window(*e, 0, 0, 0, 0);
    EXPECT_TRUE(fails_with([&] { pixels(*e, {red565}); }, {"RAMWR (0x2C)", "not 16-bit", "COLMOD 0x66"}));
}

TEST(Dcs, VendorCommandsArePerController) {
    auto e = make(panels::st7789_240x240);
    cmd(*e, {0xBB});  // VCOMS
    dat(*e, {0x20});
    cmd(*e, {0xE0});
    EXPECT_TRUE(fails_with([&] { dat(*e, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}); },
                           {"PVGAMCTRL (0xE0)", "unexpected data 0x0F", "14 parameter bytes"}));
    e = make(panels::ili9341_240x320);
    EXPECT_TRUE(fails_with([&] { cmd(*e, {0xBB}); }, {"ili9341_240x320", "byte 0", "unknown command 0xBB"}));
}

TEST(Dcs, MalformedStreamsAreErrors) {
    const PanelSpec& s = panels::st7789_240x240;
    // Pixels before a window.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dcs_on(*e, 0); cmd(*e, {0x2C}); dat(*e, {0xF8}); },
                           {"st7789_240x240: byte 7: RAMWR (0x2C) data before a column/row window was set", "CASET and RASET"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dcs_on(*e, 0); cmd(*e, {0x2A}); dat(*e, {0, 0, 0, 9}); cmd(*e, {0x2C}); dat(*e, {0xF8}); },
                           {"RAMWR (0x2C)", "RASET missing"}));
    // Truncated: at the next command, at finish().
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2A}); dat(*e, {0, 0}); cmd(*e, {0x2B}); },
                           {"st7789_240x240: byte 3: CASET (0x2A) truncated: 2 of 4 parameter bytes before RASET (0x2B)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x36}); e->finish(); },
                           {"st7789_240x240: byte 1: MADCTL (0x36) truncated: 0 of 1", "end of the stream"}));
    // Unknown command.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x00, 0xFE}); }, {"st7789_240x240: byte 1: unknown command 0xFE"}));
    // Unexpected data: after a command without parameters, beyond a command's count, before any command.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x29}); dat(*e, {0x01}); }, {"st7789_240x240", "DISPON (0x29) unexpected data 0x01"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x36}); dat(*e, {0x00, 0x00}); }, {"byte 2: MADCTL (0x36) unexpected data"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dat(*e, {0x00}); }, {"st7789_240x240: byte 0: unexpected data 0x00 before any command"}));
    // An odd number of pixel bytes: at the next command, at finish().
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dcs_on(*e, 0); dcs_window(*e, 0, 1, 0, 0); dat(*e, {1, 2, 3}); cmd(*e, {0x00}); },
                           {"st7789_240x240", "RAMWR (0x2C) ended after an odd number of pixel bytes (3)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dcs_on(*e, 0); dcs_window(*e, 0, 1, 0, 0); dat(*e, {1}); e->finish(); },
                           {"RAMWR (0x2C) ended after an odd number of pixel bytes (1)"}));
    // 18-bit pixels: the power-on COLMOD, or set so.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dcs_window(*e, 0, 0, 0, 0); dat(*e, {0}); },
                           {"st7789_240x240", "RAMWR (0x2C) data: pixel format not 16-bit (COLMOD 0x66)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x3A}); dat(*e, {0x06}); dcs_window(*e, 0, 0, 0, 0); dat(*e, {0}); },
                           {"RAMWR (0x2C)", "not 16-bit (COLMOD 0x06)"}));
    // Windows out of range, in the address space MADCTL gives.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2A}); dat(*e, {0, 0, 0, 240}); },
                           {"st7789_240x240: byte 4: CASET (0x2A) end 240 beyond the 240 columns of the address space (MADCTL 0x00)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2B}); dat(*e, {0, 0, 0x01, 0x40}); }, {"RASET (0x2B) end 320 beyond the 320 rows"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2A}); dat(*e, {0, 10, 0, 5}); }, {"CASET (0x2A) start 10 > end 5"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x36}); dat(*e, {0x20}); cmd(*e, {0x2B}); dat(*e, {0, 0, 0, 240}); },
                           {"RASET (0x2B) end 240 beyond the 240 rows of the address space (MADCTL 0x20)"}));
    EXPECT_TRUE(fails_with([&] {
        auto e = make(s);
        dcs_on(*e, 0x20);
        dcs_window(*e, 0, 319, 0, 239);  // fine with MV ...
        cmd(*e, {0x36});
        dat(*e, {0x00});  // ... not after it is cleared
        cmd(*e, {0x2C});
        dat(*e, {0});
    }, {"RAMWR (0x2C) data: window columns 0..319, rows 0..239 outside the 240x320 address space of MADCTL 0x00"}));
    // Too soon after SWRESET and SLPOUT; delays add up.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x01}); e->delay_ms(4); cmd(*e, {0x00}); },
                           {"st7789_240x240: byte 1: NOP (0x00) sent 4 ms after SWRESET (0x01), needs 5 ms"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x11}); e->delay_ms(2); cmd(*e, {0x3A}); },
                           {"COLMOD (0x3A) sent 2 ms after SLPOUT (0x11), needs 5 ms"}));
    EXPECT_NO_THROW({
        auto e = make(s);
        cmd(*e, {0x11});
        e->delay_ms(2);
        e->delay_ms(3);
        cmd(*e, {0x3A});
    });
    // Vertical scrolling is not supported.
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x37}); dat(*e, {0x00, 0x50}); }, {"VSCSAD (0x37) scroll start 80 not supported"}));
    EXPECT_NO_THROW({
        auto e = make(s);
        cmd(*e, {0x37});
        dat(*e, {0x00, 0x00});
    });
}

TEST(Dcs, StatisticsCountBytesPixelsAndCalls) {
    const auto e = make(panels::st7789_240x320);
    dcs_on(*e, 0x00);
    dcs_window(*e, 0, 1, 0, 0);
    pixels(*e, {red565, green565});
    EXPECT_EQ(e->stats().command_bytes, 7u);
    EXPECT_EQ(e->stats().data_bytes, 2u + 8u + 4u);
    EXPECT_EQ(e->stats().pixels, 2u);
    EXPECT_EQ(e->stats().writes, 12u);
    const std::uint64_t received = e->bytes_received();
    e->reset_stats();
    EXPECT_EQ(e->stats().command_bytes + e->stats().data_bytes + e->stats().pixels + e->stats().writes, 0u);
    EXPECT_EQ(e->bytes_received(), received) << "error offsets count from construction";
}

// ---- SSD1351 -----------------------------------------------------------------------------------------------
// ssd1351_128x128: BGR glass mounted mirrored in y, so rotation 0 uses COM remap and colour order C-B-A.

namespace {

void ssd1351_window(PanelEmulator& e, int c0, int c1, int r0, int r1) {
    const auto b = [](int v) { return static_cast<std::uint8_t>(v); };
    cmd(e, {0x15});
    dat(e, {b(c0), b(c1)});
    cmd(e, {0x75});
    dat(e, {b(r0), b(r1)});
    cmd(e, {0x5C});
}
std::unique_ptr<PanelEmulator> ssd1351_on(std::uint8_t remap) {
    auto e = make(panels::ssd1351_128x128);
    cmd(*e, {0xA0});
    dat(*e, {remap});
    cmd(*e, {0xAF});
    return e;
}

}  // namespace

TEST(Ssd1351, HorizontalAndVerticalIncrement) {
    auto e = ssd1351_on(0x44);
    ssd1351_window(*e, 0, 1, 0, 1);
    pixels(*e, {red565, green565, blue565});
    EXPECT_EQ(at_physical(*e, 0, 0), red);
    EXPECT_EQ(at_physical(*e, 1, 0), green);
    EXPECT_EQ(at_physical(*e, 0, 1), blue);
    EXPECT_EQ(at(*e, 0, 127), red) << "mounted mirrored in y";
    e = ssd1351_on(0x45);
    ssd1351_window(*e, 0, 1, 0, 1);
    pixels(*e, {red565, green565, blue565, white565, red565});
    EXPECT_EQ(at_physical(*e, 0, 0), red) << "wrapped";
    EXPECT_EQ(at_physical(*e, 0, 1), green);
    EXPECT_EQ(at_physical(*e, 1, 0), blue);
    EXPECT_EQ(at_physical(*e, 1, 1), white);
    EXPECT_EQ(lit(*e), 4);
}

TEST(Ssd1351, ColumnRemapComRemapAndStartLine) {
    auto e = ssd1351_on(0x46);
    ssd1351_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(at_physical(*e, 127, 0), red);
    e = ssd1351_on(0x54);  // COM remap on the y-mirrored glass: row address 0 at the viewer's top
    ssd1351_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(at_physical(*e, 0, 127), red);
    EXPECT_EQ(at(*e, 0, 0), red);
    e = ssd1351_on(0x44);
    cmd(*e, {0xA1});
    dat(*e, {10});
    ssd1351_window(*e, 0, 0, 10, 10);
    pixels(*e, {red565});
    ssd1351_window(*e, 1, 1, 5, 5);
    pixels(*e, {green565});
    EXPECT_EQ(at_physical(*e, 0, 0), red) << "RAM row 10 at display row 0";
    EXPECT_EQ(at_physical(*e, 1, 123), green) << "RAM row 5 at display row (5 - 10) mod 128";
    cmd(*e, {0xA1});
    dat(*e, {128});  // Adafruit's start line at rotation 0: 128, the same as 0
    EXPECT_EQ(at_physical(*e, 0, 10), red);
}

TEST(Ssd1351, ColourOrderDisplayModesAndPower) {
    auto e = make(panels::ssd1351_128x128);
    cmd(*e, {0xA0});
    dat(*e, {0x40});  // A-B-C order on BGR glass
    ssd1351_window(*e, 0, 0, 0, 0);
    pixels(*e, {red565});
    EXPECT_EQ(lit(*e), 0) << "before DISPLAYON";
    cmd(*e, {0xAF});
    EXPECT_EQ(at_physical(*e, 0, 0), blue);
    cmd(*e, {0xA0});
    dat(*e, {0x44});
    EXPECT_EQ(at_physical(*e, 0, 0), red);
    cmd(*e, {0xA7});
    EXPECT_EQ(at_physical(*e, 0, 0), (Px{0, 255, 255}));
    EXPECT_EQ(at_physical(*e, 1, 0), white);
    cmd(*e, {0xA5});
    EXPECT_EQ(lit(*e), 128 * 128);
    EXPECT_EQ(at_physical(*e, 0, 0), white);
    cmd(*e, {0xA4});
    EXPECT_EQ(lit(*e), 0);
    cmd(*e, {0xA6});
    EXPECT_EQ(lit(*e), 1);
    cmd(*e, {0xAE});
    EXPECT_EQ(lit(*e), 0);
}

TEST(Ssd1351, MalformedStreamsAreErrors) {
    const PanelSpec& s = panels::ssd1351_128x128;
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15}); dat(*e, {0, 1}); cmd(*e, {0x5C}); dat(*e, {0}); },
                           {"ssd1351_128x128: byte 4: WRITERAM (0x5C) data before a window was set (SETROW (0x75) missing"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xA0}); dat(*e, {0x00}); ssd1351_window(*e, 0, 0, 0, 0); dat(*e, {0}); },
                           {"ssd1351_128x128", "WRITERAM (0x5C) data: remap 0x00 does not select 65k colours"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xA0}); dat(*e, {0x80}); ssd1351_window(*e, 0, 0, 0, 0); dat(*e, {0}); },
                           {"WRITERAM (0x5C)", "remap 0x80"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15}); dat(*e, {0}); cmd(*e, {0x75}); },
                           {"ssd1351_128x128: byte 2: SETCOLUMN (0x15) truncated: 1 of 2 parameter bytes before SETROW (0x75)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xC1}); dat(*e, {1, 2}); e->finish(); }, {"CONTRASTABC (0xC1) truncated: 2 of 3", "end of the stream"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2A}); }, {"ssd1351_128x128: byte 0: unknown command 0x2A"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xAF}); dat(*e, {0}); }, {"ssd1351_128x128", "DISPLAYON (0xAF) unexpected data 0x00"}));
    EXPECT_TRUE(fails_with([&] { auto e = ssd1351_on(0x44); ssd1351_window(*e, 0, 1, 0, 0); dat(*e, {1, 2, 3}); cmd(*e, {0xAF}); },
                           {"ssd1351_128x128", "WRITERAM (0x5C) ended after an odd number of pixel bytes (3)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15}); dat(*e, {0, 128}); }, {"SETCOLUMN (0x15) end 128 beyond the 128 columns"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x75}); dat(*e, {9, 8}); }, {"SETROW (0x75) start 9 > end 8"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xA2}); dat(*e, {5}); }, {"DISPLAYOFFSET (0xA2) offset 5 not supported"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xFD}); dat(*e, {0x16}); cmd(*e, {0xAF}); },
                           {"DISPLAYON (0xAF) sent while the command lock is set"}));
    EXPECT_NO_THROW({
        auto e = make(s);
        cmd(*e, {0xFD});
        dat(*e, {0x16});
        cmd(*e, {0xFD});
        dat(*e, {0x12});
        cmd(*e, {0xAF});
    });
}

// ---- SSD1306 -----------------------------------------------------------------------------------------------
// ssd1306_128x64: mounted mirrored in x and y (rotation 0 uses segment remap A1 and COM scan C8).

namespace {

std::unique_ptr<PanelEmulator> ssd1306_on(const PanelSpec& spec = panels::ssd1306_128x64) {
    auto e = make(spec);
    cmd(*e, {0x8D, 0x14, 0xAF});
    return e;
}

}  // namespace

TEST(Ssd1306, HorizontalAddressing) {
    const auto e = ssd1306_on();
    cmd(*e, {0x20, 0x00, 0x21, 0, 1, 0x22, 0, 1});
    dat(*e, {0x01, 0x02, 0x04, 0x80});  // bit 0 the top row of its page
    EXPECT_EQ(at_physical(*e, 0, 0), white);
    EXPECT_EQ(at_physical(*e, 1, 1), white);
    EXPECT_EQ(at_physical(*e, 0, 10), white);
    EXPECT_EQ(at_physical(*e, 1, 15), white);
    EXPECT_EQ(lit(*e), 4);
    EXPECT_EQ(e->stats().pixels, 32u);
    dat(*e, {0x00});
    EXPECT_EQ(at_physical(*e, 0, 0), black) << "wrapped to the window's start";
    EXPECT_EQ(lit(*e), 3);
}

TEST(Ssd1306, VerticalAddressing) {
    const auto e = ssd1306_on();
    cmd(*e, {0x20, 0x01, 0x21, 0, 1, 0x22, 0, 1});
    dat(*e, {0x01, 0x02, 0x04, 0x80});
    EXPECT_EQ(at_physical(*e, 0, 0), white);
    EXPECT_EQ(at_physical(*e, 0, 9), white);
    EXPECT_EQ(at_physical(*e, 1, 2), white);
    EXPECT_EQ(at_physical(*e, 1, 15), white);
    EXPECT_EQ(lit(*e), 4);
}

TEST(Ssd1306, PageAddressingStaysInItsPage) {
    const auto e = ssd1306_on();
    cmd(*e, {0x20, 0x02, 0xB3, 0x0F, 0x17});  // page 3, column 0x7F
    dat(*e, {0x01, 0x01, 0x01});
    EXPECT_EQ(at_physical(*e, 127, 24), white);
    EXPECT_EQ(at_physical(*e, 0, 24), white) << "wrapped to column 0 of the same page";
    EXPECT_EQ(at_physical(*e, 1, 24), white);
    EXPECT_EQ(lit(*e), 3);
}

TEST(Ssd1306, SegmentRemapComScanStartLineAndOffset) {
    auto e = ssd1306_on();
    cmd(*e, {0xA1, 0x20, 0x00, 0x21, 0, 0, 0x22, 0, 0});
    dat(*e, {0x01});
    EXPECT_EQ(at_physical(*e, 127, 0), white);
    EXPECT_EQ(at(*e, 0, 63), white) << "the mirrored mounting brings it back to the left";
    cmd(*e, {0xC8});
    EXPECT_EQ(at_physical(*e, 127, 63), white) << "COM scan remap acts on the picture at once";
    EXPECT_EQ(at(*e, 0, 0), white) << "A1 + C8: rotation 0 on this glass";
    e = ssd1306_on();
    cmd(*e, {0x20, 0x00, 0x21, 0, 0, 0x22, 0, 0});
    dat(*e, {0x04});  // RAM row 2
    cmd(*e, {0x41});
    EXPECT_EQ(at_physical(*e, 0, 1), white) << "start line 1";
    cmd(*e, {0xD3, 0x01});
    EXPECT_EQ(at_physical(*e, 0, 0), white) << "start line 1 + offset 1";
    EXPECT_EQ(lit(*e), 1);
}

TEST(Ssd1306, VisibleOnlyWithDisplayOnAndChargePump) {
    auto e = make(panels::ssd1306_128x64);
    cmd(*e, {0x20, 0x00, 0x21, 0, 0, 0x22, 0, 0});
    dat(*e, {0x01});
    cmd(*e, {0xAF});
    EXPECT_EQ(lit(*e), 0) << "on without the charge pump";
    cmd(*e, {0x8D, 0x14});
    EXPECT_EQ(lit(*e), 1);
    cmd(*e, {0xA7});
    EXPECT_EQ(lit(*e), 128 * 64 - 1);
    cmd(*e, {0xA6, 0xA5});
    EXPECT_EQ(lit(*e), 128 * 64);
    cmd(*e, {0xA4, 0x8D, 0x10});
    EXPECT_EQ(lit(*e), 0) << "charge pump off";
    cmd(*e, {0x8D, 0x14, 0xAE});
    EXPECT_EQ(lit(*e), 0) << "display off";
}

TEST(Ssd1306, ShortGlassDrivesFourOfEightPages) {
    // A 128x32 module has the controller's whole RAM (8 pages) and multiplexes 32 rows of it.
    const auto e = ssd1306_on(panels::ssd1306_128x32);
    cmd(*e, {0xA8, 0x1F, 0x20, 0x00, 0x21, 0, 127, 0x22, 0, 3});
    const std::vector<std::uint8_t> frame(512, 0xFF);
    e->write(Dc::data, frame.data(), frame.size());
    EXPECT_EQ(lit(*e), 128 * 32);
    // Pages 4..7 exist but are not shown: clearing them changes nothing, clearing page 0 does.
    cmd(*e, {0x22, 4, 7});
    const std::vector<std::uint8_t> zeros(512, 0x00);
    e->write(Dc::data, zeros.data(), zeros.size());
    EXPECT_EQ(lit(*e), 128 * 32);
    cmd(*e, {0x22, 0, 0});
    e->write(Dc::data, zeros.data(), 128);
    EXPECT_EQ(lit(*e), 128 * 24);
    EXPECT_TRUE(fails_with([&] { cmd(*ssd1306_on(panels::ssd1306_128x32), {0x22, 0, 8}); }, {"ssd1306_128x32", "PAGEADDR (0x22) end 8 beyond the 8 pages"}));
}

TEST(Ssd1306, MalformedStreamsAreErrors) {
    const PanelSpec& s = panels::ssd1306_128x64;
    EXPECT_TRUE(fails_with([&] { auto e = ssd1306_on(); dat(*e, {0xFF}); },
                           {"ssd1306_128x64: byte 3: GDDRAM data before a window", "PAGESTART (0xB0-0xB7)"}));
    EXPECT_TRUE(fails_with([&] { auto e = ssd1306_on(); cmd(*e, {0xB0, 0x00}); dat(*e, {0xFF}); }, {"GDDRAM data before a window", "SETHIGHCOLUMN (0x10-0x1F)"}));
    EXPECT_TRUE(fails_with([&] { auto e = ssd1306_on(); cmd(*e, {0x20, 0x00, 0x21, 0, 127}); dat(*e, {0xFF}); },
                           {"GDDRAM data before a window", "PAGEADDR (0x22)"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x21, 0}); dat(*e, {0xFF}); },
                           {"ssd1306_128x64: byte 2: COLUMNADDR (0x21) truncated: 1 of 2 parameter bytes before RAM data"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xAE, 0x81}); e->finish(); }, {"ssd1306_128x64: byte 2: SETCONTRAST (0x81) truncated: 0 of 1", "end of the stream"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x26}); }, {"ssd1306_128x64: byte 0: unknown command 0x26"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x21, 0, 128}); }, {"COLUMNADDR (0x21) end 128 beyond the 128 columns"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x22, 2, 1}); }, {"PAGEADDR (0x22) start 2 > end 1"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x20, 0x03}); }, {"MEMORYMODE (0x20) mode 0x03"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x8D, 0x15}); }, {"CHARGEPUMP (0x8D) value 0x15"}));
    EXPECT_TRUE(fails_with([&] { auto e = ssd1306_on(); cmd(*e, {0x20, 0x02, 0xB0, 0x00, 0x18}); dat(*e, {0xFF}); },
                           {"GDDRAM data at column 128", "beyond the 128 columns"}));
}

// ---- SSD0323 -----------------------------------------------------------------------------------------------

namespace {

std::unique_ptr<PanelEmulator> ssd0323_on(std::uint8_t remap) {
    auto e = make(panels::ssd0323_128x64);
    cmd(*e, {0xA0, remap, 0xAF});
    return e;
}
Px grey(int n) { return {n * 17, n * 17, n * 17}; }

}  // namespace

TEST(Ssd0323, NibbleOrderAndRemaps) {
    auto e = ssd0323_on(0x00);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF3});
    EXPECT_EQ(at(*e, 0, 0), grey(15)) << "the high nibble is the left pixel";
    EXPECT_EQ(at(*e, 1, 0), grey(3));
    EXPECT_EQ(e->stats().pixels, 2u);
    e = ssd0323_on(0x02);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF3});
    EXPECT_EQ(at(*e, 0, 0), grey(3));
    EXPECT_EQ(at(*e, 1, 0), grey(15));
    e = ssd0323_on(0x01);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF3});
    EXPECT_EQ(at(*e, 126, 0), grey(15)) << "byte column 0 at 63, nibbles as they were";
    EXPECT_EQ(at(*e, 127, 0), grey(3));
    e = ssd0323_on(0x03);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF3});
    EXPECT_EQ(at(*e, 127, 0), grey(15)) << "column and nibble remap: a mirror in x";
    EXPECT_EQ(at(*e, 126, 0), grey(3));
    e = ssd0323_on(0x10);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF3});
    EXPECT_EQ(at(*e, 0, 63), grey(15));
    EXPECT_EQ(lit(*e), 2);
}

TEST(Ssd0323, IncrementWrapAndInvisibleRows) {
    auto e = ssd0323_on(0x04);
    cmd(*e, {0x15, 0, 1, 0x75, 0, 1});
    dat(*e, {0x10, 0x20, 0x30, 0x40});
    EXPECT_EQ(at(*e, 0, 0), grey(1));
    EXPECT_EQ(at(*e, 0, 1), grey(2)) << "vertical increment: down the rows first";
    EXPECT_EQ(at(*e, 2, 0), grey(3));
    EXPECT_EQ(at(*e, 2, 1), grey(4));
    e = ssd0323_on(0x00);
    cmd(*e, {0x15, 0, 1, 0x75, 0, 0});
    dat(*e, {0x10, 0x20, 0x30});
    EXPECT_EQ(at(*e, 0, 0), grey(3)) << "wrapped";
    EXPECT_EQ(at(*e, 2, 0), grey(2));
    cmd(*e, {0x75, 70, 79});
    dat(*e, {0xFF});
    EXPECT_EQ(lit(*e), 2) << "rows 64..79 are not shown";
}

TEST(Ssd0323, BlackUntilOnAndInverse) {
    const auto e = make(panels::ssd0323_128x64);
    cmd(*e, {0x15, 0, 0, 0x75, 0, 0});
    dat(*e, {0xF0});
    EXPECT_EQ(lit(*e), 0);
    cmd(*e, {0xAF});
    EXPECT_EQ(lit(*e), 1);
    cmd(*e, {0xA7});
    EXPECT_EQ(at(*e, 0, 0), black);
    EXPECT_EQ(at(*e, 5, 5), white);
    cmd(*e, {0xA4, 0xAE});
    EXPECT_EQ(lit(*e), 0);
}

TEST(Ssd0323, MalformedStreamsAreErrors) {
    const PanelSpec& s = panels::ssd0323_128x64;
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15, 0, 63}); dat(*e, {0}); },
                           {"ssd0323_128x64: byte 3: RAM data before a window was set (SETROW (0x75) missing"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); dat(*e, {0}); }, {"ssd0323_128x64", "SETCOLUMN (0x15) and SETROW (0x75) missing"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15, 0}); dat(*e, {0}); }, {"ssd0323_128x64: byte 2: SETCOLUMN (0x15) truncated: 1 of 2", "before RAM data"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0xB8, 1, 2, 3}); e->finish(); }, {"GREYTABLE (0xB8) truncated: 3 of 8", "end of the stream"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x2A}); }, {"ssd0323_128x64: byte 0: unknown command 0x2A"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x15, 0, 64}); }, {"SETCOLUMN (0x15) end 64 beyond the 64 byte columns"}));
    EXPECT_TRUE(fails_with([&] { auto e = make(s); cmd(*e, {0x75, 0, 80}); }, {"SETROW (0x75) end 80 beyond the 80 rows"}));
}
