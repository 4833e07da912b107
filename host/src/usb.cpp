// usb.cpp — UsbDevice: libusb context + handle, open by VID:PID or bus:address, claim, transfers that throw.
//
// Conventions
//   - Every libusb return code is checked; failures go through throw_usb so messages read
//     "<label> VVVV:PPPP: <call>: LIBUSB_ERROR_x" and NO_DEVICE becomes DeviceGone.
//   - Time inside transfers is measured with steady_clock and added to the attached counters.
#include "glint_host/usb.hpp"

#include <libusb.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <utility>

namespace glint::host {

namespace {

std::string hex4(std::uint16_t v) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04x", v);
    return buf;
}

}  // namespace

UsbWhere parse_usb_where(const std::string& where) {
    UsbWhere w;
    if (where.empty()) return w;
    const auto colon = where.find(':');
    auto parse = [&](std::string_view s, std::uint8_t& out) {
        unsigned v = 0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc{} || p != s.data() + s.size() || v == 0 || v > 255)
            throw BusError("usb: bad device location '" + where + "' (want bus:address, e.g. 1:7)");
        out = static_cast<std::uint8_t>(v);
    };
    if (colon == std::string::npos) throw BusError("usb: bad device location '" + where + "' (want bus:address, e.g. 1:7)");
    const std::string_view sv(where);
    parse(sv.substr(0, colon), w.bus);
    parse(sv.substr(colon + 1), w.address);
    return w;
}

std::string usb_device_name(const std::string& label, std::uint16_t vid, std::uint16_t pid,
                            const std::string& where) {
    std::string s = label + " " + hex4(vid) + ":" + hex4(pid);
    if (!where.empty()) s += " at " + where;
    return s;
}

void throw_usb(const std::string& name, const std::string& what, int rc) {
    const std::string msg = name + ": " + what + ": " + libusb_error_name(rc);
    if (rc == LIBUSB_ERROR_NO_DEVICE) throw DeviceGone(msg + " (device gone)");
    throw BusError(msg);
}

UsbDevice UsbDevice::open(std::uint16_t vid, std::uint16_t pid, const std::string& where, const std::string& label) {
    const UsbWhere at = parse_usb_where(where);
    UsbDevice d;
    d.name_ = usb_device_name(label, vid, pid, where);
    if (const int rc = libusb_init(&d.ctx_); rc != 0) {
        d.ctx_ = nullptr;
        throw_usb(d.name_, "libusb_init", rc);
    }
    libusb_device** list = nullptr;
    const ssize_t count = libusb_get_device_list(d.ctx_, &list);
    if (count < 0) throw_usb(d.name_, "libusb_get_device_list", static_cast<int>(count));
    libusb_device* found = nullptr;
    bool location_mismatch = false;
    for (ssize_t i = 0; i < count; ++i) {
        libusb_device_descriptor desc{};
        if (libusb_get_device_descriptor(list[i], &desc) != 0) continue;
        const bool id_ok = desc.idVendor == vid && desc.idProduct == pid;
        const bool at_ok = at.any() || (libusb_get_bus_number(list[i]) == at.bus &&
                                        libusb_get_device_address(list[i]) == at.address);
        if (id_ok && at_ok) {
            found = list[i];
            break;
        }
        if (!at.any() && at_ok && !id_ok) location_mismatch = true;
    }
    int rc = 0;
    if (found) {
        rc = libusb_open(found, &d.handle_);
        if (rc == 0) {
            d.bus_ = libusb_get_bus_number(found);
            d.address_ = libusb_get_device_address(found);
            d.speed_ = libusb_get_device_speed(found);
        }
    }
    libusb_free_device_list(list, 1);
    if (!found) {
        if (location_mismatch)
            throw BusError(d.name_ + ": the device at " + where + " is not " + hex4(vid) + ":" + hex4(pid));
        throw BusError(d.name_ + ": not found (is it plugged in? permission: a udev rule such as SUBSYSTEM==\"usb\", "
                       "ATTR{idVendor}==\"" + hex4(vid) + "\", ATTR{idProduct}==\"" + hex4(pid) +
                       "\", MODE=\"0660\", GROUP=\"plugdev\")");
    }
    if (rc == LIBUSB_ERROR_ACCESS)
        throw BusError(d.name_ + ": libusb_open: LIBUSB_ERROR_ACCESS (permission: add a udev rule for " + hex4(vid) +
                       ":" + hex4(pid) + " or run as a member of its group)");
    if (rc != 0) {
        d.handle_ = nullptr;
        throw_usb(d.name_, "libusb_open", rc);
    }
    return d;
}

