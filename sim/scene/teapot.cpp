// sim/scene/teapot.cpp — the built-in Utah teapot: Newell's bicubic Bézier patches, tessellated.
//
// The patch data is not in this repository (no third-party data is): it is read at run time, by default from
// the file of Debian's package inventor-data (.ci/install-deps installs it), which holds Newell's patches, 32
// with the bottom (rim, body, lid, handle, spout, bottom), as single-span NURBS surfaces, y up, spout toward
// +x; see inventor.cpp for the format.
//
// Conventions
//   - Each patch becomes segments × segments quads at equal parameter steps (u, v = i / segments), evaluated in
//     double precision in the cubic Bernstein basis; a quad is split along its diagonal from (u, v) to
//     (u + 1/s, v + 1/s).
//   - Triangles are counter-clockwise seen from a patch's front, the side ∂P/∂u × ∂P/∂v points to (Inventor's
//     convention): the outside, for Newell's patches.
//   - Welding, along seams only: where two patch sides have the same s + 1 points (in the same or the opposite
//     order), they share vertices, so the normal estimator averages across the seam; a side that collapses
//     to one point is one vertex. Points are the same when within 1e-6 of the model's size in every
//     coordinate, which absorbs the file's single-precision rounding (two patches may store a seam's control
//     points a few ulps apart); grid points that do not coincide are over 300 times that far apart, even at 32
//     segments. A welded vertex sits at its first point (patches in file order, each row by row). Points
//     that merely touch are not welded: the handle's lower end touches the body in one point, and joining
//     them there would make a vertex shared by two surfaces and mix their normals.
//   - Degenerate triangles are dropped: those with two corners welded into one vertex, where a patch edge
//     collapses to a point (the top of the lid's knob, the centre of the bottom).
//   - Placement: the bounding box of the control points, which contains the surface, is centred at the origin
//     and scaled uniformly so that its longest side is 2: the teapot fits in [-1, 1]³ like the unit sphere.
//   - No normals: the core estimates them from the mesh (a patch's derivatives vanish at a collapsed edge).
// Debian's teapot has 32·s² + 4·s + 2 vertices and 64·s² − 8·s triangles at s segments, in four parts (body
// with rim and bottom, lid, handle, spout). s ≥ 2: at 1 segment the two halves of the handle and of the spout
// would share their four corners and fold flat.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "glint_sim/scene.hpp"
#include "inventor.hpp"

namespace glint::sim {
namespace {

std::array<double, 4> bernstein(double t) {
    const double s = 1 - t;
    return {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
}

bool near(const Real3& a, const Real3& b, double tol) {
    return std::fabs(a[0] - b[0]) <= tol && std::fabs(a[1] - b[1]) <= tol && std::fabs(a[2] - b[2]) <= tol;
}

// Points found by position: a hash of cells of size tol (by floor, so that two points within tol of each
// other lie in the same or neighbouring cells).
class CellIndex {
public:
    explicit CellIndex(double tol) : tol_(tol) {}

    void add(const Real3& p, std::size_t value) { cells_.emplace(key(cell(p)), value); }

    // Calls f(value) for everything added at a point that may be within tol of p (f checks).
    template <class F>
    void near_by(const Real3& p, F&& f) const {
        const Cell c = cell(p);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    const auto range = cells_.equal_range(key({c[0] + dx, c[1] + dy, c[2] + dz}));
                    for (auto it = range.first; it != range.second; ++it) f(it->second);
                }
    }

private:
    using Cell = std::array<long long, 3>;
    Cell cell(const Real3& p) const {
        return {std::llround(std::floor(p[0] / tol_)), std::llround(std::floor(p[1] / tol_)),
                std::llround(std::floor(p[2] / tol_))};
    }
    static std::uint64_t key(const Cell& c) {
        // Points are in [-1, 1] and tol is 2e-6: a cell index fits in 21 bits. (A collision only costs a check.)
        auto part = [](long long v) { return static_cast<std::uint64_t>(v + (1LL << 20)) & 0x1FFFFF; };
        return part(c[0]) | (part(c[1]) << 21) | (part(c[2]) << 42);
    }
    double tol_;
    std::unordered_multimap<std::uint64_t, std::size_t> cells_;
};

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : parent_(n) {
        for (std::size_t i = 0; i < n; ++i) parent_[i] = i;
    }
    std::size_t root(std::size_t i) {
        while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
        return i;
    }
    void join(std::size_t a, std::size_t b) { parent_[root(b)] = root(a); }

private:
    std::vector<std::size_t> parent_;
};

}  // namespace

