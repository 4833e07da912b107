// glint-sim: the host simulator. Renders a scene with glint's fixed-point core (or the double-precision
// reference), compares the two, and writes PNGs.
#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "glint_sim/bake.hpp"
#include "glint_sim/bus_record.hpp"
#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"
#include "panel_gallery.hpp"
#include "report.hpp"
#include "view.hpp"

namespace {

const std::map<std::string, glint::sim::Shading>& shading_names();

// What `render` writes besides the PNG: the firmware's view of the frame.
struct FrameOutputs {
    bool checksum = false;  // print glint/checksum.hpp's FNV-1a of the stored frame
    std::string raw;        // write the stored frame: the format's bytes per pixel, row-major, no header
};

int run_render(const std::string& scene_path, const std::string& out, bool reference, bool compare_flag, const std::string& diff,
               const std::string& shading, int frame, const FrameOutputs& frame_out) {
    using namespace glint::sim;
    const Scene scene = load_scene(scene_path);
    RenderOptions opt;
    opt.frame = frame;
    if (!shading.empty()) {
        opt.shading = shading_names().at(shading);  // CLI11 already checked the name
    }
    // Render everything first: nothing is written unless every step succeeded.
    const bool need_ref = reference || compare_flag || !diff.empty();
    const bool need_fixed = !reference || compare_flag || !diff.empty() || frame_out.checksum || !frame_out.raw.empty();
    Image fixed, ref;
    if (need_fixed) fixed = render_fixed(scene, opt);
    if (need_ref) ref = render_reference(scene, opt);
    if (compare_flag || !diff.empty()) {
        const Comparison c = compare(fixed, ref);
        std::printf("%s: fixed vs reference: %s\n", scene_path.c_str(), c.summary().c_str());
    }
    if (!out.empty()) write_png(out, reference ? ref : fixed);
    if (!diff.empty()) write_png(diff, heat_map(fixed, ref), true);
    if (!frame_out.raw.empty()) {
        const std::string tmp = frame_out.raw + ".tmp";
        {
            std::ofstream file(tmp, std::ios::binary);
            file.write(reinterpret_cast<const char*>(fixed.stored.data()), static_cast<std::streamsize>(fixed.stored.size()));
            if (!file) throw std::runtime_error(frame_out.raw + ": cannot write");
        }
        std::filesystem::rename(tmp, frame_out.raw);
    }
    if (frame_out.checksum) std::printf("%s: frame %d: checksum 0x%08x\n", scene_path.c_str(), frame, checksum(fixed));
    return 0;
}

// `render --panel`: the scene at the panel's size and format, through its driver into its emulator; the PNG
// is what the glass shows. Prints the bytes the bus carried and the frame rate they allow at the rated clock.
struct PanelChoice {
    std::string name;
    int rotation = 0;
    std::string dither = "diffusion";
    std::string stream;  // write the bus traffic (glint_sim/bus_record.hpp)
};

int run_render_panel(const std::string& scene_path, const std::string& out, const std::string& shading, int frame, const PanelChoice& choice) {
    using namespace glint::sim;
    const glint::panel::PanelSpec* spec = find_panel(choice.name);
    if (spec == nullptr) {
        std::string names;
        for (const std::string& n : panel_names()) names += " " + n;
        std::fprintf(stderr, "glint-sim render: unknown panel \"%s\" (panels:%s)\n", choice.name.c_str(), names.c_str());
        return 2;
    }
    const Scene scene = load_scene(scene_path);
    RenderOptions opt;
    opt.frame = frame;
    if (!shading.empty()) opt.shading = shading_names().at(shading);
    PanelOptions po;
    po.rotation = static_cast<glint::panel::Rotation>(choice.rotation / 90);
    po.dither = choice.dither == "threshold" ? glint::panel::Dither::threshold
                : choice.dither == "bayer"   ? glint::panel::Dither::bayer
                                             : glint::panel::Dither::diffusion;
    PanelFrame f = render_for_panel(scene, *spec, po, opt);
    const std::unique_ptr<PanelEmulator> emu = PanelEmulator::make(*spec);
    init_panel(*emu, *spec, po.rotation);
    const PanelEmulator::Stats init = emu->stats();
    send_frame(*emu, f);
    emu->finish();
    const std::uint64_t bytes = emu->stats().command_bytes + emu->stats().data_bytes - init.command_bytes - init.data_bytes;
    if (!out.empty()) write_png(out, glass_image(*spec, emu->glass()));
    if (!choice.stream.empty()) {
        std::ostringstream text;
        RecordingBus rec(text);
        init_panel(rec, *spec, po.rotation);
        send_frame(rec, f);
        const std::string tmp = choice.stream + ".tmp";
        {
            std::ofstream file(tmp, std::ios::binary);
            file << text.str();
            if (!file) throw std::runtime_error(choice.stream + ": cannot write");
        }
        std::filesystem::rename(tmp, choice.stream);
    }
    std::printf("%s: %s at %d degrees: %llu bytes a frame (%u of them pixels), %.1f frames/s at the rated %.2f MHz\n", scene_path.c_str(),
                spec->name, choice.rotation, static_cast<unsigned long long>(bytes),
                glint::panel::wire_bytes(glint::panel::wire_of(spec->controller), f.width, f.height),
                static_cast<double>(spec->max_spi_hz) / (8.0 * static_cast<double>(bytes)), spec->max_spi_hz / 1e6);
    return 0;
}

const std::map<std::string, glint::sim::Shading>& shading_names() {
    static const std::map<std::string, glint::sim::Shading> names = {
        {"flat", glint::sim::Shading::flat}, {"gouraud", glint::sim::Shading::gouraud}, {"phong", glint::sim::Shading::phong}};
    return names;
}

const char* shading_name(glint::sim::Shading s) {
    return s == glint::sim::Shading::flat ? "flat" : s == glint::sim::Shading::gouraud ? "Gouraud" : "Phong";
}

// The gallery: every entry of the manifest rendered by both renderers, with a Markdown page.
int run_gallery(const std::string& manifest_path, const std::string& out_dir) {
    using namespace glint::sim;
    namespace fs = std::filesystem;
    toml::table manifest;
    try {
        manifest = toml::parse_file(manifest_path);
    } catch (const toml::parse_error& e) {
        throw SceneError(manifest_path, static_cast<int>(e.source().begin.line), "gallery", std::string(e.description()));
    }
    const toml::array* entries = manifest["entry"].as_array();
    if (entries == nullptr || entries->empty()) throw SceneError(manifest_path, 0, "entry", "the gallery has no [[entry]]");

    struct Item {
        std::string title, caption, scene;
        std::vector<std::pair<std::string, std::string>> rows;  // (mode label, Markdown row)
    };
    std::vector<Item> items;
    std::vector<std::pair<std::string, Image>> files;  // written only when every entry rendered
    for (const toml::node& n : *entries) {
        const toml::table* e = n.as_table();
        auto line = [&] { return static_cast<int>(n.source().begin.line); };
        if (e == nullptr) throw SceneError(manifest_path, line(), "entry", "expected a table");
        for (auto&& [k, v] : *e)
            if (k != "scene" && k != "title" && k != "caption" && k != "modes")
                throw SceneError(manifest_path, static_cast<int>(v.source().begin.line), std::string(k.str()),
                                 "unknown key (expected scene, title, caption, modes)");
        Item item;
        item.scene = e->get_as<std::string>("scene") ? e->get_as<std::string>("scene")->get() : "";
        item.title = e->get_as<std::string>("title") ? e->get_as<std::string>("title")->get() : item.scene;
        item.caption = e->get_as<std::string>("caption") ? e->get_as<std::string>("caption")->get() : "";
        if (item.scene.empty()) throw SceneError(manifest_path, line(), "scene", "required key missing");
        const std::string scene_path = (fs::path(manifest_path).parent_path() / item.scene).string();
        const Scene scene = load_scene(scene_path);
        std::vector<std::optional<Shading>> modes;
        if (const toml::array* m = e->get_as<toml::array>("modes")) {
            for (const toml::node& mn : *m) {
                const auto* name = mn.as_string();
                if (name == nullptr || shading_names().count(name->get()) == 0)
                    throw SceneError(manifest_path, static_cast<int>(mn.source().begin.line), "modes", "expected \"flat\", \"gouraud\" or \"phong\"");
                modes.push_back(shading_names().at(name->get()));
            }
        } else {
            modes.push_back(std::nullopt);
        }
        const std::string stem = fs::path(item.scene).stem().string();
        for (const auto& mode : modes) {
            RenderOptions opt;
            opt.shading = mode;
            const Image fixed = render_fixed(scene, opt), ref = render_reference(scene, opt);
            const Comparison c = compare(fixed, ref);
            const std::string name = mode ? stem + "_" + std::string(shading_name(*mode)) : stem;
            std::string lower = name;
            for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
            files.push_back({lower + ".png", fixed});
            files.push_back({lower + "_ref.png", ref});
            files.push_back({lower + "_diff.png", heat_map(fixed, ref)});
            std::ostringstream row, err;
            err.setf(std::ios::fixed);
            err.precision(2);
            err << "max " << c.max_all() << " LSB, mean " << (c.mean_error[0] + c.mean_error[1] + c.mean_error[2]) / 3 << " LSB, PSNR ";
            if (std::isinf(c.psnr)) err << "inf"; else err << c.psnr;
            err << " dB, " << 100 * c.exact_share << " % exact, " << c.coverage_mismatches << " coverage mismatches";
            const std::string label = mode ? shading_name(*mode) : "as in the scene";
            row << "| " << label << " | ![](" << lower << ".png) | ![](" << lower << "_ref.png) | ![](" << lower << "_diff.png) | " << err.str()
                << " |";
            item.rows.push_back({label, row.str()});
            std::printf("%-28s %-16s %s\n", item.scene.c_str(), label.c_str(), err.str().c_str());
        }
        items.push_back(std::move(item));
    }

    fs::create_directories(out_dir);
    for (const auto& [file, image] : files) write_png((fs::path(out_dir) / file).string(), image, file.find("_diff") != std::string::npos);
    std::ostringstream md;
    md << "# Gallery\n\n"
       << "Generated by `glint-sim gallery sim/scenes/gallery.toml -o docs/gallery`; do not edit. Each scene rendered by glint's\n"
       << "fixed-point core (what the firmware draws), by the double-precision reference renderer, and the difference\n"
       << "(white = 4 LSB or more, red = coverage differs; the background is dark blue). Errors are per channel, in\n"
       << "8-bit LSB, over the covered pixels.\n";
    for (const Item& it : items) {
        md << "\n## " << it.title << "\n\n" << it.caption << " (`" << it.scene << "`)\n\n"
           << "| shading | fixed point | reference | difference | error |\n|---|---|---|---|---|\n";
        for (const auto& r : it.rows) md << r.second << "\n";
    }
    const fs::path index = fs::path(out_dir) / "README.md";
    std::ofstream(index.string() + ".tmp") << md.str();
    fs::rename(index.string() + ".tmp", index);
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
    FrameOutputs frame_out;
    render->add_flag("--checksum", frame_out.checksum,
                     "print the FNV-1a checksum of the frame as firmware stores it (glint/checksum.hpp), for comparison with a device");
    render->add_option("--raw", frame_out.raw, "write the frame as firmware stores it: the format's bytes per pixel, row-major, no header");
    PanelChoice panel;
    auto* panel_opt = render->add_option("--panel", panel.name,
                                         "show the scene on a panel: rendered at its size and format, sent through glint's driver "
                                         "into its emulator; -o writes what the glass shows");
    render->add_option("--rotation", panel.rotation, "with --panel: 0, 90, 180 or 270 degrees counter-clockwise")
        ->check(CLI::IsMember({0, 90, 180, 270}))
        ->needs(panel_opt);
    render->add_option("--dither", panel.dither, "with --panel, for one-bit panels: threshold, bayer or diffusion (Floyd-Steinberg)")
        ->check(CLI::IsMember({"threshold", "bayer", "diffusion"}))
        ->needs(panel_opt);
    render->add_option("--stream", panel.stream,
                       "with --panel: write what the driver sent (init and the frame) as text: C/D lines of hex bytes with "
                       "D/C low/high, R 1/0 reset, W ms delays")
        ->needs(panel_opt);

    std::string manifest, gallery_out = "docs/gallery";
    CLI::App* gallery = app.add_subcommand("gallery", "render every entry of a gallery manifest with both renderers, and a Markdown page");
    gallery->add_option("manifest", manifest, "gallery manifest (TOML), e.g. sim/scenes/gallery.toml")->required();
    gallery->add_option("-o,--output", gallery_out, "directory for the PNGs and README.md");

    std::string panels_scene, panels_out = "docs/panels";
    int panels_frame = 0;
    CLI::App* panels = app.add_subcommand("panels", "show a scene on every panel glint drives (driver -> emulator), PNGs and a Markdown page");
    panels->add_option("scene", panels_scene, "scene file (TOML)")->required();
    panels->add_option("-o,--output", panels_out, "directory for the PNGs and README.md");
    panels->add_option("--frame", panels_frame, "turntable frame")->check(CLI::Range(0, 1000000));

    std::string bake_scene, bake_out, bake_name = "baked_scene";
    int bake_frames = 1;
    CLI::App* bake = app.add_subcommand("bake", "write a scene as a C++ header of constant fixed-point data for firmware (glint/baked.hpp)");
    bake->add_option("scene", bake_scene, "scene file (TOML)")->required();
    bake->add_option("-o,--output", bake_out, "header to write")->required();
    bake->add_option("--frames", bake_frames, "turntable frames to bake")->check(CLI::Range(1, 3600));
    std::string bake_shading;
    bool bake_depth = false;
    bake->add_flag("--depth-buffer", bake_depth, "keep the z-buffer even where the scene needs none (a single convex culled object)");
    bool bake_no_clusters = false;
    bake->add_flag("--no-clusters", bake_no_clusters, "no face clusters (a smaller image: each back face tested on its own)");
    bake->add_option("--shading", bake_shading, "override every object's shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    bake->add_option("--name", bake_name, "name of the C++ struct")->check([](const std::string& s) {
        bool ok = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
        for (char c : s) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        return ok ? std::string() : std::string("must be a C++ identifier");
    });

