// glint-sim report: a sweep of configurations, each measured for error against the double-precision reference
// and for run time; report.csv, report.md (Pareto-optimal rows marked) and report.svg. See report.hpp.
#include "report.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../render/prepare.hpp"
#include "glint/pixel_format.hpp"
#include "glint/render.hpp"
#include "glint_sim/bake.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"

namespace glint::sim::report {

namespace {

namespace fs = std::filesystem;

// A mistake in the options or input files: a message, exit code 2.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The benchmark scenes (tests/bench, tests/mcu): their sphere is also drawn at other densities and with the
// other normal estimations.
bool is_standard(const std::string& file) { return file == "standard.toml" || file == "standard_specular.toml"; }

std::string shading_key(Shading s) { return s == Shading::flat ? "flat" : s == Shading::gouraud ? "gouraud" : "phong"; }
std::string shading_label(Shading s) { return s == Shading::flat ? "flat" : s == Shading::gouraud ? "Gouraud" : "Phong"; }
std::string normals_key(NormalMode m) { return m == NormalMode::angle ? "angle" : m == NormalMode::area ? "area" : "face"; }

// A normals override: an estimation mode of the core, or the mesh's own (a primitive's analytic normals).
struct NormalChoice {
    bool analytic = false;
    NormalMode mode = NormalMode::angle;
    std::string key() const { return analytic ? "analytic" : normals_key(mode); }
};

// One accuracy measurement: a scene with its shading, specular model, mesh and normals. Band height and
// depth buffer vary the time only (Row).
struct Unit {
    std::string file, path;
    Shading shading = Shading::gouraud;
    int spec = -1;          // -1: the scene has no specular term; 0: Phong (R·V)^n; 1: Blinn-Phong (N·H)^n
    bool spec_own = true;   // the scene's own specular model
    int segments = 0;       // 0: the scene's mesh; else every object a UV sphere of segments x segments
    std::optional<NormalChoice> normals;  // every object's normals, or the scene's own
    bool own() const { return spec_own && segments == 0 && !normals; }
};

struct Row {
    Unit u;
    int band = 0;         // rows per band; 0: the whole frame
    bool depth = true;    // the 16-bit z-buffer
    std::size_t unit = 0; // index of its unit: rows of one unit share the error
    std::size_t triangles = 0;
    std::string mesh, normals;
    Comparison err, fx;   // against the ideal image; against the reference of the same algorithm
    double mean = 0, max = 0, fx_mean = 0;  // rounded as printed
    double host_ms = 0;
    int frames = 0, reps = 0;
    std::optional<double> m3, m0;
    bool pareto_host = false, pareto_m3 = false;
};

std::string fixed(double v, int decimals) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}
// v rounded as fixed(v, decimals) prints it: the Pareto front is computed on the printed values, so anyone
// reading the CSV finds the same front.
double rounded(double v, int decimals) { return std::strtod(fixed(v, decimals).c_str(), nullptr); }
std::string psnr_text(const Comparison& c, int decimals) {
    if (c.covered == 0) return "";
    return std::isinf(c.psnr) ? "inf" : fixed(c.psnr, decimals);
}
std::string thousands(double v) {
    std::string s = fixed(v, 0), out;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        out += s[i];
        if (i + 1 < n && (n - i - 1) % 3 == 0) out += ',';
    }
    return out;
}
double mean3(const double (&v)[3]) { return (v[0] + v[1] + v[2]) / 3; }

std::vector<std::string> example_scenes(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".toml" && e.path().filename() != "gallery.toml") out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

bool has_specular(const Scene& s) {
    for (const ObjectDesc& o : s.objects) {
        const MaterialDesc& m = s.materials.at(o.material);
        if (m.ks[0] > 0 || m.ks[1] > 0 || m.ks[2] > 0) return true;
    }
    return false;
}
// The scene's own specular model: 0 Phong, 1 Blinn-Phong, -2 mixed.
int own_spec(const Scene& s) {
    int model = -1;
    for (const ObjectDesc& o : s.objects) {
        const MaterialDesc& m = s.materials.at(o.material);
        if (m.ks[0] <= 0 && m.ks[1] <= 0 && m.ks[2] <= 0) continue;
        const int here = m.blinn ? 1 : 0;
        if (model == -1) model = here;
        else if (model != here) return -2;
    }
    return model;
}

