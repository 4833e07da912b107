// The whole illumination model against the double-precision judge, over 10^6 seeded random cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "glint/illumination.hpp"
#include "glint/raster.hpp"
#include "glint_sim/accuracy.hpp"
#include "glint_sim/quantize.hpp"
#include "support/report.hpp"

using namespace glint;

TEST(Illumination, MillionRandomCasesWithinHalfLsbBeforeRounding) {
    sim::ModelOptions o;  // 10^6 cases, every light type, 1-8 lights, n <= 1024, Ip <= 1.5
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Illumination model (q2_30 directions) vs the double judge, " + std::to_string(o.cases) +
                                     " cases, every light type, 1-8 lights, n <= 1024, Ip <= 1.5:\n" + s.summary());
    EXPECT_EQ(s.samples, 3 * o.cases);
    EXPECT_LE(s.max_lsb, 0.5);
}

// Phong shading's per-pixel model under directional lights (render.hpp): the same bound as illuminate().
TEST(Illumination, DirectionalPhongForPhongShading) {
    sim::ModelOptions o;
    o.cases = 300000;
    o.seed = 7;
    o.directional_phong = true;
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Phong shading's model under directional lights (detail::DirectionalPhong) vs the double judge, " +
                                     std::to_string(o.cases) + " cases, 1-8 lights, n <= 1024, Ip <= 1.5:\n" + s.summary());
    EXPECT_EQ(s.samples, 3 * o.cases);
    EXPECT_LE(s.max_lsb, 0.5);
}

TEST(Illumination, HdrIntensitiesUpTo16) {
    sim::ModelOptions o;
    o.cases = 200000;
    o.seed = 16;
    o.max_intensity = 16;
    const sim::ErrorStats s = sim::compare_model(o);
    test::report("illumination", "Illumination model (q2_30), HDR Ip <= 16, " + std::to_string(o.cases) + " cases:\n" + s.summary());
    // Roundings of the u1_15 factors are multiplied by Ip: the 0.5 LSB target is for Ip <= 1.5; this is the
    // bound measured for Ip <= 16.
    EXPECT_LE(s.max_lsb, 1.0);
}

// The 32-bit-products variant: no accuracy target of its own. Its direction error (~2^-15) is amplified by n
// near a highlight and flips the N·L > 0 gate at grazing light; the figures are printed and a bound on the
// bulk of the distribution is kept so that a regression shows.
TEST(Illumination, FastDirectionsQ2_14) {
    for (double n : {32.0, 1024.0}) {
        sim::ModelOptions o;
        o.cases = 200000;
        o.fast_directions = true;
        o.spots = false;
        o.max_n = n;
        const sim::ErrorStats s = sim::compare_model(o);
        test::report("illumination", "Illumination model, q2_14 directions (32-bit products only), directional and point "
                                     "lights, n <= " + std::to_string(static_cast<int>(n)) + ":\n" + s.summary());
        std::uint64_t within_1 = 0;
        for (std::size_t i = 0; i < 11; ++i) within_1 += s.histogram[i];
        const double share = static_cast<double>(within_1) / static_cast<double>(s.samples);
        std::printf("share within 1 LSB: %.5f\n", share);
        EXPECT_GE(share, n <= 32 ? 0.999 : 0.95);  // measured: 0.9996 and 0.957
    }
}

// detail::DirectionalPhong reads only the directions of n and p: scaling either by a power of two (exactly,
// in its raw integers) leaves every colour bit for bit, across the lengths where it scales up, where it halves
// (a normal of length 2 or more, a position past 2^31 in length) and where nothing is scaled. The position at
// the eye has no view: the colour of the same material without its highlight. A normal below 2^-16 in length
// has no direction: the ambient term alone. Leaving out the view's root below the table's window changes nothing.
TEST(Illumination, DirectionalPhongDependsOnlyOnDirections) {
    std::mt19937 rng(5);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const PowerTable<> tables[] = {sim::power_table_at_run_time(32), sim::power_table_at_run_time(1000)};
    auto dir = [&](double len_lo, double len_hi, std::int32_t (&out)[3]) {
        double x, y, z, r;
        do {
            x = uni(-1, 1), y = uni(-1, 1), z = uni(-1, 1);
            r = std::sqrt(x * x + y * y + z * z);
        } while (r < 0.2 || r > 1);
        const double len = uni(len_lo, len_hi) / r;
        out[0] = static_cast<std::int32_t>(std::lround(x * len)), out[1] = static_cast<std::int32_t>(std::lround(y * len));
        out[2] = static_cast<std::int32_t>(std::lround(z * len));
    };
    int lit = 0;
    for (int i = 0; i < 100000; ++i) {
        LightSet<3> ls{};
        ls.count = static_cast<std::uint8_t>(1 + i % 3);
        ls.ambient = {u5_11::from_raw(300), u5_11::from_raw(200), u5_11::from_raw(100)};
        for (int k = 0; k < ls.count; ++k) {
            std::int32_t l[3];
            dir(1, 1, l);  // a unit direction, q2_30 after the scaling below
            Light& L = ls.light[static_cast<unsigned>(k)];
            const double r = std::sqrt(double(l[0]) * l[0] + double(l[1]) * l[1] + double(l[2]) * l[2]);
            L.direction = {q2_30::from_raw(static_cast<std::int32_t>(std::lround(l[0] / r * (1 << 30)))),
                           q2_30::from_raw(static_cast<std::int32_t>(std::lround(l[1] / r * (1 << 30)))),
                           q2_30::from_raw(static_cast<std::int32_t>(std::lround(l[2] / r * (1 << 30))))};
            L.intensity = {u5_11::from_raw(2048), u5_11::from_raw(1800), u5_11::from_raw(2500)};
        }
        Material m{};
        m.ka = {u1_15::from_raw(20000), u1_15::from_raw(25000), u1_15::from_raw(30000)};
        m.kd = {u1_15::from_raw(26000), u1_15::from_raw(16000), u1_15::from_raw(8000)};
        m.ks = {u1_15::from_raw(12000), u1_15::from_raw(12000), u1_15::from_raw(12000)};
        m.shininess = &tables[i % 2];
        const detail::DirectionalPhong<3> model(m, ls, true);
        // n of length 2^-15 to 1 (q2_30), scaled up to below 2^31 per component; p of length 2^4 to 2^29.
        std::int32_t n[3], p[3];
        dir(std::ldexp(1.0, 15), std::ldexp(1.0, 30), n);
        dir(std::ldexp(1.0, 4), std::ldexp(1.0, 29), p);
        auto fits = [](const std::int32_t (&v)[3], int k) {
            for (std::int32_t c : v)
                if (std::abs(std::int64_t{c} << k) >= (std::int64_t{1} << 31)) return false;
            return true;
        };
        auto scaled = [](const std::int32_t (&v)[3], int k, std::int32_t (&out)[3]) {
            for (int a = 0; a < 3; ++a) out[a] = static_cast<std::int32_t>(std::int64_t{v[a]} << k);
        };
        const Rgb<u1_15> want = model(n, p);
        lit += want.r.raw > 4000;
        // Its test for a highlight below the table's window (no view root taken there) changes nothing.
        detail::DirectionalPhong<3> every_root = model;
        every_root.below = 0;
        const Rgb<u1_15> rooted = every_root(n, p);
        ASSERT_EQ(rooted.r.raw, want.r.raw) << "case " << i;
        ASSERT_EQ(rooted.g.raw, want.g.raw) << "case " << i;
        ASSERT_EQ(rooted.b.raw, want.b.raw) << "case " << i;
        for (int kn = 0; fits(n, kn); kn += 3)
            for (int kp = 0; fits(p, kp); kp += 5) {
                std::int32_t n2[3], p2[3];
                scaled(n, kn, n2);
                scaled(p, kp, p2);
                const Rgb<u1_15> got = model(n2, p2);
                ASSERT_EQ(got.r.raw, want.r.raw) << "case " << i << ", n << " << kn << ", p << " << kp;
                ASSERT_EQ(got.g.raw, want.g.raw) << "case " << i;
                ASSERT_EQ(got.b.raw, want.b.raw) << "case " << i;
            }
        const std::int32_t eye[3] = {0, 0, 0};
        Material diffuse = m;
        diffuse.shininess = nullptr;
        const Rgb<u1_15> at_eye = model(n, eye), no_highlight = detail::DirectionalPhong<3>(diffuse, ls, true)(n, p);
        ASSERT_EQ(at_eye.r.raw, no_highlight.r.raw) << "case " << i;
        ASSERT_EQ(at_eye.b.raw, no_highlight.b.raw) << "case " << i;
        const std::int32_t tiny[3] = {n[0] >> 17, n[1] >> 17, n[2] >> 17};  // below 2^-16 in length
        const Rgb<u1_15> ambient = model(tiny, p);
        ASSERT_EQ(ambient.r.raw, (300u * 20000u + 1024u) >> 11) << "case " << i;  // Ia·ka, rounded once
    }
    EXPECT_GT(lit, 20000);  // the cases are lit, not just ambient
}

