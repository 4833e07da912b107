// glint/validate.hpp — checking run-time inputs against the renderer's preconditions, once, before drawing.
//
// Conventions
//   - The renderer trusts its inputs (no checks per vertex or pixel): an index past the vertex array reads
//     outside it, a non-positive near plane or a light direction that is not unit length gives wrong pictures.
//     Scenes from glint-sim (loaded or baked) are checked by the tools; data a firmware builds or receives at
//     run time (a mesh over a link, a projection from a settings page) can be checked here first.
//   - Each check returns a Check: ok(), or the first problem found and where (a position in the index array,
//     a light's number), with describe() naming it in words. Nothing is allocated; no libc.
//   - Costs: check_mesh reads every index once; the others are a few comparisons.
#pragma once

#include <cstdint>

#include "glint/geometry.hpp"
#include "glint/illumination.hpp"
#include "glint/mesh.hpp"

namespace glint {

enum class Problem : std::uint8_t {
    none,
    mesh_no_positions,      // vertex_count > 0 without positions
    mesh_no_index,          // triangle_count > 0 without an index array
    mesh_index_range,       // an index not below vertex_count (where: its position in the index array)
    mesh_normal_index_without_normals,
    mesh_normal_count,      // normals per vertex but normal_count below vertex_count, or per corner without a count
    mesh_normal_index_range,  // a normal index not below normal_count (where: its position in normal_index)
    projection_near,        // near not above zero
    projection_far,         // far not beyond near
    projection_scale,       // sx or sy not above zero
    frame_size,             // width or height outside 1 .. 4096 (the error bounds are derived for up to 4096)
    lights_count,           // count above the set's capacity
    light_direction,        // a directional light's or a spot's direction not unit length (where: the light)
    light_cutoff,           // a spot's cut-off chord outside [0, sqrt 2] (where: the light)
};

struct Check {
    Problem problem = Problem::none;
    std::uint32_t where = 0;
    constexpr bool ok() const { return problem == Problem::none; }
};

constexpr const char* describe(Problem p) {
    switch (p) {
        case Problem::none: return "no problem";
        case Problem::mesh_no_positions: return "mesh: vertices without a positions array";
        case Problem::mesh_no_index: return "mesh: triangles without an index array";
        case Problem::mesh_index_range: return "mesh: a vertex index beyond the vertex count";
        case Problem::mesh_normal_index_without_normals: return "mesh: a normal index array without normals";
        case Problem::mesh_normal_count: return "mesh: normal_count is below the vertex count (normals per vertex) or not given (normals per corner)";
        case Problem::mesh_normal_index_range: return "mesh: a normal index beyond normal_count";
        case Problem::projection_near: return "projection: the near plane must be in front of the eye (near > 0)";
        case Problem::projection_far: return "projection: the far plane must be beyond the near plane";
        case Problem::projection_scale: return "projection: the x and y scales must be positive";
        case Problem::frame_size: return "frame: width and height must be 1 to 4096 pixels";
        case Problem::lights_count: return "lights: more lights than the set holds";
        case Problem::light_direction: return "light: its direction is not unit length";
        case Problem::light_cutoff: return "light: a spot's cut-off chord outside [0, sqrt 2]";
    }
    return "unknown problem";
}

constexpr Check check_mesh(const MeshView& m) {
    if (m.vertex_count > 0 && m.positions == nullptr) return {Problem::mesh_no_positions, 0};
    if (m.triangle_count > 0 && m.index == nullptr) return {Problem::mesh_no_index, 0};
    if (m.normal_index != nullptr && m.normals == nullptr) return {Problem::mesh_normal_index_without_normals, 0};
    for (std::uint32_t i = 0; i < 3u * m.triangle_count; ++i)
        if (m.index[i] >= m.vertex_count) return {Problem::mesh_index_range, i};
    if (m.normals != nullptr) {
        // Per vertex: normal_count 0 (not given) is taken as vertex_count; per corner it must be given.
        if (m.normal_index == nullptr ? (m.normal_count != 0 && m.normal_count < m.vertex_count) : m.normal_count == 0)
            return {Problem::mesh_normal_count, 0};
        if (m.normal_index != nullptr)
            for (std::uint32_t i = 0; i < 3u * m.triangle_count; ++i)
                if (m.normal_index[i] >= m.normal_count) return {Problem::mesh_normal_index_range, i};
    }
    return {};
}

constexpr Check check_projection(const Projection& p, int width, int height) {
    if (p.near.raw <= 0) return {Problem::projection_near, 0};
    if (p.far.raw <= p.near.raw) return {Problem::projection_far, 0};
    if (p.sx.raw <= 0 || p.sy.raw <= 0) return {Problem::projection_scale, 0};
    if (width < 1 || width > 4096 || height < 1 || height > 4096) return {Problem::frame_size, 0};
    return {};
}

// Directions within 2^-20 of unit length (what the quantisation of a unit vector to q2_30 leaves is ~2^-29).
template <int MaxLights>
constexpr Check check_lights(const LightSet<MaxLights>& lights) {
    if (lights.count > MaxLights) return {Problem::lights_count, lights.count};
    for (std::uint32_t i = 0; i < lights.count; ++i) {
        const Light& l = lights.light[i];
        if (l.type != LightType::point) {
            const std::int64_t n2 = dot(l.direction, l.direction).raw, one = std::int64_t{1} << 30, tol = std::int64_t{1} << 10;
            if (n2 < one - tol || n2 > one + tol) return {Problem::light_direction, i};
        }
        // sqrt 2 in q2_30, rounded up.
        if (l.type == LightType::spot && (l.cutoff_chord.raw < 0 || l.cutoff_chord.raw > 1518500250)) return {Problem::light_cutoff, i};
    }
    return {};
}

}  // namespace glint
