// glint/unit_flags.hpp — which triangles of a mesh keep their normals near unit length, found once instead
// of per triangle and frame.
//
// Conventions
//   - Two bits per triangle, four triangles per byte (triangle t in bits 2(t % 4) and 2(t % 4) + 1 of byte
//     t / 4): bit 0 is DirectionalPhong::near_unit of its corner normals as the mesh holds them (every
//     convex combination within 1/16 of unit length), bit 1 that function's `series` (within 1/40).
//   - render() reads them (RenderObject::unit_flags) for a source triangle drawn whole under a rigid pose,
//     where Phong's runs read the mesh's normals as they are (transform.hpp, object_space); elsewhere it
//     forms them itself. Both give the same bits: the pixels do not depend on whether the flags are given
//     (test_features: UnitFlagsDrawTheSamePixels, and the flags against near_unit per triangle).
//   - Cost: unit_flags_bytes(triangles) bytes (496 for the 1984-triangle benchmark sphere), made by the
//     compiler for a baked scene (baked.hpp) and once per scene by the simulator; each saves near_unit's
//     products per drawn triangle (on Cortex-M3 some 90 instructions).
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/illumination.hpp"
#include "glint/mesh.hpp"

namespace glint {

inline constexpr unsigned unit_near = 1u, unit_series = 2u;  // a triangle's two bits

constexpr std::size_t unit_flags_bytes(std::uint32_t triangles) { return (std::size_t{triangles} + 3) / 4; }

// The two bits of triangle t.
constexpr unsigned unit_flag(const std::uint8_t* flags, std::uint32_t t) { return (static_cast<unsigned>(flags[t >> 2]) >> (2 * (t & 3u))) & 3u; }

// The flags of mesh's triangles into out[0 .. unit_flags_bytes(mesh.triangle_count)). The mesh has normals.
constexpr void unit_flags(const MeshView& mesh, std::uint8_t* out) {
    for (std::size_t i = 0; i < unit_flags_bytes(mesh.triangle_count); ++i) out[i] = 0;
    for (std::uint32_t t = 0; t < mesh.triangle_count; ++t) {
        std::int32_t n[3][3];
        for (std::uint32_t k = 0; k < 3; ++k) {
            const Vec3<q2_30>& c = mesh.corner_normal(t, k);
            n[k][0] = c.x.raw;
            n[k][1] = c.y.raw;
            n[k][2] = c.z.raw;
        }
        bool series = false;
        const bool near = detail::DirectionalPhong<1>::near_unit(n, series);
        out[t >> 2] = static_cast<std::uint8_t>(out[t >> 2] | ((near ? unit_near : 0u) | (series ? unit_series : 0u)) << (2 * (t & 3u)));
    }
}

// The flags as a value (a baked scene's, made by the compiler).
template <std::size_t Bytes>
struct UnitFlags {
    std::uint8_t bytes[Bytes] = {};
};
template <std::size_t Bytes>
constexpr UnitFlags<Bytes> make_unit_flags(const MeshView& mesh) {
    if (unit_flags_bytes(mesh.triangle_count) != Bytes) detail::compile_time_error_invalid_parameter();
    UnitFlags<Bytes> f{};
    unit_flags(mesh, f.bytes);
    return f;
}

}  // namespace glint
