// The scanline rasterizer and the geometry stage: coverage by the top-left rule, robustness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "glint/detail/span_sse2.hpp"
#include "glint/face_clusters.hpp"
#include "glint/geometry.hpp"
#include "glint/raster.hpp"
#include "glint/render.hpp"

using namespace glint;

namespace {

struct Counter {
    int width, height;
    std::vector<int> count;
    Counter(int w, int h) : width(w), height(h), count(static_cast<std::size_t>(w * h), 0) {}
    void draw(ScreenVertex a, ScreenVertex b, ScreenVertex c) {
        const ScreenVertex v[3] = {a, b, c};
        rasterize(v, width, height, nullptr, [&](const Fragment& f) {
            ASSERT_GE(f.x, 0);
            ASSERT_LT(f.x, width);
            ASSERT_GE(f.y, 0);
            ASSERT_LT(f.y, height);
            ++count[static_cast<std::size_t>(f.y * width + f.x)];
        });
    }
    int at(int x, int y) const { return count[static_cast<std::size_t>(y * width + x)]; }
};

ScreenVertex sv(std::int32_t x, std::int32_t y) { return {x, y, 0}; }

}  // namespace

// A square triangulated from a jittered grid (random diagonals, vertices at random sub-pixel positions):
// every pixel whose centre is inside the square is drawn exactly once.
TEST(Raster, SharedEdgesAndVerticesCoverEachPixelOnce) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 2 + trial % 7, size = 64;
        Counter c(size, size);
        // (n+1)^2 grid over [16, 16 * 60] sub-pixels with interior vertices jittered.
        auto grid = [&](int i, int j) {
            const int base = 16 + (i * (16 * 60 - 16)) / n, base_y = 16 + (j * (16 * 60 - 16)) / n;
            return std::pair{base, base_y};
        };
        std::vector<ScreenVertex> v;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                auto [x, y] = grid(i, j);
                if (i > 0 && i < n) x += static_cast<int>(rng() % 40) - 20;
                if (j > 0 && j < n) y += static_cast<int>(rng() % 40) - 20;
                v.push_back(sv(x, y));
            }
        auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j * (n + 1) + i)]; };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (rng() % 2) {
                    c.draw(at(i, j), at(i + 1, j), at(i + 1, j + 1));
                    c.draw(at(i, j), at(i + 1, j + 1), at(i, j + 1));
                } else {
                    c.draw(at(i, j), at(i + 1, j), at(i, j + 1));
                    c.draw(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                }
            }
        // Square [16, 960] sub-pixels: centres 16c + 8 with 16 <= 16c + 8 < 960 (top-left: left/top in).
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const int cx = 16 * x + 8, cy = 16 * y + 8;
                const bool inside = cx >= 16 && cx < 960 && cy >= 16 && cy < 960;
                ASSERT_EQ(c.at(x, y), inside ? 1 : 0) << "trial " << trial << " pixel " << x << "," << y;
            }
    }
}

// Many triangles meeting at one vertex (a fan), in both windings: each pixel of the polygon once.
TEST(Raster, FanAroundOneVertexCoversEachPixelOnce) {
    const ScreenVertex centre = sv(500, 507);
    const ScreenVertex rim[8] = {sv(100, 100), sv(500, 60), sv(900, 100), sv(950, 500), sv(900, 900), sv(500, 950), sv(100, 900), sv(60, 500)};
    for (bool reversed : {false, true}) {
        Counter c(64, 64);
        for (int i = 0; i < 8; ++i) {
            if (reversed) c.draw(centre, rim[(i + 1) % 8], rim[i]);
            else c.draw(centre, rim[i], rim[(i + 1) % 8]);
        }
        int covered = 0;
        for (int x : c.count) {
            ASSERT_LE(x, 1);
            covered += x;
        }
        EXPECT_GT(covered, 2000);
    }
}

// Centres exactly on edges: a pixel-aligned square split along its diagonal.
TEST(Raster, TopLeftRuleOnExactEdges) {
    Counter c(8, 8);
    // Corners at pixel centres (16k + 8): edges pass through centres.
    c.draw(sv(8, 8), sv(88, 8), sv(88, 88));
    c.draw(sv(8, 8), sv(88, 88), sv(8, 88));
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const bool inside = x >= 0 && x < 5 && y >= 0 && y < 5;  // left and top in, right and bottom out
            EXPECT_EQ(c.at(x, y), inside ? 1 : 0) << x << "," << y;
        }
}

TEST(Raster, DegenerateAndExtremeTrianglesAreSafe) {
    Counter c(32, 32);
    c.draw(sv(0, 0), sv(100, 100), sv(200, 200));        // zero area
    c.draw(sv(5, 5), sv(5, 5), sv(5, 5));                 // a point
    c.draw(sv(0, 10), sv(511, 11), sv(0, 11));            // sliver
    c.draw(sv(100, 100), sv(101, 100), sv(100, 101));     // sub-pixel, no centre inside
    const std::int32_t big = 100000 * 16;                 // ±10^5 pixels
    c.draw(sv(-big, -big), sv(big, -big / 2), sv(0, big));
    c.draw(sv(big, big), sv(-big, big), sv(big, -big));
    for (int x : c.count) EXPECT_LE(x, 2);
}

// The walk without any plane (flat shading without a depth buffer: one row at a time, no area test) covers
// exactly the pixels of the general walk, for random triangles, collinear ones among them.
TEST(Raster, PlanelessWalkCoversTheSamePixels) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<std::int32_t> coord(-300, 64 * 16 + 300), step(-40, 40);
    const RasterWindow win{64, 0, 64};
    int drawn = 0;
    for (int i = 0; i < 20000; ++i) {
        ScreenVertex v[3] = {sv(coord(rng), coord(rng)), sv(coord(rng), coord(rng)), sv(coord(rng), coord(rng))};
        if (i % 4 == 0) {  // on one line: v2 = v0 + k·(d), v1 = v0 + d
            const std::int32_t dx = step(rng), dy = step(rng), k = step(rng) / 8;
            v[1] = sv(v[0].x + dx, v[0].y + dy);
            v[2] = sv(v[0].x + k * dx, v[0].y + k * dy);
        }
        std::vector<int> general(64 * 64, 0), planeless(64 * 64, 0);
        rasterize<0, true>(v, nullptr, win, nullptr, [&](const Fragment& f) { ++general[static_cast<std::size_t>(f.y * 64 + f.x)]; });
        rasterize<0, false, true, false>(v, nullptr, win, nullptr, [&](const Fragment& f) { ++planeless[static_cast<std::size_t>(f.y * 64 + f.x)]; });
        ASSERT_EQ(general, planeless) << "triangle " << i;
        drawn += std::count(general.begin(), general.end(), 1) > 0;
    }
    EXPECT_GT(drawn, 5000);
}

