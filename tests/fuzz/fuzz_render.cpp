// tests/fuzz/fuzz_render.cpp — the fixed-point core (glint::render<all_features>, firmware/include/glint/) on
// random meshes, transforms, projections, lights and materials.
//
// The bytes decode into one object: 3 to 12 vertices with arbitrary q16_16 positions (small, huge, tiny,
// the format's extremes), 1 to 8 triangles over them, normals (none, per vertex, per corner, or estimated by
// glint::estimate_normals; unit, zero, arbitrary q2_30, or opposite), a model-view transform and normal matrix,
// a perspective or orthographic projection, 1 to 8 lights of every kind, a material, a pixel format and a
// 64 x 48 target with or without a z-buffer. The object is drawn in each shading mode, once whole and once in
// bands of 16 rows (render.hpp: "the bands together equal the frame drawn whole"), into buffers of exactly
// the target's size, so that a write outside the frame or outside a band is a sanitizer report.
//
// Everything stays inside what the core's headers promise to handle (the preconditions are not checked at run
// time, so breaking one would be the harness's bug, not the core's):
//   - triangle indices below vertex_count, normal_index below the normals' count (mesh.hpp);
//   - Projection: sx, sy > 0 (f/aspect, f, or 2/extent of the view volume: geometry.hpp), 0 < near < far;
//   - directions of directional lights and spot axes are unit vectors (light.hpp), made by glint::normalize;
//     cutoff_chord in [0, sqrt 2]; falloff and shininess tables for exponents in [1, 1e6] (power_table.hpp);
//   - ka, kd, ks in [0, 1] (material.hpp); intensities, attenuation coefficients, light positions: any value of
//     their formats; LightSet::count <= its capacity;
//   - the frame at most 4096 pixels wide (geometry.hpp's guard band bound): here 64 x 48; the depth buffer
//     cleared to 0xFFFF; one scratch entry per vertex.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "glint/normals.hpp"
#include "glint/pixel_format.hpp"
#include "glint/power_table.hpp"
#include "glint/render.hpp"

using namespace glint;
using glint_fuzz::Bytes;

