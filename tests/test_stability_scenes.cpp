// Stiff and extreme cases at the scene level (issue 8): one scene per case (tests/data/stability), rendered by
// glint's fixed-point core and by the double-precision reference in the shading modes that matter for it.
// Each test asserts a verdict for its case and writes one Markdown table row per case and mode (the README's
// "Stiff and extreme scenes"). test_stability.cpp has the same kinds of cases at one surface point.
//
// Bounds. Where nothing says otherwise a case is held to what every example scene is held to in
// test_images.cpp: max 1 LSB against the reference, no coverage mismatch. That bound is the core's 0.5 LSB
// (illumination.hpp) plus the final rounding to 8 bits of two colours rounded independently; interpolation adds
// nothing measurable. Each case also asserts what it specifically risks (a wrap-around, a hole, an overflow),
// with the reason next to the assertion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"
#include "support/report.hpp"

using namespace glint::sim;

namespace {

Scene load(const std::string& file) { return load_scene(std::string(GLINT_SCENES) + "/" + file); }

const char* mode_name(Shading m) { return m == Shading::flat ? "flat" : m == Shading::gouraud ? "Gouraud" : "Phong"; }

struct Both {
    Image fixed, ref;
    Comparison c;
};
Both render_both(const Scene& s, Shading mode) {
    RenderOptions o;
    o.shading = mode;
    Both b{render_fixed(s, o), render_reference(s, o), {}};
    b.c = compare(b.fixed, b.ref);
    return b;
}
Image fixed_only(const Scene& s, Shading mode) {
    RenderOptions o;
    o.shading = mode;
    return render_fixed(s, o);
}

std::size_t pixels(const Image& im) { return static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height); }
std::uint8_t at(const Image& im, int x, int y, int ch) {
    return im.shade[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x)) + static_cast<std::size_t>(ch)];
}

// Over the covered pixels, all three channels.
struct Stats {
    double mean = 0;
    int min = 255, max = 0;
    std::uint64_t covered = 0;
};
Stats stats(const Image& im) {
    Stats s;
    double sum = 0;
    for (std::size_t i = 0; i < pixels(im); ++i) {
        if (!im.covered[i]) continue;
        ++s.covered;
        for (std::size_t k = 0; k < 3; ++k) {
            const int v = im.shade[3 * i + k];
            sum += v;
            s.min = std::min(s.min, v);
            s.max = std::max(s.max, v);
        }
    }
    if (s.covered > 0) s.mean = sum / (3.0 * static_cast<double>(s.covered));
    return s;
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
    char b[400];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(b, sizeof b, f, ap);
    va_end(ap);
    return b;
}

// "max 1 LSB, PSNR 57.3 dB, 0 coverage mismatches"
std::string error_text(const Comparison& c) {
    const std::string psnr = c.covered == 0 ? "PSNR n/a (nothing drawn)" : std::isinf(c.psnr) ? "PSNR ∞ (identical)" : fmt("PSNR %.1f dB", c.psnr);
    return fmt("max %.0f LSB, %s, %llu coverage mismatches", c.max_all(), psnr.c_str(), static_cast<unsigned long long>(c.coverage_mismatches));
}

// The verdict a row shows: what the test asserted held ("pass", or "known issue: why" where the bound asserted is
// the best the code reaches), or it did not ("FAIL", and the test fails too).
std::string verdict(bool held, const char* known_issue = nullptr) {
    if (!held) return "FAIL";
    return known_issue ? std::string("known issue: ") + known_issue : "pass";
}

void row(const std::string& name, const char* scene, const std::string& mode, const std::string& fixed, const std::string& reference,
         const std::string& error, const std::string& bound, const std::string& verdict_text) {
    glint::test::report("stiff_scenes", "| " + name + " | `" + scene + "` | " + mode + " | " + fixed + " | " + reference + " | " + error +
                                                " | " + bound + " | " + verdict_text + " |");
}

// The usual bound, asserted; returns whether it held.
bool within_one_lsb(const Both& b, const std::string& what) {
    EXPECT_EQ(b.c.coverage_mismatches, 0u) << what;
    EXPECT_LE(b.c.max_all(), 1.0) << what << ": " << b.c.summary();
    return b.c.coverage_mismatches == 0 && b.c.max_all() <= 1.0;
}

