// gud.cpp — GudDisplay: the GUD protocol's host side over libusb-1.0 (UsbDevice for opening and claiming).
//
// Conventions
//   - Wire structs are packed little-endian, built and read byte by byte (put_le / get_le), never by casting
//     a C struct: the sizes (30, 24, 5, 25 bytes) are the protocol's, not the compiler's.
//   - Control transfers go straight to libusb_control_transfer on UsbDevice's handle, because the stall
//     (LIBUSB_ERROR_PIPE) must be told apart from other failures to read GET_STATUS; errors still go through
//     throw_usb, so texts and DeviceGone match the other USB transports.
//   - The request sequence mirrors the kernel driver's (see gud.hpp); where this file departs from it, a
//     comment says so and why.
#include "glint_host/gud.hpp"

#include <libusb.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <utility>

#include "glint_host/usb.hpp"

namespace glint::host {

namespace {

// Requests (K: include/drm/gud.h).
enum Request : std::uint8_t {
    get_status = 0x00,
    get_descriptor = 0x01,
    get_formats = 0x40,
    get_connectors = 0x50,
    get_connector_status = 0x54,
    get_connector_modes = 0x55,
    set_connector_force_detect = 0x53,
    set_buffer = 0x60,
    set_state_check = 0x61,
    set_state_commit = 0x62,
    set_controller_enable = 0x63,
    set_display_enable = 0x64,
};

const char* request_name(std::uint8_t r) {
    switch (r) {
        case get_status: return "GET_STATUS";
        case get_descriptor: return "GET_DESCRIPTOR";
        case get_formats: return "GET_FORMATS";
        case get_connectors: return "GET_CONNECTORS";
        case get_connector_status: return "GET_CONNECTOR_STATUS";
        case get_connector_modes: return "GET_CONNECTOR_MODES";
        case set_connector_force_detect: return "SET_CONNECTOR_FORCE_DETECT";
        case set_buffer: return "SET_BUFFER";
        case set_state_check: return "SET_STATE_CHECK";
        case set_state_commit: return "SET_STATE_COMMIT";
        case set_controller_enable: return "SET_CONTROLLER_ENABLE";
        case set_display_enable: return "SET_DISPLAY_ENABLE";
        default: return "request";
    }
}

std::string status_name(std::uint8_t s) {
    switch (s) {
        case 0: return "OK";
        case 1: return "BUSY";
        case 2: return "REQUEST_NOT_SUPPORTED";
        case 3: return "PROTOCOL_ERROR";
        case 4: return "INVALID_PARAMETER";
        case 5: return "ERROR";
        default: return "unknown status " + std::to_string(s);
    }
}

// bmRequestType: vendor | interface, | IN for GET (libusb's enums do not combine in C++20 without casts).
constexpr std::uint8_t type_out = 0x41;
constexpr std::uint8_t type_in = 0xC1;

constexpr std::size_t descriptor_size = 30, mode_size = 24, connector_size = 5, set_buffer_size = 25;
constexpr std::size_t formats_max = 32, connectors_max = 32, modes_max = 128;
constexpr std::size_t buffer_cap = std::size_t{64} << 20;  // the kernel's cap on a device's buffer

std::uint32_t get_le(const std::uint8_t* p, int bytes) {
    std::uint32_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
void put_le(std::vector<std::uint8_t>& out, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::string hex(std::uint32_t v, int digits) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%0*x", digits, v);
    return buf;
}
std::string id_text(const UsbId& id) { return hex(id.vid, 4) + ":" + hex(id.pid, 4); }
std::string ids_text(const std::vector<UsbId>& ids) {
    std::string s;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (i > 0) s += i + 1 == ids.size() ? " or " : ", ";
        s += id_text(ids[i]);
    }
    return s;
}
std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }
std::string rect_text(const panel::Rect& r) {
    return size_text(r.width, r.height) + " at " + std::to_string(r.x) + "," + std::to_string(r.y);
}

GudMode parse_mode(const std::uint8_t* p) {
    GudMode m;
    m.clock = get_le(p, 4);
    std::uint16_t* f[] = {&m.hdisplay, &m.hsync_start, &m.hsync_end, &m.htotal,
                          &m.vdisplay, &m.vsync_start, &m.vsync_end, &m.vtotal};
    for (int i = 0; i < 8; ++i) *f[i] = static_cast<std::uint16_t>(get_le(p + 4 + 2 * i, 2));
    m.flags = get_le(p + 20, 4);
    return m;
}
void put_mode(std::vector<std::uint8_t>& out, const GudMode& m) {
    put_le(out, m.clock, 4);
    for (std::uint16_t v : {m.hdisplay, m.hsync_start, m.hsync_end, m.htotal, m.vdisplay, m.vsync_start, m.vsync_end, m.vtotal})
        put_le(out, v, 2);
    put_le(out, m.flags, 4);
}

// Which of `ids` to open, found by a look at the bus of our own (UsbDevice::open takes one VID:PID and its
// "not found" text names only that one; this names them all).
UsbId find_device(const GudOptions& o) {
    const UsbWhere at = parse_usb_where(o.where);
    const std::string want = ids_text(o.ids);
    libusb_context* ctx = nullptr;
    if (const int rc = libusb_init(&ctx); rc != 0) throw_usb("gud", "libusb_init", rc);
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(ctx, &list);
    std::optional<UsbId> found;
    std::optional<UsbId> other;  // the device at `where` when it is not one of ids
    for (ssize_t i = 0; i < n && !found; ++i) {
        libusb_device_descriptor d{};
        if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
        const bool at_ok = at.any() || (libusb_get_bus_number(list[i]) == at.bus && libusb_get_device_address(list[i]) == at.address);
        if (!at_ok) continue;
        const UsbId id{d.idVendor, d.idProduct};
        const bool listed = std::any_of(o.ids.begin(), o.ids.end(), [&](const UsbId& x) { return x.vid == id.vid && x.pid == id.pid; });
        if (listed)
            found = id;
        else if (!at.any())
            other = id;
    }
    if (n >= 0) libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    if (n < 0) throw_usb("gud", "libusb_get_device_list", static_cast<int>(n));
    if (found) return *found;
    if (other) throw BusError("gud: the device at " + o.where + " is " + id_text(*other) + ", not " + want);
    throw BusError("gud: no device " + want + " found" + (at.any() ? "" : " at " + o.where));
}

int transfer_error(int status) {
    switch (status) {
        case LIBUSB_TRANSFER_TIMED_OUT: return LIBUSB_ERROR_TIMEOUT;
        case LIBUSB_TRANSFER_STALL: return LIBUSB_ERROR_PIPE;
        case LIBUSB_TRANSFER_NO_DEVICE: return LIBUSB_ERROR_NO_DEVICE;
        case LIBUSB_TRANSFER_OVERFLOW: return LIBUSB_ERROR_OVERFLOW;
        case LIBUSB_TRANSFER_CANCELLED: return LIBUSB_ERROR_INTERRUPTED;
        default: return LIBUSB_ERROR_IO;
    }
}

}  // namespace

