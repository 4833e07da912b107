// glint/pixel_format.hpp — from shaded colour (Rgb<u1_15>, linear, [0, 1]) to stored pixels.
//
// Conventions
//   - A pixel format is a type with `bytes` (per pixel), `store(std::uint8_t*, Rgb<u1_15>)` and
//     `load(const std::uint8_t*) -> Rgb<u1_15>` (for tests and tools). Later formats (4-bit grey, 1-bit with
//     dithering, the panels' wire formats) plug in the same way; the renderer is a template over the format.
//   - Channels round to nearest: v8 = round(255·c), v5 = round(31·c), v6 = round(63·c). RGB565 is stored
//     in native byte order in memory (the panel drivers send it big-endian); Rgb565Be stores the wire's
//     big-endian order, for frames and bands sent as they are.
//   - Stepped in the format's own levels (optional; Gouraud uses it): `stepped_channels` (3, or 1 for grey),
//     `stepped_value(k, c)`, channel k of colour c in 1/256 of a level plus half a level (at most 2^16), and
//     `store_stepped(p, acc)` from the rasterizer's accumulators (14 fraction bits below that unit, half a unit
//     added by the rasterizer): a level is acc >> 22, which is round(round(acc / 2^14) / 256) in one shift. The
//     colour is interpolated in level units and rounded once; store() of an interpolated u1_15 colour rounds
//     twice, so the two can differ by a level where a value falls within 2^-9 of a half.
//   - Grey uses Rec. 601 luma weights in 8.8 fixed point: (77 r + 150 g + 29 b) / 256. Grey8 stores
//     round(255·luma); Grey4 stores the level round(15·luma), 0..15, in a byte of its own: the renderer
//     addresses whole bytes, and packing two pixels per byte (as 16-grey panels such as the SSD0323 take
//     them) belongs to the panel's driver, which streams the frame out anyway.
#pragma once

#include <cstdint>
#include <type_traits>

#include "glint/color.hpp"
#include "glint/fixed.hpp"

namespace glint {

namespace detail {
// c's raw value clamped to [0, 1] (u1_15 holds up to 2).
constexpr std::uint32_t unit_raw(u1_15 c) { return c.raw > 32768u ? 32768u : std::uint32_t{c.raw}; }
// round(c · max) for c in u1_15 clamped to [0, 1].
GLINT_INLINE_UNLESS_SIZE constexpr std::uint32_t quantize_channel(u1_15 c, std::uint32_t max) { return (unit_raw(c) * max + 16384u) >> 15; }
constexpr u1_15 expand_channel(std::uint32_t v, std::uint32_t max) {
    return u1_15::from_raw(static_cast<std::uint16_t>((v * 32768u + max / 2) / max));
}
// Half a level in 1/256 of a level: stepped values carry it, so that a level is a plain shift.
inline constexpr std::uint32_t half_level = 128;
// Channel value c (u1_15, at most 1) in 1/256 of the levels 0..max, with half a level added:
// round(256 · max · c) + 128.
constexpr std::uint32_t stepped_channel(u1_15 c, std::uint32_t max) { return ((unit_raw(c) * max + 64u) >> 7) + half_level; }
// A level from a stepped accumulator (see the conventions). The rasterizer keeps interpolated values within
// their corners' range (raster.hpp), so the level never exceeds max: said to the compiler, and checked by the
// sanitizer build (-fsanitize=unreachable).
constexpr std::uint32_t stepped_level(std::uint32_t acc, std::uint32_t max) {
    const std::uint32_t level = acc >> 22;
    if (level > max) __builtin_unreachable();
    return level;
}
}  // namespace detail

struct Rgb888 {
    static constexpr int bytes = 3;
    static constexpr const char* name = "rgb888";
    static constexpr int stepped_channels = 3;
    static constexpr std::uint32_t stepped_value(int k, Rgb<u1_15> c) { return detail::stepped_channel(c[static_cast<std::size_t>(k)], 255); }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[3]) {
        for (std::size_t k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(detail::stepped_level(acc[k], 255));
    }
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) {
        p[0] = static_cast<std::uint8_t>(detail::quantize_channel(c.r, 255));
        p[1] = static_cast<std::uint8_t>(detail::quantize_channel(c.g, 255));
        p[2] = static_cast<std::uint8_t>(detail::quantize_channel(c.b, 255));
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        return {detail::expand_channel(p[0], 255), detail::expand_channel(p[1], 255), detail::expand_channel(p[2], 255)};
    }
};

