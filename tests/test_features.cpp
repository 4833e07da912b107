// Compile-time feature sets: a renderer specialised to what a scene uses draws the same pixels as the full
// one, and what is left out behaves as absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <random>
#include <vector>

#include "../sim/render/prepare.hpp"
#include "glint/features.hpp"
#include "glint/illumination.hpp"
#include "glint/pixel_format.hpp"
#include "glint/ramp.hpp"
#include "glint/render.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/scene.hpp"

using namespace glint;

namespace {

// face_normals = false: the meshes without their face normals (flat shading then forms them per frame);
// with_depth = false: no depth buffer (a null one).
template <Features F>
std::vector<std::uint8_t> draw(const std::string& file, sim::Shading shading, bool face_normals = true, bool with_depth = true) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
    sim::RenderOptions opt;
    opt.shading = shading;
    opt.frame = 3;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(ps.width * ps.height * Rgb565::bytes), 0);
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * ps.height), 0xFFFF);
    for (const auto& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        RenderObject ro = o.render_object_for<Rgb565>();
        if (!face_normals) ro.mesh.face_normals = nullptr;
        render<F>(ro, ps.projection, ps.lights,
                  RenderTarget<Rgb565>{{frame.data(), ps.width, ps.height, ps.width * Rgb565::bytes}, with_depth ? depth.data() : nullptr},
                  scratch.data());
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

// The per-channel difference of two RGB565 frames, in levels, and how many pixels differ.
struct Rgb565Difference {
    int max_level = 0;
    std::size_t pixels = 0;
};
Rgb565Difference difference(const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
    Rgb565Difference d;
    for (std::size_t i = 0; i + 1 < x.size() && i + 1 < y.size(); i += 2) {
        const unsigned a = x[i] | (unsigned{x[i + 1]} << 8), b = y[i] | (unsigned{y[i + 1]} << 8);
        if (a == b) continue;
        ++d.pixels;
        const int dr = std::abs(static_cast<int>(a >> 11) - static_cast<int>(b >> 11));
        const int dg = std::abs(static_cast<int>((a >> 5) & 63) - static_cast<int>((b >> 5) & 63));
        const int db = std::abs(static_cast<int>(a & 31) - static_cast<int>(b & 31));
        d.max_level = std::max({d.max_level, dr, dg, db});
    }
    return d;
}

// Each scene drawn two ways: within one RGB565 level everywhere, and not the same image (else what is compared
// would not differ at all). Prints how many pixels differ.
template <typename A, typename B>
void expect_close_but_different(std::initializer_list<const char*> files, A&& a, B&& b, const char* same_everywhere) {
    std::size_t differ_anywhere = 0;
    for (const char* file : files) {
        const std::vector<std::uint8_t> x = a(file), y = b(file);
        ASSERT_EQ(x.size(), y.size());
        const Rgb565Difference d = difference(x, y);
        std::printf("%s: %zu of %zu pixels differ, by at most %d RGB565 level(s)\n", file, d.pixels, x.size() / 2, d.max_level);
        EXPECT_LE(d.max_level, 1) << file;
        differ_anywhere += d.pixels;
    }
    EXPECT_GT(differ_anywhere, 0u) << same_everywhere;
}

}  // namespace

TEST(Features, SpecialisedRendererDrawsTheSamePixels) {
    EXPECT_EQ(draw<standard_gouraud>("standard.toml", sim::Shading::gouraud), draw<all_features>("standard.toml", sim::Shading::gouraud));
    EXPECT_EQ(draw<standard_flat>("standard.toml", sim::Shading::flat), draw<all_features>("standard.toml", sim::Shading::flat));
    // Without normalisation (what the baker sets when every transformed normal stays unit): the same pixels.
    constexpr Features unnormalised_flat = [] { Features f = standard_flat; f.normalize_normals = false; return f; }();
    constexpr Features unnormalised_gouraud = [] { Features f = standard_gouraud; f.normalize_normals = false; return f; }();
    EXPECT_EQ(draw<unnormalised_flat>("standard.toml", sim::Shading::flat), draw<all_features>("standard.toml", sim::Shading::flat));
    EXPECT_EQ(draw<unnormalised_gouraud>("standard.toml", sim::Shading::gouraud), draw<all_features>("standard.toml", sim::Shading::gouraud));
    EXPECT_EQ(draw<specular_phong>("standard_specular.toml", sim::Shading::phong),
              draw<all_features>("standard_specular.toml", sim::Shading::phong));
}

