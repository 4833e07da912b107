// Named stiff and extreme cases of the illumination model, each with its expected behaviour asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "glint/illumination.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/reference.hpp"
#include "support/report.hpp"

using namespace glint;
using sim::quantize;
using sim::quantize3;
using sim::real;

namespace {

constexpr auto table_1 = power_table(1.0);
constexpr auto table_32 = power_table(32.0);
constexpr auto table_1e4 = power_table(10000.0);

// One scene, in both the fixed-point and the judge's form, built from the same quantized values.
struct Scene {
    LightSet<8> set;
    Material m;
    std::vector<ref::Light> lights;
    ref::Material rm;
    std::array<double, 3> ambient{};

    Scene(double ka, double kd, double ks, const PowerTable<>* table, double n, bool blinn = false) {
        for (std::size_t c = 0; c < 3; ++c) {
            m.ka[c] = quantize<u1_15>(ka);
            m.kd[c] = quantize<u1_15>(kd);
            m.ks[c] = quantize<u1_15>(ks);
            rm.ka[c] = real(m.ka[c]);
            rm.kd[c] = real(m.kd[c]);
            rm.ks[c] = real(m.ks[c]);
        }
        m.shininess = table;
        m.model = blinn ? SpecularModel::blinn_phong : SpecularModel::phong;
        rm.specular = table != nullptr;
        rm.n = n;
        rm.blinn = blinn;
    }
    void set_ambient(double ia) {
        for (std::size_t c = 0; c < 3; ++c) {
            set.ambient[c] = quantize<u5_11>(ia);
            ambient[c] = real(set.ambient[c]);
        }
    }
    void add(const Light& l, double falloff = 0) {
        set.light[set.count++] = l;
        ref::Light r;
        r.kind = l.type == LightType::directional ? ref::Kind::directional
                                                   : (l.type == LightType::point ? ref::Kind::point : ref::Kind::spot);
        for (std::size_t c = 0; c < 3; ++c) r.ip[c] = real(l.intensity[c]);
        r.direction = {real(l.direction.x), real(l.direction.y), real(l.direction.z)};
        r.position = {real(l.position.x), real(l.position.y), real(l.position.z)};
        r.a = real(l.attenuation.a);
        r.b = real(l.attenuation.b);
        r.c = real(l.attenuation.c);
        r.cos_cutoff = 1 - real(l.cutoff_chord) * real(l.cutoff_chord) / 2;  // the angle the chord stores
        r.falloff = falloff;
        lights.push_back(r);
    }
    struct Result {
        double fixed, judge;  // channel 0, in 8-bit units; the judge clamped to [0, 255]
        double error() const { return std::fabs(fixed - judge); }
    };
    Result shade(Vec3<q16_16> p, Vec3<q2_30> n, Vec3<q16_16> eye) const {
        const auto f = illuminate(SurfacePoint<q2_30>{p, n}, eye, m, set);
        const auto j = ref::illuminate({real(p.x), real(p.y), real(p.z)}, {real(n.x), real(n.y), real(n.z)},
                                       {real(eye.x), real(eye.y), real(eye.z)}, rm, ambient, lights);
        return {real(f.r) * 255, std::fmin(std::fmax(j[0], 0.0), 1.0) * 255};
    }
};

Light directional(double x, double y, double z, double ip) {
    const double l = std::sqrt(x * x + y * y + z * z);
    Light L;
    L.type = LightType::directional;
    L.direction = quantize3<q2_30>(x / l, y / l, z / l);
    L.intensity = {quantize<u5_11>(ip), quantize<u5_11>(ip), quantize<u5_11>(ip)};
    return L;
}
Light point(double x, double y, double z, double ip, double a = 1, double b = 0, double c = 0) {
    Light L;
    L.type = LightType::point;
    L.position = quantize3<q20_12>(x, y, z);
    L.intensity = {quantize<u5_11>(ip), quantize<u5_11>(ip), quantize<u5_11>(ip)};
    L.attenuation = {quantize<u16_16>(a), quantize<u16_16>(b), quantize<u16_16>(c)};
    return L;
}

const Vec3<q16_16> origin{};
const Vec3<q2_30> up = unit_vector<q2_30>(0, 0, 1);
Vec3<q16_16> at(double x, double y, double z) { return quantize3<q16_16>(x, y, z); }

void record(const char* name, const Scene::Result& r, const char* expected) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-44s fixed %9.4f  judge %9.4f  error %.4f LSB  (%s)", name, r.fixed, r.judge, r.error(), expected);
    test::report("stability", b);
}

}  // namespace

