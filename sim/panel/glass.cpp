// A scene on a panel: the panel's source frame, its driver, and an emulator showing the glass.
#include <memory>
#include <stdexcept>

#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"

namespace glint::sim {

const panel::PanelSpec* find_panel(std::string_view name) {
    for (const panel::PanelSpec* p : panel::all_panels)
        if (name == p->name) return p;
    return nullptr;
}

std::vector<std::string> panel_names() {
    std::vector<std::string> names;
    for (const panel::PanelSpec* p : panel::all_panels) names.emplace_back(p->name);
    return names;
}

PanelFrame render_for_panel(const Scene& scene, const panel::PanelSpec& spec, const PanelOptions& options, const RenderOptions& render) {
    const panel::Orientation o = panel::Orientation::of(spec, options.rotation);
    const panel::Wire wire = panel::wire_of(spec.controller);
    Scene s = scene;
    s.width = o.width;
    s.height = o.height;
    s.format = wire == panel::Wire::rgb565 ? PixelFormat::rgb565 : wire == panel::Wire::grey4 ? PixelFormat::grey4 : PixelFormat::grey8;
    Image img = render_fixed(s, render);
    PanelFrame f;
    f.spec = &spec;
    f.rotation = options.rotation;
    f.width = o.width;
    f.height = o.height;
    f.bytes = wire == panel::Wire::rgb565 ? 2 : 1;
    f.pixels = std::move(img.stored);
    if (wire == panel::Wire::mono) {
        std::vector<std::int16_t> error(static_cast<std::size_t>(panel::error_row_size(f.width)));
        panel::Ditherer d(options.dither, error.data(), f.width);
        d.band(f.pixels.data(), f.width, 0, f.height);
    }
    return f;
}

std::vector<std::uint8_t> show_on_panel(PanelFrame& frame) {
    std::unique_ptr<PanelEmulator> emu = PanelEmulator::make(*frame.spec);
    init_panel(*emu, *frame.spec, frame.rotation);
    send_frame(*emu, frame);
    emu->finish();
    return emu->glass();
}

Image glass_image(const panel::PanelSpec& spec, const std::vector<std::uint8_t>& rgb) {
    Image img;
    img.width = spec.glass_width;
    img.height = spec.glass_height;
    img.format = PixelFormat::rgb888;
    if (rgb.size() != static_cast<std::size_t>(img.width * img.height * 3))
        throw std::logic_error(std::string(spec.name) + ": glass image of the wrong size");
    img.pixels = rgb;
    img.shade = rgb;
    img.covered.assign(static_cast<std::size_t>(img.width * img.height), 1);
    return img;
}

}  // namespace glint::sim
