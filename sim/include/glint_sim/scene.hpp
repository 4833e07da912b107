// glint_sim/scene.hpp — a scene as the host reads it: real numbers, before any fixed-point conversion.
//
// Conventions
//   - Right-handed world space, y up. The camera looks from `position` toward `target`; view space has the
//     camera at the origin looking down -z (OpenGL's convention). Screen row 0 is the top of the image.
//   - Angles in degrees in files and here. Colours and intensities linear, per channel r, g, b.
//   - A directional light's `direction` points from the surface toward the light (the lecture's L); a spot's
//     `axis` points from the light along its beam.
//   - Meshes are indexed triangles (polygons are triangulated when loaded), counter-clockwise seen from the
//     front. Normals, when a mesh brings them, are per vertex.
//   - The file format is documented in sim/scenes/FORMAT.md; load_scene() reads it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint::sim {

using Real3 = std::array<double, 3>;

enum class PixelFormat { rgb888, rgb565, grey8, grey4 };
enum class Shading { flat, gouraud, phong };
enum class NormalMode { angle, area, face };  // angle- or area-weighted neighbour average, or face normals only
enum class LightKind { directional, point, spot };

struct Camera {
    Real3 position{0, 0, 3};
    Real3 target{0, 0, 0};
    Real3 up{0, 1, 0};
    bool perspective = true;
    double fov_y = 60;         // degrees, perspective
    double ortho_height = 2;   // world units covered vertically, orthographic
    double near = 0.1, far = 100;
};

struct LightDesc {
    LightKind kind = LightKind::directional;
    Real3 intensity{1, 1, 1};
    Real3 direction{0, 0, 1};  // directional: toward the light
    Real3 position{0, 0, 0};   // point, spot
    Real3 axis{0, 0, -1};      // spot
    double a = 1, b = 0, c = 0;
    double cutoff = 90;        // spot, degrees in [0, 90]
    double falloff = 0;        // spot exponent p: 0 or >= 1
};

struct MaterialDesc {
    std::string name;
    Real3 ka{0.2, 0.2, 0.2}, kd{0.8, 0.8, 0.8}, ks{0, 0, 0};
    double n = 32;             // specular exponent, [1, 1e6]
    bool blinn = false;        // Blinn-Phong (N·H)^n instead of Phong (R·V)^n
};

struct MeshData {
    std::vector<Real3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<Real3> normals;  // empty, or one per position
};

struct Transform {
    Real3 translate{0, 0, 0};
    Real3 rotate{0, 0, 0};  // degrees about x, then y, then z (applied in that order)
    Real3 scale{1, 1, 1};
};

struct ObjectDesc {
    std::string name;
    MeshData mesh;
    std::size_t material = 0;   // index into Scene::materials
    Transform transform;
    Shading shading = Shading::gouraud;
    NormalMode normals = NormalMode::angle;
    bool use_mesh_normals = false;  // use the normals the mesh file brings instead of estimating them
    double crease = 180;        // degrees: neighbouring faces further apart than this keep separate normals
    bool cull_backfaces = true;
    bool perspective_correct = false;
    double spin = 0;            // turntable: degrees per frame about the world y axis (after `transform`)
    double tilt = 0;            // degrees about the world x axis, applied after the spin
};

struct Scene {
    std::string source;         // the file it came from
    int width = 240, height = 240;
    PixelFormat format = PixelFormat::rgb888;
    Real3 background{0, 0, 0};
    Camera camera;
    Real3 ambient{0.2, 0.2, 0.2};
    std::vector<LightDesc> lights;
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
};

// A scene file that cannot be used: where, and why. what() is "file:line: field: message".
class SceneError : public std::runtime_error {
public:
    SceneError(std::string file, int line, std::string field, const std::string& message);
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& field() const { return field_; }

private:
    std::string file_;
    int line_;
    std::string field_;
};

Scene load_scene(const std::string& path);

// Built-in primitives (also reachable from scene files), all counter-clockwise outward.
MeshData uv_sphere(int slices, int stacks, double radius = 1);
MeshData cube(double size = 1);
MeshData torus(double major, double minor, int major_segments, int minor_segments);
MeshData plane(double width, double depth, int segments_x = 1, int segments_z = 1);
// The Utah teapot, tessellated from Newell's Bézier patches read at run time from `patch_file` (a binary
// Open Inventor file; by default the one of Debian's package inventor-data): segments × segments quads per
// patch, welded across seams, in [-1, 1]³, no normals. See sim/scene/teapot.cpp. Throws std::invalid_argument
// for segments < 2, std::runtime_error naming the file when it is missing or not a readable patch file.
inline constexpr const char* teapot_patches_path = "/usr/share/inventor/data/models/household/teapot.iv";
MeshData teapot(int segments = 8, const std::string& patch_file = teapot_patches_path);
MeshData load_obj(const std::string& path);  // throws SceneError naming the file

}  // namespace glint::sim
