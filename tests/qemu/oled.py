#!/usr/bin/env python3
"""The lm3s6965evb's OLED in QEMU: boot a firmware image headless, take screendumps, compare, write PNGs.

    oled.py check   --elf IMG.elf --sim glint-sim --scene S.toml --frame K [--expect-differ] [--png OUT.png]
    oled.py shot    --elf IMG.elf --png OUT.png
    oled.py animate --elf STEP.elf --frames N [--png OUT.png] [--delay-ms 80] [--sim glint-sim --scene S.toml]

The image announces a finished frame over semihosting: "READY ..." (firmware/apps/oled_turntable.cpp with
GLINT_CAPTURE_FRAME) or "FRAME n" (GLINT_CAPTURE_STEP, which then waits for a character on the semihosting
console, here QEMU's stdin). The harness then sends `screendump` to QEMU's monitor on a unix socket (HMP).
QEMU shows the 128x64 panel magnified 4x, level i as grey 0x11*i: a 512x256 PPM.

check: the dump must equal, pixel for pixel, `glint-sim render SCENE --frame K --raw` (the frame buffer the
firmware drew, one grey4 level per byte) shown the same way; with --expect-differ it must differ (the test
that shows the comparison can fail). Either way the frame must not be blank.
shot: writes the dump as a PNG. animate: N frames as an animated PNG (APNG), one screendump per frame;
with --sim and --scene, frame n must also equal the host's frame n, every one of them.
Every QEMU run has a timeout; QEMU is always killed at the end.
"""
import argparse
import os
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

SCALE = 4
PANEL_W, PANEL_H = 128, 64


class Qemu:
    """qemu-system-arm -M lm3s6965evb, headless, with the monitor on a unix socket."""

    def __init__(self, qemu, elf, workdir, timeout):
        self.sock_path = os.path.join(workdir, "monitor.sock")
        self.deadline = time.monotonic() + timeout
        self.lines = []
        self.cond = threading.Condition()
        cmd = [qemu, "-M", "lm3s6965evb", "-display", "none", "-serial", "null",
               "-monitor", f"unix:{self.sock_path},server,nowait",
               "-chardev", "stdio,id=semihosting,signal=off",
               "-semihosting-config", "enable=on,target=native,chardev=semihosting", "-kernel", elf]
        # Semihosting goes through QEMU's stdio: its text on stdout, SYS_READC from stdin.
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        threading.Thread(target=self._reader, daemon=True).start()
        self.mon = None

    def _reader(self):
        for raw in self.proc.stdout:
            with self.cond:
                self.lines.append(raw.decode(errors="replace").rstrip("\n"))
                self.cond.notify_all()
        with self.cond:
            self.lines.append(None)  # QEMU ended
            self.cond.notify_all()

    def wait_line(self, prefix, start=0):
        """Index of the first output line from `start` on that begins with prefix."""
        with self.cond:
            i = start
            while True:
                while i < len(self.lines):
                    if self.lines[i] is None:
                        raise RuntimeError(f"QEMU ended before printing {prefix!r}: {self.output()}")
                    if self.lines[i].startswith(prefix):
                        return i
                    i += 1
                left = self.deadline - time.monotonic()
                if left <= 0:
                    raise RuntimeError(f"timeout waiting for {prefix!r}; output so far: {self.output()}")
                self.cond.wait(left)

    def output(self):
        return " | ".join(l for l in self.lines if l is not None)

    def monitor(self, command):
        if self.mon is None:
            while True:
                try:
                    self.mon = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                    self.mon.connect(self.sock_path)
                    break
                except OSError:
                    self.mon.close()
                    self.mon = None
                    if time.monotonic() > self.deadline:
                        raise RuntimeError("cannot connect to QEMU's monitor")
                    time.sleep(0.05)
            self._until_prompt()
        self.mon.sendall(command.encode() + b"\n")
        if command != "quit":
            return self._until_prompt()
        return ""

    def _until_prompt(self):
        buf = b""
        self.mon.settimeout(max(0.1, self.deadline - time.monotonic()))
        while not buf.endswith(b"(qemu) "):
            chunk = self.mon.recv(4096)
            if not chunk:
                raise RuntimeError("QEMU's monitor closed")
            buf += chunk
        return buf.decode(errors="replace")

    def screendump(self, path):
        reply = self.monitor(f"screendump {path}")
        if not os.path.exists(path):
            raise RuntimeError(f"screendump wrote nothing: {reply}")
        return read_ppm(path)

    def send_key(self):
        self.proc.stdin.write(b"\n")
        self.proc.stdin.flush()

    def close(self):
        try:
            if self.mon is not None and self.proc.poll() is None:
                self.monitor("quit")
                self.proc.wait(timeout=5)
        except Exception:
            pass
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
            if self.mon is not None:
                self.mon.close()


