// Whole images: every example scene in every shading mode, fixed point against the double reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"
#include "support/report.hpp"

using namespace glint::sim;

namespace {

std::vector<std::string> example_scenes() {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(GLINT_SCENES))
        if (e.path().extension() == ".toml" && e.path().filename() != "gallery.toml") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

const char* mode_name(Shading mode) { return mode == Shading::flat ? "flat" : mode == Shading::gouraud ? "Gouraud" : "Phong"; }

}  // namespace

TEST(Images, EveryExampleSceneInEveryShadingModeMatchesTheReference) {
    const auto scenes = example_scenes();
    ASSERT_GE(scenes.size(), 12u);
    std::string table = "Example scenes, fixed point vs double reference (8-bit LSB, covered pixels):";
    double worst = 0, worst_psnr = 1e9;
    for (const std::string& path : scenes) {
        const Scene scene = load_scene(path);
        for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
            RenderOptions opt;
            opt.shading = mode;
            const Comparison c = compare(render_fixed(scene, opt), render_reference(scene, opt));
            char row[200];
            std::snprintf(row, sizeof row, "\n  %-24s %-8s max %.0f LSB  PSNR %6.2f dB  exact %6.2f %%  coverage mismatches %llu",
                          std::filesystem::path(path).filename().c_str(),
                          mode_name(mode), c.max_all(), c.psnr,
                          100 * c.exact_share, static_cast<unsigned long long>(c.coverage_mismatches));
            table += row;
            EXPECT_EQ(c.coverage_mismatches, 0u) << path;
            EXPECT_LE(c.max_all(), 1.0) << path << " " << c.summary();
            EXPECT_GE(c.psnr, 55.0) << path << " " << c.summary();
            EXPECT_GT(c.covered, 1000u) << path;
            worst = std::max(worst, c.max_all());
            worst_psnr = std::min(worst_psnr, c.psnr);
        }
    }
    char tail[120];
    std::snprintf(tail, sizeof tail, "\n  worst: max %.0f LSB, lowest PSNR %.2f dB (bounds asserted: 1 LSB, 55 dB)", worst, worst_psnr);
    glint::test::report("images", table + tail);
}

// The same comparison in the scene's own pixel format, what a panel shows: the fixed-point frame as stored
// against the reference's exact colour rounded to the format (RGB565, 4- and 8-bit grey), within one level of
// the format per channel everywhere, for every example scene in such a format and every shading mode, and few
// pixels different at all (rounding the same colour a hair apart). Prints the share that differ.
TEST(Images, EveryExampleSceneInItsPixelFormatIsWithinALevelOfTheReference) {
    std::string table = "Example scenes in their own pixel format, fixed point vs the reference rounded to it (levels):";
    int scenes = 0;
    for (const std::string& path : example_scenes()) {
        const Scene scene = load_scene(path);
        if (scene.format == PixelFormat::rgb888) continue;
        ++scenes;
        // Levels per channel of the format (8-bit values are level * 255 / levels, rounded).
        const int grey = scene.format == PixelFormat::grey4 ? 15 : 255;
        const int levels[3] = {scene.format == PixelFormat::rgb565 ? 31 : grey, scene.format == PixelFormat::rgb565 ? 63 : grey,
                               scene.format == PixelFormat::rgb565 ? 31 : grey};
        for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
            RenderOptions opt;
            opt.shading = mode;
            const Image fixed = render_fixed(scene, opt), reference = render_reference(scene, opt);
            ASSERT_EQ(fixed.pixels.size(), reference.pixels.size());
            std::size_t covered = 0, differ = 0;
            int worst = 0;
            for (std::size_t i = 0; i < fixed.covered.size(); ++i) {
                if (!fixed.covered[i]) continue;
                ++covered;
                bool d = false;
                for (std::size_t k = 0; k < 3; ++k) {
                    auto level = [&](std::uint8_t v) { return static_cast<int>(std::lround(v * levels[k] / 255.0)); };
                    const int e = std::abs(level(fixed.pixels[3 * i + k]) - level(reference.pixels[3 * i + k]));
                    worst = std::max(worst, e);
                    d = d || e != 0;
                }
                differ += d ? 1 : 0;
            }
            char row[200];
            std::snprintf(row, sizeof row, "\n  %-24s %-8s max %d level(s)  differ %6.2f %% of %zu pixels", std::filesystem::path(path).filename().c_str(),
                          mode_name(mode), worst, 100.0 * static_cast<double>(differ) / static_cast<double>(covered),
                          covered);
            table += row;
            EXPECT_LE(worst, 1) << path << " " << mode_name(mode);
            // Rounding a hair apart, not a bias: at most 3 % differ anywhere (a store that truncated would
            // move about half).
            EXPECT_LE(static_cast<double>(differ), 0.03 * static_cast<double>(covered)) << path;
            EXPECT_GT(covered, 1000u) << path;
        }
    }
    EXPECT_GE(scenes, 5);
    glint::test::report("images_in_format", table);
}

TEST(Images, RenderingIsDeterministicAcrossFrames) {
    const Scene scene = load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    for (int frame : {0, 7, 45}) {
        RenderOptions opt;
        opt.frame = frame;
        const Image a = render_fixed(scene, opt), b = render_fixed(scene, opt);
        EXPECT_EQ(a.shade, b.shade);
        const Comparison c = compare(a, render_reference(scene, opt));
        EXPECT_LE(c.max_all(), 1.0) << "frame " << frame;
    }
}

// Phong shading between nearly opposite vertex normals: the interpolated normal passes through (almost) zero
// between them. Nothing may overflow or crash, and the image stays close to the reference's.
TEST(Images, PhongBetweenNearlyOppositeNormalsStaysBounded) {
    Scene s;
    s.source = "nearly-opposite-normals";
    s.width = s.height = 64;
    s.camera.position = {0, 0, 3};
    s.camera.fov_y = 45;
    s.lights.push_back(LightDesc{});
    s.lights[0].direction = {0.3, 0.4, 1};
    MaterialDesc m;
    m.ks = {0.6, 0.6, 0.6};
    m.n = 50;
    s.materials.push_back(m);
    ObjectDesc o;
    o.name = "quad";
    o.mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    o.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    o.mesh.normals = {{-0.999, 0, 0.045}, {0.999, 0, 0.045}, {0.999, 0, 0.045}, {-0.999, 0, 0.045}};
    o.use_mesh_normals = true;
    o.shading = Shading::phong;
    s.objects.push_back(o);
    const Image fixed = render_fixed(s), ref = render_reference(s);
    const Comparison c = compare(fixed, ref);
    glint::test::report("images", "Phong between nearly opposite vertex normals (179.8 degrees apart): " + c.summary());
    EXPECT_EQ(c.coverage_mismatches, 0u);
    EXPECT_GT(c.covered, 1000u);
    EXPECT_LE(c.max_all(), 1.0);
}
