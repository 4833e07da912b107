// glint_host/bus.hpp — the panel bus of glint/panel/bus.hpp for Linux programs: one abstract class, so a
// tool picks spidev, an FT232H or an emulator at run time and hands the same drivers any of them.
//
// Conventions
//   - HostBus has exactly the members the drivers call (write, wait, set_reset, delay_ms); drivers are
//     instantiated once, over HostBus&, and every transport derives from it.
//   - Errors are exceptions: BusError names the transport, the device and what failed (with errno's text
//     or libusb's name), e.g. "spidev /dev/spidev0.0: SPI_IOC_MESSAGE: Message too long". A device that goes
//     away mid-frame is DeviceGone, so a tool can wait for it to come back.
//   - Counters: bytes and system calls (ioctl, libusb transfer) per direction, and the time spent inside
//     them, for the benchmark's "time outside the bus" figure.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "glint/panel/bus.hpp"

namespace glint::host {

struct BusError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// The device disappeared (unplugged, removed): a tool may reopen it.
struct DeviceGone : BusError {
    using BusError::BusError;
};

struct BusCounters {
    std::uint64_t command_bytes = 0, data_bytes = 0;
    std::uint64_t calls = 0;                     // system calls or USB transfers that moved bytes
    std::chrono::nanoseconds in_transfer{0};     // time inside those calls
};

class HostBus {
public:
    virtual ~HostBus() = default;
    virtual void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) = 0;
    virtual void wait() {}
    virtual void set_reset(bool asserted) = 0;
    virtual void delay_ms(std::uint32_t ms) = 0;
    // The SPI clock the transport runs at (0: not a clocked bus), for the bus-limit figures.
    virtual std::uint32_t clock_hz() const { return 0; }
    const BusCounters& counters() const { return counters_; }
    void reset_counters() { counters_ = {}; }

protected:
    BusCounters counters_;
};

}  // namespace glint::host