namespace {

constexpr int W = 64, H = 48, band_rows = 16;
constexpr int max_lights = 8;
constexpr std::int32_t sqrt2_q30 = 1518500249;  // floor(sqrt(2) · 2^30): the largest cutoff chord

// Found by this target (tests/fuzz/README.md, "Found"): with a near plane a few q16_16 units from the eye,
// clipping could round a new vertex to w = d = 0, which render() divides by for perspective-correct
// interpolation: SIGFPE, regressions/render/near_clip_w_zero.bin. Fixed in geometry.hpp (clip_triangle puts
// the new vertex on the plane exactly), so near starts at 1 raw unit and the regression input covers it.
#ifndef GLINT_FUZZ_NEAR_FLOOR
#define GLINT_FUZZ_NEAR_FLOOR 1
#endif
constexpr std::int64_t near_floor = GLINT_FUZZ_NEAR_FLOOR;

template <typename T>
T fixed_of(double v) {  // nearest, saturated (the harness's own run-time conversion)
    const double scaled = std::floor(v * std::ldexp(1.0, T::frac_bits) + 0.5);
    const double lo = static_cast<double>(std::numeric_limits<typename T::rep>::min());
    const double hi = static_cast<double>(std::numeric_limits<typename T::rep>::max());
    if (!(scaled >= lo)) return T::min();
    if (scaled > hi) return T::max();
    return T::from_raw(static_cast<typename T::rep>(scaled));
}

// Tables for a few exponents, made once; others are made per input.
const PowerTable<>& known_table(unsigned i) {
    static const std::array<PowerTable<>, 8> tables = {
        detail::make_power_table<128>(1.0),  detail::make_power_table<128>(1.5),   detail::make_power_table<128>(2.0),
        detail::make_power_table<128>(8.0),  detail::make_power_table<128>(32.0),  detail::make_power_table<128>(128.0),
        detail::make_power_table<128>(1e3),  detail::make_power_table<128>(1e6)};
    return tables[i % tables.size()];
}

// A power table: none (nullptr), a known exponent, or n = 10^(6·u) for u in [0, 1] (so n in [1, 1e6]).
const PowerTable<>* table(Bytes& in, std::vector<PowerTable<>>& fresh) {
    switch (in.below(3)) {
        case 0:
            return nullptr;
        case 1:
            return &known_table(in.u8());
        default: {
            const double n = std::pow(10.0, 6.0 * in.u16() / 65535.0);
            fresh.push_back(detail::make_power_table<128>(n < 1 ? 1 : (n > 1e6 ? 1e6 : n)));
            return &fresh.back();
        }
    }
}

// A q16_16 coordinate: mostly within a few units, sometimes huge, tiny or the format's extremes.
std::int32_t coordinate(Bytes& in) {
    static constexpr std::int32_t extremes[] = {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(),
                                                0, 1, -1, std::numeric_limits<std::int32_t>::min() + 1, 1 << 30, -(1 << 30),
                                                1 << 16, -(1 << 16), (1 << 15) - 1, 32767 << 16};
    switch (in.below(8)) {
        case 0:
        case 1:
        case 2:
        case 3:
            return in.i16() * 4;  // within ±2 units
        case 4:
            return in.i32();
        case 5:
            return extremes[in.below(sizeof extremes / sizeof extremes[0])];
        case 6:
            return static_cast<std::int8_t>(in.u8());  // a few 2^-16
        default:
            return in.i16() * 32768;  // within ±32768 units
    }
}

Vec3<q16_16> position(Bytes& in) {
    const std::int32_t x = coordinate(in), y = coordinate(in), z = coordinate(in);
    return {q16_16::from_raw(x), q16_16::from_raw(y), q16_16::from_raw(z)};
}

// A unit vector (glint::normalize of a random non-zero one).
Vec3<q2_30> unit(Bytes& in) {
    const std::int32_t x = in.i32() >> in.below(31), y = in.i32() >> in.below(31), z = in.i32() >> in.below(31);
    Vec3<q2_30> v{q2_30::from_raw(x), q2_30::from_raw(y), q2_30::from_raw(z)};
    if (is_zero(v)) v.z = q2_30::one();
    return normalize(v);
}

Vec3<q2_30> normal(Bytes& in, const Vec3<q2_30>& previous) {
    switch (in.below(6)) {
        case 3:
            return {};  // zero length
        case 4: {
            const std::int32_t x = in.i32(), y = in.i32(), z = in.i32();
            return {q2_30::from_raw(x), q2_30::from_raw(y), q2_30::from_raw(z)};  // any q2_30, |n| up to 2√3
        }
        case 5:
            return -previous;  // opposite
        default:
            return unit(in);
    }
}

struct Case {
    std::vector<Vec3<q16_16>> positions;
    std::vector<std::uint16_t> index;
    std::vector<Vec3<q2_30>> normals;
    std::vector<std::uint16_t> normal_index;
    std::vector<PowerTable<>> tables;  // made for this input (reserved: pointers into it stay valid)
    Material material;
    LightSet<max_lights> lights;
    Projection projection;
    RenderObject object;
    bool depth = true;
    unsigned format = 0;
};

Affine model_view(Bytes& in) {
    Affine a;
    for (int i = 0; i < 3; ++i) a.m[i][i] = q16_16::one();
    switch (in.below(4)) {
        case 0: {  // the object a few units in front of the eye
            const std::int16_t dx = in.i16(), dy = in.i16(), dz = in.i16();
            a.t = {q16_16::from_raw(dx * 2), q16_16::from_raw(dy * 2), q16_16::from_raw(-3 * 65536 + dz * 2)};
            break;
        }
        case 1: {  // rotated and scaled uniformly by 10^[-2, 2], 1 to 65 units away
            const double pi = 3.14159265358979323846;
            const double ax = in.u16() * (2 * pi / 65536), ay = in.u16() * (2 * pi / 65536), az = in.u16() * (2 * pi / 65536);
            const double s = std::pow(10.0, 4.0 * in.u8() / 255.0 - 2.0);
            const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay), cz = std::cos(az), sz = std::sin(az);
            const double r[3][3] = {{cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz},
                                    {cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz},
                                    {-sy, sx * cy, cx * cy}};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) a.m[i][j] = fixed_of<q16_16>(s * r[i][j]);
            a.t = {q16_16::zero(), q16_16::zero(), q16_16::from_raw(-65536 * static_cast<std::int32_t>(1 + in.below(64)))};
            break;
        }
        case 2:  // anything
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) a.m[i][j] = q16_16::from_raw(coordinate(in));
            a.t = position(in);
            break;
        default:  // identity, anywhere
            a.t = position(in);
            break;
    }
    return a;
}