// The stepped attributes (raster.hpp: every value is the one at vertex 0's pixel plus whole steps, modulo
// 2^32): at every drawn pixel within 0.07 raw units of the exact plane through the vertices' values, so
// rounded within the vertices' range, for random triangles up to the narrow walk's 1023 pixels across,
// slivers and steep ones (the whole 16-bit range across a pixel) among them; and a triangle drawn in bands
// of random rows gives each pixel the same values as drawn whole.
TEST(Raster, SteppedValuesAreWithinTheirBoundOfTheExactPlane) {
    std::mt19937 rng(41);
    constexpr int W = 1100;
    auto uni = [&](std::int32_t lo, std::int32_t hi) { return std::uniform_int_distribution<std::int32_t>(lo, hi)(rng); };
    struct Sample {
        int x, y;
        std::uint32_t a, b;
    };
    double worst = 0;
    long long pixels = 0;
    for (int t = 0; t < 10000; ++t) {
        // Size log-uniform from a pixel to 1023 (a few) or 300 (most); positions within the window.
        const double size = std::exp(std::uniform_real_distribution<double>(0, std::log(t % 50 == 0 ? 1023.0 : 300.0))(rng)) * 16;
        const std::int32_t ox = uni(0, 16 * W - static_cast<std::int32_t>(size) - 1), oy = uni(0, 16 * W - static_cast<std::int32_t>(size) - 1);
        const auto s = static_cast<std::int32_t>(size);
        ScreenVertex v[3];
        for (auto& p : v) p = {ox + uni(0, s), oy + uni(0, s), 0};
        if (t % 3 == 0) {  // a sliver: v2 within a sub-pixel or two of the line v0 -> v1
            const std::int32_t k = uni(0, 1024);
            v[2] = {v[0].x + static_cast<std::int32_t>((std::int64_t{v[1].x} - v[0].x) * k / 1024) + uni(-2, 2),
                    v[0].y + static_cast<std::int32_t>((std::int64_t{v[1].y} - v[0].y) * k / 1024) + uni(-2, 2), 0};
        }
        std::int32_t values[2][3];
        for (int k = 0; k < 3; ++k) {
            values[0][k] = uni(0, 65535);
            values[1][k] = t % 2 == 0 ? uni(0, 8191) : (k == 0 ? 0 : 65535 * (k - 1));  // colour-sized, or the steepest
        }
        const std::int64_t ux = v[1].x - v[0].x, uy = v[1].y - v[0].y, wx = v[2].x - v[0].x, wy = v[2].y - v[0].y;
        const std::int64_t area = ux * wy - wx * uy;
        std::vector<Sample> whole;
        rasterize<2, false, false, false>(v, values, RasterWindow{W, 0, W}, nullptr, [&](const BasicFragment<2>& f) {
            whole.push_back({f.x, f.y, f.value[0], f.value[1]});
        });
        for (const Sample& q : whole) {
            // The exact value at the pixel's centre: a0 + l1·e1 + l2·e2, the weights by exact cross products.
            const std::int64_t px = 16 * q.x + 8 - v[0].x, py = 16 * q.y + 8 - v[0].y;
            const auto l1 = static_cast<long double>(px * wy - py * wx) / area, l2 = static_cast<long double>(ux * py - uy * px) / area;
            const std::uint32_t got[2] = {q.a, q.b};
            for (int k = 0; k < 2; ++k) {
                const long double exact = values[k][0] + l1 * (values[k][1] - values[k][0]) + l2 * (values[k][2] - values[k][0]);
                const long double value = (static_cast<long double>(got[k]) - 8192) / 16384;
                const double err = static_cast<double>(std::fabs(value - exact));
                worst = std::max(worst, err);
                ASSERT_LE(err, 0.07) << "triangle " << t << " pixel " << q.x << "," << q.y << " attribute " << k;
                const int lo = std::min({values[k][0], values[k][1], values[k][2]}), hi = std::max({values[k][0], values[k][1], values[k][2]});
                ASSERT_GE(static_cast<int>(got[k] >> 14), lo);
                ASSERT_LE(static_cast<int>(got[k] >> 14), hi);
            }
        }
        pixels += static_cast<long long>(whole.size());
        // The same triangle in bands of a random height: the same pixels with the same values.
        if (!whole.empty() && t % 4 == 0) {
            std::vector<Sample> banded;
            const int band = uni(1, 40);
            for (int r = 0; r < W; r += band)
                rasterize<2, false, false, false>(v, values, RasterWindow{W, r, std::min(W, r + band)}, nullptr, [&](const BasicFragment<2>& f) {
                    banded.push_back({f.x, f.y, f.value[0], f.value[1]});
                });
            ASSERT_EQ(banded.size(), whole.size()) << "triangle " << t;
            for (std::size_t i = 0; i < whole.size(); ++i) {
                ASSERT_EQ(banded[i].x, whole[i].x);
                ASSERT_EQ(banded[i].y, whole[i].y);
                ASSERT_EQ(banded[i].a, whole[i].a) << "triangle " << t << ", bands of " << band;
                ASSERT_EQ(banded[i].b, whole[i].b) << "triangle " << t << ", bands of " << band;
            }
        }
    }
    EXPECT_GT(pixels, 3000000);
    std::printf("stepped values: worst error %.4f raw units over %lld pixels (bound 0.07)\n", worst, pixels);
}

// AttributePlanes' near-only form (form_near, Phong's runs): at every pixel centre inside random narrow
// triangles (a pixel to 300 across, some to 1023, a third of them slivers), six attributes as render() gives
// them (three unit-normal components in q2_30, turning with the triangle's size, three positions read scaled
// by 2^e below 2^30), partly off
// the screen too, near() at the pixels on it within
// |dx| + |dy| + 1 units of the value by exact weights (dx, dy from the form's origin), as its comment states
// (and prints the exact planes' exact() error beside it).
// Not vacuous: most triangles take the form, the slivers with far-apart values do not (and are then formed
// exactly, within half that).
TEST(Raster, NearOnlyPlanesAreWithinTheirBoundOfTheExactPlanes) {
    using Planes = detail::AttributePlanes<6>;
    std::mt19937 rng(43);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    int formed = 0, refused = 0, refused_slivers = 0, ordinary = 0, ordinary_formed = 0;
    long long pixels = 0;
    double worst = 0, worst_exact = 0;  // the largest error over its bound; exact()'s largest error
    for (int t = 0; t < 6000; ++t) {
        const double size = std::exp(uni(0, std::log(t % 50 == 0 ? 1023.0 : 300.0))) * 16;
        const double x0 = uni(-2000, 4000), y0 = uni(-2000, 4000);
        ScreenVertex v[3];
        for (auto& p : v) p = {static_cast<std::int32_t>(x0 + uni(0, size)), static_cast<std::int32_t>(y0 + uni(0, size)), 0};
        const bool sliver = t % 3 == 0;
        if (sliver) {  // v2 within a sub-pixel or two of the line v0 -> v1
            const double k = uni(0, 1);
            v[2] = {static_cast<std::int32_t>(v[0].x + (v[1].x - v[0].x) * k + uni(-2, 2)),
                    static_cast<std::int32_t>(v[0].y + (v[1].y - v[0].y) * k + uni(-2, 2)), 0};
        }
        const detail::TriangleBox box = detail::measure(v);
        if (box.area_signed == 0 || !box.narrow) continue;
        // Normals turning with the triangle's size (a mesh's: some 10 degrees per 20 pixels, to 30), or, for a
        // fifth, anywhere; positions apart with it too, read at 2^e.
        std::int32_t values[6][3];
        double n0[3];
        for (double& c : n0) c = uni(-1, 1);
        const double spread = t % 5 == 0 ? 2 : std::min(0.5, size / 16 / 120);
        for (int k = 0; k < 3; ++k) {
            double n[3], len = 0;
            for (int a = 0; a < 3; ++a) {
                n[a] = n0[a] + uni(-spread, spread);
                len += n[a] * n[a];
            }
            for (int a = 0; a < 3; ++a) values[a][k] = static_cast<std::int32_t>(std::lround(n[a] / std::sqrt(len) * 0.999 * (1 << 30)));
        }
        const int e = t % 16;
        const double centre[3] = {uni(-1, 1), uni(-1, 1), uni(-1, -0.2)}, p_spread = std::min(0.1, size / 16 / 1000);
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) values[3 + a][k] = static_cast<std::int32_t>((centre[a] + uni(-p_spread, p_spread)) * std::ldexp(0.99, 29 - e));
        const int shifts[6] = {Planes::frac, Planes::frac, Planes::frac, Planes::frac - e, Planes::frac - e, Planes::frac - e};
        const Planes exact(v, box, values, shifts);
        Planes near = exact;
        const bool usual = !sliver && t % 5 != 0;  // (neither a sliver nor normals anywhere)
        const bool taken = near.form_near(v, detail::BoxWithReciprocal(box), values, shifts, 6);
        ordinary += usual;
        ordinary_formed += usual && taken;
        if (!taken) {
            ++refused;
            refused_slivers += sliver;
            continue;
        }
        ++formed;
        const double sign = box.area_signed > 0 ? 1 : -1;
        auto edge = [&](int j, int k, double x, double y) { return sign * ((v[k].x - v[j].x) * (y - v[j].y) - (v[k].y - v[j].y) * (x - v[j].x)); };
        const std::int64_t ux = v[1].x - v[0].x, uy = v[1].y - v[0].y, wx = v[2].x - v[0].x, wy = v[2].y - v[0].y;
        for (int y = std::max(0, box.miny >> 4); y <= box.maxy >> 4; ++y)  // (on the screen, as the rasterizer draws)
            for (int x = std::max(0, box.minx >> 4); x <= box.maxx >> 4; ++x) {
                const double cx = x * 16 + 8, cy = y * 16 + 8;
                if (edge(0, 1, cx, cy) < 0 || edge(1, 2, cx, cy) < 0 || edge(2, 0, cx, cy) < 0) continue;
                // The value at the pixel's centre as read, by exact weights.
                const std::int64_t px = 16 * x + 8 - v[0].x, py = 16 * y + 8 - v[0].y;
                const auto l1 = static_cast<long double>(px * wy - py * wx) / box.area_signed, l2 = static_cast<long double>(ux * py - uy * px) / box.area_signed;
                std::int32_t a[6], b[6];
                exact.exact(x, y, a);
                near.near(x, y, b);
                const double bound = std::abs(x - near.ox) + std::abs(y - near.oy) + 1;
                for (int k = 0; k < 6; ++k) {
                    const long double scale = std::ldexp(1.0L, Planes::frac - shifts[k]);
                    const long double want = scale * (values[k][0] + l1 * (values[k][1] - values[k][0]) + l2 * (values[k][2] - values[k][0]));
                    const auto err = static_cast<double>(std::fabs(static_cast<long double>(b[k]) - want));
                    worst = std::max(worst, err / bound);
                    worst_exact = std::max(worst_exact, static_cast<double>(std::fabs(static_cast<long double>(a[k]) - want)));
                    ASSERT_LE(err, bound) << "triangle " << t << ", pixel (" << x << ", " << y << "), attribute " << k;
                }
                ++pixels;
            }
    }
    std::printf("near-only planes: %d triangles formed (%lld pixels, the largest error %.3f of its bound; the exact planes' %.2f units), "
                "%d refused (%d of them slivers); %d of %d usual triangles formed\n",
                formed, pixels, worst, worst_exact, refused, refused_slivers, ordinary_formed, ordinary);
    EXPECT_GT(ordinary_formed, ordinary * 3 / 4);  // most usual triangles take the form (82 %: random corners make some thin)
    EXPECT_GT(refused, 1000);
    EXPECT_GT(pixels, 1000000);
}