namespace {

// A random direction (uniform: rejection from the cube, away from the centre).
void random_unit(std::mt19937& rng, double (&u)[3]) {
    std::uniform_real_distribution<double> uni(-1, 1);
    double r;
    do {
        for (double& c : u) c = uni(rng);
        r = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    } while (r < 0.2 || r > 1);
    for (double& c : u) c /= r;
}

// The runs' tests' scene: one directional light toward l, a coloured material with the shininess table t.
struct OneLight {
    LightSet<1> lights{};
    Material material{};
};
OneLight one_light(const double (&l)[3], const PowerTable<>& t) {
    OneLight o;
    o.lights.count = 1;
    o.lights.ambient = {u5_11::from_raw(300), u5_11::from_raw(200), u5_11::from_raw(100)};
    auto q = [](double x) { return q2_30::from_raw(static_cast<std::int32_t>(std::lround(x * (1 << 30)))); };
    o.lights.light[0].direction = {q(l[0]), q(l[1]), q(l[2])};
    o.lights.light[0].intensity = {u5_11::from_raw(2048), u5_11::from_raw(1800), u5_11::from_raw(2500)};
    o.material.ka = {u1_15::from_raw(6000), u1_15::from_raw(5000), u1_15::from_raw(3000)};
    o.material.kd = {u1_15::from_raw(26000), u1_15::from_raw(16000), u1_15::from_raw(8000)};
    o.material.ks = {u1_15::from_raw(16000), u1_15::from_raw(16000), u1_15::from_raw(16000)};
    o.material.shininess = &t;
    return o;
}

// A triangle for the highlight tests: corner normals spread up to 0.3 about a direction near the highlight
// half the time, unit or, a quarter of the time, of lengths 0.5 to 1; positions spread up to 0.15 of the depth
// about a point 0.3 to 2 units away, times `scale`. l: toward the light.
struct Triangle {
    std::int32_t n[3][3], p[3][3];
};
Triangle random_triangle(std::mt19937& rng, int t, const double (&l)[3], double scale) {
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto normalise = [](double (&u)[3], double len) {
        const double r = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (double& c : u) c *= len / r;
    };
    double pc[3], nc[3];
    random_unit(rng, pc);
    normalise(pc, uni(0.3, 2));
    pc[2] = -std::abs(pc[2]);
    if (t % 2 == 0) {
        for (int k = 0; k < 3; ++k) nc[k] = l[k] - pc[k] / std::sqrt(pc[0] * pc[0] + pc[1] * pc[1] + pc[2] * pc[2]) + uni(-0.5, 0.5);
        normalise(nc, 1);
    } else {
        random_unit(rng, nc);
    }
    const double n_spread = uni(0, 0.3), p_spread = uni(0, 0.15);
    Triangle tri;
    for (int k = 0; k < 3; ++k) {
        double nk[3], pk[3];
        for (int j = 0; j < 3; ++j) {
            nk[j] = nc[j] + uni(-n_spread, n_spread);
            pk[j] = pc[j] + uni(-p_spread, p_spread) * std::abs(pc[2]);
        }
        normalise(nk, t % 4 == 3 ? uni(0.5, 1) : 1);
        for (int j = 0; j < 3; ++j) {
            tri.n[k][j] = static_cast<std::int32_t>(std::lround(nk[j] * (1 << 30)));
            tri.p[k][j] = static_cast<std::int32_t>(std::lround(pk[j] * scale));
        }
    }
    return tri;
}

// R·V (double) for the normal n and the position p (raw, any scale), l toward the light; false where n·L <= 0.
bool reflection(const double (&n_raw)[3], const double (&p_raw)[3], const double (&l)[3], double& rv) {
    double nd[3], vd[3];
    const double rn = std::sqrt(n_raw[0] * n_raw[0] + n_raw[1] * n_raw[1] + n_raw[2] * n_raw[2]),
                 rp = std::sqrt(p_raw[0] * p_raw[0] + p_raw[1] * p_raw[1] + p_raw[2] * p_raw[2]);
    for (int j = 0; j < 3; ++j) {
        nd[j] = n_raw[j] / rn;
        vd[j] = -p_raw[j] / rp;
    }
    const double ndl = nd[0] * l[0] + nd[1] * l[1] + nd[2] * l[2], ndv = nd[0] * vd[0] + nd[1] * vd[1] + nd[2] * vd[2];
    rv = 2 * ndl * ndv - (l[0] * vd[0] + l[1] * vd[1] + l[2] * vd[2]);
    return ndl > 0;
}

}  // namespace

