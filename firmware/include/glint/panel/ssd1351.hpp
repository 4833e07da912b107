// glint/panel/ssd1351.hpp — the SSD1351 128x128 RGB OLED (Solomon command set, 65k colours).
//
// Conventions
//   - Commands with D/C low, parameters and pixels with D/C high; pixels RGB565 big-endian, as on MIPI-DCS.
//   - Rotation is the remap register 0xA0: bit 1 mirrors columns, bit 4 the COM scan (rows), bit 0 makes the
//     address pointer move down first (the transpose at 90/270: the stream stays row-major in logical
//     order), bit 2 is the colour order; 65k colour mode (bits 7:6 = 01) and COM split (bit 5) always.
//   - init(): RES# pulse (the controller has no software reset), the script, remap, start line 0, display on.
//     write(): 0x15 column window, 0x75 row window, 0x5C and the pixels.
//   - Costs: a window is 7 bytes; a pixel 2.
#pragma once

#include <cstdint>

#include "glint/panel/driver.hpp"
#include "glint/panel/encode.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/window.hpp"

namespace glint::panel {

template <typename Bus>
class Ssd1351 : public detail::DriverBase<Ssd1351<Bus>> {
    using Base = detail::DriverBase<Ssd1351<Bus>>;
    using Base::spec_, Base::map_, Base::scratch_;

public:
    using Base::write;
    static constexpr Wire wire = Wire::rgb565;
    static constexpr int window_bytes = 7;  // 0x15 + 2, 0x75 + 2, 0x5C

    constexpr explicit Ssd1351(const PanelSpec& spec, Rotation rotation = Rotation::r0) : Base(spec, rotation, spec.ram_width, spec.ram_height) {}

    constexpr int align_x() const { return 1; }
    constexpr int align_y() const { return 1; }

    constexpr std::uint8_t remap() const {
        return static_cast<std::uint8_t>(0x60 | (map_.rows.mirror ? 0x10 : 0) | (spec_->bgr ? 0x04 : 0) |
                                         (map_.columns.mirror ? 0x02 : 0) | (map_.transpose ? 0x01 : 0));
    }

    constexpr void init(Bus& bus) const {
        hardware_reset(bus);
        run_script(bus, spec_->init, spec_->init_size, true);
        detail::command(bus, scratch_, 0xA0, {remap()}, true);
        detail::command(bus, scratch_, 0xA1, {0x00}, true);  // start line
        detail::command(bus, scratch_, 0xAF, {}, true);      // display on
    }

    template <typename Format>
    constexpr void write(Bus& bus, const FrameView<Format>& src, int first_row, const Rect& r) const {
        if (r.empty()) return;
        // Transposed, logical u runs down the rows and v along the columns.
        const int cu = map_.transpose ? r.y : r.x, cn = map_.transpose ? r.height : r.width;
        const int ru = map_.transpose ? r.x : r.y, rn = map_.transpose ? r.width : r.height;
        const int c0 = cu + map_.columns.offset, r0 = ru + map_.rows.offset;
        detail::command(bus, scratch_, 0x15, {static_cast<std::uint8_t>(c0), static_cast<std::uint8_t>(c0 + cn - 1)}, true);
        detail::command(bus, scratch_, 0x75, {static_cast<std::uint8_t>(r0), static_cast<std::uint8_t>(r0 + rn - 1)}, true);
        detail::command(bus, scratch_, 0x5C, {}, true);
        detail::stream_rgb565(bus, scratch_, src, first_row, r);
    }
};

}  // namespace glint::panel