// Through the whole geometry stage: triangles crossing the near plane, far off screen, behind the camera,
// huge; nothing overflows and two runs give the same image.
TEST(Raster, GeometryStageHandlesExtremeTriangles) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3<q16_16>> pos;
    std::vector<std::uint16_t> index;
    auto P = [](double x, double y, double z) {
        return Vec3<q16_16>{q16_16::from_raw(static_cast<std::int32_t>(x * 65536)), q16_16::from_raw(static_cast<std::int32_t>(y * 65536)),
                            q16_16::from_raw(static_cast<std::int32_t>(z * 65536))};
    };
    for (int i = 0; i < 3000; ++i) {
        const double scale = (i % 3 == 0) ? 30000 : (i % 3 == 1 ? 5 : 0.001);
        for (int k = 0; k < 3; ++k) {
            pos.push_back(P(u(rng) * scale, u(rng) * scale, -std::abs(u(rng)) * scale * 1.5 + (i % 5 == 0 ? 2 : 0)));
            index.push_back(static_cast<std::uint16_t>(pos.size() - 1));
        }
        if (pos.size() > 60000) break;
    }
    Projection proj;
    proj.sx = proj.sy = q16_16::one();
    proj.near = q16_16::from_raw(1 << 12);
    proj.far = q16_16::from_raw(30000 << 16);
    Affine identity;
    for (int k = 0; k < 3; ++k) identity.m[k][k] = q16_16::one();
    MeshView mesh{pos.data(), static_cast<std::uint16_t>(pos.size()), index.data(), static_cast<std::uint16_t>(index.size() / 3), 0, nullptr, nullptr};
    auto run = [&] {
        std::vector<int> image(64 * 48, 0);
        std::vector<std::uint16_t> depth(64 * 48, 0xFFFF);
        std::vector<VertexScratch> scratch(pos.size());
        for_each_screen_triangle(mesh, identity, proj, false, true, 64, 48, scratch.data(),
                                 [&](std::uint32_t t, const Vec3<q2_30>&, const ClipVertex* const (&)[3], const ScreenVertex (&s)[3]) {
            for (const ScreenVertex& v : s) {
                EXPECT_LT(std::abs(v.x), 1 << 20);
                EXPECT_LT(std::abs(v.y), 1 << 20);
            }
            rasterize(s, 64, 48, depth.data(), [&](const Fragment& f) { image[static_cast<std::size_t>(f.y * 64 + f.x)] = static_cast<int>(t) + 1; });
        });
        return image;
    };
    const auto a = run(), b = run();
    EXPECT_EQ(a, b);
    int drawn = 0;
    for (int x : a) drawn += x != 0;
    EXPECT_GT(drawn, 100);
}

// The edge walk gives exactly ceil(((x_top - 8)·dy + (y - y_top)·dx) / 16dy) on every row.
TEST(Raster, EdgeWalkIsExact) {
    std::mt19937 rng(13);
    auto ceil_div = [](std::int64_t n, std::int64_t d) { return n >= 0 ? (n + d - 1) / d : -((-n) / d); };
    for (int i = 0; i < 20000; ++i) {
        const std::uint32_t span = i % 2 ? 200u : 300000u;
        const ScreenVertex top = sv(static_cast<std::int32_t>(rng() % (2u * span)) - static_cast<std::int32_t>(span), static_cast<std::int32_t>(rng() % 4000u) - 2000);
        const ScreenVertex bot = sv(static_cast<std::int32_t>(rng() % (2u * span)) - static_cast<std::int32_t>(span), top.y + 1 + static_cast<std::int32_t>(rng() % 3000u));
        detail::EdgeWalker<std::int64_t> e;
        detail::EdgeWalker<std::int32_t> e32;  // the narrow walk, where its range allows (span 200)
        std::int64_t y = 16 * detail::ceil_div<std::int64_t>(top.y - 8, 16) + 8;
        e.start(top, bot, y);
        e32.start(top, bot, static_cast<std::int32_t>(y));
        for (; y < bot.y; y += 16, e.next(), e32.next()) {
            const std::int64_t dx = bot.x - top.x, dy = bot.y - top.y;
            ASSERT_EQ(e.q, ceil_div((std::int64_t{top.x} - 8) * dy + (y - top.y) * dx, 16 * dy)) << i;
            ASSERT_GE(e.r, 0);
            ASSERT_LT(e.r, e.d);
            if (span == 200u) {
                ASSERT_EQ(e32.q, e.q) << i;
            }
        }
    }
}

// Orthographic projection and perspective depth: near maps to 0, far to 0xFFFF, monotone in between.
TEST(Raster, DepthIsMonotoneInViewDepth) {
    for (bool persp : {true, false}) {
        Projection p;
        p.perspective = persp;
        p.near = q16_16::from_raw(1 << 14);
        p.far = q16_16::from_raw(50 << 16);
        auto depth_at = [&](double d) {
            const ClipVertex c = to_clip(p, Vec3<q16_16>{{}, {}, q16_16::from_raw(-static_cast<std::int32_t>(d * 65536))}, 0);
            return int{to_screen(p, c, 100, 100).z};
        };
        int last = -1;
        for (double d = 0.25; d <= 50; d *= 1.05) {
            EXPECT_GE(depth_at(d), last);
            last = depth_at(d);
        }
        EXPECT_EQ(depth_at(0.25), 0);
        EXPECT_EQ(depth_at(50), 0xFFFF);
    }
}

// The rasterizer's reciprocal (one 32-bit division and two Newton steps) is within 2 of floor(2^63 / an) over
// the whole range of areas, so its scale() is within a unit of the exact quotient.
TEST(Raster, ReciprocalIsAccurate) {
    std::mt19937_64 rng(17);
    std::uint64_t worst = 0;
    for (int i = 0; i < 200000; ++i) {
        const int bits = 1 + static_cast<int>(rng() % 62);
        const std::uint64_t a = (rng() >> (64 - bits)) | (std::uint64_t{1} << (bits - 1));
        const detail::Reciprocal r(a);
        const int b = detail::bit_length(a);
        const std::uint64_t an = b > 32 ? a >> (b - 32) : a << (32 - b);
        const std::uint64_t exact = (std::uint64_t{1} << 63) / an;
        const std::uint64_t want = exact > 0xFFFFFFFFu ? 0xFFFFFFFFu : exact;
        const std::uint64_t err = r.m > want ? r.m - want : want - r.m;
        worst = std::max(worst, err);
        ASSERT_LE(err, 2u) << a;
        // scale(): g · 2^14 / a for a step-sized g.
        const auto g = static_cast<std::int64_t>(rng() % (std::uint64_t{1} << 40)) - (std::int64_t{1} << 39);
        const long double q = static_cast<long double>(g) * 16384.0L / static_cast<long double>(a);
        if (std::fabs(q) < 1e18L) {
            ASSERT_LE(std::fabs(static_cast<long double>(r.scale(g, 14)) - q), 1.5L + std::fabs(q) * 1e-9L) << a << " " << g;
        }
    }
    std::printf("reciprocal: worst |m - floor(2^63/an)| = %llu over 200000 divisors\n", static_cast<unsigned long long>(worst));
}