TEST(Stability, ExponentOne) {
    Scene s(0, 0, 1, &table_1, 1);
    s.add(directional(1, 0, 1, 1));
    const auto r = s.shade(origin, up, at(-3, 0.4, 2));
    record("n = 1", r, "a linear lobe, within 0.5 LSB");
    EXPECT_LE(r.error(), 0.5);
    EXPECT_GT(r.judge, 100);
}

TEST(Stability, ExponentTenThousand) {
    // The lobe is ~0.012 rad wide: sample the peak, its flank and just outside.
    Scene s(0, 0, 1, &table_1e4, 1e4);
    s.add(directional(1, 0, 1, 1));
    double worst = 0;
    for (double off : {0.0, 0.002, 0.005, 0.008, 0.012, 0.03}) {
        const auto r = s.shade(origin, up, at(-1000, 1000 * off, 1000));
        worst = std::fmax(worst, r.error());
    }
    const auto peak = s.shade(origin, up, at(-1000, 0, 1000));
    const auto flank = s.shade(origin, up, at(-1000, 5, 1000));
    record("n = 1e4, at the peak", peak, "full highlight");
    record("n = 1e4, on the flank (0.005 rad)", flank, "every sample across the lobe within 0.5 LSB");
    EXPECT_GT(flank.judge, 5);
    EXPECT_LT(flank.judge, 250);
    EXPECT_LE(worst, 0.5);
    EXPECT_GT(peak.fixed, 250);
}

TEST(Stability, GrazingLight) {
    Scene s(0.1, 1, 0, nullptr, 1);
    s.set_ambient(1);
    s.add(directional(1, 0, 0, 1));  // N·L = 0 exactly
    const auto exactly = s.shade(origin, up, at(0, 0, 5));
    Scene below(0.1, 1, 0, nullptr, 1);
    below.set_ambient(1);
    below.add(directional(1, 0, -1e-6, 1));  // N·L just below 0
    const auto just_below = below.shade(origin, up, at(0, 0, 5));
    record("N·L = 0", exactly, "ambient only");
    record("N·L just below 0", just_below, "ambient only");
    EXPECT_NEAR(exactly.fixed, 0.1 * 255, 0.01);
    EXPECT_NEAR(just_below.fixed, 0.1 * 255, 0.01);
    EXPECT_LE(exactly.error(), 0.5);
}

TEST(Stability, MirrorDirectionGivesTheFullHighlight) {
    Scene s(0, 0, 1, &table_32, 32);
    s.add(directional(0, 0, 1, 1));
    const auto exact = s.shade(origin, up, at(0, 0, 7));  // R = V = N: R·V = 1 exactly
    const auto f = illuminate(SurfacePoint<q2_30>{origin, up}, at(0, 0, 7), s.m, s.set);
    record("R·V = 1 exactly", exact, "ks·Ip = 1 exactly");
    EXPECT_EQ(f.r, u1_15::one());
    // V parallel to R in a general direction (the mirror image of L about a tilted normal).
    Scene t(0, 0, 1, &table_32, 32);
    t.add(directional(0.3, -0.5, 0.8, 1));
    const auto n = unit_vector<q2_30>(0.1, 0.2, 1.0);
    const double nx = real(n.x), ny = real(n.y), nz = real(n.z);
    const double lx = real(t.set.light[0].direction.x), ly = real(t.set.light[0].direction.y), lz = real(t.set.light[0].direction.z);
    const double ndl = nx * lx + ny * ly + nz * lz;
    const auto parallel = t.shade(origin, n, at(100 * (2 * ndl * nx - lx), 100 * (2 * ndl * ny - ly), 100 * (2 * ndl * nz - lz)));
    record("V parallel to R", parallel, "within 0.5 LSB of the peak");
    EXPECT_LE(parallel.error(), 0.5);
    EXPECT_GT(parallel.fixed, 254.4);
}