    // view: options are checked by run_view (exit code 2 with a message), not by CLI11.
    glint::sim::ViewOptions view_opt;
    CLI::App* view = app.add_subcommand("view", "show a scene on an emulated panel in a live window, paced to the panel's SPI bus");
    view->add_option("scene", view_opt.scene, "scene file (TOML)")->required();
    view->add_option("--panel", view_opt.panel, "panel (glint/panel/panels.hpp), e.g. st7789_240x240")->required();
    view->add_option("--rotation", view_opt.rotation, "0, 90, 180 or 270 degrees counter-clockwise (key R: the next one)");
    view->add_option("--dither", view_opt.dither, "for one-bit panels: threshold, bayer or diffusion");
    view->add_option("--scale", view_opt.scale, "window pixels per panel pixel (default: the largest that fits 960x720)");
    view->add_option("--spi-hz", view_opt.spi_hz, "SPI clock the frames are paced to (default: the panel's rated clock)");
    view->add_option("--shading", view_opt.shading, "start with every object flat, gouraud or phong (keys F, G, P)");
    view->add_option("--pause-at", view_opt.pause_at, "animate frames 0..K, then hold frame K and print \"SHOWING frame K\"");

    // report: options are checked by run_report (exit code 2 with a message), unknown ones included.
    glint::sim::report::Options report_opt;
    CLI::App* report = glint::sim::report::add_command(app, report_opt);