// One convex, back-face-culled object needs no depth test: without one compiled in, or with a null depth
// buffer at run time, the span walks (Phong's own, Gouraud's, the rasterizer's) draw the same pixels.
TEST(Features, WithoutADepthTestAConvexObjectIsTheSame) {
    constexpr Features phong_no_depth = [] {
        Features f = specular_phong;
        f.depth_test = false;
        return f;
    }();
    constexpr Features gouraud_no_depth = [] {
        Features f = standard_gouraud;
        f.depth_test = false;
        return f;
    }();
    const auto phong = draw<specular_phong>("standard_specular.toml", sim::Shading::phong);
    EXPECT_EQ(draw<phong_no_depth>("standard_specular.toml", sim::Shading::phong), phong);
    EXPECT_EQ(draw<specular_phong>("standard_specular.toml", sim::Shading::phong, true, false), phong);
    const auto gouraud = draw<standard_gouraud>("standard.toml", sim::Shading::gouraud);
    EXPECT_EQ(draw<gouraud_no_depth>("standard.toml", sim::Shading::gouraud), gouraud);
    EXPECT_EQ(draw<all_features>("standard.toml", sim::Shading::gouraud, true, false), gouraud);
    EXPECT_NE(std::count(phong.begin(), phong.end(), std::uint8_t{0}), static_cast<std::ptrdiff_t>(phong.size()));  // something drawn
}

// Gouraud through a colour ramp (ramp.hpp) against the colours interpolated channel by channel (the feature
// off): within one RGB565 level everywhere, and not the same image. (The ramp quantises the intensity to
// 2^-13 and rounds once, the channel walk rounds each channel's level.)
TEST(Features, GouraudRampAgreesWithTheChannelWalk) {
    constexpr Features channels{.gouraud_ramp = false};
    expect_close_but_different({"standard.toml", "lambert_diffuse.toml", "edges_ramp.toml"},
                               [](const char* f) { return draw<all_features>(f, sim::Shading::gouraud); },
                               [](const char* f) { return draw<channels>(f, sim::Shading::gouraud); },
                               "the ramp drew the same pixels as the channel walk everywhere: is it still taken?");
}

// Phong's pixels without a highlight read from the ramp of N·L (Features::phong_ramp) against the model's
// colour at each pixel (the feature off: the runs without a ramp, highlight_free's triangles included):
// within one RGB565 level everywhere, and not the same image.
TEST(Features, PhongRampAgreesWithTheModelsColour) {
    constexpr Features colours{.phong_ramp = false};
    expect_close_but_different({"standard_specular.toml", "coarse_highlight.toml", "lambert_diffuse.toml"},
                               [](const char* f) { return draw<all_features>(f, sim::Shading::phong); },
                               [](const char* f) { return draw<colours>(f, sim::Shading::phong); },
                               "the ramp drew the same pixels as the model everywhere: is it still read?");
}

namespace {
// Keeps a ramp entry's colour itself.
struct Unit15 {
    static constexpr int bytes = 6;
    static constexpr void store(std::uint8_t* p, Rgb<u1_15> c) {
        for (std::size_t k = 0; k < 3; ++k) {
            p[2 * k] = static_cast<std::uint8_t>(c[k].raw & 0xFF);
            p[2 * k + 1] = static_cast<std::uint8_t>(c[k].raw >> 8);
        }
    }
};
}  // namespace

