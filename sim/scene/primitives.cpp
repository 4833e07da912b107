// sim/scene/primitives.cpp — the built-in meshes made by formula: UV sphere, cube, torus, plane (the teapot,
// made from patch data, is in teapot.cpp).
//
// Every triangle is counter-clockwise seen from outside (from +y for the plane). Positions are computed in
// double precision from exact turn fractions: angles are reduced to the first half-quadrant with integer
// arithmetic before sin/cos are called, so quarter turns give exact 0 and ±1 and mirrored vertices are exact
// mirrors (the sphere's equator lies exactly at y = 0, its rings are symmetric about it).
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "glint_sim/scene.hpp"

namespace glint::sim {
namespace {

struct SinCos {
    double s, c;
};

// sin and cos of the angle 2π·k/n (n > 0), symmetric and exact at multiples of a quarter turn.
SinCos sincos_turn(long long k, long long n) {
    k %= n;
    if (k < 0) k += n;
    const long long q = (4 * k) / n;    // quadrant
    const long long r = 4 * k - q * n;  // angle within the quadrant = (π/2)·r/n, r in [0, n)
    double s = 0, c = 1;
    const double quarter = std::numbers::pi / 2;
    if (2 * r == n) {
        // Half a quadrant: sin = cos (std::sin and std::cos may differ in the last bit there).
        s = c = std::sqrt(0.5);
    } else if (2 * r < n) {
        const double a = quarter * static_cast<double>(r) / static_cast<double>(n);
        s = std::sin(a);
        c = std::cos(a);
    } else {
        const double a = quarter * static_cast<double>(n - r) / static_cast<double>(n);
        s = std::cos(a);
        c = std::sin(a);
    }
    SinCos out{};
    switch (q) {
        case 0:
            out = {s, c};
            break;
        case 1:
            out = {c, -s};
            break;
        case 2:
            out = {-s, -c};
            break;
        default:
            out = {-c, s};
            break;
    }
    out.s += 0.0;  // no negative zeros
    out.c += 0.0;
    return out;
}

void require(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
}

// Meshes index with 32 bits; the renderer's own 16-bit limit is checked where scenes are loaded.
void require_fits(long long vertices, long long triangles, const char* who) {
    constexpr long long limit = std::numeric_limits<std::uint32_t>::max();
    if (vertices > limit || triangles > limit)
        throw std::invalid_argument(std::string(who) + ": too many vertices or triangles for 32-bit indices");
}

std::uint32_t u32(long long i) { return static_cast<std::uint32_t>(i); }

// Two triangles per cell of an ni x nj grid of vertices at(i, j) (i < ni, j < nj; at wraps where the grid
// closes), counter-clockwise when at(i + 1, j) lies counter-clockwise of at(i, j + 1) seen from the front.
template <typename At>
void add_grid(MeshData& m, long long ni, long long nj, At at) {
    m.triangles.reserve(m.triangles.size() + static_cast<std::size_t>(2 * ni * nj));
    for (long long i = 0; i < ni; ++i) {
        for (long long j = 0; j < nj; ++j) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
            m.triangles.push_back({a, b, c});
            m.triangles.push_back({b, d, c});
        }
    }
}

}  // namespace

MeshData uv_sphere(int slices, int stacks, double radius) {
    require(slices >= 3, "uv_sphere: slices must be >= 3");
    require(stacks >= 2, "uv_sphere: stacks must be >= 2");
    require(std::isfinite(radius) && radius > 0, "uv_sphere: radius must be finite and > 0");
    const long long sl = slices, st = stacks;
    const long long vertex_count = 2 + (st - 1) * sl;
    require_fits(vertex_count, 2 * sl * (st - 1), "uv_sphere");

    MeshData m;
    m.positions.reserve(static_cast<std::size_t>(vertex_count));
    // Vertex 0 is the north pole (+y), then rings i = 1 .. stacks-1 from north to south (polar angle
    // θ = π·i/stacks), each with slices vertices at azimuth φ = 2π·j/slices (x = sin θ cos φ, z = −sin θ sin φ);
    // the south pole is last. No vertex is duplicated at the seam φ = 0.
    m.positions.push_back({0, radius, 0});
    for (long long i = 1; i < st; ++i) {
        const SinCos polar = sincos_turn(i, 2 * st);
        for (long long j = 0; j < sl; ++j) {
            const SinCos az = sincos_turn(j, sl);
            m.positions.push_back({radius * polar.s * az.c, radius * polar.c, (radius * polar.s * -az.s) + 0.0});
        }
    }
    m.positions.push_back({0, -radius, 0});

    auto ring = [&](long long i, long long j) { return u32(1 + (i - 1) * sl + (j % sl)); };
    const std::uint32_t south = u32(vertex_count - 1);
    m.triangles.reserve(static_cast<std::size_t>(2 * sl * (st - 1)));
    for (long long j = 0; j < sl; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    for (long long i = 1; i + 1 < st; ++i) {
        for (long long j = 0; j < sl; ++j) {
            const std::uint32_t a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j), d = ring(i + 1, j + 1);
            m.triangles.push_back({a, c, d});
            m.triangles.push_back({a, d, b});
        }
    }
    for (long long j = 0; j < sl; ++j) m.triangles.push_back({ring(st - 1, j), south, ring(st - 1, j + 1)});

    m.normals.reserve(m.positions.size());
    for (const Real3& p : m.positions) m.normals.push_back({p[0] / radius, p[1] / radius, p[2] / radius});
    return m;
}

