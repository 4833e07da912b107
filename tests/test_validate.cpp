// The run-time checks of glint/validate.hpp: each problem is found and placed, and sound inputs (the baked
// standard scene) pass.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "baked_standard.hpp"
#include "glint/validate.hpp"

using namespace glint;

namespace {
MeshView standard_mesh() { return baked_standard::objects[0].mesh; }
}  // namespace

TEST(Validate, TheBakedStandardScenePasses) {
    EXPECT_TRUE(check_mesh(standard_mesh()).ok());
    EXPECT_TRUE(check_projection(baked_standard::projection, baked_standard::width, baked_standard::height).ok());
    EXPECT_TRUE(check_lights(baked_standard::lights).ok());
    static_assert(check_projection(Projection{}, 240, 240).ok());
}

TEST(Validate, MeshProblemsAreFoundWhereTheyAre) {
    const Vec3<q16_16> positions[3] = {};
    std::vector<std::uint16_t> index = {0, 1, 2, 2, 1, 0, 1, 3, 0};  // index 3 at position 7
    MeshView m{positions, 3, index.data(), 3, 0, nullptr, nullptr};
    const Check c = check_mesh(m);
    EXPECT_EQ(c.problem, Problem::mesh_index_range);
    EXPECT_EQ(c.where, 7u);
    index[7] = 2;
    EXPECT_TRUE(check_mesh(m).ok());

    MeshView no_positions = m;
    no_positions.positions = nullptr;
    EXPECT_EQ(check_mesh(no_positions).problem, Problem::mesh_no_positions);
    MeshView no_index = m;
    no_index.index = nullptr;
    EXPECT_EQ(check_mesh(no_index).problem, Problem::mesh_no_index);
    const std::uint16_t normal_index[9] = {};
    MeshView orphan = m;
    orphan.normal_index = normal_index;
    EXPECT_EQ(check_mesh(orphan).problem, Problem::mesh_normal_index_without_normals);

    // Normals per corner: normal_count given, every normal index below it.
    const Vec3<q2_30> normals[4] = {};
    std::uint16_t corner_index[9] = {0, 1, 2, 3, 0, 1, 2, 3, 0};
    MeshView corners = m;
    corners.normals = normals;
    corners.normal_index = corner_index;
    EXPECT_EQ(check_mesh(corners).problem, Problem::mesh_normal_count) << "per corner without normal_count";
    corners.normal_count = 4;
    EXPECT_TRUE(check_mesh(corners).ok());
    corner_index[5] = 4;
    const Check bad_normal = check_mesh(corners);
    EXPECT_EQ(bad_normal.problem, Problem::mesh_normal_index_range);
    EXPECT_EQ(bad_normal.where, 5u);
    // Normals per vertex: normal_count not given (taken as vertex_count), or at least vertex_count.
    MeshView per_vertex = m;
    per_vertex.normals = normals;
    EXPECT_TRUE(check_mesh(per_vertex).ok());
    per_vertex.normal_count = static_cast<std::uint16_t>(m.vertex_count - 1);
    EXPECT_EQ(check_mesh(per_vertex).problem, Problem::mesh_normal_count);
    EXPECT_STRNE(describe(Problem::mesh_normal_index_range), "unknown problem");
    MeshView empty{};
    EXPECT_TRUE(check_mesh(empty).ok());
}

TEST(Validate, ProjectionAndFrameProblems) {
    Projection p{};
    p.near = q16_16::zero();
    EXPECT_EQ(check_projection(p, 240, 240).problem, Problem::projection_near);
    p = Projection{};
    p.far = p.near;
    EXPECT_EQ(check_projection(p, 240, 240).problem, Problem::projection_far);
    p = Projection{};
    p.sy = q16_16::from_raw(-1);
    EXPECT_EQ(check_projection(p, 240, 240).problem, Problem::projection_scale);
    p = Projection{};
    EXPECT_EQ(check_projection(p, 0, 240).problem, Problem::frame_size);
    EXPECT_EQ(check_projection(p, 240, 4097).problem, Problem::frame_size);
    EXPECT_TRUE(check_projection(p, 4096, 4096).ok());
}

TEST(Validate, LightProblemsNameTheLight) {
    LightSet<3> lights{};
    lights.count = 3;
    lights.light[0] = directional_light(unit_vector<q2_30>(1, 1, 1), {u5_11::one(), u5_11::one(), u5_11::one()});
    lights.light[1] = point_light(vec3<q20_12>(0, 2, 0), {u5_11::one(), u5_11::one(), u5_11::one()});
    lights.light[2] = spot_light(vec3<q20_12>(0, 2, 0), unit_vector<q2_30>(0, -1, 0), 30.0, nullptr, {u5_11::one(), u5_11::one(), u5_11::one()});
    EXPECT_TRUE(check_lights(lights).ok());

    LightSet<3> bad = lights;
    bad.light[2].direction = {q2_30::from_real(0.5), q2_30::zero(), q2_30::zero()};
    EXPECT_EQ(check_lights(bad).problem, Problem::light_direction);
    EXPECT_EQ(check_lights(bad).where, 2u);
    bad = lights;
    bad.light[0].direction = {};
    EXPECT_EQ(check_lights(bad).where, 0u);
    bad = lights;
    bad.light[2].cutoff_chord = q2_30::from_real(1.5);
    EXPECT_EQ(check_lights(bad).problem, Problem::light_cutoff);
    bad = lights;
    bad.count = 4;
    EXPECT_EQ(check_lights(bad).problem, Problem::lights_count);
}

TEST(Validate, EveryProblemHasItsOwnWords) {
    std::set<std::string> seen;
    for (int p = 0; p <= static_cast<int>(Problem::light_cutoff); ++p) {
        const std::string words = describe(static_cast<Problem>(p));
        EXPECT_FALSE(words.empty());
        EXPECT_TRUE(seen.insert(words).second) << words;
    }
}