const char* gud_format_name(GudFormat f) {
    switch (f) {
        case GudFormat::r1: return "R1";
        case GudFormat::r8: return "R8";
        case GudFormat::xrgb1111: return "XRGB1111";
        case GudFormat::rgb332: return "RGB332";
        case GudFormat::rgb565: return "RGB565";
        case GudFormat::rgb888: return "RGB888";
        case GudFormat::xrgb8888: return "XRGB8888";
        case GudFormat::argb8888: return "ARGB8888";
    }
    return "?";
}

int gud_format_bits(std::uint8_t code) {
    switch (code) {
        case 0x01: return 1;
        case 0x08: return 8;
        case 0x20: return 4;
        case 0x30: return 8;
        case 0x40: return 16;
        case 0x50: return 24;
        case 0x80:
        case 0x81: return 32;
        default: return 0;
    }
}

std::size_t gud_pitch(GudFormat f, int width) {
    if (width <= 0) return 0;
    const auto bits = static_cast<std::size_t>(gud_format_bits(static_cast<std::uint8_t>(f)));
    return (static_cast<std::size_t>(width) * bits + 7) / 8;
}

std::vector<GudBand> gud_bands(GudFormat f, const panel::Rect& r, std::size_t max_buffer) {
    std::vector<GudBand> bands;
    if (r.empty()) return bands;
    panel::Rect a = r;
    if (f == GudFormat::r1) {  // rows start on a byte boundary (K: gud_xrgb8888_to_r124)
        a.x = r.x & ~7;
        a.width = r.x + r.width - a.x;
    }
    const std::size_t pitch = gud_pitch(f, a.width);
    if (pitch > max_buffer)
        throw BusError("gud: a row of " + std::to_string(pitch) + " bytes exceeds the device's buffer of " +
                       std::to_string(max_buffer) + " bytes");
    // The kernel's split (gud_flush_work): as many whole rows as fit, the last band takes the rest.
    const int lines = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(a.height), max_buffer / pitch));
    for (int y = a.y; y < a.y + a.height; y += lines) {
        const int h = std::min(lines, a.y + a.height - y);
        bands.push_back({{a.x, y, a.width, h}, pitch * static_cast<std::size_t>(h)});
    }
    return bands;
}