// Largest channel difference between two fixed-point images over the pixels either covers, and the pixels
// covered by one only.
struct Diff {
    int max = 0;
    std::uint64_t coverage = 0;
};
Diff diff(const Image& a, const Image& b) {
    Diff d;
    for (std::size_t i = 0; i < pixels(a); ++i) {
        if (a.covered[i] != b.covered[i]) ++d.coverage;
        if (!a.covered[i] || !b.covered[i]) continue;
        for (std::size_t k = 0; k < 3; ++k) d.max = std::max(d.max, std::abs(int{a.shade[3 * i + k]} - int{b.shade[3 * i + k]}));
    }
    return d;
}

}  // namespace

// Sorts first among the report files (readme-figures reads them in file-name order): the table's header.
TEST(StabilityScenes, 0_TableHeader) {
    glint::test::report("stiff_scenes",
                        "| case | scene | mode | fixed | reference | error vs reference | bound asserted | verdict |\n"
                        "|---|---|---|---|---|---|---|---|");
}

// n = 10^4 on an 8 x 6 sphere: the highlight (normals within ~0.006 rad of the mirror direction) lies inside a
// face. Gouraud evaluates the model at the vertices only: the specular term is 0 at every vertex, so the image
// must be the one without specular (within 1 LSB), as the reference's is. Phong must find the highlight: some
// pixel at least 60 LSB brighter than without specular. The lobe is about a pixel wide here (the interpolated
// normal turns ~0.01 rad per pixel, R·V twice as fast): the pixel centre nearest the peak, within 0.71 px of
// it, sees (R·V)^n >= e^-1, 0.9 · 0.37 · 255 = 84 LSB before the sum clamps at 255; 60 leaves room for the
// estimated turning rate. And 1 LSB against the reference (the core holds n = 10^4 to 0.5 LSB at one point,
// test_stability.cpp).
TEST(StabilityScenes, ExponentTenThousandOnACoarseMesh) {
    const Scene s = load("exponent_1e4_coarse.toml");
    Scene diffuse = s;
    diffuse.materials[0].ks = {0, 0, 0};
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Both d = render_both(diffuse, mode);
        const Stats f = stats(b.fixed), r = stats(b.ref);
        const Diff g = diff(b.fixed, d.fixed), gr = diff(b.ref, d.ref);  // the highlight: what specular adds at most
        bool held = within_one_lsb(b, mode_name(mode));
        std::string bound = "1 LSB, 0 mismatches; ";
        if (mode == Shading::gouraud) {
            EXPECT_LE(g.max, 1) << "Gouraud must miss the highlight between vertices";
            EXPECT_LE(gr.max, 1) << "the reference's Gouraud misses it too";
            held = held && g.max <= 1 && gr.max <= 1;
            bound += "misses it: specular adds ≤ 1 LSB anywhere";
        } else {
            EXPECT_GE(g.max, 60) << "Phong must find the highlight";
            EXPECT_GE(gr.max, 60);
            held = held && g.max >= 60 && gr.max >= 60;
            bound += "finds it: specular adds ≥ 60 LSB somewhere";
        }
        row("n = 10⁴, coarse sphere (8 × 6)", "exponent_1e4_coarse.toml", mode_name(mode), fmt("peak %d, highlight +%d", f.max, g.max),
            fmt("peak %d, highlight +%d", r.max, gr.max), error_text(b.c), bound, verdict(held));
    }
}