// When a ramp applies (one light, no highlight, no channel above 1 at full light), and its entries: entry i
// is Ia·ka + t·Ip·kd at its middle t = (w·i + w/2 - 1/2) / 32768 (the last: t = 1), within half a u1_15 unit, for
// random materials and intensities; where none applies, no entry is lit.
TEST(Ramp, AppliesWhereTheColourIsAffineInOneIntensityAndHoldsTheModel) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    int applied = 0;
    for (int trial = 0; trial < 300; ++trial) {
        Material m{};
        LightSet<2> lights{};
        lights.count = trial % 10 == 0 ? 2 : 1;
        for (std::size_t c = 0; c < 3; ++c) {
            lights.ambient[c] = u5_11::from_raw(static_cast<std::uint16_t>(u(rng) * 2048));
            lights.light[0].intensity[c] = u5_11::from_raw(static_cast<std::uint16_t>(u(rng) * 2048 * (trial % 7 == 0 ? 2 : 1)));
            m.ka[c] = u1_15::from_raw(static_cast<std::uint16_t>(u(rng) * 0.3 * 32768));
            m.kd[c] = u1_15::from_raw(static_cast<std::uint16_t>(u(rng) * 0.7 * 32768));
        }
        const PowerTable<> table = power_table(8);
        if (trial % 13 == 0) {
            m.ks = {u1_15::from_raw(8192), u1_15::from_raw(8192), u1_15::from_raw(8192)};
            m.shininess = &table;
        }
        auto real = [](auto x) { return static_cast<double>(x.raw) / static_cast<double>(1u << decltype(x)::frac_bits); };
        bool saturates = false;
        for (std::size_t c = 0; c < 3; ++c)
            saturates = saturates || real(lights.ambient[c]) * real(m.ka[c]) + real(lights.light[0].intensity[c]) * real(m.kd[c]) > 1.0;
        const bool want = lights.count == 1 && !m.has_specular() && !saturates;
        ASSERT_EQ(ramp_applies(m, lights), want) << trial;
        if (!want) continue;
        ++applied;
        const auto ramp = std::make_unique<ColourRamp<Unit15>>(colour_ramp<Unit15>(m, lights));
        constexpr double w = 32768.0 / (1 << ramp_bits<Unit15>);  // an entry's width in raw units
        for (int i = 0; i < ramp_entries<Unit15>; ++i) {
            const double t = i == ramp_entries<Unit15> - 1 ? 1.0 : (w * i + w / 2 - 0.5) / 32768.0;
            for (std::size_t c = 0; c < 3; ++c) {
                const std::uint8_t* p = ramp->bytes + static_cast<std::size_t>(i) * 6 + 2 * c;
                const int raw = p[0] | (p[1] << 8);
                const double exact = (real(lights.ambient[c]) * real(m.ka[c]) + t * real(lights.light[0].intensity[c]) * real(m.kd[c])) * 32768;
                ASSERT_LE(std::fabs(raw - exact), 0.5 + 1e-9) << "trial " << trial << " entry " << i << " channel " << c;
            }
        }
    }
    EXPECT_GT(applied, 100);
}

// Phong under directional lights: its own path (planes, detail::DirectionalPhong) against the general one
// (exact weights, illuminate()), in RGB565 on the standard scene and on the coarse highlight scene. They
// round differently, so pixels may differ, by one RGB565 level at most; and they must differ somewhere, or
// the switch would not switch.
TEST(Features, DirectionalPhongPathAgreesWithTheGeneralOne) {
    constexpr Features general{.phong_directional = false};
    expect_close_but_different({"standard_specular.toml", "coarse_highlight.toml", "exponents.toml"},
                               [](const char* f) { return draw<all_features>(f, sim::Shading::phong); },
                               [](const char* f) { return draw<general>(f, sim::Shading::phong); },
                               "the two paths drew the same pixels everywhere: is the switch still switching?");
}