Scene variant_scene(const Scene& base, const Unit& u) {
    Scene s = base;
    if (u.spec >= 0)
        for (MaterialDesc& m : s.materials) m.blinn = u.spec == 1;
    for (ObjectDesc& o : s.objects) {
        if (u.segments > 0) {
            double r = 0;
            for (const Real3& p : o.mesh.positions) r = std::max(r, std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
            o.mesh = uv_sphere(u.segments, u.segments, r);
            o.use_mesh_normals = false;
        }
        if (u.normals) {
            o.normals = u.normals->mode;
            o.use_mesh_normals = u.normals->analytic;
        }
    }
    return s;
}

// What the error is measured against: the variant drawn by the reference with the model at every pixel; the
// standard sphere with its analytic normals (the surface it stands for), other scenes with their own.
Scene ideal_scene(const Scene& variant, const Unit& u) {
    Scene s = variant;
    if (is_standard(u.file))
        for (ObjectDesc& o : s.objects)
            if (!o.mesh.normals.empty()) o.use_mesh_normals = true;
    return s;
}

std::string normals_text(const Scene& s) {
    std::string text;
    for (const ObjectDesc& o : s.objects) {
        const std::string here = o.use_mesh_normals && !o.mesh.normals.empty() ? "the mesh's" : normals_key(o.normals);
        if (text.empty()) text = here;
        else if (text != here) return "per object";
    }
    return text;
}

// ---------------------------------------------------------------------------------------------------------
// Drawing: the fixed-point core into the scene's pixel format (timed) or into the shaded colour itself
// (Capture, as render_fixed keeps it: to assert that bands and the missing z-buffer change nothing).

using detail::Capture;

struct Buffers {
    std::vector<std::uint8_t> pixels;
    std::vector<std::uint16_t> depth;
    std::vector<std::vector<VertexScratch>> scratch;  // one per object: later bands reuse its vertices
};

// One frame, band by band (band_rows 0: whole), as firmware draws it: each band cleared (colour and depth)
// and every object drawn into it; sink(y0, rows) after each band.
template <typename Format, typename Sink>
void draw_frame(const detail::PreparedScene& ps, int band_rows, bool use_depth, const std::uint8_t* clear_px, Buffers& b,
                Sink&& sink) {
    const int w = ps.width, h = ps.height;
    const int step = band_rows > 0 ? band_rows : h;
    constexpr std::size_t bytes = static_cast<std::size_t>(Format::bytes);
    for (int y0 = 0; y0 < h; y0 += step) {
        const int rows = std::min(step, h - y0);
        const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(rows);
        for (std::size_t i = 0; i < n; ++i) std::memcpy(&b.pixels[i * bytes], clear_px, bytes);
        if (use_depth) std::fill_n(b.depth.begin(), n, std::uint16_t{0xFFFF});
        const RenderTarget<Format> target{{b.pixels.data(), w, rows, w * Format::bytes}, use_depth ? b.depth.data() : nullptr, y0,
                                          band_rows > 0 ? h : 0};
        for (std::size_t i = 0; i < ps.objects.size(); ++i)
            glint::render(ps.objects[i].template render_object_for<Format>(), ps.projection, ps.lights, target, b.scratch[i].data(), y0 > 0);
        sink(y0, rows);
    }
}

Buffers buffers_for(const detail::PreparedScene& ps, int band_rows, int bytes) {
    Buffers b;
    const int rows = band_rows > 0 ? std::min(band_rows, ps.height) : ps.height;
    const std::size_t n = static_cast<std::size_t>(ps.width) * static_cast<std::size_t>(rows);
    b.pixels.resize(n * static_cast<std::size_t>(bytes));
    b.depth.resize(n);
    for (const detail::PreparedObject& o : ps.objects) b.scratch.emplace_back(std::max<std::size_t>(o.positions.size(), 1));
    return b;
}

// The frame drawn in bands of band_rows (with or without the z-buffer) must equal render_fixed()'s.
void assert_same_image(const detail::PreparedScene& ps, int band_rows, bool use_depth, const Image& whole, const std::string& what) {
    Buffers b = buffers_for(ps, band_rows, Capture::bytes);
    const std::size_t w = static_cast<std::size_t>(ps.width), n = w * static_cast<std::size_t>(ps.height);
    std::vector<std::uint8_t> frame(n * 6);
    std::uint8_t clear[6];
    std::memset(clear, 0xFF, sizeof clear);  // 0xFFFF: not drawn
    draw_frame<Capture>(ps, band_rows, use_depth, clear, b, [&](int y0, int rows) {
        std::memcpy(&frame[static_cast<std::size_t>(y0) * w * 6], b.pixels.data(), static_cast<std::size_t>(rows) * w * 6);
    });
    for (std::size_t i = 0; i < n; ++i) {
        const Rgb<u1_15> c = Capture::load(&frame[i * 6]);
        const bool drawn = c.r.raw != 0xFFFF;
        std::uint8_t shade[3];
        Rgb888::store(shade, drawn ? c : ps.background);
        if ((drawn ? 1 : 0) != whole.covered[i] || std::memcmp(shade, &whole.shade[i * 3], 3) != 0)
            throw std::runtime_error(what + ": differs from the whole frame drawn with the z-buffer at (" + std::to_string(i % w) + ", " +
                                     std::to_string(i / w) + "): its error would not be the whole frame's");
    }
}

// Host milliseconds per frame: each frame's fastest of `reps` repetitions, the median over the frames.
double time_frames(const std::vector<detail::PreparedScene>& frames, PixelFormat format, int band_rows, bool use_depth, int reps) {
    std::vector<double> per_frame;
    detail::with_format(format, [&](auto fmt) {
        using Format = decltype(fmt);
        Buffers b = buffers_for(frames[0], band_rows, Format::bytes);
        std::uint8_t clear[Format::bytes];
        Format::store(clear, frames[0].background);
        volatile std::uint8_t sink = 0;
        for (const detail::PreparedScene& ps : frames) {
            double best = std::numeric_limits<double>::infinity();
            for (int r = 0; r < reps; ++r) {
                const auto t0 = std::chrono::steady_clock::now();
                draw_frame<Format>(ps, band_rows, use_depth, clear, b, [&](int, int) { sink = static_cast<std::uint8_t>(sink + b.pixels[0]); });
                const auto t1 = std::chrono::steady_clock::now();
                best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
            }
            per_frame.push_back(best);
        }
    });
    std::sort(per_frame.begin(), per_frame.end());
    const std::size_t m = per_frame.size();
    return m % 2 == 1 ? per_frame[m / 2] : (per_frame[m / 2 - 1] + per_frame[m / 2]) / 2;
}

// ---------------------------------------------------------------------------------------------------------
// The configurations.

struct Plan {
    std::vector<Unit> units;
    std::vector<Row> rows;
};

Plan make_plan(const Options& opt, std::map<std::string, Scene>& scenes) {
    Plan plan;
    std::vector<std::string> files;
    if (opt.quick) {
        files = {"standard.toml", "standard_specular.toml"};
    } else {
        for (const std::string& f : example_scenes(opt.scenes)) {
            const Scene s = load_scene((fs::path(opt.scenes) / f).string());
            if (f == "standard.toml" || has_specular(s)) files.push_back(f);
        }
    }
    for (const std::string& f : files) {
        const std::string path = (fs::path(opt.scenes) / f).string();
        if (!fs::exists(path)) throw InputError(path + ": no such scene (glint-sim report needs the example scenes: --scenes DIR)");
        scenes.emplace(f, load_scene(path));
        const Scene& s = scenes.at(f);
        const int own = has_specular(s) ? own_spec(s) : -1;
        std::vector<int> specs = own == -1 ? std::vector<int>{-1} : std::vector<int>{0, 1};
        for (Shading sh : {Shading::flat, Shading::gouraud, Shading::phong}) {
            for (int sp : specs) {
                Unit u;
                u.file = f;
                u.path = path;
                u.shading = sh;
                u.spec = sp;
                u.spec_own = own == -1 || sp == own;
                if (opt.quick) {
                    // standard: every shading, Gouraud also coarse and with face normals; specular: Phong both
                    // ways and Gouraud as the scene has it.
                    if (f == "standard_specular.toml" && sh == Shading::flat) continue;
                    if (f == "standard_specular.toml" && sh == Shading::gouraud && !u.spec_own) continue;
                }
                plan.units.push_back(u);
                if (!is_standard(f) || (opt.quick && (f != "standard.toml" || sh != Shading::gouraud))) continue;
                // The standard sphere at other densities (its own is 32 x 32), and the other normal estimations
                // (its own is angle-weighted; flat shading uses the face's plane whatever they are).
                for (int seg : opt.quick ? std::vector<int>{8} : std::vector<int>{8, 16, 64}) {
                    Unit v = u;
                    v.segments = seg;
                    plan.units.push_back(v);
                }
                if (sh == Shading::flat) continue;
                std::vector<NormalChoice> choices = {{false, NormalMode::face}};
                if (!opt.quick) choices = {{false, NormalMode::area}, {false, NormalMode::face}, {true, NormalMode::angle}};
                for (const NormalChoice& m : choices) {
                    Unit v = u;
                    v.normals = m;
                    plan.units.push_back(v);
                }
            }
        }
    }
    for (std::size_t i = 0; i < plan.units.size(); ++i) {
        const Unit& u = plan.units[i];
        const Scene s = variant_scene(scenes.at(u.file), u);
        const bool needs_depth = scene_features(s).depth_test;
        for (bool depth : {true, false}) {
            if (!depth && needs_depth) continue;  // only where the scene draws the same without it
            for (int band : {0, 16, 32}) {
                Row r;
                r.u = u;
                r.band = band;
                r.depth = depth;
                r.unit = i;
                plan.rows.push_back(r);
            }
        }
    }
    return plan;
}

std::string unit_text(const Unit& u) {
    std::string t = u.file + " " + shading_key(u.shading);
    if (u.spec >= 0) t += u.spec == 1 ? " blinn-phong" : " phong-specular";
    if (u.segments > 0) t += " sphere " + std::to_string(u.segments);
    if (u.normals) t += " normals " + u.normals->key();
    return t;
}
std::string row_text(const Row& r) {
    return unit_text(r.u) + (r.band > 0 ? " bands " + std::to_string(r.band) : " whole") + (r.depth ? "" : " no-z");
}
// Compact, for the plot's labels: G(ouraud), b(linn), s8 (segments), a(rea)/f(ace), /16 (bands), nz.
std::string code(const Row& r) {
    std::string c = r.u.shading == Shading::flat ? "F" : r.u.shading == Shading::gouraud ? "G" : "P";
    if (r.u.spec == 1) c += "b";
    if (r.u.segments > 0) c += " s" + std::to_string(r.u.segments);
    if (r.u.normals) c += r.u.normals->analytic ? " m" : r.u.normals->mode == NormalMode::area ? " a" : " f";
    if (r.band > 0) c += " /" + std::to_string(r.band);
    if (!r.depth) c += " nz";
    return c;
}

// ---------------------------------------------------------------------------------------------------------
// tests/mcu's CSV lines (mcu_bench.py --csv): cpu,config,scene,shading,depth,band,instructions_per_frame,...

struct McuKey {
    std::string cpu, scene, shading, depth;
    int band = 0;
    auto operator<=>(const McuKey&) const = default;
};

std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> f;
    std::string cur;
    for (char c : line) {
        if (c == ',') {
            f.push_back(cur);
            cur.clear();
        } else if (c != '\r') {
            cur += c;
        }
    }
    f.push_back(cur);
    return f;
}

