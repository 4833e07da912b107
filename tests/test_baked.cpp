// A baked scene (glint-sim bake, generated at build time) drawn by glint::render_baked on the host gives the
// same pixels as the host's run-time render of the scene file, frame by frame; the baked feature set is
// what the scene uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../sim/render/prepare.hpp"
#include "baked_edges_ramp.hpp"
#include "baked_full.hpp"
#include "baked_minimal.hpp"
#include "baked_specular.hpp"
#include "baked_standard.hpp"
#include "glint/baked.hpp"
#include "glint_sim/bake.hpp"
#include "glint_sim/scene.hpp"

using namespace glint;

namespace {

template <typename Baked>
std::vector<std::uint8_t> baked_frame(int frame) {
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(Baked::width * Baked::height * Baked::format::bytes));
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(Baked::width * Baked::height));
    std::vector<VertexScratch> scratch(static_cast<std::size_t>(Baked::max_vertices));
    const RenderTarget<typename Baked::format> target{{pixels.data(), Baked::width, Baked::height, Baked::width * Baked::format::bytes},
                                                      Baked::features.depth_test ? depth.data() : nullptr};
    clear_baked<Baked>(target);
    render_baked<Baked>(frame, target, scratch.data());
    return pixels;
}

template <typename Format>
std::vector<std::uint8_t> runtime_frame(const sim::Scene& scene, int frame) {
    sim::RenderOptions opt;
    opt.frame = frame;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(ps.width * ps.height * Format::bytes));
    std::uint8_t bg[Format::bytes];
    Format::store(bg, ps.background);
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = bg[i % Format::bytes];
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * ps.height), 0xFFFF);
    for (const auto& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        render(o.template render_object_for<Format>(), ps.projection, ps.lights,
               RenderTarget<Format>{{pixels.data(), ps.width, ps.height, ps.width * Format::bytes}, depth.data()}, scratch.data());
    }
    return pixels;
}

}  // namespace

TEST(Baked, StandardSceneMatchesTheRunTimeRender) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    for (int frame = 0; frame < baked_standard::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_standard>(frame), runtime_frame<Rgb565>(scene, frame)) << "frame " << frame;
    // The standard scene is one convex sphere, back faces culled: no depth buffer, directional light only,
    // diffuse only, Gouraud only.
    constexpr Features f = baked_standard::features;
    EXPECT_FALSE(f.depth_test);
    EXPECT_FALSE(f.point_lights || f.spot_lights || f.attenuation || f.specular() || f.flat || f.phong || f.perspective_correct);
    EXPECT_TRUE(f.gouraud);
}

TEST(Baked, SpecularSceneMatchesTheRunTimeRender) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard_specular.toml");
    for (int frame = 0; frame < baked_specular::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_specular>(frame), runtime_frame<Rgb565>(scene, frame)) << "frame " << frame;
    EXPECT_TRUE(baked_specular::features.phong_specular);
    EXPECT_FALSE(baked_specular::features.blinn_specular);
}

// Gouraud through colour ramps (glint/ramp.hpp): three objects under one light, drawn through the ramps the
// compiler made for them (the ring's the red sphere's: the same ka and kd), the same pixels as the run-time
// render, which builds one per object.
TEST(Baked, RampSceneMatchesTheRunTimeRender) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/edges_ramp.toml");
    for (int frame = 0; frame < baked_edges_ramp::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_edges_ramp>(frame), runtime_frame<Rgb565>(scene, frame)) << "frame " << frame;
    static_assert(baked_edges_ramp::features.gouraud_ramp && baked_edges_ramp::object_count == 3);
    using Ramps = detail::BakedRampOf;
    const std::uint8_t* const ramps[3] = {detail::baked_each<Ramps, baked_edges_ramp>(0), detail::baked_each<Ramps, baked_edges_ramp>(1),
                                          detail::baked_each<Ramps, baked_edges_ramp>(2)};
    EXPECT_NE(ramps[0], nullptr);
    EXPECT_NE(ramps[1], ramps[0]);
    EXPECT_EQ(ramps[2], ramps[0]);  // shared
    // The standard scene's object has one; so has the specular scene's (Phong under one directional light: the
    // ramp gives its pixels without a highlight), which the frames above matched.
    EXPECT_NE(detail::baked_object<baked_standard>(0, 0).ramp, nullptr);
    EXPECT_NE(detail::baked_object<baked_specular>(0, 0).ramp, nullptr);
    static_assert(baked_specular::features.phong_ramp && !baked_specular::features.gouraud_ramp);
}

