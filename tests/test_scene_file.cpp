// Scene files (sim/scenes/FORMAT.md): primitives, OBJ meshes, load_scene() and every class of error; the
// teapot and its patch files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "glint_sim/scene.hpp"

using namespace glint::sim;
namespace fs = std::filesystem;

namespace {

// A valid scene of 5 lines that ends inside an [[object]].
const std::string kBase = "[[material]]\nname = \"m\"\n[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\n";

std::string data(const std::string& rel) { return std::string(GLINT_TEST_DATA) + "/" + rel; }

// A directory of this process's own for files the tests write.
const fs::path& scratch() {
    static const fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / ("glint_test_scene_file_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
    const fs::path p = scratch() / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

class ScratchCleanup : public ::testing::Environment {
public:
    void TearDown() override {
        if (std::getenv("GLINT_KEEP_TEST_FILES") != nullptr) return;  // to look at what the tests wrote
        std::error_code ec;
        fs::remove_all(scratch(), ec);
    }
};
const auto* const cleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

Real3 sub(const Real3& a, const Real3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Real3 cross(const Real3& a, const Real3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Real3& a, const Real3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double length(const Real3& a) { return std::sqrt(dot(a, a)); }

Real3 face_normal(const MeshData& m, const std::array<std::uint32_t, 3>& t) {
    return cross(sub(m.positions[t[1]], m.positions[t[0]]), sub(m.positions[t[2]], m.positions[t[0]]));
}
Real3 centroid(const MeshData& m, const std::array<std::uint32_t, 3>& t) {
    Real3 c{};
    for (const std::uint32_t i : t)
        for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] += m.positions[i][static_cast<std::size_t>(k)] / 3;
    return c;
}

// Indices in range, no triangle repeats a vertex.
void expect_well_formed(const MeshData& m) {
    for (const auto& t : m.triangles) {
        for (const std::uint32_t i : t) ASSERT_LT(i, m.positions.size());
        EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
    EXPECT_TRUE(m.normals.empty() || m.normals.size() == m.positions.size());
}

// Closed and consistently oriented: every directed edge occurs once and its reverse once, so every edge is
// shared by exactly two triangles that traverse it in opposite directions.
void expect_closed(const MeshData& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++edges[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}];
    int bad = 0;
    for (const auto& [e, count] : edges) {
        const auto reverse = edges.find({e.second, e.first});
        if (count != 1 || reverse == edges.end() || reverse->second != 1) ++bad;
    }
    EXPECT_EQ(bad, 0) << "directed edges that are repeated or lack their reverse";
    EXPECT_EQ(edges.size(), 3 * m.triangles.size());
}

double signed_volume(const MeshData& m) {
    double v = 0;
    for (const auto& t : m.triangles) v += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]])) / 6;
    return v;
}

// ---------------------------------------------------------------------------------------------------------
// Primitives

TEST(Primitives, StandardSphereHas994VerticesAnd1984Triangles) {
    const MeshData m = uv_sphere(32, 32);
    EXPECT_EQ(m.positions.size(), 994u);
    EXPECT_EQ(m.triangles.size(), 1984u);
    EXPECT_EQ(m.normals.size(), 994u);
}

TEST(Primitives, SphereCountsFollowTheFormula) {
    for (const auto& [slices, stacks] : std::vector<std::pair<int, int>>{{3, 2}, {4, 3}, {7, 5}, {16, 8}, {33, 17}}) {
        const MeshData m = uv_sphere(slices, stacks, 2.5);
        EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(2 + (stacks - 1) * slices)) << slices << "x" << stacks;
        EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * slices + (stacks - 2) * slices * 2))
            << slices << "x" << stacks;
    }
}

TEST(Primitives, SphereIsClosedAndOutward) {
    for (const auto& [slices, stacks] : std::vector<std::pair<int, int>>{{3, 2}, {5, 4}, {32, 32}}) {
        SCOPED_TRACE(std::to_string(slices) + "x" + std::to_string(stacks));
        const double r = 1.5;
        const MeshData m = uv_sphere(slices, stacks, r);
        expect_well_formed(m);
        expect_closed(m);
        const double v = signed_volume(m);
        EXPECT_GT(v, 0);
        EXPECT_LT(v, 4.0 / 3.0 * std::numbers::pi * r * r * r);
        // Convex around the origin: every face faces away from it.
        for (const auto& t : m.triangles) EXPECT_GT(dot(face_normal(m, t), centroid(m, t)), 0);
    }
    EXPECT_NEAR(signed_volume(uv_sphere(32, 32, 1)), 4.0 / 3.0 * std::numbers::pi, 0.05);
}

TEST(Primitives, SphereNormalsArePositionsOverRadiusAndPositionsAreExact) {
    const double r = 2.5;
    const MeshData m = uv_sphere(32, 32, r);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(m.normals[i][k], m.positions[i][k] / r);
        EXPECT_NEAR(length(m.positions[i]), r, 4 * r * 1e-16);
    }
    EXPECT_EQ(m.positions.front(), (Real3{0, r, 0}));
    EXPECT_EQ(m.positions.back(), (Real3{0, -r, 0}));
    // Ring 16 of 31 is the equator: exactly y = 0; ring i mirrors ring 32 - i exactly.
    for (int j = 0; j < 32; ++j) {
        EXPECT_EQ(m.positions[static_cast<std::size_t>(1 + 15 * 32 + j)][1], 0.0);
        for (int i = 1; i < 16; ++i) {
            const Real3& a = m.positions[static_cast<std::size_t>(1 + (i - 1) * 32 + j)];
            const Real3& b = m.positions[static_cast<std::size_t>(1 + (31 - i) * 32 + j)];
            EXPECT_EQ(a[0], b[0]);
            EXPECT_EQ(a[1], -b[1]);
            EXPECT_EQ(a[2], b[2]);
        }
    }
    // Quarter turns are exact: slice 8 of 32 lies in the yz plane.
    EXPECT_EQ(m.positions[1 + 15 * 32 + 8][0], 0.0);
    EXPECT_EQ(m.positions[1 + 15 * 32 + 0][0], r);
}

TEST(Primitives, SphereRejectsBadArguments) {
    EXPECT_THROW(uv_sphere(2, 8), std::invalid_argument);
    EXPECT_THROW(uv_sphere(8, 1), std::invalid_argument);
    EXPECT_THROW(uv_sphere(8, 8, 0), std::invalid_argument);
    EXPECT_THROW(uv_sphere(8, 8, -1), std::invalid_argument);
}

TEST(Primitives, CubeHasEightSharedVerticesAndIsClosedAndOutward) {
    const MeshData m = cube(3);
    EXPECT_EQ(m.positions.size(), 8u);
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_TRUE(m.normals.empty());
    expect_well_formed(m);
    expect_closed(m);
    EXPECT_DOUBLE_EQ(signed_volume(m), 27);
    for (const Real3& p : m.positions)
        for (const double c : p) EXPECT_EQ(std::fabs(c), 1.5);
    for (const auto& t : m.triangles) {
        // Each triangle lies in a face and its normal is that face's outward axis.
        const Real3 n = face_normal(m, t), c = centroid(m, t);
        EXPECT_GT(dot(n, c), 0);
        EXPECT_NEAR(length(n), std::fabs(dot(n, c)) / 1.5, 1e-12);
    }
    EXPECT_THROW(cube(0), std::invalid_argument);
}

TEST(Primitives, TorusIsClosedOutwardWithAnalyticNormals) {
    const double R = 2, r = 0.5;
    const MeshData m = torus(R, r, 32, 16);
    EXPECT_EQ(m.positions.size(), 32u * 16u);
    EXPECT_EQ(m.triangles.size(), 2u * 32u * 16u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    expect_well_formed(m);
    expect_closed(m);
    const double exact = 2 * std::numbers::pi * std::numbers::pi * R * r * r;
    EXPECT_GT(signed_volume(m), 0.95 * exact);
    EXPECT_LT(signed_volume(m), exact);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const Real3& p = m.positions[i];
        const double rho = std::hypot(p[0], p[2]);
        const Real3 centre{p[0] / rho * R, 0, p[2] / rho * R};  // the tube's centre nearest p
        const Real3 d = sub(p, centre);
        EXPECT_NEAR(length(d), r, 1e-14);
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(m.normals[i][k], d[k] / r, 1e-14);
    }
    for (const auto& t : m.triangles) {
        const Real3 c = centroid(m, t);
        const double rho = std::hypot(c[0], c[2]);
        EXPECT_GT(dot(face_normal(m, t), sub(c, Real3{c[0] / rho * R, 0, c[2] / rho * R})), 0);
    }
    EXPECT_THROW(torus(1, 1, 8, 8), std::invalid_argument);
    EXPECT_THROW(torus(1, 0.5, 2, 8), std::invalid_argument);
}

