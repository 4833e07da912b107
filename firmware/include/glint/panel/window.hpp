// glint/panel/window.hpp — where a logical pixel lands on a panel: rotation, mounting, offsets, rectangles.
//
// Conventions
//   - Logical coordinates (u, v): the frame glint renders, u to the right, v down, width x height of the
//     rotated glass (panels.hpp: rotation k turns the picture k x 90 degrees counter-clockwise).
//   - The map logical -> glass is a transpose (at 90 and 270) followed by mirrors of the glass axes:
//     (gx, gy) = transpose ? (v, u) : (u, v); gx = flip_x ? w - 1 - gx : gx; likewise gy. Controllers do the
//     mirrors in hardware (MADCTL MX/MY, Solomon column/COM remap); the transpose in hardware where the
//     controller can (MADCTL MV, SSD1351 vertical increment) and in the driver's read order where it
//     cannot (SSD1306 pages, SSD0323 nibbles).
//   - Address axes: "columns" move along the glass's x, "rows" along its y. AddressMap gives, per axis,
//     whether the controller mirrors it and the address of the first logical pixel, so that logical
//     coordinate t on that axis is address t + offset: with a mirror, address a shows at base - 1 - a, and
//     the offset is base - x_offset - glass width; without one it is x_offset.
//   - Costs: a handful of integer operations per window; nothing per pixel.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/panel/bus.hpp"
#include "glint/panel/panels.hpp"

namespace glint::panel {

// A rectangle of logical pixels: columns [x, x + width), rows [y, y + height).
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    constexpr bool empty() const { return width <= 0 || height <= 0; }
    constexpr bool operator==(const Rect&) const = default;
};

struct Orientation {
    bool transpose = false, flip_x = false, flip_y = false;
    int width = 0, height = 0;  // logical

    static constexpr Orientation of(const PanelSpec& s, Rotation r) {
        const bool mx = s.mirror_x, my = s.mirror_y;
        switch (r) {
            case Rotation::r90: return {true, mx, !my, s.glass_height, s.glass_width};
            case Rotation::r180: return {false, !mx, !my, s.glass_width, s.glass_height};
            case Rotation::r270: return {true, !mx, my, s.glass_height, s.glass_width};
            default: return {false, mx, my, s.glass_width, s.glass_height};
        }
    }
};

// One address axis (see the conventions).
struct AxisMap {
    bool mirror = false;
    int offset = 0;
};

struct AddressMap {
    bool transpose = false;
    AxisMap columns, rows;  // along the glass's x and y
};

// `column_base`/`row_base`: the extent the controller mirrors within (its RAM width, or the multiplexed rows).
constexpr AddressMap address_map(const PanelSpec& s, Rotation r, int column_base, int row_base) {
    const Orientation o = Orientation::of(s, r);
    const auto axis = [](bool flip, int base, int offset, int extent) {
        return AxisMap{flip, flip ? base - offset - extent : offset};
    };
    return {o.transpose, axis(o.flip_x, column_base, s.x_offset, s.glass_width), axis(o.flip_y, row_base, s.y_offset, s.glass_height)};
}

// Sends an init script (panels.hpp: command, n [+0x80 with a delay], n parameters, [delay lo, hi]).
// `params_as_data`: parameters with D/C high (MIPI-DCS, SSD1351) or low (SSD1306, SSD0323).
template <typename Bus>
constexpr void run_script(Bus& bus, const std::uint8_t* script, std::size_t size, bool params_as_data) {
    std::size_t i = 0;
    while (i + 2 <= size) {
        const std::size_t n = script[i + 1] & 0x7Fu;
        const bool delay = (script[i + 1] & 0x80u) != 0;
        bus.write(Dc::command, &script[i], 1);
        if (n > 0) bus.write(params_as_data ? Dc::data : Dc::command, &script[i + 2], n);
        i += 2 + n;
        if (delay) {
            bus.delay_ms(static_cast<std::uint32_t>(script[i] | (script[i + 1] << 8)));
            i += 2;
        }
    }
}

// The hardware reset pulse every driver starts with: RESET low 1 ms, high, 120 ms to settle.
template <typename Bus>
constexpr void hardware_reset(Bus& bus) {
    bus.set_reset(true);
    bus.delay_ms(1);
    bus.set_reset(false);
    bus.delay_ms(120);
}

}  // namespace glint::panel