// Phong under directional lights is shaded in object space where the pose is rigid (render.hpp, transform.hpp
// object_space): against the same scenes drawn from their meshes moved into view space first (positions by
// the model-view, normals by the normal matrix, as the view-space path formed them) under the identity pose,
// where object and view space are one (every pose here is rigid: asserted): within one RGB565 level, at most
// 0.1 % of the pixels different. near_plane.toml under a directional light instead of its point light, tilted,
// with its floor as two triangles that the guard band leaves wider than the runs take (the general path).
// (unit_flags: the mesh's RenderObject::unit_flags given, else left for render() to form.)
std::vector<std::uint8_t> draw_phong(const sim::Scene& scene, bool moved_to_view_space, bool unit_flags = true) {
    sim::RenderOptions opt;
    opt.shading = sim::Shading::phong;
    opt.frame = 3;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(ps.width * ps.height * Rgb565::bytes), 0);
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * ps.height), 0xFFFF);
    for (const auto& o : ps.objects) {
        RenderObject ro = o.render_object_for<Rgb565>();
        EXPECT_TRUE(object_space(ro.model_view, ro.normal_matrix).rigid) << scene.source;
        EXPECT_NE(ro.unit_flags, nullptr) << scene.source;  // (Phong: prepared with them)
        if (!unit_flags) ro.unit_flags = nullptr;
        const MeshView& m = ro.mesh;
        std::vector<Vec3<q16_16>> pos(m.positions, m.positions + m.vertex_count);
        std::vector<Vec3<q2_30>> nrm(m.normals, m.normals + m.normal_count), faces;
        if (moved_to_view_space) {
            for (auto& p : pos) p = apply(ro.model_view, p);
            for (auto& n : nrm) n = apply(ro.normal_matrix, n);
            if (m.face_normals != nullptr) {
                faces.assign(m.face_normals, m.face_normals + m.triangle_count);
                for (auto& n : faces) n = apply(ro.normal_matrix, n);
            }
            ro.mesh.positions = pos.data();
            ro.mesh.normals = nrm.data();
            ro.mesh.face_normals = m.face_normals != nullptr ? faces.data() : nullptr;
            ro.model_view = Affine{{{q16_16::one(), {}, {}}, {{}, q16_16::one(), {}}, {{}, {}, q16_16::one()}}, {}};
            ro.normal_matrix = NormalMatrix{{{q2_30::one(), {}, {}}, {{}, q2_30::one(), {}}, {{}, {}, q2_30::one()}}};
            ro.eye = nullptr;  // (the culling's eye: derived from the identity pose)
            ro.unit_flags = nullptr;  // (the flags are the mesh's: render() forms them for the moved normals)
            ro.face_clusters = nullptr;  // (likewise the clusters, made from the unmoved face normals)
        }
        std::vector<VertexScratch> scratch(pos.size());
        render(ro, ps.projection, ps.lights, RenderTarget<Rgb565>{{frame.data(), ps.width, ps.height, ps.width * Rgb565::bytes}, depth.data()},
               scratch.data());
    }
    return frame;
}

TEST(Features, PhongInObjectSpaceAgreesWithTheMeshMovedToViewSpace) {
    std::vector<sim::Scene> scenes;
    for (const char* file : {"standard_specular.toml", "teapot.toml", "exponents.toml", "coarse_highlight.toml", "oled_turntable.toml", "near_plane.toml"})
        scenes.push_back(sim::load_scene(std::string(GLINT_SCENES) + "/" + file));
    sim::Scene& wide = scenes.back();
    wide.lights.resize(1);
    wide.lights[0].kind = sim::LightKind::directional;
    wide.lights[0].direction = {0.3, 1, 0.6};
    for (sim::ObjectDesc& o : wide.objects) {
        o.tilt = 12;  // (tilted, so that object and view space differ)
        o.perspective_correct = false;
    }
    wide.objects.at(0).mesh = sim::plane(30, 30);  // the floor as two triangles, and a wider frame (so a wider guard
    wide.width = 1024;                              // band: 8 frames): pieces wider than 1024 pixels
    for (const sim::Scene& scene : scenes) {
        const std::vector<std::uint8_t> x = draw_phong(scene, false), y = draw_phong(scene, true);
        ASSERT_EQ(x.size(), y.size());
        const Rgb565Difference d = difference(x, y);
        std::printf("%s: %zu of %zu pixels differ, by at most %d RGB565 level(s)\n", scene.source.c_str(), d.pixels, x.size() / 2, d.max_level);
        EXPECT_LE(d.max_level, 1) << scene.source;
        EXPECT_LE(d.pixels * 1000, x.size() / 2) << scene.source << ": more than 0.1 % of the pixels differ";
    }
}

