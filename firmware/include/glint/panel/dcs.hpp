// glint/panel/dcs.hpp — MIPI-DCS panels (ST7789, ILI9341, ST7735): one driver, the panels differ in data.
//
// Conventions
//   - Commands with D/C low, their parameters and pixels with D/C high. Pixels are RGB565 big-endian
//     (COLMOD 0x55/0x05 in the init scripts).
//   - Rotation is MADCTL: MV exchanges the address axes, MX/MY mirror the column/page counters within the
//     address space (the ram's width and height, exchanged under MV), BGR tells the controller the glass's
//     colour order. Offsets follow from the physical ones (window.hpp), so a 240x240 ST7789 at rotation 180
//     writes rows 80..319 without a table of offsets per rotation.
//   - init(): hardware reset, the panel's script, MADCTL, INVON or INVOFF (what the glass needs to show
//     true colours), DISPON with 20 ms. write(): CASET, RASET, RAMWR and the rectangle's pixels.
//   - Costs: a window is 11 bytes (window_bytes); a pixel 2 bytes.
#pragma once

#include <cstdint>

#include "glint/panel/driver.hpp"
#include "glint/panel/encode.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/window.hpp"

namespace glint::panel {

template <typename Bus>
class Dcs : public detail::DriverBase<Dcs<Bus>> {
    using Base = detail::DriverBase<Dcs<Bus>>;
    using Base::spec_, Base::map_, Base::scratch_;

public:
    using Base::write;
    static constexpr Wire wire = Wire::rgb565;
    static constexpr int window_bytes = 11;  // CASET + 4, RASET + 4, RAMWR

    constexpr explicit Dcs(const PanelSpec& spec, Rotation rotation = Rotation::r0) : Base(spec, rotation, spec.ram_width, spec.ram_height) {}

    constexpr int align_x() const { return 1; }
    constexpr int align_y() const { return 1; }

    constexpr std::uint8_t madctl() const {
        // Under MV the column counter runs along the glass's y: MX then mirrors rows, MY columns.
        const bool mx = map_.transpose ? map_.rows.mirror : map_.columns.mirror;
        const bool my = map_.transpose ? map_.columns.mirror : map_.rows.mirror;
        return static_cast<std::uint8_t>((my ? 0x80 : 0) | (mx ? 0x40 : 0) | (map_.transpose ? 0x20 : 0) | (spec_->bgr ? 0x08 : 0));
    }

    constexpr void init(Bus& bus) const {
        hardware_reset(bus);
        run_script(bus, spec_->init, spec_->init_size, true);
        detail::command(bus, scratch_, 0x36, {madctl()}, true);
        detail::command(bus, scratch_, spec_->inverted ? 0x21 : 0x20, {}, true);
        detail::command(bus, scratch_, 0x29, {}, true);  // DISPON
        bus.delay_ms(20);
    }

    // The logical rectangle r of src; src row 0 is logical row first_row (a band), r within the panel.
    template <typename Format>
    constexpr void write(Bus& bus, const FrameView<Format>& src, int first_row, const Rect& r) const {
        if (r.empty()) return;
        // CASET takes the axis the column counter runs along: the glass's x, or its y under MV.
        const AxisMap& c = map_.transpose ? map_.rows : map_.columns;
        const AxisMap& p = map_.transpose ? map_.columns : map_.rows;
        const int c0 = r.x + c.offset, c1 = r.x + r.width - 1 + c.offset;
        const int p0 = r.y + p.offset, p1 = r.y + r.height - 1 + p.offset;
        detail::command(bus, scratch_, 0x2A, {hi(c0), lo(c0), hi(c1), lo(c1)}, true);
        detail::command(bus, scratch_, 0x2B, {hi(p0), lo(p0), hi(p1), lo(p1)}, true);
        detail::command(bus, scratch_, 0x2C, {}, true);
        detail::stream_rgb565(bus, scratch_, src, first_row, r);
    }

private:
    static constexpr std::uint8_t hi(int v) { return static_cast<std::uint8_t>(v >> 8); }
    static constexpr std::uint8_t lo(int v) { return static_cast<std::uint8_t>(v & 0xFF); }
};

}  // namespace glint::panel