namespace {

// What check_runs() measured.
struct RunCheck {
    int worst[3] = {}, pixels = 0, highlights = 0, exact = 0, diffuse = 0, near_unit = 0, close = 0;
    double worst_ndl = 0, worst_coarse = 0, worst_refined = 0, worst_series = 0, worst_close = 0;
    std::uint32_t most_coarse = 0;  // coarse N·L is not clamped to 1 (2^27)
};

// One light: DirectionalPhong's runs (the dot products as polynomials in the pixel's index, exact at the
// run's first pixel) against the model at each pixel from that pixel's vectors, for the exponents n[k] by
// turns, each pixel's colour within bound[k] units of u1_15. Short runs (16 pixels): normals turning by up
// to 60 degrees and shortening to half (as between a triangle's corners), at positions read at 2^28 to 2^30
// per component (as the renderer reads them; 2^25: below the runs' range, the per-pixel model). Long runs
// (64, RunSteps::length): unit normals turning by up to some 25 degrees at positions read near 2^30, where
// the renderer takes them. Normals near the half-way vector half the time (highlights).
void check_runs(std::uint32_t seed, std::uint32_t length, const int (&exponents)[3], const int (&bound)[3], RunCheck& out) {
    using Model = detail::DirectionalPhong<1>;
    const bool long_runs = length == Model::long_run;
    std::mt19937 rng(seed);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const PowerTable<> tables[] = {sim::power_table_at_run_time(exponents[0]), sim::power_table_at_run_time(exponents[1]),
                                   sim::power_table_at_run_time(exponents[2])};
    auto unit = [&](double (&u)[3]) { random_unit(rng, u); };
    auto& [worst, pixels, highlights, exact, diffuse, near_unit, close, worst_ndl, worst_coarse, worst_refined, worst_series, worst_close, most_coarse] = out;
    for (int t = 0; t < 40000; ++t) {
        double l[3];
        unit(l);
        const OneLight scene = one_light(l, tables[t % 3]);
        const Material& m = scene.material;
        const Model model(m, scene.lights, true);
        ASSERT_TRUE(!long_runs || model.long_highlight) << "long runs at n = " << exponents[t % 3];
        // The run's ends: normals near the half-way vector half the time (highlights), positions anywhere.
        double n0[3], n1[3], p0[3], p1[3];
        unit(n0);
        if (t % 2 == 0) {
            for (int k = 0; k < 3; ++k) n0[k] = l[k] + (k == 2 ? 1 : 0) + uni(-0.3, 0.3);
            const double r = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
            for (double& c : n0) c /= r;
        }
        for (int k = 0; k < 3; ++k) n1[k] = n0[k] + (long_runs ? uni(-0.25, 0.25) : uni(-0.6, 0.6));
        const double r1 = std::sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]), len1 = long_runs ? 1 : uni(0.5, 1);
        for (double& c : n1) c *= len1 / r1;
        const double scale = std::ldexp(1.0, long_runs ? 30 : t % 7 == 0 ? 25 : 28 + t % 3) * 0.9;  // 2^25: the per-pixel model
        unit(p0);
        p0[2] = -std::abs(p0[2]) - 0.3;
        for (int k = 0; k < 3; ++k) p1[k] = p0[k] + uni(-0.05, 0.05);
        std::int32_t n[3], gn[3], p[3], gp[3];
        for (int k = 0; k < 3; ++k) {
            n[k] = static_cast<std::int32_t>(std::lround(n0[k] * (1 << 30)));
            gn[k] = static_cast<std::int32_t>(std::lround((n1[k] - n0[k]) * (1 << 30) / (length - 1)));
            p[k] = static_cast<std::int32_t>(std::lround(p0[k] / 1.5 * scale));
            gp[k] = static_cast<std::int32_t>(std::lround((p1[k] - p0[k]) / 1.5 * scale / (length - 1)));
        }
        Model::RunSteps st;
        model.run_steps(st, gn, gp);
        st.length = length;
        Model::Run run{};
        model.start_run(run, st, n, p);
        for (std::uint32_t i = 0; i < length; ++i) {
            std::int32_t ni[3], pi[3];
            for (int k = 0; k < 3; ++k) {
                ni[k] = n[k] + static_cast<std::int32_t>(i) * gn[k];
                pi[k] = p[k] + static_cast<std::int32_t>(i) * gp[k];
            }
            const Rgb<u1_15> want = model(ni, pi);
            Rgb<u1_15> got;
            if (!model.at(run, i, got)) {
                ++exact;
                continue;
            }
            ++pixels;
            highlights += want.b.raw > (m.ka[2].raw * 100u >> 11) + ((m.kd[2].raw * 2500u) >> 11) / 2 + 200;
            for (std::size_t c = 0; c < 3; ++c) {
                const int d = std::abs(int{got[c].raw} - int{want[c].raw});
                worst[t % 3] = std::max(worst[t % 3], d);
                ASSERT_LE(d, bound[t % 3]) << "run " << t << ", pixel " << i << ", channel " << c;
            }
            // N·L as the ramp reads it (run_ndl), from the run's |n|² and n·L at i.
            const std::uint32_t nn_i = run.nn[0] + i * (run.nn[1] + i * st.nn2);
            const auto a_i = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.a) + i * static_cast<std::uint32_t>(st.a1));
            if (a_i > 0) {
                ++diffuse;
                int h = 0;
                std::uint32_t rn = 0;
                const std::uint32_t ndl = detail::DirectionalPhong<1>::run_ndl(nn_i, a_i, h, rn);
                const double nn = double(ni[0]) * ni[0] + double(ni[1]) * ni[1] + double(ni[2]) * ni[2];
                const double cos_nl = std::max(0.0, (ni[0] * l[0] + ni[1] * l[1] + ni[2] * l[2]) / std::sqrt(nn));
                worst_ndl = std::max(worst_ndl, std::fabs(ndl / double(1 << 27) - cos_nl));
                // The walk's: coarse where the pixel is read from the ramp, refined where it is tested.
                int hc = 0;
                std::uint32_t rc = 0;
                const std::uint32_t coarse = detail::DirectionalPhong<1>::run_ndl<true>(nn_i, a_i, hc, rc);
                worst_coarse = std::max(worst_coarse, std::fabs(coarse / double(1 << 27) - cos_nl));
                most_coarse = std::max(most_coarse, coarse);
                const std::uint32_t fine = detail::DirectionalPhong<1>::refine_ndl(nn_i, a_i, hc, rc);
                worst_refined = std::max(worst_refined, std::fabs(fine / double(1 << 27) - cos_nl));
                // In a triangle near unit length (RunSteps::unit): the coarse root from the series.
                if (std::fabs(nn / std::ldexp(1.0, 60) - 1) <= 1.0 / 16) {
                    ++near_unit;
                    int hu = 0;
                    std::uint32_t ru = 0;
                    const std::uint32_t series = detail::DirectionalPhong<1>::run_ndl<true, true>(nn_i, a_i, hu, ru);
                    worst_series = std::max(worst_series, std::fabs(series / double(1 << 27) - cos_nl));
                    most_coarse = std::max(most_coarse, series);
                    const std::uint32_t fine_u = detail::DirectionalPhong<1>::refine_ndl(nn_i, a_i, hu, ru);
                    worst_refined = std::max(worst_refined, std::fabs(fine_u / double(1 << 27) - cos_nl));
                    // The series as ARMv6-M forms it (32-bit products), and as other cores do.
                    for (const std::uint32_t r : {detail::DirectionalPhong<1>::series_root<true>(nn_i), detail::DirectionalPhong<1>::series_root<false>(nn_i)})
                        worst_series = std::max(worst_series, std::fabs(detail::DirectionalPhong<1>::ndl_of(a_i, 0, r) / double(1 << 27) - cos_nl));
                    // Within 1/40 (RunSteps::close): the series to e², and N·L from it refined.
                    if (std::fabs(nn / std::ldexp(1.0, 60) - 1) <= 1.0 / 40) {
                        ++close;
                        int hc2 = 0;
                        std::uint32_t rc2 = 0;
                        const std::uint32_t series2 = Model::run_ndl29<true, false, true>(nn_i, a_i, hc2, rc2) >> 2;
                        worst_close = std::max(worst_close, std::fabs(series2 / double(1 << 27) - cos_nl));
                        most_coarse = std::max(most_coarse, series2);
                        const std::uint32_t fine_c = Model::refine_ndl(nn_i, a_i, hc2, rc2);
                        worst_refined = std::max(worst_refined, std::fabs(fine_c / double(1 << 27) - cos_nl));
                        for (const std::uint32_t r : {Model::series_root<true, true>(nn_i), Model::series_root<false, true>(nn_i)})
                            worst_close = std::max(worst_close, std::fabs(Model::ndl_of(a_i, 0, r) / double(1 << 27) - cos_nl));
                    }
                }
            }
        }
    }
}

