// tests/fuzz/fuzz_obj.cpp — the Wavefront OBJ loader (load_obj, sim/scene/obj.cpp, over tinyobjloader) on
// arbitrary bytes.
//
// The promise checked: any file gives either a mesh or a glint::sim::SceneError naming the file — never a
// crash, a hang, another exception or a sanitizer report. A mesh that loads must be what scene.hpp says:
// triangles indexing its positions, normals empty or one per position, finite numbers. The file is read twice,
// as the scene loader reads it (with and without its normals): both readings succeed or fail together, and
// give the same triangles over the same positions (the reading with normals only splits vertices).
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_support.hpp"
#include "glint_sim/scene.hpp"

using glint::sim::MeshData;
using glint::sim::SceneError;

namespace glint::sim::detail {
// sim/scene/obj.cpp (also declared by scene_loader.cpp, its user): load_obj that may ignore the normals and
// tells the lines of the first face with and without them.
MeshData load_obj_faces(const std::string& path, bool use_normals, int& first_face_with_normals, int& first_face_without_normals);
}  // namespace glint::sim::detail

namespace {

void check(bool ok, const std::string& what) {
    if (!ok) glint_fuzz::broken("load_obj returned a mesh that breaks its promises: " + what);
}

bool finite3(const glint::sim::Real3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

void check_mesh(const MeshData& m) {
    check(!m.positions.empty() && !m.triangles.empty(), "empty mesh");
    check(m.normals.empty() || m.normals.size() == m.positions.size(), "normals not one per position");
    for (const auto& p : m.positions) check(finite3(p), "non-finite position");
    for (const auto& n : m.normals) check(finite3(n), "non-finite normal");
    for (const auto& t : m.triangles)
        for (const std::uint32_t i : t) check(i < m.positions.size(), "triangle index out of range");
}

// Loads, or returns false on a SceneError (checked to name the file).
bool load(const std::string& path, bool use_normals, MeshData& out, int& with, int& without, std::string& error) {
    try {
        out = glint::sim::detail::load_obj_faces(path, use_normals, with, without);
        return true;
    } catch (const SceneError& e) {
        if (e.file() != path) glint_fuzz::broken("SceneError names '" + e.file() + "', not the OBJ file: " + e.what());
        if (e.field().empty() || e.line() < 0) glint_fuzz::broken(std::string("SceneError without a field or line: ") + e.what());
        error = e.what();
        return false;
    } catch (const std::exception& e) {
        glint_fuzz::unexpected(e, "load_obj");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const glint_fuzz::Workspace ws;
    const std::string path = ws.write("input.obj", data, size);

    // The public entry point (normals kept when every corner names one).
    MeshData mesh;
    bool loaded = false;
    try {
        mesh = glint::sim::load_obj(path);
        loaded = true;
    } catch (const SceneError& e) {
        if (e.file() != path) glint_fuzz::broken("SceneError names '" + e.file() + "', not the OBJ file: " + e.what());
    } catch (const std::exception& e) {
        glint_fuzz::unexpected(e, "load_obj");
    }

    MeshData split, plain;
    int with = 0, without = 0, with2 = 0, without2 = 0;
    std::string split_error, plain_error;
    const bool split_ok = load(path, true, split, with, without, split_error);
    const bool plain_ok = load(path, false, plain, with2, without2, plain_error);
    if (split_ok != loaded) glint_fuzz::broken("load_obj and load_obj_faces(use_normals = true) disagree");
    if (split_ok != plain_ok)
        glint_fuzz::broken("the file loads " + std::string(split_ok ? "with" : "without") + " its normals but not " +
                           (split_ok ? "without: " + plain_error : "with: " + split_error));
    if (!split_ok) return 0;

    check_mesh(split);
    check_mesh(plain);
    check(with == with2 && without == without2, "the first-face lines depend on use_normals");
    check(with > 0 || without > 0, "faces but no first face");
    check(plain.normals.empty(), "normals kept although use_normals = false");
    check(split.normals.empty() == (without != 0), "normals kept although a face has none, or dropped although all have");
    check(split.triangles.size() == plain.triangles.size(), "triangle counts differ with and without normals");
    check(split.positions.size() >= plain.positions.size(), "splitting by normals lost vertices");
    for (std::size_t t = 0; t < split.triangles.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k)
            check(split.positions[split.triangles[t][k]] == plain.positions[plain.triangles[t][k]],
                  "triangle " + std::to_string(t) + " corner " + std::to_string(k) + " moved when split by normals");
    return 0;
}