TEST(Stability, LightOnTheSurface) {
    Scene s(0.2, 1, 1, &table_32, 32);
    s.set_ambient(1);
    s.add(point(0, 0, 0, 1, 0, 0, 0));  // d = 0, a = b = c = 0
    const auto r = s.shade(origin, up, at(0, 0, 3));
    record("d = 0, a = b = c = 0", r, "no direction: ambient only, no division by zero");
    EXPECT_NEAR(r.fixed, 0.2 * 255, 0.01);
    EXPECT_LE(r.error(), 0.5);
}

TEST(Stability, NoAttenuationCoefficients) {
    Scene s(0, 1, 0, nullptr, 1);
    s.add(point(0, 0, 2, 1, 0, 0, 0));  // a = b = c = 0: f = min(1/0, 1) = 1
    const auto r = s.shade(origin, up, at(0, 0, 3));
    record("a = b = c = 0, d = 2", r, "f_att = 1: full diffuse");
    EXPECT_NEAR(r.fixed, 255, 0.01);
}

TEST(Stability, LightFarAway) {
    Scene s(0, 1, 0.5, &table_32, 32);
    s.add(point(60000, 0, 80000, 1, 1, 0.0001, 0));  // d = 1e5 scene units
    const auto r = s.shade(origin, up, at(-3, 0, 4));
    record("d = 1e5 scene units, b = 1e-4", r, "within 0.5 LSB");
    EXPECT_LE(r.error(), 0.5);
    EXPECT_GT(r.judge, 10);
}

TEST(Stability, StiffQuadraticAttenuation) {
    Scene s(0, 1, 0, nullptr, 1);
    s.add(point(0, 0, 0.01, 1, 1, 0, 1e4));  // c = 1e4 at d = 0.01: f = 1/2
    const auto r = s.shade(origin, up, at(0, 0, 3));
    record("c = 1e4, d = 0.01", r, "f_att = 1/2");
    EXPECT_LE(r.error(), 0.5);
    EXPECT_NEAR(r.fixed, 127.5, 0.5);  // d quantizes to 41/4096, so f_att = 1/(1 + 1.002)
    Scene far(0, 1, 0, nullptr, 1);
    far.add(point(0, 0, 1e5, 1, 1, 0, 1e4));  // c d^2 = 1e14: no overflow, f ~ 0
    const auto rf = far.shade(origin, up, at(0, 0, 3));
    record("c = 1e4, d = 1e5", rf, "f_att ~ 1e-14: dark, no overflow");
    EXPECT_EQ(rf.fixed, 0);
}

TEST(Stability, EightLightsSaturateAtFullScale) {
    Scene s(1, 1, 1, &table_32, 32);
    s.set_ambient(1);
    for (int i = 0; i < 8; ++i) s.add(directional(0.1 * i, 0.05 * i, 1, i < 4 ? 1.0 : 16.0));
    const auto f = illuminate(SurfacePoint<q2_30>{origin, up}, at(0, 0, 5), s.m, s.set);
    record("8 lights, Ip >= 1, sum past full scale", s.shade(origin, up, at(0, 0, 5)), "exactly full scale, no wrap");
    EXPECT_EQ(f.r, u1_15::one());
    EXPECT_EQ(f.g, u1_15::one());
    EXPECT_EQ(f.b, u1_15::one());
}

TEST(Stability, DegenerateNormals) {
    Scene s(0.3, 0.5, 0.3, &table_32, 32);
    s.set_ambient(0.5);
    s.add(directional(0.2, 0.1, 1, 0.8));
    const auto zero = s.shade(origin, Vec3<q2_30>{}, at(0, 1, 5));
    record("zero-length normal", zero, "ambient only");
    EXPECT_NEAR(zero.fixed, 0.15 * 255, 0.01);
    const auto unit = s.shade(origin, up, at(0, 1, 5));
    const auto shortn = s.shade(origin, quantize3<q2_30>(0, 0, 0.3), at(0, 1, 5));
    const auto longn = s.shade(origin, quantize3<q2_30>(0, 0, 1.7), at(0, 1, 5));
    record("unnormalized normal, |N| = 0.3", shortn, "same as the unit normal");
    record("unnormalized normal, |N| = 1.7", longn, "same as the unit normal");
    EXPECT_GT(unit.fixed, 60);
    EXPECT_LT(unit.fixed, 250);
    EXPECT_LE(std::fabs(shortn.fixed - unit.fixed), 0.01);
    EXPECT_LE(std::fabs(longn.fixed - unit.fixed), 0.01);
    EXPECT_LE(shortn.error(), 0.5);
}

