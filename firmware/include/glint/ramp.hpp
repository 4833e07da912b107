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
//   - Highlight floors (Phong with a specular term, highlight_floors()): per entry, the least R·V whose
//     highlight changes what the model stores anywhere in the entry's range of N·L, as the bound that
//     DirectionalPhong::may_show() takes. A pixel below its entry's floor is read from the ramp, and stores
//     exactly what the model with its highlight would: on RGB565 a highlight must add up to a level before a
//     channel changes, and most of the power table's window (from x^n = 2^-15) adds less, so fewer pixels
//     take the highlight's root and colour. Built once per object, light set and shininess: two binary
//     searches per entry (at compile time for a baked scene). 4 bytes per entry.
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

// The N·L values (27 fraction bits, as Phong's runs form them: at most 1) that Phong's runs read as entry e
// of a ramp: N·L + 2^11 >> (27 - ramp_bits) is e (PhongSpans::entry, render.hpp; test_features checks the two
// agree at every boundary).
template <typename Format>
constexpr void phong_entry_range(int e, std::uint32_t& lo, std::uint32_t& hi) {
    constexpr int shift = 27 - ramp_bits<Format>;
    const auto u = static_cast<std::uint32_t>(e);
    lo = e == 0 ? 0 : (u << shift) - (1u << 11);
    hi = e == ramp_entries<Format> - 1 ? 1u << 27 : ((u + 1) << shift) - (1u << 11) - 1;
}

// Phong's highlight floors (see the conventions): per ramp entry e, the bound `below` that
// DirectionalPhong::may_show() compares with, for the least R·V whose highlight changes what the model
// stores (run_colour, then Format::store) anywhere in the entry's range of N·L, never below the model's own
// bound (the power table's window). Where the model stores one colour over the whole range, and it is the
// entry's, a highlight below the floor stores that colour too (the model's colour grows with N·L and with
// x^n, channel by channel, and so does every format's store): the pixels are those the model gives without
// floors, bit for bit. An entry whose range the model stores in more than one colour, or in another than
// the entry's, keeps the model's bound.
template <typename Format>
struct HighlightFloors {
    std::uint32_t below[static_cast<std::size_t>(ramp_entries<Format>)] = {};
};

// m must have a highlight (Material::has_specular: ks not 0 and a shininess table).
template <typename Format, int MaxLights>
constexpr HighlightFloors<Format> highlight_floors(const Material& m, const LightSet<MaxLights>& lights, const ColourRamp<Format>& ramp) {
    HighlightFloors<Format> f{};
    using Model = detail::DirectionalPhong<MaxLights>;
    const Model model(m, lights, typename Model::KnownHighlight{});
    for (auto& b : f.below) b = model.below;
    if (model.below == 0 || lights.count != 1) return f;
    using Bytes = std::uint8_t[Format::bytes];
    auto stores = [&](std::uint32_t ndl, std::uint32_t x_n, const std::uint8_t* entry) {
        Bytes c{};
        Format::store(c, model.run_colour(ndl, x_n));
        for (int k = 0; k < Format::bytes; ++k)
            if (c[k] != entry[k]) return false;
        return true;
    };
    // x^n (21 fraction bits) at R·V = rv (26 fraction bits), as run_power forms it.
    auto power = [&](std::uint32_t rv) {
        constexpr std::uint32_t one = std::uint32_t{1} << 26;
        const auto x = static_cast<std::int32_t>(rv >= one ? one << 4 : rv << 4);
        return static_cast<std::uint32_t>((*model.shininess)(q2_30::from_raw(x)).raw) << 6;
    };
    // The bound for R·V = r (26 fraction bits), as the model's constructor forms it from r0.
    auto bound = [](std::uint64_t r) { return static_cast<std::uint32_t>((r * r - ((r * r) >> 12)) >> 28); };
    const std::uint32_t never = bound((std::uint64_t{1} << 26) + (std::uint64_t{1} << 16));  // past any pixel's R·V
    for (int e = 0; e < ramp_entries<Format>; ++e) {
        const std::uint8_t* entry = ramp.bytes + static_cast<std::size_t>(e) * Format::bytes;
        std::uint32_t lo = 0, hi = 0;
        phong_entry_range<Format>(e, lo, hi);
        if (!stores(lo, 0, entry) || !stores(hi, 0, entry)) continue;
        // The least x^n that changes the entry at the range's top (the first to change).
        std::uint32_t x_lo = 0, x_hi = std::uint32_t{1} << 21;
        if (stores(hi, x_hi, entry)) {
            f.below[e] = never;
            continue;
        }
        while (x_hi - x_lo > 1) {  // stores(hi, x_lo), not stores(hi, x_hi)
            const std::uint32_t mid = x_lo + (x_hi - x_lo) / 2;
            (stores(hi, mid, entry) ? x_lo : x_hi) = mid;
        }
        // The least R·V whose x^n reaches it (power(2^26) = 2^21, x_hi at most that).
        std::uint32_t r_lo = 0, r_hi = std::uint32_t{1} << 26;
        while (r_hi - r_lo > 1) {  // power(r_hi) >= x_hi, power(r_lo) < x_hi
            const std::uint32_t mid = r_lo + (r_hi - r_lo) / 2;
            (power(mid) >= x_hi ? r_hi : r_lo) = mid;
        }
        const std::uint32_t b = bound(r_hi);
        f.below[e] = b > model.below ? b : model.below;
    }
    return f;
}

}  // namespace glint
