// glint/panel/ssd1306.hpp — SSD1306 monochrome OLEDs (128x64, 128x32): 1 bit per pixel in pages.
//
// Conventions
//   - Every command byte and its parameters with D/C low; display RAM with D/C high. Horizontal addressing
//     (the script sets it): a window is a column range (0x21) and a page range (0x22); a byte is 8 rows of
//     one column, bit 0 the top one.
//   - Frames come dithered to one bit (Mono1, dither.hpp: one byte per pixel, 0 or 1): the dithering is the
//     colour-to-glass step, the driver only packs pages. Rectangles cover whole pages: rows in multiples of 8
//     at rotation 0/180, columns at 90/270 (align_x/align_y).
//   - Mirrors by segment remap (0xA1) and COM scan direction (0xC8); the transpose by reading transposed.
//   - init(): RESET pulse, the script (charge pump on), remaps, display on.
//   - Costs: a window is 6 bytes; 8 pixels a byte, about 4 instructions per pixel to pack on Cortex-M3.
#pragma once

#include <cstdint>

#include "glint/panel/driver.hpp"
#include "glint/panel/encode.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/solomon.hpp"
#include "glint/panel/window.hpp"

namespace glint::panel {

template <typename Bus>
class Ssd1306 : public detail::DriverBase<Ssd1306<Bus>> {
    using Base = detail::DriverBase<Ssd1306<Bus>>;
    using Base::spec_, Base::map_, Base::scratch_;

public:
    using Base::write;
    static constexpr Wire wire = Wire::mono;
    static constexpr int window_bytes = 6;  // 0x21 + 2, 0x22 + 2

    constexpr explicit Ssd1306(const PanelSpec& spec, Rotation rotation = Rotation::r0) : Base(spec, rotation, spec.ram_width, spec.glass_height) {}

    constexpr int align_x() const { return map_.transpose ? 8 : 1; }
    constexpr int align_y() const { return map_.transpose ? 1 : 8; }

    constexpr void init(Bus& bus) const {
        hardware_reset(bus);
        run_script(bus, spec_->init, spec_->init_size, false);
        detail::command(bus, scratch_, map_.columns.mirror ? 0xA1 : 0xA0, {}, false);
        detail::command(bus, scratch_, map_.rows.mirror ? 0xC8 : 0xC0, {}, false);
        detail::command(bus, scratch_, 0xAF, {}, false);  // display on
    }

    template <typename Format>
    constexpr void write(Bus& bus, const FrameView<Format>& src, int first_row, const Rect& r) const {
        static_assert(Format::bytes == 1, "an SSD1306 takes one-bit frames (Mono1, dither.hpp)");
        if (r.empty()) return;
        const detail::AddressRect w = detail::address_rect(map_, r);
        detail::command(bus, scratch_, 0x21, {static_cast<std::uint8_t>(w.a0), static_cast<std::uint8_t>(w.a1 - 1)}, false);
        detail::command(bus, scratch_, 0x22, {static_cast<std::uint8_t>(w.q0 / 8), static_cast<std::uint8_t>((w.q1 - 1) / 8)}, false);
        const detail::AddressedSource<Format> at{src, first_row, map_};
        detail::ChunkWriter<Bus> out(bus, scratch_);
        for (int q = w.q0; q < w.q1; q += 8)
            for (int a = w.a0; a < w.a1; ++a) {
                unsigned byte = 0;
                for (int k = 0; k < 8; ++k) byte |= (at(a, q + k) != 0 ? 1u : 0u) << k;
                out.put(static_cast<std::uint8_t>(byte));
            }
        out.flush();
    }
};

}  // namespace glint::panel