void print_runs(const char* what, const RunCheck& r, const int (&exponents)[3]) {
    std::printf("Phong %s runs: %d pixels (%d with a highlight, %d lit, %d by the per-pixel model), worst %d / %d / %d units of u1_15 "
                "for n = %d / %d / %d; N·L within %.2e (coarse: %.2e, by the series at %d pixels near unit length: %.2e, to e² at %d "
                "within 1/40: %.2e, refined: %.2e)\n",
                what, r.pixels, r.highlights, r.diffuse, r.exact, r.worst[0], r.worst[1], r.worst[2], exponents[0], exponents[1], exponents[2],
                r.worst_ndl, r.worst_coarse, r.near_unit, r.worst_series, r.close, r.worst_close, r.worst_refined);
}

}  // namespace

// Short runs, n = 1, 32 and 1000: colours within 1, 5 and 12 units of u1_15 (at n = 1000 a tenth of an
// 8-bit level); diffuse pixels' N·L within 2^-20, and as the walk forms it: from the coarse root
// (run_ndl<true>, the pixels read from the ramp) within 2^-17, by the series where |n|² is within 1/16 of 1
// (series_root, in either form) within 2^-17 too, and so by the series to e² where |n|² is within 1/40
// (series_root<Narrow, true>), refined (the tested pixels) within 2^-20.
TEST(Illumination, DirectionalPhongRunsAgreeWithThePerPixelModel) {
    constexpr int exponents[3] = {1, 32, 1000};
    constexpr int bound[3] = {1, 5, 12};  // as measured: the polynomials' rounding, amplified by n near a highlight
    RunCheck r;
    check_runs(23, detail::DirectionalPhong<1>::short_run, exponents, bound, r);
    print_runs("short", r, exponents);
    EXPECT_GT(r.highlights, 20000);
    EXPECT_GT(r.diffuse, 100000);
    EXPECT_GT(r.near_unit, 20000);
    EXPECT_LE(r.worst_ndl, std::ldexp(1.0, -20));
    EXPECT_LE(r.worst_refined, std::ldexp(1.0, -20));
    EXPECT_LE(r.worst_coarse, std::ldexp(1.0, -17));  // a 128th of a ramp entry (RGB565: 2^-10 wide)
    EXPECT_LE(r.worst_series, std::ldexp(1.0, -17));
    EXPECT_GT(r.close, 10000);
    EXPECT_LE(r.worst_close, std::ldexp(1.0, -17));
    EXPECT_LT(r.most_coarse, (1u << 27) + (1u << 17) - (1u << 11));  // (N·L = 1 itself: the next test)
}

// Long runs (64 pixels), where the renderer takes them: the exponents the model allows them for
// (long_highlight: n = 56 not, n = 48 still) within 1, 9 and 11 units of u1_15 for n = 1, 32 and 48; N·L as for short runs, but
// within 2^-19 where it is formed fine (the i² term's rounding, 16 times a short run's).
TEST(Illumination, DirectionalPhongLongRunsAgreeWithThePerPixelModel) {
    using Model = detail::DirectionalPhong<1>;
    for (const int n : {1000, 56, 48}) {
        const PowerTable<> table = sim::power_table_at_run_time(n);
        const OneLight scene = one_light({0, 0, 1}, table);
        EXPECT_EQ(Model(scene.material, scene.lights, true).long_highlight, n == 48) << "n = " << n;
    }
    constexpr int exponents[3] = {1, 32, 48};
    constexpr int bound[3] = {1, 9, 11};  // as measured (n = 48: still below the short runs' 12 at n = 1000)
    RunCheck r;
    check_runs(29, Model::long_run, exponents, bound, r);
    print_runs("long", r, exponents);
    EXPECT_GT(r.highlights, 20000);
    EXPECT_GT(r.near_unit, 100000);
    EXPECT_LE(r.worst_ndl, std::ldexp(1.0, -19));
    EXPECT_LE(r.worst_refined, std::ldexp(1.0, -19));
    EXPECT_LE(r.worst_coarse, std::ldexp(1.0, -17));
    EXPECT_LE(r.worst_series, std::ldexp(1.0, -17));
    EXPECT_GT(r.close, 10000);
    EXPECT_LE(r.worst_close, std::ldexp(1.0, -17));
    EXPECT_LT(r.most_coarse, (1u << 27) + (1u << 17) - (1u << 11));
}

