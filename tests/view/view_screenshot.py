#!/usr/bin/env python3
"""glint-sim view under Xvfb: the live window must show exactly what the emulated panel's glass shows.

    view_screenshot.py screenshot --sim glint-sim --scene S.toml --frame K --panel NAME:SCALE [--panel ...]
                                  [--xvfb Xvfb] [--xwd xwd] [--workdir DIR] [--timeout 60]
    view_screenshot.py errors     --sim glint-sim --scene S.toml

screenshot: starts `Xvfb -displayfd` (it picks a free display and says which when it is ready) with a white
root window, then for each panel runs `glint-sim view SCENE --panel NAME --scale SCALE --pause-at K`, waits for
"SHOWING frame K", takes `xwd -root`, and finds the expected picture on the screen: the glass PNG of
`glint-sim render SCENE --panel NAME --frame K`, each panel pixel a SCALE x SCALE block. It must be there
exactly once, pixel for pixel, with the white root all around it (the window is the picture, no border), and
frames K-1 and K+1 must look different (so the frame shown is K, not a neighbour). Then SIGTERM: the view must
quit cleanly (exit 0). On a mismatch the screenshot and the expected picture are written as PNGs to DIR.
errors: unknown panel, bad rotation, bad scene file, unreachable display: exit code 2 and a clear message.
Every wait has a timeout; Xvfb and the view are always killed at the end. The view runs with SDL_VIDEODRIVER=x11
and, for sanitizer builds, LSAN_OPTIONS=suppressions=lsan.supp (SDL's D-Bus connection outlives SDL_Quit).
"""
import argparse
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

WHITE = b"\xff\xff\xff"


# --- images: (width, height, RGB bytes, 3 per pixel, row-major) ------------------------------------------------

