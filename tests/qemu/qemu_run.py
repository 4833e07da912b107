#!/usr/bin/env python3
"""Boot a firmware image in QEMU, headless, and judge what it says and how it ends.

    qemu_run.py --qemu qemu-system-arm --machine BOARD --elf IMAGE.elf
                [--expect-exit N] [--expect TEXT]... [--timeout S]
                [--match REGEX (--same-as-host | --differ-from-host) -- HOST COMMAND...]

The image talks over semihosting (QEMU prints it on stderr unless -nographic: both streams are read as one);
SYS_EXIT_EXTENDED sets QEMU's exit status. Fails when
QEMU does not end within the timeout (a firmware that faults without semihosting hangs), when the exit
status differs from --expect-exit, or when an expected text is missing from the output.
--match: the first match of REGEX (its group 1) in the firmware's output must equal (--same-as-host) or
differ from (--differ-from-host) the first match in the host command's output, e.g. the checksum of a
frame as `glint-sim render --checksum` prints it.
"""
import argparse
import re
import subprocess
import sys


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--expect-exit", type=int, default=0)
    ap.add_argument("--expect", action="append", default=[])
    ap.add_argument("--timeout", type=float, default=20)
    ap.add_argument("--match", help="regular expression with one group, found in both outputs")
    side = ap.add_mutually_exclusive_group()
    side.add_argument("--same-as-host", action="store_true")
    side.add_argument("--differ-from-host", action="store_true")
    ap.add_argument("host", nargs="*", help="host command (after --)")
    a = ap.parse_args()

    expected = list(a.expect)
    host_value = None
    if a.match:
        if not a.host or not (a.same_as_host or a.differ_from_host):
            ap.error("--match needs --same-as-host or --differ-from-host and a host command after --")
        h = subprocess.run(a.host, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        m = re.search(a.match, h.stdout)
        if h.returncode != 0 or not m:
            print(h.stdout)
            print(f"FAIL: host command failed (status {h.returncode}) or printed nothing matching {a.match!r}", file=sys.stderr)
            return 1
        host_value = m.group(1)
        print(f"host: {m.group(0)}")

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
    if host_value is not None:
        m = re.search(a.match, p.stdout)
        if not m:
            print(f"FAIL: firmware printed nothing matching {a.match!r}", file=sys.stderr)
            ok = False
        elif a.same_as_host and m.group(1) != host_value:
            print(f"FAIL: firmware {m.group(1)}, host {host_value}: they must be equal", file=sys.stderr)
            ok = False
        elif a.differ_from_host and m.group(1) == host_value:
            print(f"FAIL: firmware and host both {host_value}: they must differ", file=sys.stderr)
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