// scale_narrow() is scale() where the narrow walk uses it (numerators below 2^31, shifts within [1, 31]):
// the same value, bit for bit, including the signs and the rounding of halves.
TEST(Raster, ReciprocalScaleNarrowEqualsScale) {
    std::mt19937_64 rng(23);
    for (int i = 0; i < 200000; ++i) {
        const int abits = 1 + static_cast<int>(rng() % 28);
        const std::uint64_t a = (rng() >> (64 - abits)) | (std::uint64_t{1} << (abits - 1));
        const detail::Reciprocal r(a);
        // bits such that shift - bits is in [1, 31]; shift = 31 + abits.
        const int bits = r.shift - 1 - static_cast<int>(rng() % 31);
        const int gbits = static_cast<int>(rng() % 32);
        auto g = static_cast<std::int32_t>(rng() >> (64 - 31)) >> (31 - gbits);
        if (i % 3 == 0) g = -g;
        if (i % 101 == 0) g = (i % 2 == 0) ? 0x7FFFFFFF : -0x7FFFFFFF;
        const std::int32_t sign = (rng() & 1) != 0 ? 1 : -1;
        ASSERT_EQ(r.scale_narrow(g, sign, bits), r.scale(std::int64_t{sign} * g, bits)) << a << " " << g << " " << bits;
    }
}

#if defined(GLINT_SPAN_SSE2)
// The SSE2 span (the host's Gouraud RGB565 pixels behind the depth test) equals the scalar loop it stands for,
// depths and pixels, on random spans of 1 to 40 pixels over random depths (about half of them hidden).
TEST(Raster, GouraudSpanSse2EqualsTheScalarLoop) {
    std::mt19937 rng(29);
    for (int t = 0; t < 20000; ++t) {
        const int n = 1 + static_cast<int>(rng() % 40);
        std::uint32_t acc[4], step[4];
        auto pick = [&](std::uint32_t lo, std::uint32_t hi) { return lo + static_cast<std::uint32_t>(rng() % (hi - lo)); };
        acc[0] = pick(1u << 26, 1u << 29);
        step[0] = static_cast<std::uint32_t>(static_cast<std::int32_t>(rng() % (1u << 21)) - (1 << 20));
        const std::uint32_t top[3] = {31u << 22, 63u << 22, 31u << 22};
        for (int k = 1; k < 4; ++k) {
            const std::uint32_t span = top[k - 1] / 2;
            acc[k] = pick(span / 2, span + span / 2);
            step[k] = static_cast<std::uint32_t>(static_cast<std::int32_t>(rng() % (span / 64)) - static_cast<std::int32_t>(span / 128));
        }
        std::uint16_t z[40], z_want[40];
        std::uint8_t px[80], px_want[80];
        for (int i = 0; i < 40; ++i) {
            z[i] = z_want[i] = static_cast<std::uint16_t>(((acc[0] + static_cast<std::uint32_t>(i) * step[0]) >> 14) + (rng() % 2000) - 1000);
            px[2 * i] = px_want[2 * i] = static_cast<std::uint8_t>(rng());
            px[2 * i + 1] = px_want[2 * i + 1] = static_cast<std::uint8_t>(rng());
        }
        std::uint32_t a[4] = {acc[0], acc[1], acc[2], acc[3]};
        for (int i = 0; i < n; ++i) {
            const auto z16 = static_cast<std::uint16_t>(a[0] >> 14);
            if (z16 < z_want[i]) {
                z_want[i] = z16;
                const std::uint32_t v = ((a[1] >> 22) << 11) | ((a[2] >> 22) << 5) | (a[3] >> 22);
                px_want[2 * i] = static_cast<std::uint8_t>(v & 0xFF);
                px_want[2 * i + 1] = static_cast<std::uint8_t>(v >> 8);
            }
            for (int k = 0; k < 4; ++k) a[k] += step[k];
        }
        detail::gouraud_span_rgb565_sse2(z, px, n, acc, detail::Sse2Steps(step));
        for (int i = 0; i < 40; ++i) {
            ASSERT_EQ(z[i], z_want[i]) << "span " << t << " of " << n << ", pixel " << i;
            ASSERT_EQ(px[2 * i], px_want[2 * i]) << "span " << t << " of " << n << ", pixel " << i;
            ASSERT_EQ(px[2 * i + 1], px_want[2 * i + 1]) << "span " << t << " of " << n << ", pixel " << i;
        }
    }
}