// The size table's two images (tests/firmware): the minimal one is flat shading without a depth buffer
// (its own row loop in the rasterizer), the full one Phong shading under four lights with a depth buffer.
TEST(Baked, FirmwareScenesMatchTheRunTimeRender) {
    const sim::Scene minimal = sim::load_scene(std::string(GLINT_SCENES) + "/firmware_minimal.toml");
    for (int frame = 0; frame < baked_minimal::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_minimal>(frame), runtime_frame<Rgb565>(minimal, frame)) << "minimal, frame " << frame;
    EXPECT_TRUE(baked_minimal::features.flat && !baked_minimal::features.depth_test && !baked_minimal::features.gouraud);
    const sim::Scene full = sim::load_scene(std::string(GLINT_SCENES) + "/firmware_full.toml");
    for (int frame = 0; frame < baked_full::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_full>(frame), runtime_frame<typename baked_full::format>(full, frame)) << "full, frame " << frame;
    EXPECT_TRUE(baked_full::features.phong && baked_full::features.spot_lights && baked_full::features.depth_test);
}

TEST(Baked, FeaturesFollowTheScene) {
    const sim::Scene spot = sim::load_scene(std::string(GLINT_SCENES) + "/light_spot.toml");
    const Features f = sim::scene_features(spot);
    EXPECT_TRUE(f.spot_lights && f.attenuation && f.phong && f.depth_test);
    EXPECT_FALSE(f.point_lights || f.flat || f.gouraud);
    const sim::Scene coloured = sim::load_scene(std::string(GLINT_SCENES) + "/coloured_lights.toml");
    const Features g = sim::scene_features(coloured);
    EXPECT_TRUE(g.point_lights);
    EXPECT_FALSE(g.attenuation);  // a = 1, b = c = 0 everywhere
}

// Normalisation is left out when every transformed normal stays unit (rotations, as the standard scene's),
// kept when a pose scales unevenly.
TEST(Baked, NormalisationOnlyWhereAPoseNeedsIt) {
    sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    sim::BakeOptions opt;
    opt.frames = 2;
    for (sim::Shading shading : {sim::Shading::flat, sim::Shading::gouraud}) {
        opt.shading = shading;
        EXPECT_NE(sim::bake_header(scene, opt).find(".normalize_normals = false"), std::string::npos);
    }
    scene.objects[0].transform.scale = {1, 2, 1};
    for (sim::Shading shading : {sim::Shading::flat, sim::Shading::gouraud}) {
        opt.shading = shading;
        EXPECT_NE(sim::bake_header(scene, opt).find(".normalize_normals = true"), std::string::npos);
    }
}

TEST(Baked, SameSceneSameBytes) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    sim::BakeOptions opt;
    opt.frames = 2;
    EXPECT_EQ(sim::bake_header(scene, opt), sim::bake_header(sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml"), opt));
}

namespace {

// with_bands: the later bands skip the triangles outside them (TriangleBands).
template <typename Baked, int Band>
std::vector<std::uint8_t> baked_frame_in_bands(int frame, bool with_bands = false) {
    constexpr std::size_t row = static_cast<std::size_t>(Baked::width * Baked::format::bytes);
    std::vector<std::uint8_t> band(row * Band), pixels;
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(Baked::width * Band));
    std::vector<VertexScratch> scratch(static_cast<std::size_t>(Baked::max_vertices));
    std::vector<TriangleBands> bands(static_cast<std::size_t>(max_triangles<Baked>()), TriangleBands{9, 3});  // stale on purpose
    int next_row = 0;
    render_baked_in_bands<Baked, Band>(frame, band.data(), depth.data(), scratch.data(), [&](int first, int rows, const std::uint8_t* p) {
        EXPECT_EQ(first, next_row);  // in order, top to bottom, each row once
        next_row = first + rows;
        pixels.insert(pixels.end(), p, p + row * static_cast<std::size_t>(rows));
    }, with_bands ? bands.data() : static_cast<TriangleBands*>(nullptr));
    EXPECT_EQ(next_row, Baked::height);
    return pixels;
}

// The run-time renderer (every feature, a depth buffer, several objects) in bands of `band` rows; with_bands:
// each object's vertices computed in the first band only, and its triangles' bands noted there.
template <typename Format>
std::vector<std::uint8_t> runtime_frame_in_bands(const sim::Scene& scene, int frame, int band, bool with_bands = false) {
    sim::RenderOptions opt;
    opt.frame = frame;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    const std::size_t row = static_cast<std::size_t>(ps.width * Format::bytes);
    std::vector<std::uint8_t> pixels(row * static_cast<std::size_t>(ps.height));
    std::uint8_t bg[Format::bytes];
    Format::store(bg, ps.background);
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = bg[i % Format::bytes];
    std::vector<std::vector<VertexScratch>> scratch;
    std::vector<std::vector<TriangleBands>> bands;
    for (const auto& o : ps.objects) {
        scratch.emplace_back(o.positions.size());
        bands.emplace_back(o.render_object().mesh.triangle_count);
    }
    for (int y0 = 0; y0 < ps.height; y0 += band) {
        const int rows = std::min(band, ps.height - y0);
        std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * rows), 0xFFFF);
        const RenderTarget<Format> target{{pixels.data() + row * static_cast<std::size_t>(y0), ps.width, rows, ps.width * Format::bytes},
                                          depth.data(), y0, ps.height};
        for (std::size_t i = 0; i < ps.objects.size(); ++i)
            render(ps.objects[i].template render_object_for<Format>(), ps.projection, ps.lights, target, scratch[i].data(), with_bands && y0 > 0,
                   with_bands ? bands[i].data() : static_cast<TriangleBands*>(nullptr));
    }
    return pixels;
}

}  // namespace

