#!/usr/bin/env python3
"""gud_capture.py — the USB traffic a GUD display must see from glint's GudDisplay, as umockdev captures.

Conventions
  - Written from the protocol (Linux include/drm/gud.h, gud_drv.c, gud_pipe.c, gud_connector.c; DISPLAYS.md
    §7), not from host/src/gud.cpp: the device side (descriptor, formats, connectors, modes, statuses) and the
    host's requests are packed here with struct, the pixels converted here from the frames. A replay completes
    only when GudDisplay sends exactly these bytes in this order (TESTRIGS §4).
  - Frames: two turntable frames of sim/scenes/standard.toml (240x240 RGB565, native little-endian, as
    `glint-sim render --raw` writes them); the damage rectangle is the bounding box of the pixels that
    differ between them, computed here and in test_gud.cpp alike.
  - One case = <case>.umockdev (the device as udev lists it) + <case>.pcap (its transfers, absent for the
    no-device case) + <case>.expect (what the test checks besides the replay: the damage rectangle and the
    counters GudDisplay must end with). The cases and what each tests are in CASES below.
  - Usage: gud_capture.py --frames F0.raw F1.raw --out DIR --sysfs /sys/devices/... (the path the ctest
    commands were configured with; checked against the one usb_pcap writes).
"""

import argparse
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import usb_pcap as up  # noqa: E402

WIDTH = HEIGHT = 240
MAGIC = 0x1D50614D
EPIPE, ENODEV = 32, 19

# Requests (gud.h)
GET_STATUS, GET_DESCRIPTOR, GET_FORMATS = 0x00, 0x01, 0x40
GET_CONNECTORS, SET_FORCE_DETECT, GET_CONNECTOR_STATUS, GET_CONNECTOR_MODES = 0x50, 0x53, 0x54, 0x55
SET_BUFFER, SET_STATE_CHECK, SET_STATE_COMMIT, SET_CONTROLLER_ENABLE, SET_DISPLAY_ENABLE = 0x60, 0x61, 0x62, 0x63, 0x64
STATUS_ON_SET, FULL_UPDATE = 1, 2
R1, R8, RGB565, XRGB8888 = 0x01, 0x08, 0x40, 0x80
MODE_PREFERRED = 1 << 10
BITS = {0x01: 1, 0x08: 8, 0x20: 4, 0x30: 8, 0x40: 16, 0x50: 24, 0x80: 32, 0x81: 32}

# What the host asks for (the kernel's maxima: GUD_FORMATS_MAX_NUM, GUD_CONNECTORS_MAX_NUM x 5,
# GUD_CONNECTOR_MAX_NUM_MODES x 24).
FORMATS_LEN, CONNECTORS_LEN, MODES_LEN = 32, 32 * 5, 128 * 24


def mode(w, h, preferred=False):
    """gud_display_mode_req: clock kHz, h display/sync start/sync end/total, v likewise, flags."""
    return struct.pack("<IHHHHHHHHI", w * h * 60 // 1000, w, w + 1, w + 2, w + 3, h, h + 1, h + 2, h + 3,
                       MODE_PREFERRED if preferred else 0)