// The SSE2 ramp span (the host's Gouraud through a colour ramp, RGB565, behind the depth test) equals the
// scalar loop of render.hpp's RampSpans: on random spans of 1 to 40 pixels, about half of them hidden, the
// intensity running to the ramp's ends inside the span and past them beyond it. The groups' lanes past the
// span come back as they were, and the ramp (exactly its size on the heap) is never read out of bounds
// (the sanitizer build).
TEST(Raster, RampSpanSse2EqualsTheScalarLoop) {
    constexpr int shift = ramp_shift<Rgb565>, entries = ramp_entries<Rgb565>;
    std::mt19937 rng(31);
    std::vector<std::uint8_t> ramp(2 * entries);
    for (std::uint8_t& b : ramp) b = static_cast<std::uint8_t>(rng());
    int outside = 0;
    for (int t = 0; t < 20000; ++t) {
        const int n = 1 + static_cast<int>(rng() % 40);
        const int room = (n + 7) & ~7;
        std::uint32_t acc[2], step[2];
        acc[0] = (1u << 26) + static_cast<std::uint32_t>(rng() % ((1u << 29) - (1u << 26)));
        step[0] = static_cast<std::uint32_t>(static_cast<std::int32_t>(rng() % (1u << 21)) - (1 << 20));
        // The intensity from one end of the ramp's range to the other within the span: t in [0, 2^15]·2^14.
        const std::uint32_t hi = std::uint32_t{1} << (15 + detail::step_bits);
        const std::uint32_t a = static_cast<std::uint32_t>(rng() % (hi + 1)), b = static_cast<std::uint32_t>(rng() % (hi + 1));
        acc[1] = a;
        step[1] = n > 1 ? static_cast<std::uint32_t>((static_cast<std::int64_t>(b) - a) / (n - 1)) : 0;
        std::vector<std::uint16_t> z(static_cast<std::size_t>(room)), z_want;
        std::vector<std::uint8_t> px(static_cast<std::size_t>(2 * room)), px_want;
        for (int i = 0; i < room; ++i) {
            z[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(((acc[0] + static_cast<std::uint32_t>(i) * step[0]) >> 14) + (rng() % 2000) - 1000);
            px[static_cast<std::size_t>(2 * i)] = static_cast<std::uint8_t>(rng());
            px[static_cast<std::size_t>(2 * i + 1)] = static_cast<std::uint8_t>(rng());
        }
        z_want = z;
        px_want = px;
        std::uint32_t zs = acc[0], ts = acc[1];
        for (int i = 0; i < n; ++i, zs += step[0], ts += step[1]) {
            const auto z16 = static_cast<std::uint16_t>(zs >> detail::step_bits);
            if (z16 < z_want[static_cast<std::size_t>(i)]) {
                z_want[static_cast<std::size_t>(i)] = z16;
                std::memcpy(&px_want[static_cast<std::size_t>(2 * i)], &ramp[2 * static_cast<std::size_t>(ts >> shift)], 2);
            }
        }
        for (int i = n; i < room; ++i, ts += step[1]) outside += (ts >> shift) >= static_cast<std::uint32_t>(entries);
        detail::ramp_span_rgb565_sse2<shift>(z.data(), px.data(), n, acc, detail::Sse2Steps(step), ramp.data(), entries - 1);
        ASSERT_EQ(z, z_want) << "span " << t << " of " << n;
        ASSERT_EQ(px, px_want) << "span " << t << " of " << n;
    }
    std::printf("ramp spans: %d lanes past a span's end whose entry lies past the ramp (clamped)\n", outside);
    EXPECT_GT(outside, 1000);  // the clamp is exercised
}

#if defined(GLINT_SPAN_AVX512)
// The AVX-512 rows (span_sse2.hpp ramp_rows_rgb565_avx512) against the scalar loop, on CPUs that have it:
// random spans of 1 to 70 pixels in rows exactly as wide as the span's end (heap buffers of that size: the
// masked lanes past the span must touch nothing, which the sanitizer build checks), the intensity anywhere
// in the ramp with slopes from none to a whole ramp within the span, so that each of the entries' three
// ways is taken: permuted from a window of 64, gathered (a group spanning more), and broadcast (a ramp of
// two entries, as flat shading's, its one entry). Prints how many groups took each.
TEST(Raster, RampRowsAvx512EqualsTheScalarLoop) {
    if (!detail::avx512_spans()) GTEST_SKIP() << "this CPU has no AVX-512 (F, BW, VL): the SSE2 rows are used";
    constexpr int shift = ramp_shift<Rgb565>, entries = ramp_entries<Rgb565>;
    std::mt19937 rng(37);
    int window = 0, gathered = 0, broadcast = 0;
    for (int t = 0; t < 20000; ++t) {
        const bool small = t % 10 == 0;  // flat's ramp: two entries, every intensity 0
        const int last = small ? 1 : entries - 1;
        std::vector<std::uint8_t> ramp(2 * static_cast<std::size_t>(last + 1));
        for (std::uint8_t& b : ramp) b = static_cast<std::uint8_t>(rng());
        const int n = 1 + static_cast<int>(rng() % 70), c0 = static_cast<int>(rng() % 9), c1 = c0 + n;
        std::uint32_t acc[2], step[2];
        acc[0] = (1u << 26) + static_cast<std::uint32_t>(rng() % ((1u << 29) - (1u << 26)));
        step[0] = static_cast<std::uint32_t>(static_cast<std::int32_t>(rng() % (1u << 21)) - (1 << 20));
        const std::uint32_t hi = static_cast<std::uint32_t>(last) << shift;  // every entry within the ramp
        std::uint32_t a = static_cast<std::uint32_t>(rng() % (hi + 1)), b = a;
        switch (small ? 0 : rng() % 3) {
            case 0: break;                                                                           // constant
            case 1: b = static_cast<std::uint32_t>(rng() % (hi + 1)); break;                         // anywhere
            default: b = std::min<std::uint32_t>(hi, a + static_cast<std::uint32_t>(rng() % (64u << shift)));  // a few entries
        }
        if (small) a = b = 0;
        acc[1] = a;
        step[1] = n > 1 ? static_cast<std::uint32_t>((static_cast<std::int64_t>(b) - a) / (n - 1)) : 0;
        std::vector<std::uint16_t> z(static_cast<std::size_t>(c1)), z_want;
        std::vector<std::uint8_t> px(static_cast<std::size_t>(2 * c1)), px_want;
        for (int i = 0; i < c1; ++i) {
            z[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(((acc[0] + static_cast<std::uint32_t>(i - c0) * step[0]) >> 14) + (rng() % 2000) - 1000);
            px[static_cast<std::size_t>(2 * i)] = static_cast<std::uint8_t>(rng());
            px[static_cast<std::size_t>(2 * i + 1)] = static_cast<std::uint8_t>(rng());
        }
        z_want = z;
        px_want = px;
        std::uint32_t zs = acc[0], ts = acc[1];
        for (int i = c0; i < c1; ++i, zs += step[0], ts += step[1]) {
            const auto z16 = static_cast<std::uint16_t>(zs >> detail::step_bits);
            if (z16 < z_want[static_cast<std::size_t>(i)]) {
                z_want[static_cast<std::size_t>(i)] = z16;
                std::memcpy(&px_want[static_cast<std::size_t>(2 * i)], &ramp[2 * static_cast<std::size_t>(ts >> shift)], 2);
            }
        }
        // How its groups of 16 take their entries (as the function decides it).
        for (int g = 0; g < n; g += 16) {
            const int count = std::min(16, n - g);
            const std::uint32_t e0 = std::min<std::uint32_t>((acc[1] + static_cast<std::uint32_t>(g) * step[1]) >> shift, static_cast<std::uint32_t>(last));
            const std::uint32_t e1 = std::min<std::uint32_t>((acc[1] + static_cast<std::uint32_t>(g + count - 1) * step[1]) >> shift, static_cast<std::uint32_t>(last));
            const std::uint32_t range = e0 > e1 ? e0 - e1 : e1 - e0;
            if (range < 64 && last >= 63) ++window;
            else if (range == 0) ++broadcast;
            else ++gathered;
        }
        const std::int32_t spans[1][2] = {{c0, c1}};
        const std::uint32_t za = acc[0] - static_cast<std::uint32_t>(c0) * step[0], ta = acc[1] - static_cast<std::uint32_t>(c0) * step[1];
        detail::ramp_rows_rgb565_avx512<shift>(z.data(), c1, px.data(), 2 * c1, 1, spans, za, ta, step, {0, 0}, ramp.data(), last);
        ASSERT_EQ(z, z_want) << "span " << t << ": " << c0 << " to " << c1;
        ASSERT_EQ(px, px_want) << "span " << t << ": " << c0 << " to " << c1;
    }
    std::printf("AVX-512 ramp rows: groups of 16 with their entries permuted %d, gathered %d, broadcast %d\n", window, gathered, broadcast);
    EXPECT_GT(window, 1000);
    EXPECT_GT(gathered, 1000);
    EXPECT_GT(broadcast, 1000);
}
#endif
#endif

// The depth of a vertex comes from one 32-bit division (geometry.hpp): within 4.5 of the exact
// 65535·far·(d − near) / (d·(far − near)) (perspective) or 65535·(d − near) / (far − near) (orthographic):
// numerator and denominator truncated to 16 bits (the denominator at least 2^15) move the ratio by at most
// 2^-14, then the rounding.
TEST(Raster, VertexDepthIsWithinItsBoundOfExact) {
    std::mt19937 rng(19);
    double worst = 0;
    for (bool persp : {true, false}) {
        Projection p;
        p.perspective = persp;
        p.near = q16_16::from_raw(6554);
        p.far = q16_16::from_raw(100 << 16);
        for (int i = 0; i < 100000; ++i) {
            const auto raw = static_cast<std::int32_t>(p.near.raw + static_cast<std::int32_t>(rng() % static_cast<std::uint32_t>(p.far.raw - p.near.raw + 1)));
            const ClipVertex c = to_clip(p, Vec3<q16_16>{{}, {}, q16_16::from_raw(-raw)}, 0);
            const double d = raw, n = p.near.raw, f = p.far.raw;
            const double exact = 65535.0 * (persp ? f * (d - n) / (d * (f - n)) : (d - n) / (f - n));
            const double err = std::fabs(to_screen(p, c, 100, 100).z - exact);
            worst = std::max(worst, err);
            ASSERT_LE(err, 4.5) << raw << (persp ? " perspective" : " orthographic");
        }
    }
    std::printf("vertex depth: worst error %.3f of 65535 over 200000 depths (bound 4.5)\n", worst);
}

// The eye in object space (geometry.hpp object_eye) against the double-precision inverse, for random
// rotations, scales (uneven, mirrored) and translations: the eye within 2^-12 of its distance, or 4 raw units.
TEST(Culling, ObjectEyeIsTheInverseTransformsImageOfTheOrigin) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        double m[3][3], t[3];
        for (auto& row : m)
            for (double& x : row) x = u(rng) * (i % 3 == 0 ? 40 : i % 3 == 1 ? 1 : 0.05);
        for (double& x : t) x = u(rng) * (i % 2 ? 3 : 200);
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) a.m[r][c] = q16_16::from_raw(static_cast<std::int32_t>(std::lround(m[r][c] * 65536)));
        a.t = {q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[0] * 65536))), q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[1] * 65536))),
               q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[2] * 65536)))};
        // The quantised matrix, inverted in double (cofactors over the determinant).
        double q[3][3], qt[3];
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) q[r][c] = a.m[r][c].raw / 65536.0;
            qt[r] = (r == 0 ? a.t.x : r == 1 ? a.t.y : a.t.z).raw / 65536.0;
        }
        double cof[3][3];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                cof[r][c] = q[(r + 1) % 3][(c + 1) % 3] * q[(r + 2) % 3][(c + 2) % 3] - q[(r + 1) % 3][(c + 2) % 3] * q[(r + 2) % 3][(c + 1) % 3];
        const double det = q[0][0] * cof[0][0] + q[0][1] * cof[0][1] + q[0][2] * cof[0][2];
        if (std::fabs(det) < 1e-6) continue;
        double e[3];
        for (int k = 0; k < 3; ++k) e[k] = -(cof[0][k] * qt[0] + cof[1][k] * qt[1] + cof[2][k] * qt[2]) / det;
        const ObjectEye eye = object_eye(a, true);
        ASSERT_EQ(eye.corner, det < 0 ? 1 : -1) << i;
        const double dist = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (dist * 65536 >= std::ldexp(1.0, 30)) continue;  // moved along its ray (see object_eye)
        for (int k = 0; k < 3; ++k) {
            const double got = (det < 0 ? -eye.v[k] : eye.v[k]) * 2 / 65536.0;
            const double err = std::fabs(got - e[k]) * 65536, bound = std::max(4.0, dist * 65536 * std::ldexp(1.0, -12));
            worst = std::max(worst, err / bound);
            ASSERT_LE(err, bound) << i << " " << k << " " << got << " " << e[k];
        }
        // Orthographic: the direction M^-1 ẑ, positive multiple of the adjugate's column (det's sign folded in).
        const ObjectEye dir = object_eye(a, false);
        ASSERT_EQ(dir.corner, 0);
        const double want[3] = {cof[2][0] / det * (det < 0 ? -1 : 1), cof[2][1] / det * (det < 0 ? -1 : 1), cof[2][2] / det * (det < 0 ? -1 : 1)};
        const double dot = want[0] * dir.v[0] + want[1] * dir.v[1] + want[2] * dir.v[2];
        const double len_w = std::sqrt(want[0] * want[0] + want[1] * want[1] + want[2] * want[2]);
        const double len_v = std::sqrt(double(dir.v[0]) * dir.v[0] + double(dir.v[1]) * dir.v[1] + double(dir.v[2]) * dir.v[2]);
        ASSERT_GT(dot / (len_w * len_v), 1 - 1e-6) << i;
    }
    std::printf("object_eye: worst error %.3f of its bound\n", worst);
    // A singular transform: no face faces the eye.
    const ObjectEye none = object_eye(Affine{}, true);
    EXPECT_EQ(none.corner, 0);
    EXPECT_FALSE(none.faces(1 << 30, 0, 0, {q16_16::from_raw(5), q16_16::from_raw(0), q16_16::from_raw(0)}));
}

