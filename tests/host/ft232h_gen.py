#!/usr/bin/env python3
"""ft232h_gen.py — the USB traffic an FT232H panel bus must produce for a panel traffic record, written as a
umockdev device file and pcap capture (usb_pcap.py) for tests/host/test_ft232h.cpp to replay.

Conventions
  - This is the second implementation of the MPSSE framing of host/include/glint_host/ft232h.hpp, written
    from its documented rule and not from its code: init (six FTDI vendor requests, one OUT transfer of
    MPSSE setup plus the AA 87 sync check, one IN transfer answering FA AA), then the record's events as
    one command stream (SET_BITS_LOW for CS, D/C and RESET; 0x11 per write and per 65 536 bytes), cut into
    bulk OUT transfers of exactly --transfer-bytes, a partial one at each delay and at the end (the test
    calls wait()). If the C++ framing differs anywhere, its transfer does not match and times out.
  - A record event is one write(), as glint_sim::read_record() makes it (one C/D line, at most 32 bytes);
    --join merges consecutive lines of one kind into one write (the record allows either reading), which
    gives writes above 65 536 bytes on an RGB565 frame.
  - Host sleeps appear as gaps between transfers (ms of each W line; the decoder reads them back).
  - Cases: frame (the whole record replays), unplug (bulk OUT transfer K completes with -ENODEV, then
    nothing), truncated (the capture ends after transfer K-1: the host's next transfer never completes),
    mismatch (transfer K differs in one byte from what the host will send). K counts bulk OUT transfers as
    Ft232hBus names them in its errors: 1 is the MPSSE setup, the record's stream starts at 2.
  - Outputs in --out: dev.umockdev, dev.pcap, case.txt (key=value lines the C++ test reads: record, join,
    clock_hz, pins, transfer_bytes, timeout_ms, expect, transfers, bulk_out_bytes, panel bytes, sysfs path).

Usage
  ft232h_gen.py --record REC.txt --out DIR [--case frame|unplug|truncated|mismatch] [--at K]
                [--clock HZ] [--join] [--transfer-bytes N] [--dc-pin 4 --reset-pin 5 --backlight-pin 6]
                [--timeout-ms MS]
  ft232h_gen.py --sim GLINT_SIM --scene S.toml --panel NAME --out DIR ...   (renders REC.txt and glass.png
                into DIR first with `glint-sim render --panel NAME --stream REC.txt -o glass.png`)
"""

import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import usb_pcap  # noqa: E402

VID, PID = 0x0403, 0x6014
OUT_EP, IN_EP = 0x02, 0x81
ENODEV = 19