TEST(Primitives, PlaneFacesUp) {
    const MeshData m = plane(4, 2, 4, 3);
    EXPECT_EQ(m.positions.size(), 5u * 4u);
    EXPECT_EQ(m.triangles.size(), 2u * 4u * 3u);
    expect_well_formed(m);
    double area = 0;
    for (const auto& t : m.triangles) {
        const Real3 n = face_normal(m, t);
        EXPECT_GT(n[1], 0);
        EXPECT_EQ(n[0], 0);
        EXPECT_EQ(n[2], 0);
        area += n[1] / 2;
    }
    EXPECT_DOUBLE_EQ(area, 8);
    for (const Real3& p : m.positions) {
        EXPECT_EQ(p[1], 0);
        EXPECT_LE(std::fabs(p[0]), 2);
        EXPECT_LE(std::fabs(p[2]), 1);
    }
    EXPECT_EQ(m.positions.front(), (Real3{-2, 0, -1}));
    EXPECT_EQ(m.positions.back(), (Real3{2, 0, 1}));
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const Real3& n : m.normals) EXPECT_EQ(n, (Real3{0, 1, 0}));
}

// ---------------------------------------------------------------------------------------------------------
// OBJ files

// load_obj's own errors: the OBJ path, the line and the statement.
void expect_obj_error(const std::string& path, int line, const std::string& field, const std::string& text) {
    SCOPED_TRACE(path);
    try {
        load_obj(path);
        ADD_FAILURE() << "loaded without error";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), line) << what;
        EXPECT_EQ(e.field(), field) << what;
        EXPECT_NE(what.find(path + ":" + std::to_string(line) + ": " + field + ": "), std::string::npos) << what;
        EXPECT_NE(what.find(text), std::string::npos) << what;
    }
}

TEST(Obj, PolygonsBecomeFansAndUnusedVerticesAreDropped) {
    const MeshData m = load_obj(data("obj/fan.obj"));
    EXPECT_TRUE(m.normals.empty());
    ASSERT_EQ(m.positions.size(), 9u);  // the 10th vertex is used by no face
    EXPECT_EQ(m.positions[0], (Real3{0, 0, 0}));
    EXPECT_EQ(m.positions[6], (Real3{3.5, 1, 0}));
    EXPECT_EQ(m.positions[8], (Real3{1.5, 1, 0}));
    const std::vector<std::array<std::uint32_t, 3>> want = {{0, 1, 2}, {0, 2, 3},  // the quad
                                                            {4, 5, 6}, {4, 6, 7},
                                                            {4, 7, 8},   // the pentagon, written with negative indices
                                                            {1, 4, 2}};  // a triangle in another group
    EXPECT_EQ(m.triangles, want);
}

TEST(Obj, NormalsThatDifferPerCornerSplitVertices) {
    const MeshData m = load_obj(data("obj/cube_normals.obj"));
    EXPECT_EQ(m.positions.size(), 24u);  // 8 positions × 3 face normals
    EXPECT_EQ(m.triangles.size(), 12u);
    ASSERT_EQ(m.normals.size(), 24u);
    expect_well_formed(m);
    for (const auto& t : m.triangles) {
        // The three corners carry the normal of their face, which is the face's outward normal.
        const Real3 n = face_normal(m, t);
        for (const std::uint32_t i : t) {
            EXPECT_EQ(m.normals[i], m.normals[t[0]]);
            EXPECT_NEAR(dot(n, m.normals[i]), length(n), 1e-6);
        }
    }
    EXPECT_DOUBLE_EQ(signed_volume(m), 1);
}

TEST(Obj, OneNormalPerPositionKeepsVertices) {
    const MeshData m = load_obj(data("obj/tetra_normals.obj"));
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 4u);
    ASSERT_EQ(m.normals.size(), 4u);
    expect_closed(m);
    EXPECT_GT(signed_volume(m), 0);
    for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(m.normals[i][k], m.positions[i][k] * 0.57735, 1e-6);
}

TEST(Obj, MixedNormalsAreDroppedByLoadObj) {
    const MeshData m = load_obj(data("obj/mixed_normals.obj"));
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 2u);
    EXPECT_TRUE(m.normals.empty());
}

TEST(Obj, Errors) {
    expect_obj_error(data("obj/no_such_file.obj"), 0, "file", "no such file");
    expect_obj_error(data("obj/bad_index.obj"), 7, "f", "vertex index 7 is out of range: the file has 4 vertices");
    expect_obj_error(data("obj/short_face.obj"), 5, "f", "a face needs at least 3 vertices, this one has 2");
    expect_obj_error(data("obj/bad_number.obj"), 2, "v", "'zero' is not a finite number");
    expect_obj_error(data("obj/zero_index.obj"), 4, "f", "index 0 is invalid");
    expect_obj_error(data("obj/empty.obj"), 0, "f", "no faces");
}