// The face test is the sign of the floors' sum Σ floor(n_i·d_i / 4) (what row_dot_raw sums, and what the
// size-optimised build calls): the exact-sum form the other builds take must agree everywhere, also where
// the sum is within a few units of zero.
TEST(Culling, FaceTestIsTheFloorsSign) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::int32_t> big(-(1 << 30), 1 << 30), small(-6, 6);
    int near_zero = 0;
    for (int i = 0; i < 400000; ++i) {
        ObjectEye e;
        e.corner = i % 3 - 1;
        for (auto& x : e.v) x = i % 4 == 0 ? small(rng) : big(rng) / 2;
        const std::int32_t n[3] = {i % 5 == 0 ? small(rng) : big(rng), i % 7 == 0 ? small(rng) : big(rng), small(rng)};
        const Vec3<q16_16> p{q16_16::from_raw(i % 4 == 0 ? small(rng) : static_cast<std::int32_t>(rng())), q16_16::from_raw(small(rng)), q16_16::from_raw(big(rng))};
        const std::int32_t d[3] = {e.v[0] + e.corner * (p.x.raw >> 1), e.v[1] + e.corner * (p.y.raw >> 1), e.v[2] + e.corner * (p.z.raw >> 1)};
        const bool want = detail::row_dot_raw(n[0], n[1], n[2], d[0], d[1], d[2], 0, 2) > 0;
        const std::int64_t s = detail::mul_wide(n[0], d[0]) + detail::mul_wide(n[1], d[1]) + detail::mul_wide(n[2], d[2]);
        near_zero += s > 0 && s <= 9;
        ASSERT_EQ(e.faces(n[0], n[1], n[2], p), want) << i << " sum " << s;
    }
    EXPECT_GT(near_zero, 100);  // the cases where the two forms could differ were reached
}

// The face test's shortcut where a 64-bit product is dear (ARMv6-M): the products of the high halves decide
// the sign only where the exact sum has it, at the extremes of the operands' ranges too (|n| = 2^30,
// |d| = 2^31 - 1, the low bits all ones) and near its threshold; and they decide most random faces.
TEST(Culling, RoughDotSignNeverContradictsTheExactSign) {
    std::mt19937 rng(13);
    auto pick_n = [&]() -> std::int32_t {
        switch (rng() % 4) {
            case 0: return (rng() & 1) != 0 ? (1 << 30) : -(1 << 30);
            case 1: return static_cast<std::int32_t>((rng() % (1u << 14)) << 16 | 0xFFFFu) * ((rng() & 1) != 0 ? 1 : -1);
            default: return static_cast<std::int32_t>(rng() % (2u << 30)) - (1 << 30);
        }
    };
    auto pick_d = [&]() -> std::int32_t {
        switch (rng() % 4) {
            case 0: return (rng() & 1) != 0 ? 0x7FFFFFFF : -0x7FFFFFFF;
            case 1: return static_cast<std::int32_t>(rng() | 0xFFFFu);
            default: return static_cast<std::int32_t>(rng());
        }
    };
    int decided = 0, near = 0;
    for (int i = 0; i < 1000000; ++i) {
        std::int32_t n[3], d[3];
        for (int k = 0; k < 3; ++k) {
            n[k] = pick_n();
            d[k] = pick_d();
        }
        if (i % 3 == 1) {  // the rough products' errors at their largest (low bits all ones or zeros), small b
            for (int k = 0; k < 3; ++k) {
                n[k] = static_cast<std::int32_t>(rng() % 256) - 128;
                n[k] = n[k] * (1 << 23) + ((rng() & 1) != 0 ? (1 << 23) - 1 : 0);
                d[k] = (static_cast<std::int32_t>(rng() % 17) - 8) * 512 + ((rng() & 1) != 0 ? 511 : 0);
            }
        } else if (i % 3 == 0) {  // d nearly orthogonal to n: the sums near the shortcut's threshold
            d[2] = 0;
            const std::int64_t partial = detail::mul_wide(n[0], d[0]) + detail::mul_wide(n[1], d[1]);
            if (n[2] != 0) {
                const std::int64_t want = -partial / n[2] + static_cast<std::int64_t>(rng() % (1u << 22)) - (1 << 21);
                if (want > 0x7FFFFFFF || want < -0x7FFFFFFF) continue;
                d[2] = static_cast<std::int32_t>(want);
            }
        }
        const std::int64_t exact = detail::mul_wide(n[0], d[0]) + detail::mul_wide(n[1], d[1]) + detail::mul_wide(n[2], d[2]);
        const int rough = detail::rough_dot_sign(n[0], n[1], n[2], d[0], d[1], d[2]);
        if (rough > 0) {
            ASSERT_GT(exact, 9) << i;
        } else if (rough < 0) {
            ASSERT_LT(exact, 0) << i;
        }
        decided += rough != 0;
        near += rough == 0 && (exact > (std::int64_t{1} << 40) || exact < -(std::int64_t{1} << 40));
    }
    EXPECT_GT(decided, 400000);
    EXPECT_GT(near, 1000);  // sums just inside the threshold were reached, undecided
    std::printf("rough dot sign: %d of 1000000 decided\n", decided);
}

// The face test against the view-space winding it replaces: for random triangles and transforms (uneven
// and mirroring scales, rotations, translations), perspective and orthographic, a face whose view-space
// cross product (from the exactly transformed corners, in double) points towards the eye by a clear margin
// is front, and one pointing away by that margin is not.
TEST(Culling, FaceTestAgreesWithTheViewSpaceWinding) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const bool persp = i % 2 == 0;
        double m[3][3], t[3];
        for (auto& row : m)
            for (double& x : row) x = u(rng) * 2;
        for (double& x : t) x = u(rng) * 5;
        t[2] -= 8;  // the object in front of the eye
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) a.m[r][c] = q16_16::from_raw(static_cast<std::int32_t>(std::lround(m[r][c] * 65536)));
        a.t = {q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[0] * 65536))), q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[1] * 65536))),
               q16_16::from_raw(static_cast<std::int32_t>(std::lround(t[2] * 65536)))};
        Vec3<q16_16> p[3];
        double w[3][3];  // view space, from the quantised transform
        for (int k = 0; k < 3; ++k) {
            const double o[3] = {u(rng), u(rng), u(rng)};
            p[k] = {q16_16::from_raw(static_cast<std::int32_t>(std::lround(o[0] * 65536))), q16_16::from_raw(static_cast<std::int32_t>(std::lround(o[1] * 65536))),
                    q16_16::from_raw(static_cast<std::int32_t>(std::lround(o[2] * 65536)))};
            const double q[3] = {p[k].x.raw / 65536.0, p[k].y.raw / 65536.0, p[k].z.raw / 65536.0};
            for (int r = 0; r < 3; ++r)
                w[k][r] = a.m[r][0].raw / 65536.0 * q[0] + a.m[r][1].raw / 65536.0 * q[1] + a.m[r][2].raw / 65536.0 * q[2] +
                          (r == 0 ? a.t.x : r == 1 ? a.t.y : a.t.z).raw / 65536.0;
        }
        const double e1[3] = {w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]}, e2[3] = {w[2][0] - w[0][0], w[2][1] - w[0][1], w[2][2] - w[0][2]};
        const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len < 1e-3) continue;
        // Towards the eye: n · (0 - P0) > 0 (perspective), n · ẑ > 0 (orthographic), relative to |n|·|P0|.
        const double facing = persp ? -(n[0] * w[0][0] + n[1] * w[0][1] + n[2] * w[0][2]) / (len * std::sqrt(w[0][0] * w[0][0] + w[0][1] * w[0][1] + w[0][2] * w[0][2]))
                                    : n[2] / len;
        if (std::fabs(facing) < 1e-3) continue;
        const Vec3<q2_30> fn = detail::face_normal(p[0], p[1], p[2]);
        const bool front = object_eye(a, persp).faces(fn.x.raw, fn.y.raw, fn.z.raw, p[0]);
        ASSERT_EQ(front, facing > 0) << i << (persp ? " perspective" : " orthographic") << " facing " << facing;
        ++checked;
    }
    EXPECT_GT(checked, 15000);
}