void gud_pack(GudFormat f, const panel::Rect& r, const std::uint8_t* frame, int frame_width, std::uint8_t* out) {
    const auto at = [&](int x, int y) {
        return frame + (static_cast<std::size_t>(y) * static_cast<std::size_t>(frame_width) + static_cast<std::size_t>(x)) * 2;
    };
    const auto load = [](const std::uint8_t* p) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);  // native order, as glint's Rgb565 stores it
        return v;
    };
    // 5/6-bit channels widened by bit replication (0x1f -> 0xff), as DRM's RGB565 -> XRGB8888 helpers do.
    const auto r8 = [](std::uint16_t v) { return static_cast<unsigned>(((v >> 11) << 3) | (v >> 13)); };
    const auto g8 = [](std::uint16_t v) { return static_cast<unsigned>((((v >> 5) & 0x3f) << 2) | ((v >> 9) & 0x3)); };
    const auto b8 = [](std::uint16_t v) { return static_cast<unsigned>(((v & 0x1f) << 3) | ((v >> 2) & 0x7)); };
    const std::size_t pitch = gud_pitch(f, r.width);
    for (int y = 0; y < r.height; ++y) {
        const std::uint8_t* src = at(r.x, r.y + y);
        std::uint8_t* dst = out + static_cast<std::size_t>(y) * pitch;
        switch (f) {
            case GudFormat::rgb565:
                if constexpr (std::endian::native == std::endian::little) {
                    std::memcpy(dst, src, pitch);
                } else {
                    for (int x = 0; x < r.width; ++x) {
                        const std::uint16_t v = load(src + 2 * x);
                        dst[2 * x] = static_cast<std::uint8_t>(v);
                        dst[2 * x + 1] = static_cast<std::uint8_t>(v >> 8);
                    }
                }
                break;
            case GudFormat::r1:
                std::memset(dst, 0, pitch);
                for (int x = 0; x < r.width; ++x) {
                    const std::uint16_t v = load(src + 2 * x);
                    // drm_fb_xrgb8888_to_gray8's BT.601 weights, then the kernel's >> 7 to one bit.
                    const unsigned grey = (3 * r8(v) + 6 * g8(v) + b8(v)) / 10;
                    if (grey >= 128) dst[x >> 3] = static_cast<std::uint8_t>(dst[x >> 3] | (0x80u >> (x & 7)));
                }
                break;
            case GudFormat::xrgb8888:
                for (int x = 0; x < r.width; ++x) {
                    const std::uint16_t v = load(src + 2 * x);
                    dst[4 * x] = static_cast<std::uint8_t>(b8(v));
                    dst[4 * x + 1] = static_cast<std::uint8_t>(g8(v));
                    dst[4 * x + 2] = static_cast<std::uint8_t>(r8(v));
                    dst[4 * x + 3] = 0;
                }
                break;
            default: throw BusError(std::string("gud: cannot pack ") + gud_format_name(f));
        }
    }
}

struct GudDisplay::State {
    GudOptions opt;
    std::optional<UsbDevice> usb;
    std::string name = "gud";
    int interface_number = -1;
    std::uint8_t endpoint = 0;
    GudDescriptor desc;
    GudFormat format = GudFormat::rgb565;
    std::vector<GudMode> modes;
    GudMode mode;
    int connector = 0;
    std::size_t max_buffer = 0;
    bool prev_flush_failed = false;
    BusCounters counters;

