#!/usr/bin/env python3
"""Boot a firmware image in QEMU, headless, and judge what it says and how it ends.

    qemu_run.py --qemu qemu-system-arm --machine BOARD --elf IMAGE.elf
                [--expect-exit N] [--expect TEXT]... [--expect-line-file FILE] [--timeout S]

The image talks over semihosting (QEMU prints it on stderr unless -nographic: both streams are read as one);
SYS_EXIT_EXTENDED sets QEMU's exit status. Fails when
QEMU does not end within the timeout (a firmware that faults without semihosting hangs), when the exit
status differs from --expect-exit, or when an expected text is missing from the output.
--expect-line-file FILE: the first line of FILE must appear in the output (e.g. a checksum the host printed).
"""
import argparse
import subprocess
import sys


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--expect-exit", type=int, default=0)
    ap.add_argument("--expect", action="append", default=[])
    ap.add_argument("--expect-line-file", action="append", default=[])
    ap.add_argument("--timeout", type=float, default=20)
    a = ap.parse_args()

    expected = list(a.expect)
    for path in a.expect_line_file:
        with open(path) as f:
            expected.append(f.readline().strip())

    cmd = [a.qemu, "-M", a.machine, "-display", "none", "-monitor", "none", "-serial", "null",
           "-semihosting-config", "enable=on,target=native", "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        print(out)
        print(f"FAIL: QEMU did not end within {a.timeout} s", file=sys.stderr)
        return 1
    print(p.stdout, end="")
    ok = True
    if p.returncode != a.expect_exit:
        print(f"FAIL: exit status {p.returncode}, expected {a.expect_exit}", file=sys.stderr)
        ok = False
    for text in expected:
        if text not in p.stdout:
            print(f"FAIL: output lacks {text!r}", file=sys.stderr)
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
