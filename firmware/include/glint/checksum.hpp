// glint/checksum.hpp — one number that says whether two frames are the same, byte for byte.
//
// Conventions
//   - FNV-1a, 32 bits (offset basis 2166136261, prime 16777619), over the frame's pixel bytes exactly as the
//     pixel format stores them (Format::bytes per pixel, see pixel_format.hpp), row by row from the top,
//     each row's width·bytes bytes; the padding of a stride wider than the row is not part of the frame.
//   - Firmware prints it (e.g. over semihosting) and `glint-sim render --checksum` prints it for the same
//     scene and frame: equal numbers mean the device drew what the host draws. Not a cryptographic hash:
//     it only has to tell frames apart, and costs one XOR and one multiply per byte.
#pragma once

#include <cstdint>

#include "glint/pixel_format.hpp"

namespace glint {

inline constexpr std::uint32_t fnv1a_basis = 2166136261u;
inline constexpr std::uint32_t fnv1a_prime = 16777619u;

// Continues a checksum over n more bytes (start from fnv1a_basis).
constexpr std::uint32_t fnv1a(const std::uint8_t* bytes, std::uint32_t n, std::uint32_t h = fnv1a_basis) {
    for (std::uint32_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * fnv1a_prime;
    return h;
}

template <typename Format>
constexpr std::uint32_t frame_checksum(const FrameView<Format>& frame) {
    std::uint32_t h = fnv1a_basis;
    const auto row = static_cast<std::uint32_t>(frame.width * Format::bytes);
    for (int y = 0; y < frame.height; ++y) h = fnv1a(frame.at(0, y), row, h);
    return h;
}

}  // namespace glint
