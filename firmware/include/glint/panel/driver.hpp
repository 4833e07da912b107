// glint/panel/driver.hpp — what every panel driver shares: its panel, orientation and address map, the
// bytes it has in flight, and the whole-frame write.
//
// Conventions
//   - A driver (dcs.hpp, ssd1351.hpp, ssd1306.hpp, ssd0323.hpp) is a class template over its bus with
//       static constexpr Wire wire;  static constexpr int window_bytes;   // a window's cost in bytes
//       void init(Bus&) const;  void write(Bus&, const FrameView<F>& src, int first_row, const Rect&) const;
//       int width(), height(), align_x(), align_y() const;                  // logical size, wire units
//     and derives from DriverBase<itself>, which gives the rest. Drivers are small (about 170 bytes: the
//     spec pointer, the maps, WireScratch) and const to use: their scratch is the one mutable part.
#pragma once

#include "glint/panel/encode.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/window.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel::detail {

template <typename Driver>
class DriverBase {
public:
    constexpr const PanelSpec& spec() const { return *spec_; }
    constexpr int width() const { return orientation_.width; }
    constexpr int height() const { return orientation_.height; }

    // The whole frame.
    template <typename Bus, typename Format>
    constexpr void write(Bus& bus, const FrameView<Format>& frame) const {
        static_cast<const Driver&>(*this).write(bus, frame, 0, Rect{0, 0, width(), height()});
    }

protected:
    // column_base / row_base: what the controller mirrors within (window.hpp's address_map).
    constexpr DriverBase(const PanelSpec& spec, Rotation rotation, int column_base, int row_base)
        : spec_(&spec), orientation_(Orientation::of(spec, rotation)), map_(address_map(spec, rotation, column_base, row_base)) {}

    const PanelSpec* spec_;
    Orientation orientation_;
    AddressMap map_;
    mutable WireScratch scratch_{};  // the bytes in flight (encode.hpp): the driver outlives its transfers
};

}  // namespace glint::panel::detail