// Runs started from an anchor (DirectionalPhong::Anchor: rows() starts a chunk's runs so where the runs are
// long): a run dx columns and dy rows from the anchor (dy below 16, a chunk's rows; every pixel within m = |DX|
// + |DY| <= 63 of the anchor, as the walk checks), its coefficients by from_anchor(): at each pixel, |n|² and
// n·L (2^-30 units), |v|² (2^30 of v's unit squared), n·v and L·v (as the runs keep them) within 0.5 (1 + m +
// m²) units of the exact values (a long run's bound), and its colour within the long runs' bounds (1, 9 and 11
// units of u1_15 for n = 1, 32 and 48). Normals turning by up to some 25 degrees across 63 pixels along each
// axis, positions read near 2^30 (as for long runs). Prints the largest error as a fraction of its bound (m > 0).
TEST(Illumination, RunsFromAnAnchorKeepTheLongRunsBounds) {
    using Model = detail::DirectionalPhong<1>;
    constexpr int exponents[3] = {1, 32, 48}, bound[3] = {1, 9, 11};
    std::mt19937 rng(53);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const PowerTable<> tables[] = {sim::power_table_at_run_time(exponents[0]), sim::power_table_at_run_time(exponents[1]),
                                   sim::power_table_at_run_time(exponents[2])};
    double worst_share = 0;  // the largest |error| / 0.5 (1 + m + m²) over the five values
    int worst[3] = {}, pixels = 0, highlights = 0, far_pixels = 0;
    for (int t = 0; t < 20000; ++t) {
        double l[3];
        random_unit(rng, l);
        const OneLight scene = one_light(l, tables[t % 3]);
        const Model model(scene.material, scene.lights, true);
        ASSERT_TRUE(model.long_highlight);
        double n0[3], p0[3];
        random_unit(rng, n0);
        if (t % 2 == 0) {  // near the highlight
            for (int k = 0; k < 3; ++k) n0[k] = l[k] + (k == 2 ? 1 : 0) + uni(-0.3, 0.3);
            const double r = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
            for (double& c : n0) c /= r;
        }
        random_unit(rng, p0);
        p0[2] = -std::abs(p0[2]) - 0.3;
        const double scale = std::ldexp(1.0, 30) * 0.9;
        std::int32_t n[3], gn[3], gny[3], p[3], gp[3], gpy[3];
        for (int k = 0; k < 3; ++k) {
            n[k] = static_cast<std::int32_t>(std::lround(n0[k] * (1 << 30)));
            gn[k] = static_cast<std::int32_t>(std::lround(uni(-0.125, 0.125) * (1 << 30) / 63));
            gny[k] = static_cast<std::int32_t>(std::lround(uni(-0.125, 0.125) * (1 << 30) / 63));
            p[k] = static_cast<std::int32_t>(std::lround(p0[k] / 1.5 * scale));
            gp[k] = static_cast<std::int32_t>(std::lround(uni(-0.025, 0.025) / 1.5 * scale / 63));
            gpy[k] = static_cast<std::int32_t>(std::lround(uni(-0.025, 0.025) / 1.5 * scale / 63));
        }
        Model::RunSteps st;
        model.run_steps(st, gn, gp);
        st.length = Model::long_run;
        model.row_steps(st, gny, gpy);
        ASSERT_TRUE(st.rows);
        // The anchor at (0, 0); the run from (dx, dy), its len pixels within m <= 63.
        Model::Anchor an{};
        model.start_anchor(an, st, n, p, 0, 0);
        const int dy = static_cast<int>(rng() % 16), len = 1 + static_cast<int>(rng() % static_cast<unsigned>(64 - dy));
        const int room = 63 - dy, dx = -room + static_cast<int>(rng() % static_cast<unsigned>(2 * room - (len - 1) + 1));
        Model::Run run{};
        Model::from_anchor<true>(run, an, st, dx, dy);
        for (int i = 0; i < len; ++i) {
            const int x = dx + i, m = std::abs(x) + dy;
            ASSERT_LE(m, 63);
            std::int32_t ni[3], pi[3], vi[3];
            for (int k = 0; k < 3; ++k) {
                ni[k] = n[k] + x * gn[k] + dy * gny[k];
                pi[k] = p[k] + x * gp[k] + dy * gpy[k];
                vi[k] = -pi[k];
            }
            // (In doubles: the products' sum within 2^9 of its raw units, a 2^-21 of the values' units.)
            auto dot = [](const std::int32_t (&a)[3], const std::int32_t (&b)[3]) {
                double s = 0;
                for (int k = 0; k < 3; ++k) s += double(a[k]) * b[k];
                return s;
            };
            const auto u = static_cast<std::uint32_t>(i);
            // The walk's values at i (the runs' Horner forms), each against the exact value in its units.
            const struct {
                std::uint32_t walk;
                double exact;
                int shift;
            } values[] = {
                {run.nn[0] + u * (run.nn[1] + u * st.nn2), dot(ni, ni), 30},
                {static_cast<std::uint32_t>(run.a) + u * static_cast<std::uint32_t>(st.a1), dot(ni, model.term[0].l), 30},
                {run.vv[0] + u * (run.vv[1] + u * st.vv2), dot(vi, vi), 30},
                {static_cast<std::uint32_t>(run.nv[0]) + u * (static_cast<std::uint32_t>(run.nv[1]) + u * static_cast<std::uint32_t>(st.nv2)), dot(ni, vi), 31},
                {static_cast<std::uint32_t>(run.lv) + u * static_cast<std::uint32_t>(st.lv1), dot(model.term[0].l, vi), 31},
            };
            const double allowed = 0.5 * (1 + m + double(m) * m);
            for (const auto& v : values) {
                const double exact = std::ldexp(v.exact, -v.shift);
                // (The walk's value modulo 2^32, against the exact one: the difference as a signed 32-bit number.)
                const std::int64_t near = std::llround(exact);
                const double e = std::fabs(static_cast<std::int32_t>(v.walk - static_cast<std::uint32_t>(near)) + (static_cast<double>(near) - exact));
                if (m > 0) worst_share = std::max(worst_share, e / allowed);
                ASSERT_LE(e, allowed) << "run " << t << ", pixel " << i << " (m = " << m << ")";
            }
            far_pixels += m >= 48;
            const Rgb<u1_15> want = model(ni, pi);
            Rgb<u1_15> got;
            if (!model.at(run, static_cast<std::uint32_t>(i), got)) continue;
            ++pixels;
            highlights += want.b.raw > (scene.material.ka[2].raw * 100u >> 11) + ((scene.material.kd[2].raw * 2500u) >> 11) / 2 + 200;
            for (std::size_t c = 0; c < 3; ++c) {
                const int d = std::abs(int{got[c].raw} - int{want[c].raw});
                worst[t % 3] = std::max(worst[t % 3], d);
                ASSERT_LE(d, bound[t % 3]) << "run " << t << ", pixel " << i << ", channel " << c;
            }
        }
    }
    std::printf("runs from an anchor: %d pixels (%d with a highlight, %d at m >= 48), worst %d / %d / %d units of u1_15 for n = %d / %d / %d; "
                "the values' largest error %.3f of 0.5 (1 + m + m²)\n",
                pixels, highlights, far_pixels, worst[0], worst[1], worst[2], exponents[0], exponents[1], exponents[2], worst_share);
    EXPECT_GT(pixels, 300000);
    EXPECT_GT(highlights, 20000);
    EXPECT_GT(far_pixels, 20000);
    EXPECT_LE(worst_share, 1.0);
}

