// glint/normals.hpp — vertex normals estimated from the neighbouring faces.
//
// Conventions
//   - Output is one normal per corner (3 per triangle, in triangle order), so that a crease can give the
//     corners of one position different normals: use it as MeshView::normals with normal_index[c] = c, or
//     fold corners that agree into per-vertex normals (the host's prepare step does). Corners are indexed in
//     16 bits, so a mesh estimated here has at most 21845 triangles.
//   - Weighting: angle (default) — each adjacent face's unit normal weighted by its corner angle at the
//     vertex (Thürmer and Wüthrich), which does not depend on how a surface is split into triangles; area —
//     weighted by the face's area (the unnormalised cross product); face — the face's own normal only (the
//     faceted look).
//   - Crease: a face contributes to a corner only when its normal is within the crease angle of the corner's
//     own face (cos_crease = cos(angle), q2_30; -1 keeps every neighbour): a cube with a 60° crease keeps its
//     faces flat. When the weighted sum cancels (opposite faces), the corner takes its face's normal.
//   - Corner angles come from a polynomial arctangent (error < 1.1e-5 rad, far below what a weight needs).
//   - The caller supplies scratch: offsets (vertex_count + 1 entries), faces (3·triangle_count), face normals
//     (triangle_count), face weights per corner (3·triangle_count). 64-bit products; a host or bake-time
//     job, not a per-frame one.
#pragma once

#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/fixed.hpp"
#include "glint/mesh.hpp"
#include "glint/vec3.hpp"