std::map<McuKey, double> read_mcu(const std::string& dir) {
    std::map<McuKey, double> out;
    if (dir.empty()) return out;
    if (!fs::is_directory(dir)) throw InputError(dir + ": --mcu-reports: not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("mcu.", 0) == 0 && e.path().extension() == ".csv") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
        std::ifstream in(p);
        std::string line;
        std::vector<std::string> header;
        int n = 0;
        while (std::getline(in, line)) {
            ++n;
            if (line.empty()) continue;
            if (header.empty()) {
                header = split_csv(line);
                continue;
            }
            const std::vector<std::string> f = split_csv(line);
            std::map<std::string, std::string> v;
            if (f.size() != header.size())
                throw InputError(p.string() + ":" + std::to_string(n) + ": " + std::to_string(f.size()) + " fields, the header has " +
                                 std::to_string(header.size()));
            for (std::size_t i = 0; i < f.size(); ++i) v[header[i]] = f[i];
            for (const char* k : {"cpu", "scene", "shading", "depth", "band", "instructions_per_frame"})
                if (v.count(k) == 0) throw InputError(p.string() + ": no column \"" + k + "\"");
            char* end = nullptr;
            const double count = std::strtod(v["instructions_per_frame"].c_str(), &end);
            const long band = std::strtol(v["band"].c_str(), nullptr, 10);
            if (end == v["instructions_per_frame"].c_str() || *end != '\0' || !(count > 0))
                throw InputError(p.string() + ":" + std::to_string(n) + ": instructions_per_frame: not a positive number");
            out[McuKey{v["cpu"], v["scene"], v["shading"], v["depth"], static_cast<int>(band)}] = count;
        }
        if (header.empty()) throw InputError(p.string() + ": empty");
    }
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// Outputs.

std::string xml(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '&') o += "&amp;";
        else if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

std::string csv_text(const std::vector<Row>& rows) {
    std::ostringstream o;
    o << "scene,shading,specular,mesh,triangles,normals,band,depth,own,"
         "max_r,max_g,max_b,mean_r,mean_g,mean_b,max_lsb,mean_lsb,psnr_db,exact_share,worst_x,worst_y,covered,coverage_mismatches,"
         "fx_max_lsb,fx_mean_lsb,fx_psnr_db,fx_exact_share,host_ms,host_frames,host_reps,m3_instructions,m0_instructions,pareto_host,pareto_m3\n";
    for (const Row& r : rows) {
        const Comparison& e = r.err;
        o << r.u.file << "," << shading_key(r.u.shading) << "," << (r.u.spec < 0 ? "none" : r.u.spec == 1 ? "blinn-phong" : "phong") << ","
          << r.mesh << "," << r.triangles << "," << r.normals << "," << r.band << "," << (r.depth ? "z" : "none") << "," << (r.u.own() ? 1 : 0)
          << ",";
        for (double m : e.max_error) o << fixed(m, 0) << ",";
        for (double m : e.mean_error) o << fixed(m, 6) << ",";
        o << fixed(r.max, 0) << "," << fixed(r.mean, 6) << "," << psnr_text(e, 4) << "," << fixed(e.exact_share, 6) << "," << e.worst_x << ","
          << e.worst_y << "," << e.covered << "," << e.coverage_mismatches << "," << fixed(r.fx.max_all(), 0) << "," << fixed(r.fx_mean, 6) << ","
          << psnr_text(r.fx, 4) << "," << fixed(r.fx.exact_share, 6) << "," << fixed(r.host_ms, 4) << "," << r.frames << "," << r.reps << ","
          << (r.m3 ? fixed(*r.m3, 0) : "") << "," << (r.m0 ? fixed(*r.m0, 0) : "") << "," << (r.pareto_host ? 1 : 0) << ","
          << (r.pareto_m3 ? 1 : 0) << "\n";
    }
    return o.str();
}

const char* md_header =
    "| scene | shading | specular | mesh | normals | band | z | max r/g/b | mean r/g/b | mean LSB | PSNR dB | exact | worst (x, y) | "
    "coverage mismatches | fixed-point alone: max / mean | host ms | M3 instructions | M0 instructions | Pareto |\n"
    "|---|---|---|---|---|---|---|---|---|---:|---:|---:|---|---:|---|---:|---:|---:|---|\n";

std::string md_row(const Row& r) {
    const Comparison& e = r.err;
    std::ostringstream o;
    std::string pareto = r.pareto_host && r.pareto_m3 ? "**host, M3**" : r.pareto_host ? "**host**" : r.pareto_m3 ? "**M3**" : "";
    o << "| " << r.u.file << " | " << shading_label(r.u.shading) << " | "
      << (r.u.spec < 0 ? "—" : r.u.spec == 1 ? "Blinn-Phong" : "Phong") << " | " << r.mesh << " (" << r.triangles << " tri.) | " << r.normals
      << " | " << (r.band > 0 ? std::to_string(r.band) + " rows" : "whole") << " | " << (r.depth ? "yes" : "no") << " | "
      << fixed(e.max_error[0], 0) << "/" << fixed(e.max_error[1], 0) << "/" << fixed(e.max_error[2], 0) << " | " << fixed(e.mean_error[0], 3)
      << "/" << fixed(e.mean_error[1], 3) << "/" << fixed(e.mean_error[2], 3) << " | " << fixed(r.mean, 3) << " | " << psnr_text(e, 2) << " | "
      << fixed(100 * e.exact_share, 2) << " % | (" << e.worst_x << ", " << e.worst_y << ") | " << e.coverage_mismatches << " | "
      << fixed(r.fx.max_all(), 0) << " / " << fixed(r.fx_mean, 3) << " | " << fixed(r.host_ms, 3) << " | " << (r.m3 ? thousands(*r.m3) : "")
      << " | " << (r.m0 ? thousands(*r.m0) : "") << " | " << pareto << " |\n";
    return o.str();
}

std::string command_text(const Options& opt) {
    std::string c = "glint-sim report";
    if (opt.quick) c += " --quick";
    c += " -o " + opt.out;
    if (!opt.mcu_reports.empty()) c += " --mcu-reports " + opt.mcu_reports;
    if (opt.scenes != "sim/scenes") c += " --scenes " + opt.scenes;
    return c;
}

// The Pareto table of the benchmark scenes: report.md's first table, and what --readme copies.
std::string standard_pareto_table(const std::vector<Row>& rows) {
    std::string t = md_header;
    for (const Row& r : rows)
        if (is_standard(r.u.file) && (r.pareto_host || r.pareto_m3)) t += md_row(r);
    return t;
}

std::string md_text(const Options& opt, const std::vector<Row>& rows, int frames, int reps, bool any_mcu) {
    std::ostringstream o;
    std::size_t units = 0;
    for (const Row& r : rows) units = std::max(units, r.unit + 1);
    o << "# Error against run time\n\n"
      << "Generated by `" << command_text(opt) << "`; do not edit. " << rows.size() << " configurations (" << units
      << " images measured for error; band height and depth buffer change the time only). The plot: [report.svg](report.svg); "
         "every column: [report.csv](report.csv).\n\n"
      << "- **Error**: the fixed-point image against the ideal one, the double-precision reference with the model evaluated at every "
         "pixel (Phong shading) on the same mesh, materials and lights, with the scene's normals (the benchmark sphere's with its "
         "analytic normals, the surface it stands for), per channel in 8-bit LSB over the covered pixels, on frame 0 of the "
         "turntable: what the shading algorithm, the normal estimation and the fixed-point arithmetic cost together. *Fixed-point alone* is the "
         "error against the reference drawn with the same algorithm (what `test_images` bounds by 1 LSB).\n"
      << "- **Host ms**: milliseconds per frame of the fixed-point path alone (clear, transform, clip, rasterize, shade, store, in the "
         "scene's pixel format, with every feature compiled in, the scene prepared in advance), each frame's fastest of "
      << reps << " repetition" << (reps == 1 ? "" : "s") << ", the median over frames 0 to " << frames - 1
      << " of the turntable. They depend on the machine and its load.\n"
      << "- **M3 / M0 instructions** per frame: exact counts of the QEMU harness (`ctest -R '^mcu\\.'`, tests/mcu: Cortex-M3 and "
         "ARMv6-M code), the mean over its frames, read from its CSV lines"
      << (any_mcu ? "" : " (none were given: `--mcu-reports DIR`)")
      << "; empty where it does not measure that configuration (it runs the benchmark scenes as they are, whole frames and bands of 16 "
         "rows).\n"
      << "- **Bands** (16 or 32 rows) and **no z-buffer** (only where the scene draws the same without one: a single convex object "
         "with back faces culled) change the time only: each such image is asserted equal to the whole frame with the z-buffer.\n"
      << "- **Pareto**: within each scene, no other row is at least as fast and at least as accurate and strictly better in one "
         "(accuracy: mean LSB, ties broken by max LSB). *host*: on the front by host time among all the scene's rows; *M3*: by M3 "
         "instructions among the rows that have them.\n"
      << "- **Not varied**: the precision variants of the design that the renderer cannot be asked for: `q2_14` directions "
         "(`glint/illumination.hpp`; `glint::render` evaluates the model with `q2_30`) and power tables of other sizes than 128 "
         "intervals (`Material` and `Light` hold `PowerTable<>`). Every row uses `q2_30` directions and 128-interval tables.\n\n"
      << "## The benchmark scene: Pareto-optimal configurations\n\n"
      << "`standard.toml` (diffuse) and `standard_specular.toml` (Phong + specular n = 32): the 240 × 240 RGB565 sphere of the "
         "benchmarks.\n\n"
      << standard_pareto_table(rows) << "\n## Pareto-optimal configurations of every scene\n\n"
      << md_header;
    for (const Row& r : rows)
        if (r.pareto_host || r.pareto_m3) o << md_row(r);
    o << "\n## Every configuration\n\n" << md_header;
    for (const Row& r : rows) o << md_row(r);
    return o.str();
}

std::string svg_text(const std::vector<Row>& rows) {
    std::vector<std::string> scenes;
    for (const Row& r : rows)
        if (std::find(scenes.begin(), scenes.end(), r.u.file) == scenes.end()) scenes.push_back(r.u.file);
    const int cols = std::min<int>(3, static_cast<int>(scenes.size()));
    const int pw = 380, ph = 250, ml = 48, mr = 12, mt = 30, mb = 34, top = 72;
    const int panel_rows = (static_cast<int>(scenes.size()) + cols - 1) / cols;
    const int width = cols * pw + 10, height = top + panel_rows * ph + 10;
    const char* colour[3] = {"#1f77b4", "#2ca02c", "#d62728"};
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " "
      << height << "\" font-family=\"sans-serif\" font-size=\"10\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"10\" y=\"18\" font-size=\"14\" font-weight=\"bold\">glint: mean error against the ideal image (LSB) "
         "over host time per frame (ms)</text>\n"
      << "<text x=\"10\" y=\"34\">Both axes logarithmic. Pareto front by host time: the step line. Labels: F/G/P flat/Gouraud/Phong,</text>\n<text x=\"10\" "
         "y=\"46\">b Blinn-Phong, s8 sphere 8 x 8, a/f/m area/face/analytic normals, /16 bands of 16 rows, nz no z-buffer. "
         "Host times depend on the machine.</text>\n";
    for (int k = 0; k < 3; ++k)
        o << "<circle cx=\"" << 14 + k * 90 << "\" cy=\"60\" r=\"4\" fill=\"" << colour[k] << "\"/><text x=\"" << 22 + k * 90
          << "\" y=\"64\">" << (k == 0 ? "flat" : k == 1 ? "Gouraud" : "Phong") << "</text>\n";
    o << "<path d=\"M 290 60 H 320\" stroke=\"black\" fill=\"none\"/><text x=\"326\" y=\"64\">Pareto front</text>\n";
    for (std::size_t si = 0; si < scenes.size(); ++si) {
        const int px = 10 + static_cast<int>(si % static_cast<std::size_t>(cols)) * pw;
        const int py = top + static_cast<int>(si / static_cast<std::size_t>(cols)) * ph;
        const int x0 = px + ml, x1 = px + pw - mr, y0 = py + mt, y1 = py + ph - mb;
        std::vector<const Row*> pts;
        for (const Row& r : rows)
            if (r.u.file == scenes[si]) pts.push_back(&r);
        // Both axes in whole decades; errors below 0.001 LSB (or none) drawn at the floor.
        constexpr double tfloor = 1e-4, efloor = 1e-3;
        double tmin = std::numeric_limits<double>::infinity(), tmax = 0, emin = std::numeric_limits<double>::infinity(), emax = 0;
        for (const Row* r : pts) {
            tmin = std::min(tmin, std::max(r->host_ms, tfloor));
            tmax = std::max(tmax, std::max(r->host_ms, tfloor));
            emin = std::min(emin, std::max(r->mean, efloor));
            emax = std::max(emax, std::max(r->mean, efloor));
        }
        double lo = std::floor(std::log10(tmin)), hi = std::ceil(std::log10(tmax));
        if (hi <= lo) hi = lo + 1;
        double elo = std::floor(std::log10(emin)), ehi = std::ceil(std::log10(emax));
        if (ehi <= elo) ehi = elo + 1;
        auto X = [&](double ms) { return x0 + (std::log10(std::max(ms, tfloor)) - lo) / (hi - lo) * (x1 - x0); };
        auto Y = [&](double e) { return y1 - (std::log10(std::max(e, efloor)) - elo) / (ehi - elo) * (y1 - y0); };
        o << "<g>\n<text x=\"" << px + ml << "\" y=\"" << py + 20 << "\" font-size=\"12\" font-weight=\"bold\">" << xml(scenes[si]) << "</text>\n";
        o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0 << "\" height=\"" << y1 - y0
          << "\" fill=\"none\" stroke=\"#888\"/>\n";
        for (int d = static_cast<int>(lo); d <= static_cast<int>(hi); ++d) {
            for (int m : {1, 2, 5}) {
                const double v = m * std::pow(10.0, d);
                if (std::log10(v) > hi + 1e-9) continue;
                const double x = X(v);
                o << "<path d=\"M " << fixed(x, 1) << " " << y0 << " V " << y1 << "\" stroke=\"" << (m == 1 ? "#ccc" : "#eee") << "\"/>\n";
                if (m == 1 || hi - lo <= 1)
                    o << "<text x=\"" << fixed(x, 1) << "\" y=\"" << y1 + 12 << "\" text-anchor=\"middle\">" << fixed(v, d < 0 ? -d : 0) << "</text>\n";
            }
        }
        o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << y1 + 26 << "\" text-anchor=\"middle\">host ms per frame</text>\n";
        for (int d = static_cast<int>(elo); d <= static_cast<int>(ehi); ++d) {
            for (int m : {1, 2, 5}) {
                const double v = m * std::pow(10.0, d);
                if (std::log10(v) > ehi + 1e-9) continue;
                const double y = Y(v);
                o << "<path d=\"M " << x0 << " " << fixed(y, 1) << " H " << x1 << "\" stroke=\"" << (m == 1 ? "#ccc" : "#eee") << "\"/>\n";
                if (m == 1)
                    o << "<text x=\"" << x0 - 4 << "\" y=\"" << fixed(y + 3, 1) << "\" text-anchor=\"end\">" << fixed(v, d < 0 ? -d : 0)
                      << "</text>\n";
            }
        }
        o << "<text transform=\"translate(" << px + 12 << " " << (y0 + y1) / 2 << ") rotate(-90)\" text-anchor=\"middle\">mean LSB</text>\n";
        // The front as a step line: from each front point across to the next one's time, then down to its error.
        std::vector<const Row*> front;
        for (const Row* r : pts)
            if (r->pareto_host) front.push_back(r);
        std::sort(front.begin(), front.end(), [](const Row* a, const Row* b) {
            return a->host_ms < b->host_ms || (a->host_ms == b->host_ms && a->mean > b->mean);
        });
        if (!front.empty()) {
            o << "<path class=\"front\" d=\"M " << fixed(X(front[0]->host_ms), 1) << " " << fixed(Y(front[0]->mean), 1);
            for (std::size_t i = 1; i < front.size(); ++i)
                o << " H " << fixed(X(front[i]->host_ms), 1) << " V " << fixed(Y(front[i]->mean), 1);
            o << " H " << x1 << "\" stroke=\"black\" stroke-width=\"1.2\" fill=\"none\"/>\n";
        }
        for (const Row* r : pts) {
            const int k = r->u.shading == Shading::flat ? 0 : r->u.shading == Shading::gouraud ? 1 : 2;
            o << "<circle class=\"pt\" cx=\"" << fixed(X(r->host_ms), 1) << "\" cy=\"" << fixed(Y(r->mean), 1) << "\" r=\""
              << (r->pareto_host ? "3.5" : "2.5") << "\" fill=\"" << colour[k] << "\" fill-opacity=\"0.75\""
              << (r->pareto_host ? " stroke=\"black\"" : "") << "><title>" << xml(row_text(*r)) << ": mean " << fixed(r->mean, 3) << " LSB, max "
              << fixed(r->max, 0) << " LSB, " << fixed(r->host_ms, 3) << " ms</title></circle>\n";
        }
        for (std::size_t i = 0; i < front.size(); ++i) {
            const Row* r = front[i];
            o << "<text x=\"" << fixed(X(r->host_ms) + 5, 1) << "\" y=\"" << fixed(Y(r->mean) - 4 - 9.0 * static_cast<double>(i % 2), 1)
              << "\" font-size=\"9\">" << xml(code(*r)) << "</text>\n";
        }
        o << "</g>\n";
    }
    o << "</svg>\n";
    return o.str();
}

void write_file(const fs::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

// Replaces the lines between "<!-- report:pareto -->" and "<!-- /report -->" of a Markdown file.
std::string readme_with(const std::string& path, const std::string& table) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": --readme: cannot read");
    std::ostringstream out;
    std::string line;
    int state = 0;  // 0 before, 1 inside, 2 after
    while (std::getline(in, line)) {
        if (state == 1) {
            if (line == "<!-- /report -->") {
                out << table << line << "\n";
                state = 2;
            }
            continue;
        }
        out << line << "\n";
        if (state == 0 && line == "<!-- report:pareto -->") state = 1;
    }
    if (state != 2) throw InputError(path + ": --readme: no <!-- report:pareto --> ... <!-- /report --> block");
    return out.str();
}

