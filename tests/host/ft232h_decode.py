#!/usr/bin/env python3
"""ft232h_decode.py — an FT232H capture read back into the panel traffic it carries: the MPSSE command stream
of the bulk OUT transfers decoded into a bus record (glint_sim/bus_record.hpp: C/D hex lines by the D/C pin,
R 1/0 on RESET edges, W ms from the gaps where the host slept), so the panel emulator can show it.

Conventions
  - Reads any usbmon pcap of one FT232H (usb_pcap.read_pcap): bulk OUT submits on endpoint 0x02 in order,
    stopping at the first completion with an error status. Only what the MPSSE would do counts: bytes are
    clocked by 0x11 (out on -ve edge, MSB first: SPI mode 0) and go to the panel only while CS is low;
    SET_BITS_LOW (0x80) sets the pins. Anything else the bus must not send (other clocking opcodes, CS
    high during 0x11, SCK idling high, an output pin not driven) is an error, exit status 1.
  - A delay is a gap of at least 1 ms between a transfer's completion and the next submit.

Usage
  ft232h_decode.py CAPTURE.pcap -o DECODED.txt [--dc-pin 4] [--reset-pin 5] [--cs-pin 3]
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import usb_pcap  # noqa: E402


class DecodeError(Exception):
    pass


def transfers(events):
    """[(gap_ms_before, bytes)] of the bulk OUT transfers to endpoint 2, up to the first failed one."""
    out, last_done, submitted = [], None, {}
    for e in events:
        if e.xfer_type != usb_pcap.XFER_BULK or e.endpoint != 0x02:
            if e.kind == "C":
                last_done = e.ts_us
            continue
        if e.kind == "S":
            gap = 0 if last_done is None else (e.ts_us - last_done) // 1000
            submitted[e.urb_id] = (gap, e.data)
        else:
            if e.status != 0:
                break
            out.append(submitted.pop(e.urb_id))
            last_done = e.ts_us
    return out


def decode(events, dc_pin=4, reset_pin=5, cs_pin=3):
    cs, dc, rst = 1 << cs_pin, 1 << dc_pin, (1 << reset_pin) if reset_pin >= 0 else 0
    lines = []
    pins = direction = None
    stream = bytearray()
    delays = []  # (stream offset, ms)
    for gap, data in transfers(events):
        if gap >= 1:
            delays.append((len(stream), gap))
        stream += data
    delays.reverse()

    def put(kind, data):
        for i in range(0, len(data), 32):
            lines.append(kind + "".join(f" {b:02x}" for b in data[i: i + 32]))

    i = 0
    while i < len(stream) or delays:
        while delays and delays[-1][0] <= i:
            lines.append(f"W {delays.pop()[1]}")
        if i >= len(stream):
            break
        op = stream[i]
        if op == 0x80:
            if i + 3 > len(stream):
                raise DecodeError(f"stream byte {i}: SET_BITS_LOW cut short")
            value, new_dir = stream[i + 1], stream[i + 2]
            for need, name in ((0x01, "SCK"), (0x02, "MOSI"), (cs, "CS"), (dc, "D/C"), (rst, "RESET")):
                if need and not new_dir & need:
                    raise DecodeError(f"stream byte {i}: SET_BITS_LOW leaves {name} an input")
            if value & 0x01:
                raise DecodeError(f"stream byte {i}: SCK idles high (not SPI mode 0)")
            if rst and pins is not None and (pins & rst) != (value & rst):
                lines.append("R 1" if not value & rst else "R 0")
            pins, direction = value, new_dir
            i += 3
        elif op == 0x11:
            if i + 3 > len(stream):
                raise DecodeError(f"stream byte {i}: 0x11 header cut short")
            n = stream[i + 1] + 256 * stream[i + 2] + 1
            data = stream[i + 3: i + 3 + n]
            if len(data) != n:
                raise DecodeError(f"stream byte {i}: 0x11 of {n} bytes, the capture has {len(data)}")
            if pins is None or pins & cs:
                raise DecodeError(f"stream byte {i}: {n} bytes clocked with CS high")
            put("D" if pins & dc else "C", data)
            i += 3 + n
        elif op in (0x8A, 0x97, 0x8D, 0x85, 0x87, 0xAA):  # setup, send-immediate, the sync check's bad opcode
            i += 1
        elif op == 0x86:
            i += 3
        else:
            raise DecodeError(f"stream byte {i}: opcode 0x{op:02X} (the bus sends only 0x80 and 0x11 once set up)")
    if pins is not None and not pins & cs:
        raise DecodeError("the stream ends with CS low")
    del direction
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pcap")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--dc-pin", type=int, default=4)
    ap.add_argument("--reset-pin", type=int, default=5)
    ap.add_argument("--cs-pin", type=int, default=3)
    args = ap.parse_args(argv)
    try:
        lines = decode(usb_pcap.read_pcap(args.pcap), args.dc_pin, args.reset_pin, args.cs_pin)
    except (DecodeError, ValueError) as e:
        print(f"ft232h_decode.py: {args.pcap}: {e}", file=sys.stderr)
        return 1
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"ft232h_decode.py: {args.pcap}: {len(lines)} record lines -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