// A point light exactly at a vertex of the torus's inner equator: distance 0 there (no direction: that vertex
// keeps the ambient term, as in the reference), and 1/d² attenuation (a = b = 0) clamped to 1 around it.
// No division by zero (the sanitizer build traps one), 1 LSB everywhere, and the ring lit across the hole.
TEST(StabilityScenes, PointLightOnTheSurface) {
    const Scene s = load("light_on_surface.toml");
    const Real3 light = s.lights[0].position, shift = s.objects[0].transform.translate;
    const Real3 vertex{light[0] - shift[0], light[1] - shift[1], light[2] - shift[2]};
    const auto& pos = s.objects[0].mesh.positions;
    ASSERT_NE(std::find(pos.begin(), pos.end(), vertex), pos.end()) << "the light must sit exactly on a vertex";
    // Where the light is seen: the camera looks straight down (-y) with up -z: view x = world x, view y =
    // -world z, depth = height above. The probe is the covered pixel nearest to it.
    const Real3 eye = s.camera.position;
    ASSERT_EQ(s.camera.target[0], eye[0]);
    ASSERT_EQ(s.camera.target[2], eye[2]);
    const double sy = 1 / std::tan(s.camera.fov_y * M_PI / 360), sx = sy * s.height / s.width, depth = eye[1] - light[1];
    const double lx = s.width / 2.0 * (1 + sx * (light[0] - eye[0]) / depth), ly = s.height / 2.0 * (1 + sy * (light[2] - eye[2]) / depth);
    const int ambient = static_cast<int>(std::lround(255 * 0.2 * 0.3));
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Stats f = stats(b.fixed), r = stats(b.ref);
        int px = -1, py = -1;
        double best = 1e9;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const double dd = std::hypot(x + 0.5 - lx, y + 0.5 - ly);
                if (b.fixed.covered[static_cast<std::size_t>(y * s.width + x)] && dd < best) best = dd, px = x, py = y;
            }
        ASSERT_LT(best, 3) << "the light's vertex must be in view";
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_GE(f.max, ambient + 100) << "the light lights the ring across the hole";
        held = held && f.max >= ambient + 100;
        row("point light on the surface (d = 0 at a vertex)", "light_on_surface.toml", mode_name(mode),
            fmt("peak %d, mean %.2f, next to the light (%d, %d) %d", f.max, f.mean, px, py, at(b.fixed, px, py, 0)),
            fmt("peak %d, mean %.2f, next to the light %d", r.max, r.mean, at(b.ref, px, py, 0)), error_text(b.c),
            fmt("1 LSB, 0 mismatches; lit: peak ≥ ambient %d + 100", ambient), verdict(held));
    }
}

// A point light 10^5 units away with b = 2^-13: d = 10^5 must neither overflow (d² = 10^10) nor lose the
// attenuation. Across the unit ball the light's direction changes by 10^-5 rad and f_att by 10^-5: the image
// must be the directional light's of the same direction and intensity Ip·f_att within 1 LSB (the
// intensity's u5_11 rounding moves it by < 0.1 LSB, the direction's by less).
TEST(StabilityScenes, PointLightFarAway) {
    const Scene s = load("light_far_away.toml");
    const LightDesc& p = s.lights[0];
    const double d = std::sqrt(p.position[0] * p.position[0] + p.position[1] * p.position[1] + p.position[2] * p.position[2]);
    ASSERT_NEAR(d, 1e5, 1e-6);
    Scene dir = s;
    dir.lights[0] = LightDesc{};
    dir.lights[0].kind = LightKind::directional;
    dir.lights[0].direction = {p.position[0] / d, p.position[1] / d, p.position[2] / d};
    const double f_att = 1 / (p.a + p.b * d + p.c * d * d);
    dir.lights[0].intensity = {p.intensity[0] * f_att, p.intensity[1] * f_att, p.intensity[2] * f_att};
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Image directional = fixed_only(dir, mode);
        const Stats f = stats(b.fixed), r = stats(b.ref);
        const Diff dd = diff(b.fixed, directional);
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_LE(dd.max, 1) << "the far point light must light as the directional light it approaches";
        EXPECT_EQ(dd.coverage, 0u);
        EXPECT_GT(f.max, 150) << "it still lights";
        held = held && dd.max <= 1 && dd.coverage == 0 && f.max > 150;
        row("point light 10⁵ away, b = 2⁻¹³", "light_far_away.toml", mode_name(mode), fmt("mean %.2f", f.mean), fmt("mean %.2f", r.mean),
            error_text(b.c), fmt("1 LSB, 0 mismatches; = directional light of Ip·f_att within 1 LSB (measured %d)", dd.max), verdict(held));
    }
}

