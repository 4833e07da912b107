// firmware/boards/lm3s6965evb/pl022.hpp — SSI0, the LM3S6965's synchronous serial port (an ARM PL022).
//
// Conventions
//   - Register offsets and bits as QEMU's model (hw/ssi/pl022.c) and the PL022 TRM give them: CR0 0x00
//     (DSS = bits - 1), CR1 0x04 (SSE enables), DR 0x08, SR 0x0C (TNF: room to send, RNE: a byte received).
//   - Master, 8-bit frames, one byte at a time. Every byte sent clocks one in, and the port stops sending
//     when its 8-deep receive FIFO is full, so write() reads the received byte back before it returns: a
//     stream of any length goes out without the caller ever reading.
//   - Clock gating (RCGC1), the pins' alternate function (PA2/4/5 AFSEL, DEN) and the prescaler are not set:
//     QEMU ignores them, and this board exists for us only as QEMU's model (its SSD0323 is not the real
//     EVB's panel, see ssd0323.hpp).
#pragma once

#include <cstdint>

namespace glint::board::lm3s6965evb {

class Pl022 {
public:
    explicit constexpr Pl022(std::uintptr_t base) : base_(base) {}

    void enable_master_8bit() const {
        reg(cr1) = 0;     // disabled while it is configured
        reg(cr0) = 0x07;  // 8-bit frames, SPI (Motorola) format, mode 0
        reg(cr1) = sse;
    }

    void write(std::uint8_t byte) const {
        while ((reg(sr) & tnf) == 0) {}
        reg(dr) = byte;
        while ((reg(sr) & rne) == 0) {}
        const std::uint32_t received = reg(dr);  // drain: a full receive FIFO would stall the transmitter
        (void)received;
    }

private:
    static constexpr std::uintptr_t cr0 = 0x00, cr1 = 0x04, dr = 0x08, sr = 0x0C;
    static constexpr std::uint32_t sse = 0x02, tnf = 0x02, rne = 0x04;
    volatile std::uint32_t& reg(std::uintptr_t offset) const { return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset); }
    std::uintptr_t base_;
};

inline constexpr std::uintptr_t ssi0_base = 0x40008000;

}  // namespace glint::board::lm3s6965evb
