// glint/face_clusters.hpp — back-face culling by clusters of faces: one test per cluster of eight triangles
// finds the clusters whose faces all turn away from the eye, before any face's own test (geometry.hpp,
// ObjectEye::faces).
//
// Conventions
//   - Cluster c holds triangles [8c, 8c + 8) in the mesh's order (the last may hold fewer): meshes whose
//     neighbouring triangles are neighbours on the surface (a sphere's rings, a grid's rows) gain most. The
//     bounds come from the mesh's face normals (MeshView::face_normals, q2_30 raw), the ones faces() reads.
//   - Per cluster: axis, the face normals' mean (q1_14, rounded); spread, per component at least the greatest
//     |n_i - axis_i| over its faces (q1_14, rounded up); lead, the greatest of -s (lead[0]) and of s (lead[1])
//     over its faces, in units of 2^32 rounded up, where s = n · (p0 >> 1) for the face's first corner p0
//     (halved as faces() halves it).
//   - Why the test is exact where it culls: faces() decides a face by the sign of its exact sum S = n·d,
//     d = v + corner·(p0 >> 1) (ObjectEye: corner -1 for a perspective eye, 1 where the transform mirrors, 0
//     for a direction), that is S = n·v + corner·s. For every face of the cluster n·v <= Σ_i axis_i·v_i +
//     spread_i·|v_i| (in 2^16 units) and corner·s <= lead·2^32, so B = 2^16·Σ_i (axis_i·v_i + spread_i·|v_i|)
//     + 2^32·lead bounds every S from above: B <= 0 leaves no face facing the eye (S <= 0 is a back face for
//     faces(), whichever of its forms). The faces drawn are those drawn without clusters (test_raster checks
//     it against faces() for random eyes and meshes, and that the sphere's clusters do cull). Face normals far
//     from unit length (a spread beyond 16 bits) make a cluster that never culls.
//   - Cost: 20 bytes per cluster (4,960 for the 1984-triangle benchmark sphere), made by the compiler for a
//     baked scene with Features::cluster_culling (baked.hpp), once per mesh by the simulator; per cluster and
//     frame six 32 x 32-bit multiply-accumulates on Cortex-M3 (about 30 instructions, against some 45 for a
//     face's test), twelve 32-bit products on ARMv6-M.
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/detail/integer.hpp"
#include "glint/geometry.hpp"
#include "glint/mesh.hpp"