namespace glint {

enum class NormalWeighting : std::uint8_t { angle, area, face };

struct NormalScratch {
    std::uint32_t* offsets = nullptr;      // vertex_count + 1
    std::uint16_t* faces = nullptr;        // 3 · triangle_count
    Vec3<q2_30>* face_normals = nullptr;   // triangle_count; left holding each face normal (detail::face_normal)
    std::uint32_t* corner_weight = nullptr;  // 3 · triangle_count: weight of face t at its corner k
};

namespace detail {

// atan(z) / π for z in [0, 1], q2_30 (Abramowitz and Stegun 4.4.49, |error| <= 1e-5 rad).
constexpr std::int64_t atan_over_pi(std::int64_t z) {
    constexpr std::int64_t c[5] = {q2_30::from_real(0.9998660 / 3.14159265358979).raw, q2_30::from_real(-0.3302995 / 3.14159265358979).raw,
                                   q2_30::from_real(0.1801410 / 3.14159265358979).raw, q2_30::from_real(-0.0851330 / 3.14159265358979).raw,
                                   q2_30::from_real(0.0208351 / 3.14159265358979).raw};
    const std::int64_t z2 = (z * z) >> 30;
    std::int64_t p = c[4];
    for (int i = 3; i >= 0; --i) p = c[i] + ((p * z2) >> 30);
    return (p * z) >> 30;
}

// The angle between unit vectors with cosine c and sine s >= 0, divided by π (q2_30, in [0, 1]).
constexpr std::int64_t angle_over_pi(std::int64_t c, std::int64_t s) {
    constexpr std::int64_t one = std::int64_t{1} << 30;
    if (s < 0) s = 0;
    const std::int64_t ac = c < 0 ? -c : c;
    std::int64_t a;
    if (ac == 0 && s == 0) return 0;
    if (s <= ac) a = atan_over_pi((s << 30) / ac);            // angle to the nearer x axis, <= π/4
    else a = one / 2 - atan_over_pi((ac << 30) / s);          // π/2 - atan(|c|/s)
    return c >= 0 ? a : one - a;
}

struct Wide3 {
    std::int64_t x, y, z;
};
constexpr Wide3 cross30(const Vec3<q2_30>& a, const Vec3<q2_30>& b) {
    return {(std::int64_t{a.y.raw} * b.z.raw - std::int64_t{a.z.raw} * b.y.raw) >> 30,
            (std::int64_t{a.z.raw} * b.x.raw - std::int64_t{a.x.raw} * b.z.raw) >> 30,
            (std::int64_t{a.x.raw} * b.y.raw - std::int64_t{a.y.raw} * b.x.raw) >> 30};
}

// Twice the area of triangle t as mantissa · 2^exponent (q16_16² units).
constexpr Length doubled_area(const MeshView& mesh, std::uint32_t t) {
    const TriangleCross c = triangle_cross(mesh.corner_position(t, 0), mesh.corner_position(t, 1), mesh.corner_position(t, 2));
    Length l = normalize_raw<q2_30>(c.x, c.y, c.z, 0).length;
    l.exp += c.shift;
    return l;
}

}  // namespace detail

constexpr void estimate_normals(const MeshView& mesh, NormalWeighting weighting, q2_30 cos_crease, const NormalScratch& s,
                                Vec3<q2_30>* corner_normals) {
    const std::uint32_t V = mesh.vertex_count, T = mesh.triangle_count;
    // Face normals, and each face's weight at each of its corners.
    int max_exp = -100000;
    for (std::uint32_t t = 0; t < T; ++t) {
        s.face_normals[t] = detail::face_normal(mesh.corner_position(t, 0), mesh.corner_position(t, 1), mesh.corner_position(t, 2));
        if (weighting == NormalWeighting::area) {
            const Length a = detail::doubled_area(mesh, t);
            if (!a.is_zero() && a.exp > max_exp) max_exp = a.exp;
        }
    }
    for (std::uint32_t t = 0; t < T; ++t) {
        const Vec3<q2_30>& n = s.face_normals[t];
        for (std::uint32_t k = 0; k < 3; ++k) {
            std::uint32_t w = 0;
            if (weighting == NormalWeighting::area) {
                // The face's area on the scale of the largest (mantissas have 31 bits; keep 24 of the largest).
                const Length a = detail::doubled_area(mesh, t);
                const int drop = max_exp - a.exp + 7;
                w = a.is_zero() || drop >= 32 ? 0u : (a.mant >> drop);
            } else if (weighting == NormalWeighting::angle) {
                const auto& pv = mesh.corner_position(t, k);
                const auto a = direction_between<q2_30>(pv, mesh.corner_position(t, (k + 1) % 3)).direction;
                const auto b = direction_between<q2_30>(pv, mesh.corner_position(t, (k + 2) % 3)).direction;
                const detail::Wide3 ab = detail::cross30(a, b);
                const std::int64_t sine = (ab.x * n.x.raw + ab.y * n.y.raw + ab.z * n.z.raw) >> 30;
                w = static_cast<std::uint32_t>(detail::angle_over_pi(dot(a, b).raw, sine) >> 6);  // 24 bits
            }
            s.corner_weight[3 * t + k] = w;
        }
    }
    // Faces around each vertex (counting sort).
    for (std::uint32_t v = 0; v <= V; ++v) s.offsets[v] = 0;
    for (std::uint32_t i = 0; i < 3 * T; ++i) ++s.offsets[mesh.index[i] + 1];
    for (std::uint32_t v = 0; v < V; ++v) s.offsets[v + 1] += s.offsets[v];
    for (std::uint32_t i = 0; i < 3 * T; ++i) {
        // offsets[v] runs ahead while filling, and is restored by the shift below
        s.faces[s.offsets[mesh.index[i]]++] = static_cast<std::uint16_t>(i);  // the corner, not just the face
    }
    for (std::uint32_t v = V; v > 0; --v) s.offsets[v] = s.offsets[v - 1];
    s.offsets[0] = 0;

    for (std::uint32_t t = 0; t < T; ++t) {
        const Vec3<q2_30>& nf = s.face_normals[t];
        for (std::uint32_t k = 0; k < 3; ++k) {
            Vec3<q2_30>& out = corner_normals[3 * t + k];
            if (weighting == NormalWeighting::face) {
                out = nf;
                continue;
            }
            const std::uint32_t v = mesh.index[3 * t + k];
            std::int64_t sum[3] = {0, 0, 0};
            for (std::uint32_t j = s.offsets[v]; j < s.offsets[v + 1]; ++j) {
                const std::uint32_t corner = s.faces[j];
                const Vec3<q2_30>& ng = s.face_normals[corner / 3];
                if (dot(nf, ng) < cos_crease) continue;
                const std::int64_t w = s.corner_weight[corner];
                sum[0] += w * ng.x.raw;
                sum[1] += w * ng.y.raw;
                sum[2] += w * ng.z.raw;
            }
            const auto n = detail::normalize_raw<q2_30>(sum[0], sum[1], sum[2], 0);
            out = n.length.is_zero() ? nf : n.direction;
        }
    }
}

}  // namespace glint