UsbDevice::UsbDevice(UsbDevice&& o) noexcept
    : ctx_(std::exchange(o.ctx_, nullptr)),
      handle_(std::exchange(o.handle_, nullptr)),
      name_(std::move(o.name_)),
      bus_(o.bus_),
      address_(o.address_),
      speed_(o.speed_),
      counters_(o.counters_),
      claimed_(std::move(o.claimed_)) {}

UsbDevice& UsbDevice::operator=(UsbDevice&& o) noexcept {
    if (this != &o) {
        close();
        ctx_ = std::exchange(o.ctx_, nullptr);
        handle_ = std::exchange(o.handle_, nullptr);
        name_ = std::move(o.name_);
        bus_ = o.bus_;
        address_ = o.address_;
        speed_ = o.speed_;
        counters_ = o.counters_;
        claimed_ = std::move(o.claimed_);
    }
    return *this;
}

UsbDevice::~UsbDevice() { close(); }

void UsbDevice::close() noexcept {
    if (handle_) {
        // Errors are ignored here: the device may be gone, and a destructor cannot report them.
        for (auto it = claimed_.rbegin(); it != claimed_.rend(); ++it) {
            libusb_release_interface(handle_, it->interface_number);
            if (it->reattach) libusb_attach_kernel_driver(handle_, it->interface_number);
        }
        libusb_close(handle_);
        handle_ = nullptr;
    }
    claimed_.clear();
    if (ctx_) {
        libusb_exit(ctx_);
        ctx_ = nullptr;
    }
}

void UsbDevice::claim_interface(int ifc) {
    bool reattach = false;
    const int active = libusb_kernel_driver_active(handle_, ifc);
    if (active == 1) {
        const int rc = libusb_detach_kernel_driver(handle_, ifc);
        if (rc != 0 && rc != LIBUSB_ERROR_NOT_FOUND) throw_usb(name_, "libusb_detach_kernel_driver", rc);
        reattach = rc == 0;
    } else if (active == LIBUSB_ERROR_NO_DEVICE) {
        throw_usb(name_, "libusb_kernel_driver_active", active);
    }
    // Other failures to ask (LIBUSB_ERROR_OTHER where usbfs lacks GETDRIVER, e.g. under umockdev) are not
    // fatal: the claim below answers LIBUSB_ERROR_BUSY if a driver does hold the interface.
    if (const int rc = libusb_claim_interface(handle_, ifc); rc != 0)
        throw_usb(name_, "libusb_claim_interface(" + std::to_string(ifc) + ")", rc);
    claimed_.push_back({ifc, reattach});
}

namespace {

struct Timed {
    BusCounters* c;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    void done(std::size_t bytes) const {
        if (!c) return;
        c->in_transfer += std::chrono::steady_clock::now() - t0;
        c->data_bytes += bytes;
        ++c->calls;
    }
};

std::string control_what(const char* dir, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                         unsigned timeout_ms) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "control %s request 0x%02x value 0x%04x index %u (timeout %u ms)", dir,
                  request, value, index, timeout_ms);
    return buf;
}

