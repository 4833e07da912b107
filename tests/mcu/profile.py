#!/usr/bin/env python3
"""Where a benchmark image's instructions go: QEMU's execution trace of a firmware image, per function.

    python3 tests/mcu/profile.py IMAGE.elf [--top 12] [--classes 8] [--annotate NAME] [--qemu qemu-system-arm] [--machine mps2-an385]

Runs the image once under QEMU with `-d in_asm,exec,nochain` (every translated block's instructions, every
block executed), counts each instruction's executions and sums them per function (arm-none-eabi-nm -S).
For each function it also lists its execution-count classes: "count 7000 x 30" means 30 instructions that
ran 7000 times each, which tells per-pixel work from per-row, per-triangle and per-vertex work (the classes
whose counts are the frames' pixels, rows, drawn triangles or mesh vertices times GLINT_BENCH_FRAMES). The
whole run is counted, start-up and checksum included; the benchmark's own per-frame figures come from
tests/mcu/mcu_bench.py.

The trace is written to a temporary directory and deleted (it runs to gigabytes for a Phong frame).
"""
import argparse
import bisect
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("elf")
    ap.add_argument("--top", type=int, default=12, help="functions to list")
    ap.add_argument("--classes", type=int, default=8, help="execution-count classes per function")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", default="mps2-an385")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--timeout", type=int, default=1200)
    ap.add_argument("--annotate", metavar="TEXT", help="also print the disassembly of the functions whose name contains "
                    "TEXT, each instruction with its execution count")
    a = ap.parse_args()
    for tool in (a.qemu, a.nm):
        if shutil.which(tool) is None:
            print(f"profile.py: {tool} not found", file=sys.stderr)
            return 2
    if not os.path.isfile(a.elf):
        print(f"profile.py: {a.elf}: no such file", file=sys.stderr)
        return 2

    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "trace.log")
        cmd = [a.qemu, "-M", a.machine, "-display", "none", "-monitor", "none", "-serial", "null",
               "-semihosting-config", "enable=on,target=native", "-d", "in_asm,exec,nochain", "-D", log, "-kernel", a.elf]
        try:
            run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=a.timeout)
        except subprocess.TimeoutExpired:
            print(f"profile.py: QEMU did not end within {a.timeout} s", file=sys.stderr)
            return 1
        if run.returncode != 0:
            print(f"profile.py: QEMU exit status {run.returncode}: {run.stderr.strip()}", file=sys.stderr)
            return 1
        blocks = {}  # first address -> the block's instruction addresses (the last translation wins)
        executed = collections.Counter()
        current = None
        with open(log, errors="replace") as f:
            for line in f:
                if line.startswith("IN:"):
                    current = []
                    continue
                if current is not None:
                    m = re.match(r"0x([0-9a-f]+):\s", line)
                    if m:
                        current.append(int(m.group(1), 16))
                        continue
                    if not line.strip():
                        if current:
                            blocks[current[0]] = current
                        current = None
                        continue
                m = re.search(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/", line)
                if m:
                    executed[int(m.group(1), 16)] += 1

    per_address = collections.Counter()
    for start, n in executed.items():
        for address in blocks.get(start, [start]):
            per_address[address] += n

    symbols = []
    nm = subprocess.run([a.nm, "-S", "-C", a.elf], stdout=subprocess.PIPE, text=True, check=True).stdout
    for line in nm.splitlines():
        p = line.split(None, 3)
        if len(p) == 4 and p[2].lower() in "tw":
            symbols.append((int(p[0], 16) & ~1, int(p[1], 16), p[3]))
    symbols.sort()
    starts = [s[0] for s in symbols]

    per_function = collections.defaultdict(collections.Counter)  # name -> execution count -> instructions
    for address, n in per_address.items():
        i = bisect.bisect_right(starts, address) - 1
        name = symbols[i][2] if i >= 0 and address < symbols[i][0] + symbols[i][1] else "?"
        per_function[name][n] += 1

    total = sum(per_address.values())
    print(f"{a.elf}: {total:,} instructions executed")
    ranked = sorted(per_function.items(), key=lambda kv: -sum(c * k for c, k in kv[1].items()))
    for name, classes in ranked[:a.top]:
        t = sum(c * k for c, k in classes.items())
        short = name if len(name) <= 110 else name[:70] + " ... " + name[-35:]
        print(f"{t:14,} {100 * t / total:5.1f} %  {short}")
        for count, k in sorted(classes.items(), key=lambda ck: -ck[0] * ck[1])[:a.classes]:
            print(f"{'':22}count {count:9,} x {k:4} instructions = {count * k:,}")
    if a.annotate:
        objdump = a.nm[:-2] + "objdump" if a.nm.endswith("nm") else "arm-none-eabi-objdump"  # the nm's sibling
        for start, size, name in symbols:
            if a.annotate not in name:
                continue
            dis = subprocess.run([objdump, "-d", "--no-show-raw-insn", f"--start-address={start}", f"--stop-address={start + size}", a.elf],
                                 stdout=subprocess.PIPE, text=True, check=True).stdout
            print(f"\n{name}:")
            for line in dis.splitlines():
                m = re.match(r"\s*([0-9a-f]+):\s*(.*)", line)
                if m:
                    print(f"{per_address.get(int(m.group(1), 16), 0):10,}  {m.group(1)}: {m.group(2)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