// Eight lights summing to up to ~300 times full scale. The core sums in u8_24 with saturation: every pixel
// the reference saturates (255) must be 255, and adding lights can only brighten, so no channel of any pixel
// may be darker than with light 0 alone (a wrap-around would make the brightest pixels dark). 1 LSB elsewhere:
// the HDR bound the README states for Ip up to 16 holds here, unsaturated pixels being lit by light 0 only.
TEST(StabilityScenes, EightSaturatingLights) {
    const Scene s = load("eight_lights.toml");
    ASSERT_EQ(s.lights.size(), 8u);
    Scene one = s;
    one.lights.resize(1);
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Image single = fixed_only(one, mode);
        std::uint64_t saturated = 0, ref_saturated = 0, not_full = 0, darker = 0;
        for (std::size_t i = 0; i < pixels(b.fixed); ++i) {
            if (!b.fixed.covered[i]) continue;
            bool all = true, ref_all = true;
            for (std::size_t k = 0; k < 3; ++k) {
                all = all && b.fixed.shade[3 * i + k] == 255;
                ref_all = ref_all && b.ref.shade[3 * i + k] == 255;
                if (b.ref.shade[3 * i + k] == 255 && b.fixed.shade[3 * i + k] != 255) ++not_full;
                if (b.fixed.shade[3 * i + k] < single.shade[3 * i + k]) ++darker;
            }
            saturated += all ? 1u : 0u;
            ref_saturated += ref_all ? 1u : 0u;
        }
        const Stats f = stats(b.fixed), r = stats(b.ref);
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_EQ(not_full, 0u) << "saturated in the reference, not full scale in the fixed point";
        EXPECT_EQ(darker, 0u) << "darker with eight lights than with one: a wrap-around";
        EXPECT_GT(ref_saturated, f.covered / 3) << "the case must saturate a good part of the ball";
        EXPECT_LT(ref_saturated, f.covered) << "... and leave some of it to light 0";
        held = held && not_full == 0 && darker == 0 && ref_saturated > f.covered / 3 && ref_saturated < f.covered;
        row("8 lights, 7 of Ip = 31, sum ≤ 304 × full scale", "eight_lights.toml", mode_name(mode),
            fmt("%llu of %llu px at 255, min %d", static_cast<unsigned long long>(saturated), static_cast<unsigned long long>(f.covered), f.min),
            fmt("%llu px at 255, min %d", static_cast<unsigned long long>(ref_saturated), r.min), error_text(b.c),
            fmt("1 LSB, 0 mismatches; 255 wherever the reference is; no channel darker than light 0 alone (%llu)",
                static_cast<unsigned long long>(darker)),
            verdict(held));
    }
}

// The eye inside a sphere, a cube in front of it. Culled, the sphere is all back faces: the image must be the
// cube's alone, pixel for pixel (nothing drawn that should not be). Not culled, the sphere's inside covers
// every pixel, and the depth test keeps the cube in front of it (its pixels unchanged).
TEST(StabilityScenes, CameraInsideAnObject) {
    const Scene s = load("camera_inside.toml");
    ASSERT_TRUE(s.objects[0].cull_backfaces);
    Scene cube_only = s;
    cube_only.objects.erase(cube_only.objects.begin());
    Scene unculled = s;
    unculled.objects[0].cull_backfaces = false;
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Image cube = fixed_only(cube_only, mode);
        const Stats fc = stats(cube);
        ASSERT_GT(fc.covered, 300u);
        for (bool culled : {true, false}) {
            const Both b = render_both(culled ? s : unculled, mode);
            const Stats f = stats(b.fixed), r = stats(b.ref);
            const Diff dc = diff(b.fixed, cube);
            bool held = within_one_lsb(b, mode_name(mode));
            std::string bound = "1 LSB, 0 mismatches; ";
            if (culled) {
                EXPECT_EQ(dc.coverage, 0u) << "only the cube may be drawn";
                EXPECT_EQ(dc.max, 0);
                held = held && dc.coverage == 0 && dc.max == 0;
                bound += "= the cube alone, exactly";
            } else {
                std::uint64_t cube_changed = 0;
                for (std::size_t i = 0; i < pixels(cube); ++i)
                    if (cube.covered[i])
                        for (std::size_t k = 0; k < 3; ++k) cube_changed += b.fixed.shade[3 * i + k] != cube.shade[3 * i + k] ? 1u : 0u;
                EXPECT_EQ(f.covered, pixels(b.fixed)) << "the inside covers every pixel";
                EXPECT_EQ(cube_changed, 0u) << "the cube stays in front";
                held = held && f.covered == pixels(b.fixed) && cube_changed == 0;
                bound += "every pixel covered; the cube's pixels unchanged";
            }
            row(culled ? "camera inside a sphere, back faces culled" : "camera inside a sphere, not culled", "camera_inside.toml",
                mode_name(mode), fmt("%llu px drawn, mean %.2f", static_cast<unsigned long long>(f.covered), f.mean),
                fmt("%llu px, mean %.2f", static_cast<unsigned long long>(r.covered), r.mean), error_text(b.c), bound, verdict(held));
        }
    }
}

