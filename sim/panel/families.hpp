// sim/panel/families.hpp — the controller families behind PanelEmulator::make (internal to sim/panel/).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "glint_sim/panel_emulator.hpp"

namespace glint::sim::detail {

std::unique_ptr<PanelEmulator> make_dcs(const panel::PanelSpec& spec);
std::unique_ptr<PanelEmulator> make_ssd1351(const panel::PanelSpec& spec);
std::unique_ptr<PanelEmulator> make_ssd1306(const panel::PanelSpec& spec);
std::unique_ptr<PanelEmulator> make_ssd0323(const panel::PanelSpec& spec);

// RGB565 channels widened to 8 bits with rounding (v*255/31, v*255/63).
inline constexpr std::uint8_t widen5(unsigned v) { return static_cast<std::uint8_t>((v * 255 + 15) / 31); }
inline constexpr std::uint8_t widen6(unsigned v) { return static_cast<std::uint8_t>((v * 255 + 31) / 63); }

// A byte as error messages show it: 0x2C.
inline std::string hex(unsigned v) {
    char b[8];
    std::snprintf(b, sizeof b, "0x%02X", v);
    return b;
}

}  // namespace glint::sim::detail