TEST(Obj, MoreErrorsWithTheirLines) {
    expect_obj_error(write_file("e1.obj", "v 0 0 0\nv 1 0 0\n\nv 0 1 0 \nf 1 2 -4\n"), 5, "f",
                     "relative vertex index -4 is out of range");
    expect_obj_error(write_file("e2.obj", "v 0 0 0\nv 1 0\nf 1 2 1\n"), 2, "v", "needs 3 coordinates");
    expect_obj_error(write_file("e3.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 nan\nf 1//1 2//1 3//1\n"), 4, "vn",
                     "'nan' is not a finite number");
    expect_obj_error(write_file("e4.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n"), 4, "f",
                     "normal index 1 is out of range: the file has 0 normals");
    expect_obj_error(write_file("e5.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), 4, "f", "'x' is not an integer");
    expect_obj_error(write_file("e6.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1/ 2 3\r\n"), 4, "f", "malformed");
    // Only spaces and tabs separate (as in tinyobjloader): "vn\v0 0 1" is no normal, "v 1\f0 0" no number.
    expect_obj_error(write_file("e7.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn\v0 0 1\nf 1//1 2//1 3//1\n"), 5, "f",
                     "normal index 1 is out of range: the file has 0 normals");
    expect_obj_error(write_file("e8.obj", "v 0 0 0\nv 1\f0 0\nv 0 1 0\nf 1 2 3\n"), 2, "v", "needs 3 coordinates");
}

TEST(Obj, StatementsNotReadAreIgnoredWhateverTheyHold) {
    // tinyobjloader would parse these (a skin weight with a joint id beyond int, a group, a material); they
    // never reach it.
    const MeshData m = load_obj(
        write_file("other.obj", "v 0 0 0\nv 1 0 0\nvw 0 21474836481 0\ng a b\nusemtl x\nv 0 1 0\nl 1 2\nf 1 2 3\n"));
    EXPECT_EQ(m.positions.size(), 3u);
    ASSERT_EQ(m.triangles.size(), 1u);
}

TEST(Obj, CrLfAndCommentsAreRead) {
    const MeshData m =
        load_obj(write_file("crlf.obj", "# c\r\nv 0 0 0 # origin\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3 # one\r\n"));
    EXPECT_EQ(m.positions.size(), 3u);
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
}

// ---------------------------------------------------------------------------------------------------------
// Scenes that load

TEST(SceneFile, EveryFieldIsRead) {
    const std::string path = data("scenes/full.toml");
    const Scene s = load_scene(path);
    EXPECT_EQ(s.source, path);
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    EXPECT_EQ(s.format, PixelFormat::rgb565);
    EXPECT_EQ(s.background, (Real3{0.1, 0.2, 0.3}));

    EXPECT_EQ(s.camera.position, (Real3{1, 2, 5}));
    EXPECT_EQ(s.camera.target, (Real3{0, 0.5, 0}));
    EXPECT_EQ(s.camera.up, (Real3{0, 1, 0}));
    EXPECT_FALSE(s.camera.perspective);
    EXPECT_EQ(s.camera.fov_y, 45);
    EXPECT_EQ(s.camera.ortho_height, 3.5);
    EXPECT_EQ(s.camera.near, 0.5);
    EXPECT_EQ(s.camera.far, 50);
    EXPECT_EQ(s.ambient, (Real3{0.1, 0.15, 0.2}));

    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].kind, LightKind::directional);
    EXPECT_EQ(s.lights[0].intensity, (Real3{0.8, 0.8, 0.7}));
    EXPECT_NEAR(s.lights[0].direction[0], 0, 1e-15);
    EXPECT_NEAR(s.lights[0].direction[1], 0.6, 1e-15);
    EXPECT_NEAR(s.lights[0].direction[2], 0.8, 1e-15);
    EXPECT_EQ(s.lights[1].kind, LightKind::point);
    EXPECT_EQ(s.lights[1].intensity, (Real3{2, 2, 2}));
    EXPECT_EQ(s.lights[1].position, (Real3{-2, 3, 1}));
    EXPECT_EQ(s.lights[1].a, 1);
    EXPECT_EQ(s.lights[1].b, 0.5);
    EXPECT_EQ(s.lights[1].c, 0.25);
    EXPECT_EQ(s.lights[2].kind, LightKind::spot);
    EXPECT_EQ(s.lights[2].intensity, (Real3{31, 10, 0}));
    EXPECT_EQ(s.lights[2].position, (Real3{0, 4, 0}));
    EXPECT_EQ(s.lights[2].axis, (Real3{0, -1, 0}));
    EXPECT_EQ(s.lights[2].cutoff, 30);
    EXPECT_EQ(s.lights[2].falloff, 8);
    EXPECT_EQ(s.lights[2].a, 0);
    EXPECT_EQ(s.lights[2].b, 0);
    EXPECT_EQ(s.lights[2].c, 65535);

    ASSERT_EQ(s.materials.size(), 2u);
    const MaterialDesc& brass = s.materials[0];
    EXPECT_EQ(brass.name, "brass");
    EXPECT_EQ(brass.ka, (Real3{0.3, 0.2, 0.1}));
    EXPECT_EQ(brass.kd, (Real3{0.8, 0.6, 0.2}));
    EXPECT_EQ(brass.ks, (Real3{1, 0.9, 0.5}));
    EXPECT_EQ(brass.n, 64.5);
    EXPECT_TRUE(brass.blinn);
    EXPECT_EQ(s.materials[1].name, "chalk");
    EXPECT_FALSE(s.materials[1].blinn);
    EXPECT_EQ(s.materials[1].n, 1);

    ASSERT_EQ(s.objects.size(), 6u);
    const ObjectDesc& ball = s.objects[0];
    EXPECT_EQ(ball.name, "ball");
    EXPECT_EQ(ball.material, 0u);
    EXPECT_EQ(ball.mesh.positions.size(), 2u + 7u * 16u);
    EXPECT_EQ(ball.mesh.positions[0], (Real3{0, 0.5, 0}));
    EXPECT_EQ(ball.transform.translate, (Real3{1, 0, -1}));
    EXPECT_EQ(ball.transform.rotate, (Real3{10, 20, 30}));
    EXPECT_EQ(ball.transform.scale, (Real3{2, 2, 2}));
    EXPECT_EQ(ball.shading, Shading::phong);
    EXPECT_TRUE(ball.use_mesh_normals);
    EXPECT_EQ(ball.crease, 60);
    EXPECT_FALSE(ball.cull_backfaces);
    EXPECT_TRUE(ball.perspective_correct);
    EXPECT_EQ(ball.spin, 1.5);
    EXPECT_EQ(ball.tilt, -20);

    const ObjectDesc& box = s.objects[1];
    EXPECT_EQ(box.material, 1u);
    EXPECT_EQ(box.mesh.positions.size(), 8u);
    EXPECT_EQ(box.mesh.positions[7], (Real3{0.375, 0.375, 0.375}));
    EXPECT_EQ(box.transform.scale, (Real3{1, 2, -3}));
    EXPECT_EQ(box.shading, Shading::flat);
    EXPECT_EQ(box.normals, NormalMode::face);
    EXPECT_FALSE(box.use_mesh_normals);
    EXPECT_TRUE(box.cull_backfaces);
    EXPECT_FALSE(box.perspective_correct);

    const ObjectDesc& ring = s.objects[2];
    EXPECT_EQ(ring.mesh.positions.size(), 72u);
    EXPECT_EQ(ring.mesh.positions[0], (Real3{2, 0, 0}));
    EXPECT_EQ(ring.shading, Shading::gouraud);
    EXPECT_EQ(ring.normals, NormalMode::area);
    EXPECT_EQ(ring.crease, 0);

    const ObjectDesc& floor = s.objects[3];
    EXPECT_EQ(floor.mesh.positions.size(), 20u);
    EXPECT_EQ(floor.mesh.positions[0], (Real3{-2, 0, -1.5}));
    EXPECT_EQ(floor.normals, NormalMode::angle);
    EXPECT_EQ(floor.crease, 180);

    // OBJ paths are relative to the scene file's directory; normals kept only for normals = "mesh".
    EXPECT_EQ(s.objects[4].mesh.positions.size(), 9u);
    EXPECT_EQ(s.objects[4].mesh.triangles.size(), 6u);
    EXPECT_EQ(s.objects[5].name, "cube with normals");
    EXPECT_TRUE(s.objects[5].use_mesh_normals);
    EXPECT_EQ(s.objects[5].mesh.positions.size(), 24u);
    EXPECT_EQ(s.objects[5].mesh.normals.size(), 24u);
}

TEST(SceneFile, DefaultsMatchTheHeader) {
    const Scene s = load_scene(data("scenes/minimal.toml"));
    const Scene d;
    const Camera c;
    EXPECT_EQ(s.width, d.width);
    EXPECT_EQ(s.height, d.height);
    EXPECT_EQ(s.format, d.format);
    EXPECT_EQ(s.background, d.background);
    EXPECT_EQ(s.camera.position, c.position);
    EXPECT_EQ(s.camera.target, c.target);
    EXPECT_EQ(s.camera.up, c.up);
    EXPECT_EQ(s.camera.perspective, c.perspective);
    EXPECT_EQ(s.camera.fov_y, c.fov_y);
    EXPECT_EQ(s.camera.ortho_height, c.ortho_height);
    EXPECT_EQ(s.camera.near, c.near);
    EXPECT_EQ(s.camera.far, c.far);
    EXPECT_EQ(s.ambient, d.ambient);
    EXPECT_TRUE(s.lights.empty());
    ASSERT_EQ(s.materials.size(), 1u);
    const MaterialDesc md;
    EXPECT_EQ(s.materials[0].ka, md.ka);
    EXPECT_EQ(s.materials[0].kd, md.kd);
    EXPECT_EQ(s.materials[0].ks, md.ks);
    EXPECT_EQ(s.materials[0].n, md.n);
    EXPECT_EQ(s.materials[0].blinn, md.blinn);
    ASSERT_EQ(s.objects.size(), 1u);
    const ObjectDesc od;
    const ObjectDesc& o = s.objects[0];
    EXPECT_EQ(o.name, "object[0]");
    EXPECT_EQ(o.transform.translate, od.transform.translate);
    EXPECT_EQ(o.transform.rotate, od.transform.rotate);
    EXPECT_EQ(o.transform.scale, od.transform.scale);
    EXPECT_EQ(o.shading, od.shading);
    EXPECT_EQ(o.normals, od.normals);
    EXPECT_EQ(o.use_mesh_normals, od.use_mesh_normals);
    EXPECT_EQ(o.crease, od.crease);
    EXPECT_EQ(o.cull_backfaces, od.cull_backfaces);
    EXPECT_EQ(o.perspective_correct, od.perspective_correct);
    EXPECT_EQ(o.spin, od.spin);
    EXPECT_EQ(o.tilt, od.tilt);
    EXPECT_EQ(o.mesh.positions.size(), 994u);  // sphere defaults: 32 × 32, radius 1
    EXPECT_EQ(o.mesh.positions[0], (Real3{0, 1, 0}));
}

TEST(SceneFile, StandardSphereHas994VerticesAnd1984Triangles) {
    const Scene s = load_scene(data("scenes/standard_sphere.toml"));
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].mesh.positions.size(), 994u);
    EXPECT_EQ(s.objects[0].mesh.triangles.size(), 1984u);
}