namespace glint {

inline constexpr std::uint32_t cluster_triangles = 8;

constexpr std::size_t face_cluster_count(std::uint32_t triangles) { return (std::size_t{triangles} + cluster_triangles - 1) / cluster_triangles; }

struct FaceCluster {
    std::int16_t axis[3] = {};
    std::uint16_t spread[3] = {};
    std::int32_t lead[2] = {};  // for corner -1 and corner 1
};
static_assert(sizeof(FaceCluster) == 20, "FaceCluster: 20 bytes");

// The clusters of a mesh with face normals into out[0 .. face_cluster_count(mesh.triangle_count)).
constexpr void face_clusters(const MeshView& mesh, FaceCluster* out) {
    // ceil(x / 2^32) for |x| < 2^62 (an arithmetic shift floors).
    auto ceil32 = [](std::int64_t x) { return static_cast<std::int32_t>(-((-x) >> 32)); };
    for (std::uint32_t t0 = 0; t0 < mesh.triangle_count; t0 += cluster_triangles) {
        const std::uint32_t t1 = mesh.triangle_count - t0 < cluster_triangles ? mesh.triangle_count : t0 + cluster_triangles;
        FaceCluster& c = out[t0 / cluster_triangles];
        std::int64_t sum[3] = {};
        for (std::uint32_t t = t0; t < t1; ++t) {
            const Vec3<q2_30>& n = mesh.face_normals[t];
            sum[0] += n.x.raw, sum[1] += n.y.raw, sum[2] += n.z.raw;
        }
        const std::int64_t d = std::int64_t{t1 - t0} << 16;  // the mean in q1_14, rounded half away from zero
        for (std::size_t i = 0; i < 3; ++i) {
            const std::int64_t q = sum[i] >= 0 ? (sum[i] + d / 2) / d : -((-sum[i] + d / 2) / d);
            c.axis[i] = static_cast<std::int16_t>(q > 32767 ? 32767 : (q < -32767 ? -32767 : q));  // (|q| <= 2^14: unit normals)
        }
        std::int64_t far_s = INT64_MIN, near_s = INT64_MIN;  // the greatest -s and s
        std::int64_t most[3] = {};
        for (std::uint32_t t = t0; t < t1; ++t) {
            const Vec3<q2_30>& n = mesh.face_normals[t];
            const Vec3<q16_16>& p0 = mesh.corner_position(t, 0);
            const std::int32_t raw[3] = {n.x.raw, n.y.raw, n.z.raw}, half[3] = {p0.x.raw >> 1, p0.y.raw >> 1, p0.z.raw >> 1};
            std::int64_t s = 0;
            for (std::size_t i = 0; i < 3; ++i) {
                const std::int64_t dev = std::int64_t{raw[i]} - std::int64_t{c.axis[i]} * 65536;
                const std::int64_t m = dev < 0 ? -dev : dev;
                most[i] = m > most[i] ? m : most[i];
                s += detail::mul_wide(raw[i], half[i]);
            }
            far_s = -s > far_s ? -s : far_s;
            near_s = s > near_s ? s : near_s;
        }
        bool wide = false;
        for (std::size_t i = 0; i < 3; ++i) {
            const std::int64_t up = (most[i] + 65535) >> 16;  // (below 2^15 + 1 for unit normals)
            wide = wide || up > 65535;
            c.spread[i] = static_cast<std::uint16_t>(up > 65535 ? 65535 : up);
        }
        c.lead[0] = ceil32(far_s);
        c.lead[1] = ceil32(near_s);
        if (wide) c = FaceCluster{{}, {65535, 65535, 65535}, {INT32_MAX, INT32_MAX}};  // never culls (see above)
    }
}

// The clusters as a value (a baked scene's, made by the compiler).
template <std::size_t N>
struct FaceClusters {
    FaceCluster c[N] = {};
};
template <std::size_t N>
constexpr FaceClusters<N> make_face_clusters(const MeshView& mesh) {
    // (The mesh has face normals: a baked culled object carries them. Not compared with null here: in a constant
    // expression GCC with -fsanitize=null cannot compare their address.)
    if (face_cluster_count(mesh.triangle_count) != N) detail::compile_time_error_invalid_parameter();
    FaceClusters<N> f{};
    face_clusters(mesh, f.c);
    return f;
}

// The eye as the clusters' test reads it, formed once per frame from the object-space eye.
struct ClusterEye {
    std::int32_t v[3] = {};
    std::int32_t mag[3] = {};     // |v_i| (below 2^30)
    int lead = 0;                 // FaceCluster::lead's entry for the eye's corner,
    std::int32_t lead_scale = 0;  // times 2^16 (0: a direction, no lead)
    constexpr ClusterEye() = default;
    constexpr explicit ClusterEye(const ObjectEye& e) : lead(e.corner > 0 ? 1 : 0), lead_scale(e.corner != 0 ? 65536 : 0) {
        for (std::size_t i = 0; i < 3; ++i) {
            v[i] = e.v[i];
            mag[i] = e.v[i] < 0 ? -e.v[i] : e.v[i];
        }
    }
    // Whether every face of cluster c turns away from the eye (B <= 0 above, in 2^16 units: below 2^48 in
    // magnitude). On Cortex-M3 one accumulator, a multiply-accumulate per term; where 64-bit products are
    // emulated (ARMv6-M), from 32-bit ones: each of v and |v| split into its high half (signed) and low one
    // (axis·low within int32, spread·low within uint32, every high product below 2^30).
    [[gnu::always_inline]] constexpr bool turned_away(const FaceCluster& c) const {
        if constexpr (detail::mul_wide_by_halves) {
            std::int64_t high = 0, low = 0;
            for (std::size_t i = 0; i < 3; ++i) {
                const std::int32_t a = c.axis[i];
                const std::uint32_t sp = c.spread[i], vl = static_cast<std::uint32_t>(v[i]) & 0xFFFFu, ml = static_cast<std::uint32_t>(mag[i]) & 0xFFFFu;
                high += a * (v[i] >> 16) + static_cast<std::int32_t>(sp * static_cast<std::uint32_t>(mag[i] >> 16));
                low += a * static_cast<std::int32_t>(vl);
                low += sp * ml;
            }
            const std::int64_t lead_term = lead_scale != 0 ? std::int64_t{c.lead[static_cast<std::size_t>(lead)]} * 65536 : 0;
            return high * 65536 + low + lead_term <= 0;
        } else {
            std::int64_t b = detail::mul_wide(c.lead[static_cast<std::size_t>(lead)], lead_scale);
            for (std::size_t i = 0; i < 3; ++i) {
                b += detail::mul_wide(std::int32_t{c.axis[i]}, v[i]);
                b += detail::mul_wide(std::int32_t{c.spread[i]}, mag[i]);
            }
            return b <= 0;
        }
    }
};

}  // namespace glint