namespace {

// Which pixels the near-plane scene covers, from the scene's own geometry in double: rays through the pixel
// centre (offset by dx, dy pixels) against the floor, the wall and the true ball, visible between near and far;
// the ball, back faces culled, shows nothing where its front is cut away by the near plane.
struct NearPlaneGeometry {
    const Scene& s;
    bool with_ball;
    Real3 r{}, u{}, b{};  // camera basis: right, up, back (view rows)
    double sx = 0, sy = 0;
    NearPlaneGeometry(const Scene& scene, bool ball) : s(scene), with_ball(ball) {
        const Camera& c = s.camera;
        Real3 f{c.target[0] - c.position[0], c.target[1] - c.position[1], c.target[2] - c.position[2]};
        const double lf = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        for (double& x : f) x /= lf;
        r = {f[1] * c.up[2] - f[2] * c.up[1], f[2] * c.up[0] - f[0] * c.up[2], f[0] * c.up[1] - f[1] * c.up[0]};
        const double lr = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        for (double& x : r) x /= lr;
        u = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
        b = {-f[0], -f[1], -f[2]};
        sy = 1 / std::tan(c.fov_y * M_PI / 360);
        sx = sy * s.height / s.width;
    }
    bool covered(double x, double y) const {
        const double xv = (2 * x / s.width - 1) / sx, yv = (1 - 2 * y / s.height) / sy;  // view ray (xv, yv, -1): t = depth
        Real3 dir;
        for (std::size_t k = 0; k < 3; ++k) dir[k] = xv * r[k] + yv * u[k] - b[k];
        const Real3& o = s.camera.position;
        const double near = s.camera.near, far = s.camera.far;
        auto visible = [&](double t) { return t >= near && t <= far; };
        if (dir[1] < 0) {  // the floor y = 0, |x|, |z| <= 15
            const double t = -o[1] / dir[1];
            if (visible(t) && std::fabs(o[0] + t * dir[0]) <= 15 && std::fabs(o[2] + t * dir[2]) <= 15) return true;
        }
        if (dir[0] > 0) {  // the wall x = 0.9, |y|, |z| <= 15
            const double t = (0.9 - o[0]) / dir[0];
            if (visible(t) && std::fabs(o[1] + t * dir[1]) <= 15 && std::fabs(o[2] + t * dir[2]) <= 15) return true;
        }
        if (with_ball) {
            const ObjectDesc& ball = s.objects[2];
            const Real3 c = ball.transform.translate;
            const double radius = 0.25;
            const Real3 oc{o[0] - c[0], o[1] - c[1], o[2] - c[2]};
            const double a = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
            const double bb = oc[0] * dir[0] + oc[1] * dir[1] + oc[2] * dir[2];
            const double cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - radius * radius;
            const double disc = bb * bb - a * cc;
            if (disc >= 0 && visible((-bb - std::sqrt(disc)) / a)) return true;
        }
        return false;
    }
    // 1 covered, 0 not, -1 within a pixel of an edge (the 3 x 3 samples a pixel apart disagree): not judged.
    int expected(int px, int py) const {
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) n += covered(px + 0.5 + dx, py + 0.5 + dy) ? 1 : 0;
        return n == 9 ? 1 : n == 0 ? 0 : -1;
    }
};

}  // namespace

