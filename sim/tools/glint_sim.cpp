// glint-sim: the host simulator. Renders a scene with glint's fixed-point core (or the double-precision
// reference), compares the two, and writes PNGs.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

namespace {

int run_render(const std::string& scene_path, const std::string& out, bool reference, bool compare_flag, const std::string& diff,
               const std::string& shading, int frame) {
    using namespace glint::sim;
    const Scene scene = load_scene(scene_path);
    RenderOptions opt;
    opt.frame = frame;
    if (!shading.empty()) {
        static const std::map<std::string, Shading> names = {{"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}};
        opt.shading = names.at(shading);  // CLI11 already checked the name
    }
    // Render everything first: nothing is written unless every step succeeded.
    const bool need_ref = reference || compare_flag || !diff.empty();
    const bool need_fixed = !reference || compare_flag || !diff.empty();
    Image fixed, ref;
    if (need_fixed) fixed = render_fixed(scene, opt);
    if (need_ref) ref = render_reference(scene, opt);
    if (compare_flag || !diff.empty()) {
        const Comparison c = compare(fixed, ref);
        std::printf("%s: fixed vs reference: %s\n", scene_path.c_str(), c.summary().c_str());
    }
    if (!out.empty()) write_png(out, reference ? ref : fixed);
    if (!diff.empty()) write_png(diff, heat_map(fixed, ref), true);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"glint-sim: render glint scenes on the host with the fixed-point core or the double-precision reference"};
    app.require_subcommand(1);

    std::string scene, out, diff, shading;
    bool reference = false, compare_flag = false;
    int frame = 0;
    CLI::App* render = app.add_subcommand("render", "render a scene to a PNG");
    render->add_option("scene", scene, "scene file (TOML, see sim/scenes/FORMAT.md)")->required();
    render->add_option("-o,--output", out, "PNG to write: what the scene's pixel format shows");
    render->add_flag("--reference", reference, "render with the double-precision reference instead of the fixed-point core");
    render->add_flag("--compare", compare_flag, "render both and print the error of the fixed-point image against the reference");
    render->add_option("--diff", diff, "write a heat map of |fixed - reference| (white = 4 LSB or more, red = coverage differs)");
    render->add_option("--shading", shading, "override every object's shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    render->add_option("--frame", frame, "turntable frame to render")->check(CLI::Range(0, 1000000));

    CLI11_PARSE(app, argc, argv);
    try {
        if (*render) {
            if (out.empty() && !compare_flag && diff.empty()) {
                std::fprintf(stderr, "glint-sim render: nothing to do: give -o FILE, --compare or --diff FILE\n");
                return 2;
            }
            return run_render(scene, out, reference, compare_flag, diff, shading, frame);
        }
    } catch (const glint::sim::SceneError& e) {
        std::fprintf(stderr, "glint-sim: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "glint-sim: %s\n", e.what());
        return 1;
    }
    return 0;
}