TEST(SceneFile, LightsOfEveryTypeTakeTheirDefaults) {
    const std::string path = write_file("light_defaults.toml", R"([[light]]
type = "directional"
direction = [0, 0, 2]
[[light]]
type = "point"
position = [1, 2, 3]
[[light]]
type = "spot"
position = [0, 0, 0]
axis = [0, 0, -0.5]
[[material]]
name = "m"
[[object]]
material = "m"
mesh = { primitive = "cube" }
)");
    const Scene s = load_scene(path);
    const LightDesc d;
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].direction, (Real3{0, 0, 1}));
    for (const LightDesc& l : s.lights) EXPECT_EQ(l.intensity, d.intensity);
    EXPECT_EQ(s.lights[1].a, d.a);
    EXPECT_EQ(s.lights[1].b, d.b);
    EXPECT_EQ(s.lights[1].c, d.c);
    EXPECT_EQ(s.lights[2].axis, (Real3{0, 0, -1}));
    EXPECT_EQ(s.lights[2].cutoff, d.cutoff);
    EXPECT_EQ(s.lights[2].falloff, d.falloff);
}

TEST(SceneFile, ObjPathIsRelativeToTheSceneFile) {
    // The same scene text in two directories finds the OBJ next to itself.
    for (const std::string dir : {"a", "b/c"}) {
        fs::create_directories(scratch() / dir / "meshes");
        fs::copy_file(data("obj/tetra_normals.obj"), scratch() / dir / "meshes" / "t.obj",
                      fs::copy_options::overwrite_existing);
        const std::string path = write_file(dir + "/scene.toml", R"([[material]]
name = "m"
[[object]]
material = "m"
normals = "mesh"
mesh = { obj = "meshes/t.obj" }
)");
        const Scene s = load_scene(path);
        EXPECT_EQ(s.objects[0].mesh.positions.size(), 4u);
        EXPECT_EQ(s.objects[0].mesh.normals.size(), 4u);
    }
}

TEST(SceneFile, ObjNormalsAreIgnoredUnlessAskedFor) {
    // normals = "angle": the cube's positions stay shared (8), so the estimator sees its edges.
    const std::string path = write_file("cube_obj/scene.toml",
                                        "[[material]]\nname = \"m\"\n[[object]]\nmaterial = \"m\"\n"
                                        "mesh = { obj = \"" +
                                            data("obj/cube_normals.obj") + "\" }\n");
    const Scene s = load_scene(path);
    EXPECT_EQ(s.objects[0].mesh.positions.size(), 8u);
    EXPECT_TRUE(s.objects[0].mesh.normals.empty());
}

TEST(SceneFile, TheFormatDocumentsExampleLoads) {
    std::ifstream in(std::string(GLINT_TEST_DATA) + "/../../sim/scenes/FORMAT.md");
    ASSERT_TRUE(in) << "sim/scenes/FORMAT.md";
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string doc = buf.str();
    const std::size_t heading = doc.find("## Complete example");
    ASSERT_NE(heading, std::string::npos);
    const std::size_t begin = doc.find("```toml\n", heading);
    ASSERT_NE(begin, std::string::npos);
    const std::size_t end = doc.find("```", begin + 8);
    ASSERT_NE(end, std::string::npos);
    fs::create_directories(scratch() / "example" / "meshes");
    fs::copy_file(data("obj/cube_normals.obj"), scratch() / "example" / "meshes" / "cube.obj",
                  fs::copy_options::overwrite_existing);
    const std::string path = write_file("example/scene.toml", doc.substr(begin + 8, end - begin - 8));
    try {
        const Scene s = load_scene(path);
        EXPECT_EQ(s.lights.size(), 3u);
        EXPECT_EQ(s.materials.size(), 2u);
        EXPECT_EQ(s.objects.size(), 5u);
        EXPECT_EQ(s.objects[0].mesh.positions.size(), 994u);
        EXPECT_EQ(s.objects[4].mesh.triangles.size(), 64u * 36u - 8u * 6u);
    } catch (const SceneError& e) {
        ADD_FAILURE() << e.what();
    }
}

// ---------------------------------------------------------------------------------------------------------
// Scenes that do not load: every class of error, each message naming the file, the line and the field.

void expect_scene_error(const std::string& path, int line, const std::string& field, const std::string& text) {
    try {
        load_scene(path);
        ADD_FAILURE() << path << ": loaded without error";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), path) << what;
        EXPECT_EQ(e.line(), line) << what;
        EXPECT_EQ(e.field(), field) << what;
        EXPECT_EQ(what.rfind(path + ":" + std::to_string(line) + ": " + field + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(text), std::string::npos) << what << "\n  should contain: " << text;
    }
}

struct BadFile {
    const char* file;  // in tests/data/bad
    int line;
    const char* field;
    const char* text;
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.file; }

class BadSceneFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadSceneFile, NamesFileLineAndField) {
    const BadFile& b = GetParam();
    expect_scene_error(data(std::string("bad/") + b.file), b.line, b.field, b.text);
}

std::string test_name(const std::string& file) {
    std::string name;
    bool upper = true;
    for (const char c : file.substr(0, file.find('.'))) {
        if (c == '_') {
            upper = true;
        } else {
            name += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
            upper = false;
        }
    }
    return name;
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BadSceneFile,
    ::testing::Values(
        BadFile{"syntax.toml", 4, "image.width", "TOML syntax error"},
        BadFile{"unknown_table.toml", 5, "lights", "unknown table [lights]"},
        BadFile{"unknown_key_top.toml", 2, "title", "unknown top-level key 'title'"},
        BadFile{"unknown_key_camera.toml", 4, "camera.fovy", "unknown key 'fovy' in [camera]"},
        BadFile{"unknown_key_light.toml", 9, "light[1].colour", "unknown key 'colour'"},
        BadFile{"light_key_not_for_type.toml", 5, "light[0].position", "does not apply to a directional light"},
        BadFile{"unknown_key_material.toml", 4, "material[0].shininess", "unknown key 'shininess'"},
        BadFile{"unknown_key_object.toml", 8, "object[0].position", "unknown key 'position' in [[object]]"},
        BadFile{"unknown_key_mesh.toml", 9, "object[0].mesh.slicez", "unknown key 'slicez' in a sphere mesh"},
        BadFile{"wrong_type_string.toml", 4, "camera.fov", "expected a number, got a string"},
        BadFile{"wrong_type_array_length.toml", 5, "light[0].intensity",
                "expected an array of 3 numbers, got an array of 2"},
        BadFile{"wrong_type_integer.toml", 3, "image.width", "expected an integer"},
        BadFile{"wrong_type_single_light.toml", 2, "light", "write [[light]]"},
        BadFile{"range_kd.toml", 4, "material[0].kd", "each channel must be in [0, 1], but g is 1.2"},
        BadFile{"range_near_far.toml", 4, "camera.far", "near (10) must be less than far (10)"},
        BadFile{"missing_mesh.toml", 5, "object[0].mesh", "required key missing"},
        BadFile{"missing_light_type.toml", 2, "light[0].type", "required key missing"},
        BadFile{"missing_mesh_source.toml", 7, "object[0].mesh.obj", "required key missing"},
        BadFile{"unknown_enum.toml", 8, "object[0].shading", "unknown value \"smooth\""},
        BadFile{"undefined_material.toml", 6, "object[0].material", "no material named \"silver\""},
        BadFile{"duplicate_material.toml", 7, "material[1].name",
                "duplicate material name \"gold\" (first defined at line 3)"},
        BadFile{"missing_obj.toml", 7, "object[0].mesh.obj", "obj/no_such_mesh.obj': no such file"},
        BadFile{"malformed_obj_index.toml", 7, "object[0].mesh.obj",
                "obj/bad_index.obj:7: f: vertex index 7 is out of range"},
        BadFile{"malformed_obj_short_face.toml", 8, "object[0].mesh.obj",
                "obj/short_face.obj:5: f: a face needs at least 3 vertices"},
        BadFile{"malformed_obj_number.toml", 7, "object[0].mesh.obj",
                "obj/bad_number.obj:2: v: 'zero' is not a finite number"},
        BadFile{"empty_obj.toml", 7, "object[0].mesh.obj", "obj/empty.obj:0: f: the OBJ file has no faces"},
        BadFile{"no_objects.toml", 0, "object", "the scene has no objects"},
        BadFile{"mixed_normals.toml", 7, "object[0].normals", "mixes faces with normals (line 7) and without (line 8)"},
        BadFile{"mesh_normals_missing.toml", 8, "object[0].normals", "has no normals"},
        BadFile{"too_many_vertices.toml", 7, "object[0].mesh.primitive",
                "has 65538 vertices; the renderer's 16-bit indices allow at most 65535"},
        BadFile{"too_many_triangles.toml", 8, "object[0].mesh.primitive", "has 65536 triangles"},
        BadFile{"teapot_missing_patches.toml", 7, "object[0].mesh.patches",
                "bad/no_such_teapot.iv: no such file (Newell's patches come with Debian's package inventor-data"},
        BadFile{"no_such_scene.toml", 0, "file", "no such file"}),
    [](const ::testing::TestParamInfo<BadFile>& p) { return test_name(p.param.file); });

