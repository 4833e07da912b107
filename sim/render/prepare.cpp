// Scene -> fixed-point data for the core. See prepare.hpp and glint_sim/render.hpp.
#include "prepare.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "glint/normals.hpp"
#include "glint/validate.hpp"
#include "glint_sim/quantize.hpp"

namespace glint::sim::detail {

Real3 mul(const M3& m, const Real3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}
M3 mul(const M3& a, const M3& b) {
    M3 r{};
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return r;
}
Real3 sub3(const Real3& a, const Real3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Real3 add3(const Real3& a, const Real3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Real3 scale3(double k, const Real3& a) { return {k * a[0], k * a[1], k * a[2]}; }
double dot3(const Real3& a, const Real3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Real3 cross3(const Real3& a, const Real3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Real3 normalized(const Real3& a) {
    const double l = std::sqrt(dot3(a, a));
    return l == 0 ? Real3{0, 0, 0} : scale3(1 / l, a);
}
M3 inverse_transpose(const M3& m) {
    // The cofactor matrix is det · (M^-1)^T; the determinant's magnitude does not matter for normals.
    M3 c{};
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
        }
    const double det = m[0][0] * c[0][0] + m[0][1] * c[0][1] + m[0][2] * c[0][2];
    if (det < 0)
        for (auto& row : c)
            for (double& x : row) x = -x;
    return c;
}

namespace {

constexpr double pi = 3.14159265358979323846;
double rad(double deg) { return deg * pi / 180; }

M3 rotation_x(double a) { return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}}; }
M3 rotation_y(double a) { return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}}; }
M3 rotation_z(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }

[[noreturn]] void fail(const Scene& scene, const std::string& what) {
    throw SceneError(scene.source, 0, what, "cannot be represented in glint's fixed-point formats");
}

template <typename T>
T fit(const Scene& scene, double v, const std::string& what) {
    try {
        return quantize<T>(v, what.c_str());
    } catch (const std::out_of_range&) {
        fail(scene, what + " = " + std::to_string(v));
    }
}

Rgb<u1_15> rgb15(const Scene& s, const Real3& v, const std::string& what) {
    return {fit<u1_15>(s, v[0], what), fit<u1_15>(s, v[1], what), fit<u1_15>(s, v[2], what)};
}
Rgb<u5_11> rgb11(const Scene& s, const Real3& v, const std::string& what) {
    return {fit<u5_11>(s, v[0], what), fit<u5_11>(s, v[1], what), fit<u5_11>(s, v[2], what)};
}
template <typename T>
Vec3<T> vec(const Scene& s, const Real3& v, const std::string& what) {
    return {fit<T>(s, v[0], what), fit<T>(s, v[1], what), fit<T>(s, v[2], what)};
}

}  // namespace

MeshView PreparedObject::view() const {
    if (!vertex_normals.empty())
        return {positions.data(), static_cast<std::uint16_t>(positions.size()), index.data(),
                static_cast<std::uint16_t>(index.size() / 3), static_cast<std::uint16_t>(vertex_normals.size()), vertex_normals.data(), nullptr,
                face_normals.data()};
    return {positions.data(), static_cast<std::uint16_t>(positions.size()), index.data(),
            static_cast<std::uint16_t>(index.size() / 3), static_cast<std::uint16_t>(corner_normals.size()), corner_normals.data(),
            corner_index.data(), face_normals.data()};
}

glint::Shading PreparedObject::core_shading() const {
    switch (shading) {
        case Shading::flat: return glint::Shading::flat;
        case Shading::phong: return glint::Shading::phong;
        default: return glint::Shading::gouraud;
    }
}

RenderObject PreparedObject::render_object() const {
    RenderObject ro;
    ro.mesh = view();
    ro.model_view = model_view;
    ro.normal_matrix = normal_matrix;
    ro.material = &material;
    ro.shading = core_shading();
    ro.cull_backfaces = desc->cull_backfaces;
    ro.perspective_correct = desc->perspective_correct;
    ro.unit_flags = unit_flags.empty() ? nullptr : unit_flags.data();
    ro.face_clusters = face_clusters.empty() ? nullptr : face_clusters.data();
    return ro;
}

