// Compile-time feature sets: a renderer specialised to what a scene uses draws the same pixels as the full
// one, and what is left out behaves as absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "../sim/render/prepare.hpp"
#include "glint/features.hpp"
#include "glint/illumination.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/scene.hpp"

using namespace glint;

namespace {

template <Features F>
std::vector<std::uint8_t> draw(const std::string& file, sim::Shading shading) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
    sim::RenderOptions opt;
    opt.shading = shading;
    opt.frame = 3;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(ps.width * ps.height * Rgb565::bytes), 0);
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * ps.height), 0xFFFF);
    for (const auto& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        render<F>(o.render_object(), ps.projection, ps.lights,
                  RenderTarget<Rgb565>{{frame.data(), ps.width, ps.height, ps.width * Rgb565::bytes}, depth.data()}, scratch.data());
    }
    return frame;
}

// The standard scene needs: directional light, diffuse only, one shading mode, depth test.
constexpr Features standard_gouraud{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = false,
                                    .blinn_specular = false, .flat = false, .gouraud = true, .phong = false, .depth_test = true,
                                    .perspective_correct = false};
constexpr Features standard_flat{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = false,
                                 .blinn_specular = false, .flat = true, .gouraud = false, .phong = false, .depth_test = true,
                                 .perspective_correct = false};
constexpr Features specular_phong{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = true,
                                  .blinn_specular = false, .flat = false, .gouraud = false, .phong = true, .depth_test = true,
                                  .perspective_correct = false};

}  // namespace

TEST(Features, SpecialisedRendererDrawsTheSamePixels) {
    EXPECT_EQ(draw<standard_gouraud>("standard.toml", sim::Shading::gouraud), draw<all_features>("standard.toml", sim::Shading::gouraud));
    EXPECT_EQ(draw<standard_flat>("standard.toml", sim::Shading::flat), draw<all_features>("standard.toml", sim::Shading::flat));
    EXPECT_EQ(draw<specular_phong>("standard_specular.toml", sim::Shading::phong),
              draw<all_features>("standard_specular.toml", sim::Shading::phong));
}

// Phong under directional lights: its own path (planes, detail::DirectionalPhong) against the general one
// (exact weights, illuminate()), in RGB565 on the standard scene and on the coarse highlight scene. They
// round differently, so pixels may differ, by one RGB565 level at most; and they must differ somewhere, or
// the switch would not switch.
TEST(Features, DirectionalPhongPathAgreesWithTheGeneralOne) {
    constexpr Features general{.phong_directional = false};
    std::size_t differ_anywhere = 0;
    for (const char* file : {"standard_specular.toml", "coarse_highlight.toml", "exponents.toml"}) {
        const auto fast = draw<all_features>(file, sim::Shading::phong), slow = draw<general>(file, sim::Shading::phong);
        ASSERT_EQ(fast.size(), slow.size());
        int max_level = 0;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < fast.size(); i += 2) {
            const unsigned a = fast[i] | (unsigned{fast[i + 1]} << 8), b = slow[i] | (unsigned{slow[i + 1]} << 8);
            if (a == b) continue;
            ++differ;
            const int dr = std::abs(static_cast<int>(a >> 11) - static_cast<int>(b >> 11));
            const int dg = std::abs(static_cast<int>((a >> 5) & 63) - static_cast<int>((b >> 5) & 63));
            const int db = std::abs(static_cast<int>(a & 31) - static_cast<int>(b & 31));
            max_level = std::max({max_level, dr, dg, db});
        }
        std::printf("%s: %zu of %zu pixels differ, by at most %d RGB565 level(s)\n", file, differ, fast.size() / 2, max_level);
        EXPECT_LE(max_level, 1) << file;
        differ_anywhere += differ;
    }
    EXPECT_GT(differ_anywhere, 0u) << "the two paths drew the same pixels everywhere: is the switch still switching?";
}

TEST(Features, WhatIsLeftOutBehavesAsAbsent) {
    // Specular off: the same image as the scene without ks.
    constexpr Features no_specular{.phong_specular = false, .blinn_specular = false};
    EXPECT_NE(draw<no_specular>("standard_specular.toml", sim::Shading::phong), draw<all_features>("standard_specular.toml", sim::Shading::phong));
    // A shading mode that is not compiled in draws nothing.
    const auto nothing = draw<standard_flat>("standard.toml", sim::Shading::gouraud);
    EXPECT_EQ(nothing, std::vector<std::uint8_t>(nothing.size(), 0));
}

TEST(Features, LightKindsLeftOutAddNothing) {
    static constexpr auto t32 = power_table(32.0);
    const Material m = material(rgb<u1_15>(0.1, 0.1, 0.1), rgb<u1_15>(0.7, 0.7, 0.7), rgb<u1_15>(0.5, 0.5, 0.5), &t32);
    LightSet<3> all, directional_only;
    all.ambient = directional_only.ambient = rgb<u5_11>(0.5, 0.5, 0.5);
    all.light[0] = directional_only.light[0] = directional_light(unit_vector<q2_30>(0.2, 0.3, 1), rgb<u5_11>(0.8, 0.8, 0.8));
    all.light[1] = point_light(vec3<q20_12>(1, 1, 3), rgb<u5_11>(1, 1, 1), attenuation_coefficients(1, 0.1, 0.1));
    all.light[2] = spot_light(vec3<q20_12>(0, 0, 4), unit_vector<q2_30>(0, 0, -1), 30, nullptr, rgb<u5_11>(1, 1, 1));
    all.count = 3;
    directional_only.count = 1;
    const SurfacePoint<q2_30> s{sim::quantize3<q16_16>(0.1, 0.2, 0), unit_vector<q2_30>(0, 0, 1)};
    const Vec3<q16_16> eye = sim::quantize3<q16_16>(0, 0, 5);
    constexpr Features directional{.point_lights = false, .spot_lights = false};
    EXPECT_EQ(illuminate<directional>(s, eye, m, all), illuminate(s, eye, m, directional_only));
    EXPECT_NE(illuminate(s, eye, m, all), illuminate(s, eye, m, directional_only));
    // Attenuation off: f_att = 1.
    LightSet<1> near;
    near.light[0] = point_light(vec3<q20_12>(0, 0, 1), rgb<u5_11>(0.5, 0.5, 0.5), attenuation_coefficients(1, 1, 1));
    near.count = 1;
    LightSet<1> unattenuated = near;
    unattenuated.light[0].attenuation = {};
    constexpr Features no_attenuation{.attenuation = false};
    EXPECT_EQ(illuminate<no_attenuation>(s, eye, m, near), illuminate(s, eye, m, unattenuated));
}
