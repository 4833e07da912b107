// firmware/boards/lm3s6965evb/ssd0323.hpp — the board's OLED: a 128x64, 16-grey SSD0323 on SSI0.
//
// Conventions
//   - Wiring as QEMU's lm3s6965evb has it (hw/arm/stellaris.c): data on SSI0 (pl022.hpp), D/C on GPIO PC7
//     (low = command, high = data), chip select on PD0, which the board model raises at reset; PD0 is left
//     alone (driving it high then low would deselect the panel for good, TESTRIGS §3).
//   - The panel takes 4 bits per pixel, two pixels per byte, the high nibble the left one; a frame is 64 rows
//     of 64 bytes. draw() packs a Grey4 frame (one level per byte, pixel_format.hpp) into that stream on the
//     fly: no second buffer.
//   - Before each frame the column window 0..63 (a column is two pixels) and the row window 0..63 are set,
//     which also puts the write pointer at the top left; the model's RAM has 80 rows and would otherwise wrap
//     after the 80th. Remap 0x00: horizontal increment. Display on (0xAF) is accepted and ignored by the
//     model and needed by a real panel.
//   - Only QEMU's model is the target: the physical LM3S6965 EVB carries a different 128x96 OLED.
#pragma once

#include <cstdint>

#include "glint/pixel_format.hpp"
#include "lm3s6965evb/pl022.hpp"
#include "lm3s6965evb/pl061.hpp"

namespace glint::board::lm3s6965evb {

class Ssd0323 {
public:
    static constexpr int width = 128, height = 64;

    void init() const {
        gpio_.make_output(dc_pin);
        ssi_.enable_master_8bit();
        static constexpr std::uint8_t setup[] = {0xA0, 0x00, 0xAF};  // remap: horizontal increment; display on
        command(setup, sizeof setup);
    }

    // Sends a whole frame; pixels beyond level 15 keep only their low 4 bits.
    void draw(const FrameView<Grey4>& frame) const {
        static constexpr std::uint8_t window[] = {0x15, 0x00, 0x3F, 0x75, 0x00, 0x3F};
        command(window, sizeof window);
        gpio_.write(dc_pin, true);
        for (int y = 0; y < height; ++y) {
            const std::uint8_t* row = frame.at(0, y);
            for (int x = 0; x < width; x += 2)
                ssi_.write(static_cast<std::uint8_t>(((row[x] & 0x0F) << 4) | (row[x + 1] & 0x0F)));
        }
    }

private:
    static constexpr int dc_pin = 7;  // PC7

    void command(const std::uint8_t* bytes, int n) const {
        gpio_.write(dc_pin, false);
        for (int i = 0; i < n; ++i) ssi_.write(bytes[i]);
    }

    Pl022 ssi_{ssi0_base};
    Pl061 gpio_{gpio_c_base};
};

}  // namespace glint::board::lm3s6965evb