TEST(Stability, SpotCutoffZeroAndNinetyDegrees) {
    constexpr auto falloff = power_table(8.0);
    auto spot = [&](double cutoff_deg) {
        Light L = point(0, 0, 4, 1);
        L.type = LightType::spot;
        L.direction = unit_vector<q2_30>(0, 0, -1);
        L.cutoff_chord = quantize<q2_30>(2 * std::sin(cutoff_deg * M_PI / 360));
        L.falloff = &falloff;
        Scene s(0, 1, 0, nullptr, 1);
        s.add(L, 8);
        return s;
    };
    const Scene zero = spot(0);
    const auto on_axis = zero.shade(origin, up, at(0, 0, 6));
    const auto off_axis = zero.shade(at(0.001, 0, 0), up, at(0, 0, 6));
    record("spot cutoff 0 deg, on the axis", on_axis, "lit: the edge belongs to the cone");
    record("spot cutoff 0 deg, 0.001 off the axis", off_axis, "dark");
    EXPECT_NEAR(on_axis.fixed, 255, 0.01);
    EXPECT_EQ(off_axis.fixed, 0);
    const Scene ninety = spot(90);
    const auto wide = ninety.shade(at(3, 0, 0), up, at(0, 0, 6));  // 36.9 deg off the axis
    const auto behind = ninety.shade(at(0, 0, 5), unit_vector<q2_30>(0, 0, -1), at(0, 0, 6));
    record("spot cutoff 90 deg, 36.9 deg off the axis", wide, "cos^8 falloff, within 0.5 LSB");
    record("spot cutoff 90 deg, behind the light", behind, "dark");
    EXPECT_LE(wide.error(), 0.5);
    EXPECT_GT(wide.fixed, 1);
    EXPECT_EQ(behind.fixed, 0);
}

// A cone of 1e-6 rad: cos(theta_c) = 1 - 5e-13 is below q2_30's resolution, so only the chord test can
// separate points at half and twice the cut-off angle; the fixed point must agree with the judge on both.
TEST(Stability, MicroradianSpotCone) {
    Light L = point(0, 0, 0, 1);
    L.type = LightType::spot;
    L.direction = unit_vector<q2_30>(0, 0, -1);
    L.cutoff_chord = quantize<q2_30>(2 * std::sin(1e-6 / 2));
    Scene s(0, 1, 0, nullptr, 1);
    s.add(L);
    const auto inside = s.shade(at(0.5e-6 * 100, 0, -100), up, at(0, 0, 1));   // 0.5e-6 rad off the axis
    const auto outside = s.shade(at(2e-6 * 100, 0, -100), up, at(0, 0, 1));    // 2e-6 rad off the axis
    record("spot cone 1e-6 rad, 0.5e-6 off the axis", inside, "lit, as the judge");
    record("spot cone 1e-6 rad, 2e-6 off the axis", outside, "dark, as the judge");
    EXPECT_GT(inside.judge, 100);
    EXPECT_LE(inside.error(), 0.5);
    EXPECT_EQ(outside.judge, 0);
    EXPECT_EQ(outside.fixed, 0);
}

TEST(Stability, HdrIntensitySixteen) {
    Scene s(0, 0.05, 0.01, &table_32, 32);
    s.add(directional(0.5, 0.2, 1, 16));
    double worst = 0;
    for (double x = -2; x <= 2; x += 0.05) worst = std::fmax(worst, s.shade(origin, up, at(x, 0.3, 3)).error());
    record("Ip = 16, dim material, across the highlight", s.shade(origin, up, at(0, 0.3, 3)), "within 1 LSB");
    EXPECT_LE(worst, 1.0);
}