    // The bulk transfer left in flight by an asynchronous flush, and the two band buffers: one is packed
    // while the other is on the bus.
    libusb_transfer* xfer = nullptr;
    int xfer_done = 0;
    bool xfer_inflight = false;
    std::string xfer_what;
    std::vector<std::uint8_t> buf[2];
    int spare = 0;

    libusb_device_handle* handle() const { return usb->handle(); }

    // Time inside libusb, successful or not.
    template <typename F>
    int timed(F&& f) {
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = f();
        counters.in_transfer += std::chrono::steady_clock::now() - t0;
        ++counters.calls;
        return rc;
    }

    int raw_control(bool in, std::uint8_t request, std::uint16_t value, std::uint8_t* data, std::size_t n) {
        const int rc = timed([&] {
            return libusb_control_transfer(handle(), in ? type_in : type_out, request, value,
                                           static_cast<std::uint16_t>(interface_number), data,
                                           static_cast<std::uint16_t>(n), opt.control_timeout_ms);
        });
        if (rc > 0) counters.command_bytes += static_cast<std::uint64_t>(rc);
        return rc;
    }

    std::string what(bool in, std::uint8_t request, std::uint16_t value) const {
        std::string s = request_name(request);
        if (value != 0) s += "(" + std::to_string(value) + ")";
        return s + " (control " + (in ? "in" : "out") + ", timeout " + std::to_string(opt.control_timeout_ms) + " ms)";
    }

    // K: gud_usb_transfer: GET_STATUS after a stall, and after every SET with STATUS_ON_SET.
    std::size_t transfer(bool in, std::uint8_t request, std::uint16_t value, std::uint8_t* data, std::size_t n) {
        const int rc = raw_control(in, request, value, data, n);
        if (rc == LIBUSB_ERROR_PIPE || (desc.status_on_set() && !in && rc >= 0)) {
            std::uint8_t status = 0xff;
            const int src = raw_control(true, get_status, 0, &status, 1);
            const std::string after = std::string("GET_STATUS after ") + request_name(request);
            if (src < 0) throw_usb(name, after + " (control in, timeout " + std::to_string(opt.control_timeout_ms) + " ms)", src);
            if (src != 1) throw BusError(name + ": " + after + ": " + std::to_string(src) + " bytes (want 1)");
            const std::string stalled = rc == LIBUSB_ERROR_PIPE ? " stalled" : "";
            if (status != 0)
                throw BusError(name + ": " + request_name(request) + stalled + ": device status " + status_name(status) +
                               " (" + std::to_string(status) + ")");
            if (rc == LIBUSB_ERROR_PIPE)
                throw BusError(name + ": " + request_name(request) + " stalled (LIBUSB_ERROR_PIPE) with device status OK");
        }
        if (rc < 0) throw_usb(name, what(in, request, value), rc);
        return static_cast<std::size_t>(rc);
    }
    std::size_t get(std::uint8_t request, std::uint16_t value, std::uint8_t* data, std::size_t n) {
        return transfer(true, request, value, data, n);
    }
    void set(std::uint8_t request, std::uint16_t value, const std::vector<std::uint8_t>& data) {
        // libusb takes a non-const buffer for both directions; an OUT transfer only reads it.
        const std::size_t moved = transfer(false, request, value, const_cast<std::uint8_t*>(data.data()), data.size());
        if (moved != data.size())
            throw BusError(name + ": " + request_name(request) + ": " + std::to_string(moved) + " of " +
                           std::to_string(data.size()) + " bytes sent");
    }

    void open();
    void find_interface();
    void read_descriptor();
    void read_formats();
    void choose_connector_and_mode();
    void close() noexcept;
    void bulk(const std::vector<std::uint8_t>& bytes, std::size_t n, const std::string& band, bool async);
    void wait();
};