def read_ppm(path):
    """(width, height, RGB bytes) of a binary PPM (P6, maxval 255)."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval, separated by whitespace (no comments from QEMU)
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    pos += 1
    if fields[0] != b"P6" or fields[3] != b"255":
        raise RuntimeError(f"{path}: not an 8-bit binary PPM")
    w, h = int(fields[1]), int(fields[2])
    rgb = data[pos:pos + 3 * w * h]
    if len(rgb) != 3 * w * h:
        raise RuntimeError(f"{path}: truncated")
    return w, h, rgb


def png_chunk(kind, payload):
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF)


def grey_rows(w, h, rgb):
    # The panel is grey: one channel of each RGB pixel, each row behind PNG filter type 0.
    return b"".join(b"\0" + rgb[3 * w * y:3 * w * (y + 1)][::3] for y in range(h))


def write_png(path, frames, delay_ms=80):
    """frames: [(w, h, rgb)], all the same size; one frame: a PNG, several: an APNG (8-bit grey)."""
    w, h, _ = frames[0]
    out = [b"\x89PNG\r\n\x1a\n", png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))]
    if len(frames) > 1:
        out.append(png_chunk(b"acTL", struct.pack(">II", len(frames), 0)))  # 0: loop for ever
    seq = 0
    for i, (fw, fh, rgb) in enumerate(frames):
        data = zlib.compress(grey_rows(fw, fh, rgb), 9)
        if len(frames) > 1:
            out.append(png_chunk(b"fcTL", struct.pack(">IIIIIHHBB", seq, w, h, 0, 0, delay_ms, 1000, 0, 0)))
            seq += 1
        if i == 0:
            out.append(png_chunk(b"IDAT", data))
        else:
            out.append(png_chunk(b"fdAT", struct.pack(">I", seq) + data))
            seq += 1
    out.append(png_chunk(b"IEND", b""))
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"".join(out))
    os.replace(tmp, path)


def compare(dump, levels):
    """Mismatching pixels of the dump against host levels (0..15, 128x64), and the first few of them."""
    w, h, rgb = dump
    if (w, h) != (PANEL_W * SCALE, PANEL_H * SCALE):
        raise RuntimeError(f"screendump is {w}x{h}, expected {PANEL_W * SCALE}x{PANEL_H * SCALE}")
    bad, first = 0, []
    for y in range(h):
        for x in range(w):
            v = 0x11 * levels[(y // SCALE) * PANEL_W + x // SCALE]
            p = 3 * (y * w + x)
            if rgb[p] != v or rgb[p + 1] != v or rgb[p + 2] != v:
                bad += 1
                if len(first) < 5:
                    first.append(f"({x},{y}) {tuple(rgb[p:p + 3])} != {v}")
    return bad, first


def host_levels(sim, scene, frame, tmp):
    """The host's frame: one grey4 level per byte, 128x64 (glint-sim render --raw)."""
    raw = os.path.join(tmp, f"host{frame}.raw")
    subprocess.run([sim, "render", scene, "--frame", str(frame), "--raw", raw], check=True, timeout=60)
    with open(raw, "rb") as f:
        levels = f.read()
    if len(levels) != PANEL_W * PANEL_H or max(levels) > 15:
        raise RuntimeError(f"host frame: {len(levels)} bytes, max {max(levels)}: not a 128x64 grey4 frame")
    return levels


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["check", "shot", "animate"])
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--sim", help="glint-sim (check)")
    ap.add_argument("--scene", help="scene file (check)")
    ap.add_argument("--frame", type=int, default=0, help="host frame to compare with (check)")
    ap.add_argument("--expect-differ", action="store_true", help="check: the dump must differ from the host frame")
    ap.add_argument("--png", help="write the screendump(s) here")
    ap.add_argument("--frames", type=int, default=36, help="animate: frames to capture")
    ap.add_argument("--delay-ms", type=int, default=80, help="animate: time per frame")
    ap.add_argument("--timeout", type=float, default=30)
    a = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="glint-oled-") as tmp:
        q = Qemu(a.qemu, a.elf, tmp, a.timeout)
        try:
            if a.mode in ("check", "shot"):
                i = q.wait_line("READY")
                print(f"firmware: {q.lines[i]}")
                dumps = [q.screendump(os.path.join(tmp, "dump.ppm"))]
            else:
                dumps, at = [], 0
                for n in range(a.frames):
                    at = q.wait_line("FRAME", at) + 1
                    dumps.append(q.screendump(os.path.join(tmp, f"dump{n}.ppm")))
                    q.send_key()
        finally:
            q.close()
        if a.png:
            write_png(a.png, dumps, a.delay_ms)
            print(f"wrote {a.png} ({len(dumps)} frame{'s' if len(dumps) > 1 else ''}, {dumps[0][0]}x{dumps[0][1]})")
        if a.mode == "shot":
            return 0
        if a.mode == "animate":
            if not (a.sim and a.scene):
                return 0
            failed = 0
            for n, dump in enumerate(dumps):
                bad, first = compare(dump, host_levels(a.sim, a.scene, n, tmp))
                failed += 1 if bad else 0
                if bad:
                    print(f"frame {n}: {bad} pixels differ, e.g. {'; '.join(first)}")
            print(f"{len(dumps) - failed} of {len(dumps)} frames equal glint-sim's, pixel for pixel")
            return 0 if failed == 0 else 1

        levels = host_levels(a.sim, a.scene, a.frame, tmp)
        lit = sum(1 for v in levels if v != levels[0])
        dark = sum(1 for v in dumps[0][2] if v != dumps[0][2][0])
        if lit == 0 or dark == 0:
            raise RuntimeError("blank frame (host or dump): the comparison would prove nothing")
        bad, first = compare(dumps[0], levels)
        total = dumps[0][0] * dumps[0][1]
        print(f"screendump vs glint-sim frame {a.frame}: {bad} of {total} pixels differ" + (f", e.g. {'; '.join(first)}" if bad else ""))
        if a.expect_differ:
            return 0 if bad > 0 else 1
        return 0 if bad == 0 else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (RuntimeError, subprocess.SubprocessError) as e:
        print(f"FAIL: {e}", file=sys.stderr)
        sys.exit(1)