NormalMatrix normal_matrix(Bytes& in, const Affine& mv) {
    NormalMatrix n;
    switch (in.below(3)) {
        case 0: {  // the inverse transpose of the model-view's linear part, scaled to fit (as sim/render/prepare.cpp)
            double m[3][3], c[3][3], big = 0;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) m[i][j] = std::ldexp(static_cast<double>(mv.m[i][j].raw), -16);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
                    c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
                    big = std::fmax(big, std::fabs(c[i][j]));
                }
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) n.m[i][j] = big > 0 ? fixed_of<q2_30>(c[i][j] / big) : (i == j ? q2_30::one() : q2_30::zero());
            break;
        }
        case 1:
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) n.m[i][j] = q2_30::from_raw(in.i32());
            break;
        default:
            for (int i = 0; i < 3; ++i) n.m[i][i] = q2_30::one();
            break;
    }
    return n;
}

Projection projection(Bytes& in) {
    Projection p;
    p.perspective = in.flag();
    auto scale = [&in]() {
        switch (in.below(3)) {
            case 0:
                return q16_16::from_raw(16384 + 4 * in.u16());  // 0.25 .. 4.25
            case 1:
                return q16_16::from_raw(static_cast<std::int32_t>(1 + in.u32() % 0x7FFFFFFFu));  // any > 0
            default:
                return q16_16::from_raw(in.flag() ? 1 : std::numeric_limits<std::int32_t>::max());
        }
    };
    p.sx = scale();
    p.sy = scale();
    constexpr std::int64_t top = std::numeric_limits<std::int32_t>::max();
    std::int64_t near = 0, far = 0;
    if (in.flag()) {
        near = std::max(near_floor, std::int64_t{1} + in.u16());  // up to 1 unit
        far = near + 65536 * (1 + in.u8());                        // up to 256 units more
    } else {
        near = std::max(near_floor, std::int64_t{1} + in.u32() % (top - 1));  // [near_floor, top - 1]
        far = near + 1 + static_cast<std::int64_t>(in.u32()) % (top - near);  // (near, top]
    }
    p.near = q16_16::from_raw(static_cast<std::int32_t>(near));
    p.far = q16_16::from_raw(static_cast<std::int32_t>(far));
    return p;
}

Vec3<q20_12> light_position(Bytes& in) {
    auto c = [&in]() -> std::int32_t {
        switch (in.below(4)) {
            case 0:
            case 1:
                return in.i16() * 16;  // within ±128 units
            case 2:
                return in.i32();
            default:
                return in.flag() ? std::numeric_limits<std::int32_t>::max() : std::numeric_limits<std::int32_t>::min();
        }
    };
    const std::int32_t x = c(), y = c(), z = c();
    return {q20_12::from_raw(x), q20_12::from_raw(y), q20_12::from_raw(z)};
}

u16_16 coefficient(Bytes& in) {
    switch (in.below(4)) {
        case 0:
            return u16_16::zero();
        case 1:
            return u16_16::one();
        case 2:
            return u16_16::from_raw(in.u16());
        default:
            return u16_16::from_raw(in.u32());
    }
}

Rgb<u5_11> intensity(Bytes& in) {
    const std::uint16_t r = in.u16(), g = in.u16(), b = in.u16();
    return {u5_11::from_raw(r), u5_11::from_raw(g), u5_11::from_raw(b)};
}

Rgb<u1_15> reflectance(Bytes& in) {
    const auto k = [&in]() { return u1_15::from_raw(static_cast<std::uint16_t>(in.u16() % 32769u)); };
    const u1_15 r = k(), g = k(), b = k();
    return {r, g, b};
}

