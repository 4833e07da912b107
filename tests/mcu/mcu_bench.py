#!/usr/bin/env python3
"""Run a benchmark image (firmware/apps/bench.cpp) on QEMU's mps2-an385 with -icount and judge it.

    mcu_bench.py --qemu Q --elf IMAGE.elf --sim GLINT_SIM --scene S.toml --shading MODE
                 --core TEXT --config TEXT --frame-kind TEXT --report FILE [--nm NM] [--timeout S]

The image prints "frame <f> instructions <n>" per frame and "checksum <f> 0x<hash>" for its last frame. This
asserts that the checksum equals `glint-sim render S.toml --shading MODE --frame f --checksum` (the host's
rendering of the same frame, byte for byte), and writes to FILE one row of a Markdown table: the instructions
per frame (mean and each frame), the checksum, the RAM of the frame buffers and of the whole image.
-icount shift=7: 128 ns of virtual time per instruction; SysTick at 40 ns counts 3.2 ticks per instruction.
"""
import argparse
import re
import subprocess
import sys


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--shading", required=True)
    ap.add_argument("--core", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--frame-kind", required=True, help="whole frame | bands of K")
    ap.add_argument("--report", required=True)
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--nm", help="arm-none-eabi-nm: report the RAM of the frame (colour + depth) and in all")
    a = ap.parse_args()

    cmd = [a.qemu, "-M", "mps2-an385", "-display", "none", "-monitor", "none", "-serial", "null", "-icount", "shift=7",
           "-semihosting-config", "enable=on,target=native", "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired:
        print(f"FAIL: QEMU did not end within {a.timeout} s", file=sys.stderr)
        return 1
    print(p.stdout, end="")
    if p.returncode != 0:
        print(f"FAIL: exit status {p.returncode}", file=sys.stderr)
        return 1
    counts = [int(n) for n in re.findall(r"^frame \d+ instructions (\d+)$", p.stdout, re.M)]
    m = re.search(r"^checksum (\d+) (0x[0-9a-f]{8})$", p.stdout, re.M)
    if not counts or m is None:
        print("FAIL: no instruction counts or no checksum in the output", file=sys.stderr)
        return 1
    frame, device = int(m.group(1)), m.group(2)
    host = subprocess.run([a.sim, "render", a.scene, "--shading", a.shading, "--frame", str(frame), "--checksum"],
                          stdout=subprocess.PIPE, text=True, check=True).stdout
    h = re.search(r"checksum (0x[0-9a-f]{8})", host)
    if h is None or h.group(1) != device:
        print(f"FAIL: device checksum {device}, host {h.group(1) if h else host!r}", file=sys.stderr)
        return 1
    mean = sum(counts) / len(counts)
    ram = ""
    if a.nm:
        # Sizes of the image's RAM symbols: the colour and depth buffers, and everything in .data and .bss.
        syms = subprocess.run([a.nm, "-C", "-S", a.elf], stdout=subprocess.PIPE, text=True, check=True).stdout.splitlines()
        sizes = {}
        total = 0
        for l in syms:
            f = l.split(maxsplit=3)
            if len(f) == 4 and f[2] in "bBdD":
                total += int(f[1], 16)
                sizes[f[3]] = int(f[1], 16)
        buffers = sum(v for k, v in sizes.items() if k in ("(anonymous namespace)::frame", "(anonymous namespace)::depth"))
        ram = f"{buffers:,} B / {total:,} B"
    # One row of the README's table (tests/mcu/CMakeLists.txt writes its header).
    line = (f"| {a.core} | {a.config} | {a.frame_kind} | {mean:,.0f} | {', '.join(f'{c:,}' for c in counts)} | "
            f"{device} = host | {ram} |")
    print(line)
    with open(a.report, "w") as f:
        f.write(line + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
