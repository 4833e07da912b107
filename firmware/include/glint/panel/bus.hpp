// glint/panel/bus.hpp — the one interface every panel driver writes to: bytes with a D/C level, a reset
// line and a delay.
//
// Conventions
//   - A bus is any type with these members (no base class, no virtual calls: drivers are templates over it):
//       void write(Dc dc, const std::uint8_t* bytes, std::size_t n);  // n bytes, D/C held at `dc`
//       void wait();                                                    // every write() has left the wire
//       void set_reset(bool asserted);                                  // the RESET line (asserted = low)
//       void delay_ms(std::uint32_t ms);                                // at least ms milliseconds
//     An MCU's SPI peripheral, Linux spidev plus GPIO lines, a USB bridge and the simulator's emulators are
//     all buses. Chip select belongs to the bus: drivers never see it.
//   - D/C low is a command byte (and, on Solomon controllers SSD1306/SSD0323, its parameters too); D/C high
//     is parameters (MIPI-DCS, SSD1351) and pixel data.
//   - Lifetime: write() may return before its bytes are on the wire (a DMA transfer behind it); the bytes
//     must stay untouched until the next write() or wait() returns, and a bus with one channel makes its
//     next write() wait for the previous one. A synchronous bus satisfies that trivially. Drivers never
//     wait: the bytes they make (commands, encoded pixel chunks) live in the driver object, in slots that
//     alternate (encode.hpp), and rows of a frame already in the wire format (Rgb565Be) go to write() as
//     they are. So the caller calls bus.wait() at the end of a frame or update, before reusing a frame or
//     band it handed over in the wire format, and before destroying the driver; meanwhile it may draw the
//     next band into another buffer (stream.hpp does exactly this).
//   - Costs: one write() per command byte, one per parameter run, one per pixel chunk (wire_chunk bytes) or
//     per row of a wire-format frame.
#pragma once

#include <cstddef>
#include <cstdint>

namespace glint::panel {

enum class Dc : std::uint8_t { command = 0, data = 1 };

// Bytes per pixel chunk handed to Bus::write (two such buffers live on the driver's stack).
inline constexpr std::size_t wire_chunk = 64;

// A bus that goes nowhere and counts what it is given: the driver's byte cost without a device.
struct CountingBus {
    std::uint32_t command_bytes = 0, data_bytes = 0, writes = 0, delay_total_ms = 0, resets = 0;
    constexpr void write(Dc dc, const std::uint8_t*, std::size_t n) {
        (dc == Dc::command ? command_bytes : data_bytes) += static_cast<std::uint32_t>(n);
        ++writes;
    }
    constexpr void wait() {}
    constexpr void set_reset(bool asserted) { resets += asserted ? 1u : 0u; }
    constexpr void delay_ms(std::uint32_t ms) { delay_total_ms += ms; }
    constexpr std::uint32_t bytes() const { return command_bytes + data_bytes; }
};

}  // namespace glint::panel
