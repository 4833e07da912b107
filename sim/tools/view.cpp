// glint-sim view: a scene on an emulated panel in a live SDL2 window (see view.hpp).
#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "glint_sim/panel.hpp"
#include "glint_sim/panel_emulator.hpp"
#include "glint_sim/render.hpp"
#include "glint_sim/scene.hpp"
#include "view.hpp"

namespace glint::sim {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr int fit_width = 960, fit_height = 720;  // the default scale is the largest that fits this
constexpr int max_scale = 64;

int usage_error(const std::string& message) {
    std::fprintf(stderr, "glint-sim view: %s\n", message.c_str());
    return 2;
}

std::optional<panel::Rotation> parse_rotation(const std::string& s) {
    if (s == "0") return panel::Rotation::r0;
    if (s == "90") return panel::Rotation::r90;
    if (s == "180") return panel::Rotation::r180;
    if (s == "270") return panel::Rotation::r270;
    return std::nullopt;
}
int degrees(panel::Rotation r) { return 90 * static_cast<int>(r); }
panel::Rotation next_rotation(panel::Rotation r) { return static_cast<panel::Rotation>((static_cast<int>(r) + 1) % 4); }

std::optional<panel::Dither> parse_dither(const std::string& s) {
    if (s == "threshold") return panel::Dither::threshold;
    if (s == "bayer") return panel::Dither::bayer;
    if (s == "diffusion") return panel::Dither::diffusion;
    return std::nullopt;
}

const char* shading_label(Shading s) { return s == Shading::flat ? "flat" : s == Shading::gouraud ? "Gouraud" : "Phong"; }

// The title's shading: the override, or what the scene's objects use.
std::string shading_text(const std::optional<Shading>& override_mode, const Scene& scene) {
    if (override_mode) return shading_label(*override_mode);
    if (scene.objects.empty()) return "as in the scene";
    const Shading first = scene.objects.front().shading;
    for (const ObjectDesc& o : scene.objects)
        if (o.shading != first) return "mixed, as in the scene";
    return std::string(shading_label(first)) + ", as in the scene";
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

struct SdlQuit {
    ~SdlQuit() { SDL_Quit(); }
};
struct SdlDelete {
    void operator()(SDL_Window* w) const { SDL_DestroyWindow(w); }
    void operator()(SDL_Renderer* r) const { SDL_DestroyRenderer(r); }
    void operator()(SDL_Texture* t) const { SDL_DestroyTexture(t); }
};

// One emulated panel at one rotation: initialised once, then fed one update per frame.
struct Panel {
    std::unique_ptr<PanelEmulator> emulator;
    panel::Rotation rotation = panel::Rotation::r0;
    PanelFrame shown;             // the frame the glass shows
    bool has_frame = false;       // false: the next frame goes out whole (send_frame)
    std::uint64_t full_bytes = 0;  // what the whole first frame cost on the bus
    std::uint64_t last_bytes = 0;  // what the last update cost

    Panel(const panel::PanelSpec& spec, panel::Rotation r) : emulator(PanelEmulator::make(spec)), rotation(r) {
        init_panel(*emulator, spec, r);
        emulator->finish();
    }
};

class Viewer {
public:
    Viewer(const Scene& scene, const panel::PanelSpec& spec, const ViewOptions& options, panel::Rotation rotation, panel::Dither dither,
           std::optional<Shading> shading, int scale, double spi_hz)
        : scene_(scene), spec_(spec), options_(options), dither_(dither), shading_(shading), scale_(scale), spi_hz_(spi_hz),
          panel_(std::make_unique<Panel>(spec, rotation)) {}

    // 0, or 2 when no window can be opened.
    int open() {
        if (SDL_Init(SDL_INIT_VIDEO) != 0) {
            const char* display = std::getenv("DISPLAY");
            return usage_error(std::string("cannot open a window: SDL_Init(SDL_INIT_VIDEO) failed: ") + SDL_GetError() +
                               " (DISPLAY=" + (display ? display : "unset") + ")");
        }
        quit_ = std::make_unique<SdlQuit>();
        // Without a display SDL falls back to drivers that draw nowhere: a window nobody sees is an error,
        // unless asked for by name (SDL_VIDEODRIVER=offscreen).
        const char* driver = SDL_GetCurrentVideoDriver();
        const std::string chosen = driver ? driver : "";
        if ((chosen == "offscreen" || chosen == "dummy") && std::getenv("SDL_VIDEODRIVER") == nullptr) {
            const char* display = std::getenv("DISPLAY");
            return usage_error("cannot open a window: no display (SDL found only its \"" + chosen + "\" video driver; DISPLAY=" +
                               (display ? display : "unset") + ")");
        }
        SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0");  // nearest neighbour: each panel pixel a scale x scale block
        // The software renderer draws into the window's framebuffer; left to itself SDL would show that through
        // OpenGL (llvmpipe under Xvfb). Plain X11 images instead: no GL driver needed, nothing between the
        // renderer and the screen.
        SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
        window_.reset(SDL_CreateWindow("glint-sim view", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, window_width(),
                                       window_height(), SDL_WINDOW_SHOWN));
        if (!window_) return sdl_error("SDL_CreateWindow");
        renderer_.reset(SDL_CreateRenderer(window_.get(), -1, SDL_RENDERER_SOFTWARE));
        if (!renderer_) return sdl_error("SDL_CreateRenderer");
        return make_texture() ? 0 : 2;
    }

    void run() {
        std::printf("glint-sim view: %s, %dx%d glass at scale %d, SPI at %s MHz\n"
                    "keys: F flat, G Gouraud, P Phong, space pause/resume, Right arrow one frame (paused), R next rotation, "
                    "Q or Escape quit\n",
                    spec_.name, spec_.glass_width, spec_.glass_height, scale_, format("%.4g", spi_hz_ / 1e6).c_str());
        std::fflush(stdout);
        Clock::time_point due = Clock::now();
        while (running_) {
            if (!paused_ && Clock::now() >= due) {
                const Clock::time_point start = Clock::now();
                show(current_ + 1);
                // Never faster than the bus: the next frame starts when this update would have been sent.
                due = start + std::chrono::duration_cast<Clock::duration>(Seconds(bus_seconds(panel_->last_bytes)));
                if (options_.pause_at >= 0 && !announced_ && current_ >= options_.pause_at) {
                    paused_ = announced_ = true;
                    update_title();
                    std::printf("SHOWING frame %d\n", current_);
                    std::fflush(stdout);
                }
            }
            int wait_ms = 100;
            if (!paused_) {
                const double left = Seconds(due - Clock::now()).count();
                wait_ms = std::clamp(static_cast<int>(std::ceil(left * 1000)), 0, 100);
            }
            SDL_Event e;
            if (wait_ms > 0 ? SDL_WaitEventTimeout(&e, wait_ms) != 0 : SDL_PollEvent(&e) != 0) {
                handle(e, due);
                while (running_ && SDL_PollEvent(&e) != 0) handle(e, due);
            }
        }
    }

private:
    int window_width() const { return spec_.glass_width * scale_; }
    int window_height() const { return spec_.glass_height * scale_; }

    int sdl_error(const char* what) {
        const char* display = std::getenv("DISPLAY");
        return usage_error(std::string("cannot open a window: ") + what + " failed: " + SDL_GetError() +
                           " (DISPLAY=" + (display ? display : "unset") + ")");
    }

    bool make_texture() {
        texture_.reset(SDL_CreateTexture(renderer_.get(), SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING,
                                         panel_->emulator->glass_width(), panel_->emulator->glass_height()));
        if (!texture_) {
            sdl_error("SDL_CreateTexture");
            return false;
        }
        return true;
    }

    double bus_seconds(std::uint64_t bytes) const { return static_cast<double>(bytes) * 8 / spi_hz_; }

    // Frame k rendered, sent as an update (the first one whole), and the glass put on the screen.
    void show(int k) {
        Panel& p = *panel_;
        const Clock::time_point t0 = Clock::now();
        RenderOptions render;
        render.shading = shading_;
        render.frame = k;
        PanelFrame frame = render_for_panel(scene_, spec_, {p.rotation, dither_}, render);
        const Clock::time_point t1 = Clock::now();
        const PanelEmulator::Stats before = p.emulator->stats();
        if (p.has_frame) send_update(*p.emulator, p.shown, frame);
        else send_frame(*p.emulator, frame);
        p.emulator->finish();
        const PanelEmulator::Stats& after = p.emulator->stats();
        p.last_bytes = (after.command_bytes - before.command_bytes) + (after.data_bytes - before.data_bytes);
        if (!p.has_frame) p.full_bytes = p.last_bytes;
        p.shown = std::move(frame);
        p.has_frame = true;
        const std::vector<std::uint8_t> glass = p.emulator->glass();
        const Clock::time_point t2 = Clock::now();
        render_ms_ = Seconds(t1 - t0).count() * 1000;
        emulate_ms_ = Seconds(t2 - t1).count() * 1000;
        current_ = k;
        SDL_UpdateTexture(texture_.get(), nullptr, glass.data(), p.emulator->glass_width() * 3);
        present();
        update_title();
    }

    void present() {
        SDL_RenderCopy(renderer_.get(), texture_.get(), nullptr, nullptr);
        SDL_RenderPresent(renderer_.get());
    }

    void update_title() {
        const Panel& p = *panel_;
        std::string t = std::string(spec_.name) + " | " + shading_text(shading_, scene_) + " | rotation " +
                        std::to_string(degrees(p.rotation)) + " | frame " + std::to_string(current_) + " | " +
                        std::to_string(p.last_bytes) + " B this update, " + std::to_string(p.full_bytes) + " B full | ";
        const std::string mhz = format("%.4g", spi_hz_ / 1e6);
        if (p.last_bytes == 0) {
            t += "nothing changed, bus idle at " + mhz + " MHz";
        } else {
            const double fps = 1 / bus_seconds(p.last_bytes);
            t += "bus allows " + format(fps >= 10 ? "%.0f" : "%.1f", fps) + " fps at " + mhz + " MHz";
        }
        t += " | host: render " + format("%.1f", render_ms_) + " ms, emulate " + format("%.1f", emulate_ms_) + " ms";
        if (paused_) t += " | paused";
        SDL_SetWindowTitle(window_.get(), t.c_str());
    }

    void handle(const SDL_Event& e, Clock::time_point& due) {
        if (e.type == SDL_QUIT) {
            running_ = false;
        } else if (e.type == SDL_WINDOWEVENT) {
            if (e.window.event == SDL_WINDOWEVENT_CLOSE) running_ = false;
            else if (e.window.event == SDL_WINDOWEVENT_EXPOSED && current_ >= 0) present();
        } else if (e.type == SDL_KEYDOWN) {
            const SDL_Keycode key = e.key.keysym.sym;
            if (key == SDLK_q || key == SDLK_ESCAPE) {
                running_ = false;
            } else if (key == SDLK_f || key == SDLK_g || key == SDLK_p) {
                shading_ = key == SDLK_f ? Shading::flat : key == SDLK_g ? Shading::gouraud : Shading::phong;
                if (paused_ && current_ >= 0) show(current_);  // animating: the next frame shows it
                else update_title();
            } else if (key == SDLK_SPACE && e.key.repeat == 0) {
                paused_ = !paused_;
                due = Clock::now();
                update_title();
            } else if (key == SDLK_RIGHT && paused_) {
                show(current_ + 1);
            } else if (key == SDLK_r && e.key.repeat == 0) {
                // A new rotation is a new initialisation: a fresh emulator, the current frame sent whole.
                panel_ = std::make_unique<Panel>(spec_, next_rotation(panel_->rotation));
                SDL_SetWindowSize(window_.get(), window_width(), window_height());
                int tw = 0, th = 0;
                SDL_QueryTexture(texture_.get(), nullptr, nullptr, &tw, &th);
                if ((tw != panel_->emulator->glass_width() || th != panel_->emulator->glass_height()) && !make_texture()) {
                    running_ = false;
                    return;
                }
                if (current_ >= 0) show(current_);
            }
        }
    }

    const Scene& scene_;
    const panel::PanelSpec& spec_;
    const ViewOptions& options_;
    const panel::Dither dither_;
    std::optional<Shading> shading_;
    const int scale_;
    const double spi_hz_;
    std::unique_ptr<Panel> panel_;

    std::unique_ptr<SdlQuit> quit_;  // declared before the SDL objects: SDL_Quit runs after they are destroyed
    std::unique_ptr<SDL_Window, SdlDelete> window_;
    std::unique_ptr<SDL_Renderer, SdlDelete> renderer_;
    std::unique_ptr<SDL_Texture, SdlDelete> texture_;

    bool running_ = true, paused_ = false, announced_ = false;
    int current_ = -1;  // the frame shown
    double render_ms_ = 0, emulate_ms_ = 0;
};

}  // namespace

int run_view(const ViewOptions& options) {
    const panel::PanelSpec* spec = find_panel(options.panel);
    if (spec == nullptr) {
        std::string names;
        for (const std::string& n : panel_names()) names += (names.empty() ? "" : ", ") + n;
        return usage_error("unknown panel \"" + options.panel + "\" (panels: " + names + ")");
    }
    const std::optional<panel::Rotation> rotation = parse_rotation(options.rotation);
    if (!rotation) return usage_error("bad rotation \"" + options.rotation + "\" (expected 0, 90, 180 or 270)");
    const std::optional<panel::Dither> dither = parse_dither(options.dither);
    if (!dither) return usage_error("bad dither \"" + options.dither + "\" (expected threshold, bayer or diffusion)");
    std::optional<Shading> shading;
    if (options.shading == "flat") shading = Shading::flat;
    else if (options.shading == "gouraud") shading = Shading::gouraud;
    else if (options.shading == "phong") shading = Shading::phong;
    else if (!options.shading.empty())
        return usage_error("bad shading \"" + options.shading + "\" (expected flat, gouraud or phong)");
    if (options.scale < 0 || options.scale > max_scale)
        return usage_error("bad scale " + std::to_string(options.scale) + " (expected 1 to " + std::to_string(max_scale) + ")");
    if (!(options.spi_hz >= 0) || !std::isfinite(options.spi_hz))
        return usage_error("bad SPI clock " + format("%g", options.spi_hz) + " Hz (expected a positive number)");
    if (options.pause_at < -1) return usage_error("bad --pause-at " + std::to_string(options.pause_at) + " (expected a frame >= 0)");
    int scale = options.scale;
    if (scale == 0) scale = std::max(1, std::min(fit_width / spec->glass_width, fit_height / spec->glass_height));
    const double spi_hz = options.spi_hz > 0 ? options.spi_hz : static_cast<double>(spec->max_spi_hz);

    Scene scene;
    try {
        scene = load_scene(options.scene);
    } catch (const SceneError& e) {
        return usage_error(e.what());
    }
    Viewer viewer(scene, *spec, options, *rotation, *dither, shading, scale, spi_hz);
    if (const int status = viewer.open()) return status;
    viewer.run();
    return 0;
}

}  // namespace glint::sim
