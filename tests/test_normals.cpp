// Vertex normals estimated from neighbouring faces (glint/normals.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "glint/normals.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/scene.hpp"
#include "support/report.hpp"

using namespace glint;

namespace {

struct Quantized {
    std::vector<Vec3<q16_16>> pos;
    std::vector<std::uint16_t> index;
    MeshView view() const {
        return {pos.data(), static_cast<std::uint16_t>(pos.size()), index.data(), static_cast<std::uint16_t>(index.size() / 3), 0, nullptr, nullptr};
    }
};

Quantized quantize_mesh(const sim::MeshData& m) {
    Quantized q;
    for (const auto& p : m.positions) q.pos.push_back(sim::quantize3<q16_16>(p[0], p[1], p[2]));
    for (const auto& t : m.triangles)
        for (auto k : t) q.index.push_back(static_cast<std::uint16_t>(k));
    return q;
}

std::vector<Vec3<q2_30>> estimate(const Quantized& q, NormalWeighting w, double crease_deg) {
    std::vector<std::uint32_t> offsets(q.pos.size() + 1), weights(q.index.size());
    std::vector<std::uint16_t> faces(q.index.size());
    std::vector<Vec3<q2_30>> face_normals(q.index.size() / 3), out(q.index.size());
    estimate_normals(q.view(), w, sim::quantize<q2_30>(std::cos(crease_deg * M_PI / 180)),
                     {offsets.data(), faces.data(), face_normals.data(), weights.data()}, out.data());
    return out;
}

double angle_deg(const Vec3<q2_30>& n, const sim::Real3& e) {
    const double d = (sim::real(n.x) * e[0] + sim::real(n.y) * e[1] + sim::real(n.z) * e[2]) /
                     std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    return std::acos(std::min(1.0, d)) * 180 / M_PI;
}

}  // namespace

TEST(Normals, SphereNormalsWithinOneDegreeOfAnalytic) {
    for (auto [slices, stacks] : {std::pair{32, 32}, std::pair{16, 12}, std::pair{64, 48}}) {
        const sim::MeshData m = sim::uv_sphere(slices, stacks, 1.0);
        const Quantized q = quantize_mesh(m);
        // Angle weighting (the default) is held to 1 degree; area weighting is reported only: its bias toward
        // the large faces near a UV sphere's equator is a property of the weighting, not an error.
        for (auto [w, name] : {std::pair{NormalWeighting::angle, "angle"}, std::pair{NormalWeighting::area, "area"}}) {
            const auto n = estimate(q, w, 180);
            double worst = 0;
            for (std::size_t c = 0; c < n.size(); ++c) worst = std::max(worst, angle_deg(n[c], m.positions[q.index[c]]));
            char b[160];
            std::snprintf(b, sizeof b, "UV sphere %d x %d, %s-weighted: max angle to the analytic normal %.3f degrees", slices, stacks, name, worst);
            test::report("normals", b);
            if (w == NormalWeighting::angle) {
                EXPECT_LE(worst, 1.0) << b;
            }
        }
    }
}

TEST(Normals, CreaseKeepsCubeFacesFlat) {
    const Quantized q = quantize_mesh(sim::cube(2.0));
    const auto creased = estimate(q, NormalWeighting::angle, 60);
    const auto faces = estimate(q, NormalWeighting::face, 180);
    for (std::size_t c = 0; c < creased.size(); ++c) {
        EXPECT_NEAR(sim::real(creased[c].x), sim::real(faces[c].x), 1e-8);
        EXPECT_NEAR(sim::real(creased[c].y), sim::real(faces[c].y), 1e-8);
        EXPECT_NEAR(sim::real(creased[c].z), sim::real(faces[c].z), 1e-8);
        // a face normal of the cube is an axis
        const double m = std::max({std::fabs(sim::real(faces[c].x)), std::fabs(sim::real(faces[c].y)), std::fabs(sim::real(faces[c].z))});
        EXPECT_NEAR(m, 1.0, 1e-8);
    }
    // Without a crease the corners are rounded: every corner normal points along a cube diagonal.
    const auto smooth = estimate(q, NormalWeighting::angle, 180);
    for (std::size_t c = 0; c < smooth.size(); ++c) {
        const auto& p = q.pos[q.index[c]];
        EXPECT_LE(angle_deg(smooth[c], {sim::real(p.x), sim::real(p.y), sim::real(p.z)}), 0.01);
    }
}

TEST(Normals, CancellingNeighboursFallBackToTheFaceNormal) {
    // Two triangles on the same three positions, facing opposite ways: their normals cancel.
    Quantized q;
    q.pos = {sim::quantize3<q16_16>(0, 0, 0), sim::quantize3<q16_16>(1, 0, 0), sim::quantize3<q16_16>(0, 1, 0)};
    q.index = {0, 1, 2, 0, 2, 1};
    const auto n = estimate(q, NormalWeighting::angle, 180);
    EXPECT_NEAR(sim::real(n[0].z), 1.0, 1e-8);
    EXPECT_NEAR(sim::real(n[3].z), -1.0, 1e-8);
}

TEST(Normals, DegenerateTrianglesAreHarmless) {
    Quantized q;
    q.pos = {sim::quantize3<q16_16>(0, 0, 0), sim::quantize3<q16_16>(1, 0, 0), sim::quantize3<q16_16>(2, 0, 0), sim::quantize3<q16_16>(0, 1, 0)};
    q.index = {0, 1, 2, 0, 1, 3};  // the first has zero area
    for (auto w : {NormalWeighting::angle, NormalWeighting::area, NormalWeighting::face}) {
        const auto n = estimate(q, w, 180);
        EXPECT_NEAR(sim::real(n[3].z), 1.0, 1e-8);
    }
}
