#!/usr/bin/env python3
# spidev_script.py — turns a bus record (glint_sim/bus_record.hpp: C/D hex lines, R, W) into what umockdev-run
# needs to emulate the spidev node that must receive exactly those bytes (TESTRIGS §4):
#   --script: "@DEV <node> (SPI)" then one "TW <hex>" line per C/D line of the record. umockdev matches the
#             byte stream only (transfers may be split or joined anywhere), and the D/C level is not part of
#             SPI, so R/W and the C/D letter have no counterpart: the test checks those through its Lines.
#   --device: the node's udev description (.umockdev), derived from the node name /dev/spidevB.C.
#   --corrupt-at N: byte N of the stream (0-based) is inverted, for the test that a wrong byte fails the ioctl.
# Outputs are written to a temporary name and renamed, so an interrupted build leaves no half file.
import argparse
import os
import re
import sys


def read_stream(path):
    stream = bytearray()
    lines = []  # the bytes of each C/D line, in order
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if fields[0] in ("C", "D"):
                try:
                    chunk = bytes(int(b, 16) for b in fields[1:])
                except ValueError:
                    sys.exit(f"{path}:{number}: not hex bytes")
                if not chunk:
                    sys.exit(f"{path}:{number}: no bytes")
                lines.append(chunk)
                stream += chunk
            elif fields[0] not in ("R", "W"):
                sys.exit(f"{path}:{number}: unknown event {fields[0]!r}")
    return stream, lines


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    p = argparse.ArgumentParser(description="bus record -> umockdev spidev script and device description")
    p.add_argument("record")
    p.add_argument("--script", required=True)
    p.add_argument("--device")
    p.add_argument("--node", default="/dev/spidev0.0")
    p.add_argument("--corrupt-at", type=int)
    a = p.parse_args()

    m = re.fullmatch(r"/dev/spidev(\d+)\.(\d+)", a.node)
    if not m:
        sys.exit(f"{a.node}: expected /dev/spidevB.C")
    stream, lines = read_stream(a.record)
    if a.corrupt_at is not None:
        if not 0 <= a.corrupt_at < len(stream):
            sys.exit(f"--corrupt-at {a.corrupt_at}: the record has {len(stream)} bytes")
        at = a.corrupt_at
        for i, chunk in enumerate(lines):
            if at < len(chunk):
                changed = bytearray(chunk)
                changed[at] ^= 0xFF
                lines[i] = bytes(changed)
                break
            at -= len(chunk)

    script = [f"@DEV {a.node} (SPI)"] + ["TW " + chunk.hex() for chunk in lines]
    write_atomically(a.script, "\n".join(script) + "\n")

    if a.device:
        bus, cs = m.group(1), m.group(2)
        name = f"spidev{bus}.{cs}"
        write_atomically(a.device, "\n".join([
            f"P: /devices/platform/soc/spi{bus}/spi_master/spi{bus}/spi{bus}.{cs}/spidev/{name}",
            f"N: {name}",
            f"E: DEVNAME={a.node}",
            "E: MAJOR=153",
            f"E: MINOR={cs}",
            "E: SUBSYSTEM=spidev",
        ]) + "\n")


if __name__ == "__main__":
    main()