MeshData teapot(int segments, const std::string& patch_file) {
    if (segments < 2) throw std::invalid_argument("teapot: segments must be >= 2");
    std::vector<detail::BezierPatch> patches;
    try {
        patches = detail::read_inventor_patches(patch_file);
    } catch (const std::runtime_error& e) {
        std::string message = std::string("teapot: ") + e.what();
        if (message.ends_with(": no such file"))
            message += std::string(" (Newell's patches come with Debian's package inventor-data, as ") +
                       teapot_patches_path + ": apt-get install inventor-data)";
        throw std::runtime_error(message);
    }
    const long long s = segments, n = static_cast<long long>(patches.size());
    constexpr long long limit = std::numeric_limits<std::uint32_t>::max();
    if (n * (s + 1) * (s + 1) > limit || n * 2 * s * s > limit)
        throw std::invalid_argument("teapot: too many vertices or triangles for 32-bit indices");

    // Placement from the control points, so that it does not depend on the number of segments.
    Real3 lo{}, hi{};
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (const auto& p : patches)
        for (const Real3& q : p)
            for (std::size_t k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], q[k]);
                hi[k] = std::max(hi[k], q[k]);
            }
    const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    if (!(longest > 0)) throw std::runtime_error("teapot: the patch file's control points all coincide");
    const double scale = 2 / longest;
    const Real3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};

    std::vector<std::array<double, 4>> basis;
    for (long long i = 0; i <= s; ++i) basis.push_back(bernstein(static_cast<double>(i) / static_cast<double>(s)));

    // Every patch's grid: point (patch, iv, iu) at index patch·(s+1)² + iv·(s+1) + iu.
    const std::size_t row = static_cast<std::size_t>(s + 1), per_patch = row * row;
    std::vector<Real3> points;
    points.reserve(patches.size() * per_patch);
    for (const auto& p : patches) {
        detail::BezierPatch cp{};
        for (std::size_t i = 0; i < 16; ++i)
            for (std::size_t k = 0; k < 3; ++k) cp[i][k] = (p[i][k] - centre[k]) * scale;
        for (const auto& bv : basis)
            for (const auto& bu : basis) {
                Real3 q{0, 0, 0};
                for (std::size_t v = 0; v < 4; ++v)
                    for (std::size_t u = 0; u < 4; ++u)
                        for (std::size_t k = 0; k < 3; ++k) q[k] += bv[v] * bu[u] * cp[4 * v + u][k];
                points.push_back(q);
            }
    }

    // The four sides of every patch, as the indices of their s + 1 points.
    std::vector<std::vector<std::size_t>> sides;
    for (std::size_t p = 0; p < patches.size(); ++p)
        for (int side = 0; side < 4; ++side) {
            std::vector<std::size_t> ids;
            for (std::size_t i = 0; i < row; ++i) {
                const std::size_t iu = side == 0 ? i : side == 1 ? row - 1 : side == 2 ? i : 0;
                const std::size_t iv = side == 0 ? 0 : side == 1 ? i : side == 2 ? row - 1 : i;
                ids.push_back(p * per_patch + iv * row + iu);
            }
            sides.push_back(std::move(ids));
        }

    // Weld along seams only: two sides whose points coincide pairwise, in the same or the opposite order, and
    // a side that collapses to one point. Points that merely touch stay apart.
    const double tol = 1e-6 * 2;  // 1e-6 of the model's size, which is 2 after scaling
    UnionFind weld(points.size());
    CellIndex starts(tol);
    for (std::size_t e = 0; e < sides.size(); ++e) {
        const auto& ids = sides[e];
        if (std::all_of(ids.begin(), ids.end(), [&](std::size_t i) { return near(points[i], points[ids[0]], tol); }))
            for (const std::size_t i : ids) weld.join(ids[0], i);
        starts.add(points[ids.front()], e);
    }
    for (std::size_t e = 0; e < sides.size(); ++e) {
        const auto& a = sides[e];
        for (const bool reversed : {false, true})
            starts.near_by(points[reversed ? a.back() : a.front()], [&](std::size_t f) {
                if (f == e) return;
                const auto& b = sides[f];
                for (std::size_t i = 0; i < row; ++i)
                    if (!near(points[reversed ? a[row - 1 - i] : a[i]], points[b[i]], tol)) return;
                for (std::size_t i = 0; i < row; ++i) weld.join(reversed ? a[row - 1 - i] : a[i], b[i]);
            });
    }

    // A vertex per welded set, at its first point in grid order.
    MeshData m;
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> of_root(points.size(), none), vertex(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::uint32_t& v = of_root[weld.root(i)];
        if (v == none) {
            v = static_cast<std::uint32_t>(m.positions.size());
            m.positions.push_back(points[i]);
        }
        vertex[i] = v;
    }
    for (std::size_t p = 0; p < patches.size(); ++p) {
        auto at = [&](std::size_t iu, std::size_t iv) { return vertex[p * per_patch + iv * row + iu]; };
        for (std::size_t iv = 0; iv + 1 < row; ++iv)
            for (std::size_t iu = 0; iu + 1 < row; ++iu) {
                // a → b along u, a → c along v: (a, b, d) and (a, d, c) turn from ∂P/∂u toward ∂P/∂v.
                const std::uint32_t a = at(iu, iv), b = at(iu + 1, iv), c = at(iu, iv + 1), d = at(iu + 1, iv + 1);
                for (const std::array<std::uint32_t, 3>& t :
                     {std::array<std::uint32_t, 3>{a, b, d}, std::array<std::uint32_t, 3>{a, d, c}})
                    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) m.triangles.push_back(t);
            }
    }
    return m;
}

}  // namespace glint::sim