// ---------------------------------------------------------------------------------------------------------

int write_baseline(const Options& opt) {
    std::ostringstream o;
    o << "# The accuracy baseline of tests/test_regression.cpp: every example scene in every shading mode, fixed point against\n"
      << "# the double reference (frame 0). Generated by `glint-sim report --write-baseline tests/baseline/accuracy.csv`; do not edit.\n"
      << "scene,mode,max_lsb,psnr_db,exact_share\n";
    const std::vector<std::string> files = example_scenes(opt.scenes);
    std::size_t i = 0;
    for (const std::string& f : files) {
        const Scene scene = load_scene((fs::path(opt.scenes) / f).string());
        for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
            std::fprintf(stderr, "[%zu/%zu] %s %s ...\n", ++i, 3 * files.size(), f.c_str(), shading_key(mode).c_str());
            RenderOptions ro;
            ro.shading = mode;
            const Comparison c = compare(render_fixed(scene, ro), render_reference(scene, ro));
            o << f << "," << shading_key(mode) << "," << fixed(c.max_all(), 0) << "," << psnr_text(c, 4) << "," << fixed(c.exact_share, 6) << "\n";
        }
    }
    const fs::path path(opt.write_baseline);
    const fs::path tmp = path.string() + ".tmp";
    write_file(tmp, o.str());
    fs::rename(tmp, path);
    std::printf("%s: %zu scenes x 3 modes\n", path.string().c_str(), files.size());
    return 0;
}