void decode(Bytes& in, Case& c) {
    c.tables.reserve(2 * max_lights + 2);
    const unsigned vertices = 3 + in.below(10), triangles = 1 + in.below(8);
    for (unsigned i = 0; i < vertices; ++i) c.positions.push_back(position(in));
    for (unsigned i = 0; i < 3 * triangles; ++i) c.index.push_back(static_cast<std::uint16_t>(in.below(vertices)));
    MeshView mesh{c.positions.data(), static_cast<std::uint16_t>(vertices), c.index.data(), static_cast<std::uint16_t>(triangles),
                  0, nullptr, nullptr};

    switch (in.below(4)) {
        case 0:  // none: Gouraud and Phong use the face normal
            break;
        case 1: {  // one per vertex
            Vec3<q2_30> previous = unit(in);
            for (unsigned i = 0; i < vertices; ++i) c.normals.push_back(previous = normal(in, previous));
            mesh.normals = c.normals.data();
            break;
        }
        case 2: {  // per corner, through normal_index
            const unsigned count = 1 + in.below(12);
            Vec3<q2_30> previous = unit(in);
            for (unsigned i = 0; i < count; ++i) c.normals.push_back(previous = normal(in, previous));
            for (unsigned i = 0; i < 3 * triangles; ++i) c.normal_index.push_back(static_cast<std::uint16_t>(in.below(count)));
            mesh.normals = c.normals.data();
            mesh.normal_index = c.normal_index.data();
            mesh.normal_count = static_cast<std::uint16_t>(c.normals.size());
            break;
        }
        default: {  // estimated from the mesh (normals.hpp), per corner
            static constexpr NormalWeighting weightings[] = {NormalWeighting::angle, NormalWeighting::area, NormalWeighting::face};
            const NormalWeighting w = weightings[in.below(3)];
            q2_30 cos_crease = q2_30::from_raw(-(1 << 30));
            switch (in.below(4)) {
                case 0: break;
                case 1: cos_crease = q2_30::from_raw(1 << 29); break;  // 60 degrees
                case 2: cos_crease = q2_30::one(); break;
                default: cos_crease = q2_30::from_raw(static_cast<std::int32_t>(in.u32() % (2u << 30)) - (1 << 30)); break;
            }
            std::vector<std::uint32_t> offsets(vertices + 1), weights(3 * triangles);
            std::vector<std::uint16_t> faces(3 * triangles);
            std::vector<Vec3<q2_30>> face_normals(triangles);
            c.normals.resize(3 * triangles);
            estimate_normals(mesh, w, cos_crease, {offsets.data(), faces.data(), face_normals.data(), weights.data()}, c.normals.data());
            for (unsigned i = 0; i < 3 * triangles; ++i) c.normal_index.push_back(static_cast<std::uint16_t>(i));
            mesh.normals = c.normals.data();
            mesh.normal_index = c.normal_index.data();
            mesh.normal_count = static_cast<std::uint16_t>(c.normals.size());
            break;
        }
    }

    c.object.mesh = mesh;
    c.object.model_view = model_view(in);
    c.object.normal_matrix = normal_matrix(in, c.object.model_view);
    c.object.cull_backfaces = in.flag();
    c.object.perspective_correct = in.flag();
    c.projection = projection(in);

    c.lights.ambient = intensity(in);
    c.lights.count = static_cast<std::uint8_t>(1 + in.below(max_lights));
    for (int i = 0; i < c.lights.count; ++i) {
        Light& l = c.lights.light[i];
        static constexpr LightType types[] = {LightType::directional, LightType::point, LightType::spot};
        l.type = types[in.below(3)];
        l.intensity = intensity(in);
        l.direction = unit(in);
        if (l.type != LightType::directional) {
            l.position = light_position(in);
            const u16_16 a = coefficient(in), b = coefficient(in), cc = coefficient(in);
            l.attenuation = {a, b, cc};
        }
        if (l.type == LightType::spot) {
            l.cutoff_chord = q2_30::from_raw(static_cast<std::int32_t>(in.u32() % (static_cast<std::uint32_t>(sqrt2_q30) + 1)));
            l.falloff = table(in, c.tables);
        }
    }

    c.material.ka = reflectance(in);
    c.material.kd = reflectance(in);
    c.material.ks = reflectance(in);
    c.material.shininess = table(in, c.tables);
    c.material.model = in.flag() ? SpecularModel::blinn_phong : SpecularModel::phong;
    c.object.material = &c.material;

    c.depth = in.below(4) != 0;
    c.format = in.below(5);
}

