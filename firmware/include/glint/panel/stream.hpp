// glint/panel/stream.hpp — a baked scene's frame drawn band by band straight to a panel.
//
// Conventions
//   - Two band buffers alternate (baked.hpp): band n is handed to the driver, band n + 1 is drawn into the
//     other buffer. In the panel's wire format (Rgb565Be on RGB565 panels) the driver passes the band's rows
//     to the bus uncopied and returns at once, so a DMA bus sends band n while the CPU draws band n + 1;
//     the next band's first command write waits for it (bus.hpp, lifetime). Other formats are encoded in
//     chunks by the driver and overlap chunk by chunk. The frame ends with bus.wait().
//   - Bands cover whole wire units: Band is a multiple of 8 rows (an SSD1306 page), and the panel must not be
//     transposed (rotation 0 or 180) for an SSD1306 or SSD0323, whose units then run along rows.
//   - RAM: two bands of colour and one of depth; the bus's buffers are its own.
#pragma once

#include <cstdint>

#include "glint/baked.hpp"
#include "glint/panel/window.hpp"

namespace glint::panel {

template <typename Scene, int Band, typename Driver, typename Bus>
constexpr void stream_baked(const Driver& driver, Bus& bus, int frame, std::uint8_t* const (&band_pixels)[2],
                            std::uint16_t* band_depth, VertexScratch* scratch) {
    static_assert(Scene::width > 0 && Scene::height > 0);
    static_assert(Band % 8 == 0, "stream_baked: a band covers whole pages of 8 rows");
    using Format = typename Scene::format;
    render_baked_in_bands<Scene, Band>(frame, band_pixels, band_depth, scratch, [&](int y0, int rows, const std::uint8_t* pixels) {
        const FrameView<Format> band{const_cast<std::uint8_t*>(pixels), Scene::width, rows, Scene::width * Format::bytes};
        driver.write(bus, band, y0, Rect{0, y0, Scene::width, rows});
    });
    bus.wait();
}

}  // namespace glint::panel