// The same rules on many single values, each written into an otherwise valid scene.
struct BadValue {
    const char* name;
    const char* toml;  // appended to a valid scene of 5 lines
    int line;          // within `toml`, from 1
    const char* field;
    const char* text;
};

void PrintTo(const BadValue& b, std::ostream* os) { *os << b.name; }

class BadSceneValue : public ::testing::TestWithParam<BadValue> {};

TEST_P(BadSceneValue, NamesFileLineAndField) {
    const BadValue& b = GetParam();
    const std::string path = write_file(std::string("values/") + b.name + ".toml", kBase + b.toml);
    expect_scene_error(path, 5 + b.line, b.field, b.text);
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BadSceneValue,
    ::testing::Values(
        // out of range
        BadValue{"NegativeIntensity", "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nintensity = [1, -0.5, 1]\n",
                 4, "light[0].intensity", "but g is -0.5"},
        BadValue{"IntensityAbove31",
                 "[[light]]\ntype = \"directional\"\ndirection = [0, 0, 1]\nintensity = [32, 1, 1]\n", 4,
                 "light[0].intensity", "must be in [0, 31]"},
        BadValue{"NegativeAmbient", "[ambient]\nintensity = [-1, 0, 0]\n", 2, "ambient.intensity", "but r is -1"},
        BadValue{"KsAbove1", "[[material]]\nname = \"k\"\nks = [0, 0, 1.01]\n", 3, "material[1].ks", "but b is 1.01"},
        BadValue{"NBelow1", "[[material]]\nname = \"k\"\nn = 0.5\n", 3, "material[1].n", "must be in [1, 1000000]"},
        BadValue{"NAbove1e6", "[[material]]\nname = \"k\"\nn = 2e6\n", 3, "material[1].n", "must be in [1, 1000000]"},
        BadValue{"CutoffAbove90", "[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\naxis = [0, -1, 0]\ncutoff = 91\n",
                 5, "light[0].cutoff", "must be in [0, 90] degrees"},
        BadValue{"FalloffBetween0And1",
                 "[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\naxis = [0, -1, 0]\nfalloff = 0.5\n", 5,
                 "light[0].falloff", "must be 0 (no falloff) or in [1, 1e6]"},
        BadValue{"NegativeAttenuation", "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [1, -1, 0]\n",
                 4, "light[0].attenuation", "but b is -1"},
        BadValue{"AttenuationAbove65535",
                 "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [1, 0, 70000]\n", 4,
                 "light[0].attenuation", "must be in [0, 65535]"},
        BadValue{"ZeroDirection", "[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n", 3, "light[0].direction",
                 "must be a non-zero vector"},
        BadValue{"ZeroAxis", "[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\naxis = [0, 0, 0]\n", 4, "light[0].axis",
                 "must be a non-zero vector"},
        BadValue{"NearAboveFar", "[camera]\nnear = 20\nfar = 10\n", 3, "camera.far", "must be less than far"},
        BadValue{"NearAboveDefaultFar", "[camera]\nnear = 200\n", 2, "camera.near", "must be less than far (100)"},
        BadValue{"NearZero", "[camera]\nnear = 0\n", 2, "camera.near", "must be > 0"},
        BadValue{"Fov180", "[camera]\nfov = 180\n", 2, "camera.fov", "must be in (0, 180) degrees"},
        BadValue{"OrthoHeightZero", "[camera]\nheight = 0\n", 2, "camera.height", "must be > 0"},
        BadValue{"TargetIsPosition", "[camera]\nposition = [1, 1, 1]\ntarget = [1, 1, 1]\n", 3, "camera.target",
                 "target equals its position"},
        BadValue{"UpAlongView", "[camera]\nposition = [0, 5, 0]\ntarget = [0, 0, 0]\nup = [0, 2, 0]\n", 4, "camera.up",
                 "is parallel to the view direction"},
        BadValue{"WidthZero", "[image]\nwidth = 0\n", 2, "image.width", "must be in [1, 4096], got 0"},
        BadValue{"Width5000", "[image]\nwidth = 5000\n", 2, "image.width", "must be in [1, 4096], got 5000"},
        BadValue{"BackgroundAbove1", "[image]\nbackground = [0, 2, 0]\n", 2, "image.background", "but g is 2"},
        BadValue{"ZeroScale", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\nscale = 0\n", 4,
                 "object[1].scale", "must be non-zero"},
        BadValue{"ZeroScaleComponent",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\nscale = [1, 0, 1]\n", 4,
                 "object[1].scale", "must be non-zero"},
        BadValue{"CreaseAbove180", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\ncrease = 181\n", 4,
                 "object[1].crease", "must be in [0, 180] degrees"},
        BadValue{"SphereTwoSlices", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"sphere\", slices = 2 }\n", 3,
                 "object[1].mesh.slices", "must be in [3, 65535], got 2"},
        BadValue{"SphereOneStack", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"sphere\", stacks = 1 }\n", 3,
                 "object[1].mesh.stacks", "must be in [2, 65535], got 1"},
        BadValue{"NegativeRadius", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"sphere\", radius = -1 }\n", 3,
                 "object[1].mesh.radius", "must be > 0"},
        BadValue{"TorusMinorNotBelowMajor",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"torus\", major = 1, minor = 1 }\n", 3,
                 "object[1].mesh.minor", "must be less than major"},
        BadValue{"TeapotOneSegment", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"teapot\", segments = 1 }\n",
                 3, "object[1].mesh.segments", "must be in [2, 32], got 1"},
        BadValue{"Teapot33Segments", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"teapot\", segments = 33 }\n",
                 3, "object[1].mesh.segments", "must be in [2, 32], got 33"},
        BadValue{"TeapotEmptyPatches",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"teapot\", patches = \"\" }\n", 3,
                 "object[1].mesh.patches", "must name a patch file"},
        BadValue{"TeapotWithMeshNormals",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"teapot\" }\nnormals = \"mesh\"\n", 4,
                 "object[1].normals", "the teapot primitive has no normals"},
        BadValue{"PlaneZeroSegments",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"plane\", segments_x = 0 }\n", 3,
                 "object[1].mesh.segments_x", "must be in [1, 65535]"},
        BadValue{"InfiniteNumber", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\nspin = inf\n", 4,
                 "object[1].spin", "must be a finite number"},
        // wrong type
        BadValue{"VectorOfStrings", "[camera]\nposition = [\"0\", 0, 0]\n", 2, "camera.position[0]",
                 "expected a number, got a string"},
        BadValue{"VectorOfFour", "[camera]\nup = [0, 1, 0, 0]\n", 2, "camera.up", "got an array of 4"},
        BadValue{"NumberForVector", "[camera]\ntarget = 0\n", 2, "camera.target",
                 "expected an array of 3 numbers, got an integer"},
        BadValue{"StringForBool",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\ncull_backfaces = \"yes\"\n", 4,
                 "object[1].cull_backfaces", "expected a boolean"},
        BadValue{"NumberForName", "[[material]]\nname = 7\n", 2, "material[1].name",
                 "expected a string, got an integer"},
        BadValue{"MeshAsString", "[[object]]\nmaterial = \"m\"\nmesh = \"sphere\"\n", 3, "object[1].mesh",
                 "expected a table, got a string"},
        BadValue{"FloatSegments", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"plane\", segments_z = 2.0 }\n",
                 3, "object[1].mesh.segments_z", "expected an integer"},
        // unknown words, keys of another primitive, both mesh sources
        BadValue{"UnknownLightType", "[[light]]\ntype = \"area\"\n", 2, "light[0].type", "unknown value \"area\""},
        BadValue{"UnknownProjection", "[camera]\nprojection = \"fisheye\"\n", 2, "camera.projection",
                 "unknown value \"fisheye\""},
        BadValue{"UnknownFormat", "[image]\nformat = \"rgba8888\"\n", 2, "image.format", "unknown value \"rgba8888\""},
        BadValue{"UnknownSpecular", "[[material]]\nname = \"k\"\nspecular = \"cook-torrance\"\n", 3,
                 "material[1].specular", "unknown value"},
        BadValue{"UnknownNormals",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\nnormals = \"smooth\"\n", 4,
                 "object[1].normals", "unknown value \"smooth\""},
        BadValue{"UnknownPrimitive", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cone\" }\n", 3,
                 "object[1].mesh.primitive", "unknown value \"cone\""},
        BadValue{"SphereKeyOnTeapot", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"teapot\", slices = 8 }\n",
                 3, "object[1].mesh.slices", "does not apply to a teapot primitive"},
        BadValue{"KeyOfAnotherPrimitive", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\", radius = 2 }\n",
                 3, "object[1].mesh.radius", "does not apply to a cube primitive"},
        BadValue{"ObjAndPrimitive", "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\", obj = \"x.obj\" }\n",
                 3, "object[1].mesh.primitive", "either obj or primitive"},
        BadValue{"SpotKeyOnPoint", "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\ncutoff = 10\n", 4,
                 "light[0].cutoff", "does not apply to a point light"},
        BadValue{"CubeWithMeshNormals",
                 "[[object]]\nmaterial = \"m\"\nmesh = { primitive = \"cube\" }\nnormals = \"mesh\"\n", 4,
                 "object[1].normals", "the cube primitive has no normals"},
        // missing keys
        BadValue{"ObjectWithoutMaterial", "[[object]]\nmesh = { primitive = \"cube\" }\n", 1, "object[1].material",
                 "required key missing"},
        BadValue{"MaterialWithoutName", "[[material]]\nkd = [1, 1, 1]\n", 1, "material[1].name",
                 "required key missing"},
        BadValue{"DirectionalWithoutDirection", "[[light]]\ntype = \"directional\"\n", 1, "light[0].direction",
                 "required key missing"},
        BadValue{"PointWithoutPosition", "[[light]]\ntype = \"point\"\n", 1, "light[0].position",
                 "required key missing"},
        BadValue{"EmptyMaterialName", "[[material]]\nname = \"\"\n", 2, "material[1].name", "must not be empty"},
        // TOML syntax errors of other kinds
        BadValue{"DuplicateKey", "[image]\nwidth = 10\nwidth = 20\n", 3, "image.width", "TOML syntax error"},
        BadValue{"UnterminatedString", "[[light]]\ntype = \"point\n", 2, "light[0].type", "TOML syntax error"}),
    [](const ::testing::TestParamInfo<BadValue>& p) { return std::string(p.param.name); });

