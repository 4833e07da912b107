#!/usr/bin/env python3
"""usb_pcap.py — USB captures for umockdev's pcap replay, written from the transfers a test expects.

Conventions
  - A capture is what `usbmon` would have recorded (pcap, link type 220 DLT_USB_LINUX_MMAPPED, 64-byte
    little-endian usbmon headers), so `umockdev-run -d DEV.umockdev -p /sys/<P: path>=DEV.pcap -- PROGRAM`
    plays the device's side to a libusb program (TESTRIGS §4). umockdev replays strictly in order: each
    transfer the program submits must match the next submit ('S') of the capture (type, endpoint, length,
    setup packet, OUT data); its completion ('C') gives the status, the length and the IN data. A mismatch
    never completes, so libusb times the transfer out (LIBUSB_ERROR_TIMEOUT).
  - Every transfer is written as an S/C pair with its own nonzero URB id, one after the other (never
    interleaved): that replays whatever number of transfers the program keeps in flight, as long as it
    submits them in this order.
  - Time: each event has a timestamp; sleep(ms) leaves a gap, so a capture shows where the host slept
    (umockdev does not pace the replay by it; decoders may read the gaps back).
  - Errors are statuses in C events (negative errno, as usbmon records them): ENODEV = -19 makes libusb
    report LIBUSB_TRANSFER_NO_DEVICE. A submit without completion (complete=False) never finishes.

Python API (the GUD tests import this module: keep it stable)
  cap = Capture(bus=1, device=2)               # the device's bus number and address (as in the .umockdev)
  cap.control_out(request_type, request, value, index, data=b"", status=0)
  cap.control_in(request_type, request, value, index, length, reply=b"", status=0)
  cap.bulk_out(endpoint, data, status=0, actual=None, complete=True, duration_us=0)
  cap.bulk_in(endpoint, length, reply=b"", status=0, complete=True, duration_us=0)
      endpoint: the number with or without its direction bit (0x02 / 0x81); bulk_in adds 0x80.
      actual: bytes the device took (default: all of them when status is 0, none otherwise).
  cap.sleep(ms)                                # the host sleeps between transfers
  cap.transfers                                # how many transfers were added
  cap.write(path)                              # the pcap file
  events = read_pcap(path)                     # [Event(...)]: the usbmon records of any such capture
  device_descriptor(vid, pid, bcd_device=0x0900, max_packet0=64, bcd_usb=0x0200, cls=0, sub=0, proto=0,
                    manufacturer=1, product=2, serial=3, configurations=1) -> bytes
  endpoint_descriptor(address, attributes=2, max_packet=512, interval=0) -> bytes
  interface_descriptor(number, endpoints, cls=0xFF, sub=0xFF, proto=0xFF, alt=0, string=0) -> bytes
      (endpoints: a list of endpoint descriptors; the result includes them)
  config_descriptor(interfaces, value=1, attributes=0x80, max_power_ma=100) -> bytes
  write_umockdev(path, vid, pid, descriptors, bus=1, device=2, port="1", speed=480,
                 manufacturer="", product="", serial="", extra_attributes=None) -> sysfs path
      writes the .umockdev device file (P:, N:, E:, A:, H: descriptors) and returns the sysfs path
      ("/sys/devices/..."), for umockdev-run's -p option.
  umockdev_command(umockdev_file, sysfs_path, pcap_file, program) -> argv list

Command line
  usb_pcap.py write TRANSFERS.json --pcap OUT.pcap [--umockdev OUT.umockdev]
      TRANSFERS.json: {"device": {"vid": 1027, "pid": 24596, "bus": 1, "device": 2, "descriptors": "hex"},
                       "transfers": [{"kind": "control_out", "request_type": 64, "request": 0, "value": 0,
                                      "index": 1, "data": "hex"}, {"kind": "bulk_out", "endpoint": 2,
                                      "data": "hex"}, {"kind": "bulk_in", "endpoint": 129, "length": 512,
                                      "reply": "hex"}, {"kind": "sleep", "ms": 10}, ...]}
      (other keys as the Python API's arguments: status, actual, complete); prints the sysfs path.
  usb_pcap.py dump CAPTURE.pcap                 the events, one a line (for reading a failed replay)
"""

import argparse
import json
import struct
import sys
from dataclasses import dataclass

LINKTYPE_USB_LINUX_MMAPPED = 220
XFER_ISO, XFER_INTR, XFER_CONTROL, XFER_BULK = 0, 1, 2, 3
EINPROGRESS = 115
ENODEV = 19
EPIPE = 32
ESHUTDOWN = 108
URB_DIR_IN = 0x0200  # the kernel's transfer_flags bit, copied into usbmon's xfer_flags