// A floor and a wall from 15 units behind the eye to 15 in front, and a ball cut by the near plane. Clipping
// keeps coverage identical to the reference's by construction (both walk the same triangles), so the test
// also checks coverage against the scene's exact geometry: every pixel more than a pixel from an edge must be
// covered exactly when a ray through it meets a surface between near and far (no gap where triangles were
// cut, nothing of what lies behind the eye or before the near plane drawn; the ball open where it is cut).
TEST(StabilityScenes, ObjectsCrossingTheNearPlane) {
    const Scene s = load("near_plane_cross.toml");
    ASSERT_EQ(s.objects.size(), 3u);
    const NearPlaneGeometry geometry(s, true);
    // The ball's cut: the pixel on the ray through its centre sees into it (its front is before the near plane).
    {
        const Real3 c = s.objects[2].transform.translate;
        ASSERT_LT(-(c[2] - s.camera.position[2]) - 0.25, s.camera.near) << "the ball must be cut by the near plane";
    }
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        std::uint64_t judged = 0, wrong = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const int e = geometry.expected(x, y);
                if (e < 0) continue;
                ++judged;
                wrong += (b.fixed.covered[static_cast<std::size_t>(y * s.width + x)] != 0) != (e == 1) ? 1u : 0u;
            }
        const Stats f = stats(b.fixed), r = stats(b.ref);
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_EQ(wrong, 0u) << "coverage differs from the exact geometry away from edges";
        EXPECT_GT(judged, pixels(b.fixed) * 3 / 4);
        held = held && wrong == 0 && judged > pixels(b.fixed) * 3 / 4;
        row("floor, wall, ball crossing the near plane", "near_plane_cross.toml", mode_name(mode),
            fmt("%llu px drawn, mean %.2f", static_cast<unsigned long long>(f.covered), f.mean),
            fmt("%llu px, mean %.2f", static_cast<unsigned long long>(r.covered), r.mean), error_text(b.c),
            fmt("1 LSB, 0 mismatches; coverage = exact geometry on %llu px away from edges (%llu wrong)",
                static_cast<unsigned long long>(judged), static_cast<unsigned long long>(wrong)),
            verdict(held));
    }
}

// The same scene at three scales. x 10^4: every length fits the formats (view space within 3.2·10^4 <
// 32768, the light in q20_12), the relative precision only improves, so the image must be the unit scene's:
// within 1 LSB, and coverage equal but for pixels whose centre lies within rounding of an edge (the unit
// scene's vertices are rounded to 2^-16, 2·10^-5 of the radius, ~10^-3 px here; bound: 2 px, measured 0).
TEST(StabilityScenes, GiantScene) {
    const Scene unit = load("scale_unit.toml"), giant = load("scale_giant.toml");
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(giant, mode);
        const Image u = fixed_only(unit, mode);
        const Diff d = diff(b.fixed, u);
        const Stats f = stats(b.fixed), r = stats(b.ref), fu = stats(u);
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_LE(d.max, 1) << "the giant scene must give the unit scene's image";
        EXPECT_LE(d.coverage, 2u);
        held = held && d.max <= 1 && d.coverage <= 2;
        row("giant: scale_unit × 10⁴ (up to 1.1·10⁵ units)", "scale_giant.toml", mode_name(mode), fmt("mean %.2f (unit scene %.2f)", f.mean, fu.mean),
            fmt("mean %.2f", r.mean), error_text(b.c),
            fmt("1 LSB, 0 mismatches; = unit image within 1 LSB (measured %d), ≤ 2 px coverage (measured %llu)", d.max,
                static_cast<unsigned long long>(d.coverage)),
            verdict(held));
    }
}

// x 10^-4: below the formats' resolution. Positions are q16_16 (2^-16 = 1.5·10^-5 units): the ball of radius
// 8·10^-5 keeps ~5 steps of radius, and the reference draws those same rounded vertices, so coverage still
// agrees. Light positions are q20_12 (2^-12 = 2.4·10^-4 units, as large as the whole scene) while the
// reference lights with the scene's exact position, so shading cannot match: a known issue, asserted at the
// error the code reaches (deterministic: integer arithmetic against the same double reference; a change shows).
// The diagnosis is asserted too: with the light moved to the position q20_12 gives it, Gouraud is back within
// 1 LSB (nothing else is lost per vertex); Phong keeps an error from interpolating positions in q16_16 steps of
// about a tenth of the eye distance (the eye and light vectors per pixel).
TEST(StabilityScenes, MicroscopicScene) {
    const Scene unit = load("scale_unit.toml"), micro = load("scale_micro.toml");
    // The view is a translation (looking down -z, up +y): the light's view position, rounded to q20_12, and back.
    const Camera& cam = micro.camera;
    ASSERT_EQ(cam.target[0], cam.position[0]);
    ASSERT_EQ(cam.target[1], cam.position[1]);
    ASSERT_LT(cam.target[2], cam.position[2]);
    ASSERT_EQ(cam.up, (Real3{0, 1, 0}));
    Scene rounded = micro;
    for (std::size_t k = 0; k < 3; ++k) {
        const double v = micro.lights[0].position[k] - cam.position[k];
        rounded.lights[0].position[k] = cam.position[k] + std::floor(v * 4096 + 0.5) / 4096;
    }
    const int best[3] = {0, 64, 114};          // reached, per mode (flat unused)
    const int best_rounded[3] = {0, 1, 19};    // with the light where q20_12 puts it
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(micro, mode);
        const Both q = render_both(rounded, mode);
        const Image u = fixed_only(unit, mode);
        const Diff d = diff(b.fixed, u);
        const Stats f = stats(b.fixed), r = stats(b.ref), fu = stats(u);
        const int m = static_cast<int>(mode);
        EXPECT_EQ(b.c.coverage_mismatches, 0u);
        EXPECT_GT(f.covered, 500u);
        EXPECT_LE(b.c.max_all(), best[m]) << b.c.summary();
        EXPECT_LE(q.c.max_all(), best_rounded[m]) << q.c.summary();
        const bool held = b.c.coverage_mismatches == 0 && f.covered > 500 && b.c.max_all() <= best[m] && q.c.max_all() <= best_rounded[m];
        row("microscopic: scale_unit × 10⁻⁴", "scale_micro.toml", mode_name(mode), fmt("mean %.2f (unit scene %.2f)", f.mean, fu.mean),
            fmt("mean %.2f", r.mean),
            error_text(b.c) + fmt("; light at its q20_12 position: max %.0f LSB; vs unit image max %d LSB, %llu px coverage", q.c.max_all(), d.max,
                                  static_cast<unsigned long long>(d.coverage)),
            fmt("%d LSB (reached), 0 mismatches; light rounded as q20_12 rounds it: %d LSB", best[m], best_rounded[m]),
            verdict(held, "below the formats' resolution: the light's q20_12 position is off by up to 1.2·10⁻⁴ in a scene 3·10⁻⁴ "
                          "across; Phong also interpolates positions in 2⁻¹⁶ steps"));
    }
}