TEST(SceneFile, TopLevelValuesOfTheWrongType) {
    expect_scene_error(write_file("top/ambient.toml", "ambient = [0.2, 0.2, 0.2]\n" + kBase), 1, "ambient",
                       "expected the table [ambient] with intensity = [r, g, b], got an array");
    expect_scene_error(write_file("top/image.toml", "image = [1, 2]\n" + kBase), 1, "image",
                       "expected a table, got an array");
    expect_scene_error(write_file("top/light.toml", "light = 3\n" + kBase), 1, "light",
                       "expected an array of tables [[light]], got an integer");
    expect_scene_error(write_file("top/object.toml", "object = [{ material = \"m\" }, 2]\n"), 1, "object[1]",
                       "expected a table, got an integer");
}

TEST(SceneFile, ObjOverTheVertexLimitIsRejected) {
    // A 256 × 256 grid of quads: 257² = 66049 vertices (and 131072 triangles).
    std::string obj;
    for (int z = 0; z <= 256; ++z)
        for (int x = 0; x <= 256; ++x) obj += "v " + std::to_string(x) + " 0 " + std::to_string(z) + "\n";
    for (int z = 0; z < 256; ++z)
        for (int x = 0; x < 256; ++x) {
            const int a = z * 257 + x + 1;
            obj += "f " + std::to_string(a) + " " + std::to_string(a + 257) + " " + std::to_string(a + 258) + " " +
                   std::to_string(a + 1) + "\n";
        }
    write_file("big/grid.obj", obj);
    const std::string path = write_file(
        "big/scene.toml", "[[material]]\nname = \"m\"\n[[object]]\nmaterial = \"m\"\nmesh = { obj = \"grid.obj\" }\n");
    expect_scene_error(path, 5, "object[0].mesh.obj",
                       "has 66049 vertices; the renderer's 16-bit indices allow at most 65535");
    EXPECT_EQ(load_obj((scratch() / "big" / "grid.obj").string()).positions.size(),
              66049u);  // load_obj itself has no limit
}

TEST(SceneFile, ADirectoryIsNotASceneFile) { expect_scene_error(data("scenes"), 0, "file", "is a directory"); }

// ---------------------------------------------------------------------------------------------------------
// The teapot: Newell's patches from Debian's inventor-data (installed by .ci/install-deps), and patch files
// of our own written here in binary Open Inventor 2.1.

// Writes the subset of binary Open Inventor 2.1 that sim/scene/inventor.cpp reads (big-endian, 4-byte aligned).
class InventorWriter {
public:
    std::string bytes = "#Inventor V2.1 binary  \n";

