// tgx drawing the standard scene (tgx_scene.hpp). Only tgx's public API: Renderer3D with the shaders the scene
// needs loaded (perspective, z-buffer, Gouraud, no texture), as its documentation advises for speed.
#include "tgx_scene.hpp"

#include <map>
#include <utility>

#include "tgx.h"

namespace glint::peer {

namespace {
constexpr tgx::Shader loaded = tgx::SHADER_PERSPECTIVE | tgx::SHADER_ZBUFFER | tgx::SHADER_GOURAUD | tgx::SHADER_NOTEXTURE;
}

struct TgxScene::State {
    SceneSetup setup;
    int how = 0;
    std::vector<tgx::fVec3> vertices, normals;
    std::vector<std::uint16_t> index, faces;
    tgx::Mesh3D<tgx::RGB565> mesh{};
    std::vector<tgx::RGB565> frame;
    std::vector<std::uint16_t> depth;
    tgx::Image<tgx::RGB565> image;
    tgx::Renderer3D<tgx::RGB565, loaded, std::uint16_t> renderer;
};

TgxScene::TgxScene(const FloatMesh& m, const SceneSetup& setup, int how) : s(new State) {
    s->setup = setup;
    s->how = how;
    const std::size_t nv = m.positions.size() / 3;
    for (std::size_t i = 0; i < nv; ++i) {
        s->vertices.push_back(tgx::fVec3(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]));
        s->normals.push_back(tgx::fVec3(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]));
    }
    s->index = m.index;
    // Mesh3D: chains of triangles (tgx's fastest form: two vertices of each triangle shared with the one
    // before), built greedily. After [V1, V2, V3] an element V4 gives [V1, V3, V4] (direction bit 0) or
    // [V3, V2, V4] (bit 1): in a mesh wound one way those are the neighbours across V3-V1 and V2-V3.
    const std::size_t nt = m.index.size() / 3;
    std::map<std::pair<std::uint16_t, std::uint16_t>, std::size_t> by_edge;  // directed edge -> its triangle
    for (std::size_t t = 0; t < nt; ++t)
        for (std::size_t k = 0; k < 3; ++k) by_edge[{m.index[3 * t + k], m.index[3 * t + (k + 1) % 3]}] = t;
    std::vector<bool> used(nt, false);
    auto third = [&](std::size_t t, std::uint16_t a, std::uint16_t b) {  // the corner of t that is neither a nor b
        for (std::size_t k = 0; k < 3; ++k)
            if (m.index[3 * t + k] != a && m.index[3 * t + k] != b) return m.index[3 * t + k];
        return m.index[3 * t];
    };
    auto unused_across = [&](std::uint16_t from, std::uint16_t to) -> long {  // the triangle with edge from -> to
        const auto it = by_edge.find({from, to});
        return it != by_edge.end() && !used[it->second] ? static_cast<long>(it->second) : -1;
    };
    auto element = [&](std::uint16_t v, bool bit) {
        s->faces.push_back(static_cast<std::uint16_t>(v | (bit ? 0x8000u : 0u)));
        s->faces.push_back(v);  // its normal's index: the vertex's own
    };
    for (std::size_t t0 = 0; t0 < nt; ++t0) {
        if (used[t0]) continue;
        used[t0] = true;
        const std::size_t length_at = s->faces.size();
        s->faces.push_back(1);
        std::uint16_t v1 = m.index[3 * t0], v2 = m.index[3 * t0 + 1], v3 = m.index[3 * t0 + 2];
        for (std::uint16_t v : {v1, v2, v3}) element(v, false);
        for (;;) {
            if (const long t = unused_across(v1, v3); t >= 0) {  // [V1, V3, V4]
                const std::uint16_t v4 = third(static_cast<std::size_t>(t), v1, v3);
                used[static_cast<std::size_t>(t)] = true;
                element(v4, false);
                v2 = v3;
                v3 = v4;
            } else if (const long u = unused_across(v3, v2); u >= 0) {  // [V3, V2, V4]
                const std::uint16_t v4 = third(static_cast<std::size_t>(u), v3, v2);
                used[static_cast<std::size_t>(u)] = true;
                element(v4, true);
                v1 = v3;
                v3 = v4;
            } else {
                break;
            }
            ++s->faces[length_at];
        }
    }
    s->faces.push_back(0);
    tgx::Mesh3D<tgx::RGB565>& me = s->mesh;
    me.id = 1;
    me.nb_vertices = static_cast<std::uint16_t>(nv);
    me.nb_texcoords = 0;
    me.nb_normals = static_cast<std::uint16_t>(nv);
    me.nb_faces = static_cast<std::uint16_t>(m.index.size() / 3);
    me.len_face = static_cast<std::uint16_t>(s->faces.size());
    me.vertice = s->vertices.data();
    me.texcoord = nullptr;
    me.normal = s->normals.data();
    me.face = s->faces.data();
    me.texture = nullptr;
    me.color = tgx::RGBf(setup.colour[0], setup.colour[1], setup.colour[2]);
    me.ambiant_strength = setup.ambient;
    me.diffuse_strength = setup.diffuse;
    me.specular_strength = 0;
    me.specular_exponent = 0;
    me.next = nullptr;
    me.bounding_box = tgx::fBox3(-1, 1, -1, 1, -1, 1);
    me.name = "sphere";

    s->frame.assign(static_cast<std::size_t>(setup.width * setup.height), tgx::RGB565(0, 0, 0));
    s->depth.assign(static_cast<std::size_t>(setup.width * setup.height), 0);
    s->image = tgx::Image<tgx::RGB565>(s->frame.data(), setup.width, setup.height);
    auto& r = s->renderer;
    r.setViewportSize(setup.width, setup.height);
    r.setImage(&s->image);
    r.setZbuffer(s->depth.data());
    r.setPerspective(setup.fov_degrees, static_cast<float>(setup.width) / static_cast<float>(setup.height), setup.near, setup.far);
    r.setLookAt(setup.eye[0], setup.eye[1], setup.eye[2], 0, 0, 0, 0, 1, 0);
    r.setLight(tgx::fVec3(-setup.to_light[0], -setup.to_light[1], -setup.to_light[2]), tgx::RGBf(1, 1, 1), tgx::RGBf(1, 1, 1), tgx::RGBf(0, 0, 0));
    r.setMaterial(tgx::RGBf(setup.colour[0], setup.colour[1], setup.colour[2]), setup.ambient, setup.diffuse, 0, 0);
    r.setShaders(tgx::SHADER_GOURAUD);
    r.setCulling(1);
}

TgxScene::~TgxScene() = default;
TgxScene::TgxScene(TgxScene&&) noexcept = default;

void TgxScene::draw(int frame) {
    auto& r = s->renderer;
    s->image.fillScreen(tgx::RGB565(0, 0, 0));
    r.clearZbuffer();
    tgx::fMat4 model;
    model.setRotate(s->setup.spin_degrees * static_cast<float>(frame), 0, 1, 0);
    model.multRotate(s->setup.tilt_degrees, 1, 0, 0);
    r.setModelMatrix(model);
    if (s->how == 0)
        r.drawTriangles(static_cast<int>(s->index.size() / 3), s->index.data(), s->vertices.data(), s->index.data(), s->normals.data());
    else
        r.drawMesh(&s->mesh, false);
}

std::size_t TgxScene::covered() const {
    std::size_t n = 0;
    for (std::uint16_t z : s->depth) n += z != 0;
    return n;
}

const std::uint16_t* TgxScene::pixels() const { return reinterpret_cast<const std::uint16_t*>(s->frame.data()); }
int TgxScene::width() const { return s->setup.width; }
int TgxScene::height() const { return s->setup.height; }

}  // namespace glint::peer
