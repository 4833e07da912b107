// glint/panel/solomon.hpp — what the SSD1306 and SSD0323 drivers share: their wire units pack several
// pixels (8 rows of a column; 2 columns of a row), so the transpose of 90/270 degrees is done by reading the
// frame transposed, and the remap bits do only the mirrors.
//
// Conventions
//   - Address coordinates (a, q): the column and row the controller is told, after its remap. Logical
//     (u, v) = (a - columns.offset, q - rows.offset), or exchanged when transposed (window.hpp).
//   - A logical rectangle must cover whole wire units (align_x/align_y of the driver); its address
//     rectangle is then whole units too.
#pragma once

#include <cstdint>

#include "glint/panel/window.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel::detail {

// Address rectangle (columns [a0, a1), rows [q0, q1)) of a logical one.
struct AddressRect {
    int a0, a1, q0, q1;
};
constexpr AddressRect address_rect(const AddressMap& m, const Rect& r) {
    const int cu = m.transpose ? r.y : r.x, cn = m.transpose ? r.height : r.width;
    const int ru = m.transpose ? r.x : r.y, rn = m.transpose ? r.width : r.height;
    return {cu + m.columns.offset, cu + cn + m.columns.offset, ru + m.rows.offset, ru + rn + m.rows.offset};
}

// The byte of src (row 0 = logical row first_row) at address (a, q).
template <typename Format>
struct AddressedSource {
    const FrameView<Format>& src;
    int first_row;
    const AddressMap& map;
    constexpr std::uint8_t operator()(int a, int q) const {
        const int x = a - map.columns.offset, y = q - map.rows.offset;
        return map.transpose ? *src.at(y, x - first_row) : *src.at(x, y - first_row);
    }
};

}  // namespace glint::panel::detail