    InventorWriter& u32(std::uint32_t v) {
        for (int shift = 24; shift >= 0; shift -= 8) bytes += static_cast<char>((v >> shift) & 0xFF);
        return *this;
    }
    InventorWriter& f32(double v) { return u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
    InventorWriter& str(const std::string& s) {
        u32(static_cast<std::uint32_t>(s.size()));
        bytes += s;
        bytes.append((4 - s.size() % 4) % 4, '\0');
        return *this;
    }
    InventorWriter& separator(std::uint32_t children) { return str("Separator").u32(2).u32(0).u32(children); }
    InventorWriter& info(const std::string& text) { return str("Info").u32(0).u32(1).str("string").str(text).u32(0); }
    InventorWriter& coordinates(const std::vector<Real3>& points) {
        str("Coordinate3").u32(0).u32(1).str("point").u32(static_cast<std::uint32_t>(points.size()));
        for (const Real3& p : points) f32(p[0]).f32(p[1]).f32(p[2]);
        return u32(0);
    }
    InventorWriter& nurbs(std::uint32_t nu, std::uint32_t nv, const std::vector<double>& uknots,
                          const std::vector<double>& vknots) {
        str("NurbsSurface").u32(0).u32(4);
        str("numUControlPoints").u32(nu).u32(0);
        str("numVControlPoints").u32(nv).u32(0);
        str("uKnotVector").u32(static_cast<std::uint32_t>(uknots.size()));
        for (const double k : uknots) f32(k);
        u32(0).str("vKnotVector").u32(static_cast<std::uint32_t>(vknots.size()));
        for (const double k : vknots) f32(k);
        return u32(0);
    }
    // A Bézier patch as the teapot's file stores one: a Separator holding its points and its surface.
    InventorWriter& patch(const std::vector<Real3>& points) {
        return separator(2).coordinates(points).nurbs(4, 4, bezier_knots, bezier_knots);
    }
    std::string write(const std::string& name) const { return write_file(name, bytes); }

    static inline const std::vector<double> bezier_knots = {0, 0, 0, 0, 1, 1, 1, 1};
};

// The six faces of a cube of half-side h about `centre` as flat bicubic patches, each front side (∂P/∂u ×
// ∂P/∂v, u varying fastest in the file) outward.
std::vector<std::vector<Real3>> cube_patches(const Real3& centre, double h) {
    struct Face {
        Real3 n, u, v;  // u × v = n
    };
    const Face faces[6] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                           {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                           {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    std::vector<std::vector<Real3>> out;
    for (const Face& f : faces) {
        std::vector<Real3> p;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const double a = h * (2.0 * i / 3 - 1), b = h * (2.0 * j / 3 - 1);
                Real3 q{};
                for (std::size_t k = 0; k < 3; ++k) q[k] = centre[k] + h * f.n[k] + a * f.u[k] + b * f.v[k];
                p.push_back(q);
            }
        out.push_back(p);
    }
    return out;
}

std::string cube_patch_file(const std::string& name) {
    InventorWriter w;
    w.separator(7).info("a cube of six flat patches, for the tests");
    for (const auto& p : cube_patches({10, 11, 12}, 1.5)) w.patch(p);
    return w.write(name);
}

// Connected components of a mesh (triangles sharing a vertex), as a component index per triangle.
std::vector<int> components(const MeshData& m, int& count) {
    std::vector<std::uint32_t> parent(m.positions.size());
    for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto root = [&](std::uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (const auto& t : m.triangles) {
        parent[root(t[1])] = root(t[0]);
        parent[root(t[2])] = root(t[0]);
    }
    std::map<std::uint32_t, int> ids;
    std::vector<int> out;
    for (const auto& t : m.triangles)
        out.push_back(ids.emplace(root(t[0]), static_cast<int>(ids.size())).first->second);
    count = static_cast<int>(ids.size());
    return out;
}

struct EdgeCensus {
    int repeated = 0;                   // directed edges used by more than one triangle
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // directed edges without their reverse
};

EdgeCensus edge_census(const MeshData& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& t : m.triangles)
        for (std::size_t k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    EdgeCensus c;
    for (const auto& [e, n] : edges) {
        if (n > 1) ++c.repeated;
        if (!edges.contains({e.second, e.first})) c.boundary.push_back(e);
    }
    return c;
}

// The boundary as closed loops: the number of loops, or -1 if a boundary vertex does not have exactly one
// boundary edge in and one out.
int boundary_loops(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& boundary) {
    std::map<std::uint32_t, std::uint32_t> next;
    std::map<std::uint32_t, int> in;
    for (const auto& [a, b] : boundary) {
        if (!next.emplace(a, b).second) return -1;
        if (++in[b] > 1) return -1;
    }
    int loops = 0;
    std::set<std::uint32_t> seen;
    for (const auto& [start, unused] : next) {
        if (seen.contains(start)) continue;
        ++loops;
        for (std::uint32_t v = start; seen.insert(v).second;) {
            const auto it = next.find(v);
            if (it == next.end()) return -1;
            v = it->second;
        }
    }
    return loops;
}

TEST(Teapot, CountsFollowTheFormula) {
    // Debian's 32 patches at s segments: 32·(s+1)² grid points welded along the seams to 32·s² + 4·s + 2
    // vertices (the lower end of the handle touches the body at a point that stays two vertices), and 64·s²
    // triangles less the 8·s around the two points where patch edges collapse (knob top, bottom centre).
    for (const int s : {2, 3, 8, 13, 32}) {
        SCOPED_TRACE(s);
        const MeshData m = teapot(s);
        EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(32 * s * s + 4 * s + 2));
        EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(64 * s * s - 8 * s));
        EXPECT_TRUE(m.normals.empty());
    }
    const MeshData m = teapot();
    EXPECT_EQ(m.positions.size(), 2082u);
    EXPECT_EQ(m.triangles.size(), 4032u);
}

TEST(Teapot, HasNoDegenerateTriangles) {
    for (const int s : {2, 8, 32}) {
        SCOPED_TRACE(s);
        const MeshData m = teapot(s);
        expect_well_formed(m);
        double smallest = 1e9;
        for (const auto& t : m.triangles) smallest = std::min(smallest, length(face_normal(m, t)) / 2);
        std::printf("teapot, %d segments: smallest triangle area %.3g (the teapot is 2 wide)\n", s, smallest);
        EXPECT_GT(smallest, 1e-7);
    }
}

TEST(Teapot, IsOrientedConsistentlyAndClosedWhereNewellsIs) {
    for (const int s : {2, 8}) {
        SCOPED_TRACE(s);
        const MeshData m = teapot(s);
        // Every edge inside a part is shared by two triangles in opposite directions: the seams are welded.
        const EdgeCensus c = edge_census(m);
        EXPECT_EQ(c.repeated, 0);
        // Open edges only where Newell's surface has them: the rim's inner lip, the lid's edge and both ends of
        // the handle and of the spout, one loop of 4 patch edges each. The bottom closes the body.
        EXPECT_EQ(c.boundary.size(), static_cast<std::size_t>(16 * s))
            << "rim lip and lid edge 4·s each, the two ends of the handle and of the spout 2·s each";
        EXPECT_EQ(boundary_loops(c.boundary), 6);
        int parts = 0;
        components(m, parts);
        EXPECT_EQ(parts, 4) << "body with rim and bottom, lid, handle, spout";
    }
}

TEST(Teapot, EveryPartFacesOutward) {
    const MeshData m = teapot(8);
    int parts = 0;
    const std::vector<int> part = components(m, parts);
    ASSERT_EQ(parts, 4);
    // Each part is consistently oriented (IsOrientedConsistentlyAndClosedWhereNewellsIs), so one sign tells
    // its orientation: that of the volume it encloses, seen from its own centre, which is positive when its
    // triangles are counter-clockwise from outside (the open ends of the handle and spout are small).
    std::vector<Real3> centre(4, Real3{0, 0, 0});
    std::vector<double> weight(4, 0), volume(4, 0);
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const Real3 c = centroid(m, m.triangles[i]);
        for (std::size_t k = 0; k < 3; ++k) centre[static_cast<std::size_t>(part[i])][k] += c[k];
        weight[static_cast<std::size_t>(part[i])] += 1;
    }
    for (std::size_t p = 0; p < 4; ++p)
        for (std::size_t k = 0; k < 3; ++k) centre[p][k] /= weight[p];
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        const auto& t = m.triangles[i];
        const Real3& o = centre[static_cast<std::size_t>(part[i])];
        volume[static_cast<std::size_t>(part[i])] +=
            dot(sub(m.positions[t[0]], o), cross(sub(m.positions[t[1]], o), sub(m.positions[t[2]], o))) / 6;
    }
    for (std::size_t p = 0; p < 4; ++p) {
        std::printf("teapot part %zu: %4.0f triangles, centre (%.2f, %.2f, %.2f), volume %.4f\n", p, weight[p],
                    centre[p][0], centre[p][1], centre[p][2], volume[p]);
        EXPECT_GT(volume[p], 0) << "part " << p;
    }
    EXPECT_GT(signed_volume(m), 0);
}

TEST(Teapot, StandsYUpInTheUnitBox) {
    const MeshData m = teapot(16);
    Real3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
    std::size_t top = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        for (std::size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], m.positions[i][k]);
            hi[k] = std::max(hi[k], m.positions[i][k]);
        }
        if (m.positions[i][1] > m.positions[top][1]) top = i;
    }
    std::printf("teapot bounds: x [%.4f, %.4f], y [%.4f, %.4f], z [%.4f, %.4f]\n", lo[0], hi[0], lo[1], hi[1], lo[2],
                hi[2]);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_GE(lo[k], -1 - 1e-12);
        EXPECT_LE(hi[k], 1 + 1e-12);
    }
    // Longest from the handle (−x) to the spout (+x), which is nearly what the control points span.
    EXPECT_GT(hi[0] - lo[0], 1.95);
    EXPECT_LT(hi[1] - lo[1], hi[0] - lo[0]);
    // Symmetric about z = 0. Upright: the lowest point is the centre of the bottom (which bulges a little
    // downward), the highest the top of the lid's knob, right above it on the body's axis.
    EXPECT_NEAR(lo[2], -hi[2], 1e-6);
    std::size_t bottom = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i][1] < m.positions[bottom][1]) bottom = i;
    EXPECT_NEAR(m.positions[top][0], m.positions[bottom][0], 1e-6);
    EXPECT_NEAR(m.positions[top][2], 0, 1e-6);
    EXPECT_NEAR(m.positions[bottom][2], 0, 1e-6);
    // The spout's tip is the rightmost point (+x), high up.
    std::size_t spout = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i][0] > m.positions[spout][0]) spout = i;
    EXPECT_GT(m.positions[spout][1], 0.2);
}

TEST(Teapot, RejectsFewerThanTwoSegments) {
    EXPECT_THROW(teapot(1), std::invalid_argument);
    EXPECT_THROW(teapot(0), std::invalid_argument);
    EXPECT_THROW(teapot(-4), std::invalid_argument);
}

TEST(Teapot, AMissingPatchFileIsNamedWithTheDebianPackage) {
    const std::string path = (scratch() / "no_such_teapot.iv").string();
    try {
        teapot(8, path);
        ADD_FAILURE() << "teapot() returned";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "teapot: " + path +
                      ": no such file (Newell's patches come with Debian's package inventor-data, as "
                      "/usr/share/inventor/data/models/household/teapot.iv: apt-get install inventor-data)");
    }
}