def divisor_for(hz):
    """Smallest divisor with 30 MHz / (1 + divisor) <= hz (DISPLAYS §5: SCK = 60 MHz / ((1 + div) * 2))."""
    if hz >= 30_000_000:
        return 0
    div = -(-30_000_000 // hz) - 1
    if div > 0xFFFF:
        raise SystemExit(f"ft232h_gen.py: {hz} Hz is below the slowest clock")
    return div


def read_record(path, join):
    """[(kind, payload)]: ('C'|'D', bytes), ('R', 0|1), ('W', ms) — one per line, or joined runs."""
    events = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            kind, rest = line[0], line[1:].split()
            if kind in "CD":
                data = bytes(int(b, 16) for b in rest)
                if join and events and events[-1][0] == kind:
                    events[-1] = (kind, events[-1][1] + data)
                else:
                    events.append((kind, data))
            elif kind in "RW":
                events.append((kind, int(rest[0])))
            else:
                raise SystemExit(f"{path}:{number}: unknown event {kind!r}")
    return events


class Stream:
    """The MPSSE OUT stream and its cutting into fixed-size bulk transfers."""

    def __init__(self, transfer_bytes, cs, dc, reset, backlight):
        self.size = transfer_bytes
        self.cs, self.dc, self.reset, self.backlight = cs, dc, reset, backlight
        self.direction = 0x01 | 0x02 | cs | dc | reset | backlight  # SCK, MOSI, CS, D/C, RESET, backlight
        self.pins = cs | reset | backlight  # idle: CS high, RESET released, backlight on, D/C low, SCK low
        self.cs_low = False
        self.pending = bytearray()
        self.transfers = []  # ('out', bytes) | ('sleep', ms)

    def _emit(self, b):
        self.pending += b
        while len(self.pending) >= self.size:
            self.transfers.append(("out", bytes(self.pending[: self.size])))
            del self.pending[: self.size]

    def _bits(self):
        self._emit(bytes([0x80, self.pins, self.direction]))

    def write(self, is_data, data):
        if not data:
            return
        want = self.dc if is_data else 0
        if not self.cs_low or (self.pins & self.dc) != want:
            self.pins = (self.pins & ~(self.cs | self.dc) & 0xFF) | want
            self.cs_low = True
            self._bits()
        for i in range(0, len(data), 65536):
            piece = data[i: i + 65536]
            n = len(piece) - 1
            self._emit(bytes([0x11, n & 0xFF, n >> 8]) + piece)

    def end_burst(self):
        if self.cs_low:
            self.pins |= self.cs
            self.cs_low = False
            self._bits()

    def set_reset(self, asserted):
        if not self.reset:
            return
        self.end_burst()
        self.pins = (self.pins & ~self.reset & 0xFF) if asserted else (self.pins | self.reset)
        self._bits()

    def flush(self):  # wait(): the partial transfer goes out
        self.end_burst()
        if self.pending:
            self.transfers.append(("out", bytes(self.pending)))
            self.pending = bytearray()

    def delay(self, ms):
        self.flush()
        self.transfers.append(("sleep", ms))


def pin(n):
    return 0 if n < 0 else 1 << n


def build(args):
    div = divisor_for(args.clock)
    clock_hz = 30_000_000 // (1 + div)
    s = Stream(args.transfer_bytes, 0x08, pin(args.dc_pin), pin(args.reset_pin), pin(args.backlight_pin))
    events = read_record(args.record, args.join)
    command_bytes = data_bytes = 0
    for kind, v in events:
        if kind == "C":
            s.write(False, v)
            command_bytes += len(v)
        elif kind == "D":
            s.write(True, v)
            data_bytes += len(v)
        elif kind == "R":
            s.set_reset(v != 0)
        else:
            s.delay(v)
    s.flush()  # the test's final wait()

    cap = usb_pcap.Capture(bus=args.bus, device=args.device)
    init = [(0x00, 0), (0x09, args.latency), (0x0B, 0x0000), (0x00, 1), (0x00, 2), (0x0B, 0x0200 | s.direction)]
    for request, value in init:
        cap.control_out(0x40, request, value, 1)
    setup = bytes([0x8A, 0x97, 0x8D, 0x86, div & 0xFF, div >> 8, 0x85, 0x80, s.cs | s.reset | s.backlight,
                   s.direction, 0xAA, 0x87])
    cap.bulk_out(OUT_EP, setup)
    cap.bulk_in(IN_EP, 512, bytes([0x32, 0x60, 0xFA, 0xAA]))

    # Bulk OUT transfers are numbered as Ft232hBus names them in errors: the setup is 1, the stream 2, 3, ...
    outs = [t for t in s.transfers if t[0] == "out"]
    k = args.at if args.at is not None else len(outs) // 2 + 2  # default: mid-frame
    if args.case != "frame" and not 2 <= k <= len(outs) + 1:
        raise SystemExit(f"ft232h_gen.py: --at {k}: the stream's transfers are 2 .. {len(outs) + 1}")
    n_out, out_bytes, written = 1, len(setup), 0
    for kind, v in s.transfers:
        if kind == "sleep":
            cap.sleep(v)
            continue
        n_out += 1
        wire_us = len(v) * 8 * 1_000_000 // clock_hz
        if args.case == "truncated" and n_out == k:
            break
        if args.case == "unplug" and n_out == k:
            cap.bulk_out(OUT_EP, v, status=-ENODEV, actual=0, duration_us=wire_us // 2)
            written += 1
            break
        if args.case == "mismatch" and n_out == k:
            bad = bytearray(v)
            bad[len(bad) // 2] ^= 0x01
            v = bytes(bad)
        cap.bulk_out(OUT_EP, v, duration_us=wire_us)
        written += 1
        out_bytes += len(v)

    os.makedirs(args.out, exist_ok=True)
    cap.write(os.path.join(args.out, "dev.pcap"))
    desc = usb_pcap.device_descriptor(VID, PID, bcd_device=0x0900) + usb_pcap.config_descriptor(
        [usb_pcap.interface_descriptor(0, [usb_pcap.endpoint_descriptor(IN_EP), usb_pcap.endpoint_descriptor(OUT_EP)],
                                       string=2)], max_power_ma=90)
    syspath = usb_pcap.write_umockdev(os.path.join(args.out, "dev.umockdev"), VID, PID, desc, bus=args.bus,
                                      device=args.device, manufacturer="FTDI", product="Single RS232-HS")
    expect = {"frame": "complete", "unplug": "gone", "truncated": "timeout", "mismatch": "timeout"}[args.case]
    case = {
        "record": os.path.abspath(args.record), "join": int(args.join), "clock_hz": args.clock,
        "expect_clock_hz": clock_hz, "dc_pin": args.dc_pin, "reset_pin": args.reset_pin,
        "backlight_pin": args.backlight_pin, "transfer_bytes": args.transfer_bytes, "timeout_ms": args.timeout_ms,
        "latency_ms": args.latency, "expect": expect, "at": k if args.case != "frame" else 0,
        "transfers": cap.transfers, "bulk_out_transfers": len(outs) + 1, "bulk_out_bytes": out_bytes,
        "command_bytes": command_bytes, "data_bytes": data_bytes, "sysfs": syspath, "where": f"{args.bus}:{args.device}",
    }
    with open(os.path.join(args.out, "case.txt"), "w") as f:
        for key, value in case.items():
            f.write(f"{key}={value}\n")
    print(f"ft232h_gen.py: {args.case}: {cap.transfers} transfers ({len(outs)} of the stream, {written} in the capture), "
          f"{out_bytes} bulk OUT bytes, SPI {clock_hz} Hz (divisor {div}) -> {args.out}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--record", help="panel traffic record (glint_sim/bus_record.hpp)")
    ap.add_argument("--sim", help="glint-sim, to render the record (and glass.png) into --out first")
    ap.add_argument("--scene")
    ap.add_argument("--panel")
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", choices=["frame", "unplug", "truncated", "mismatch"], default="frame")
    ap.add_argument("--at", type=int, help="the bulk OUT transfer with the case's fault (1 is the MPSSE setup; "
                    "default: the middle of the stream)")
    ap.add_argument("--clock", type=int, default=30_000_000)
    ap.add_argument("--join", action="store_true")
    ap.add_argument("--transfer-bytes", type=int, default=16384)
    ap.add_argument("--dc-pin", type=int, default=4)
    ap.add_argument("--reset-pin", type=int, default=5)
    ap.add_argument("--backlight-pin", type=int, default=6)
    ap.add_argument("--latency", type=int, default=16)
    ap.add_argument("--timeout-ms", type=int, default=1000)
    ap.add_argument("--bus", type=int, default=1)
    ap.add_argument("--device", type=int, default=2)
    args = ap.parse_args(argv)
    if args.sim:
        if not (args.scene and args.panel):
            ap.error("--sim needs --scene and --panel")
        os.makedirs(args.out, exist_ok=True)
        args.record = os.path.join(args.out, "rec.txt")
        subprocess.run([args.sim, "render", args.scene, "--panel", args.panel, "--stream", args.record, "-o",
                        os.path.join(args.out, "glass.png")], check=True, stdout=subprocess.DEVNULL)
    if not args.record:
        ap.error("give --record or --sim/--scene/--panel")
    build(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