// The mesh's unit flags (unit_flags.hpp: what render() would find per triangle, from the prepared mesh as a
// baked scene has them from the compiler) draw the same pixels as render() forming them itself, bit for bit:
// the scenes above, near_plane.toml's clipped triangles among them (those form their own).
TEST(Features, UnitFlagsDrawTheSamePixels) {
    for (const char* file : {"standard_specular.toml", "teapot.toml", "exponents.toml", "coarse_highlight.toml", "oled_turntable.toml", "near_plane.toml"}) {
        sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
        scene.lights.resize(1);  // (Phong's runs: one directional light)
        if (scene.lights[0].kind != sim::LightKind::directional) {
            scene.lights[0].kind = sim::LightKind::directional;
            scene.lights[0].direction = {0.3, 1, 0.6};
        }
        const std::vector<std::uint8_t> with = draw_phong(scene, false), without = draw_phong(scene, false, false);
        EXPECT_TRUE(with == without) << file;
    }
}

// Flat shading with the mesh's face normals (through the normal matrix) against the normals formed from the
// view-space positions: the same planes, rounded differently, so within one RGB565 level; and not the same
// image, or the face normals would not be used.
TEST(Features, FaceNormalsAgreeWithThePlanesOfTheTransformedPositions) {
    expect_close_but_different({"standard.toml", "light_point.toml", "teapot.toml"},
                               [](const char* f) { return draw<all_features>(f, sim::Shading::flat); },
                               [](const char* f) { return draw<all_features>(f, sim::Shading::flat, false); },
                               "face normals or not, the same pixels everywhere: are they used?");
}

