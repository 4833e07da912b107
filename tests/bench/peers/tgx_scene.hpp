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

struct SceneSetup {
    int width = 240, height = 240;
    float fov_degrees = 90, near = 0.1f, far = 10;
    float eye[3] = {0, 0, 1.55f};
    float to_light[3] = {1, 1, 1};  // world space, toward the light (glint's convention)
    float colour[3] = {1, 0.6f, 0.2f};
    float ambient = 0.2f, diffuse = 0.8f;
    float spin_degrees = 2, tilt_degrees = 20;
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

  private:
    struct State;
    std::unique_ptr<State> s;
};

}  // namespace glint::peer
