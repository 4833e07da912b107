// Renders frames of a scene for an instruction count: `valgrind --tool=callgrind --toggle-collect='*draw_frame*'
// count_render SCENE flat|gouraud|phong FRAMES` counts exactly the instructions of FRAMES frames (clear, transform,
// clip, rasterize, shade, store), repeatably, whatever else the machine is doing. .ci/bench uses it.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../../sim/render/prepare.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/scene.hpp"

namespace {

using namespace glint;

__attribute__((noinline)) void draw_frame(const sim::detail::PreparedScene& ps, std::vector<std::uint8_t>& frame,
                                          std::vector<std::uint16_t>& depth, std::vector<VertexScratch>& scratch) {
    for (std::uint16_t& z : depth) z = 0xFFFF;
    for (const sim::detail::PreparedObject& o : ps.objects) {
        render(o.render_object_for<Rgb565>(), ps.projection, ps.lights, RenderTarget<Rgb565>{{frame.data(), ps.width, ps.height, ps.width * Rgb565::bytes}, depth.data()},
               scratch.data());
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: count_render SCENE flat|gouraud|phong FRAMES\n");
        return 2;
    }
    const std::string mode = argv[2];
    sim::RenderOptions opt;
    opt.shading = mode == "flat" ? sim::Shading::flat : mode == "gouraud" ? sim::Shading::gouraud : sim::Shading::phong;
    const int frames = std::atoi(argv[3]);
    const sim::Scene scene = sim::load_scene(argv[1]);
    std::vector<sim::detail::PreparedScene> prepared;
    for (int f = 0; f < frames; ++f) {
        opt.frame = f;
        prepared.push_back(sim::detail::prepare(scene, opt));
    }
    std::size_t vertices = 0;
    for (const auto& o : prepared[0].objects) vertices = std::max(vertices, o.positions.size());
    std::vector<std::uint8_t> frame(static_cast<std::size_t>(scene.width * scene.height * Rgb565::bytes));
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(scene.width * scene.height));
    std::vector<VertexScratch> scratch(vertices);
    // Each prepared scene forms its colour ramps when first drawn (cached after): formed here, outside the
    // count, as the host benchmark's frames find them formed and firmware has them baked.
    for (const auto& ps : prepared)
        for (const sim::detail::PreparedObject& o : ps.objects) (void)o.render_object_for<Rgb565>();
    for (const auto& ps : prepared) draw_frame(ps, frame, depth, scratch);
    std::printf("%d frames\n", frames);
    return 0;
}