# usbmon's binary header (Documentation/usb/usbmon.rst, "struct usbmon_packet"), 64 bytes:
# id u64, type c, xfer_type u8, epnum u8, devnum u8, busnum u16, flag_setup c, flag_data c, ts_sec s64,
# ts_usec s32, status s32, length u32, len_cap u32, setup[8], interval s32, start_frame s32, xfer_flags u32,
# ndesc u32.
_HEADER = struct.Struct("<QcBBBHccqiiII8siiII")
assert _HEADER.size == 64


@dataclass
class Event:
    urb_id: int
    kind: str  # 'S' or 'C'
    xfer_type: int
    endpoint: int  # with the direction bit 0x80 for IN (control: 0x80 for control IN)
    bus: int
    device: int
    ts_us: int
    status: int
    length: int  # S: the buffer length asked for; C: the bytes moved
    setup: bytes  # control S only, else b""
    data: bytes  # S: OUT data; C: IN data

    def __str__(self):
        kind = {XFER_CONTROL: "ctrl", XFER_BULK: "bulk", XFER_INTR: "intr", XFER_ISO: "iso"}[self.xfer_type]
        s = f"{self.ts_us / 1e6:.6f} {self.kind} {self.urb_id:#x} {kind} ep {self.endpoint:#04x} {self.bus}:{self.device}"
        s += f" status {self.status} len {self.length}"
        if self.setup:
            s += " setup " + self.setup.hex()
        if self.data:
            s += f" data[{len(self.data)}] " + (self.data[:32].hex() + ("..." if len(self.data) > 32 else ""))
        return s


