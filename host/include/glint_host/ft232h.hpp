// glint_host/ft232h.hpp — a panel on an FTDI FT232H USB-to-SPI bridge (MPSSE, SPI mode 0) through libusb-1.0:
// SCK ADBUS0, MOSI ADBUS1, (MISO ADBUS2, unused), CS ADBUS3 active low, D/C, RESET and backlight on ADBUS4-7.
//
// Conventions
//   - Everything the panel sees travels in ONE ordered stream of MPSSE commands on bulk OUT endpoint 0x02:
//     the control lines are SET_BITS_LOW (0x80 value direction) commands between the data commands, so
//     D/C, RESET and chip select change exactly between the right bytes, without a USB round trip.
//   - The stream, byte for byte (tests/host/ft232h_gen.py implements the same rule independently):
//       write(dc, n > 0): if CS is high or D/C differs from `dc`: 80 <CS low, D/C = dc> <dir>;
//                         then per piece of at most 65 536 bytes: 11 <(len-1) lo> <(len-1) hi> <bytes>.
//       end of a burst (wait, delay_ms, set_reset, set_backlight): if CS is low: 80 <CS high> <dir>.
//       set_reset(a) (RESET pin connected): end of burst, then 80 <RESET low if a, else high> <dir>.
//     CS stays low across writes, so command/parameter/pixel runs cost 3 bytes each, not 9.
//   - The stream is cut into bulk OUT transfers of exactly transfer_bytes (16 KiB): a transfer is sent as
//     soon as it is full; wait() and delay_ms() send the partial one. 16 KiB is libusb's URB size on
//     kernels without bulk scatter-gather, so one transfer is one URB everywhere (and one S/C pair in a
//     capture), and it is 4.4 ms of wire time at 30 MHz: with in_flight (4) transfers queued, the host has
//     over 13 ms to refill before the bridge's 1 KiB FIFO runs dry. Commands may straddle transfers: the
//     MPSSE parses a byte stream.
//   - Lifetime (glint/panel/bus.hpp): write() copies the bytes into the transfer buffers, so the caller's
//     bytes are free when write() returns. wait() returns when every transfer has completed (the bytes are
//     in the bridge; at most its 1 KiB FIFO is still to be clocked out, ahead of anything sent later).
//     delay_ms() waits, then sleeps ms plus the FIFO's drain time (MPSSE cannot time commands).
//   - Never hangs: every transfer has a timeout (timeout_ms plus the wire time of the transfers queued
//     ahead of it); libusb is polled with a deadline as well. Errors are BusError naming the transfer (the
//     earliest failed one of the stream, counting the MPSSE setup as 1) and the timeout;
//     LIBUSB_ERROR_NO_DEVICE / LIBUSB_TRANSFER_NO_DEVICE is DeviceGone. The other transfers in flight are
//     cancelled and reaped first. After an error the bus is broken: every later call throws the same
//     error at once (open a new Ft232hBus).
//   - Counters: command_bytes / data_bytes are the panel's bytes by D/C; calls are USB transfers (bulk and
//     control, init included) and in_transfer the time inside libusb. usb_out_bytes() adds the framing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glint_host/bus.hpp"
#include "glint_host/usb.hpp"

struct libusb_transfer;

namespace glint::host {

struct Ft232hOptions {
    std::uint16_t vid = 0x0403, pid = 0x6014;
    std::string where;                 // "" (the first such device) or "bus:address" as lsusb prints them
    std::uint32_t clock_hz = 30'000'000;  // SPI clock wanted: the largest f <= it of 30 MHz / (1 + divisor)
    int dc_pin = 4, reset_pin = 5, backlight_pin = 6;  // ADBUS4..7, or -1: not connected
    std::size_t transfer_bytes = 16384;  // bulk OUT transfer size (see the conventions)
    int in_flight = 4;                   // transfers queued at once (>= 1)
    unsigned timeout_ms = 1000;          // per transfer, plus its queue's wire time
    std::uint8_t latency_ms = 16;        // FTDI latency timer (only the init check reads from the chip)
};

// The MPSSE clock divisor for a wanted SPI clock (60 MHz base, divide-by-5 off): the smallest divisor whose
// 30 MHz / (1 + divisor) does not exceed `hz` (30 MHz for anything above). Throws std::invalid_argument below
// 458 Hz (divisor 65535). ft232h_clock_hz(divisor) is the clock it gives (rounded down).
std::uint16_t ft232h_divisor(std::uint32_t hz);
std::uint32_t ft232h_clock_hz(std::uint16_t divisor);

class Ft232hBus : public HostBus {
public:
    // Opens, claims interface 0, resets the chip, enters MPSSE, sets the clock and pins, and checks that
    // the MPSSE answers (a bad opcode must come back as FA AA). Throws BusError (not found, permission,
    // no answer), std::invalid_argument for bad options.
    explicit Ft232hBus(const Ft232hOptions& options = {});
    ~Ft232hBus() override;
    Ft232hBus(const Ft232hBus&) = delete;
    Ft232hBus& operator=(const Ft232hBus&) = delete;

    void write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) override;
    void wait() override;
    void set_reset(bool asserted) override;
    void delay_ms(std::uint32_t ms) override;
    std::uint32_t clock_hz() const override { return clock_hz_; }

    void set_backlight(bool on);  // no-op without a backlight pin
    const std::string& name() const { return usb_.name(); }
    std::uint64_t usb_out_bytes() const { return usb_out_bytes_; }  // MPSSE stream bytes sent, framing included
    unsigned transfer_timeout_ms() const { return transfer_timeout_ms_; }

private:
    struct Slot;
    void init_chip();
    void put(const std::uint8_t* bytes, std::size_t n);  // append to the stream
    void set_bits();                                      // append 80 value direction
    void end_burst();
    void submit_current();
    void await_slot(Slot& slot);
    void drain();                                         // every submitted transfer completed (or error)
    void poll(std::chrono::steady_clock::time_point deadline);
    void fail_pending();                                  // cancel and reap everything, then throw broken_
    void check_broken() const;
    bool failing() const { return !broken_.empty() || !failures_.empty(); }
    static void on_transfer(libusb_transfer* xfer);
    struct Failure {
        std::uint64_t number;
        std::size_t len;
        int status;  // libusb_transfer_status
        int actual;
    };
    std::string describe(const Failure& f) const;

    Ft232hOptions opt_;
    UsbDevice usb_;
    std::uint32_t clock_hz_ = 0;
    std::uint16_t divisor_ = 0;
    std::uint8_t cs_ = 0, dc_ = 0, reset_ = 0, backlight_ = 0, direction_ = 0;  // pin masks (0: none)
    std::uint8_t value_ = 0;  // ADBUS0-7 output levels as last sent
    bool cs_low_ = false;
    unsigned transfer_timeout_ms_ = 0;

    std::vector<std::unique_ptr<Slot>> slots_;
    std::size_t fill_ = 0;      // the slot being filled
    int in_flight_ = 0;
    std::uint64_t submitted_ = 0;  // transfers submitted so far (names them in errors)
    std::uint64_t usb_out_bytes_ = 0;
    std::vector<Failure> failures_;  // transfers that came back failed, not yet reported
    std::string broken_;        // the error reported; empty while healthy
    bool broken_gone_ = false;
};

}  // namespace glint::host
