// glint_host/usb.hpp — the small part of libusb-1.0 every USB transport needs: a context, opening a device
// by VID:PID (optionally at one bus:address), claiming an interface, control and bulk transfers that throw.
//
// Conventions
//   - UsbDevice owns its libusb context and handle (move-only; the destructor releases the claimed
//     interfaces, re-attaches kernel drivers it detached, closes and exits). One context per device keeps
//     transports independent: the FT232H and GUD transports never share event handling.
//   - Every failure is a BusError whose text starts with the device's name ("ft232h 0403:6014: ...") and
//     names the call and libusb_error_name(rc); LIBUSB_ERROR_NO_DEVICE is DeviceGone. throw_usb() does the
//     same for callers that run their own (asynchronous) transfers.
//   - Every transfer takes a timeout in ms; 0 (unlimited in libusb) is refused, so nothing can hang.
//   - Counters: transfers made here are added to the BusCounters passed to attach_counters() (optional).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "glint_host/bus.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace glint::host {

// "bus:addr" (decimal, as lsusb prints them) -> {bus, address}; "" -> {0, 0} meaning "any". Throws BusError.
struct UsbWhere {
    std::uint8_t bus = 0, address = 0;
    bool any() const { return bus == 0 && address == 0; }
};
UsbWhere parse_usb_where(const std::string& where);

// The name errors start with: "<label> VVVV:PPPP" plus " at bus:addr" when one was asked for.
std::string usb_device_name(const std::string& label, std::uint16_t vid, std::uint16_t pid,
                            const std::string& where);

// Throws DeviceGone for LIBUSB_ERROR_NO_DEVICE, BusError otherwise: "<name>: <what>: <LIBUSB_ERROR_x>".
[[noreturn]] void throw_usb(const std::string& name, const std::string& what, int libusb_rc);

class UsbDevice {
public:
    // Opens the first device with vid:pid (or the one at `where` = "bus:addr", which must match vid:pid).
    // `label` names the transport in messages ("ft232h", "gud"). Not found -> BusError
    // "<label> 0403:6014: not found (is it plugged in? permission: a udev rule ...)".
    static UsbDevice open(std::uint16_t vid, std::uint16_t pid, const std::string& where,
                          const std::string& label = "usb");

    UsbDevice(UsbDevice&& other) noexcept;
    UsbDevice& operator=(UsbDevice&& other) noexcept;
    UsbDevice(const UsbDevice&) = delete;
    UsbDevice& operator=(const UsbDevice&) = delete;
    ~UsbDevice();

    // Detaches a kernel driver bound to it (ftdi_sio, gud) if any, then claims it. Released in ~UsbDevice.
    void claim_interface(int interface_number);

    // bmRequestType's direction bit is set/cleared by the call; returns the bytes moved (control_in may
    // return fewer than `n`). Linux limits a control transfer to 4096 bytes of data.
    std::size_t control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                            std::uint16_t index, const std::uint8_t* data, std::size_t n,
                            unsigned timeout_ms = 1000);
    std::size_t control_in(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                           std::uint16_t index, std::uint8_t* data, std::size_t n, unsigned timeout_ms = 1000);

    // Synchronous bulk OUT of all n bytes (a short write is an error); `endpoint` without the 0x80 bit.
    void bulk_out(std::uint8_t endpoint, const std::uint8_t* bytes, std::size_t n, unsigned timeout_ms = 1000);
    // Synchronous bulk IN; returns the bytes received (<= n). `endpoint` with or without the 0x80 bit.
    std::size_t bulk_in(std::uint8_t endpoint, std::uint8_t* bytes, std::size_t n, unsigned timeout_ms = 1000);

    // Transfers made through this object add to these counters (bytes as data_bytes, calls, time).
    void attach_counters(BusCounters* counters) { counters_ = counters; }

    libusb_context* context() const { return ctx_; }
    libusb_device_handle* handle() const { return handle_; }
    const std::string& name() const { return name_; }
    std::uint8_t bus_number() const { return bus_; }
    std::uint8_t address() const { return address_; }
    // LIBUSB_SPEED_* (1 low, 2 full, 3 high, 4 super, 5 super+; 0 unknown).
    int speed() const { return speed_; }

private:
    UsbDevice() = default;
    void close() noexcept;

    libusb_context* ctx_ = nullptr;
    libusb_device_handle* handle_ = nullptr;
    std::string name_;
    std::uint8_t bus_ = 0, address_ = 0;
    int speed_ = 0;
    BusCounters* counters_ = nullptr;
    struct Claimed {
        int interface_number;
        bool reattach;
    };
    std::vector<Claimed> claimed_;
};

}  // namespace glint::host