// illuminate() under directional lights without a highlight has its own form on the raw integers
// (illumination.hpp): the same colours as the general form, exactly, over random normals (unit and not),
// materials, intensities up to 32 and one to four lights, positional ones among them (left out: they add
// nothing, so the general form is given the directional ones only), and illuminate() with every feature
// takes that form at run time for such lights and materials.
TEST(Features, DiffuseDirectionalIlluminationEqualsTheGeneralForm) {
    constexpr Features diffuse{.point_lights = false, .spot_lights = false, .attenuation = false, .phong_specular = false,
                               .blinn_specular = false};
    std::mt19937 rng(12);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto raw16 = [&](std::uint32_t hi) { return static_cast<std::uint16_t>(std::uniform_int_distribution<std::uint32_t>(0, hi)(rng)); };
    auto dir = [&](double len) {
        double x, y, z, n;
        do {
            x = uni(-1, 1), y = uni(-1, 1), z = uni(-1, 1);
            n = std::sqrt(x * x + y * y + z * z);
        } while (n < 0.1 || n > 1);
        return Vec3<q2_30>{q2_30::from_raw(static_cast<std::int32_t>(std::lround(x / n * len * (1 << 30)))),
                           q2_30::from_raw(static_cast<std::int32_t>(std::lround(y / n * len * (1 << 30)))),
                           q2_30::from_raw(static_cast<std::int32_t>(std::lround(z / n * len * (1 << 30))))};
    };
    int lit = 0;
    for (int i = 0; i < 200000; ++i) {
        LightSet<4> all{}, directional{};
        all.ambient = directional.ambient = {u5_11::from_raw(raw16(4096)), u5_11::from_raw(raw16(4096)), u5_11::from_raw(raw16(4096))};
        all.count = static_cast<std::uint8_t>(1 + i % 4);
        for (int k = 0; k < all.count; ++k) {
            Light l;
            l.type = k == 2 ? LightType::point : LightType::directional;
            l.intensity = {u5_11::from_raw(raw16(65535)), u5_11::from_raw(raw16(65535)), u5_11::from_raw(raw16(65535))};
            l.direction = dir(1);
            all.light[static_cast<unsigned>(k)] = l;
            if (l.type == LightType::directional) directional.light[directional.count++] = l;
        }
        Material m;
        m.ka = {u1_15::from_raw(raw16(32768)), u1_15::from_raw(raw16(32768)), u1_15::from_raw(raw16(32768))};
        m.kd = {u1_15::from_raw(raw16(65535)), u1_15::from_raw(raw16(65535)), u1_15::from_raw(raw16(65535))};
        const SurfacePoint<q2_30> p{{}, dir(i % 3 == 0 ? uni(0.2, 1.9) : 1)};
        // (The general form itself: illuminate() takes the diffuse one at run time here too.)
        const Vec3<q2_30> n = is_unit(p.normal) ? p.normal : normalize(p.normal);
        const Rgb<u1_15> a = illuminate<diffuse>(p, Vec3<q16_16>{}, m, all),
                         b = detail::illuminate_general<all_features>(p, n, Vec3<q16_16>{}, m, directional);
        ASSERT_EQ(a, b) << "case " << i;
        ASSERT_EQ(illuminate<all_features>(p, Vec3<q16_16>{}, m, directional), b) << "case " << i;
        lit += a != illuminate<all_features>(SurfacePoint<q2_30>{{}, {}}, Vec3<q16_16>{}, m, directional);
    }
    EXPECT_GT(lit, 100000);  // most cases are lit, not ambient alone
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

namespace {
// A scene's Phong objects drawn into Format at frame f, with their highlight floors (ramp.hpp) or without.
template <typename Format>
std::vector<std::uint8_t> draw_phong(const std::string& file, int f, bool floors) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
    sim::RenderOptions opt;
    opt.shading = sim::Shading::phong;
    opt.frame = f;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(ps.width * ps.height * Format::bytes), 0);
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(ps.width * ps.height), 0xFFFF);
    for (const auto& o : ps.objects) {
        std::vector<VertexScratch> scratch(o.positions.size());
        RenderObject ro = o.render_object_for<Format>();
        if (!floors) ro.highlight_floors = nullptr;
        render(ro, ps.projection, ps.lights, RenderTarget<Format>{{frame.data(), ps.width, ps.height, ps.width * Format::bytes}, depth.data()},
               scratch.data());
    }
    return frame;
}
}  // namespace

// The N·L range phong_entry_range() gives entry e is the one Phong's runs read as e (PhongSpans::entry): at
// both ends and one past each, for RGB565's ramp (10 bits) and a finer one (12).
TEST(Ramp, PhongEntryRangesAreTheRunsEntries) {
    auto check = [](auto format) {
        using Format = decltype(format);
        using Spans = detail::PhongSpans<Format, true, 1>;
        for (int e = 0; e < ramp_entries<Format>; ++e) {
            std::uint32_t lo = 0, hi = 0;
            phong_entry_range<Format>(e, lo, hi);
            ASSERT_EQ(Spans::entry(lo), static_cast<std::uint32_t>(e)) << e;
            ASSERT_EQ(Spans::entry(hi), static_cast<std::uint32_t>(e)) << e;
            if (lo > 0) {
                ASSERT_EQ(Spans::entry(lo - 1), static_cast<std::uint32_t>(e - 1)) << e;
            }
            if (e + 1 < ramp_entries<Format>) {
                ASSERT_EQ(Spans::entry(hi + 1), static_cast<std::uint32_t>(e + 1)) << e;
            }
        }
    };
    check(Rgb565{});
    check(Rgb888{});
}

