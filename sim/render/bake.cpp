// Writing a scene as a C++ header of constant fixed-point data. See glint_sim/bake.hpp.
#include "glint_sim/bake.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <type_traits>

#include "prepare.hpp"

namespace glint::sim {

namespace {

bool convex(const MeshData& m) {
    // Every vertex on or behind every face's plane (outward normals), with a tolerance for rounding.
    for (const auto& t : m.triangles) {
        const Real3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
        const Real3 n = detail::cross3(detail::sub3(b, a), detail::sub3(c, a));
        const double len = std::sqrt(detail::dot3(n, n));
        if (len == 0) continue;
        for (const Real3& p : m.positions)
            if (detail::dot3(n, detail::sub3(p, a)) / len > 1e-9) return false;
    }
    return true;
}

std::string str(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

const char* format_type(PixelFormat f) {
    switch (f) {
    case PixelFormat::rgb565: return "glint::Rgb565";
    case PixelFormat::grey8: return "glint::Grey8";
    case PixelFormat::grey4: return "glint::Grey4";
    case PixelFormat::rgb888: break;
    }
    return "glint::Rgb888";
}

// C++ literals of fixed-point values, fully qualified so they read the same anywhere in the header.
template <typename T>
const char* type_name() {
    if constexpr (std::is_same_v<T, q16_16>) return "glint::q16_16";
    else if constexpr (std::is_same_v<T, q20_12>) return "glint::q20_12";
    else if constexpr (std::is_same_v<T, q2_30>) return "glint::q2_30";
    else if constexpr (std::is_same_v<T, u16_16>) return "glint::u16_16";
    else if constexpr (std::is_same_v<T, u1_15>) return "glint::u1_15";
    else return "glint::u5_11";
}
template <typename R, int F>
std::string lit(Fixed<R, F> v) {
    return std::string(type_name<Fixed<R, F>>()) + "::from_raw(" + std::to_string(v.raw) + (std::is_unsigned_v<R> ? "u)" : ")");
}
template <typename T>
std::string lit(const Vec3<T>& v) {
    return "{" + lit(v.x) + ", " + lit(v.y) + ", " + lit(v.z) + "}";
}
template <typename T>
std::string lit(const Rgb<T>& c) {
    return std::string("glint::Rgb<") + type_name<T>() + ">{" + lit(c.r) + ", " + lit(c.g) + ", " + lit(c.b) + "}";
}
template <typename T>
std::string lit(const T (&m)[3][3]) {
    std::string s = "{";
    for (int r = 0; r < 3; ++r) s += std::string(r ? ", " : "") + "{" + lit(m[r][0]) + ", " + lit(m[r][1]) + ", " + lit(m[r][2]) + "}";
    return s + "}";
}

std::string lit(const ObjectEye& e) {
    return "{{" + std::to_string(e.v[0]) + ", " + std::to_string(e.v[1]) + ", " + std::to_string(e.v[2]) + "}, " + std::to_string(e.corner) + "}";
}

const char* shading_name(glint::Shading s) {
    return s == glint::Shading::flat ? "glint::Shading::flat" : s == glint::Shading::phong ? "glint::Shading::phong" : "glint::Shading::gouraud";
}

}  // namespace

Features scene_features(const Scene& scene) {
    Features f{};
    f.point_lights = f.spot_lights = f.attenuation = false;
    f.phong_specular = f.blinn_specular = false;
    f.flat = f.gouraud = f.phong = false;
    f.perspective_correct = false;
    f.clipping = true;  // bake_header() drops it when no baked pose needs it
    for (const LightDesc& l : scene.lights) {
        if (l.kind == LightKind::point) f.point_lights = true;
        if (l.kind == LightKind::spot) f.spot_lights = true;
        if (l.kind != LightKind::directional && !(l.a == 1 && l.b == 0 && l.c == 0)) f.attenuation = true;
    }
    for (const ObjectDesc& o : scene.objects) {
        const MaterialDesc& m = scene.materials.at(o.material);
        if (m.ks[0] > 0 || m.ks[1] > 0 || m.ks[2] > 0) (m.blinn ? f.blinn_specular : f.phong_specular) = true;
        (o.shading == Shading::flat ? f.flat : o.shading == Shading::phong ? f.phong : f.gouraud) = true;
        if (o.perspective_correct && o.shading != Shading::flat && scene.camera.perspective) f.perspective_correct = true;
    }
    f.depth_test = !(scene.objects.size() == 1 && scene.objects[0].cull_backfaces && convex(scene.objects[0].mesh));
    return f;
}

namespace {
// True when every vertex of every object stays inside the view volume in every baked pose.
bool never_clips(const std::vector<detail::PreparedScene>& frames) {
    for (const detail::PreparedScene& ps : frames)
        for (const detail::PreparedObject& o : ps.objects)
            for (const auto& p : o.positions) {
                if (!in_view_volume(ps.projection, clip_point(ps.projection, apply(o.model_view, p)))) return false;
            }
    return true;
}

// True when some baked pose draws a triangle too wide for the rasterizer's 32-bit walk (raster.hpp).
bool has_wide_triangles(const std::vector<detail::PreparedScene>& frames) {
    bool wide = false;
    for (const detail::PreparedScene& ps : frames)
        for (const detail::PreparedObject& o : ps.objects) {
            std::vector<VertexScratch> scratch(o.positions.size());
            const RenderObject ro = o.render_object();
            for_each_screen_triangle(ro.mesh, ro.model_view, ps.projection, ro.cull_backfaces, false, ps.width, ps.height, scratch.data(),
                                     [&](std::uint32_t, const Vec3<q2_30>&, const ClipVertex* const (&)[3], const ScreenVertex (&sv)[3]) {
                                         wide = wide || !glint::detail::measure(sv).narrow;
                                     });
        }
    return wide;
}
// True when every normal the renderer puts through a normal matrix comes out unit (is_unit) in every baked
// pose: the face normals of objects drawn flat, the others' vertex or corner normals. Then the image needs no
// normalisation (Features::normalize_normals), and draws what the run-time renderer, which checks, draws.
bool normals_stay_unit(const std::vector<detail::PreparedScene>& frames) {
    for (const detail::PreparedScene& ps : frames)
        for (const detail::PreparedObject& o : ps.objects) {
            const bool flat = o.core_shading() == glint::Shading::flat;
            const auto& normals = flat ? o.face_normals : !o.vertex_normals.empty() ? o.vertex_normals : o.corner_normals;
            for (const auto& n : normals)
                if (!is_unit(glint::detail::rotate(o.normal_matrix, n))) return false;
        }
    return true;
}
}  // namespace

std::string bake_header(const Scene& scene_file, const BakeOptions& opt) {
    if (opt.frames < 1 || opt.frames > 3600) throw SceneError(scene_file.source, 0, "--frames", "must be in [1, 3600]");
    Scene scene = scene_file;
    if (opt.shading)
        for (ObjectDesc& o : scene.objects) o.shading = *opt.shading;
    std::vector<detail::PreparedScene> frames;
    for (int f = 0; f < opt.frames; ++f) {
        RenderOptions ro;
        ro.frame = f;
        frames.push_back(detail::prepare(scene, ro));
    }
    const detail::PreparedScene& ps = frames[0];
    Features feat = scene_features(scene);
    feat.clipping = !never_clips(frames);
    feat.wide_triangles = has_wide_triangles(frames);
    feat.phong_directional = feat.phong && !feat.point_lights && !feat.spot_lights;
    feat.normalize_normals = !normals_stay_unit(frames);
    if (opt.depth_buffer) feat.depth_test = true;
    feat.gouraud_ramp = std::any_of(ps.objects.begin(), ps.objects.end(), [](const detail::PreparedObject& o) { return o.has_ramp && o.core_shading() == glint::Shading::gouraud; });
    feat.phong_ramp = std::any_of(ps.objects.begin(), ps.objects.end(), [](const detail::PreparedObject& o) { return o.has_ramp && o.core_shading() == glint::Shading::phong; });
    // Face clusters (face_clusters.hpp) for a culled mesh of 64 triangles or more: below that the clusters' test
    // and its data would cost a small image more than the face tests it saves.
    feat.cluster_culling = opt.clusters && std::any_of(ps.objects.begin(), ps.objects.end(), [](const detail::PreparedObject& o) {
        return o.desc->cull_backfaces && o.view().triangle_count >= 8 * glint::cluster_triangles;
    });
    const std::string& n = opt.name;
    std::ostringstream h;
    h << std::boolalpha;

    // Exponents -> one table each, made by the compiler from the exact value.
    std::map<double, std::string> tables;
    auto table_for = [&](double e) {
        auto it = tables.find(e);
        if (it != tables.end()) return it->second;
        // Named after the exponent (n = 32 -> table_n32, 1.5 -> table_n1p5), so an image's symbols say which
        // exponents it holds.
        std::string digits = str(e);
        for (char& ch : digits)
            if (ch == '.') ch = 'p';
            else if (ch == '-' || ch == '+') ch = '_';
        const std::string name = "table_n" + digits;
        tables.emplace(e, name);
        return name;
    };
    std::vector<std::string> material_table(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (ps.objects[i].material.shininess != nullptr) material_table[i] = table_for(scene.materials.at(scene.objects[i].material).n);
    std::vector<std::string> falloff_table(scene.lights.size());
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
        if (ps.lights.light[i].falloff != nullptr) falloff_table[i] = table_for(scene.lights[i].falloff);

    h << "// Generated by `glint-sim bake " << (opt.source.empty() ? scene.source : opt.source) << " --frames " << opt.frames << " --name " << n
      << (opt.shading ? std::string(" --shading ") + (*opt.shading == Shading::flat ? "flat" : *opt.shading == Shading::phong ? "phong" : "gouraud") : "")
      << (opt.depth_buffer ? " --depth-buffer" : "") << "`. Do not edit.\n"
      << "// " << scene.width << " x " << scene.height << " " << format_type(scene.format) << ", " << scene.lights.size() << " lights, "
      << scene.objects.size() << " objects, " << opt.frames << " frames. Fixed-point data; see glint/baked.hpp.\n"
      << "#pragma once\n\n#include <cstdint>\n\n#include \"glint/baked.hpp\"\n#include \"glint/power_table.hpp\"\n\n"
      << "namespace " << n << "_data {\n\n";
    for (const auto& [e, name] : tables) h << "inline constexpr glint::PowerTable<> " << name << " = glint::power_table(" << str(e) << ");\n";
    if (!tables.empty()) h << "\n";

    for (std::size_t i = 0; i < ps.objects.size(); ++i) {
        const detail::PreparedObject& o = ps.objects[i];
        h << "// object " << i << ": " << o.desc->name << ", " << o.positions.size() << " vertices, " << o.index.size() / 3 << " triangles\n";
        h << "inline constexpr glint::Vec3<glint::q16_16> positions_" << i << "[] = {\n";
        for (const auto& p : o.positions) h << "    " << lit(p) << ",\n";
        h << "};\ninline constexpr std::uint16_t index_" << i << "[] = {";
        for (std::size_t k = 0; k < o.index.size(); ++k) h << (k % 24 == 0 ? "\n    " : " ") << o.index[k] << ",";
        h << "\n};\n";
        // Drawn flat or culled: the face normals (flat shading's, and the planes back faces are culled by);
        // drawn flat, no vertex normals (never read).
        if (o.core_shading() == glint::Shading::flat || o.desc->cull_backfaces) {
            h << "inline constexpr glint::Vec3<glint::q2_30> face_normals_" << i << "[] = {\n";
            for (const auto& v : o.face_normals) h << "    " << lit(v) << ",\n";
            h << "};\n\n";
        }
        if (o.core_shading() == glint::Shading::flat) continue;
        const bool per_vertex = !o.vertex_normals.empty();
        const auto& normals = per_vertex ? o.vertex_normals : o.corner_normals;
        h << "inline constexpr glint::Vec3<glint::q2_30> normals_" << i << "[] = {\n";
        for (const auto& v : normals) h << "    " << lit(v) << ",\n";
        h << "};\n";
        if (!per_vertex) {
            h << "inline constexpr std::uint16_t normal_index_" << i << "[] = {";
            for (std::size_t k = 0; k < o.corner_index.size(); ++k) h << (k % 24 == 0 ? "\n    " : " ") << o.corner_index[k] << ",";
            h << "\n};\n";
        }
        h << "\n";
    }

    h << "}  // namespace " << n << "_data\n\n"
      << "struct " << n << " {\n"
      << "    using format = " << format_type(scene.format) << ";\n"
      << "    static constexpr int width = " << scene.width << ", height = " << scene.height << ";\n"
      << "    static constexpr glint::Features features{.point_lights = " << feat.point_lights << ", .spot_lights = " << feat.spot_lights
      << ", .attenuation = " << feat.attenuation << ",\n                                             .phong_specular = " << feat.phong_specular
      << ", .blinn_specular = " << feat.blinn_specular << ", .flat = " << feat.flat << ", .gouraud = " << feat.gouraud
      << ", .phong = " << feat.phong << ",\n                                             .depth_test = " << feat.depth_test
      << ", .perspective_correct = " << feat.perspective_correct << ", .clipping = " << feat.clipping
      << ", .wide_triangles = " << feat.wide_triangles << ",\n                                             .normalize_normals = " << feat.normalize_normals
      << ", .phong_directional = " << feat.phong_directional << ", .gouraud_ramp = " << feat.gouraud_ramp << ", .phong_ramp = " << feat.phong_ramp << ", .derive_culling = false,\n                                             .cluster_culling = " << feat.cluster_culling << "};\n";
    const Projection& p = ps.projection;
    h << "    static constexpr glint::Projection projection{" << p.perspective << ", " << lit(p.sx) << ", " << lit(p.sy)
      << ",\n                                                " << lit(p.near) << ", " << lit(p.far) << "};\n";
    h << "    static constexpr glint::Rgb<glint::u1_15> background = " << lit(ps.background) << ";\n";

    // Lights (view space).
    const int light_capacity = ps.lights.count > 0 ? ps.lights.count : 1;
    h << "    static constexpr glint::LightSet<" << light_capacity << "> lights = [] {\n"
      << "        glint::LightSet<" << light_capacity << "> s{};\n        s.ambient = " << lit(ps.lights.ambient) << ";\n"
      << "        s.count = " << int{ps.lights.count} << ";\n";
    for (int i = 0; i < ps.lights.count; ++i) {
        const Light& l = ps.lights.light[i];
        const char* type = l.type == LightType::directional ? "directional" : l.type == LightType::point ? "point" : "spot";
        h << "        s.light[" << i << "] = {glint::LightType::" << type << ", " << lit(l.intensity) << ",\n"
          << "                      " << lit(l.direction) << ",\n                      " << lit(l.position) << ",\n"
          << "                      {" << lit(l.attenuation.a) << ", " << lit(l.attenuation.b) << ", " << lit(l.attenuation.c) << "},\n"
          << "                      " << lit(l.cutoff_chord) << ", "
          << (falloff_table[static_cast<std::size_t>(i)].empty() ? "nullptr" : "&" + n + "_data::" + falloff_table[static_cast<std::size_t>(i)])
          << "};\n";
    }
    h << "        return s;\n    }();\n";

    // Objects.
    h << "    static constexpr int object_count = " << ps.objects.size() << ";\n";
    std::size_t max_vertices = 0;
    h << "    static constexpr glint::BakedObject objects[] = {\n";
    for (std::size_t i = 0; i < ps.objects.size(); ++i) {
        const detail::PreparedObject& o = ps.objects[i];
        max_vertices = std::max(max_vertices, o.positions.size());
        const bool per_vertex = !o.vertex_normals.empty(), flat = o.core_shading() == glint::Shading::flat;
        const std::size_t normal_count = flat ? 0 : per_vertex ? o.vertex_normals.size() : o.corner_normals.size();
        const std::string data = n + "_data::", k = std::to_string(i);
        h << "        {{" << data << "positions_" << i << ", " << o.positions.size() << ", " << data << "index_" << i << ", "
          << o.index.size() / 3 << ", " << normal_count << ", " << (flat ? "nullptr" : data + "normals_" + k) << ", "
          << (flat || per_vertex ? "nullptr" : data + "normal_index_" + k) << ", " << (flat || o.desc->cull_backfaces ? data + "face_normals_" + k : "nullptr")
          << "},\n         {" << lit(o.material.ka)
          << ",\n          " << lit(o.material.kd) << ",\n          " << lit(o.material.ks)
          << ",\n          "
          << (material_table[i].empty() ? "nullptr" : "&" + n + "_data::" + material_table[i]) << ", glint::SpecularModel::"
          << (o.material.model == SpecularModel::phong ? "phong" : "blinn_phong") << "},\n         " << shading_name(o.core_shading()) << ", "
          << (o.desc->cull_backfaces ? "true" : "false") << ", " << (o.desc->perspective_correct ? "true" : "false") << ", "
          << (o.material.has_specular() ? "true" : "false") << "},\n";
    }
    h << "    };\n    static constexpr int max_vertices = " << max_vertices << ";\n";

    // Poses, per frame and object.
    h << "    static constexpr int frame_count = " << opt.frames << ";\n"
      << "    static constexpr glint::BakedPose poses[" << opt.frames << "][" << ps.objects.size() << "] = {\n";
    for (const detail::PreparedScene& f : frames) {
        h << "        {";
        for (std::size_t i = 0; i < f.objects.size(); ++i)
            h << (i ? ",\n         " : "") << "{{" << lit(f.objects[i].model_view.m) << ", " << lit(f.objects[i].model_view.t) << "},\n          {"
              << lit(f.objects[i].normal_matrix.m) << "},\n          " << lit(object_eye(f.objects[i].model_view, f.projection.perspective)) << "}";
        h << "},\n";
    }
    h << "    };\n};\n";
    return h.str();
}

}  // namespace glint::sim
