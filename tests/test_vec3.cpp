// Vectors: dot, normalize, reflect, half vector, direction and distance between points.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "glint/vec3.hpp"
#include "glint_sim/quantize.hpp"
#include "support/report.hpp"

using namespace glint;
using sim::real;

namespace {
double len(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }
}

static_assert(dot(unit_vector<q2_30>(0, 0, 1), unit_vector<q2_30>(0, 0, 1)) == q2_30::one());
static_assert(reflect(unit_vector<q2_30>(0, 0, 1), unit_vector<q2_30>(0, 0, 1)) == unit_vector<q2_30>(0, 0, 1),
              "R = N exactly when L = N");
static_assert(is_zero(normalize(Vec3<q2_30>{})), "the zero vector has no direction");

TEST(Vec3, DotIsWithinOneLsbAndNeverOverflows) {
    std::mt19937_64 rng(2);
    for (int i = 0; i < 100000; ++i) {
        Vec3<q2_30> a, b;
        for (auto* c : {&a.x, &a.y, &a.z, &b.x, &b.y, &b.z}) c->raw = static_cast<std::int32_t>(rng());
        const long double exact = (static_cast<long double>(a.x.raw) * b.x.raw + static_cast<long double>(a.y.raw) * b.y.raw +
                                   static_cast<long double>(a.z.raw) * b.z.raw) / 1073741824.0L;
        const long double want = std::fmin(std::fmax(exact, static_cast<long double>(INT32_MIN)), static_cast<long double>(INT32_MAX));
        ASSERT_LE(std::fabs(static_cast<long double>(dot(a, b).raw) - want), 1.0L);
    }
}

template <typename T>
void check_normalize(const char* name, double bound_lsb) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.9, 1.9);
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
        const double x = u(rng), y = u(rng), z = u(rng);
        const double scale = std::pow(2.0, -static_cast<int>(rng() % 12));  // short vectors too
        const Vec3<T> v = sim::quantize3<T>(x * scale, y * scale, z * scale);
        const double vx = real(v.x), vy = real(v.y), vz = real(v.z);
        const double l = len(vx, vy, vz);
        if (l == 0) continue;
        const Vec3<T> n = normalize(v);
        for (auto [got, want] : {std::pair{real(n.x), vx / l}, std::pair{real(n.y), vy / l}, std::pair{real(n.z), vz / l}})
            worst = std::fmax(worst, std::fabs(got - want) * std::ldexp(1.0, T::frac_bits));
    }
    test::report("vec3", std::string("normalize ") + name + ": max component error " + std::to_string(worst) + " LSB of the format");
    EXPECT_LE(worst, bound_lsb);
}

TEST(Vec3, NormalizeQ2_30) { check_normalize<q2_30>("q2_30", 4.0); }
TEST(Vec3, NormalizeQ2_14) { check_normalize<q2_14>("q2_14", 4.0); }

TEST(Vec3, DirectionAndDistanceBetweenPoints) {
    std::mt19937_64 rng(4);
    double worst_dir = 0, worst_len = 0;
    for (int i = 0; i < 200000; ++i) {
        const double range = std::pow(10.0, static_cast<double>(rng() % 9) - 3);  // 1e-3 .. 1e5 scene units
        std::uniform_real_distribution<double> u(-range, range);
        const auto a = sim::quantize3<q20_12>(u(rng), u(rng), u(rng));
        const auto b = sim::quantize3<q20_12>(u(rng), u(rng), u(rng));
        const double dx = real(b.x) - real(a.x), dy = real(b.y) - real(a.y), dz = real(b.z) - real(a.z);
        const double l = len(dx, dy, dz);
        const auto d = direction_between<q2_30>(a, b);
        if (l == 0) {
            EXPECT_TRUE(d.length.is_zero());
            continue;
        }
        worst_dir = std::fmax(worst_dir, std::fabs(real(d.direction.x) - dx / l) * 1073741824.0);
        const double got = std::ldexp(static_cast<double>(d.length.mant), d.length.exp);
        worst_len = std::fmax(worst_len, std::fabs(got - l) / l);
    }
    test::report("vec3", "direction_between: max direction error " + std::to_string(worst_dir) +
                             " LSB (q2_30), max relative length error " + std::to_string(worst_len));
    EXPECT_LE(worst_dir, 4.0);
    EXPECT_LE(worst_len, 4e-9);
}

TEST(Vec3, ExtremePositionsDoNotOverflow) {
    const Vec3<q20_12> a{q20_12::min(), q20_12::min(), q20_12::min()};
    const Vec3<q20_12> b{q20_12::max(), q20_12::max(), q20_12::max()};
    const auto d = direction_between<q2_30>(a, b);
    const double expect = std::sqrt(3.0) * (std::ldexp(4294967295.0, -12));
    EXPECT_NEAR(std::ldexp(static_cast<double>(d.length.mant), d.length.exp) / expect, 1.0, 1e-8);
    EXPECT_NEAR(real(d.direction.x), 1 / std::sqrt(3.0), 1e-8);
}

TEST(Vec3, HalfVectorOfOppositeVectorsIsZero) {
    constexpr auto l = unit_vector<q2_30>(0, 1, 0);
    constexpr auto v = unit_vector<q2_30>(0, -1, 0);
    EXPECT_TRUE(is_zero(half_vector(l, v)));
    constexpr auto h = half_vector(unit_vector<q2_30>(1, 0, 0), unit_vector<q2_30>(0, 1, 0));
    EXPECT_NEAR(real(h.x), std::sqrt(0.5), 3e-9);
    EXPECT_NEAR(real(h.y), std::sqrt(0.5), 3e-9);
}

TEST(Vec3, ReflectMatchesFormula) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    double worst = 0;
    for (int i = 0; i < 100000; ++i) {
        double n[3] = {g(rng), g(rng), g(rng)}, l[3] = {g(rng), g(rng), g(rng)};
        const double ln_ = len(n[0], n[1], n[2]), ll = len(l[0], l[1], l[2]);
        const auto N = sim::quantize3<q2_30>(n[0] / ln_, n[1] / ln_, n[2] / ln_);
        const auto L = sim::quantize3<q2_30>(l[0] / ll, l[1] / ll, l[2] / ll);
        const double nd[3] = {real(N.x), real(N.y), real(N.z)}, ld[3] = {real(L.x), real(L.y), real(L.z)};
        const double ndl = nd[0] * ld[0] + nd[1] * ld[1] + nd[2] * ld[2];
        const auto R = reflect(N, L);
        const double r[3] = {real(R.x), real(R.y), real(R.z)};
        for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(r[c] - (2 * nd[c] * ndl - ld[c])) * 1073741824.0);
    }
    EXPECT_LE(worst, 4.0);
}
