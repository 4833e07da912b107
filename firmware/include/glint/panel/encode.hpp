// glint/panel/encode.hpp — pixels of a glint frame turned into the wire's bytes, a chunk at a time.
//
// Conventions
//   - Chunks of wire_chunk bytes (bus.hpp) alternate between two stack buffers, so a DMA bus sends one
//     while the next is filled; finish() hands over the last one and waits (they live on the stack).
//   - RGB565 on the wire is big-endian. Frames in glint's Rgb565 (native order) are swapped per pixel;
//     frames in Rgb565Be are the wire bytes already and go to the bus row by row, uncopied.
//   - Costs: Rgb565 about 6 instructions per pixel on Cortex-M3 (two loads, two stores, the chunk test);
//     Rgb565Be one bus write per row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "glint/panel/bus.hpp"
#include "glint/panel/window.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel::detail {

template <typename Bus>
class ChunkWriter {
public:
    constexpr explicit ChunkWriter(Bus& bus) : bus_(bus) {}
    constexpr void put(std::uint8_t b) {
        buf_[which_][n_++] = b;
        if (n_ == wire_chunk) flush();
    }
    constexpr void flush() {
        if (n_ == 0) return;
        bus_.write(Dc::data, buf_[which_], n_);
        which_ ^= 1;
        n_ = 0;
    }
    constexpr void finish() {
        flush();
        bus_.wait();
    }

private:
    Bus& bus_;
    std::uint8_t buf_[2][wire_chunk];  // not cleared: every byte sent was written first
    int which_ = 0;
    std::size_t n_ = 0;
};

// The logical rectangle r of a frame (or band: src row 0 is logical row first_row), row by row, as RGB565
// big-endian.
template <typename Format, typename Bus>
constexpr void stream_rgb565(Bus& bus, const FrameView<Format>& src, int first_row, const Rect& r) {
    static_assert(std::is_same_v<Format, Rgb565> || std::is_same_v<Format, Rgb565Be>,
                  "an RGB565 panel takes frames in Rgb565 or Rgb565Be");
    if constexpr (std::is_same_v<Format, Rgb565Be>) {
        for (int v = r.y; v < r.y + r.height; ++v)
            bus.write(Dc::data, src.at(r.x, v - first_row), static_cast<std::size_t>(r.width) * 2);
        // No wait: the rows are the caller's (bus.hpp, lifetime).
    } else {
        ChunkWriter<Bus> out(bus);
        for (int v = r.y; v < r.y + r.height; ++v) {
            const std::uint8_t* p = src.at(r.x, v - first_row);
            for (int u = 0; u < r.width; ++u, p += 2) {
                out.put(p[1]);
                out.put(p[0]);
            }
        }
        out.finish();
    }
}

}  // namespace glint::panel::detail