// Coarse N·L (run_ndl<true>, the ramp's pixels; not clamped to 1) where the normal points at the light, n·L
// = |n| up to the runs' rounding: over |n|² across the runs' range and, near unit length, by the series in
// both forms, below 1 + 2^-10 - 2^-16, which a ramp entry of 2^-10 or wider (PhongSpans::entry) rounds to
// the last entry at most. Prints the largest excess over 1.
TEST(Illumination, CoarseNdlStaysWithinTheLastRampEntry) {
    using Model = detail::DirectionalPhong<1>;
    std::mt19937 rng(47);
    std::int64_t most = 0;
    auto check = [&](std::uint32_t ndl) {
        most = std::max(most, std::int64_t{ndl} - (1 << 27));
        ASSERT_LT(ndl, (1u << 27) + (1u << 17) - (1u << 11));
    };
    for (int t = 0; t < 200000; ++t) {
        const bool unit = t % 2 == 0;
        const double x = unit ? 1 + std::uniform_real_distribution<double>(-1.0 / 16, 1.0 / 16)(rng)
                              : std::ldexp(1.0, -8) * std::pow(2.0, std::uniform_real_distribution<double>(0, 9)(rng));
        const auto nn = static_cast<std::uint32_t>(std::min(x * std::ldexp(1.0, 30), std::ldexp(1.0, 31) - 1));
        // n·L = |n| (2^-30 units), give or take the runs' rounding of a few hundred units.
        const auto a = static_cast<std::int32_t>(std::lround(std::sqrt(double(nn) * std::ldexp(1.0, 30)))) + static_cast<std::int32_t>(rng() % 512);
        int h = 0;
        std::uint32_t rn = 0;
        check(Model::run_ndl<true>(nn, a, h, rn));
        if (unit) {
            check(Model::run_ndl<true, true>(nn, a, h, rn));
            check(Model::ndl_of<false>(a, 0, Model::series_root<true>(nn)));
            if (std::fabs(x - 1) <= 1.0 / 40) {  // RunSteps::close: the series to e²
                check(Model::run_ndl29<true, false, true>(nn, a, h, rn) >> 2);
                check(Model::ndl_of<false>(a, 0, Model::series_root<true, true>(nn)));
                check(Model::ndl_of<false>(a, 0, Model::series_root<false, true>(nn)));
            }
        }
    }
    std::printf("coarse N·L at most 1 + %lld units of 2^-27 (an entry past the last would begin at 1 + %d)\n", static_cast<long long>(most),
                (1 << 17) - (1 << 11));
}

// DirectionalPhong::lit: in a triangle it passes, every pixel's n·L as the runs form it (the planes' values at
// the run's first pixel, start_run, then a1 per pixel) is positive, so the walk may skip the test. Random
// screen triangles up to 300 pixels across whose corner normals have n·L from just above the 2^-14 margin
// (one, two or all three corners) up to 1, walked over every pixel centre inside; and corners
// just below the margin must be refused; each triangle walked in runs of 16 and of 64 (long runs, whose n·L
// steps round 64 times). Prints the least n·L met, in units of 2^-30.
TEST(Illumination, LitTrianglesHaveEveryPixelLit) {
    std::mt19937 rng(47);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    double l[3];
    random_unit(rng, l);
    const PowerTable<> table = sim::power_table_at_run_time(32);
    const OneLight scene = one_light(l, table);
    const detail::DirectionalPhong<1> model(scene.material, scene.lights, true);
    using Planes = detail::AttributePlanes<6>;
    int passed = 0, refused = 0;
    long pixels = 0;
    std::int64_t least = std::int64_t{1} << 40;
    for (int t = 0; t < 3000; ++t) {
        // Corner normals: unit, with n·L = target (the part along L, and a random one across it).
        std::int32_t n[3][3];
        const bool below = t % 5 == 0;  // a corner just below the margin: refused
        for (int k = 0; k < 3; ++k) {
            const bool tight = below ? k == 0 : k <= t % 3;
            const double target = tight ? std::ldexp(below ? 0.999 : 1 + uni(0, 0.01), -14) : uni(0.001, 1);
            double u[3];
            random_unit(rng, u);
            const double ul = u[0] * l[0] + u[1] * l[1] + u[2] * l[2];
            double w[3], ww = 0;
            for (int a = 0; a < 3; ++a) ww += (w[a] = u[a] - ul * l[a]) * (u[a] - ul * l[a]);
            const double across = std::sqrt(1 - target * target) / std::sqrt(ww);
            for (int a = 0; a < 3; ++a) n[k][a] = static_cast<std::int32_t>(std::lround((target * l[a] + across * w[a]) * (1 << 30)));
        }
        if (!model.lit(n)) {
            ++refused;
            continue;
        }
        ASSERT_FALSE(below) << "triangle " << t << ": a corner below the margin passed";
        ++passed;
        ScreenVertex sv[3];
        for (auto& v : sv) v = {static_cast<std::int32_t>(uni(0, 300 * 16)), static_cast<std::int32_t>(uni(0, 300 * 16)), 0};
        const detail::TriangleBox box = detail::measure(sv);
        if (box.area_signed == 0 || !box.narrow) continue;
        std::int32_t values[6][3] = {};
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) values[a][k] = n[k][a];
        const Planes planes(sv, box, values, {Planes::frac, Planes::frac, Planes::frac, 0, 0, 0}, 3);
        typename detail::DirectionalPhong<1>::RunSteps st;
        const std::int32_t gn[3] = {planes.step[0], planes.step[1], planes.step[2]}, gq[3] = {};
        model.run_steps(st, gn, gq, false);
        // Every pixel centre inside (by the edge functions, in double), in runs along each row's span.
        auto edge = [&](int j, int k, double x, double y) {
            return (sv[k].x - sv[j].x) * (y - sv[j].y) - (sv[k].y - sv[j].y) * (x - sv[j].x);
        };
        const double sign = box.area_signed > 0 ? 1 : -1;
        for (int y = box.miny >> 4; y <= box.maxy >> 4; ++y) {
            int c0 = -1, c1 = -1;
            for (int x = box.minx >> 4; x <= box.maxx >> 4; ++x) {
                const double px = x * 16 + 8, py = y * 16 + 8;
                if (sign * edge(0, 1, px, py) >= 0 && sign * edge(1, 2, px, py) >= 0 && sign * edge(2, 0, px, py) >= 0) {
                    if (c0 < 0) c0 = x;
                    c1 = x + 1;
                }
            }
            for (const std::uint32_t length : {detail::DirectionalPhong<1>::short_run, detail::DirectionalPhong<1>::long_run}) {
                const auto step = static_cast<int>(length);
                for (int c = c0; c >= 0 && c < c1; c += step) {
                    std::int32_t nc[3];
                    planes.near<0>(c, y, nc);
                    typename detail::DirectionalPhong<1>::Run run{};
                    model.start_run(run, st, nc, {0, 0, 0});
                    for (std::uint32_t i = 0; i < length && c + static_cast<int>(i) < c1; ++i, ++pixels) {
                        const auto a = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.a) + i * static_cast<std::uint32_t>(st.a1));
                        least = std::min<std::int64_t>(least, a);
                        ASSERT_GT(a, 0) << "triangle " << t << ", pixel (" << c + static_cast<int>(i) << ", " << y << "), runs of " << length;
                    }
                }
            }
        }
    }
    std::printf("lit(): %d triangles passed (%ld pixels, least n·L %lld units of 2^-30, the margin 65536), %d refused\n", passed, pixels,
                static_cast<long long>(least), refused);
    EXPECT_GT(passed, 1000);
    EXPECT_GT(refused, 500);
    EXPECT_GT(pixels, 1000000);
}