MeshData cube(double size) {
    require(std::isfinite(size) && size > 0, "cube: size must be finite and > 0");
    const double h = size / 2;
    MeshData m;
    // Vertex i has x = +h if bit 0 is set, y = +h if bit 1, z = +h if bit 2 (else −h). Shared by its three
    // faces on purpose; no normals (a crease angle in the normal estimator keeps the faces flat).
    for (int i = 0; i < 8; ++i) m.positions.push_back({(i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h});
    // Each face as a quad counter-clockwise seen from outside, split along its first diagonal.
    constexpr std::uint32_t faces[6][4] = {
        {1, 3, 7, 5},  // +x
        {0, 4, 6, 2},  // -x
        {2, 6, 7, 3},  // +y
        {0, 1, 5, 4},  // -y
        {4, 5, 7, 6},  // +z
        {0, 2, 3, 1},  // -z
    };
    for (const auto& f : faces) {
        m.triangles.push_back({f[0], f[1], f[2]});
        m.triangles.push_back({f[0], f[2], f[3]});
    }
    return m;
}

MeshData torus(double major, double minor, int major_segments, int minor_segments) {
    require(std::isfinite(major) && std::isfinite(minor) && minor > 0 && major > minor,
            "torus: radii must be finite with 0 < minor < major");
    require(major_segments >= 3, "torus: major_segments must be >= 3");
    require(minor_segments >= 3, "torus: minor_segments must be >= 3");
    const long long M = major_segments, n = minor_segments;
    require_fits(M * n, 2 * M * n, "torus");

    MeshData m;
    m.positions.reserve(static_cast<std::size_t>(M * n));
    m.normals.reserve(static_cast<std::size_t>(M * n));
    // Around the y axis: vertex i·minor_segments + j sits at angle u = 2π·i/major_segments about y (the tube's
    // centre at (major cos u, 0, −major sin u)) and angle v = 2π·j/minor_segments around the tube (v = 0 outermost,
    // v = π/2 on top). Normal = (cos v cos u, sin v, −cos v sin u). No seam duplication.
    for (long long i = 0; i < M; ++i) {
        const SinCos u = sincos_turn(i, M);
        for (long long j = 0; j < n; ++j) {
            const SinCos v = sincos_turn(j, n);
            const double rho = major + minor * v.c;
            m.positions.push_back({rho * u.c, minor * v.s, (rho * -u.s) + 0.0});
            m.normals.push_back({v.c * u.c, v.s, (v.c * -u.s) + 0.0});
        }
    }
    add_grid(m, M, n, [&](long long i, long long j) { return u32((i % M) * n + (j % n)); });
    return m;
}

MeshData plane(double width, double depth, int segments_x, int segments_z) {
    require(std::isfinite(width) && width > 0, "plane: width must be finite and > 0");
    require(std::isfinite(depth) && depth > 0, "plane: depth must be finite and > 0");
    require(segments_x >= 1 && segments_z >= 1, "plane: segments must be >= 1");
    const long long sx = segments_x, sz = segments_z;
    require_fits((sx + 1) * (sz + 1), 2 * sx * sz, "plane");

    MeshData m;
    // In the xz plane, centred at the origin, facing +y: vertex k·(segments_x + 1) + i at
    // x = width·(i/segments_x − 1/2), z = depth·(k/segments_z − 1/2).
    m.positions.reserve(static_cast<std::size_t>((sx + 1) * (sz + 1)));
    for (long long k = 0; k <= sz; ++k) {
        const double z = depth * static_cast<double>(2 * k - sz) / static_cast<double>(2 * sz);
        for (long long i = 0; i <= sx; ++i) {
            const double x = width * static_cast<double>(2 * i - sx) / static_cast<double>(2 * sx);
            m.positions.push_back({x + 0.0, 0, z + 0.0});
        }
    }
    m.normals.assign(m.positions.size(), Real3{0, 1, 0});
    add_grid(m, sz, sx, [&](long long k, long long i) { return u32(k * (sx + 1) + i); });
    return m;
}

}  // namespace glint::sim