struct Rgb565 {
    static constexpr int bytes = 2;
    static constexpr int ramp_bits = 10;  // Gouraud's colour ramp (ramp.hpp): 16 entries per 6-bit level
    static constexpr const char* name = "rgb565";
    static constexpr int stepped_channels = 3;
    static constexpr std::uint32_t stepped_value(int k, Rgb<u1_15> c) {
        return detail::stepped_channel(c[static_cast<std::size_t>(k)], k == 1 ? 63 : 31);
    }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[3]) {
        write(p, static_cast<std::uint16_t>((detail::stepped_level(acc[0], 31) << 11) | (detail::stepped_level(acc[1], 63) << 5) |
                                            detail::stepped_level(acc[2], 31)));
    }
    static constexpr std::uint16_t pack(Rgb<u1_15> c) {
        return static_cast<std::uint16_t>((detail::quantize_channel(c.r, 31) << 11) |
                                          (detail::quantize_channel(c.g, 63) << 5) | detail::quantize_channel(c.b, 31));
    }
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) { write(p, pack(c)); }
    static constexpr void write(std::uint8_t* p, std::uint16_t v) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && \
    (defined(__ARM_FEATURE_UNALIGNED) || defined(__x86_64__) || defined(__i386__) || defined(__aarch64__))
        // One halfword store (ARMv7-M, x86) instead of two byte stores; not on ARMv6-M, which has no unaligned
        // access (the copy would become a call to memcpy per pixel).
        if (!std::is_constant_evaluated()) {
            __builtin_memcpy(p, &v, 2);
            return;
        }
#endif
        p[0] = static_cast<std::uint8_t>(v & 0xFF);  // little-endian in memory, whatever the host
        p[1] = static_cast<std::uint8_t>(v >> 8);
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        const std::uint32_t v = p[0] | (std::uint32_t{p[1]} << 8);
        return {detail::expand_channel(v >> 11, 31), detail::expand_channel((v >> 5) & 63, 63), detail::expand_channel(v & 31, 31)};
    }
};

// RGB565 stored as the panels take it: big-endian, high byte first (the MIPI-DCS and SSD1351 wire format).
// A frame or band in this format goes to the bus without a copy (panel/encode.hpp); the byte swap costs one
// REV16 per pixel on Cortex-M.
struct Rgb565Be : Rgb565 {
    static constexpr const char* name = "rgb565be";
    static constexpr void write(std::uint8_t* p, std::uint16_t v) {
        Rgb565::write(p, static_cast<std::uint16_t>((v << 8) | (v >> 8)));
    }
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) { write(p, pack(c)); }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[3]) {
        write(p, static_cast<std::uint16_t>((detail::stepped_level(acc[0], 31) << 11) | (detail::stepped_level(acc[1], 63) << 5) |
                                            detail::stepped_level(acc[2], 31)));
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        const std::uint8_t swapped[2] = {p[1], p[0]};
        return Rgb565::load(swapped);
    }
};

struct Grey8 {
    static constexpr int bytes = 1;
    static constexpr const char* name = "grey8";
    // 256 · luma in u1_15 raw units: the Rec. 601 weights of the clamped channels.
    static constexpr std::uint32_t weighted(Rgb<u1_15> c) {
        return 77u * detail::unit_raw(c.r) + 150u * detail::unit_raw(c.g) + 29u * detail::unit_raw(c.b);
    }
    static constexpr u1_15 luma(Rgb<u1_15> c) {
        return u1_15::from_raw(static_cast<std::uint16_t>((weighted(c) + 128u) >> 8));
    }
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) {
        p[0] = static_cast<std::uint8_t>(detail::quantize_channel(luma(c), 255));
    }
    // Luma is linear in the colour: it is interpolated itself, in 1/256 of a level of 0..max (plus half a level).
    static constexpr std::uint32_t stepped_luma(Rgb<u1_15> c, std::uint32_t max) {
        return ((weighted(c) * max + 16384u) >> 15) + detail::half_level;  // < 2^16
    }
    static constexpr int stepped_channels = 1;
    static constexpr std::uint32_t stepped_value(int, Rgb<u1_15> c) { return stepped_luma(c, 255); }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[1]) {
        p[0] = static_cast<std::uint8_t>(detail::stepped_level(acc[0], 255));
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        const u1_15 g = detail::expand_channel(p[0], 255);
        return {g, g, g};
    }
};

struct Grey4 {
    static constexpr int bytes = 1;
    static constexpr int ramp_bits = 8;  // Gouraud's colour ramp (ramp.hpp): 16 entries per level
    static constexpr const char* name = "grey4";
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) {
        p[0] = static_cast<std::uint8_t>(detail::quantize_channel(Grey8::luma(c), 15));
    }
    static constexpr int stepped_channels = 1;
    static constexpr std::uint32_t stepped_value(int, Rgb<u1_15> c) { return Grey8::stepped_luma(c, 15); }
    static constexpr void store_stepped(std::uint8_t* p, const std::uint32_t (&acc)[1]) {
        p[0] = static_cast<std::uint8_t>(detail::stepped_level(acc[0], 15));
    }
    static constexpr Rgb<u1_15> load(const std::uint8_t* p) {
        const u1_15 g = detail::expand_channel(p[0], 15);
        return {g, g, g};
    }
};

// A caller-owned frame: width x height pixels of Format, rows `stride` bytes apart, top row first.
template <typename Format>
struct FrameView {
    std::uint8_t* pixels = nullptr;
    int width = 0, height = 0;
    int stride = 0;
    constexpr std::uint8_t* at(int x, int y) const { return pixels + y * stride + x * Format::bytes; }
};

}  // namespace glint
