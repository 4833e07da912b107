// glint/mesh.hpp — indexed triangle meshes, as views of caller-owned arrays.
//
// Conventions
//   - Positions in q16_16 model units; triangles are three 16-bit vertex indices, counter-clockwise seen from
//     the front (outside). Polygons are triangulated before they get here (fans, by the loader or baker).
//   - Normals are optional. Either one per vertex (normal_index == nullptr: corner k of triangle t uses
//     normals[index[3t + k]]), or per corner through normal_index (3 per triangle), which is how a crease
//     keeps a cube's faces flat while its 8 positions stay shared. normal_count says how many there are, so
//     that check_mesh can check the normal indices; the renderer does not read it.
//   - Nothing is copied or allocated: a MeshView points into arrays the caller keeps alive (flash on an MCU).
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/vec3.hpp"

namespace glint {

struct MeshView {
    const Vec3<q16_16>* positions = nullptr;
    std::uint16_t vertex_count = 0;
    const std::uint16_t* index = nullptr;  // 3 per triangle
    std::uint16_t triangle_count = 0;
    std::uint16_t normal_count = 0;                // how many normals (only read by check_mesh, validate.hpp;
                                                   // beside triangle_count, in what would be padding)
    const Vec3<q2_30>* normals = nullptr;          // optional
    const std::uint16_t* normal_index = nullptr;   // optional: 3 per triangle into normals
    const Vec3<q2_30>* face_normals = nullptr;     // optional: one per triangle, unit, in model space (detail::
                                                   // face_normal): flat shading's; without them the renderer
                                                   // forms each from the view-space positions, every frame

    constexpr const Vec3<q16_16>& corner_position(std::uint32_t t, std::uint32_t k) const {
        return positions[index[3 * t + k]];
    }
    constexpr bool has_normals() const { return normals != nullptr; }
    constexpr const Vec3<q2_30>& corner_normal(std::uint32_t t, std::uint32_t k) const {
        return normals[normal_index != nullptr ? normal_index[3 * t + k] : index[3 * t + k]];
    }
};

namespace detail {

// (p1 - p0) × (p2 - p0), with the edges first shifted right (exactly `shift` bits in total) so the products
// fit 64 bits for any q16_16 input: the true cross product is this one times 2^shift (in q16_16² units).
struct TriangleCross {
    std::int64_t x = 0, y = 0, z = 0;
    int shift = 0;
};

constexpr TriangleCross triangle_cross(const Vec3<q16_16>& p0, const Vec3<q16_16>& p1, const Vec3<q16_16>& p2) {
    const std::int64_t edges[2][3] = {
        {std::int64_t{p1.x.raw} - p0.x.raw, std::int64_t{p1.y.raw} - p0.y.raw, std::int64_t{p1.z.raw} - p0.z.raw},
        {std::int64_t{p2.x.raw} - p0.x.raw, std::int64_t{p2.y.raw} - p0.y.raw, std::int64_t{p2.z.raw} - p0.z.raw}};
    TriangleCross c;
    // Each edge brought below 2^30 (no shift at all for edges that are already), so the products are 32 x 32-bit.
    std::int32_t e[2][3];
    for (int i = 0; i < 2; ++i) {
        const int sh = excess_bits(edges[i][0], edges[i][1], edges[i][2], 30);
        for (int k = 0; k < 3; ++k) e[i][k] = static_cast<std::int32_t>(edges[i][k] >> sh);
        c.shift += sh;
    }
    c.x = mul_wide(e[0][1], e[1][2]) - mul_wide(e[0][2], e[1][1]);
    c.y = mul_wide(e[0][2], e[1][0]) - mul_wide(e[0][0], e[1][2]);
    c.z = mul_wide(e[0][0], e[1][1]) - mul_wide(e[0][1], e[1][0]);
    return c;
}

// The unit normal of a triangle's plane (counter-clockwise front), zero when degenerate.
constexpr Vec3<q2_30> face_normal(const Vec3<q16_16>& p0, const Vec3<q16_16>& p1, const Vec3<q16_16>& p2) {
    const TriangleCross c = triangle_cross(p0, p1, p2);
    return normalize_raw<q2_30, false>(c.x, c.y, c.z, 0).direction;
}

}  // namespace detail

}  // namespace glint