void GudDisplay::State::find_interface() {
    libusb_config_descriptor* cfg = nullptr;
    if (const int rc = libusb_get_active_config_descriptor(libusb_get_device(handle()), &cfg); rc != 0)
        throw_usb(name, "libusb_get_active_config_descriptor", rc);
    interface_number = -1;
    // The kernel binds to vendor-class (0xFF) interfaces of the listed IDs and takes the first bulk OUT
    // endpoint of the current alternate setting (0 until someone changes it).
    for (int i = 0; i < cfg->bNumInterfaces && interface_number < 0; ++i) {
        const libusb_interface& ifc = cfg->interface[i];
        if (ifc.num_altsetting < 1) continue;
        const libusb_interface_descriptor& alt = ifc.altsetting[0];
        if (alt.bInterfaceClass != LIBUSB_CLASS_VENDOR_SPEC) continue;
        for (int e = 0; e < alt.bNumEndpoints; ++e) {
            const libusb_endpoint_descriptor& ep = alt.endpoint[e];
            if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) == 0 && (ep.bmAttributes & 0x3) == LIBUSB_TRANSFER_TYPE_BULK) {
                interface_number = alt.bInterfaceNumber;
                endpoint = ep.bEndpointAddress;
                break;
            }
        }
    }
    libusb_free_config_descriptor(cfg);
    if (interface_number < 0) throw BusError(name + ": no vendor-specific (class 0xFF) interface with a bulk OUT endpoint");
}

void GudDisplay::State::read_descriptor() {
    std::uint8_t d[descriptor_size] = {};
    const std::size_t n = get(get_descriptor, 0, d, sizeof d);
    if (n >= 4 && get_le(d, 4) != GudDescriptor::magic_value)
        throw BusError(name + ": descriptor magic 0x" + hex(get_le(d, 4), 8) + " (not a GUD device)");
    if (n != descriptor_size)
        throw BusError(name + ": GET_DESCRIPTOR returned " + std::to_string(n) + " bytes (want 30; not a GUD device)");
    desc.magic = get_le(d, 4);
    desc.version = d[4];
    desc.flags = get_le(d + 5, 4);
    desc.compression = d[9];
    desc.max_buffer_size = get_le(d + 10, 4);
    desc.min_width = get_le(d + 14, 4);
    desc.max_width = get_le(d + 18, 4);
    desc.min_height = get_le(d + 22, 4);
    desc.max_height = get_le(d + 26, 4);
    if (desc.version != 1)
        throw BusError(name + ": protocol version " + std::to_string(desc.version) + " (only version 1 is supported)");
    if (desc.max_width == 0 || desc.max_height == 0 || desc.min_width > desc.max_width || desc.min_height > desc.max_height)
        throw BusError(name + ": invalid descriptor: width " + std::to_string(desc.min_width) + ".." + std::to_string(desc.max_width) +
                       ", height " + std::to_string(desc.min_height) + ".." + std::to_string(desc.max_height));
}

void GudDisplay::State::read_formats() {
    std::uint8_t f[formats_max] = {};
    const std::size_t n = get(get_formats, 0, f, sizeof f);
    bool have_rgb565 = false, have_r1 = false, have_xrgb8888 = false;
    std::size_t computed = 0;
    std::string offered;
    for (std::size_t i = 0; i < n; ++i) {
        have_rgb565 |= f[i] == 0x40;
        have_r1 |= f[i] == 0x01;
        have_xrgb8888 |= f[i] == 0x80;
        const int bits = gud_format_bits(f[i]);
        offered += (i ? ", " : "") + (bits ? std::string(gud_format_name(static_cast<GudFormat>(f[i]))) : "0x" + hex(f[i], 2));
        // K: gud_probe sizes the buffer for the largest known format at the maximum size.
        if (bits) computed = std::max(computed, (static_cast<std::size_t>(desc.max_width) * static_cast<std::size_t>(bits) + 7) / 8 * desc.max_height);
    }
    // The kernel's preference ("prefer speed over color depth"): RGB565 is also glint's own format, so it
    // goes out untouched; R1 for monochrome panels; XRGB8888 costs twice the bytes.
    if (have_rgb565)
        format = GudFormat::rgb565;
    else if (have_r1)
        format = GudFormat::r1;
    else if (have_xrgb8888)
        format = GudFormat::xrgb8888;
    else
        throw BusError(name + ": no pixel format glint sends (RGB565, R1 or XRGB8888); the device offers " +
                       (offered.empty() ? std::string("none") : offered));
    max_buffer = std::min(desc.max_buffer_size ? std::size_t{desc.max_buffer_size} : computed, buffer_cap);
}

