// ft232h.cpp — Ft232hBus: the panel bus as one MPSSE command stream over asynchronous libusb bulk transfers.
//
// Conventions
//   - The stream rule and the batching rule are in ft232h.hpp; tests/host/ft232h_gen.py implements them a
//     second time to write the capture this code must match byte for byte.
//   - libusb callbacks only record (status, completion); errors are raised by the calling thread after
//     libusb_handle_events returns, once every transfer in flight is back (a transfer is never freed or
//     reused while libusb owns it).
//   - Time inside libusb (submits, event handling, init's synchronous transfers) goes to
//     counters_.in_transfer.
#include "glint_host/ft232h.hpp"

#include <libusb.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace glint::host {

namespace {

// FTDI vendor requests (bmRequestType 0x40: vendor, device, OUT; wIndex = interface A = 1).
constexpr std::uint8_t ftdi_request_type = 0x40;
constexpr std::uint8_t sio_reset = 0x00, sio_set_latency_timer = 0x09, sio_set_bitmode = 0x0B;
constexpr std::uint16_t sio_reset_sio = 0, sio_reset_purge_rx = 1, sio_reset_purge_tx = 2;
constexpr std::uint16_t bitmode_reset = 0x00, bitmode_mpsse = 0x02;
constexpr std::uint16_t interface_a = 1;

// MPSSE opcodes (FTDI AN_108).
constexpr std::uint8_t set_bits_low = 0x80, bytes_out_neg_msb = 0x11, loopback_off = 0x85, set_divisor = 0x86,
                       send_immediate = 0x87, clk_div5_off = 0x8A, three_phase_off = 0x8D, adaptive_off = 0x97;
constexpr std::uint8_t bad_opcode = 0xAA;  // answered with FA AA: the sync check of FTDI AN_135
constexpr std::size_t max_command_bytes = 65536;  // a 16-bit length field of (n - 1)

constexpr std::uint8_t pin_sck = 0x01, pin_mosi = 0x02, pin_cs = 0x08;
constexpr unsigned out_endpoint = 0x02, in_endpoint = 0x81;
constexpr std::size_t in_packet = 512;  // one high-speed packet: 2 modem-status bytes, then data
constexpr std::size_t fifo_bytes = 1024;  // the FT232H's TX FIFO: what may still be unclocked after a completion

using clock = std::chrono::steady_clock;

std::uint8_t pin_mask(int pin, const char* what) {
    if (pin == -1) return 0;
    if (pin < 4 || pin > 7)
        throw std::invalid_argument(std::string("ft232h: ") + what + " pin must be ADBUS4..7 (4..7) or -1, not " +
                                    std::to_string(pin));
    return static_cast<std::uint8_t>(1u << pin);
}

}  // namespace

std::uint16_t ft232h_divisor(std::uint32_t hz) {
    constexpr std::uint32_t top = 30'000'000;  // 60 MHz / 2
    if (hz >= top) return 0;
    if (hz == 0) throw std::invalid_argument("ft232h: SPI clock of 0 Hz");
    const std::uint32_t div = (top + hz - 1) / hz - 1;  // smallest with top / (1 + div) <= hz
    if (div > 0xFFFF)
        throw std::invalid_argument("ft232h: SPI clock " + std::to_string(hz) + " Hz is below the slowest, 458 Hz");
    return static_cast<std::uint16_t>(div);
}

std::uint32_t ft232h_clock_hz(std::uint16_t divisor) { return 30'000'000u / (1u + divisor); }

struct Ft232hBus::Slot {
    Ft232hBus* bus = nullptr;
    libusb_transfer* xfer = nullptr;
    std::vector<std::uint8_t> buf;
    std::size_t len = 0;
    bool in_flight = false;
    std::uint64_t number = 0;  // 1-based count of bulk OUT transfers, for messages
};

namespace {

// Options are checked before the device is opened, so a bad one is std::invalid_argument on any machine.
const Ft232hOptions& checked(const Ft232hOptions& o) {
    const std::uint8_t dc = pin_mask(o.dc_pin, "D/C"), rst = pin_mask(o.reset_pin, "RESET"),
                       bl = pin_mask(o.backlight_pin, "backlight");
    if (!dc) throw std::invalid_argument("ft232h: the D/C pin is required");
    if ((dc & rst) || (dc & bl) || (rst & bl))
        throw std::invalid_argument("ft232h: D/C, RESET and backlight need different pins");
    if (o.transfer_bytes < 64 || o.transfer_bytes > (1u << 20))
        throw std::invalid_argument("ft232h: transfer_bytes must be 64 .. 1 MiB");
    if (o.in_flight < 1 || o.in_flight > 64) throw std::invalid_argument("ft232h: in_flight must be 1 .. 64");
    if (o.timeout_ms == 0) throw std::invalid_argument("ft232h: a timeout of 0 would be unlimited");
    ft232h_divisor(o.clock_hz);
    return o;
}

}  // namespace