// A mesh without face normals culls exactly the faces it culls with them (each formed as face_normal forms
// MeshView::face_normals), and about half of a random closed-looking cloud of triangles is culled.
TEST(Culling, MeshWithoutFaceNormalsCullsTheSameFaces) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3<q16_16>> pos(300);
    for (auto& p : pos)
        p = {q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)), q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)),
             q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536))};
    std::vector<std::uint16_t> index;
    std::vector<Vec3<q2_30>> normals;
    for (std::size_t t = 0; t < 100; ++t) {
        index.insert(index.end(), {static_cast<std::uint16_t>(3 * t), static_cast<std::uint16_t>(3 * t + 1), static_cast<std::uint16_t>(3 * t + 2)});
        normals.push_back(detail::face_normal(pos[3 * t], pos[3 * t + 1], pos[3 * t + 2]));
    }
    MeshView mesh{pos.data(), static_cast<std::uint16_t>(pos.size()), index.data(), 100};
    for (int i = 0; i < 50; ++i) {
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) a.m[r][c] = q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536));
        a.t = {q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)), q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)),
               q16_16::from_raw(static_cast<std::int32_t>((u(rng) - 6) * 65536))};
        Projection proj;
        proj.perspective = i % 2 == 0;
        auto drawn = [&](const Vec3<q2_30>* face_normals) {
            MeshView m = mesh;
            m.face_normals = face_normals;
            std::vector<VertexScratch> scratch(pos.size());
            std::vector<std::uint32_t> ts;
            for_each_screen_triangle(m, a, proj, true, false, 64, 48, scratch.data(),
                                     [&](std::uint32_t t, const Vec3<q2_30>&, const ClipVertex* const (&)[3], const ScreenVertex (&)[3]) {
                                         if (ts.empty() || ts.back() != t) ts.push_back(t);
                                     });
            return ts;
        };
        const auto with = drawn(normals.data()), without = drawn(nullptr);
        EXPECT_EQ(with, without) << i;
        EXPECT_GT(with.size(), 20u) << i;
        EXPECT_LT(with.size(), 80u) << i;
    }
}

// A UV sphere (sim's uv_sphere order: the north cap, the rings' quads as two triangles, the south cap), radius
// r in q16_16 units, with its face normals.
struct SphereMesh {
    std::vector<Vec3<q16_16>> pos;
    std::vector<std::uint16_t> index;
    std::vector<Vec3<q2_30>> faces;
    MeshView view() const {
        MeshView m{pos.data(), static_cast<std::uint16_t>(pos.size()), index.data(), static_cast<std::uint16_t>(index.size() / 3)};
        m.face_normals = faces.data();
        return m;
    }
};
SphereMesh sphere_mesh(int slices, int stacks, double r) {
    SphereMesh s;
    auto q = [&](double x) { return q16_16::from_raw(static_cast<std::int32_t>(std::lround(x * r))); };
    s.pos.push_back({q(0), q(1), q(0)});
    for (int i = 1; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const double th = M_PI * i / stacks, ph = 2 * M_PI * j / slices;
            s.pos.push_back({q(std::sin(th) * std::cos(ph)), q(std::cos(th)), q(-std::sin(th) * std::sin(ph))});
        }
    s.pos.push_back({q(0), q(-1), q(0)});
    auto ring = [&](int i, int j) { return static_cast<std::uint16_t>(1 + (i - 1) * slices + j % slices); };
    const auto south = static_cast<std::uint16_t>(s.pos.size() - 1);
    for (int j = 0; j < slices; ++j) s.index.insert(s.index.end(), {0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) s.index.insert(s.index.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    for (int j = 0; j < slices; ++j) s.index.insert(s.index.end(), {ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
    for (std::size_t t = 0; t < s.index.size() / 3; ++t)
        s.faces.push_back(detail::face_normal(s.pos[s.index[3 * t]], s.pos[s.index[3 * t + 1]], s.pos[s.index[3 * t + 2]]));
    return s;
}

// The face clusters (face_clusters.hpp) cull a cluster only where faces() finds none of its faces facing the
// eye: random eyes (points, mirrored points and directions, near the mesh and far, of every magnitude
// ObjectEye holds) against a sphere in the benchmark's order, a sphere of huge coordinates, and random soups
// of triangles (whose clusters are incoherent). And on the sphere seen as the benchmark sees it, most of the
// back faces go by clusters (the point of them): measured and printed.
TEST(Culling, FaceClustersCullOnlyBackFaces) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<SphereMesh> meshes = {sphere_mesh(32, 32, 65536), sphere_mesh(13, 7, 65536.0 * 16000)};
    for (int m = 0; m < 3; ++m) {  // soups: random triangles, some small and clustered, some spanning the cloud
        SphereMesh soup;
        for (int t = 0; t < 200; ++t) {
            const double c[3] = {u(rng), u(rng), u(rng)}, size = t % 2 == 0 ? 0.05 : 1;
            for (int k = 0; k < 3; ++k) {
                soup.pos.push_back({q16_16::from_raw(static_cast<std::int32_t>((c[0] + size * u(rng)) * 65536 * (m + 1))),
                                    q16_16::from_raw(static_cast<std::int32_t>((c[1] + size * u(rng)) * 65536 * (m + 1))),
                                    q16_16::from_raw(static_cast<std::int32_t>((c[2] + size * u(rng)) * 65536 * (m + 1)))});
                soup.index.push_back(static_cast<std::uint16_t>(3 * t + k));
            }
            soup.faces.push_back(detail::face_normal(soup.pos[3 * static_cast<std::size_t>(t)], soup.pos[3 * static_cast<std::size_t>(t) + 1],
                                                     soup.pos[3 * static_cast<std::size_t>(t) + 2]));
        }
        meshes.push_back(std::move(soup));
    }
    long culled = 0, culled_faces = 0, clusters_seen = 0;
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        const MeshView mesh = meshes[mi].view();
        std::vector<FaceCluster> clusters(face_cluster_count(mesh.triangle_count));
        face_clusters(mesh, clusters.data());
        for (int i = 0; i < 4000; ++i) {
            ObjectEye e;
            e.corner = i % 3 - 1;
            const double scale = std::ldexp(1.0, 10 + static_cast<int>(rng() % 20));  // 2^10 .. 2^29
            for (auto& x : e.v) x = static_cast<std::int32_t>(u(rng) * scale);
            const ClusterEye ce(e);
            for (std::uint32_t t0 = 0; t0 < mesh.triangle_count; t0 += cluster_triangles) {
                ++clusters_seen;
                if (!ce.turned_away(clusters[t0 / cluster_triangles])) continue;
                ++culled;
                for (std::uint32_t t = t0; t < mesh.triangle_count && t < t0 + cluster_triangles; ++t) {
                    const Vec3<q2_30>& n = mesh.face_normals[t];
                    ASSERT_FALSE(e.faces(n.x.raw, n.y.raw, n.z.raw, mesh.corner_position(t, 0))) << "mesh " << mi << " eye " << i << " face " << t;
                    ++culled_faces;
                }
            }
        }
    }
    EXPECT_GT(culled, clusters_seen / 10);  // (the bound is not vacuous)
    // The benchmark's view: the unit sphere from 1.55 away (object_eye of the turntable's poses).
    const SphereMesh& sphere = meshes[0];
    const MeshView mesh = sphere.view();
    std::vector<FaceCluster> clusters(face_cluster_count(mesh.triangle_count));
    face_clusters(mesh, clusters.data());
    int back = 0, by_clusters = 0;
    for (int f = 0; f < 8; ++f) {
        const double a = 2 * f * M_PI / 180, b = 20 * M_PI / 180;
        Affine pose;  // Rx(b)·Ry(a), then 1.55 away along -z
        const double ry[3][3] = {{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}};
        const double rx[3][3] = {{1, 0, 0}, {0, std::cos(b), -std::sin(b)}, {0, std::sin(b), std::cos(b)}};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                double x = 0;
                for (int k = 0; k < 3; ++k) x += rx[r][k] * ry[k][c];
                pose.m[r][c] = q16_16::from_raw(static_cast<std::int32_t>(std::lround(x * 65536)));
            }
        pose.t = {q16_16::from_raw(0), q16_16::from_raw(0), q16_16::from_raw(static_cast<std::int32_t>(-1.55 * 65536))};
        const ObjectEye e = object_eye(pose, true);
        const ClusterEye ce(e);
        for (std::uint32_t t = 0; t < mesh.triangle_count; ++t) {
            const Vec3<q2_30>& n = mesh.face_normals[t];
            back += !e.faces(n.x.raw, n.y.raw, n.z.raw, mesh.corner_position(t, 0));
            by_clusters += ce.turned_away(clusters[t / cluster_triangles]);
        }
    }
    std::printf("face clusters: %ld of %ld random clusters culled (%ld faces); the benchmark sphere: %d of its %d back faces by clusters\n",
                culled, clusters_seen, culled_faces, by_clusters, back);
    EXPECT_GT(by_clusters * 10, back * 7);  // most of them
}

// Drawing with the mesh's face clusters hands on the same triangles as drawing without: the sphere under
// random poses (perspective, orthographic, mirrored), whole and in bands (the bands noted by the first).
TEST(Culling, FaceClustersDrawTheSameTriangles) {
    std::mt19937 rng(43);
    std::uniform_real_distribution<double> u(-1, 1);
    const SphereMesh sphere = sphere_mesh(24, 16, 65536);
    const MeshView mesh = sphere.view();
    std::vector<FaceCluster> clusters(face_cluster_count(mesh.triangle_count));
    face_clusters(mesh, clusters.data());
    std::size_t drawn_total = 0;
    for (int i = 0; i < 60; ++i) {
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) a.m[r][c] = q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536));
        a.t = {q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)), q16_16::from_raw(static_cast<std::int32_t>(u(rng) * 65536)),
               q16_16::from_raw(static_cast<std::int32_t>((u(rng) - 5) * 65536))};
        Projection proj;
        proj.perspective = i % 2 == 0;
        const ObjectEye eye = object_eye(a, proj.perspective);
        auto drawn = [&](const FaceCluster* c, int row_begin, int row_end, TriangleBands* bands, bool ready, std::vector<VertexScratch>& scratch) {
            std::vector<std::uint32_t> ts;
            for_each_screen_triangle(mesh, a, proj, true, false, 64, 48, scratch.data(),
                                     [&](std::uint32_t t, const Vec3<q2_30>&, const ClipVertex* const (&)[3], const ScreenVertex (&)[3]) {
                                         if (ts.empty() || ts.back() != t) ts.push_back(t);
                                     },
                                     ready, row_begin, row_end, bands, &eye, c);
            return ts;
        };
        std::vector<VertexScratch> s1(sphere.pos.size()), s2(sphere.pos.size());
        std::vector<TriangleBands> b1(mesh.triangle_count), b2(mesh.triangle_count);
        const auto with = drawn(clusters.data(), 0, 24, b1.data(), false, s1), without = drawn(nullptr, 0, 24, b2.data(), false, s2);
        EXPECT_EQ(with, without) << i;
        drawn_total += with.size();
        const auto with_later = drawn(clusters.data(), 24, 48, b1.data(), true, s1), without_later = drawn(nullptr, 24, 48, b2.data(), true, s2);
        EXPECT_EQ(with_later, without_later) << i;
        drawn_total += with_later.size();
        for (std::uint32_t t = 0; t < mesh.triangle_count; ++t) {
            EXPECT_EQ(b1[t].first, b2[t].first) << i << " " << t;
            EXPECT_EQ(b1[t].last, b2[t].last) << i << " " << t;
        }
    }
    EXPECT_GT(drawn_total, 60u * 50);  // (faces were drawn: some 100 of the 384 per pose)
}