const char* mode_name(Shading s) { return s == Shading::flat ? "flat" : s == Shading::gouraud ? "gouraud" : "phong"; }

template <typename Format>
void draw(const Case& c) {
    constexpr std::size_t bytes = Format::bytes;
    constexpr std::size_t row = W * bytes;
    std::vector<std::uint16_t> depths[3];
    for (const Shading s : {Shading::flat, Shading::gouraud, Shading::phong}) {
        RenderObject obj = c.object;
        obj.shading = s;

        // Whole, into buffers of exactly the frame's size.
        std::vector<std::uint8_t> frame(H * row, 0xA5);
        std::vector<std::uint16_t> depth(W * H, 0xFFFF);
        std::vector<VertexScratch> scratch(c.positions.size());
        render<all_features>(obj, c.projection, c.lights,
                             RenderTarget<Format>{{frame.data(), W, H, static_cast<int>(row)}, c.depth ? depth.data() : nullptr},
                             scratch.data());

        // In bands of band_rows, each in buffers of exactly the band's size; the scratch filled by the first.
        std::vector<VertexScratch> band_scratch(c.positions.size());
        for (int b = 0; b < H; b += band_rows) {
            std::vector<std::uint8_t> band(band_rows * row, 0xA5);
            std::vector<std::uint16_t> band_depth(W * band_rows, 0xFFFF);
            render<all_features>(obj, c.projection, c.lights,
                                 RenderTarget<Format>{{band.data(), W, band_rows, static_cast<int>(row)},
                                                      c.depth ? band_depth.data() : nullptr, b, H},
                                 band_scratch.data(), b != 0);
            for (std::size_t y = 0; y < band_rows; ++y) {
                const std::size_t fy = static_cast<std::size_t>(b) + y;
                for (std::size_t x = 0; x < W; ++x) {
                    const bool same_pixel = std::memcmp(&band[y * row + x * bytes], &frame[fy * row + x * bytes], bytes) == 0;
                    const bool same_depth = band_depth[y * W + x] == depth[fy * W + x];
                    if (!same_pixel || !same_depth)
                        glint_fuzz::broken(std::string(mode_name(s)) + " shading, " + Format::name + ": pixel (" + std::to_string(x) +
                                           ", " + std::to_string(fy) + ") drawn in bands of " + std::to_string(band_rows) +
                                           " rows differs from the frame drawn whole (" + (same_pixel ? "depth" : "colour") + ")");
                }
            }
        }
        depths[static_cast<std::size_t>(s)] = std::move(depth);
    }

    // The same triangles reach the rasterizer in every mode that asks for the same normals (render.hpp:
    // need_face), and depth is interpolated the same way whatever else is (raster.hpp: which attributes are
    // steep depends on each one's own gradient only): the same depth buffer.
    if (!c.depth) return;
    auto same = [&](Shading a, Shading b) {
        const auto &da = depths[static_cast<std::size_t>(a)], &db = depths[static_cast<std::size_t>(b)];
        for (std::size_t i = 0; i < da.size(); ++i)
            if (da[i] != db[i])
                glint_fuzz::broken(std::string("depth at pixel (") + std::to_string(i % W) + ", " + std::to_string(i / W) + ") differs between " +
                                   mode_name(a) + " (" + std::to_string(da[i]) + ") and " + mode_name(b) + " (" + std::to_string(db[i]) +
                                   ") shading");
    };
    same(Shading::gouraud, Shading::phong);
    if (!c.object.mesh.has_normals()) same(Shading::flat, Shading::gouraud);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in(data, size);
    Case c;
    decode(in, c);
    switch (c.format) {
        case 0: draw<Rgb888>(c); break;
        case 1: draw<Rgb565>(c); break;
        case 2: draw<Rgb565Be>(c); break;
        case 3: draw<Grey8>(c); break;
        default: draw<Grey4>(c); break;
    }
    return 0;
}
