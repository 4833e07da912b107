// sim/render/prepare.hpp — a Scene turned into the fixed-point data glint's core draws (internal to sim/).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "glint/illumination.hpp"
#include "glint/ramp.hpp"
#include "glint/render.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

namespace glint::sim::detail {

inline constexpr int max_lights = 32;  // the simulator's compile-time bound on lights per scene

using M3 = std::array<Real3, 3>;

struct PreparedObject {
    const ObjectDesc* desc = nullptr;
    Shading shading = Shading::gouraud;
    std::vector<Vec3<q16_16>> positions;     // object space
    std::vector<std::uint16_t> index;
    std::vector<Vec3<q2_30>> corner_normals;  // 3 per triangle
    std::vector<std::uint16_t> corner_index;  // corner c uses corner_normals[corner_index[c]]
    std::vector<Vec3<q2_30>> vertex_normals;  // when every corner of each vertex has the same normal
    std::vector<Vec3<q2_30>> face_normals;    // one per triangle (glint::detail::face_normal)
    Affine model_view;
    NormalMatrix normal_matrix;
    Material material;
    std::unique_ptr<PowerTable<>> shininess;
    M3 mv_linear{};   // the quantized model_view, in double
    Real3 mv_translate{};
    LightSet<1> ramp_light;  // the scene's ambient and its one light, where has_ramp
    bool has_ramp = false;   // drawn through a colour ramp: Gouraud where ramp_applies(), Phong where phong_ramp_applies()
    // The colour ramps built so far, one per pixel format (keyed by ramp_key<Format>'s address), each with
    // its highlight floors where Phong draws a highlight (else none).
    struct Ramp {
        const void* key;
        std::vector<std::uint8_t> bytes;
        std::vector<std::uint32_t> floors;
    };
    mutable std::vector<Ramp> ramps;
    std::vector<std::uint8_t> unit_flags;  // Phong with normals: unit_flags(view()) (glint/unit_flags.hpp), else empty
    std::vector<FaceCluster> face_clusters;  // culled: face_clusters(view()) (glint/face_clusters.hpp), else empty
    MeshView view() const;
    glint::Shading core_shading() const;
    RenderObject render_object() const;  // what glint::render draws, without a colour ramp
    // ... with the object's colour ramp in Format, where it has one: what glint::render draws into Format.
    template <typename Format>
    RenderObject render_object_for() const;
};

template <typename Format>
inline constexpr char ramp_key = 0;

template <typename Format>
RenderObject PreparedObject::render_object_for() const {
    RenderObject ro = render_object();
    if (!has_ramp) return ro;
    const void* key = &ramp_key<Format>;
    auto found = std::find_if(ramps.begin(), ramps.end(), [key](const Ramp& r) { return r.key == key; });
    if (found == ramps.end()) {
        const auto r = std::make_unique<ColourRamp<Format>>(colour_ramp<Format>(material, ramp_light));
        std::vector<std::uint32_t> floors;
        if (ro.shading == glint::Shading::phong && material.has_specular() && material.model == SpecularModel::phong) {
            const auto f = std::make_unique<HighlightFloors<Format>>(highlight_floors<Format>(material, ramp_light, *r));
            floors.assign(std::begin(f->below), std::end(f->below));
        }
        ramps.push_back(Ramp{key, std::vector<std::uint8_t>(std::begin(r->bytes), std::end(r->bytes)), std::move(floors)});
        found = ramps.end() - 1;
    }
    ro.ramp = found->bytes.data();
    ro.highlight_floors = found->floors.empty() ? nullptr : found->floors.data();
    return ro;
}

struct PreparedScene {
    int width = 0, height = 0;
    Projection projection;
    LightSet<max_lights> lights;  // view space
    std::vector<std::unique_ptr<PowerTable<>>> falloff_tables;
    std::vector<PreparedObject> objects;
    Rgb<u1_15> background;  // where no object is
    M3 view_linear{};  // world -> view, double, for the reference's lights
    Real3 view_translate{};
};

PreparedScene prepare(const Scene& scene, const RenderOptions& options);

// Small double-precision linear algebra shared by prepare() and the reference renderer.
Real3 mul(const M3& m, const Real3& v);
M3 mul(const M3& a, const M3& b);
Real3 sub3(const Real3& a, const Real3& b);
Real3 add3(const Real3& a, const Real3& b);
Real3 scale3(double k, const Real3& a);
double dot3(const Real3& a, const Real3& b);
Real3 cross3(const Real3& a, const Real3& b);
Real3 normalized(const Real3& a);
M3 inverse_transpose(const M3& m);

// Keeps the shaded colour itself (u1_15 per channel) so the host can derive every pixel format from it.
struct Capture {
    static constexpr int bytes = 6;
    static constexpr int ramp_bits = 15;  // a colour ramp (glint/ramp.hpp) entry per u1_15 unit of intensity
    static void store(std::uint8_t* p, Rgb<u1_15> c) {
        const std::uint16_t v[3] = {c.r.raw, c.g.raw, c.b.raw};
        std::memcpy(p, v, sizeof v);
    }
    static Rgb<u1_15> load(const std::uint8_t* p) {
        std::uint16_t v[3];
        std::memcpy(v, p, sizeof v);
        return {u1_15::from_raw(v[0]), u1_15::from_raw(v[1]), u1_15::from_raw(v[2])};
    }
};

// Calls fn with the core's pixel format type of f (a value of it: the formats are empty structs).
template <typename Fn>
void with_format(PixelFormat f, Fn&& fn) {
    switch (f) {
    case PixelFormat::rgb565: fn(Rgb565{}); return;
    case PixelFormat::grey8: fn(Grey8{}); return;
    case PixelFormat::grey4: fn(Grey4{}); return;
    case PixelFormat::rgb888: fn(Rgb888{}); return;
    }
}

}  // namespace glint::sim::detail
