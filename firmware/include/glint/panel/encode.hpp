// glint/panel/encode.hpp — pixels of a glint frame turned into the wire's bytes, a chunk at a time.
//
// Conventions
//   - The bytes a driver makes live in its WireScratch, not on the stack, so no driver call has to wait for
//     the bus: commands with their parameters alternate between two slots, pixel chunks of wire_chunk bytes
//     between two buffers. By bus.hpp's lifetime rule a slot or buffer is free again once a later write()
//     has returned, and every reuse comes after at least one: a DMA bus sends one chunk while the next is
//     filled, and a gathering bus (spidev) sends a whole update in few transfers.
//   - RGB565 on the wire is big-endian. Frames in glint's Rgb565 (native order) are swapped per pixel;
//     frames in Rgb565Be are the wire bytes already and go to the bus row by row, uncopied.
//   - Costs: Rgb565 about 6 instructions per pixel on Cortex-M3 (two loads, two stores, the chunk test);
//     Rgb565Be one bus write per row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <type_traits>

#include "glint/panel/bus.hpp"
#include "glint/panel/window.hpp"
#include "glint/pixel_format.hpp"

namespace glint::panel::detail {

// A driver's own transient bytes (see the conventions): 148 bytes, in the driver object.
struct WireScratch {
    std::uint8_t commands[2][8];
    std::uint8_t chunks[2][wire_chunk];
    std::uint8_t next_command = 0, next_chunk = 0;
};

// A command with up to seven parameters, D/C high for them (params_as_data) or low.
template <typename Bus>
constexpr void command(Bus& bus, WireScratch& scratch, std::uint8_t cmd, std::initializer_list<std::uint8_t> params, bool params_as_data) {
    std::uint8_t* slot = scratch.commands[scratch.next_command];
    scratch.next_command ^= 1;
    slot[0] = cmd;
    std::size_t n = 0;
    for (std::uint8_t p : params) slot[1 + n++] = p;
    bus.write(Dc::command, slot, 1);
    if (n > 0) bus.write(params_as_data ? Dc::data : Dc::command, slot + 1, n);
}

template <typename Bus>
class ChunkWriter {
public:
    constexpr ChunkWriter(Bus& bus, WireScratch& scratch) : bus_(bus), s_(scratch) {}
    constexpr void put(std::uint8_t b) {
        s_.chunks[s_.next_chunk][n_++] = b;
        if (n_ == wire_chunk) flush();
    }
    // Hands over the last partial chunk; nothing waits (the chunk lives in the scratch).
    constexpr void flush() {
        if (n_ == 0) return;
        bus_.write(Dc::data, s_.chunks[s_.next_chunk], n_);
        s_.next_chunk ^= 1;
        n_ = 0;
    }

private:
    Bus& bus_;
    WireScratch& s_;
    std::size_t n_ = 0;
};

// The logical rectangle r of a frame (or band: src row 0 is logical row first_row), row by row, as RGB565
// big-endian.
template <typename Format, typename Bus>
constexpr void stream_rgb565(Bus& bus, WireScratch& scratch, const FrameView<Format>& src, int first_row, const Rect& r) {
    static_assert(std::is_same_v<Format, Rgb565> || std::is_same_v<Format, Rgb565Be>,
                  "an RGB565 panel takes frames in Rgb565 or Rgb565Be");
    if constexpr (std::is_same_v<Format, Rgb565Be>) {
        for (int v = r.y; v < r.y + r.height; ++v)
            bus.write(Dc::data, src.at(r.x, v - first_row), static_cast<std::size_t>(r.width) * 2);
        // No wait: the rows are the caller's (bus.hpp, lifetime).
    } else {
        ChunkWriter<Bus> out(bus, scratch);
        for (int v = r.y; v < r.y + r.height; ++v) {
            const std::uint8_t* p = src.at(r.x, v - first_row);
            for (int u = 0; u < r.width; ++u, p += 2) {
                out.put(p[1]);
                out.put(p[0]);
            }
        }
        out.flush();
    }
}

}  // namespace glint::panel::detail