void check_timeout(const std::string& name, unsigned timeout_ms) {
    if (timeout_ms == 0) throw BusError(name + ": a transfer timeout of 0 (unlimited) is refused");
}

}  // namespace

std::size_t UsbDevice::control_out(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                                   std::uint16_t index, const std::uint8_t* data, std::size_t n,
                                   unsigned timeout_ms) {
    check_timeout(name_, timeout_ms);
    if (n > 4096 - 8) throw BusError(name_ + ": control transfer of " + std::to_string(n) + " bytes exceeds 4088");
    Timed t{counters_};
    const int rc = libusb_control_transfer(handle_, static_cast<std::uint8_t>(request_type & 0x7f), request, value,
                                           index, const_cast<unsigned char*>(data), static_cast<std::uint16_t>(n),
                                           timeout_ms);
    if (rc < 0) throw_usb(name_, control_what("out", request, value, index, timeout_ms), rc);
    t.done(static_cast<std::size_t>(rc));
    return static_cast<std::size_t>(rc);
}

std::size_t UsbDevice::control_in(std::uint8_t request_type, std::uint8_t request, std::uint16_t value,
                                  std::uint16_t index, std::uint8_t* data, std::size_t n, unsigned timeout_ms) {
    check_timeout(name_, timeout_ms);
    if (n > 4096 - 8) throw BusError(name_ + ": control transfer of " + std::to_string(n) + " bytes exceeds 4088");
    Timed t{counters_};
    const int rc = libusb_control_transfer(handle_, static_cast<std::uint8_t>(request_type | 0x80), request, value,
                                           index, data, static_cast<std::uint16_t>(n), timeout_ms);
    if (rc < 0) throw_usb(name_, control_what("in", request, value, index, timeout_ms), rc);
    t.done(static_cast<std::size_t>(rc));
    return static_cast<std::size_t>(rc);
}

void UsbDevice::bulk_out(std::uint8_t endpoint, const std::uint8_t* bytes, std::size_t n, unsigned timeout_ms) {
    check_timeout(name_, timeout_ms);
    const auto ep = static_cast<unsigned char>(endpoint & 0x7f);
    // The message is built only on failure: a frame may be many calls.
    const auto what = [&] {
        return "bulk out ep 0x" + hex4(ep).substr(2) + " of " + std::to_string(n) + " bytes (timeout " +
               std::to_string(timeout_ms) + " ms)";
    };
    if (n > 0x7fffffff) throw BusError(name_ + ": " + what() + ": too large");
    Timed t{counters_};
    int moved = 0;
    const int rc = libusb_bulk_transfer(handle_, ep, const_cast<unsigned char*>(bytes), static_cast<int>(n), &moved,
                                        timeout_ms);
    if (rc != 0) throw_usb(name_, what() + " after " + std::to_string(moved), rc);
    if (static_cast<std::size_t>(moved) != n)
        throw BusError(name_ + ": " + what() + ": short write of " + std::to_string(moved) + " bytes");
    t.done(n);
}

std::size_t UsbDevice::bulk_in(std::uint8_t endpoint, std::uint8_t* bytes, std::size_t n, unsigned timeout_ms) {
    check_timeout(name_, timeout_ms);
    const auto ep = static_cast<unsigned char>(endpoint | 0x80);
    const auto what = [&] {
        return "bulk in ep 0x" + hex4(ep).substr(2) + " of up to " + std::to_string(n) + " bytes (timeout " +
               std::to_string(timeout_ms) + " ms)";
    };
    if (n > 0x7fffffff) throw BusError(name_ + ": " + what() + ": too large");
    Timed t{counters_};
    int moved = 0;
    const int rc = libusb_bulk_transfer(handle_, ep, bytes, static_cast<int>(n), &moved, timeout_ms);
    if (rc != 0) throw_usb(name_, what(), rc);
    t.done(static_cast<std::size_t>(moved));
    return static_cast<std::size_t>(moved);
}

}  // namespace glint::host
