#!/usr/bin/env python3
"""Run a benchmark image (firmware/apps/bench.cpp) on QEMU's mps2-an385 with -icount and judge it.

    mcu_bench.py --qemu Q --elf IMAGE.elf --sim GLINT_SIM --scene S.toml --shading MODE
                 --core TEXT --config TEXT --frame-kind TEXT --report FILE [--nm NM] [--timeout S]
                 [--csv FILE --cpu CPU --name NAME --band K --depth z|none] [--baseline FILE] [--target N]

The image prints "frame <f> instructions <n>" per frame and "checksum <f> 0x<hash>" for its last frame. This
asserts that the checksum equals `glint-sim render S.toml --shading MODE --frame f --checksum` (the host's
rendering of the same frame, byte for byte), and writes to FILE one row of a Markdown table: the instructions
per frame (mean and each frame), the checksum, the RAM of the frame buffers and of the whole image. With --csv
it also writes the same run as a header and one CSV line (what `glint-sim report --mcu-reports` joins on:
cpu, config, scene, shading, depth, band). With --baseline (tests/baseline/mcu.csv: cpu,config,instructions)
the run fails when its mean instructions per frame exceed the baseline's by more than 5 %, or it has none;
with --target, when they exceed that figure (issue 5's targets: the exact count, not a timing).
-icount shift=7: 128 ns of virtual time per instruction; SysTick at 40 ns counts 3.2 ticks per instruction.
"""
import argparse
import csv
import os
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
    ap.add_argument("--csv", help="also write the run as CSV (header and one line)")
    ap.add_argument("--cpu", default="", help="with --csv, --baseline: the GLINT_CPU of the image, e.g. cortex-m3")
    ap.add_argument("--name", default="", help="with --csv, --baseline: the configuration's name, e.g. gouraud_band16")
    ap.add_argument("--band", type=int, default=0, help="with --csv: rows per band, 0 for the whole frame")
    ap.add_argument("--depth", choices=["z", "none"], default="z", help="with --csv: the 16-bit z-buffer or none")
    ap.add_argument("--baseline", help="CSV of committed instruction counts (cpu,config,instructions): fail above 1.05 x")
    ap.add_argument("--target", type=int, default=0, help="the issue's target in instructions per frame: fail above it (0: none)")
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
    if a.csv:
        scene = os.path.splitext(os.path.basename(a.scene))[0]
        with open(a.csv + ".tmp", "w") as f:  # renamed into place: a reader never sees half a file
            f.write("cpu,config,scene,shading,depth,band,instructions_per_frame,frames,instructions_each,checksum\n")
            f.write(f"{a.cpu},{a.name},{scene},{a.shading},{a.depth},{a.band},{mean:.0f},{len(counts)},"
                    f"{' '.join(str(c) for c in counts)},{device}\n")
        os.replace(a.csv + ".tmp", a.csv)
    status = 0
    if a.target:
        verdict = f"{a.cpu} {a.name}: {mean:,.0f} instructions per frame, target {a.target:,}"
        if mean > a.target:
            print(f"FAIL: {verdict}: above it", file=sys.stderr)
            status = 1
        else:
            print(f"target: {verdict}: met")
    if a.baseline:
        status = check_baseline(a.baseline, a.cpu, a.name, mean) or status
    return status


def check_baseline(path: str, cpu: str, name: str, mean: float) -> int:
    """The regression guard: the mean instructions per frame may exceed the committed figure by 5 % at most."""
    limit = 1.05
    if not os.path.exists(path):
        print(f"FAIL: no baseline file {path}: generate it (tests/baseline/README.md)", file=sys.stderr)
        return 1
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    base = [r for r in rows if r["cpu"] == cpu and r["config"] == name]
    if not base:
        print(f"FAIL: {path} has no baseline for {cpu} {name}: regenerate it (tests/baseline/README.md)", file=sys.stderr)
        return 1
    b = float(base[0]["instructions"])
    ratio = mean / b
    verdict = f"{cpu} {name}: {mean:,.0f} instructions per frame, baseline {b:,.0f} ({path}), ratio {ratio:.4f}"
    if ratio > limit:
        print(f"FAIL: {verdict} > {limit}", file=sys.stderr)
        return 1
    print(f"baseline: {verdict} <= {limit}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
