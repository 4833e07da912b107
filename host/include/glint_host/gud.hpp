// glint_host/gud.hpp — a GUD (Generic USB Display, e.g. gud-pico) driven from userspace through libusb-1.0:
// the host side of the protocol the Linux `gud` DRM driver speaks (DISPLAYS.md §7), for glint's frames.
//
// Conventions
//   - GUD is not a HostBus: the device takes pixel rectangles, not panel commands. GudDisplay::flush() sends
//     a rectangle of a full logical frame of the chosen mode, native-endian Rgb565 (glint's Rgb565 format),
//     stride width * 2; it is converted to the device's format on the way (RGB565 as-is, little-endian on
//     the wire; R1 or XRGB8888 when those are all the device takes).
//   - Requests follow the kernel driver (K: gud_drv.c, gud_pipe.c, gud_connector.c): vendor | interface
//     control transfers (0x41 / 0xC1, wIndex = interface), GET_STATUS after a stalled request and after every
//     SET when the device sets STATUS_ON_SET, setup order STATE_CHECK, CONTROLLER_ENABLE(1), STATE_COMMIT,
//     DISPLAY_ENABLE(1), and per flush SET_BUFFER + one bulk OUT per band of rows that fits max_buffer_size
//     (FULL_UPDATE: the whole frame, SET_BUFFER only after a failed transfer).
//   - Not done: LZ4 (the device's compression bit is ignored, every buffer goes uncompressed: the kernel sends
//     uncompressed whenever LZ4 does not shrink, so devices take both); properties (SET_STATE_CHECK carries
//     none, leaving rotation and backlight at the device's defaults); EDID-only connectors.
//   - Errors are BusError, text "gud 16d0:10a9: <what>", naming the request and libusb's error or the
//     device's status; LIBUSB_ERROR_NO_DEVICE is DeviceGone, after which reopen() runs the setup again.
//     Every transfer has a timeout (bulk 3000 ms like the kernel), so nothing waits forever.
//   - Asynchronous flush (default): the last bulk transfer of a flush is left in flight, so the caller renders
//     the next frame while the bus moves this one; the next flush() (or wait()) completes it first, and
//     reports its error. Bands before the last are synchronous: each SET_BUFFER must reach the device after
//     the previous band's data, so nothing else can overlap.
//   - Counters: command_bytes = control transfer data (both directions), data_bytes = bulk pixel bytes,
//     calls = USB transfers, in_transfer = time inside libusb (including failed transfers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glint/panel/window.hpp"
#include "glint_host/bus.hpp"

