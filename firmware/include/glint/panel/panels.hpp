// glint/panel/panels.hpp — the panels glint drives, as data: controller family, glass geometry, colour
// facts and the init script. Drivers (dcs.hpp, ssd1306.hpp, ssd1351.hpp, ssd0323.hpp) read it; so do the
// simulator's emulators, which rebuild what the glass shows from the bytes alone.
//
// Conventions
//   - Physical coordinates: the controller's RAM, column px in [0, ram_width), row py in [0, ram_height),
//     as addressed with every remap/MADCTL bit clear. The glass shows the RAM rectangle at (x_offset,
//     y_offset) of size glass_width x glass_height.
//   - The viewer's picture: the glass as a person sees it. `mirror_x`/`mirror_y` say the glass is mounted so
//     that RAM column 0 (row 0) appears at the right (bottom) edge: the driver sets the matching mirror bits
//     at rotation 0 (MADCTL MX/MY on MIPI-DCS, column/COM remap on Solomon controllers) to show it upright.
//     Rotation k turns the picture by k x 90 degrees counter-clockwise; at 90 and 270 width and height swap.
//   - Colour facts of the glass: `bgr` (its subpixels are in B-G-R order: the controller must be told so, or
//     red and blue swap) and `inverted` (IPS glass on ST7789 shows inverted colours unless INVON is sent).
//   - Init scripts are bytes: command, n (parameter count; +0x80 when a delay follows), n parameters, and
//     with 0x80 a delay in milliseconds as two bytes, little-endian. The driver adds what depends on the
//     run-time choice (rotation, colour order, inversion, display on) after it. Script values are those of
//     the Linux and Adafruit drivers cited in DISPLAYS.md; delays are the datasheet minimums they use.
//   - On Solomon OLEDs the COM remap mirrors within the rows multiplexed (the glass's height), not the RAM's:
//     an SSD1306 128x32 has 8 pages of RAM and drives 4; an SSD0323 has 80 rows and drives 64.
//   - Offsets are physical; a driver's address offsets at other rotations follow from them. The ST7735 ones are
//     Adafruit's column/row starts (given for MX|MY addressing) turned physical: 128x128 sits at rows 31..158.
//     Which of several modules with one controller a user has (BGR or not, inverted or not) is
//     module-specific: the specs follow the common breakouts, and a user's own spec is one more constant.
//   - Costs: rodata only, 11 to 70 bytes of script per panel; a firmware image keeps the panels it names.
#pragma once

#include <cstdint>