int sweep(const Options& opt) {
    const std::map<McuKey, double> mcu = read_mcu(opt.mcu_reports);
    if (!opt.readme.empty()) (void)readme_with(opt.readme, "");  // a bad --readme fails before the sweep
    std::error_code ec;
    fs::create_directories(opt.out, ec);
    if (ec || !fs::is_directory(opt.out)) throw InputError(opt.out + ": -o: cannot create the directory");

    const auto start = std::chrono::steady_clock::now();
    std::map<std::string, Scene> scenes;
    Plan plan = make_plan(opt, scenes);
    const int frames = opt.quick ? 3 : 12, reps = opt.quick ? 1 : 5;

    std::map<std::string, Image> ideal_cache;  // the per-pixel reference, shared by the shadings of a scene variant
    std::size_t done = 0;
    for (std::size_t ui = 0; ui < plan.units.size(); ++ui) {
        const Unit& u = plan.units[ui];
        const Scene scene = variant_scene(scenes.at(u.file), u);
        RenderOptions ro;
        ro.shading = u.shading;
        const Image fixed_img = render_fixed(scene, ro);
        const Image same = render_reference(scene, ro);
        const Comparison fx = compare(fixed_img, same);
        std::string ideal_key = u.file + "|" + std::to_string(u.spec) + "|" + std::to_string(u.segments) + "|" +
                                (u.normals ? u.normals->key() : std::string("own"));
        if (u.shading == Shading::phong && !is_standard(u.file)) ideal_cache[ideal_key] = same;
        if (ideal_cache.count(ideal_key) == 0) {
            RenderOptions po;
            po.shading = Shading::phong;
            ideal_cache[ideal_key] = render_reference(ideal_scene(scene, u), po);
        }
        const Comparison err = compare(fixed_img, ideal_cache.at(ideal_key));
        std::vector<detail::PreparedScene> prepared;
        for (int f = 0; f < frames; ++f) {
            RenderOptions fo = ro;
            fo.frame = f;
            prepared.push_back(detail::prepare(scene, fo));
        }
        std::size_t triangles = 0;
        for (const ObjectDesc& o : scene.objects) triangles += o.mesh.triangles.size();
        for (Row& r : plan.rows) {
            if (r.unit != ui) continue;
            std::fprintf(stderr, "[%zu/%zu] %s ...\n", ++done, plan.rows.size(), row_text(r).c_str());
            if (r.band != 0 || !r.depth) assert_same_image(prepared[0], r.band, r.depth, fixed_img, row_text(r));
            r.err = err;
            r.fx = fx;
            r.mean = rounded(mean3(err.mean_error), 6);
            r.max = err.max_all();
            r.fx_mean = rounded(mean3(fx.mean_error), 6);
            r.triangles = triangles;
            r.mesh = u.segments > 0 ? "sphere " + std::to_string(u.segments) + " x " + std::to_string(u.segments) : "scene";
            r.normals = u.normals ? u.normals->key() : normals_text(scene);
            r.frames = frames;
            r.reps = reps;
            r.host_ms = rounded(time_frames(prepared, scene.format, r.band, r.depth, reps), 4);
            if (u.own()) {
                const std::string stem = fs::path(u.file).stem().string();
                const McuKey m3{"cortex-m3", stem, shading_key(u.shading), r.depth ? "z" : "none", r.band};
                McuKey m0 = m3;
                m0.cpu = "cortex-m0plus";
                if (mcu.count(m3)) r.m3 = mcu.at(m3);
                if (mcu.count(m0)) r.m0 = mcu.at(m0);
            }
        }
    }

    // The fronts, scene by scene.
    std::vector<std::string> files;
    for (const Row& r : plan.rows)
        if (std::find(files.begin(), files.end(), r.u.file) == files.end()) files.push_back(r.u.file);
    for (const std::string& f : files) {
        for (int axis = 0; axis < 2; ++axis) {
            std::vector<ParetoPoint> pts;
            std::vector<Row*> which;
            for (Row& r : plan.rows) {
                if (r.u.file != f || (axis == 1 && !r.m3)) continue;
                pts.push_back({axis == 0 ? r.host_ms : *r.m3, r.mean, r.max});
                which.push_back(&r);
            }
            const std::vector<bool> front = pareto_front(pts);
            for (std::size_t i = 0; i < which.size(); ++i) (axis == 0 ? which[i]->pareto_host : which[i]->pareto_m3) = front[i];
        }
    }

    // Everything into a temporary directory first, then each file renamed into place.
    const fs::path out(opt.out);
    const fs::path tmp = out / (".report-tmp-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    try {
        write_file(tmp / "report.csv", csv_text(plan.rows));
        write_file(tmp / "report.md", md_text(opt, plan.rows, frames, reps, !mcu.empty()));
        write_file(tmp / "report.svg", svg_text(plan.rows));
        std::string readme;
        if (!opt.readme.empty()) {
            readme = readme_with(opt.readme, standard_pareto_table(plan.rows));
            write_file(tmp / "README.tmp", readme);
        }
        for (const char* f : {"report.csv", "report.md", "report.svg"}) fs::rename(tmp / f, out / f);
        if (!opt.readme.empty()) {
            const fs::path readme_tmp = opt.readme + ".report-tmp";
            fs::copy_file(tmp / "README.tmp", readme_tmp, fs::copy_options::overwrite_existing);
            fs::rename(readme_tmp, opt.readme);
        }
    } catch (...) {
        fs::remove_all(tmp, ec);
        throw;
    }
    fs::remove_all(tmp, ec);
    std::size_t on_host = 0, on_m3 = 0, with_m3 = 0;
    for (const Row& r : plan.rows) {
        on_host += r.pareto_host;
        on_m3 += r.pareto_m3;
        with_m3 += r.m3.has_value();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %zu configurations, %zu on the host-time fronts; %zu with M3 counts, %zu on their fronts; %.1f s\n",
                (out / "report.{csv,md,svg}").string().c_str(), plan.rows.size(), on_host, with_m3, on_m3, secs);
    return 0;
}

}  // namespace