// Vertex normals -x and +x: interpolated, the normal is (x, 0, 0), exactly zero on the centre pixel column
// (weights 1/2 and 1/2). The zero normal leaves the ambient term (illumination.hpp); a tiny one must
// renormalise to a unit ±x, never overflow. Asserted: 1 LSB against the reference off the centre column, the
// fixed point's centre column exactly the ambient term ka·Ia, nothing outside the range the reference spans.
// On the centre column the reference's double weights leave a residue of ~1e-16 in N; it treats a normal
// shorter than 2^-30 (the core's resolution) as zero (sim/render/reference.cpp, interpolated_normal), so it
// agrees; were it to renormalise the residue, the column could differ by the model's full step (lit /
// ambient), which the bound on it still allows and the verdict would then call a known issue.
// Gouraud has unit normals at the vertices only, so no zero: 1 LSB everywhere.
TEST(StabilityScenes, OppositeVertexNormals) {
    const Scene s = load("opposite_normals.toml");
    ASSERT_EQ(s.width % 2, 1) << "the zero line must fall on a pixel centre";
    const int centre = s.width / 2;
    const int ambient = static_cast<int>(std::lround(255 * s.ambient[0] * s.materials[0].ka[0]));
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Stats f = stats(b.fixed), r = stats(b.ref);
        int off_centre = 0, outside = 0, centre_px = 0, centre_steps = 0, centre_not_ambient = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                if (!b.fixed.covered[static_cast<std::size_t>(y * s.width + x)]) continue;
                if (x == centre) {
                    ++centre_px;
                    centre_steps += std::abs(at(b.fixed, x, y, 0) - at(b.ref, x, y, 0)) > 1 ? 1 : 0;
                    centre_not_ambient += at(b.fixed, x, y, 0) != ambient ? 1 : 0;
                }
                for (int k = 0; k < 3; ++k) {
                    const int fv = at(b.fixed, x, y, k);
                    if (x != centre) off_centre = std::max(off_centre, std::abs(fv - at(b.ref, x, y, k)));
                    outside += fv < r.min || fv > r.max ? 1 : 0;
                }
            }
        const int step = r.max - r.min;  // the model's whole discontinuity: lit right of the line, ambient left
        EXPECT_EQ(b.c.coverage_mismatches, 0u);
        EXPECT_GT(centre_px, 40);
        EXPECT_LE(off_centre, 1) << "1 LSB away from the zero line";
        EXPECT_EQ(outside, 0) << "a pixel outside the reference's range: the renormalisation blew up";
        EXPECT_LE(b.c.max_all(), step);
        bool held = b.c.coverage_mismatches == 0 && centre_px > 40 && off_centre <= 1 && outside == 0 && b.c.max_all() <= step;
        std::string bound = "1 LSB, 0 mismatches";
        const char* known = nullptr;
        if (mode == Shading::gouraud) {
            EXPECT_LE(b.c.max_all(), 1.0);
            held = held && b.c.max_all() <= 1.0;
        } else {
            EXPECT_EQ(centre_not_ambient, 0) << "N = 0 on the centre column: the ambient term alone";
            held = held && centre_not_ambient == 0;
            bound = fmt("1 LSB, 0 mismatches off the centre column; on it: fixed = ambient %d exactly, ≤ the step %d LSB; "
                        "nothing outside the reference's range [%d, %d]", ambient, step, r.min, r.max);
            if (b.c.max_all() > 1.0) known = "the reference's, not the core's: it renormalises the rounding residue of N = 0";
        }
        const int py = s.height / 2;
        const bool phong = mode == Shading::phong;
        row("opposite vertex normals (interpolated N = 0 on a line)", "opposite_normals.toml", mode_name(mode),
            phong ? fmt("mean %.2f; centre column: %d of %d px ambient", f.mean, centre_px - centre_not_ambient, centre_px)
                  : fmt("mean %.2f; centre pixel %d", f.mean, at(b.fixed, centre, py, 0)),
            phong ? fmt("mean %.2f; centre column: %d of %d px lit", r.mean, centre_steps, centre_px)
                  : fmt("mean %.2f; centre pixel %d", r.mean, at(b.ref, centre, py, 0)),
            error_text(b.c) + fmt("; off the centre column max %d LSB", off_centre), bound, verdict(held, known));
    }
}

