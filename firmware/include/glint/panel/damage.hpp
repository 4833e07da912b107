// glint/panel/damage.hpp — partial updates: send only what changed since the last frame.
//
// Conventions
//   - The previous frame and the new one, both whole frames of the panel's logical size in the same format
//     (a host keeps both; an MCU with one full frame buffer needs a second for this).
//   - The frame is cut into groups of align_y rows and units of align_x columns (the wire's units: a page of 8
//     rows on an SSD1306, a byte of 2 columns on an SSD0323). A unit is dirty when any of its bytes changed.
//   - Dirty units of a group form spans; two spans of a group merge when the gap's bytes cost less than a
//     new window (Driver::window_bytes). A span then extends the rectangle above it when the pixels that adds
//     cost less than opening a window of its own; otherwise it opens one. Rectangles never overlap, so each
//     changed pixel is sent once, and the panel ends up showing the new frame exactly as after a full update.
//   - `window_overhead`: what a window costs the transport beyond its bytes, in bytes of wire time (a bus that
//     toggles D/C with a system call per command pays that on each of the window's commands); added to
//     Driver::window_bytes in every merge decision, it trades bytes for fewer, larger rectangles. 0: bytes only.
//   - At most max_spans spans per group and max_rects open rectangles: beyond that spans are merged over
//     their smallest gaps (more bytes, never a wrong picture).
//   - Costs: one comparison per byte of the frame; the bytes sent are returned with those of a full update.
#pragma once

#include <cstdint>

#include "glint/panel/panels.hpp"
#include "glint/panel/window.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel {

struct UpdateStats {
    std::uint32_t rects = 0;
    std::uint32_t bytes = 0;       // commands and pixels this update sent
    std::uint32_t full_bytes = 0;  // what a full update costs
    constexpr std::uint32_t saved() const { return full_bytes - bytes; }
};

namespace detail {
inline constexpr int max_spans = 16;

struct Span {
    int x0, x1;
};

// Wire bytes of a w x h rectangle plus its window.
template <typename Driver>
constexpr std::uint32_t rect_cost(int w, int h) {  // the bytes sent
    return static_cast<std::uint32_t>(Driver::window_bytes) + wire_bytes(Driver::wire, w, h);
}
}  // namespace detail

template <typename Driver, typename Bus, typename Format>
constexpr UpdateStats update(const Driver& driver, Bus& bus, const FrameView<Format>& previous, const FrameView<Format>& frame,
                             std::uint32_t window_overhead = 0) {
    using detail::Span;
    constexpr int bytes = Format::bytes;
    const std::uint32_t window = static_cast<std::uint32_t>(Driver::window_bytes) + window_overhead;
    const int ux = driver.align_x(), uy = driver.align_y();
    const int w = driver.width(), h = driver.height();
    UpdateStats stats;
    stats.full_bytes = detail::rect_cost<Driver>(w, h);

    Rect open[detail::max_spans] = {};  // rectangles reaching down to the group above
    int n_open = 0;
    const auto emit = [&](const Rect& r) {
        driver.write(bus, frame, 0, r);
        ++stats.rects;
        stats.bytes += detail::rect_cost<Driver>(r.width, r.height);
    };

    for (int y = 0; y < h; y += uy) {
        // Dirty spans of this group.
        Span spans[detail::max_spans];
        int n = 0;
        for (int x = 0; x < w; x += ux) {
            bool dirty = false;
            for (int yy = y; yy < y + uy && !dirty; ++yy) {
                const std::uint8_t* a = previous.at(x, yy);
                const std::uint8_t* b = frame.at(x, yy);
                for (int i = 0; i < ux * bytes; ++i) dirty |= a[i] != b[i];
            }
            if (!dirty) continue;
            if (n > 0 && spans[n - 1].x1 >= x) {
                spans[n - 1].x1 = x + ux;
                continue;
            }
            // A new span, unless bridging the gap is cheaper than a window.
            if (n > 0 && wire_bytes(Driver::wire, x - spans[n - 1].x1, uy) < window) {
                spans[n - 1].x1 = x + ux;
                continue;
            }
            if (n == detail::max_spans) {  // full: merge the pair with the smallest gap
                int best = 0;
                for (int i = 1; i + 1 < n; ++i)
                    if (spans[i + 1].x0 - spans[i].x1 < spans[best + 1].x0 - spans[best].x1) best = i;
                spans[best].x1 = spans[best + 1].x1;
                for (int i = best + 1; i + 1 < n; ++i) spans[i] = spans[i + 1];
                --n;
            }
            spans[n++] = {x, x + ux};
        }

        // Extend an open rectangle with each span, or open a new one; close the rest.
        Rect next[detail::max_spans] = {};
        int n_next = 0;
        bool taken[detail::max_spans] = {};
        for (int s = 0; s < n; ++s) {
            const Span sp = spans[s];
            int best = -1;
            std::uint32_t best_extra = 0;
            for (int i = 0; i < n_open; ++i) {
                const Rect& r = open[i];
                if (taken[i] || sp.x1 <= r.x || sp.x0 >= r.x + r.width) continue;  // must overlap
                const int x0 = sp.x0 < r.x ? sp.x0 : r.x;
                const int x1 = sp.x1 > r.x + r.width ? sp.x1 : r.x + r.width;
                const std::uint32_t merged = wire_bytes(Driver::wire, x1 - x0, r.height + uy);
                const std::uint32_t apart = wire_bytes(Driver::wire, r.width, r.height) + wire_bytes(Driver::wire, sp.x1 - sp.x0, uy);
                const std::uint32_t extra = merged - apart;
                if (extra < window && (best < 0 || extra < best_extra)) {
                    best = i;
                    best_extra = extra;
                }
            }
            // Widening a rectangle may make it overlap a neighbour's span: then it is not extended.
            if (best >= 0) {
                const Rect& r = open[best];
                const int x0 = sp.x0 < r.x ? sp.x0 : r.x;
                const int x1 = sp.x1 > r.x + r.width ? sp.x1 : r.x + r.width;
                for (int t = 0; t < n; ++t)
                    if (t != s && spans[t].x1 > x0 && spans[t].x0 < x1) best = -1;
                for (int i = 0; i < n_open && best >= 0; ++i)
                    if (i != best && open[i].x < x1 && open[i].x + open[i].width > x0) best = -1;
            }
            if (best >= 0) {
                Rect r = open[best];
                taken[best] = true;
                const int x0 = sp.x0 < r.x ? sp.x0 : r.x;
                const int x1 = sp.x1 > r.x + r.width ? sp.x1 : r.x + r.width;
                next[n_next++] = {x0, r.y, x1 - x0, r.height + uy};
            } else {
                next[n_next++] = {sp.x0, y, sp.x1 - sp.x0, uy};
            }
        }
        for (int i = 0; i < n_open; ++i)
            if (!taken[i]) emit(open[i]);
        for (int i = 0; i < n_next; ++i) open[i] = next[i];
        n_open = n_next;
    }
    for (int i = 0; i < n_open; ++i) emit(open[i]);
    return stats;
}

}  // namespace glint::panel
