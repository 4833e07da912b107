// glint_sim/panel.hpp — a scene on a panel: rendered in the panel's source format, sent through glint's
// driver for that panel, and (with an emulator as the bus) shown as the glass would show it.
//
// Conventions
//   - A panel is named as in glint/panel/panels.hpp (e.g. "st7789_240x240"). The scene is rendered at the
//     rotated panel's size; its own resolution and pixel format are replaced by the panel's source format:
//     Rgb565 for RGB565 panels, Grey4 for the SSD0323, Grey8 dithered to Mono1 for the SSD1306.
//   - with_driver() runs a callable with the panel's driver for any bus type: the one dispatch on the
//     controller family, so tools and tests drive emulators, counting buses and real buses alike.
//   - init_panel, send_frame and send_update end with bus.wait(): the driver they make lives only that long.
//   - Glass images are RGB888, the viewer's picture (glint_sim/panel_emulator.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "glint/panel/damage.hpp"
#include "glint/panel/dcs.hpp"
#include "glint/panel/dither.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/ssd0323.hpp"
#include "glint/panel/ssd1306.hpp"
#include "glint/panel/ssd1351.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

namespace glint::sim {

// The panel named `name`, or null.
const panel::PanelSpec* find_panel(std::string_view name);
std::vector<std::string> panel_names();

struct PanelOptions {
    panel::Rotation rotation = panel::Rotation::r0;
    panel::Dither dither = panel::Dither::diffusion;  // mono panels
};

// A frame in the format the panel's driver takes, row-major, one frame of the rotated panel's size.
struct PanelFrame {
    const panel::PanelSpec* spec = nullptr;
    panel::Rotation rotation = panel::Rotation::r0;
    int width = 0, height = 0;
    int bytes = 0;  // per pixel
    std::vector<std::uint8_t> pixels;
    template <typename Format>
    FrameView<Format> view() {
        return {pixels.data(), width, height, width * bytes};
    }
};

// The scene as a panel's source frame (see the conventions).
PanelFrame render_for_panel(const Scene& scene, const panel::PanelSpec& spec, const PanelOptions& options,
                            const RenderOptions& render = {});

template <panel::Wire W>
struct SourceFormat;
template <>
struct SourceFormat<panel::Wire::rgb565> {
    using type = Rgb565;
};
template <>
struct SourceFormat<panel::Wire::grey4> {
    using type = Grey4;
};
template <>
struct SourceFormat<panel::Wire::mono> {
    using type = panel::Mono1;
};

// f(driver, format tag) with the spec's driver over Bus.
template <typename Bus, typename F>
decltype(auto) with_driver(const panel::PanelSpec& spec, panel::Rotation r, F&& f) {
    switch (spec.controller) {
        case panel::Controller::ssd1351: return f(panel::Ssd1351<Bus>(spec, r));
        case panel::Controller::ssd1306: return f(panel::Ssd1306<Bus>(spec, r));
        case panel::Controller::ssd0323: return f(panel::Ssd0323<Bus>(spec, r));
        default: return f(panel::Dcs<Bus>(spec, r));
    }
}

template <typename Bus>
void init_panel(Bus& bus, const panel::PanelSpec& spec, panel::Rotation r) {
    with_driver<Bus>(spec, r, [&](const auto& d) { d.init(bus); });
    bus.wait();
}

// The whole frame.
template <typename Bus>
void send_frame(Bus& bus, PanelFrame& frame) {
    with_driver<Bus>(*frame.spec, frame.rotation, [&](const auto& d) {
        using Format = typename SourceFormat<std::decay_t<decltype(d)>::wire>::type;
        d.write(bus, frame.view<Format>());
        bus.wait();  // the driver's bytes live in it (glint/panel/bus.hpp, lifetime)
    });
}

// What changed from `previous` (same panel, rotation and size).
template <typename Bus>
panel::UpdateStats send_update(Bus& bus, PanelFrame& previous, PanelFrame& frame, std::uint32_t window_overhead = 0) {
    return with_driver<Bus>(*frame.spec, frame.rotation, [&](const auto& d) {
        using Format = typename SourceFormat<std::decay_t<decltype(d)>::wire>::type;
        const panel::UpdateStats st = panel::update(d, bus, previous.view<Format>(), frame.view<Format>(), window_overhead);
        bus.wait();
        return st;
    });
}

// What the glass shows after init and one full frame (an emulator as the bus): RGB888, the viewer's picture.
std::vector<std::uint8_t> show_on_panel(PanelFrame& frame);
// The glass picture as an Image (pixels and shade both), for write_png.
Image glass_image(const panel::PanelSpec& spec, const std::vector<std::uint8_t>& rgb);

}  // namespace glint::sim
