// tests/fuzz/fuzz_scene.cpp — the scene loader (load_scene, sim/scene/scene_loader.cpp) on arbitrary bytes.
//
// The promise checked: any file gives either a Scene or a glint::sim::SceneError — never a crash, a hang,
// another exception or a sanitizer report. A scene that loads must also be what the format says it is
// (scene.hpp, sim/scenes/FORMAT.md): values in their ranges, meshes indexed within their positions. A small
// one is then drawn at most 64 x 48 by both renderers (prepare() may still refuse it, with a SceneError),
// which walk the same screen triangles, so they must cover the same pixels.
//
// The input is written to <scratch>/scenes/input.toml; <scratch>/obj holds the OBJ files of tests/data/obj
// and <scratch>/scenes/meshes a copy of them, so `obj = "../obj/fan.obj"` (the bad scenes' seeds) and
// `obj = "meshes/cube_normals.obj"` reach real files.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_support.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

using glint::sim::Scene;
using glint::sim::SceneError;

namespace {

// Above this many triangles in all, a scene is only loaded, not drawn (the fuzzer's time is better spent on
// many inputs than on a 65535-triangle sphere).
constexpr std::size_t draw_budget = 4096;

void check(bool ok, const std::string& what) {
    if (!ok) glint_fuzz::broken("load_scene returned a scene that breaks its format: " + what);
}

bool in(double v, double lo, double hi) { return v >= lo && v <= hi; }
bool in3(const glint::sim::Real3& v, double lo, double hi) { return in(v[0], lo, hi) && in(v[1], lo, hi) && in(v[2], lo, hi); }
bool finite3(const glint::sim::Real3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
double length(const glint::sim::Real3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void check_scene(const Scene& s) {
    check(s.width >= 1 && s.width <= 4096 && s.height >= 1 && s.height <= 4096, "image size");
    check(in3(s.background, 0, 1), "image.background");
    check(in3(s.ambient, 0, 31), "ambient.intensity");
    const auto& c = s.camera;
    check(finite3(c.position) && finite3(c.target) && finite3(c.up), "camera vectors");
    check(c.fov_y > 0 && c.fov_y < 180 && c.ortho_height > 0, "camera fov / height");
    check(c.near > 0 && c.near < c.far && std::isfinite(c.far), "camera near / far");
    for (const auto& l : s.lights) {
        check(in3(l.intensity, 0, 31), "light intensity");
        check(finite3(l.position), "light position");
        check(in(l.a, 0, 65535) && in(l.b, 0, 65535) && in(l.c, 0, 65535), "light attenuation");
        if (l.kind == glint::sim::LightKind::directional) check(std::fabs(length(l.direction) - 1) < 1e-9, "light direction unit");
        if (l.kind == glint::sim::LightKind::spot) {
            check(std::fabs(length(l.axis) - 1) < 1e-9, "spot axis unit");
            check(in(l.cutoff, 0, 90), "spot cutoff");
            check(l.falloff == 0 || in(l.falloff, 1, 1e6), "spot falloff");
        }
    }
    for (const auto& m : s.materials) {
        check(!m.name.empty(), "material name");
        check(in3(m.ka, 0, 1) && in3(m.kd, 0, 1) && in3(m.ks, 0, 1), "material reflectances");
        check(in(m.n, 1, 1e6), "material n");
    }
    check(!s.objects.empty(), "no objects");
    for (const auto& o : s.objects) {
        check(o.material < s.materials.size(), "object material index");
        check(finite3(o.transform.translate) && finite3(o.transform.rotate) && finite3(o.transform.scale), "transform");
        check(o.transform.scale[0] != 0 && o.transform.scale[1] != 0 && o.transform.scale[2] != 0, "zero scale");
        check(in(o.crease, 0, 180) && std::isfinite(o.spin) && std::isfinite(o.tilt), "crease / spin / tilt");
        const auto& m = o.mesh;
        check(!m.positions.empty() && !m.triangles.empty(), "empty mesh");
        check(m.positions.size() <= 65535 && m.triangles.size() <= 65535, "mesh over the 16-bit limit");
        check(m.normals.empty() || m.normals.size() == m.positions.size(), "normals not one per position");
        check(!o.use_mesh_normals || !m.normals.empty(), "normals = \"mesh\" without normals");
        for (const auto& p : m.positions) check(finite3(p), "non-finite position");
        for (const auto& n : m.normals) check(finite3(n), "non-finite normal");
        for (const auto& t : m.triangles)
            for (const std::uint32_t i : t) check(i < m.positions.size(), "triangle index out of range");
    }
}

void draw(Scene s, int frame) {
    std::size_t triangles = 0;
    for (const auto& o : s.objects) triangles += o.mesh.triangles.size();
    if (triangles > draw_budget) return;
    s.width = std::min(s.width, 64);
    s.height = std::min(s.height, 48);
    glint::sim::RenderOptions options;
    options.frame = frame;
    glint::sim::Image fixed, reference;
    try {
        fixed = glint::sim::render_fixed(s, options);
    } catch (const SceneError&) {
        return;  // not representable in fixed point: prepare() says so
    } catch (const std::exception& e) {
        glint_fuzz::unexpected(e, "render_fixed");
    }
    try {
        reference = glint::sim::render_reference(s, options);
    } catch (const SceneError& e) {
        glint_fuzz::broken(std::string("render_reference refused a scene render_fixed drew: ") + e.what());
    } catch (const std::exception& e) {
        glint_fuzz::unexpected(e, "render_reference");
    }
    const std::size_t n = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
    if (fixed.covered.size() != n || reference.covered.size() != n) glint_fuzz::broken("image sizes differ from the scene's");
    for (std::size_t i = 0; i < n; ++i)
        if (fixed.covered[i] != reference.covered[i])
            glint_fuzz::broken("coverage differs between render_fixed and render_reference at pixel (" +
                               std::to_string(i % static_cast<std::size_t>(s.width)) + ", " +
                               std::to_string(i / static_cast<std::size_t>(s.width)) + "): fixed " +
                               std::to_string(fixed.covered[i]) + ", reference " + std::to_string(reference.covered[i]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const glint_fuzz::Workspace ws;
    static const bool meshes_copied = [] {
#ifdef GLINT_FUZZ_OBJ_DIR
        ws.copy_files(GLINT_FUZZ_OBJ_DIR, "obj");
        ws.copy_files(GLINT_FUZZ_OBJ_DIR, "scenes/meshes");
#endif
        return true;
    }();
    (void)meshes_copied;
    const std::string path = ws.write("scenes/input.toml", data, size);
    Scene scene;
    try {
        scene = glint::sim::load_scene(path);
    } catch (const SceneError& e) {
        if (std::string(e.what()).empty() || e.file().empty() || e.field().empty() || e.line() < 0)
            glint_fuzz::broken(std::string("SceneError without a file, line or field: ") + e.what());
        return 0;
    } catch (const std::exception& e) {
        glint_fuzz::unexpected(e, "load_scene");
    }
    check_scene(scene);
    draw(std::move(scene), static_cast<int>(size % 3));
    return 0;
}
