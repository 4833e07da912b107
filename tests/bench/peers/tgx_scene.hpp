// The standard scene drawn by tgx (github.com/vindar/tgx), the peer the rasterizer issue's host target is set
// against: the same sphere (glint's mesh, converted to float), camera, light, material and frame size, RGB565
// with a 16-bit z-buffer, Gouraud shading, back faces culled, cleared every frame. Built only where a tgx source
// tree is given (cmake -DGLINT_TGX_SOURCE=<tgx>/src: tests/bench/CMakeLists.txt); tgx's own types stay in
// tgx_scene.cpp, which is compiled without glint's warnings.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace glint::peer {

struct FloatMesh {
    std::vector<float> positions;  // x, y, z per vertex (object space)
    std::vector<float> normals;    // unit, one per vertex
    std::vector<std::uint16_t> index;  // 3 per triangle, glint's winding
};

// What tgx is given, all read from the scene file (bench_peer_tgx.cpp).
struct SceneSetup {
    int width = 0, height = 0;
    float fov_degrees = 0, near = 0, far = 0;
    float eye[3] = {};
    float to_light[3] = {};  // world space, toward the light (glint's convention)
    float colour[3] = {};    // tgx's material colour, which its ambient and diffuse strengths scale
    float ambient = 0, diffuse = 0;
    float spin_degrees = 0, tilt_degrees = 0;
};

class TgxScene {
  public:
    // how = 0: drawTriangles (an indexed list); 1: drawMesh (tgx's Mesh3D, in chains of triangles).
    TgxScene(const FloatMesh& mesh, const SceneSetup& setup, int how);
    ~TgxScene();
    TgxScene(TgxScene&&) noexcept;
    void draw(int frame);  // clear, then the turntable's frame `frame`
    std::size_t covered() const;  // pixels whose depth is not the cleared value, after the last draw
    const std::uint16_t* pixels() const;
    int width() const;
    int height() const;

  private:
    struct State;
    std::unique_ptr<State> s;
};

}  // namespace glint::peer
