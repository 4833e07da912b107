// Transforms (glint/transform.hpp): positions and normals into view space, and the rigid poses whose Phong
// shading is done in object space (object_space, to_object).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "glint/transform.hpp"
#include "glint/vec3.hpp"
#include "glint_sim/quantize.hpp"

using namespace glint;
using sim::quantize;
using sim::real;

namespace {

using M = std::array<std::array<double, 3>, 3>;

M mul(const M& a, const M& b) {
    M r{};
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j)
            for (std::size_t k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

// A random rotation (a random axis and angle, Rodrigues), mirrored in x when `mirror`.
M random_rotation(std::mt19937& rng, bool mirror) {
    std::normal_distribution<double> g;
    double ax[3] = {g(rng), g(rng), g(rng)};
    const double len = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    for (double& c : ax) c /= len;
    const double a = std::uniform_real_distribution<double>(-3.14159, 3.14159)(rng), c = std::cos(a), s = std::sin(a), t = 1 - c;
    M r{{{t * ax[0] * ax[0] + c, t * ax[0] * ax[1] - s * ax[2], t * ax[0] * ax[2] + s * ax[1]},
         {t * ax[0] * ax[1] + s * ax[2], t * ax[1] * ax[1] + c, t * ax[1] * ax[2] - s * ax[0]},
         {t * ax[0] * ax[2] - s * ax[1], t * ax[1] * ax[2] + s * ax[0], t * ax[2] * ax[2] + c}}};
    if (mirror)
        for (auto& row : r) row[0] = -row[0];
    return r;
}

// The pose as the host quantizes it (sim/render/prepare.cpp): M = linear, t; the normal matrix the inverse
// transpose scaled to fit, here given directly (`normal`).
struct Pose {
    Affine affine;
    NormalMatrix normal;
};
Pose pose_of(const M& linear, const std::array<double, 3>& t, const M& normal) {
    Pose p;
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) {
            p.affine.m[i][j] = quantize<q16_16>(linear[i][j]);
            p.normal.m[i][j] = quantize<q2_30>(normal[i][j]);
        }
    p.affine.t = {quantize<q16_16>(t[0]), quantize<q16_16>(t[1]), quantize<q16_16>(t[2])};
    return p;
}

M scaled(const M& a, double s) {
    M r = a;
    for (auto& row : r)
        for (double& x : row) x *= s;
    return r;
}

}  // namespace

// Rotations (and reflections) with a uniform scale from 1/4 to 12 and translations to 100 units are rigid, and
// the eye found is the view's origin in object space: M^-1 (0 - t), as the exact (double) inverse of the
// quantized M gives it, to within the bound printed.
TEST(Transform, RigidPosesAreFoundWithTheEyeInObjectSpace) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-100, 100);
    double worst = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const bool mirror = trial % 4 == 3;
        const double s = std::array<double, 5>{0.25, 0.5, 1, 2.5, 12}[static_cast<std::size_t>(trial % 5)];
        const M q = random_rotation(rng, mirror);
        const std::array<double, 3> t = {u(rng), u(rng), u(rng)};
        const Pose p = pose_of(scaled(q, s), t, q);
        const ObjectSpace os = object_space(p.affine, p.normal);
        ASSERT_TRUE(os.rigid) << "trial " << trial << " scale " << s;
        // The eye from the quantized M, in double: the solution of M x = -t (Cramer's rule).
        double e[3] = {}, tq[3] = {real(p.affine.t.x), real(p.affine.t.y), real(p.affine.t.z)};
        M mq{};
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t j = 0; j < 3; ++j) mq[i][j] = real(p.affine.m[i][j]);
        auto det3 = [](const M& a) {
            return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                   a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        };
        const double d = det3(mq);
        for (std::size_t j = 0; j < 3; ++j) {
            M mj = mq;
            for (std::size_t i = 0; i < 3; ++i) mj[i][j] = -tq[i];
            e[j] = det3(mj) / d;
        }
        const double got[3] = {real(os.eye.x), real(os.eye.y), real(os.eye.z)};
        const double tlen = std::sqrt(tq[0] * tq[0] + tq[1] * tq[1] + tq[2] * tq[2]);
        for (std::size_t j = 0; j < 3; ++j) {
            // M = s·Q + E with |E_ij| <= 2^-17 (rounding): M^-1 = Q^T / s - Q^T E Q^T / s² + ..., so the exact
            // inverse's eye lies within about 3 · 2^-17 |t| / s² of the orthogonal one found; its own rounding
            // and k's add 2^-16.
            const double err = std::fabs(got[j] - e[j]), bound = tlen * 3 * 0x1p-17 / (s * s) + 0x1p-16;
            worst = std::max(worst, err / bound);
            ASSERT_LE(err, bound) << "trial " << trial << " axis " << j << " scale " << s;
        }
    }
    std::printf("object-space eye: worst error %.3f of its bound\n", worst);
}

TEST(Transform, PosesThatAreNotRigidAreRefused) {
    std::mt19937 rng(43);
    const M q = random_rotation(rng, false);
    const std::array<double, 3> t = {0.3, -0.2, -3};
    EXPECT_TRUE(object_space(pose_of(q, t, q).affine, pose_of(q, t, q).normal).rigid);
    auto refused = [&](const M& linear, const std::array<double, 3>& tt, const M& normal, const char* what) {
        const Pose p = pose_of(linear, tt, normal);
        EXPECT_FALSE(object_space(p.affine, p.normal).rigid) << what;
    };
    // A scale that differs by axis (its normal matrix the inverse transpose, as the host forms it).
    const M stretch{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1.01}}}, unstretch{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1 / 1.01}}};
    refused(mul(q, stretch), t, mul(q, unstretch), "uneven scale");
    const M shear{{{1, 0.001, 0}, {0, 1, 0}, {0, 0, 1}}};
    refused(mul(q, shear), t, q, "shear (normal matrix of the rotation alone)");
    const M identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    refused(q, t, identity, "a normal matrix of another rotation");
    refused(q, t, scaled(q, -1), "the normal matrix negated");
    refused(scaled(q, 0.24), t, q, "a scale below the least (1/4)");
    refused(q, {5000, 0, 0}, q, "a translation of 5000 units");
    refused(M{}, t, M{}, "zero matrices");
    // A rotation whose elements are off by 2^-13 (far more than their rounding): not rigid.
    M off = q;
    off[0][1] += 0x1p-13;
    refused(off, t, q, "M off a rotation by 2^-13");
}

// In object space the angles with a normal are those in view space: n_view · L = n · to_object(N, L).
TEST(Transform, DirectionsInObjectSpaceKeepTheirAngles) {
    std::mt19937 rng(47);
    std::normal_distribution<double> g;
    double worst = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const M q = random_rotation(rng, trial % 2 == 1);
        const Pose p = pose_of(q, {0, 0, -2}, q);
        auto unit = [&]() {
            double v[3] = {g(rng), g(rng), g(rng)};
            const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            return sim::quantize3<q2_30>(v[0] / len, v[1] / len, v[2] / len);
        };
        const Vec3<q2_30> n = unit(), l = unit();
        const Vec3<q2_30> n_view = apply(p.normal, n), l_object = to_object(p.normal, l);
        const double err = std::fabs(real(dot(n_view, l)) - real(dot(n, l_object)));
        worst = std::max(worst, err);
        ASSERT_LE(err, 0x1p-27) << "trial " << trial;
    }
    std::printf("N·L, object space against view space: worst %.3g (bound 2^-27 = %.3g)\n", worst, 0x1p-27);
}