def read_png(path):
    """8-bit greyscale, RGB or RGBA PNG, not interlaced (what glint-sim writes), as RGB."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise RuntimeError(f"{path}: not a PNG")
    pos, idat, ihdr = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    w, h, depth, colour, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        raise RuntimeError(f"{path}: unsupported PNG (bit depth {depth}, colour type {colour}, interlace {interlace})")
    raw = zlib.decompress(b"".join(idat))
    stride = w * channels
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if ftype == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 0xFF
        elif ftype == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 0xFF
        elif ftype == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 0xFF
        elif ftype == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = prev[i]
                c = prev[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pred) & 0xFF
        elif ftype != 0:
            raise RuntimeError(f"{path}: bad filter type {ftype} in row {y}")
        out[y * stride:(y + 1) * stride] = line
        prev = line
    if channels == 3:
        return w, h, bytes(out)
    rgb = bytearray(w * h * 3)
    for c in range(3):
        rgb[c::3] = out[0::channels] if channels == 1 else out[c::4]
    return w, h, bytes(rgb)


def write_png(path, w, h, rgb):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + rgb[y * w * 3:(y + 1) * w * 3] for y in range(h))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def read_xwd(path):
    """An XWD screen dump (ZPixmap, TrueColor or DirectColor, 24 or 32 bits per pixel) as RGB."""
    with open(path, "rb") as f:
        data = f.read()
    fields = struct.unpack(">25I", data[:100])
    (header_size, version, pixmap_format, depth, w, h, _xoffset, byte_order, _unit, _bit_order, _pad, bpp,
     bytes_per_line, visual_class, red_mask, green_mask, blue_mask, _bits_per_rgb, _cmap_entries, ncolors) = fields[:20]
    if version != 7 or pixmap_format != 2 or visual_class not in (4, 5) or bpp not in (24, 32):
        raise RuntimeError(f"{path}: unsupported XWD (version {version}, format {pixmap_format}, class {visual_class}, "
                           f"{bpp} bits per pixel, depth {depth})")
    pixels = data[header_size + 12 * ncolors:]
    if len(pixels) < bytes_per_line * h:
        raise RuntimeError(f"{path}: truncated ({len(pixels)} bytes of pixels, {bytes_per_line * h} expected)")
    step = bpp // 8
    # Byte positions of the channels within a pixel, when each mask is one whole byte (the usual 0xFF0000 ...).
    def byte_of(mask):
        for i in range(step):
            shift = 8 * i if byte_order == 0 else 8 * (step - 1 - i)
            if mask == 0xFF << shift:
                return i
        return None
    where = [byte_of(m) for m in (red_mask, green_mask, blue_mask)]
    rgb = bytearray(w * h * 3)
    for y in range(h):
        row = pixels[y * bytes_per_line:y * bytes_per_line + w * step]
        out = memoryview(rgb)[y * w * 3:(y + 1) * w * 3]
        if None not in where:
            for c in range(3):
                out[c::3] = row[where[c]::step]
            continue
        order = "little" if byte_order == 0 else "big"
        for x in range(w):
            v = int.from_bytes(row[x * step:(x + 1) * step], order)
            for c, m in enumerate((red_mask, green_mask, blue_mask)):
                shift = (m & -m).bit_length() - 1
                out[3 * x + c] = ((v & m) >> shift) * 255 // (m >> shift)
    return w, h, bytes(rgb)


def scaled(w, h, rgb, s):
    """Each pixel an s x s block."""
    rows = []
    for y in range(h):
        line = rgb[y * w * 3:(y + 1) * w * 3]
        big = b"".join(line[3 * x:3 * x + 3] * s for x in range(w))
        rows.extend([big] * s)
    return w * s, h * s, b"".join(rows)


def find_image(screen, image, limit=4):
    """Top-left corners where `image` appears pixel for pixel on `screen` (at most `limit`)."""
    sw, sh, srgb = screen
    iw, ih, irgb = image
    rows = [irgb[y * iw * 3:(y + 1) * iw * 3] for y in range(ih)]
    # Search for the most varied row: a row of background would match almost anywhere.
    key = max(range(ih), key=lambda y: len({rows[y][i:i + 3] for i in range(0, len(rows[y]), 3)}))
    found = []
    for y in range(key, sh - (ih - key) + 1):
        line = srgb[y * sw * 3:(y + 1) * sw * 3]
        pos = line.find(rows[key])
        while pos >= 0:
            if pos % 3 == 0:
                x, y0 = pos // 3, y - key
                if all(srgb[((y0 + r) * sw + x) * 3:((y0 + r) * sw + x + iw) * 3] == rows[r] for r in range(ih)):
                    found.append((x, y0))
                    if len(found) >= limit:
                        return found
            pos = line.find(rows[key], pos + 1)
    return found


def differences(screen, image, x0, y0, scale):
    """Panel pixels whose block at (x0, y0) on screen differs from the image's: [(px, py, screen, expected)]."""
    sw, sh, srgb = screen
    iw, ih, irgb = image
    out = {}
    for y in range(ih):
        for x in range(iw):
            sx, sy = x0 + x, y0 + y
            want = irgb[(y * iw + x) * 3:(y * iw + x) * 3 + 3]
            got = srgb[(sy * sw + sx) * 3:(sy * sw + sx) * 3 + 3] if 0 <= sx < sw and 0 <= sy < sh else b""
            if got != want:
                out.setdefault((x // scale, y // scale), (x // scale, y // scale, got.hex(), want.hex()))
    return list(out.values())


def ring_not_white(screen, x0, y0, w, h):
    """Screen pixels just outside the rectangle that are not the white root window."""
    sw, sh, srgb = screen
    bad = []
    for x in range(x0 - 1, x0 + w + 1):
        for y in (y0 - 1, y0 + h):
            if 0 <= x < sw and 0 <= y < sh and srgb[(y * sw + x) * 3:(y * sw + x) * 3 + 3] != WHITE:
                bad.append((x, y))
    for y in range(y0, y0 + h):
        for x in (x0 - 1, x0 + w):
            if 0 <= x < sw and 0 <= y < sh and srgb[(y * sw + x) * 3:(y * sw + x) * 3 + 3] != WHITE:
                bad.append((x, y))
    return bad


# --- processes ----------------------------------------------------------------------------------------------

class Proc:
    """A child process whose stdout lines are collected by a thread; wait_line() has a deadline."""

    def __init__(self, cmd, env=None, **kw):
        self.cmd = cmd
        self.lines = []
        self.cond = threading.Condition()
        self.proc = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, **kw)
        threading.Thread(target=self._reader, daemon=True).start()

    def _reader(self):
        for raw in self.proc.stdout:
            with self.cond:
                self.lines.append(raw.decode(errors="replace").rstrip("\n"))
                self.cond.notify_all()
        with self.cond:
            self.lines.append(None)
            self.cond.notify_all()

    def wait_line(self, text, timeout):
        deadline = time.monotonic() + timeout
        with self.cond:
            i = 0
            while True:
                while i < len(self.lines):
                    if self.lines[i] is None:
                        raise RuntimeError(f"{os.path.basename(self.cmd[0])} ended (status {self.proc.wait()}) before printing "
                                           f"{text!r}; output: {self.output()}")
                    if self.lines[i] == text:
                        return
                    i += 1
                left = deadline - time.monotonic()
                if left <= 0:
                    raise RuntimeError(f"timeout ({timeout} s) waiting for {text!r}; output so far: {self.output()}")
                self.cond.wait(left)

    def output(self):
        with self.cond:
            return " | ".join(l for l in self.lines if l is not None)

    def stop(self, timeout=10):
        """SIGTERM, then SIGKILL after `timeout` s; the exit status (None when it had to be killed)."""
        if self.proc.poll() is not None:
            return self.proc.returncode
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None


def start_xvfb(xvfb, timeout):
    """Xvfb on a display it picks itself (-displayfd); (process, ':N') once it accepts connections."""
    r, w = os.pipe()
    try:
        proc = subprocess.Popen([xvfb, "-displayfd", str(w), "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-wr", "-nocursor"],
                                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, pass_fds=(w,))
    finally:
        os.close(w)
    got = b""
    deadline = time.monotonic() + timeout
    try:
        os.set_blocking(r, False)
        while not got.endswith(b"\n"):
            if proc.poll() is not None:
                raise RuntimeError(f"Xvfb ended (status {proc.returncode}): {proc.stderr.read().decode(errors='replace')}")
            if time.monotonic() > deadline:
                raise RuntimeError(f"Xvfb did not report a display within {timeout} s")
            try:
                chunk = os.read(r, 64)
                if not chunk:
                    time.sleep(0.05)
                got += chunk
            except BlockingIOError:
                time.sleep(0.05)
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    finally:
        os.close(r)
    return proc, ":" + got.decode().strip()


def view_env(**extra):
    """The view's environment: X11 only, and (in sanitizer builds) SDL's own leaks suppressed (lsan.supp)."""
    env = dict(os.environ, SDL_VIDEODRIVER="x11", **extra)
    env.pop("WAYLAND_DISPLAY", None)
    supp = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lsan.supp")
    env["LSAN_OPTIONS"] = ":".join(o for o in (env.get("LSAN_OPTIONS"), f"suppressions={supp}") if o)
    return env


def run(cmd, timeout, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout, **kw)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: status {p.returncode}: {p.stdout}")
    return p.stdout


# --- the checks ---------------------------------------------------------------------------------------------

def check_panel(a, display, name, scale, work):
    """One panel: the view's window against the glass picture of frame K. Returns a list of failures."""
    expected = {}
    for k in (a.frame - 1, a.frame, a.frame + 1):
        png = os.path.join(work, f"{name}_frame{k}.png")
        run([a.sim, "render", a.scene, "--panel", name, "--frame", str(k), "-o", png], a.timeout)
        expected[k] = read_png(png)
    w, h, _ = expected[a.frame]
    for k in (a.frame - 1, a.frame + 1):
        if expected[k][2] == expected[a.frame][2]:
            return [f"{name}: frames {k} and {a.frame} look the same: the scene cannot tell which frame is shown"]
    want = scaled(*expected[a.frame], scale)

    env = view_env(DISPLAY=display)
    view = Proc([a.sim, "view", a.scene, "--panel", name, "--scale", str(scale), "--pause-at", str(a.frame)], env=env)
    failures = []
    try:
        view.wait_line(f"SHOWING frame {a.frame}", a.timeout)
        shot = os.path.join(work, f"{name}_screen.xwd")
        for attempt in range(4):  # the picture is on the X server once SHOWING is printed; a retry is reported
            with open(shot, "wb") as f:
                subprocess.run([a.xwd, "-root", "-silent", "-display", display], stdout=f, check=True, timeout=a.timeout)
            screen = read_xwd(shot)
            where = find_image(screen, want)
            if len(where) == 1 or attempt == 3:
                break
            time.sleep(0.5)
        if attempt > 0 and len(where) == 1:
            print(f"{name}: note: the picture took {attempt} retries to appear")
        if len(where) == 1:
            x0, y0 = where[0]
            for k in (a.frame - 1, a.frame + 1):
                if find_image(screen, scaled(*expected[k], scale)):
                    failures.append(f"{name}: frame {k} is on the screen too")
            bad = ring_not_white(screen, x0, y0, want[0], want[1])
            if bad:
                failures.append(f"{name}: the window is larger than the picture ({len(bad)} non-root pixels around it, "
                                f"e.g. {bad[:3]})")
            if not failures:
                print(f"{name}: frame {a.frame} at scale {scale}: the window at ({x0}, {y0}), {want[0]}x{want[1]}, equals "
                      f"the glass pixel for pixel ({w}x{h} panel pixels)")
        else:
            if len(where) > 1:
                failures.append(f"{name}: the picture appears {len(where)} times on the screen, at {where}")
            else:
                # Where the window is, for the message: xwininfo when installed (x11-utils), else the screen's centre.
                x0, y0 = (screen[0] - want[0]) // 2, (screen[1] - want[1]) // 2
                if shutil.which("xwininfo"):
                    info = subprocess.run(["xwininfo", "-root", "-tree", "-display", display], stdout=subprocess.PIPE, text=True,
                                          timeout=a.timeout).stdout
                    for line in info.splitlines():
                        if f'"{name}' in line and "+" in line:
                            geo = line.split()[-2] if line.split()[-1].startswith("+") else line.split()[-1]
                            x0, y0 = (int(v) for v in geo.split("+")[1:3])
                diffs = differences(screen, want, x0, y0, scale)
                failures.append(f"{name}: frame {a.frame} is not on the screen; at the window's place ({x0}, {y0}) "
                                f"{len(diffs)} of {w * h} panel pixels differ, e.g. (panel x, y, screen, expected) {diffs[:5]}")
            write_png(os.path.join(a.workdir, f"{name}_screen.png"), *screen)
            write_png(os.path.join(a.workdir, f"{name}_expected.png"), *want)
            failures.append(f"{name}: wrote {name}_screen.png and {name}_expected.png to {a.workdir}")
        if view.output().count(f"SHOWING frame {a.frame}") != 1:
            failures.append(f"{name}: 'SHOWING frame {a.frame}' printed more than once: {view.output()}")
    finally:
        status = view.stop()
    if status != 0:
        failures.append(f"{name}: the view did not quit cleanly on SIGTERM (status {status}); output: {view.output()}")
    return failures


def screenshot(a):
    panels = []
    for p in a.panel:
        name, _, s = p.partition(":")
        panels.append((name, int(s or "1")))
    os.makedirs(a.workdir, exist_ok=True)
    failures = []
    with tempfile.TemporaryDirectory() as work:
        xvfb, display = start_xvfb(a.xvfb, a.timeout)
        try:
            print(f"Xvfb on {display}")
            for name, scale in panels:
                failures += check_panel(a, display, name, scale, work)
        finally:
            xvfb.terminate()
            try:
                xvfb.wait(timeout=10)
            except subprocess.TimeoutExpired:
                xvfb.kill()
                xvfb.wait()
    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    return 1 if failures else 0


def errors(a):
    """Usage errors: exit code 2 and a message, without a window."""
    failures = []
    bad_scene = os.path.join(tempfile.gettempdir(), f"glint_view_missing_{os.getpid()}.toml")
    env = view_env(DISPLAY=":9999")  # a display nobody serves
    cases = [
        ("unknown panel", [a.scene, "--panel", "no_such_panel"], ["no_such_panel", "st7789_240x240", "ssd1306_128x64"]),
        ("bad rotation", [a.scene, "--panel", "st7789_240x240", "--rotation", "45"], ["rotation", "45"]),
        ("bad dither", [a.scene, "--panel", "ssd1306_128x64", "--dither", "noise"], ["dither", "noise"]),
        ("bad scene", [bad_scene, "--panel", "st7789_240x240"], [os.path.basename(bad_scene)]),
        ("no display", [a.scene, "--panel", "st7789_240x240"], ["DISPLAY=:9999"]),
    ]
    for what, args, needles in cases:
        try:
            p = subprocess.run([a.sim, "view", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                               timeout=a.timeout)
        except subprocess.TimeoutExpired:
            failures.append(f"{what}: no exit within {a.timeout} s")
            continue
        missing = [n for n in needles if n not in p.stderr]
        if p.returncode != 2 or missing:
            failures.append(f"{what}: status {p.returncode} (expected 2), message {p.stderr.strip()!r} lacks {missing}")
        else:
            print(f"{what}: exit 2: {p.stderr.strip()}")
    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="mode", required=True)
    s = sub.add_parser("screenshot")
    s.add_argument("--panel", action="append", required=True, help="NAME:SCALE")
    s.add_argument("--frame", type=int, default=5)
    s.add_argument("--xvfb", default="Xvfb")
    s.add_argument("--xwd", default="xwd")
    s.add_argument("--workdir", default=".")
    e = sub.add_parser("errors")
    for p in (s, e):
        p.add_argument("--sim", required=True)
        p.add_argument("--scene", required=True)
        p.add_argument("--timeout", type=float, default=60)
    a = ap.parse_args()
    if a.mode == "screenshot" and a.frame < 1:
        ap.error("--frame must be at least 1 (frame K-1 is compared too)")
    return screenshot(a) if a.mode == "screenshot" else errors(a)


if __name__ == "__main__":
    sys.exit(main())