    CLI11_PARSE(app, argc, argv);
    try {
        if (*render) {
            if (out.empty() && !compare_flag && diff.empty() && !frame_out.checksum && frame_out.raw.empty() && panel.name.empty()) {
                std::fprintf(stderr, "glint-sim render: nothing to do: give -o FILE, --compare, --diff FILE, --checksum, --raw FILE or --panel NAME\n");
                return 2;
            }
            if (!panel.name.empty()) {
                if (reference || compare_flag || !diff.empty() || frame_out.checksum || !frame_out.raw.empty()) {
                    std::fprintf(stderr, "glint-sim render: --panel takes -o, --frame, --shading, --rotation and --dither only\n");
                    return 2;
                }
                return run_render_panel(scene, out, shading, frame, panel);
            }
            return run_render(scene, out, reference, compare_flag, diff, shading, frame, frame_out);
        }
        if (*gallery) return run_gallery(manifest, gallery_out);
        if (*panels) return glint::sim::run_panel_gallery(panels_scene, panels_out, panels_frame);
        if (*view) return glint::sim::run_view(view_opt);
        if (*report) return glint::sim::report::run_report(report_opt, report->remaining());
        if (*bake) {
            glint::sim::BakeOptions opt;
            opt.frames = bake_frames;
            opt.name = bake_name;
            opt.source = bake_scene;
            if (!bake_shading.empty()) opt.shading = shading_names().at(bake_shading);
            opt.depth_buffer = bake_depth;
            opt.clusters = !bake_no_clusters;
            const std::string text = glint::sim::bake_header(glint::sim::load_scene(bake_scene), opt);
            const std::string tmp = bake_out + ".tmp";
            {
                std::ofstream file(tmp, std::ios::binary);
                file << text;
                if (!file) throw std::runtime_error(bake_out + ": cannot write");
            }
            std::filesystem::rename(tmp, bake_out);
            return 0;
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