CLI::App* add_command(CLI::App& app, Options& opt) {
    CLI::App* c = app.add_subcommand("report", "sweep configurations: error against the double reference and run time, as report.csv, "
                                               "report.md (Pareto-optimal rows marked) and report.svg");
    c->allow_extras();
    c->add_flag("--quick", opt.quick, "a small subset (the tests' run, about a second)");
    // Values are optional to CLI11 (which would exit with its own code); one given empty is run_report's error.
    std::vector<std::pair<const CLI::Option*, const std::string*>> values;
    auto value = [&values](CLI::Option* o, const std::string& target) { values.emplace_back(o->expected(0, 1), &target); };
    value(c->add_option("-o,--output", opt.out, "directory for report.csv, report.md and report.svg (default docs/report)"), opt.out);
    value(c->add_option("--mcu-reports", opt.mcu_reports, "directory of tests/mcu's mcu.*.csv lines (the QEMU instruction counts)"),
          opt.mcu_reports);
    value(c->add_option("--scenes", opt.scenes, "directory of the example scenes (default sim/scenes)"), opt.scenes);
    value(c->add_option("--write-baseline", opt.write_baseline,
                        "only write the accuracy baseline (every example scene x mode) to this CSV, e.g. tests/baseline/accuracy.csv"),
          opt.write_baseline);
    value(c->add_option("--readme", opt.readme, "also copy the benchmark scene's Pareto table into this Markdown file's "
                                                "<!-- report:pareto --> ... <!-- /report --> block"),
          opt.readme);
    opt.missing_value = [values] {
        for (const auto& [o, target] : values)
            if (o->count() > 0 && target->empty()) return o->get_name();
        return std::string();
    };
    return c;
}

int run_report(const Options& opt, const std::vector<std::string>& unparsed) {
    try {
        if (!unparsed.empty()) throw InputError("unknown argument \"" + unparsed.front() + "\" (see glint-sim report --help)");
        if (opt.missing_value && !opt.missing_value().empty()) throw InputError(opt.missing_value() + ": a value is required");
        if (!fs::is_directory(opt.scenes)) throw InputError(opt.scenes + ": --scenes: not a directory");
        if (!opt.write_baseline.empty()) {
            if (opt.quick || !opt.mcu_reports.empty() || !opt.readme.empty())
                throw InputError("--write-baseline writes the baseline only: it takes --scenes, not --quick, --mcu-reports or --readme");
            return write_baseline(opt);
        }
        if (opt.out.empty()) throw InputError("-o: empty directory name");
        return sweep(opt);
    } catch (const InputError& e) {
        std::fprintf(stderr, "glint-sim report: %s\n", e.what());
        return 2;
    }
}

}  // namespace glint::sim::report