namespace glint::host {

// Pixel formats of the protocol (GUD_PIXEL_FORMAT_*); GudDisplay sends r1, rgb565 or xrgb8888.
enum class GudFormat : std::uint8_t {
    r1 = 0x01, r8 = 0x08, xrgb1111 = 0x20, rgb332 = 0x30, rgb565 = 0x40, rgb888 = 0x50, xrgb8888 = 0x80, argb8888 = 0x81
};
const char* gud_format_name(GudFormat f);
// Bits per pixel of a format, 0 for a code the protocol does not define.
int gud_format_bits(std::uint8_t code);
// Bytes of one row of `width` pixels, no padding (drm_format_info_min_pitch).
std::size_t gud_pitch(GudFormat f, int width);

// The display descriptor (GET_DESCRIPTOR, 30 bytes packed little-endian).
struct GudDescriptor {
    static constexpr std::uint32_t magic_value = 0x1d50614d;
    static constexpr std::uint32_t flag_status_on_set = 1u << 0, flag_full_update = 1u << 1;
    std::uint32_t magic = 0;
    std::uint8_t version = 0;
    std::uint32_t flags = 0;
    std::uint8_t compression = 0;
    std::uint32_t max_buffer_size = 0;  // 0: the host computes it from the formats and the maximum size
    std::uint32_t min_width = 0, max_width = 0, min_height = 0, max_height = 0;
    bool status_on_set() const { return (flags & flag_status_on_set) != 0; }
    bool full_update() const { return (flags & flag_full_update) != 0; }
};

// A display mode (gud_display_mode_req, 24 bytes).
struct GudMode {
    static constexpr std::uint32_t flag_preferred = 1u << 10;
    std::uint32_t clock = 0;  // kHz
    std::uint16_t hdisplay = 0, hsync_start = 0, hsync_end = 0, htotal = 0;
    std::uint16_t vdisplay = 0, vsync_start = 0, vsync_end = 0, vtotal = 0;
    std::uint32_t flags = 0;
    bool preferred() const { return (flags & flag_preferred) != 0; }
};

// A connector (gud_connector_descriptor_req, 5 bytes) and its status (GET_CONNECTOR_STATUS).
struct GudConnector {
    std::uint8_t type = 0;  // GUD_CONNECTOR_TYPE_*: 0 panel
    std::uint32_t flags = 0;
    std::uint8_t status = 0;  // 0 disconnected, 1 connected, 2 unknown (bit 7 "changed" masked off)
};

struct UsbId {
    std::uint16_t vid = 0, pid = 0;
};

struct GudOptions {
    std::vector<UsbId> ids = {{0x1d50, 0x614d}, {0x16d0, 0x10a9}};  // the kernel's gud_id_table
    std::string where;          // "bus:addr" (lsusb's numbers), "" for the first device found
    int width = 0, height = 0;  // the mode to pick; 0 x 0: the preferred one, else the first
    unsigned control_timeout_ms = 5000;  // the kernel's USB_CTRL_GET_TIMEOUT
    unsigned bulk_timeout_ms = 3000;     // the kernel's gud_usb_bulk timer
    bool async_flush = true;             // see the conventions
};

// One band of a flush: the rectangle on the device (R1: x aligned down to 8) and its bytes.
struct GudBand {
    panel::Rect rect;
    std::size_t length = 0;
};
// The bands the rectangle `r` (already clipped to the frame) is sent in, `max_buffer` bytes at most each;
// empty for an empty rectangle. A single row larger than max_buffer -> BusError.
std::vector<GudBand> gud_bands(GudFormat f, const panel::Rect& r, std::size_t max_buffer);
// Packs rectangle `r` of a native-endian Rgb565 frame of `frame_width` pixels a row into `out`
// (gud_pitch(f, r.width) * r.height bytes). R1: `r.x` must be a multiple of 8 (gud_bands does that);
// grey = (3 r + 6 g + b) / 10 of the 8-bit channels, lit when >= 128, leftmost pixel in the MSB.
// XRGB8888: channels widened by bit replication, 0x00RRGGBB little-endian.
void gud_pack(GudFormat f, const panel::Rect& r, const std::uint8_t* rgb565_frame, int frame_width, std::uint8_t* out);

class GudDisplay {
public:
    // Opens, claims and sets up the display (see the conventions). No device -> BusError
    // "gud: no device 1d50:614d or 16d0:10a9 found".
    explicit GudDisplay(GudOptions options = {});
    ~GudDisplay();
    GudDisplay(GudDisplay&&) noexcept;
    GudDisplay& operator=(GudDisplay&&) noexcept;
    GudDisplay(const GudDisplay&) = delete;
    GudDisplay& operator=(const GudDisplay&) = delete;

    // After DeviceGone (or any error): closes what is left and runs the whole setup again, with the same
    // options (a replugged device has a new address: with `where` set, give the new one in `where`).
    void reopen(const std::string& where);
    void reopen();

    int width() const;
    int height() const;
    GudFormat format() const;
    const GudDescriptor& descriptor() const;
    const GudMode& mode() const;
    const std::vector<GudMode>& modes() const;       // of the connector in use
    std::size_t max_buffer_size() const;             // what one SET_BUFFER may carry
    const std::string& name() const;                 // "gud 16d0:10a9"

    // Sends rectangle r (clipped to the frame; empty: nothing) of the full frame. See the conventions.
    void flush(const panel::Rect& r, const std::uint8_t* rgb565_frame);
    void flush(const std::uint8_t* rgb565_frame) { flush({0, 0, width(), height()}, rgb565_frame); }
    // Completes an asynchronous bulk transfer in flight, throwing its error. No-op when none is.
    void wait();

    const BusCounters& counters() const;
    void reset_counters();

    struct State;

private:
    std::unique_ptr<State> s_;
};

}  // namespace glint::host