void GudDisplay::State::choose_connector_and_mode() {
    std::uint8_t c[connectors_max * connector_size] = {};
    const std::size_t n = get(get_connectors, 0, c, sizeof c);
    if (n == 0 || n % connector_size != 0)
        throw BusError(name + ": GET_CONNECTORS returned " + std::to_string(n) + " bytes (want a multiple of 5, at least one)");
    const int count = static_cast<int>(n / connector_size);
    int unknown = -1;
    connector = -1;
    for (int i = 0; i < count && connector < 0; ++i) {
        const auto idx = static_cast<std::uint16_t>(i);
        // As a userspace probe does (K: gud_connector_detect with force): FORCE_DETECT, then the status; a
        // failed FORCE_DETECT makes the status "unknown" there too.
        std::uint8_t status = 2;
        bool detected = true;
        try {
            set(set_connector_force_detect, idx, {});
        } catch (const DeviceGone&) {
            throw;
        } catch (const BusError&) {
            detected = false;
        }
        if (detected) {
            if (get(get_connector_status, idx, &status, 1) != 1)
                throw BusError(name + ": GET_CONNECTOR_STATUS(" + std::to_string(i) + ") returned no byte");
            status &= 0x03;
        }
        if (status == 1) connector = i;
        if (status == 2 && unknown < 0) unknown = i;
    }
    if (connector < 0) connector = unknown;
    if (connector < 0) throw BusError(name + ": no connector is connected (" + std::to_string(count) + " disconnected)");

    std::vector<std::uint8_t> m(modes_max * mode_size);
    const std::size_t mn = get(get_connector_modes, static_cast<std::uint16_t>(connector), m.data(), m.size());
    if (mn % mode_size != 0)
        throw BusError(name + ": GET_CONNECTOR_MODES returned " + std::to_string(mn) + " bytes (want a multiple of 24)");
    if (mn == 0) throw BusError(name + ": connector " + std::to_string(connector) + " lists no modes (EDID-only devices are not supported)");
    modes.clear();
    for (std::size_t i = 0; i < mn; i += mode_size) modes.push_back(parse_mode(&m[i]));

    const GudMode* pick = nullptr;
    if (opt.width > 0 || opt.height > 0) {
        for (const GudMode& md : modes)
            if (md.hdisplay == opt.width && md.vdisplay == opt.height && (!pick || (md.preferred() && !pick->preferred()))) pick = &md;
        if (!pick) {
            std::string sizes;
            for (const GudMode& md : modes) sizes += (sizes.empty() ? "" : ", ") + size_text(md.hdisplay, md.vdisplay);
            throw BusError(name + ": no " + size_text(opt.width, opt.height) + " mode (the device offers " + sizes + ")");
        }
    } else {
        for (const GudMode& md : modes)
            if (md.preferred()) {
                pick = &md;
                break;
            }
        if (!pick) pick = &modes.front();
    }
    mode = *pick;
    if (mode.hdisplay == 0 || mode.vdisplay == 0) throw BusError(name + ": mode " + size_text(mode.hdisplay, mode.vdisplay) + " is empty");
}

void GudDisplay::State::open() {
    const UsbId id = find_device(opt);
    usb.reset();
    usb.emplace(UsbDevice::open(id.vid, id.pid, opt.where, "gud"));
    name = usb->name();
    desc = {};  // no STATUS_ON_SET until the descriptor says so
    find_interface();
    usb->claim_interface(interface_number);
    read_descriptor();
    read_formats();
    choose_connector_and_mode();

    std::vector<std::uint8_t> state;
    put_mode(state, mode);
    state.push_back(static_cast<std::uint8_t>(format));
    state.push_back(static_cast<std::uint8_t>(connector));
    // K: gud_pipe_check, then gud_pipe_update's order: CONTROLLER_ENABLE on the first framebuffer,
    // STATE_COMMIT on the mode change, DISPLAY_ENABLE on the DPMS change.
    set(set_state_check, 0, state);
    set(set_controller_enable, 0, {1});
    set(set_state_commit, 0, {});
    set(set_display_enable, 0, {1});
    prev_flush_failed = false;
}

void GudDisplay::State::close() noexcept {
    // A transfer still in flight carries the last frame the caller sent: let it finish (wait() is bounded
    // and cancels on its deadline) rather than cancel it; its error has nobody left to go to.
    try {
        wait();
    } catch (const std::exception&) {
    }
    if (xfer) libusb_free_transfer(xfer);
    xfer = nullptr;
    usb.reset();
}

