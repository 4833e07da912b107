// glint/panel/ssd0323.hpp — the SSD0323 128x64 16-grey OLED (the panel of QEMU's lm3s6965evb).
//
// Conventions
//   - Every command byte and its parameters with D/C low; display RAM with D/C high: 4 bits a pixel, two
//     pixels a byte, the left one in the high nibble; a column address is a byte (two pixels).
//   - Frames are Grey4 (pixel_format.hpp: one level 0..15 per byte); the driver packs nibbles on the way.
//     Rectangles cover whole bytes: even columns at rotation 0/180, even rows at 90/270.
//   - Mirrors by remap 0xA0: column address and nibble remap together (bits 0, 1) mirror the pixels, COM
//     remap (bit 4) the rows within the 64 driven; the transpose by reading transposed. QEMU's model ignores
//     all but the increment bit, so its test runs at rotation 0.
//   - init(): RESET pulse, the script, remap, display on. write(): 0x15 byte columns, 0x75 rows, data.
//   - Costs: a window is 6 bytes; two pixels a byte.
#pragma once

#include <cstdint>

#include "glint/panel/driver.hpp"
#include "glint/panel/encode.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/solomon.hpp"
#include "glint/panel/window.hpp"

namespace glint::panel {

template <typename Bus>
class Ssd0323 : public detail::DriverBase<Ssd0323<Bus>> {
    using Base = detail::DriverBase<Ssd0323<Bus>>;
    using Base::spec_, Base::map_, Base::scratch_;

public:
    using Base::write;
    static constexpr Wire wire = Wire::grey4;
    static constexpr int window_bytes = 6;  // 0x15 + 2, 0x75 + 2

    constexpr explicit Ssd0323(const PanelSpec& spec, Rotation rotation = Rotation::r0) : Base(spec, rotation, spec.ram_width, spec.glass_height) {}

    constexpr int align_x() const { return map_.transpose ? 1 : 2; }
    constexpr int align_y() const { return map_.transpose ? 2 : 1; }

    constexpr std::uint8_t remap() const {
        return static_cast<std::uint8_t>((map_.columns.mirror ? 0x03 : 0) | (map_.rows.mirror ? 0x10 : 0));
    }

    constexpr void init(Bus& bus) const {
        hardware_reset(bus);
        run_script(bus, spec_->init, spec_->init_size, false);
        detail::command(bus, scratch_, 0xA0, {remap()}, false);
        detail::command(bus, scratch_, 0xAF, {}, false);  // display on
    }

    template <typename Format>
    constexpr void write(Bus& bus, const FrameView<Format>& src, int first_row, const Rect& r) const {
        static_assert(Format::bytes == 1, "an SSD0323 takes Grey4 frames (one level per byte)");
        if (r.empty()) return;
        const detail::AddressRect w = detail::address_rect(map_, r);
        detail::command(bus, scratch_, 0x15, {static_cast<std::uint8_t>(w.a0 / 2), static_cast<std::uint8_t>((w.a1 - 1) / 2)}, false);
        detail::command(bus, scratch_, 0x75, {static_cast<std::uint8_t>(w.q0), static_cast<std::uint8_t>(w.q1 - 1)}, false);
        const detail::AddressedSource<Format> at{src, first_row, map_};
        detail::ChunkWriter<Bus> out(bus, scratch_);
        for (int q = w.q0; q < w.q1; ++q)
            for (int a = w.a0; a < w.a1; a += 2)
                out.put(static_cast<std::uint8_t>(((at(a, q) & 0x0F) << 4) | (at(a + 1, q) & 0x0F)));
        out.flush();
    }
};

}  // namespace glint::panel