TEST(Teapot, PatchesOfOurOwnAreWeldedIntoAClosedOutwardMesh) {
    // Six flat patches of a cube off the origin: welded along the cube's edges, placed in [-1, 1]³.
    const std::string path = cube_patch_file("patches/cube.iv");
    for (const int s : {2, 5}) {
        SCOPED_TRACE(s);
        const MeshData m = teapot(s, path);
        EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(6 * s * s + 2));
        EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(12 * s * s));
        expect_well_formed(m);
        expect_closed(m);
        EXPECT_NEAR(signed_volume(m), 8, 1e-9);
        for (const Real3& p : m.positions)
            EXPECT_NEAR(std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])}), 1, 1e-9);
    }
}

TEST(Teapot, ACollapsedPatchEdgeLosesItsDegenerateTriangles) {
    // One patch whose first row (v = 0) is a single point, like the teapot's knob top: each of its s quads
    // there keeps one triangle.
    std::vector<Real3> p;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) p.push_back(j == 0 ? Real3{0, 0, 0} : Real3{i - 1.5, 0.5 * j, 1.0 * j});
    InventorWriter w;
    w.patch(p);
    const MeshData m = teapot(6, w.write("patches/apex.iv"));
    EXPECT_EQ(m.positions.size(), 7u * 7u - 6u);
    EXPECT_EQ(m.triangles.size(), 2u * 36u - 6u);
    expect_well_formed(m);
}

struct BadPatches {
    const char* name;
    std::string bytes;
    long long offset;  // where the message says the problem is; -1: no offset (a problem with the file as a whole)
    const char* text;
};

void PrintTo(const BadPatches& b, std::ostream* os) { *os << b.name; }

std::vector<BadPatches> bad_patch_files() {
    const std::vector<Real3> points = cube_patches({0, 0, 0}, 1)[0];
    const std::vector<double>& bezier = InventorWriter::bezier_knots;
    auto size = [](const InventorWriter& w) { return static_cast<long long>(w.bytes.size()); };
    std::vector<BadPatches> out;
    out.push_back(
        {"Ascii", "#Inventor V2.1 ascii\n\nSeparator { }\n", 0, "only the binary format of Open Inventor 2.1"});
    out.push_back({"NotInventor", "solid teapot\nendsolid\n", 0, "not an Open Inventor 2.1 binary file"});
    out.push_back({"NoNewline", "#Inventor V2.1 binary", 21, "the header line has no end"});
    {
        InventorWriter w;
        w.separator(1).info("nothing");
        out.push_back({"NoPatches", w.bytes, size(w), "the file has no NurbsSurface"});
    }
    out.push_back({"UnknownNode", InventorWriter().str("Material").u32(0).u32(0).bytes, 24,
                   "node type 'Material' is not read"});
    {
        InventorWriter w;
        w.str("Coordinate3").u32(0).u32(1);
        const long long at = size(w);
        out.push_back({"UnknownField", w.str("vector").bytes, at, "field 'vector' of node Coordinate3 is not read"});
    }
    out.push_back({"InfoAsGroup", InventorWriter().str("Info").u32(2).u32(0).u32(0).bytes, 32,
                   "node Info is marked as a group"});
    {
        InventorWriter w;
        w.str("Info").u32(0).u32(1).str("string").str("x");
        const long long at = size(w);
        out.push_back({"FieldFlags", w.u32(1).bytes, at, "Info.string has field flags set"});
    }
    {
        InventorWriter w;
        w.separator(2).str("Coordinate3").u32(0).u32(1).str("point");
        const long long at = size(w);
        w.u32(16);
        for (int i = 0; i < 8; ++i) w.f32(0.5);  // 16 points promised, 2⅔ given
        out.push_back({"TruncatedPoints", w.bytes, at, "Coordinate3.point claims 16 values, more than the rest"});
    }
    {
        InventorWriter w;
        w.separator(2).coordinates(points).nurbs(4, 4, bezier, bezier);
        out.push_back({"TruncatedFlags", w.bytes.substr(0, w.bytes.size() - 2), size(w) - 4,
                       "the file ends inside the flags of NurbsSurface.vKnotVector"});
    }
    {
        std::vector<Real3> nan = points;
        nan[3][1] = std::numeric_limits<double>::quiet_NaN();
        InventorWriter prefix;
        prefix.str("Coordinate3").u32(0).u32(1).str("point").u32(16);
        const long long at = size(prefix) + 3 * 12 + 4;  // the y of point 3
        out.push_back({"NotANumber", InventorWriter().coordinates(nan).bytes,
                       at, "Coordinate3.point[3] is not a finite number"});
    }
    {
        InventorWriter w;
        w.coordinates(points);
        const long long at = size(w);
        out.push_back({"FiveByFour", InventorWriter(w).nurbs(5, 4, {0, 0, 0, 0, 0.5, 1, 1, 1, 1}, bezier).bytes, at,
                       "NurbsSurface #1 has 5 × 4 control points"});
        out.push_back({"TwoSpans", InventorWriter(w).nurbs(4, 4, {0, 0, 0, 0.5, 1, 1, 1, 1}, bezier).bytes, at,
                       "NurbsSurface #1: uKnotVector is not a single Bézier span"});
        out.push_back({"EmptySpan", InventorWriter(w).nurbs(4, 4, bezier, {1, 1, 1, 1, 1, 1, 1, 1}).bytes, at,
                       "vKnotVector is not a single Bézier span"});
    }
    {
        InventorWriter w;
        w.coordinates(std::vector<Real3>(points.begin(), points.begin() + 9));
        const long long at = size(w);
        out.push_back({"TooFewPoints", w.nurbs(4, 4, bezier, bezier).bytes, at,
                       "needs 16 control points, but the current Coordinate3 has 9"});
    }
    {
        // Coordinates set inside a Separator are gone after it.
        InventorWriter w;
        w.separator(2).separator(1).coordinates(points);
        const long long at = size(w);
        out.push_back({"CoordinatesOutOfScope", w.nurbs(4, 4, bezier, bezier).bytes, at,
                       "needs 16 control points, but the current Coordinate3 has 0"});
    }
    {
        InventorWriter w;
        w.str("Coordinate3").u32(0).u32(1).str("point");
        const long long at = size(w);
        out.push_back({"HugeCount", w.u32(0x40000000).bytes, at, "claims 1073741824 values"});
    }
    return out;
}

class BadPatchFile : public ::testing::TestWithParam<BadPatches> {};

TEST_P(BadPatchFile, IsRejectedWithTheFileAndWhere) {
    const BadPatches& b = GetParam();
    const std::string path = write_file(std::string("patches/bad_") + b.name + ".iv", b.bytes);
    try {
        teapot(4, path);
        ADD_FAILURE() << "read without error";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        const std::string where = "teapot: " + path + ": byte " + std::to_string(b.offset) + ": ";
        EXPECT_EQ(what.rfind(where, 0), 0u) << what << "\n  should start with: " << where;
        EXPECT_NE(what.find(b.text), std::string::npos) << what << "\n  should contain: " << b.text;
    }
}

INSTANTIATE_TEST_SUITE_P(Errors, BadPatchFile, ::testing::ValuesIn(bad_patch_files()),
                         [](const ::testing::TestParamInfo<BadPatches>& p) { return std::string(p.param.name); });

TEST(Teapot, SceneFilesNameTheirOwnPatchFile) {
    // patches = "..." is relative to the scene file; its problems are reported at that key.
    cube_patch_file("teapot_scene/cube.iv");
    const std::string object = kBase.substr(0, kBase.find("mesh"));  // kBase up to its mesh
    const std::string ok = write_file(
        "teapot_scene/ok.toml", object + "mesh = { primitive = \"teapot\", segments = 3, patches = \"cube.iv\" }\n");
    const Scene scene = load_scene(ok);
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].mesh.positions.size(), 6u * 9u + 2u);
    EXPECT_EQ(scene.objects[0].mesh.triangles.size(), 12u * 9u);

    write_file("teapot_scene/bad.iv", InventorWriter().str("Material").u32(0).u32(0).bytes);
    const std::string bad =
        write_file("teapot_scene/bad.toml", object + "mesh = { primitive = \"teapot\", patches = \"bad.iv\" }\n");
    expect_scene_error(bad, 5, "object[0].mesh.patches",
                       "teapot: " + (scratch() / "teapot_scene" / "bad.iv").string() +
                           ": byte 24: node type 'Material' is not read");
    // The default: Debian's file.
    const std::string debian = write_file("teapot_scene/debian.toml", object + "mesh = { primitive = \"teapot\" }\n");
    EXPECT_EQ(load_scene(debian).objects[0].mesh.triangles.size(), 4032u);
}

}  // namespace