namespace {
void LIBUSB_CALL on_bulk_done(libusb_transfer* t) { *static_cast<int*>(t->user_data) = 1; }
}  // namespace

void GudDisplay::State::bulk(const std::vector<std::uint8_t>& bytes, std::size_t n, const std::string& band, bool async) {
    const std::string w = "bulk OUT ep 0x" + hex(endpoint, 2) + " of " + band + " (" + std::to_string(n) + " bytes, timeout " +
                          std::to_string(opt.bulk_timeout_ms) + " ms)";
    // libusb takes a non-const buffer for both directions; an OUT transfer only reads it.
    auto* data = const_cast<unsigned char*>(bytes.data());
    if (!async) {
        int moved = 0;
        const int rc = timed([&] {
            return libusb_bulk_transfer(handle(), endpoint, data, static_cast<int>(n), &moved, opt.bulk_timeout_ms);
        });
        counters.data_bytes += static_cast<std::uint64_t>(moved);
        if (rc == LIBUSB_ERROR_PIPE) libusb_clear_halt(handle(), endpoint);  // else the endpoint stays halted
        if (rc != 0) throw_usb(name, w + " after " + std::to_string(moved) + " bytes", rc);
        if (static_cast<std::size_t>(moved) != n) throw BusError(name + ": " + w + ": short write of " + std::to_string(moved) + " bytes");
        return;
    }
    if (!xfer) {
        xfer = libusb_alloc_transfer(0);
        if (!xfer) throw BusError(name + ": libusb_alloc_transfer failed");
    }
    libusb_fill_bulk_transfer(xfer, handle(), endpoint, data, static_cast<int>(n), on_bulk_done, &xfer_done, opt.bulk_timeout_ms);
    xfer_done = 0;
    xfer_what = w;
    const int rc = timed([&] { return libusb_submit_transfer(xfer); });
    if (rc != 0) throw_usb(name, "libusb_submit_transfer: " + w, rc);
    xfer_inflight = true;
}

void GudDisplay::State::wait() {
    if (!xfer_inflight || !usb) return;
    const auto t0 = std::chrono::steady_clock::now();
    // libusb times the transfer out itself (bulk_timeout_ms); the deadline is a second line of defence, so a
    // wedged event loop still cannot hang the caller.
    const auto deadline = t0 + std::chrono::milliseconds(opt.bulk_timeout_ms) + std::chrono::seconds(2);
    bool cancelled = false;
    int loop_rc = 0;
    while (!xfer_done) {
        timeval tv{0, 100000};
        const int rc = libusb_handle_events_timeout_completed(usb->context(), &tv, &xfer_done);
        if (rc < 0 && rc != LIBUSB_ERROR_INTERRUPTED) loop_rc = rc;
        if (!cancelled && (loop_rc != 0 || std::chrono::steady_clock::now() > deadline)) {
            libusb_cancel_transfer(xfer);
            cancelled = true;
        }
        if (std::chrono::steady_clock::now() > deadline + std::chrono::seconds(2)) break;  // the callback never came
    }
    counters.in_transfer += std::chrono::steady_clock::now() - t0;
    if (!xfer_done) {
        xfer = nullptr;  // libusb still owns it: leak rather than free memory it may write
        xfer_inflight = false;
        throw BusError(name + ": " + xfer_what + ": no completion from libusb");
    }
    xfer_inflight = false;
    const int status = xfer->status;
    const int actual = xfer->actual_length;
    if (status == LIBUSB_TRANSFER_COMPLETED) counters.data_bytes += static_cast<std::uint64_t>(actual);
    if (status == LIBUSB_TRANSFER_COMPLETED && actual == xfer->length) {
        prev_flush_failed = false;
        return;
    }
    prev_flush_failed = true;
    if (status == LIBUSB_TRANSFER_COMPLETED)
        throw BusError(name + ": " + xfer_what + ": short write of " + std::to_string(actual) + " bytes");
    if (status == LIBUSB_TRANSFER_STALL) libusb_clear_halt(handle(), endpoint);  // else the endpoint stays halted
    if (cancelled && loop_rc != 0) throw_usb(name, "libusb_handle_events during " + xfer_what, loop_rc);
    const int err = cancelled ? LIBUSB_ERROR_TIMEOUT : transfer_error(status);
    throw_usb(name, xfer_what + " after " + std::to_string(actual) + " bytes", err);
}