class Capture:
    """The expected transfers of one device, in order; write() makes the pcap."""

    def __init__(self, bus=1, device=2, start_us=1_700_000_000_000_000):
        self.bus, self.device = bus, device
        self.now_us = start_us
        self.events = []
        self.transfers = 0
        self._next_id = 0xFFFF_8880_1000_0000  # looks like a kernel address; umockdev needs ids != 0

    def _id(self):
        self._next_id += 0x100
        return self._next_id

    def sleep(self, ms):
        self.now_us += int(ms * 1000)

    def _pair(self, xfer_type, endpoint, s_length, s_setup, s_data, c_status, c_length, c_data, complete, duration_us):
        urb = self._id()
        self.transfers += 1
        self.events.append(Event(urb, "S", xfer_type, endpoint, self.bus, self.device, self.now_us, -EINPROGRESS,
                                 s_length, s_setup, s_data))
        if not complete:
            return
        self.now_us += max(1, int(duration_us))
        self.events.append(Event(urb, "C", xfer_type, endpoint, self.bus, self.device, self.now_us, c_status,
                                 c_length, b"", c_data))
        self.now_us += 1

    def control_out(self, request_type, request, value, index, data=b"", status=0, complete=True):
        data = bytes(data)
        setup = struct.pack("<BBHHH", request_type & 0x7F, request, value, index, len(data))
        self._pair(XFER_CONTROL, 0x00, len(data), setup, data, status, len(data) if status == 0 else 0, b"",
                   complete, 0)

    def control_in(self, request_type, request, value, index, length, reply=b"", status=0, complete=True):
        reply = bytes(reply)
        if len(reply) > length:
            raise ValueError("control_in: reply longer than the length asked for")
        setup = struct.pack("<BBHHH", request_type | 0x80, request, value, index, length)
        self._pair(XFER_CONTROL, 0x80, length, setup, b"", status, len(reply), reply, complete, 0)

    def bulk_out(self, endpoint, data, status=0, actual=None, complete=True, duration_us=0):
        data = bytes(data)
        if actual is None:
            actual = len(data) if status == 0 else 0
        self._pair(XFER_BULK, endpoint & 0x7F, len(data), b"", data, status, actual, b"", complete, duration_us)

    def bulk_in(self, endpoint, length, reply=b"", status=0, complete=True, duration_us=0):
        reply = bytes(reply)
        if len(reply) > length:
            raise ValueError("bulk_in: reply longer than the length asked for")
        self._pair(XFER_BULK, endpoint | 0x80, length, b"", b"", status, len(reply), reply, complete, duration_us)

    def write(self, path):
        records = [_pack(e) for e in self.events]
        snaplen = max([262144] + [len(r) for r in records])
        with open(path, "wb") as f:
            # pcap global header: magic, version 2.4, thiszone, sigfigs, snaplen, link type
            f.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, snaplen, LINKTYPE_USB_LINUX_MMAPPED))
            for e, r in zip(self.events, records):
                f.write(struct.pack("<IIII", e.ts_us // 1_000_000, e.ts_us % 1_000_000, len(r), len(r)))
                f.write(r)


def _pack(e):
    is_in = bool(e.endpoint & 0x80)
    setup = e.setup if e.setup else b"\0" * 8
    # flag_setup: 0 when the setup packet is valid (control S), '-' otherwise. flag_data: 0 when data follow;
    # '<' for an IN submit and '>' for an OUT completion (what usbmon writes when there is none).
    flag_setup = b"\0" if e.setup else b"-"
    if e.data:
        flag_data = b"\0"
    else:
        flag_data = b"<" if is_in else b">"
    hdr = _HEADER.pack(e.urb_id, e.kind.encode(), e.xfer_type, e.endpoint, e.device, e.bus, flag_setup, flag_data,
                       e.ts_us // 1_000_000, e.ts_us % 1_000_000, e.status, e.length, len(e.data), setup, 0, 0,
                       URB_DIR_IN if is_in else 0, 0)
    return hdr + e.data


def read_pcap(path):
    """The usbmon events of a capture (pcap, link type 220), in file order."""
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < 24:
        raise ValueError(f"{path}: not a pcap file")
    magic = struct.unpack_from("<I", blob, 0)[0]
    if magic == 0xA1B2C3D4:
        end, frac = "<", 1
    elif magic == 0xD4C3B2A1:
        end, frac = ">", 1
    elif magic == 0xA1B23C4D:
        end, frac = "<", 1000  # nanosecond pcap
    else:
        raise ValueError(f"{path}: not a pcap file (pcapng is not read here)")
    linktype = struct.unpack_from(end + "I", blob, 20)[0]
    if linktype != LINKTYPE_USB_LINUX_MMAPPED:
        raise ValueError(f"{path}: link type {linktype}, want {LINKTYPE_USB_LINUX_MMAPPED} (DLT_USB_LINUX_MMAPPED)")
    events, off = [], 24
    while off + 16 <= len(blob):
        _, _, incl, _ = struct.unpack_from(end + "IIII", blob, off)
        rec = blob[off + 16: off + 16 + incl]
        off += 16 + incl
        if len(rec) < 64:
            raise ValueError(f"{path}: a record of {len(rec)} bytes (usbmon headers are 64)")
        (urb, kind, xt, ep, dev, bus, fsetup, _fdata, sec, usec, status, length, len_cap, setup, _i, _sf, _xf,
         _nd) = _HEADER.unpack_from(rec, 0)
        events.append(Event(urb, kind.decode(), xt, ep, bus, dev, sec * 1_000_000 + usec // frac, status, length,
                            setup if (kind == b"S" and xt == XFER_CONTROL and fsetup == b"\0") else b"",
                            bytes(rec[64: 64 + len_cap])))
    return events


# USB descriptors (USB 2.0 spec §9.6), for the .umockdev file's H: descriptors attribute.
def device_descriptor(vid, pid, bcd_device=0x0900, max_packet0=64, bcd_usb=0x0200, cls=0, sub=0, proto=0,
                      manufacturer=1, product=2, serial=3, configurations=1):
    return struct.pack("<BBHBBBBHHHBBBB", 18, 1, bcd_usb, cls, sub, proto, max_packet0, vid, pid, bcd_device,
                       manufacturer, product, serial, configurations)


def endpoint_descriptor(address, attributes=2, max_packet=512, interval=0):
    return struct.pack("<BBBBHB", 7, 5, address, attributes, max_packet, interval)


def interface_descriptor(number, endpoints, cls=0xFF, sub=0xFF, proto=0xFF, alt=0, string=0):
    return struct.pack("<BBBBBBBBB", 9, 4, number, alt, len(endpoints), cls, sub, proto, string) + b"".join(endpoints)


def config_descriptor(interfaces, value=1, attributes=0x80, max_power_ma=100):
    body = b"".join(interfaces)
    count = sum(1 for i in _walk(body) if i[1] == 4 and i[3] == 0)  # alternate setting 0 of each interface
    return struct.pack("<BBHBBBBB", 9, 2, 9 + len(body), count, value, 0, attributes, max_power_ma // 2) + body


def _walk(blob):
    i = 0
    while i + 2 <= len(blob) and blob[i] >= 2:
        yield blob[i: i + blob[i]]
        i += blob[i]


def write_umockdev(path, vid, pid, descriptors, bus=1, device=2, port="1", speed=480, manufacturer="", product="",
                   serial="", extra_attributes=None):
    """The device as udev lists it (umockdev-record's format); returns its sysfs path for -p."""
    descriptors = bytes(descriptors)
    if len(descriptors) < 18 or descriptors[1] != 1:
        raise ValueError("descriptors must start with the device descriptor")
    dev = descriptors[:18]
    bcd_usb, cls, sub, proto, mp0 = struct.unpack_from("<HBBBB", dev, 2)
    bcd_device, nconf = struct.unpack_from("<H", dev, 12)[0], dev[17]
    conf = descriptors[18:27] if len(descriptors) >= 27 else b""
    sysname = f"{bus}-{port}"
    syspath = f"/sys/devices/pci0000:00/0000:00:14.0/usb{bus}/{sysname}"
    devname = f"/dev/bus/usb/{bus:03d}/{device:03d}"
    minor = (bus - 1) * 128 + (device - 1)
    lines = [f"P: {syspath[len('/sys'):]}", f"N: bus/usb/{bus:03d}/{device:03d}"]
    env = {
        "DEVNAME": devname, "DEVTYPE": "usb_device", "DRIVER": "usb", "SUBSYSTEM": "usb", "MAJOR": "189",
        "MINOR": str(minor), "BUSNUM": f"{bus:03d}", "DEVNUM": f"{device:03d}", "PRODUCT": f"{vid:x}/{pid:x}/{bcd_device:x}",
        "TYPE": f"{cls}/{sub}/{proto}", "ID_VENDOR_ID": f"{vid:04x}", "ID_MODEL_ID": f"{pid:04x}", "ID_BUS": "usb",
    }
    lines += [f"E: {k}={v}" for k, v in env.items()]
    attrs = {
        "authorized": "1", "bConfigurationValue": str(conf[5]) if conf else "", "bDeviceClass": f"{cls:02x}",
        "bDeviceProtocol": f"{proto:02x}", "bDeviceSubClass": f"{sub:02x}", "bMaxPacketSize0": str(mp0),
        "bMaxPower": f"{(conf[8] * 2) if conf else 0}mA", "bNumConfigurations": str(nconf),
        "bNumInterfaces": f"{conf[4]:2d}" if conf else " 0", "bcdDevice": f"{bcd_device:04x}",
        "bmAttributes": f"{conf[7]:x}" if conf else "0", "busnum": f"{bus}\\n", "dev": f"189:{minor}",
        "devnum": f"{device}\\n", "devpath": port, "idProduct": f"{pid:04x}", "idVendor": f"{vid:04x}",
        "manufacturer": manufacturer, "maxchild": "0", "product": product, "quirks": "0x0", "removable": "unknown",
        "serial": serial, "speed": str(speed), "version": f"{bcd_usb >> 8:2x}.{bcd_usb & 0xFF:02x}",
    }
    attrs.update(extra_attributes or {})
    for k, v in sorted(attrs.items()):
        lines.append(f"A: {k}={v}")
    lines.append("H: descriptors=" + descriptors.hex().upper())
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return syspath


def umockdev_command(umockdev_file, sysfs_path, pcap_file, program):
    return ["umockdev-run", "-d", umockdev_file, "-p", f"{sysfs_path}={pcap_file}", "--"] + list(program)


def _cli_write(args):
    with open(args.transfers) as f:
        spec = json.load(f)
    d = spec.get("device", {})
    cap = Capture(bus=d.get("bus", 1), device=d.get("device", 2))
    for t in spec["transfers"]:
        t = dict(t)
        kind = t.pop("kind")
        for key in ("data", "reply"):
            if key in t:
                t[key] = bytes.fromhex(t[key])
        if kind == "sleep":
            cap.sleep(t["ms"])
        elif kind in ("control_out", "control_in", "bulk_out", "bulk_in"):
            getattr(cap, kind)(**t)
        else:
            raise SystemExit(f"usb_pcap.py: unknown transfer kind {kind!r}")
    cap.write(args.pcap)
    if args.umockdev:
        path = write_umockdev(args.umockdev, d["vid"], d["pid"], bytes.fromhex(d["descriptors"]), bus=cap.bus,
                              device=cap.device, speed=d.get("speed", 480))
        print(path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write", help="write a capture (and device file) from a JSON list of transfers")
    w.add_argument("transfers")
    w.add_argument("--pcap", required=True)
    w.add_argument("--umockdev")
    d = sub.add_parser("dump", help="print a capture's events")
    d.add_argument("pcap")
    args = ap.parse_args(argv)
    if args.cmd == "write":
        _cli_write(args)
    else:
        try:
            for e in read_pcap(args.pcap):
                print(e)
        except BrokenPipeError:  # dump | head
            sys.stderr.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