// Phong's highlight floors leave out only highlights that change nothing: every Phong object drawn with them
// stores the same bytes as without, in every pixel format, over several frames of scenes with highlights
// (RGB565's standard specular scene, the OLED's 4-bit grey, 8-bit RGB and grey through the lecture's
// scenes); and on RGB565 most floors are above the power table's window, or they would save nothing.
TEST(Ramp, HighlightFloorsDrawTheSamePixels) {
    auto same = [](auto format, const char* file, int f) {
        using Format = decltype(format);
        const std::vector<std::uint8_t> with = draw_phong<Format>(file, f, true), without = draw_phong<Format>(file, f, false);
        ASSERT_EQ(with.size(), without.size());
        constexpr auto bytes = static_cast<std::size_t>(Format::bytes);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < with.size(); i += bytes) differ += std::memcmp(&with[i], &without[i], bytes) != 0 ? 1u : 0u;
        EXPECT_EQ(differ, 0u) << file << " in " << Format::name << ", frame " << f << ": pixels that differ";
    };
    for (int f : {0, 5, 11}) {
        same(Rgb565{}, "standard_specular.toml", f);
        same(Rgb565{}, "coarse_highlight.toml", f);
        same(Grey4{}, "oled_turntable.toml", f);
        same(Rgb888{}, "exponents.toml", f);
        same(Grey8{}, "exponents.toml", f);
    }
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard_specular.toml");
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, {});
    const RenderObject ro = ps.objects.at(0).render_object_for<Rgb565>();
    ASSERT_NE(ro.highlight_floors, nullptr);
    const detail::DirectionalPhong<1> model(*ro.material, ps.objects.at(0).ramp_light, true);
    int raised = 0;
    for (int e = 0; e < ramp_entries<Rgb565>; ++e) {
        raised += ro.highlight_floors[e] > model.below ? 1 : 0;
        // may_show_from() shifts a bound left by 4 in 32 bits (each is near 2^24 at most).
        ASSERT_LT(ro.highlight_floors[e], 1u << 28) << "entry " << e;
    }
    EXPECT_LT(model.below, 1u << 28);
    std::printf("standard_specular.toml, RGB565: %d of %d entries' floors above the power table's window\n", raised, ramp_entries<Rgb565>);
    EXPECT_GT(raised, ramp_entries<Rgb565> / 2);
}

// DirectionalPhong::near_unit's `series` (RunSteps::close: the root's series to e²) over every triangle of
// the benchmark sphere, in object space where the runs read the mesh's normals as they are: every one must
// pass (bench_phong's instruction count rests on it). The teapot's share is printed beside it.
TEST(Ramp, TheSeriesToItsSquareTermCoversTheBenchmarkSphere) {
    auto count = [](const char* file, int& near, int& series) {
        const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/" + file);
        const sim::detail::PreparedScene ps = sim::detail::prepare(scene, {});
        const MeshView& mesh = ps.objects.at(0).render_object_for<Rgb565>().mesh;
        ASSERT_TRUE(mesh.has_normals()) << file;
        near = series = 0;
        std::vector<std::uint8_t> flags(unit_flags_bytes(mesh.triangle_count));
        unit_flags(mesh, flags.data());
        for (std::uint32_t t = 0; t < mesh.triangle_count; ++t) {
            std::int32_t n[3][3];
            for (std::uint32_t k = 0; k < 3; ++k) {
                const Vec3<q2_30>& c = mesh.corner_normal(t, k);
                n[k][0] = c.x.raw, n[k][1] = c.y.raw, n[k][2] = c.z.raw;
            }
            bool s = false;
            const bool u = detail::DirectionalPhong<1>::near_unit(n, s);
            near += u ? 1 : 0;
            series += s ? 1 : 0;
            ASSERT_EQ(unit_flag(flags.data(), t), (u ? 1u : 0u) | (s ? 2u : 0u)) << file << ", triangle " << t;  // (unit_flags.hpp)
        }
        std::printf("%s: %d triangles, %d within 1/16 of unit length (near_unit), %d within 1/40 (its series)\n", file, mesh.triangle_count,
                    near, series);
    };
    int near = 0, series = 0;
    count("standard_specular.toml", near, series);
    EXPECT_EQ(series, 1984);
    count("teapot.toml", near, series);
    EXPECT_GT(near, 0);
}