// A spot cone passing the ball by 0.27 degrees, hard edge: every pixel must be the ambient term alone, exactly
// the image with no light at all, in both renderers. Widened to 20 degrees the cone must light part of the
// ball (so the first check can fail), and its hard edge is where the renderers may differ by the full step:
// asserted on at most the pixels along the edge (README: "pixels within rounding distance of it can differ by
// the full edge step").
TEST(StabilityScenes, SpotConeJustMissesTheObject) {
    const Scene s = load("spot_miss.toml");
    Scene dark = s;
    dark.lights.clear();
    Scene wide = s;
    wide.lights[0].cutoff = 20;
    for (Shading mode : {Shading::gouraud, Shading::phong}) {
        const Both b = render_both(s, mode);
        const Both none = render_both(dark, mode);
        const Diff df = diff(b.fixed, none.fixed), dr = diff(b.ref, none.ref);
        const Stats f = stats(b.fixed), r = stats(b.ref);
        bool held = within_one_lsb(b, mode_name(mode));
        EXPECT_EQ(df.max, 0) << "the cone misses: the ambient term alone";
        EXPECT_EQ(dr.max, 0);
        held = held && df.max == 0 && dr.max == 0;
        row("spot cone misses the ball by 0.27°", "spot_miss.toml", mode_name(mode), fmt("max %d (no light: %d)", f.max, stats(none.fixed).max),
            fmt("max %d", r.max), error_text(b.c), "1 LSB, 0 mismatches; = the image without the light, exactly", verdict(held));

        const Both w = render_both(wide, mode);
        const Diff lit = diff(w.fixed, none.fixed);
        std::uint64_t over = 0;
        for (std::size_t i = 0; i < pixels(w.fixed); ++i) {
            int e = 0;
            for (std::size_t k = 0; k < 3; ++k) e = std::max(e, std::abs(int{w.fixed.shade[3 * i + k]} - int{w.ref.shade[3 * i + k]}));
            over += e > 1 ? 1u : 0u;
        }
        EXPECT_GE(lit.max, 30) << "the wider cone must light the ball";
        EXPECT_EQ(w.c.coverage_mismatches, 0u);
        EXPECT_LE(over, 8u) << "only pixels along the cone's edge may differ by more than 1 LSB";
        const bool wide_held = lit.max >= 30 && w.c.coverage_mismatches == 0 && over <= 8;
        row("the same cone widened to 20° (control)", "spot_miss.toml", mode_name(mode), fmt("max %d", stats(w.fixed).max),
            fmt("max %d", stats(w.ref).max), error_text(w.c) + fmt("; %llu px over 1 LSB", static_cast<unsigned long long>(over)),
            "lit (≥ 30 LSB over ambient); > 1 LSB only on ≤ 8 px along the hard edge", verdict(wide_held));
    }
}