// DirectionalPhong::near_unit: a triangle it passes keeps every pixel's |n|² within 1/16 of 1, the range of
// run_ndl's series, and one whose `series` it sets within 1/40 (the series to e²). Over random corner
// normals (unit normals turned by up to 30 degrees, lengths 0.9 to 1.1, as q2_30), at random convex
// combinations: |x|² (double) within [15/16, 17/16], and [39/40, 41/40] with `series`. Prints how many
// triangles pass each (some must, and some must not), and how close to 1/40 the passed ones come.
TEST(Illumination, NearUnitTrianglesKeepTheSeriesInRange) {
    std::mt19937 rng(43);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    int passed = 0, rejected = 0, close = 0;
    double least = 2, most = 0, close_least = 2, close_most = 0;
    for (int t = 0; t < 20000; ++t) {
        double c[3];
        random_unit(rng, c);
        const double spread = uni(0, 0.5), stretch = t % 2 == 0 ? uni(0, 0.1) : uni(0, 0.02);
        std::int32_t n[3][3];
        double d[3][3];
        for (int k = 0; k < 3; ++k) {
            double v[3];
            for (int a = 0; a < 3; ++a) v[a] = c[a] + uni(-spread, spread);
            const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), want = 1 + uni(-stretch, stretch);
            for (int a = 0; a < 3; ++a) {
                n[k][a] = static_cast<std::int32_t>(std::lround(v[a] / len * want * (1 << 30)));
                d[k][a] = n[k][a] / double(1 << 30);
            }
        }
        bool series = true;
        if (!detail::DirectionalPhong<1>::near_unit(n, series)) {
            ++rejected;
            EXPECT_FALSE(series);
            continue;
        }
        ++passed;
        close += series ? 1 : 0;
        for (int s = 0; s < 50; ++s) {
            double w[3] = {uni(0, 1), uni(0, 1), uni(0, 1)};
            if (s < 3) {  // the corners themselves
                w[0] = w[1] = w[2] = 0;
                w[s] = 1;
            } else if (s == 3) {  // an edge's middle
                w[0] = w[1] = 1;
                w[2] = 0;
            }
            const double sum = w[0] + w[1] + w[2];
            double x[3] = {};
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) x[a] += w[k] / sum * d[k][a];
            const double xx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
            least = std::min(least, xx);
            most = std::max(most, xx);
            ASSERT_GE(xx, 15.0 / 16) << "triangle " << t;
            ASSERT_LE(xx, 17.0 / 16) << "triangle " << t;
            if (series) {
                close_least = std::min(close_least, xx);
                close_most = std::max(close_most, xx);
                ASSERT_GE(xx, 39.0 / 40) << "triangle " << t;
                ASSERT_LE(xx, 41.0 / 40) << "triangle " << t;
            }
        }
    }
    std::printf("near_unit: %d of %d triangles passed, their |n|² from %.4f to %.4f; %d within 1/40 (series), from %.4f to %.4f\n", passed,
                passed + rejected, least, most, close, close_least, close_most);
    EXPECT_GT(passed, 2000);
    EXPECT_GT(rejected, 2000);
    EXPECT_GT(close, 1000);
    EXPECT_GT(passed - close, 1000);
}

// DirectionalPhong::highlight_free: a triangle it passes shows no highlight anywhere. Over random triangles
// (random_triangle), at random convex combinations of the corners:
// R·V (double) below the table's window, and the model's colour equal to the model's without its specular
// term, which is what the renderer draws for such a triangle. Also prints how many triangles it passes.
TEST(Illumination, HighlightFreeTrianglesShowNoHighlight) {
    std::mt19937 rng(41);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const PowerTable<> tables[] = {sim::power_table_at_run_time(1), sim::power_table_at_run_time(32), sim::power_table_at_run_time(1000)};
    int passed[3] = {}, tried[3] = {}, rejected_with_highlight = 0, samples = 0;
    double closest = -2;  // the largest R·V - r0 seen in a passed triangle
    for (int t = 0; t < 30000; ++t) {
        double l[3];
        random_unit(rng, l);
        const PowerTable<>& table = tables[t % 3];
        const OneLight scene = one_light(l, table);
        const detail::DirectionalPhong<1> model(scene.material, scene.lights, true), diffuse(scene.material, scene.lights, false);
        const double r0 = (std::ldexp(1.0, 30) - std::ldexp(double(table.tk_end), table.shift)) / std::ldexp(1.0, 30);
        const Triangle tri = random_triangle(rng, t, l, std::ldexp(1.0, 16 + t % 5));
        const auto& n = tri.n;
        const auto& p = tri.p;
        const bool free = model.highlight_free(n, p);
        ++tried[t % 3];
        passed[t % 3] += free;
        bool highlight = false;
        for (int s = 0; s < 60; ++s) {
            double w[3];
            if (s < 3) {
                w[0] = w[1] = w[2] = 0;
                w[s] = 1;
            } else {
                w[0] = uni(0, 1), w[1] = uni(0, 1 - w[0]), w[2] = 1 - w[0] - w[1];
            }
            std::int32_t ni[3], pi[3];
            double nd[3], pd[3];
            for (int j = 0; j < 3; ++j) {
                nd[j] = w[0] * n[0][j] + w[1] * n[1][j] + w[2] * n[2][j];
                pd[j] = w[0] * p[0][j] + w[1] * p[1][j] + w[2] * p[2][j];
                ni[j] = static_cast<std::int32_t>(std::lround(nd[j]));
                pi[j] = static_cast<std::int32_t>(std::lround(pd[j]));
            }
            double rv = 0;
            highlight = (reflection(nd, pd, l, rv) && rv >= r0) || highlight;
            if (!free) continue;
            ++samples;
            closest = std::max(closest, rv - r0);
            ASSERT_LT(rv, r0) << "triangle " << t << ", sample " << s;
            const Rgb<u1_15> with = model(ni, pi), without = diffuse(ni, pi);
            for (std::size_t c = 0; c < 3; ++c) ASSERT_EQ(with[c].raw, without[c].raw) << "triangle " << t << ", sample " << s << ", channel " << c;
        }
        rejected_with_highlight += !free && highlight;
    }
    std::printf("highlight_free: passed %d / %d / %d of %d / %d / %d triangles for n = 1 / 32 / 1000 (%d samples); %d rejected "
                "with a highlight seen; closest passed R·V - r0 = %.4f\n",
                passed[0], passed[1], passed[2], tried[0], tried[1], tried[2], samples, rejected_with_highlight, closest);
    // Not vacuous: it passes most of these triangles that show no highlight (the Bernstein bound is nearly
    // exact: some pass within its margin of 3·2^-10 of the window, 0.0029), under n = 1 too (whose window
    // reaches R·V = 2^-15: the bound's threshold is negative there), and it rejects the ones with a highlight.
    EXPECT_GT(passed[0], tried[0] / 5);
    EXPECT_GT(passed[1], tried[1] * 2 / 5);
    EXPECT_GT(passed[2], tried[2] * 4 / 5);
    EXPECT_GT(closest, -0.004);
    EXPECT_GT(rejected_with_highlight, 10000);
}

