// The standard scene (sim/scenes/standard.toml) drawn by tgx, timed as bench_render times glint: Google
// Benchmark, one turntable frame per iteration (cleared, drawn), Gouraud. The mesh is glint's own (its
// positions and estimated normals, converted to float), so both draw the same triangles; the camera, light,
// material, culling and frame size are read from the scene file. .ci/bench-peers runs this beside
// bench_render and writes docs/peers.md.
//
//   build/peers/tests/bench/bench_peer_tgx [--benchmark_filter=...]     (GLINT_PEER_FRAME=f.ppm: frame 0 to f.ppm)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "../../../sim/render/prepare.hpp"
#include "glint_sim/quantize.hpp"
#include "glint_sim/scene.hpp"
#include "tgx_scene.hpp"

namespace {

using namespace glint;

peer::TgxScene make_scene(int how) {
    const sim::Scene scene = sim::load_scene(std::string(GLINT_SCENES) + "/standard.toml");
    sim::RenderOptions opt;
    opt.shading = sim::Shading::gouraud;
    const sim::detail::PreparedScene ps = sim::detail::prepare(scene, opt);
    const sim::detail::PreparedObject& o = ps.objects.at(0);
    if (scene.lights.size() != 1 || scene.lights[0].kind != sim::LightKind::directional || o.vertex_normals.empty())
        throw std::runtime_error("standard.toml: one directional light and one normal per vertex expected");
    peer::FloatMesh mesh;
    for (const auto& p : o.positions)
        for (q16_16 c : {p.x, p.y, p.z}) mesh.positions.push_back(static_cast<float>(sim::real(c)));
    for (const auto& n : o.vertex_normals)
        for (q2_30 c : {n.x, n.y, n.z}) mesh.normals.push_back(static_cast<float>(sim::real(c)));
    mesh.index = o.index;
    peer::SceneSetup setup;
    setup.width = scene.width;
    setup.height = scene.height;
    setup.fov_degrees = static_cast<float>(scene.camera.fov_y);
    setup.near = static_cast<float>(scene.camera.near);
    setup.far = static_cast<float>(scene.camera.far);
    for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(k);
        setup.eye[k] = static_cast<float>(scene.camera.position[i]);
        setup.to_light[k] = static_cast<float>(scene.lights[0].direction[i]);
    }
    const sim::ObjectDesc& od = scene.objects.at(0);
    const sim::MaterialDesc& m = scene.materials.at(od.material);
    // tgx scales one colour by an ambient and a diffuse strength: the colour kd, the diffuse strength 1 and
    // the ambient ka / kd, which must be the same in every channel.
    setup.diffuse = 1;
    setup.ambient = static_cast<float>(m.ka[0] / m.kd[0]);
    for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (std::fabs(m.ka[i] - setup.ambient * m.kd[i]) > 1e-6) throw std::runtime_error("standard.toml: ka a multiple of kd expected");
        setup.colour[k] = static_cast<float>(m.kd[i]);
    }
    setup.spin_degrees = static_cast<float>(od.spin);
    setup.tilt_degrees = static_cast<float>(od.tilt);
    return peer::TgxScene(mesh, setup, how);
}

// GLINT_PEER_FRAME=file.ppm: frame 0 as tgx draws it, for a look (binary PPM).
void write_frame_if_asked(const peer::TgxScene& tgx) {
    const int width = tgx.width(), height = tgx.height();
    const char* path = std::getenv("GLINT_PEER_FRAME");
    if (path == nullptr) return;
    std::FILE* f = std::fopen(path, "wb");
    if (f == nullptr) throw std::runtime_error(std::string("GLINT_PEER_FRAME: cannot write ") + path);
    std::fprintf(f, "P6 %d %d 255\n", width, height);
    for (int i = 0; i < width * height; ++i) {
        const unsigned v = tgx.pixels()[i];
        const unsigned char rgb[3] = {static_cast<unsigned char>((v >> 11) * 255 / 31), static_cast<unsigned char>(((v >> 5) & 63) * 255 / 63),
                                      static_cast<unsigned char>((v & 31) * 255 / 31)};
        std::fwrite(rgb, 1, 3, f);
    }
    if (std::fclose(f) != 0) throw std::runtime_error(std::string("GLINT_PEER_FRAME: cannot write ") + path);
}

void tgx_standard(benchmark::State& state, int how) {
    peer::TgxScene tgx = make_scene(how);
    tgx.draw(0);
    write_frame_if_asked(tgx);
    int f = 0;
    for (auto _ : state) {
        tgx.draw(f);
        f = (f + 1) % 180;
        benchmark::DoNotOptimize(tgx.pixels());
        benchmark::ClobberMemory();
    }
    state.counters["pixels"] = static_cast<double>(tgx.covered());
}

}  // namespace

BENCHMARK_CAPTURE(tgx_standard, gouraud_triangles, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tgx_standard, gouraud_mesh, 1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
