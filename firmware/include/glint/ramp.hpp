// glint/ramp.hpp — Gouraud under one light as one interpolated intensity and a colour ramp; Phong's pixels
// without a highlight under one directional light through the same ramp.
//
// Conventions
//   - Where an object is lit by one light and has no highlight, the model at a vertex is
//     Ia·ka + t·(Ip·kd) with one scalar t = f_att·spot·max(0, N·L) in [0, 1] (illumination.hpp): the colour
//     is an affine function of t, so interpolating t and mapping it to a colour is interpolating the
//     colours, as the lecture's Gouraud does, when no channel saturates (Ia·ka + Ip·kd <= 1 per channel;
//     ramp_applies() says). The rasterizer then steps two planes (depth and t) instead of four, and a pixel
//     is a table read: the ramp holds ramp_entries<Format> pixels in the target's format.
//   - Entry i stands for the values t (u1_15 raw, stepped with half a unit added) whose accumulator >>
//     ramp_shift is i: with entries w = 2^(15 - ramp_bits) raw units wide, t + 1/2 in [w·i, w·i + w), its
//     colour taken at the middle, t = w·i + w/2 - 1/2 (at most 1). Error against interpolating the colours:
//     t within w/2 raw units, so each channel within 2^-(ramp_bits + 1) of its full-light value Ip·kd
//     (RGB565, 10 bits: a 32nd of a 6-bit level; 12 bits: of an 8-bit level); the colour itself is
//     Ia·ka + t·Ip·kd exact (42 fraction bits), rounded once to u1_15.
//   - Phong (phong_ramp_applies: one directional light): a pixel where the highlight adds nothing has the
//     colour Ia·ka + Ip·kd·(N·L), saturated: the entry for t = N·L, read per pixel (not interpolated, so
//     saturating entries are right too), within the same 2^-(ramp_bits + 1) of the colour.
//   - Cost: the ramp is built once per object and light set (ramp_entries evaluations of three products),
//     at compile time for a baked scene; per pixel a shift and a load.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/color.hpp"
#include "glint/fixed.hpp"
#include "glint/illumination.hpp"
#include "glint/material.hpp"
#include "glint/pixel_format.hpp"
#include "glint/raster.hpp"

namespace glint {

// How finely a format's ramp resolves t: 2^ramp_bits entries (plus one for t = 1), Format::ramp_bits where
// the format says (RGB565: 10), else 12; about 16 entries per level of the format's finest channel, so that
// the ramp's steps stay within a thirtieth of a level.
template <typename Format>
constexpr int ramp_bits_of() {
    if constexpr (requires { Format::ramp_bits; }) {
        return Format::ramp_bits;
    } else {
        return 12;
    }
}
template <typename Format>
inline constexpr int ramp_bits = ramp_bits_of<Format>();
template <typename Format>
inline constexpr int ramp_entries = (1 << ramp_bits<Format>) + 1;  // t = 0 .. 1 (32768 raw: the last entry)
template <typename Format>
inline constexpr int ramp_shift = detail::step_bits + 15 - ramp_bits<Format>;  // a stepped t's entry: acc >> ramp_shift

template <typename Format>
struct ColourRamp {
    alignas(4) std::uint8_t bytes[static_cast<std::size_t>(ramp_entries<Format> * Format::bytes)] = {};  // aligned: read by halfwords
};

// Whether material m under `lights` is drawn through a ramp when Gouraud-shaded: one light, no highlight,
// and no channel above 1 at full light (then nothing saturates between the vertices either).
template <int MaxLights>
constexpr bool ramp_applies(const Material& m, const LightSet<MaxLights>& lights) {
    if (lights.count != 1 || m.has_specular()) return false;
    for (std::size_t c = 0; c < 3; ++c) {
        const std::uint64_t full = std::uint64_t{lights.ambient[c].raw} * m.ka[c].raw + std::uint64_t{lights.light[0].intensity[c].raw} * m.kd[c].raw;
        if (full > (std::uint64_t{1} << 26)) return false;  // 26 fraction bits: u5_11 times u1_15
    }
    return true;
}

// Whether material m under `lights` has a ramp when Phong-shaded: one directional light. The ramp is then
// the colour of the pixels without a highlight as a function of t = N·L (each entry saturated where a
// channel passes 1: per pixel a ramp is read, not interpolated).
template <int MaxLights>
constexpr bool phong_ramp_applies(const Material&, const LightSet<MaxLights>& lights) {
    return lights.count == 1 && lights.light[0].type == LightType::directional;
}

// The ramp of material m under `lights`: Ia·ka + t·Ip·kd, saturated (one light: else every entry is the
// ambient colour).
template <typename Format, int MaxLights>
constexpr ColourRamp<Format> colour_ramp(const Material& m, const LightSet<MaxLights>& lights) {
    ColourRamp<Format> r{};
    const bool lit = lights.count == 1;
    std::uint64_t ambient[3], full[3];
    for (std::size_t c = 0; c < 3; ++c) {
        ambient[c] = std::uint64_t{lights.ambient[c].raw} * m.ka[c].raw;
        full[c] = lit ? std::uint64_t{lights.light[0].intensity[c].raw} * m.kd[c].raw : 0;
    }
    for (int i = 0; i < ramp_entries<Format>; ++i) {
        // t at the entry's middle, in 2^-16: 2·(w·i + w/2 - 1/2) for entries w raw units wide, at most 65536.
        constexpr std::uint64_t width2 = std::uint64_t{1} << (16 - ramp_bits<Format>);
        const std::uint64_t t2 = i == ramp_entries<Format> - 1 ? 65536u : width2 * static_cast<std::uint64_t>(i) + width2 / 2 - 1;
        Rgb<u1_15> colour{};
        for (std::size_t c = 0; c < 3; ++c) {
            const std::uint64_t v = (ambient[c] << 16) + full[c] * t2;  // 42 fraction bits, below 2^48
            const std::uint64_t raw = (v + (std::uint64_t{1} << 26)) >> 27;
            colour[c] = u1_15::from_raw(static_cast<std::uint16_t>(raw > 32768u ? 32768u : raw));
        }
        Format::store(r.bytes + static_cast<std::size_t>(i) * Format::bytes, colour);
    }
    return r;
}

}  // namespace glint