// DirectionalPhong::run_skip: the pixels a run skips after a highlight test (growth()'s bound on how fast R·V
// grows) show no highlight. Over runs of 16 pixels between random convex combinations of random triangles'
// corners (random_triangle, the positions read as the renderer reads them), or of 64 where the renderer
// would take them (RunSteps::length: half the triangles near unit length and far enough), walked as
// PhongSpans::runs walks them: every skipped lit pixel's R·V (double) below the table's window, and the
// model's colour there equal to the model's without its specular term. Prints how many pixels were skipped.
TEST(Illumination, RunsSkipOnlyPixelsWithoutAHighlight) {
    using Model = detail::DirectionalPhong<1>;
    std::mt19937 rng(43);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const PowerTable<> tables[] = {sim::power_table_at_run_time(1), sim::power_table_at_run_time(32), sim::power_table_at_run_time(1000)};
    int tests = 0, skipped = 0, lit = 0, bounded = 0, long_runs = 0, longest_skip = 0;
    double closest = -2;  // the largest R·V - r0 at a skipped pixel
    for (int t = 0; t < 20000; ++t) {
        double l[3];
        random_unit(rng, l);
        const PowerTable<>& table = tables[t % 3];
        const OneLight scene = one_light(l, table);
        const Model model(scene.material, scene.lights, true), diffuse(scene.material, scene.lights, false);
        const double r0 = (std::ldexp(1.0, 30) - std::ldexp(double(table.tk_end), table.shift)) / std::ldexp(1.0, 30);
        Triangle tri = random_triangle(rng, t, l, std::ldexp(1.0, 20));
        std::int32_t p_max = 1;  // the positions read as render() reads them: the largest in [2^29, 2^30)
        for (auto& pk : tri.p)
            for (std::int32_t x : pk) p_max = std::max(p_max, std::abs(x));
        for (auto& pk : tri.p)
            for (std::int32_t& x : pk) x *= 1 << (30 - detail::bit_length(static_cast<std::uint32_t>(p_max)));
        // The run: from one convex combination of the corners to another, 15 (or 63) pixels on.
        std::int32_t ends[2][2][3];  // [end][normal, position][axis]
        for (auto& e : ends) {
            double w[3];
            w[0] = uni(0, 1), w[1] = uni(0, 1 - w[0]), w[2] = 1 - w[0] - w[1];
            for (int j = 0; j < 3; ++j) {
                e[0][j] = static_cast<std::int32_t>(std::lround(w[0] * tri.n[0][j] + w[1] * tri.n[1][j] + w[2] * tri.n[2][j]));
                e[1][j] = static_cast<std::int32_t>(std::lround(w[0] * tri.p[0][j] + w[1] * tri.p[1][j] + w[2] * tri.p[2][j]));
            }
        }
        const bool long_run = t % 2 == 1 && Model::near_unit(tri.n) && model.long_highlight;
        const auto steps = static_cast<std::int32_t>(long_run ? Model::long_run - 1 : Model::short_run - 1);
        std::int32_t gn[3], gp[3];
        for (int j = 0; j < 3; ++j) {
            gn[j] = (ends[1][0][j] - ends[0][0][j]) / steps;
            gp[j] = (ends[1][1][j] - ends[0][1][j]) / steps;
        }
        Model::RunSteps st;
        model.run_steps(st, gn, gp);
        bool far = false;
        st.lip = model.growth(tri.n, tri.p, gn, gp, far);
        if (long_run && far) st.length = Model::long_run;  // (else the run's first 16 pixels)
        long_runs += st.length == Model::long_run;
        bounded += st.lip != 0;
        Model::Run run{};
        model.start_run(run, st, ends[0][0], ends[0][1]);
        std::uint32_t next = 0;
        for (std::uint32_t i = 0; i < st.length; ++i) {
            std::int32_t ni[3], pi[3];
            double nd[3], pd[3];
            for (int j = 0; j < 3; ++j) {
                ni[j] = ends[0][0][j] + static_cast<std::int32_t>(i) * gn[j];
                pi[j] = ends[0][1][j] + static_cast<std::int32_t>(i) * gp[j];
                nd[j] = ni[j];
                pd[j] = pi[j];
            }
            const std::uint32_t nn = run.nn[0] + i * (run.nn[1] + i * st.nn2);
            const auto a = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.a) + i * static_cast<std::uint32_t>(st.a1));
            if (nn < Model::least_nn || a <= 0) continue;
            ++lit;
            int h = 0;
            std::uint32_t rn = 0;
            const std::uint32_t ndl = Model::run_ndl(nn, a, h, rn);
            if (i >= next) {  // tested, as the walk tests it
                const std::uint32_t vv = run.vv[0] + i * (run.vv[1] + i * st.vv2);
                if (vv < (Model::least_nn << 2)) continue;
                const auto nv = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.nv[0]) +
                                                          i * (static_cast<std::uint32_t>(run.nv[1]) + i * static_cast<std::uint32_t>(st.nv2)));
                const auto lv = static_cast<std::int32_t>(static_cast<std::uint32_t>(run.lv) + i * static_cast<std::uint32_t>(st.lv1));
                std::int32_t sv = 0;
                ++tests;
                next = i + 1;
                if (!Model::may_show(model.below, ndl, h, rn, nv, vv, lv, sv)) {
                    const std::uint32_t k = model.run_skip(st, sv, vv);
                    ASSERT_LT(k, st.length) << "run " << t << ", pixel " << i;
                    longest_skip = std::max(longest_skip, static_cast<int>(k));
                    next += k;
                }
                continue;
            }
            ++skipped;
            double rv = 0;
            reflection(nd, pd, l, rv);
            closest = std::max(closest, rv - r0);
            ASSERT_LT(rv, r0) << "run " << t << ", pixel " << i;
            const Rgb<u1_15> with = model(ni, pi), without = diffuse(ni, pi);
            for (std::size_t c = 0; c < 3; ++c) ASSERT_EQ(with[c].raw, without[c].raw) << "run " << t << ", pixel " << i << ", channel " << c;
        }
    }
    std::printf("run_skip: %d of %d runs with a bound (%d of 64 pixels); %d lit pixels, %d tested, %d skipped, at most %d at once; "
                "closest skipped R·V - r0 = %.4f\n",
                bounded, 20000, long_runs, lit, tests, skipped, longest_skip, closest);
    EXPECT_GT(long_runs, 2000);
    EXPECT_GT(longest_skip, 15);  // past a short run's length
    // Not vacuous: a third of these runs' lit pixels (normals turning by up to 0.6 over 16 pixels) are skipped,
    // some within 0.01 of the window.
    EXPECT_GT(skipped, lit / 3);
    EXPECT_GT(closest, -0.01);
}

// DirectionalPhong's inverse root over its whole range (every 257th argument): within the 2^-22.3 its
// comment states, and below 2^31 (it is read as Q1.31 and halved into a signed word).
TEST(Illumination, DirectionalPhongRootWithinItsBound) {
    double worst = 0;
    for (std::uint64_t m = std::uint64_t{1} << 30; m < (std::uint64_t{1} << 32); m += 257) {
        const std::uint32_t y = detail::DirectionalPhong<1>::rsqrt31(static_cast<std::uint32_t>(m));
        ASSERT_LT(y, 1u << 31) << m;
        worst = std::max(worst, std::fabs(y / (2147483648.0 / std::sqrt(static_cast<double>(m) / 1073741824.0)) - 1));
    }
    std::printf("rsqrt31: max relative error %.3g (2^%.2f)\n", worst, std::log2(worst));
    EXPECT_LT(worst, std::exp2(-22.3));
}