Ft232hBus::Ft232hBus(const Ft232hOptions& options)
    : opt_(checked(options)), usb_(UsbDevice::open(options.vid, options.pid, options.where, "ft232h")) {
    cs_ = pin_cs;
    dc_ = pin_mask(opt_.dc_pin, "D/C");
    reset_ = pin_mask(opt_.reset_pin, "RESET");
    backlight_ = pin_mask(opt_.backlight_pin, "backlight");
    divisor_ = ft232h_divisor(opt_.clock_hz);
    clock_hz_ = ft232h_clock_hz(divisor_);
    direction_ = static_cast<std::uint8_t>(pin_sck | pin_mosi | cs_ | dc_ | reset_ | backlight_);
    // Idle: SCK low (mode 0), CS high, RESET released, backlight on, D/C low.
    value_ = static_cast<std::uint8_t>(cs_ | reset_ | backlight_);

    // A transfer waits behind up to in_flight - 1 others, each taking its bytes' wire time; twice that, so a
    // slow clock never looks like a dead device.
    const std::uint64_t wire_ms =
        (static_cast<std::uint64_t>(opt_.transfer_bytes) * 8 * 1000 + clock_hz_ - 1) / clock_hz_;
    transfer_timeout_ms_ = static_cast<unsigned>(
        std::min<std::uint64_t>(opt_.timeout_ms + 2 * static_cast<std::uint64_t>(opt_.in_flight) * wire_ms, 600'000));

    try {
        for (int i = 0; i < opt_.in_flight; ++i) {
            auto s = std::make_unique<Slot>();
            s->bus = this;
            s->buf.resize(opt_.transfer_bytes);
            s->xfer = libusb_alloc_transfer(0);
            if (!s->xfer) throw BusError(name() + ": libusb_alloc_transfer failed");
            slots_.push_back(std::move(s));
        }
        init_chip();
    } catch (...) {  // no destructor runs for a constructor that throws
        for (auto& s : slots_)
            if (!s->in_flight) libusb_free_transfer(s->xfer);
        slots_.clear();
        throw;
    }
}

Ft232hBus::~Ft232hBus() {
    if (broken_.empty()) {
        try {
            wait();
        } catch (const std::exception&) {  // a destructor cannot report it; the device may be gone
        }
    }
    for (auto& s : slots_)
        if (s->in_flight) libusb_cancel_transfer(s->xfer);
    const auto deadline = clock::now() + std::chrono::milliseconds(2000);
    while (in_flight_ > 0 && clock::now() < deadline) {
        timeval tv{0, 50'000};
        if (libusb_handle_events_timeout_completed(usb_.context(), &tv, nullptr) < 0) break;
    }
    // A transfer libusb still owns is left to libusb_close/libusb_exit (freeing it here would be a
    // use-after-free if its callback ran).
    for (auto& s : slots_)
        if (!s->in_flight) libusb_free_transfer(s->xfer);
}

void Ft232hBus::init_chip() {
    usb_.claim_interface(0);
    const auto control = [&](std::uint8_t request, std::uint16_t value) {
        const auto t0 = clock::now();
        usb_.control_out(ftdi_request_type, request, value, interface_a, nullptr, 0, opt_.timeout_ms);
        counters_.in_transfer += clock::now() - t0;
        ++counters_.calls;
    };
    // pyftdi's order: reset, latency, bit mode off, purge both FIFOs, then MPSSE with the output pins.
    control(sio_reset, sio_reset_sio);
    control(sio_set_latency_timer, opt_.latency_ms);
    control(sio_set_bitmode, bitmode_reset << 8);
    control(sio_reset, sio_reset_purge_rx);
    control(sio_reset, sio_reset_purge_tx);
    control(sio_set_bitmode, static_cast<std::uint16_t>(bitmode_mpsse << 8 | direction_));

    // The MPSSE setup and the sync check (a bad opcode, flushed at once) in one OUT transfer.
    const std::uint8_t setup[] = {clk_div5_off,
                                  adaptive_off,
                                  three_phase_off,
                                  set_divisor,
                                  static_cast<std::uint8_t>(divisor_ & 0xFF),
                                  static_cast<std::uint8_t>(divisor_ >> 8),
                                  loopback_off,
                                  set_bits_low,
                                  value_,
                                  direction_,
                                  bad_opcode,
                                  send_immediate};
    put(setup, sizeof setup);
    submit_current();
    drain();

    // Expect FA AA (after each packet's two modem-status bytes). FA and another opcode: the chip rejected
    // one of the setup commands (not an H-series MPSSE).
    std::vector<std::uint8_t> answer;
    const auto deadline = clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
    std::uint8_t packet[in_packet];
    while (clock::now() < deadline) {
        const auto t0 = clock::now();
        std::size_t n = 0;
        try {
            n = usb_.bulk_in(in_endpoint, packet, sizeof packet, opt_.timeout_ms);
        } catch (const DeviceGone&) {
            throw;
        } catch (const BusError& e) {
            throw BusError(std::string(e.what()) + " (reading the MPSSE's answer to its sync check)");
        }
        counters_.in_transfer += clock::now() - t0;
        ++counters_.calls;
        if (n > 2) answer.insert(answer.end(), packet + 2, packet + n);
        for (std::size_t i = 0; i + 1 < answer.size(); ++i)
            if (answer[i] == 0xFA) {
                if (answer[i + 1] == bad_opcode) return;
                char hex[8];
                std::snprintf(hex, sizeof hex, "0x%02X", answer[i + 1]);
                throw BusError(name() + ": the MPSSE rejected command " + hex + " (not an FT232H/FT2232H?)");
            }
    }
    throw BusError(name() + ": the MPSSE did not answer its sync check within " + std::to_string(opt_.timeout_ms) +
                   " ms (not in MPSSE mode? another program using the chip?)");
}

void Ft232hBus::check_broken() const {
    if (broken_.empty()) return;
    if (broken_gone_) throw DeviceGone(broken_);
    throw BusError(broken_);
}

void Ft232hBus::put(const std::uint8_t* bytes, std::size_t n) {
    while (n > 0) {
        Slot& s = *slots_[fill_];
        if (s.in_flight) await_slot(s);
        const std::size_t k = std::min(n, s.buf.size() - s.len);
        std::memcpy(s.buf.data() + s.len, bytes, k);
        s.len += k;
        bytes += k;
        n -= k;
        if (s.len == s.buf.size()) submit_current();
    }
}

void Ft232hBus::set_bits() {
    const std::uint8_t cmd[] = {set_bits_low, value_, direction_};
    put(cmd, sizeof cmd);
}

void Ft232hBus::end_burst() {
    if (!cs_low_) return;
    value_ = static_cast<std::uint8_t>(value_ | cs_);
    cs_low_ = false;
    set_bits();
}

void Ft232hBus::write(panel::Dc dc, const std::uint8_t* bytes, std::size_t n) {
    check_broken();
    if (n == 0) return;
    (dc == panel::Dc::command ? counters_.command_bytes : counters_.data_bytes) += n;
    const std::uint8_t level = dc == panel::Dc::data ? dc_ : 0;
    if (!cs_low_ || (value_ & dc_) != level) {
        value_ = static_cast<std::uint8_t>((value_ & ~(cs_ | dc_)) | level);
        cs_low_ = true;
        set_bits();
    }
    while (n > 0) {
        const std::size_t k = std::min(n, max_command_bytes);
        const std::uint8_t head[] = {bytes_out_neg_msb, static_cast<std::uint8_t>((k - 1) & 0xFF),
                                     static_cast<std::uint8_t>((k - 1) >> 8)};
        put(head, sizeof head);
        put(bytes, k);
        bytes += k;
        n -= k;
    }
}

void Ft232hBus::wait() {
    check_broken();
    end_burst();
    submit_current();
    drain();
}

void Ft232hBus::set_reset(bool asserted) {
    check_broken();
    if (!reset_) return;
    end_burst();
    value_ = static_cast<std::uint8_t>(asserted ? value_ & ~reset_ : value_ | reset_);
    set_bits();
}

void Ft232hBus::set_backlight(bool on) {
    check_broken();
    if (!backlight_) return;
    end_burst();
    value_ = static_cast<std::uint8_t>(on ? value_ | backlight_ : value_ & ~backlight_);
    set_bits();
    wait();
}

void Ft232hBus::delay_ms(std::uint32_t ms) {
    wait();
    // The completions say the bytes reached the bridge; up to a FIFO of them may still be on their way out.
    const auto drain_us = (fifo_bytes * 8 * 1'000'000 + clock_hz_ - 1) / clock_hz_;
    std::this_thread::sleep_for(std::chrono::milliseconds(ms) + std::chrono::microseconds(drain_us));
}

void Ft232hBus::submit_current() {
    Slot& s = *slots_[fill_];
    if (s.len == 0) return;
    s.number = ++submitted_;
    libusb_fill_bulk_transfer(s.xfer, usb_.handle(), out_endpoint, s.buf.data(), static_cast<int>(s.len),
                              &Ft232hBus::on_transfer, &s, transfer_timeout_ms_);
    const auto t0 = clock::now();
    const int rc = libusb_submit_transfer(s.xfer);
    counters_.in_transfer += clock::now() - t0;
    if (rc != 0) {
        s.len = 0;
        broken_ = name() + ": submitting bulk OUT transfer " + std::to_string(s.number) + ": " + libusb_error_name(rc);
        broken_gone_ = rc == LIBUSB_ERROR_NO_DEVICE;
        if (broken_gone_) broken_ += " (device gone)";
        fail_pending();
    }
    s.in_flight = true;
    ++in_flight_;
    usb_out_bytes_ += s.len;
    fill_ = (fill_ + 1) % slots_.size();
}

void Ft232hBus::on_transfer(libusb_transfer* xfer) {
    Slot& s = *static_cast<Slot*>(xfer->user_data);
    Ft232hBus& b = *s.bus;
    s.in_flight = false;
    --b.in_flight_;
    const std::size_t len = s.len;
    s.len = 0;
    if (xfer->status == LIBUSB_TRANSFER_COMPLETED && static_cast<std::size_t>(xfer->actual_length) == len) {
        ++b.counters_.calls;
        return;
    }
    // Reported once everything is back (fail_pending), as the earliest failed transfer of the stream: the
    // callbacks need not come in stream order (umockdev reaps timed-out transfers newest first).
    b.failures_.push_back({s.number, len, static_cast<int>(xfer->status), xfer->actual_length});
}

std::string Ft232hBus::describe(const Failure& f) const {
    std::string what = name() + ": bulk OUT transfer " + std::to_string(f.number) + " (" + std::to_string(f.len) +
                       " bytes)";
    switch (f.status) {
        case LIBUSB_TRANSFER_COMPLETED:
            return what + ": short: " + std::to_string(f.actual) + " bytes taken";
        case LIBUSB_TRANSFER_TIMED_OUT:
            return what + " timed out after " + std::to_string(transfer_timeout_ms_) +
                   " ms: LIBUSB_TRANSFER_TIMED_OUT (the bridge did not take the bytes: unplugged, or not the "
                   "device this stream was meant for)";
        case LIBUSB_TRANSFER_NO_DEVICE: return what + ": LIBUSB_TRANSFER_NO_DEVICE (device gone)";
        default: return what + ": " + libusb_error_name(f.status);
    }
}

void Ft232hBus::poll(clock::time_point deadline) {
    timeval tv{0, 50'000};
    const auto t0 = clock::now();
    const int rc = libusb_handle_events_timeout_completed(usb_.context(), &tv, nullptr);
    counters_.in_transfer += clock::now() - t0;
    if (rc < 0 && rc != LIBUSB_ERROR_INTERRUPTED && broken_.empty()) {
        broken_ = name() + ": libusb_handle_events: " + libusb_error_name(rc);
        broken_gone_ = rc == LIBUSB_ERROR_NO_DEVICE;
    }
    // libusb times transfers out itself; this is the backstop should it not.
    if (!failing() && clock::now() > deadline)
        broken_ = name() + ": bulk OUT transfers did not complete within " + std::to_string(transfer_timeout_ms_) +
                  " ms plus 2 s (libusb did not time them out)";
}

void Ft232hBus::await_slot(Slot& slot) {
    const auto deadline = clock::now() + std::chrono::milliseconds(transfer_timeout_ms_ + 2000);
    while (slot.in_flight && !failing()) poll(deadline);
    if (failing()) fail_pending();
}

void Ft232hBus::drain() {
    const auto deadline = clock::now() + std::chrono::milliseconds(transfer_timeout_ms_ + 2000);
    while (in_flight_ > 0 && !failing()) poll(deadline);
    if (failing()) fail_pending();
}

void Ft232hBus::fail_pending() {
    for (auto& s : slots_)
        if (s->in_flight) libusb_cancel_transfer(s->xfer);
    const auto deadline = clock::now() + std::chrono::milliseconds(2000);
    while (in_flight_ > 0 && clock::now() < deadline) {
        timeval tv{0, 50'000};
        if (libusb_handle_events_timeout_completed(usb_.context(), &tv, nullptr) < 0) break;
    }
    for (auto& s : slots_)
        if (!s->in_flight) s->len = 0;  // nothing more goes out of a broken bus
    if (broken_.empty() && !failures_.empty()) {
        // The earliest transfer that failed for a reason of its own; our cancellations only if nothing else.
        const Failure* pick = nullptr;
        for (const Failure& f : failures_) {
            const bool own = f.status != LIBUSB_TRANSFER_CANCELLED;
            const bool pick_own = pick && pick->status != LIBUSB_TRANSFER_CANCELLED;
            if (!pick || (own && !pick_own) || (own == pick_own && f.number < pick->number)) pick = &f;
        }
        broken_ = describe(*pick);
        broken_gone_ = pick->status == LIBUSB_TRANSFER_NO_DEVICE;
    }
    failures_.clear();
    check_broken();
}

}  // namespace glint::host