GudDisplay::GudDisplay(GudOptions options) : s_(std::make_unique<State>()) {
    s_->opt = std::move(options);
    if (s_->opt.ids.empty()) throw BusError("gud: no VID:PID to look for");
    if (s_->opt.control_timeout_ms == 0 || s_->opt.bulk_timeout_ms == 0)
        throw BusError("gud: a timeout of 0 (unlimited in libusb) is refused");
    if ((s_->opt.width > 0) != (s_->opt.height > 0) || s_->opt.width < 0 || s_->opt.height < 0)
        throw BusError("gud: give the mode as width and height, both positive (or neither)");
    s_->open();
}

GudDisplay::~GudDisplay() {
    if (s_) s_->close();
}
GudDisplay::GudDisplay(GudDisplay&&) noexcept = default;
GudDisplay& GudDisplay::operator=(GudDisplay&& o) noexcept {
    if (this != &o) {
        if (s_) s_->close();
        s_ = std::move(o.s_);
    }
    return *this;
}

void GudDisplay::reopen() {
    s_->close();
    s_->open();
}
void GudDisplay::reopen(const std::string& where) {
    s_->opt.where = where;
    reopen();
}

int GudDisplay::width() const { return s_->mode.hdisplay; }
int GudDisplay::height() const { return s_->mode.vdisplay; }
GudFormat GudDisplay::format() const { return s_->format; }
const GudDescriptor& GudDisplay::descriptor() const { return s_->desc; }
const GudMode& GudDisplay::mode() const { return s_->mode; }
const std::vector<GudMode>& GudDisplay::modes() const { return s_->modes; }
std::size_t GudDisplay::max_buffer_size() const { return s_->max_buffer; }
const std::string& GudDisplay::name() const { return s_->name; }
const BusCounters& GudDisplay::counters() const { return s_->counters; }
void GudDisplay::reset_counters() { s_->counters = {}; }

void GudDisplay::wait() { s_->wait(); }

void GudDisplay::flush(const panel::Rect& r, const std::uint8_t* frame) {
    State& s = *s_;
    if (!s.usb) throw BusError(s.name + ": not open (reopen() after the error)");
    const int w = width(), h = height();
    panel::Rect c;
    if (s.desc.full_update()) {
        c = {0, 0, w, h};  // K: gud_pipe_update widens the damage to the whole framebuffer
    } else {
        const int x0 = std::max(r.x, 0), y0 = std::max(r.y, 0);
        const int x1 = std::min(r.x + r.width, w), y1 = std::min(r.y + r.height, h);
        c = {x0, y0, x1 - x0, y1 - y0};
    }
    if (c.empty()) {
        s.wait();
        return;
    }
    const std::vector<GudBand> bands = gud_bands(s.format, c, s.max_buffer);
    try {
        for (std::size_t i = 0; i < bands.size(); ++i) {
            const GudBand& b = bands[i];
            std::vector<std::uint8_t>& buf = s.buf[s.spare];
            if (buf.size() < b.length) buf.resize(b.length);
            gud_pack(s.format, b.rect, frame, w, buf.data());  // while the previous transfer is still on the bus
            s.wait();
            if (!s.desc.full_update() || s.prev_flush_failed) {
                std::vector<std::uint8_t> req;
                for (int v : {b.rect.x, b.rect.y, b.rect.width, b.rect.height}) put_le(req, static_cast<std::uint32_t>(v), 4);
                put_le(req, static_cast<std::uint32_t>(b.length), 4);
                req.push_back(0);  // compression: none
                put_le(req, 0, 4);
                static_assert(set_buffer_size == 25);
                s.set(set_buffer, 0, req);
            }
            const std::string band = "band " + std::to_string(i + 1) + "/" + std::to_string(bands.size()) + " " + rect_text(b.rect);
            const bool async = s.opt.async_flush && i + 1 == bands.size();
            s.bulk(buf, b.length, band, async);
            if (async)
                s.spare ^= 1;  // that buffer belongs to the transfer until wait()
            else
                s.prev_flush_failed = false;
        }
    } catch (...) {
        s.prev_flush_failed = true;
        throw;
    }
}

}  // namespace glint::host