class Device:
    """A fake GUD display: its USB descriptors and what it answers."""

    def __init__(self, vid=0x16D0, pid=0x10A9, flags=0, compression=0, max_buffer=0, formats=(RGB565,),
                 modes=((WIDTH, HEIGHT, True),), magic=MAGIC, version=1, two_interfaces=True, endpoint=0x03,
                 speed=12, connector_status=0x01):
        self.vid, self.pid, self.flags, self.formats = vid, pid, flags, bytes(formats)
        self.modes = [mode(*m) for m in modes]
        self.connector_status = connector_status
        self.descriptor = struct.pack("<IBIBIIIII", magic, version, flags, compression, max_buffer,
                                      min(m[0] for m in modes), max(m[0] for m in modes),
                                      min(m[1] for m in modes), max(m[1] for m in modes))
        assert len(self.descriptor) == 30
        self.endpoint = endpoint
        mp = 64 if speed == 12 else 512
        interfaces = []
        if two_interfaces:
            # A CDC-like interface first (class 0x02, its own bulk OUT 0x01): the GUD one must be found by class.
            interfaces.append(up.interface_descriptor(0, [up.endpoint_descriptor(0x01, 2, mp),
                                                          up.endpoint_descriptor(0x82, 2, mp)], cls=0x02, sub=0, proto=0))
        self.interface = len(interfaces)
        # gud-pico: vendor class, one bulk OUT endpoint (EP 3, 64 bytes at full speed). A bulk IN first, so
        # the OUT one must be picked by direction.
        interfaces.append(up.interface_descriptor(self.interface, [up.endpoint_descriptor(0x84, 2, mp),
                                                                   up.endpoint_descriptor(endpoint, 2, mp)],
                                                  cls=0xFF, sub=0, proto=0))
        self.descriptors = (up.device_descriptor(vid, pid, bcd_usb=0x0110 if speed == 12 else 0x0200)
                            + up.config_descriptor(interfaces))
        self.speed = speed

    def max_buffer(self):
        """The bytes one SET_BUFFER may carry (gud_probe: the device's figure, else the largest format's frame)."""
        desc_max = struct.unpack_from("<I", self.descriptor, 10)[0]
        if desc_max:
            return min(desc_max, 64 << 20)
        max_w, max_h = struct.unpack_from("<I", self.descriptor, 18)[0], struct.unpack_from("<I", self.descriptor, 26)[0]
        return min(max((max_w * BITS[f] + 7) // 8 * max_h for f in self.formats if f in BITS), 64 << 20)


class Host:
    """The requests GudDisplay must make of `dev`, written into a usb_pcap.Capture, with the counters."""

    def __init__(self, dev):
        self.dev, self.cap = dev, up.Capture(bus=1, device=2)
        self.status_on_set = False
        self.transfers = self.command_bytes = self.data_bytes = 0
        self.prev_failed = False
        self.format = None
        self.mode = None

    # -- control transfers: vendor | interface (0x41 / 0xC1), wIndex = the interface number
    def get(self, request, value, length, reply, status=0, then_status=None):
        self.cap.control_in(0xC1, request, value, self.dev.interface, length, reply if status == 0 else b"", status)
        self.transfers += 1
        if status == 0:
            self.command_bytes += len(reply)
        if status == -EPIPE:
            self.get_status(then_status)

    def set(self, request, value=0, data=b"", status=0, then_status=0):
        self.cap.control_out(0x41, request, value, self.dev.interface, data, status)
        self.transfers += 1
        if status == 0:
            self.command_bytes += len(data)
        if status == -EPIPE or (self.status_on_set and status == 0):
            self.get_status(then_status)

    def get_status(self, status):
        self.cap.control_in(0xC1, GET_STATUS, 0, self.dev.interface, 1, bytes([status]))
        self.transfers += 1
        self.command_bytes += 1

    def bulk(self, data, status=0, complete=True):
        self.cap.bulk_out(self.dev.endpoint, data, status=status, complete=complete)
        self.transfers += 1
        if status == 0 and complete:
            self.data_bytes += len(data)

    # -- the setup (gud_probe, a forced connector probe, then an atomic commit of one mode)
    def setup(self, want=None, check_status=0, stop_after=None):
        d = self.dev
        self.get(GET_DESCRIPTOR, 0, 30, d.descriptor)
        if stop_after == GET_DESCRIPTOR:
            return
        self.status_on_set = bool(d.flags & STATUS_ON_SET)
        self.get(GET_FORMATS, 0, FORMATS_LEN, d.formats)
        if stop_after == GET_FORMATS:
            return
        self.format = next(f for f in (RGB565, R1, XRGB8888) if f in d.formats)
        self.get(GET_CONNECTORS, 0, CONNECTORS_LEN, bytes([0]) + struct.pack("<I", 0))  # one panel connector
        self.set(SET_FORCE_DETECT, 0)
        self.get(GET_CONNECTOR_STATUS, 0, 1, bytes([d.connector_status]))
        self.get(GET_CONNECTOR_MODES, 0, MODES_LEN, b"".join(d.modes))
        sizes = [struct.unpack_from("<HxxxxxxH", m, 4) for m in d.modes]
        if want:
            if want not in sizes:
                return  # the host gives up here
            chosen = d.modes[sizes.index(want)]
        else:
            chosen = next((m for m in d.modes if struct.unpack_from("<I", m, 20)[0] & MODE_PREFERRED), d.modes[0])
        self.mode = struct.unpack_from("<HxxxxxxH", chosen, 4)
        self.set(SET_STATE_CHECK, 0, chosen + bytes([self.format, 0]), then_status=check_status)
        if check_status:
            return
        self.set(SET_CONTROLLER_ENABLE, 0, b"\x01")
        self.set(SET_STATE_COMMIT, 0)
        self.set(SET_DISPLAY_ENABLE, 0, b"\x01")
        self.prev_failed = False

    # -- one flush: bands of whole rows that fit the device's buffer, SET_BUFFER + bulk OUT each
    def flush(self, rect, frame, fail=None):
        """fail: {band index: ("set", status, device status) | ("bulk", status) | ("bulk_stuck",)}; stops there."""
        fail = fail or {}
        x, y, w, h = rect
        full = bool(self.dev.flags & FULL_UPDATE)
        if full:
            x, y, w, h = 0, 0, WIDTH, HEIGHT
        if self.format == R1:  # rows start on a byte boundary
            w += x % 8
            x -= x % 8
        pitch = (w * BITS[self.format] + 7) // 8
        lines = min(h, self.dev.max_buffer() // pitch)
        for i, y0 in enumerate(range(y, y + h, lines)):
            hh = min(lines, y + h - y0)
            data = pack(self.format, frame, x, y0, w, hh)
            f = fail.get(i, ())
            if not full or self.prev_failed:
                req = struct.pack("<IIIIIBI", x, y0, w, hh, len(data), 0, 0)
                assert len(req) == 25
                if f and f[0] == "set":
                    self.set(SET_BUFFER, 0, req, status=f[1], then_status=f[2])
                    self.prev_failed = True
                    return
                self.set(SET_BUFFER, 0, req)
            if f and f[0] == "bulk":
                self.bulk(data, status=f[1])
                self.prev_failed = True
                return
            if f and f[0] == "bulk_stuck":
                self.bulk(data, complete=False)
                return
            self.bulk(data)
            self.prev_failed = False

    def write(self, out, name, damage=None):
        self.cap.write(os.path.join(out, name + ".pcap"))
        path = up.write_umockdev(os.path.join(out, name + ".umockdev"), self.dev.vid, self.dev.pid,
                                 self.dev.descriptors, bus=1, device=2, speed=self.dev.speed,
                                 product="GUD USB Display")
        with open(os.path.join(out, name + ".expect"), "w") as f:
            f.write(f"transfers {self.transfers}\ncommand_bytes {self.command_bytes}\ndata_bytes {self.data_bytes}\n")
            if damage:
                f.write("damage {} {} {} {}\n".format(*damage))
        return path


def read_frame(path):
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) != WIDTH * HEIGHT * 2:
        sys.exit(f"{path}: {len(blob)} bytes, want a {WIDTH}x{HEIGHT} RGB565 frame")
    return struct.unpack(f"<{WIDTH * HEIGHT}H", blob)


def damage(a, b):
    changed = [i for i in range(len(a)) if a[i] != b[i]]
    xs, ys = [i % WIDTH for i in changed], [i // WIDTH for i in changed]
    return min(xs), min(ys), max(xs) - min(xs) + 1, max(ys) - min(ys) + 1


def channels(v):
    """8-bit channels of an RGB565 pixel, each widened by repeating its top bits."""
    r5, g6, b5 = v >> 11, (v >> 5) & 0x3F, v & 0x1F
    return (r5 << 3) | (r5 >> 2), (g6 << 2) | (g6 >> 4), (b5 << 3) | (b5 >> 2)


def pack(fmt, frame, x, y, w, h):
    out = bytearray()
    for row in range(y, y + h):
        px = frame[row * WIDTH + x: row * WIDTH + x + w]
        if fmt == RGB565:
            out += struct.pack(f"<{w}H", *px)  # little-endian on the wire
        elif fmt == XRGB8888:
            for v in px:
                r, g, b = channels(v)
                out += struct.pack("<I", (r << 16) | (g << 8) | b)
        elif fmt == R1:
            line = bytearray((w + 7) // 8)
            for i, v in enumerate(px):
                r, g, b = channels(v)
                if (3 * r + 6 * g + b) // 10 >> 7:  # BT.601 grey (drm_fb_xrgb8888_to_gray8), top bit
                    line[i // 8] |= 0x80 >> (i % 8)  # leftmost pixel in the MSB
            out += line
    return bytes(out)


# ---- the cases (test_gud.cpp has one test per case, run under umockdev-run with these files)
def full_then_damage(dev, f0, f1, dmg, want=None):
    """Setup, frame 0 whole, then frame 1's damage rectangle: the common shape of a streaming case."""
    host = Host(dev)
    host.setup(want=want)
    host.flush((0, 0, WIDTH, HEIGHT), f0)
    host.flush(dmg, f1)
    return host


def case_stream(out, f0, f1, dmg):
    """Full setup, a full frame in 4 bands (32 KiB buffer), the damage rectangle in 3; RGB565 picked from
    three formats; the preferred of two modes; LZ4 offered and not used; the GUD interface second."""
    dev = Device(compression=1, max_buffer=32768, formats=(XRGB8888, RGB565, R1),
                 modes=((240, 135, False), (240, 240, True)), connector_status=0x81)
    return full_then_damage(dev, f0, f1, dmg)


def case_stream_sized(out, f0, f1, dmg):
    """The mode asked for (240x240) over the preferred one (240x135); synchronous flushes."""
    dev = Device(max_buffer=32768, modes=((240, 240, False), (240, 135, True)))
    return full_then_damage(dev, f0, f1, dmg, want=(240, 240))


def case_mono(out, f0, f1, dmg):
    """R1 (mono) with STATUS_ON_SET: GET_STATUS after every SET; the buffer size computed by the host
    (max_buffer_size 0: R8's 240x240 frame is the largest); rectangle x aligned down to 8; 1d50:614d, one
    interface, endpoint 1, high speed."""
    dev = Device(vid=0x1D50, pid=0x614D, flags=STATUS_ON_SET, formats=(R8, R1), two_interfaces=False,
                 endpoint=0x01, speed=480)
    return full_then_damage(dev, f0, f1, dmg)


def case_full_update(out, f0, f1, dmg):
    """XRGB8888 only, FULL_UPDATE: whole frames without SET_BUFFER; a bulk transfer that stalls; the next
    flush sends SET_BUFFER first (gud_flush_rect after a failed transfer)."""
    dev = Device(flags=FULL_UPDATE, formats=(XRGB8888,))
    host = Host(dev)
    host.setup()
    host.flush(dmg, f0)
    host.flush(dmg, f1, fail={0: ("bulk", -EPIPE)})
    host.flush(dmg, f1)
    return host


def case_bad_magic(out, f0, f1, dmg):
    host = Host(Device(magic=0x12345678))
    host.setup(stop_after=GET_DESCRIPTOR)
    return host


def case_bad_version(out, f0, f1, dmg):
    host = Host(Device(version=2))
    host.setup(stop_after=GET_DESCRIPTOR)
    return host


def case_size_not_offered(out, f0, f1, dmg):
    host = Host(Device(modes=((240, 240, True), (240, 135, False))))
    host.setup(want=(320, 240))
    return host


def case_status_error(out, f0, f1, dmg):
    """STATUS_ON_SET and SET_STATE_CHECK answered INVALID_PARAMETER (4)."""
    host = Host(Device(flags=STATUS_ON_SET))
    host.setup(check_status=4)
    return host


def case_stall(out, f0, f1, dmg):
    """SET_BUFFER stalls (EPIPE); GET_STATUS says BUSY (1)."""
    host = Host(Device(max_buffer=32768))
    host.setup()
    host.flush((0, 0, WIDTH, HEIGHT), f0, fail={0: ("set", -EPIPE, 1)})
    return host


def case_unplug(out, f0, f1, dmg):
    """The device goes away during band 2 of 4 (the URB completes with -ENODEV, as on an unplug); reopen()
    runs the setup again on the device that comes back, and the frame goes through."""
    host = Host(Device(max_buffer=32768))
    host.setup()
    host.flush((0, 0, WIDTH, HEIGHT), f0, fail={1: ("bulk", -ENODEV)})
    host.setup()
    host.flush((0, 0, WIDTH, HEIGHT), f0)
    return host


def case_truncated_control(out, f0, f1, dmg):
    """The capture ends after GET_FORMATS: GET_CONNECTORS never completes (timeout)."""
    host = Host(Device())
    host.setup(stop_after=GET_FORMATS)
    return host


def case_truncated_bulk(out, f0, f1, dmg):
    """The device takes the SET_BUFFER, never the frame's one bulk transfer (asynchronous): timeout."""
    host = Host(Device())
    host.setup()
    host.flush((0, 0, WIDTH, HEIGHT), f0, fail={0: ("bulk_stuck",)})
    return host


CASES = {name[len("case_"):]: fn for name, fn in sorted(globals().items()) if name.startswith("case_")}


def write_absent(out):
    """No GUD device: an FT232H (0403:6014) is the only USB device there is."""
    desc = up.device_descriptor(0x0403, 0x6014) + up.config_descriptor(
        [up.interface_descriptor(0, [up.endpoint_descriptor(0x81), up.endpoint_descriptor(0x02)])])
    up.write_umockdev(os.path.join(out, "absent.umockdev"), 0x0403, 0x6014, desc, bus=1, device=2)
    with open(os.path.join(out, "absent.expect"), "w") as f:
        f.write("transfers 0\ncommand_bytes 0\ndata_bytes 0\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", nargs=2, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sysfs", required=True, help="the sysfs path the ctest commands pass to umockdev-run -p")
    args = ap.parse_args()
    f0, f1 = read_frame(args.frames[0]), read_frame(args.frames[1])
    dmg = damage(f0, f1)
    os.makedirs(args.out, exist_ok=True)
    for name, fn in CASES.items():
        path = fn(args.out, f0, f1, dmg).write(args.out, name, dmg)
        if path != args.sysfs:
            sys.exit(f"gud_capture.py: usb_pcap wrote sysfs path {path}, the tests were configured with {args.sysfs}")
    write_absent(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