namespace glint::panel {

enum class Controller : std::uint8_t {
    mipi_dcs,  // ST7789, ILI9341, ST7735: CASET/RASET/RAMWR/MADCTL, parameters with D/C high
    ssd1351,   // Solomon RGB OLED: 0x15/0x75 windows, 0x5C write, remap 0xA0; parameters with D/C high
    ssd1306,   // Solomon mono OLED: pages of 8 rows, 1 bit per pixel; parameters with D/C low
    ssd0323,   // Solomon 16-grey OLED: 2 pixels per byte; parameters with D/C low
};

// What a pixel is on the wire.
enum class Wire : std::uint8_t {
    rgb565,  // 2 bytes, big-endian: R4..R0 G5..G3, G2..G0 B4..B0
    grey4,   // 4 bits, two pixels per byte, the left one in the high nibble
    mono,    // 1 bit, a byte is 8 rows of one column (a page), bit 0 the top row
};

enum class Rotation : std::uint8_t { r0 = 0, r90 = 1, r180 = 2, r270 = 3 };

struct PanelSpec {
    const char* name;
    Controller controller;
    std::uint16_t glass_width, glass_height;  // rotation 0
    std::uint16_t ram_width, ram_height;
    std::uint16_t x_offset, y_offset;
    bool mirror_x, mirror_y;
    bool bgr, inverted;
    std::uint32_t max_spi_hz;  // the rated clock the README's frame rates use
    const std::uint8_t* init;
    std::uint16_t init_size;
};

constexpr Wire wire_of(Controller c) {
    return c == Controller::ssd1306 ? Wire::mono : c == Controller::ssd0323 ? Wire::grey4 : Wire::rgb565;
}
// Wire bytes of w x h pixels (h a multiple of 8 for mono, w even for grey4).
constexpr std::uint32_t wire_bytes(Wire w, int width, int height) {
    const auto n = static_cast<std::uint32_t>(width) * static_cast<std::uint32_t>(height);
    return w == Wire::rgb565 ? 2 * n : w == Wire::grey4 ? n / 2 : n / 8;
}

namespace scripts {
inline constexpr std::uint8_t delay = 0x80;

// ST7789: SWRESET, SLPOUT (120 ms before the next sleep command), 16-bit colour, normal mode.
inline constexpr std::uint8_t st7789[] = {
    0x01, delay, 150, 0,         // SWRESET
    0x11, delay, 120, 0,         // SLPOUT
    0x3A, 1 | delay, 0x55, 10, 0,  // COLMOD: 16 bits per pixel
    0x13, delay, 10, 0,          // NORON
};

// ILI9341: the Linux driver's power, gamma and timing values (drm/tiny/ili9341.c).
inline constexpr std::uint8_t ili9341[] = {
    0x01, delay, 5, 0,  // SWRESET
    0x28, 0,            // DISPOFF
    0xCF, 3, 0x00, 0xC1, 0x30,
    0xED, 4, 0x64, 0x03, 0x12, 0x81,
    0xE8, 3, 0x85, 0x00, 0x78,
    0xCB, 5, 0x39, 0x2C, 0x00, 0x34, 0x02,
    0xF7, 1, 0x20,
    0xEA, 2, 0x00, 0x00,
    0xC0, 1, 0x23,  // PWCTRL1
    0xC1, 1, 0x10,  // PWCTRL2
    0xC5, 2, 0x3E, 0x28,
    0xC7, 1, 0x86,
    0x3A, 1, 0x05,  // COLMOD: 16 bits per pixel
    0xB1, 2, 0x00, 0x1B,
    0xF2, 1, 0x00,
    0x26, 1, 0x01,  // GAMSET
    0xE0, 15, 0x0F, 0x31, 0x2B, 0x0C, 0x0E, 0x08, 0x4E, 0xF1, 0x37, 0x07, 0x10, 0x03, 0x0E, 0x09, 0x00,
    0xE1, 15, 0x00, 0x0E, 0x14, 0x03, 0x11, 0x07, 0x31, 0xC1, 0x48, 0x08, 0x0F, 0x0C, 0x31, 0x36, 0x0F,
    0xB7, 1, 0x07,
    0xB6, 4, 0x08, 0x82, 0x27, 0x00,
    0x11, delay, 100, 0,  // SLPOUT
};

// ST7735R: the Linux driver's values (drm/sitronix/st7735r.c); SLPOUT needs 500 ms on this part.
inline constexpr std::uint8_t st7735[] = {
    0x01, delay, 150, 0,  // SWRESET
    0x11, delay, 0xF4, 1, // SLPOUT, 500 ms
    0xB1, 3, 0x01, 0x2C, 0x2D,
    0xB2, 3, 0x01, 0x2C, 0x2D,
    0xB3, 6, 0x01, 0x2C, 0x2D, 0x01, 0x2C, 0x2D,
    0xB4, 1, 0x07,
    0xC0, 3, 0xA2, 0x02, 0x84,
    0xC1, 1, 0xC5,
    0xC2, 2, 0x0A, 0x00,
    0xC3, 2, 0x8A, 0x2A,
    0xC4, 2, 0x8A, 0xEE,
    0xC5, 1, 0x0E,
    0x3A, 1, 0x05,  // COLMOD: 16 bits per pixel
    0xE0, 16, 0x02, 0x1C, 0x07, 0x12, 0x37, 0x32, 0x29, 0x2D, 0x29, 0x25, 0x2B, 0x39, 0x00, 0x01, 0x03, 0x10,
    0xE1, 16, 0x03, 0x1D, 0x07, 0x06, 0x2E, 0x2C, 0x29, 0x2D, 0x2E, 0x2E, 0x37, 0x3F, 0x00, 0x00, 0x02, 0x10,
    0x13, delay, 10, 0,  // NORON
};

// SSD1351: Adafruit's init list (unlock, clocks, voltages); no software reset exists, the driver pulses RES#.
inline constexpr std::uint8_t ssd1351[] = {
    0xFD, 1, 0x12,        // command lock: unlock
    0xFD, 1, 0xB1,        // make A2, B1, B3, BB, BE, C1 accessible
    0xAE, 0,              // display off
    0xB3, 1, 0xF1,        // clock divider
    0xCA, 1, 0x7F,        // mux ratio 128
    0xA2, 1, 0x00,        // display offset
    0xB5, 1, 0x00,        // GPIO
    0xAB, 1, 0x01,        // internal VDD regulator
    0xB1, 1, 0x32,        // precharge
    0xBE, 1, 0x05,        // VCOMH
    0xA6, 0,              // normal display
    0xC1, 3, 0xC8, 0x80, 0xC8,  // contrast A, B, C
    0xC7, 1, 0x0F,        // master contrast
    0xB4, 3, 0xA0, 0xB5, 0x55,  // VSL
    0xB6, 1, 0x01,        // precharge 2
};

// SSD1306 128x64 with the internal charge pump (Adafruit's begin()); horizontal addressing.
inline constexpr std::uint8_t ssd1306_128x64[] = {
    0xAE, 0, 0xD5, 1, 0x80, 0xA8, 1, 0x3F, 0xD3, 1, 0x00, 0x40, 0, 0x8D, 1, 0x14, 0x20, 1, 0x00,
    0xDA, 1, 0x12, 0x81, 1, 0xCF, 0xD9, 1, 0xF1, 0xDB, 1, 0x40, 0xA4, 0, 0xA6, 0, 0x2E, 0,
};
inline constexpr std::uint8_t ssd1306_128x32[] = {
    0xAE, 0, 0xD5, 1, 0x80, 0xA8, 1, 0x1F, 0xD3, 1, 0x00, 0x40, 0, 0x8D, 1, 0x14, 0x20, 1, 0x00,
    0xDA, 1, 0x02, 0x81, 1, 0x8F, 0xD9, 1, 0xF1, 0xDB, 1, 0x40, 0xA4, 0, 0xA6, 0, 0x2E, 0,
};

// SSD0323 (OSRAM Pictiva 128x64): contrast, current, multiplex 64, DC-DC, phase, clock, voltages; typical
// module values. QEMU's model accepts and ignores all of them.
inline constexpr std::uint8_t ssd0323[] = {
    0xAE, 0, 0x81, 1, 0x33, 0x86, 0, 0xA1, 1, 0x00, 0xA2, 1, 0x00, 0xA8, 1, 0x3F, 0xAD, 1, 0x02,
    0xB1, 1, 0x22, 0xB3, 1, 0x91, 0xBC, 1, 0x0F, 0xBE, 1, 0x0E, 0xBF, 1, 0x02, 0xA4, 0,
};
}  // namespace scripts

// name, controller, glass w x h, RAM w x h, offset, mirror x/y, bgr, inverted, rated SPI clock, script.
inline constexpr PanelSpec st7789_240x240{"st7789_240x240", Controller::mipi_dcs, 240, 240, 240, 320, 0, 0, false, false, false, true,
                                          62'500'000, scripts::st7789, sizeof scripts::st7789};
inline constexpr PanelSpec st7789_240x320{"st7789_240x320", Controller::mipi_dcs, 240, 320, 240, 320, 0, 0, false, false, false, true,
                                          62'500'000, scripts::st7789, sizeof scripts::st7789};
inline constexpr PanelSpec st7789_135x240{"st7789_135x240", Controller::mipi_dcs, 135, 240, 240, 320, 52, 40, false, false, false, true,
                                          62'500'000, scripts::st7789, sizeof scripts::st7789};
inline constexpr PanelSpec ili9341_240x320{"ili9341_240x320", Controller::mipi_dcs, 240, 320, 240, 320, 0, 0, true, false, true, false,
                                           10'000'000, scripts::ili9341, sizeof scripts::ili9341};
inline constexpr PanelSpec st7735_128x160{"st7735_128x160", Controller::mipi_dcs, 128, 160, 132, 162, 2, 1, true, true, false, false,
                                          15'150'000, scripts::st7735, sizeof scripts::st7735};
inline constexpr PanelSpec st7735_128x128{"st7735_128x128", Controller::mipi_dcs, 128, 128, 132, 162, 2, 31, true, true, false, false,
                                          15'150'000, scripts::st7735, sizeof scripts::st7735};
inline constexpr PanelSpec st7735_80x160{"st7735_80x160", Controller::mipi_dcs, 80, 160, 132, 162, 26, 1, true, true, true, true,
                                         15'150'000, scripts::st7735, sizeof scripts::st7735};
inline constexpr PanelSpec ssd1351_128x128{"ssd1351_128x128", Controller::ssd1351, 128, 128, 128, 128, 0, 0, false, true, true, false,
                                           20'000'000, scripts::ssd1351, sizeof scripts::ssd1351};
inline constexpr PanelSpec ssd1306_128x64{"ssd1306_128x64", Controller::ssd1306, 128, 64, 128, 64, 0, 0, true, true, false, false,
                                          10'000'000, scripts::ssd1306_128x64, sizeof scripts::ssd1306_128x64};
inline constexpr PanelSpec ssd1306_128x32{"ssd1306_128x32", Controller::ssd1306, 128, 32, 128, 64, 0, 0, true, true, false, false,
                                          10'000'000, scripts::ssd1306_128x32, sizeof scripts::ssd1306_128x32};
inline constexpr PanelSpec ssd0323_128x64{"ssd0323_128x64", Controller::ssd0323, 128, 64, 128, 80, 0, 0, false, false, false, false,
                                          10'000'000, scripts::ssd0323, sizeof scripts::ssd0323};

inline constexpr const PanelSpec* all_panels[] = {&st7789_240x240, &st7789_240x320, &st7789_135x240, &ili9341_240x320,
                                                  &st7735_128x160, &st7735_128x128, &st7735_80x160,  &ssd1351_128x128,
                                                  &ssd1306_128x64, &ssd1306_128x32, &ssd0323_128x64};

}  // namespace glint::panel