// A front face nearly edge-on can come out reversed once its vertices are snapped to sub-pixels (the face
// test is exact in object space; snapping moves each vertex by up to half a sub-pixel). Such a face is still
// handed to the rasterizer, and it covers the pixels of its snapped triangle whichever the winding: the
// same fragments as with two vertices swapped. Its swapped twin (a back face) is never drawn with it. The
// slivers here are random: the reversed case has to be reached many times, and to cover pixels.
TEST(Culling, FrontFaceReversedBySnappingIsDrawnInThatWinding) {
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> u(-0.8, 0.8), off(-3, 3);
    Projection proj;
    proj.perspective = false;
    Affine identity;
    for (int k = 0; k < 3; ++k) identity.m[k][k] = q16_16::one();
    identity.t.z = q16_16::from_raw(-3 << 16);
    auto q = [](double x) { return q16_16::from_raw(static_cast<std::int32_t>(std::lround(x * 65536))); };
    auto fragments = [](const ScreenVertex (&s)[3]) {
        std::vector<std::uint16_t> depth(64 * 48, 0xFFFF);
        std::vector<int> at;
        rasterize(s, 64, 48, depth.data(), [&](const Fragment& f) { at.push_back(f.y * 64 + f.x); });
        std::sort(at.begin(), at.end());
        return at;
    };
    int front_sign = 0;  // the snapped winding of plain front faces, from a large one
    int reversed = 0, reversed_pixels = 0, front = 0;
    for (int i = -1; i < 40000; ++i) {
        Vec3<q16_16> pos[3];
        if (i < 0) {
            pos[0] = {q(-0.5), q(-0.5), q(0)};
            pos[1] = {q(0.5), q(-0.5), q(0)};
            pos[2] = {q(0), q(0.5), q(0)};
        } else {
            // p2 near the line p0 p1 in screen terms: within a few sub-pixels (1 / 512 of a unit across the
            // 64-pixel width), at a different depth so that the face is nearly edge-on.
            const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng), t = (u(rng) + 0.8) / 1.6;
            const double len = std::hypot(x1 - x0, y1 - y0);
            if (len < 0.05) continue;
            const double d = off(rng) / 512;
            pos[0] = {q(x0), q(y0), q(u(rng))};
            pos[1] = {q(x1), q(y1), q(u(rng))};
            pos[2] = {q(x0 + t * (x1 - x0) - d * (y1 - y0) / len), q(y0 + t * (y1 - y0) + d * (x1 - x0) / len), q(u(rng))};
        }
        std::uint16_t index[2][3] = {{0, 1, 2}, {0, 2, 1}};
        bool emitted[2] = {false, false};
        for (int w = 0; w < 2; ++w) {
            MeshView mesh{pos, 3, index[w], 1};
            VertexScratch scratch[3];
            for_each_screen_triangle(mesh, identity, proj, true, false, 64, 48, scratch,
                                     [&](std::uint32_t, const Vec3<q2_30>&, const ClipVertex* const (&)[3], const ScreenVertex (&s)[3]) {
                emitted[w] = true;
                const std::int64_t area = detail::measure(s).area_signed;
                if (i < 0) {
                    front_sign = area > 0 ? 1 : -1;
                    return;
                }
                ++front;
                const ScreenVertex swapped[3] = {s[0], s[2], s[1]};
                const auto a = fragments(s), b = fragments(swapped);
                ASSERT_EQ(a, b) << i;
                if (area != 0 && (area > 0 ? 1 : -1) != front_sign) {
                    ++reversed;
                    reversed_pixels += static_cast<int>(a.size());
                }
            });
        }
        ASSERT_FALSE(emitted[0] && emitted[1]) << i << ": a face and its reverse both drawn";
    }
    ASSERT_NE(front_sign, 0);
    std::printf("slivers: %d front faces drawn, %d of them reversed by snapping, covering %d pixels\n", front, reversed, reversed_pixels);
    EXPECT_GT(reversed, 500);
    EXPECT_GT(reversed_pixels, 100);
}