// Band rendering (issue 5): a frame drawn in bands of 16, 32 or 48 rows, or of 7 or 13 (any height: raster.hpp),
// equals the frame drawn whole, byte for byte.
TEST(Baked, BandsEqualTheWholeFrame) {
    for (int frame = 0; frame < baked_standard::frame_count; ++frame) {
        const std::vector<std::uint8_t> whole = baked_frame<baked_standard>(frame);
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 16>(frame))) << "frame " << frame;
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 16>(frame, true))) << "frame " << frame << ", triangle bands";
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 48>(frame, true))) << "frame " << frame << ", triangle bands";
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 32>(frame))) << "frame " << frame;
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 48>(frame))) << "frame " << frame;
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 7>(frame))) << "frame " << frame;
        EXPECT_EQ(whole, (baked_frame_in_bands<baked_standard, 13>(frame, true))) << "frame " << frame << ", triangle bands";
    }
    for (int frame = 0; frame < baked_specular::frame_count; ++frame)
        EXPECT_EQ(baked_frame<baked_specular>(frame), (baked_frame_in_bands<baked_specular, 16>(frame))) << "frame " << frame;
}

TEST(Baked, BandsEqualTheWholeFrameForEveryExampleScene) {
    for (const char* name : {"shading_modes", "coarse_highlight", "coloured_lights", "light_spot", "near_plane", "perspective_correct"}) {
        const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + name + ".toml");
        const std::vector<std::uint8_t> whole = runtime_frame<Rgb888>(scene, 1);
        for (int band : {16, 32, 64, 5, 11}) {
            EXPECT_EQ(whole, runtime_frame_in_bands<Rgb888>(scene, 1, band)) << name << ", bands of " << band;
            EXPECT_EQ(whole, runtime_frame_in_bands<Rgb888>(scene, 1, band, true)) << name << ", bands of " << band << ", triangle bands";
        }
    }
}

// bake --shading and --depth-buffer (the benchmark's variants): the feature set follows the override, the
// header says which options made it, and without them the baker's own choice stands.
TEST(Baked, OptionsOverrideShadingAndKeepTheDepthBuffer) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    sim::BakeOptions opt;
    opt.name = "variant";
    const std::string plain = sim::bake_header(scene, opt);
    EXPECT_NE(plain.find(".flat = false, .gouraud = true, .phong = false"), std::string::npos);
    EXPECT_NE(plain.find(".depth_test = false"), std::string::npos);  // one convex culled object
    opt.shading = sim::Shading::flat;
    opt.depth_buffer = true;
    const std::string h = sim::bake_header(scene, opt);
    EXPECT_NE(h.find(".flat = true, .gouraud = false, .phong = false"), std::string::npos);
    EXPECT_NE(h.find(".depth_test = true"), std::string::npos);
    EXPECT_NE(h.find("--shading flat --depth-buffer"), std::string::npos);
    EXPECT_NE(h.find("glint::Shading::flat"), std::string::npos);
    EXPECT_EQ(h.find("glint::Shading::gouraud"), std::string::npos);
}