PreparedScene prepare(const Scene& scene, const RenderOptions& options) {
    PreparedScene out;
    out.width = scene.width;
    out.height = scene.height;
    out.background = rgb15(scene, scene.background, "image.background");

    // Camera: view = rows (right, up, -forward), translation -R·position.
    const Camera& cam = scene.camera;
    const Real3 f = normalized(sub3(cam.target, cam.position));
    const Real3 r = normalized(cross3(f, cam.up));
    const Real3 u = cross3(r, f);
    if (dot3(r, r) == 0) throw SceneError(scene.source, 0, "camera.up", "is parallel to the viewing direction");
    out.view_linear = {r, u, scale3(-1, f)};
    out.view_translate = scale3(-1, mul(out.view_linear, cam.position));

    const double aspect = static_cast<double>(scene.width) / scene.height;
    Projection& p = out.projection;
    p.perspective = cam.perspective;
    const double sy = cam.perspective ? 1 / std::tan(rad(cam.fov_y) / 2) : 2 / cam.ortho_height;
    p.sx = fit<q16_16>(scene, sy / aspect, "camera (x scale)");
    p.sy = fit<q16_16>(scene, sy, "camera (y scale)");
    p.near = fit<q16_16>(scene, cam.near, "camera.near");
    p.far = fit<q16_16>(scene, cam.far, "camera.far");
    if (p.near.raw <= 0 || p.far.raw <= p.near.raw) fail(scene, "camera.near/far");

    // Lights, in view space.
    if (scene.lights.size() > static_cast<std::size_t>(max_lights))
        throw SceneError(scene.source, 0, "light", "the simulator supports at most " + std::to_string(max_lights) + " lights");
    out.lights.ambient = rgb11(scene, scene.ambient, "ambient");
    out.lights.count = static_cast<std::uint8_t>(scene.lights.size());
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const LightDesc& d = scene.lights[i];
        Light& l = out.lights.light[i];
        const std::string name = "light[" + std::to_string(i) + "]";
        l.intensity = rgb11(scene, d.intensity, name + ".intensity");
        l.attenuation = {fit<u16_16>(scene, d.a, name + ".attenuation"), fit<u16_16>(scene, d.b, name + ".attenuation"),
                         fit<u16_16>(scene, d.c, name + ".attenuation")};
        if (d.kind == LightKind::directional) {
            l.type = LightType::directional;
            l.direction = vec<q2_30>(scene, normalized(mul(out.view_linear, d.direction)), name + ".direction");
            l.attenuation = {};
        } else {
            l.type = d.kind == LightKind::point ? LightType::point : LightType::spot;
            l.position = vec<q20_12>(scene, add3(mul(out.view_linear, d.position), out.view_translate), name + ".position");
            if (d.kind == LightKind::spot) {
                l.direction = vec<q2_30>(scene, normalized(mul(out.view_linear, d.axis)), name + ".axis");
                l.cutoff_chord = fit<q2_30>(scene, 2 * std::sin(rad(d.cutoff) / 2), name + ".cutoff");
                if (d.falloff >= 1) {
                    out.falloff_tables.push_back(std::make_unique<PowerTable<>>(power_table_at_run_time(d.falloff)));
                    l.falloff = out.falloff_tables.back().get();
                }
            }
        }
    }

    // Objects.
    for (const ObjectDesc& desc : scene.objects) {
        PreparedObject o;
        o.desc = &desc;
        o.shading = options.shading ? *options.shading : desc.shading;
        const std::string name = "object '" + desc.name + "'";
        const MeshData& mesh = desc.mesh;
        if (mesh.positions.size() > 65535 || mesh.triangles.size() > 65535)
            throw SceneError(scene.source, 0, name, "more than 65535 vertices or triangles");
        for (const Real3& v : mesh.positions) o.positions.push_back(vec<q16_16>(scene, v, name + " vertex"));
        for (const auto& t : mesh.triangles)
            for (std::uint32_t k : t) o.index.push_back(static_cast<std::uint16_t>(k));
        const std::size_t corners = o.index.size();
        o.corner_normals.resize(corners);
        o.corner_index.resize(corners);
        for (std::size_t c = 0; c < corners; ++c) o.corner_index[c] = static_cast<std::uint16_t>(c);
        if (corners > 65535) throw SceneError(scene.source, 0, name, "more than 21845 triangles (65535 corners)");

        MeshView view{o.positions.data(), static_cast<std::uint16_t>(o.positions.size()), o.index.data(),
                      static_cast<std::uint16_t>(corners / 3), 0, nullptr, nullptr};
        // Each triangle's plane (flat shading's normal; what a baked image carries): estimate_normals forms
        // them on its way, else they are formed here.
        o.face_normals.resize(corners / 3);
        if (desc.use_mesh_normals && !mesh.normals.empty()) {
            for (std::size_t c = 0; c < corners; ++c)
                o.corner_normals[c] = vec<q2_30>(scene, normalized(mesh.normals[o.index[c]]), name + " normal");
            for (std::uint32_t t = 0; t < corners / 3; ++t)
                o.face_normals[t] = glint::detail::face_normal(view.corner_position(t, 0), view.corner_position(t, 1), view.corner_position(t, 2));
        } else {
            std::vector<std::uint32_t> offsets(o.positions.size() + 1), weights(corners);
            std::vector<std::uint16_t> faces(corners);
            const NormalWeighting w = desc.normals == NormalMode::area ? NormalWeighting::area
                                    : desc.normals == NormalMode::face ? NormalWeighting::face
                                                                       : NormalWeighting::angle;
            estimate_normals(view, w, fit<q2_30>(scene, std::cos(rad(desc.crease)), name + ".crease"),
                             {offsets.data(), faces.data(), o.face_normals.data(), weights.data()}, o.corner_normals.data());
        }

        // Smooth meshes have one normal per vertex: keep them per vertex (Gouraud then shades per vertex).
        {
            std::vector<Vec3<q2_30>> per_vertex(o.positions.size());
            std::vector<bool> seen(o.positions.size(), false);
            bool same = true;
            for (std::size_t c = 0; c < corners && same; ++c) {
                const std::uint16_t v = o.index[c];
                if (!seen[v]) {
                    seen[v] = true;
                    per_vertex[v] = o.corner_normals[c];
                } else {
                    same = per_vertex[v] == o.corner_normals[c];
                }
            }
            if (same) o.vertex_normals = std::move(per_vertex);
        }
        // Phong: which triangles keep their normals near unit length (glint/unit_flags.hpp), as a baked scene
        // has them from the compiler.
        if (o.shading == Shading::phong) {
            o.unit_flags.resize(unit_flags_bytes(o.view().triangle_count));
            unit_flags(o.view(), o.unit_flags.data());
        }
        // Culled: the face clusters (glint/face_clusters.hpp), as a baked scene has them from the compiler.
        if (o.desc->cull_backfaces) {
            o.face_clusters.resize(face_cluster_count(o.view().triangle_count));
            face_clusters(o.view(), o.face_clusters.data());
        }

        // Model: scale, rotate x, y, z, translate; then the turntable spin about world y and the tilt about x.
        const Transform& tr = desc.transform;
        const M3 scale{{{tr.scale[0], 0, 0}, {0, tr.scale[1], 0}, {0, 0, tr.scale[2]}}};
        const M3 rot = mul(rotation_z(rad(tr.rotate[2])), mul(rotation_y(rad(tr.rotate[1])), rotation_x(rad(tr.rotate[0]))));
        const M3 turn = mul(rotation_x(rad(desc.tilt)), rotation_y(rad(desc.spin * options.frame)));
        const M3 model = mul(turn, mul(rot, scale));
        const Real3 model_t = mul(turn, tr.translate);
        const M3 mv = mul(out.view_linear, model);
        const Real3 mv_t = add3(mul(out.view_linear, model_t), out.view_translate);
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t j = 0; j < 3; ++j) {
                o.model_view.m[i][j] = fit<q16_16>(scene, mv[i][j], name + " transform");
                o.mv_linear[i][j] = real(o.model_view.m[i][j]);
            }
        o.model_view.t = vec<q16_16>(scene, mv_t, name + " position in view space");
        o.mv_translate = {real(o.model_view.t.x), real(o.model_view.t.y), real(o.model_view.t.z)};
        // Normals transform by the inverse transpose, from the exact model-view; only directions matter, so it
        // is scaled to fit q2_30. A rotation with a uniform scale becomes the rotation itself (divided by
        // cbrt |det|): unit normals stay unit to 2^-30 and the renderer need not normalise them again.
        M3 nm = inverse_transpose(mv);
        double big = 0;
        for (const auto& row : nm)
            for (double x : row) big = std::max(big, std::fabs(x));
        if (big == 0 || !std::isfinite(big)) fail(scene, name + " transform (singular)");
        const double det = nm[0][0] * (nm[1][1] * nm[2][2] - nm[1][2] * nm[2][1]) - nm[0][1] * (nm[1][0] * nm[2][2] - nm[1][2] * nm[2][0]) +
                           nm[0][2] * (nm[1][0] * nm[2][1] - nm[1][1] * nm[2][0]);
        const double uniform = std::cbrt(std::fabs(det));
        const double divisor = uniform > 0 && big / uniform < 1.5 ? uniform : big;
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t j = 0; j < 3; ++j) o.normal_matrix.m[i][j] = fit<q2_30>(scene, nm[i][j] / divisor, name + " normal matrix");

        const MaterialDesc& md = scene.materials.at(desc.material);
        o.material.ka = rgb15(scene, md.ka, "material '" + md.name + "'.ka");
        o.material.kd = rgb15(scene, md.kd, "material '" + md.name + "'.kd");
        o.material.ks = rgb15(scene, md.ks, "material '" + md.name + "'.ks");
        o.material.model = md.blinn ? SpecularModel::blinn_phong : SpecularModel::phong;
        if (md.ks[0] > 0 || md.ks[1] > 0 || md.ks[2] > 0) {
            o.shininess = std::make_unique<PowerTable<>>(power_table_at_run_time(md.n));
            o.material.shininess = o.shininess.get();
        }
        out.objects.push_back(std::move(o));
    }
    // Gouraud objects under one light without a highlight, and Phong objects under one directional light:
    // drawn through a colour ramp (glint/ramp.hpp).
    for (PreparedObject& o : out.objects) {
        if (!glint::ramp_serves(o.core_shading(), o.material, out.lights)) continue;
        o.ramp_light.ambient = out.lights.ambient;
        o.ramp_light.light[0] = out.lights.light[0];
        o.ramp_light.count = 1;
        o.has_ramp = true;
    }
    // What the renderer trusts (glint/validate.hpp). The loader's own checks make these hold; a failure here
    // would be a gap in them, and is reported like any bad scene rather than drawn wrong.
    auto require = [&](const Check& c, const std::string& what) {
        if (!c.ok()) throw SceneError(scene.source, 0, what, describe(c.problem));
    };
    require(check_projection(out.projection, out.width, out.height), "camera");
    const Check lights = check_lights(out.lights);
    require(lights, "light[" + std::to_string(lights.where + 1) + "]");
    for (const PreparedObject& o : out.objects) require(check_mesh(o.view()), "object '" + o.desc->name + "'");
    return out;
}

}  // namespace glint::sim::detail
