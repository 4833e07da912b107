// firmware/boards/lm3s6965evb/ssi_bus.hpp — the board's OLED bus: SSI0 for the bytes, GPIO PC7 for D/C; a
// panel bus as glint/panel/bus.hpp defines it, for the SSD0323 driver (glint/panel/ssd0323.hpp).
//
// Conventions
//   - Wiring as QEMU's lm3s6965evb has it (hw/arm/stellaris.c): data on SSI0 (pl022.hpp), D/C on PC7 (low =
//     command, high = data), chip select on PD0, which the board model raises at reset; PD0 is left alone
//     (driving it high then low would deselect the panel for good, TESTRIGS §3). The model has no reset line
//     for the OLED: set_reset() does nothing.
//   - Synchronous: write() returns when its last byte has been clocked out, so wait() has nothing to do.
//   - delay_ms() spins at least 50,000 cycles a millisecond, the LM3S6965's fastest clock (a loop turn takes
//     at least 1 cycle); under QEMU that is much shorter, which no test depends on.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/panel/bus.hpp"
#include "lm3s6965evb/pl022.hpp"
#include "lm3s6965evb/pl061.hpp"

namespace glint::board::lm3s6965evb {

class SsiBus {
public:
    void init() const {
        gpio_.make_output(dc_pin);
        ssi_.enable_master_8bit();
    }
    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) {
        const auto level = static_cast<std::uint8_t>(dc);
        if (level != dc_) {  // the pin only changes between runs of one kind
            gpio_.write(dc_pin, level != 0);
            dc_ = level;
        }
        for (std::size_t i = 0; i < n; ++i) ssi_.write(bytes[i]);
    }
    void wait() {}
    void set_reset(bool) {}
    void delay_ms(std::uint32_t ms) {
        for (std::uint32_t i = 0; i < ms * 50'000u; ++i) asm volatile("");
    }

private:
    static constexpr int dc_pin = 7;  // PC7
    Pl022 ssi_{ssi0_base};
    Pl061 gpio_{gpio_c_base};
    std::uint8_t dc_ = 0xFF;  // unknown at start: the first write sets the pin
};

}  // namespace glint::board::lm3s6965evb
