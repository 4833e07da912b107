// firmware/apps/oled_turntable.cpp — a baked scene drawn frame after frame on the lm3s6965evb's OLED.
//
// Renders each turntable frame into a Grey4 frame buffer in RAM (one level per byte), then streams it to
// the SSD0323 through glint's panel driver (glint/panel/ssd0323.hpp packs two pixels per byte on the way)
// over the board's SSI0 bus (lm3s6965evb/ssi_bus.hpp). The frame buffer is
// exactly what `glint-sim render --raw` writes for the same scene and frame, so a screendump of the OLED
// in QEMU can be checked pixel for pixel against the host (tests/qemu).
//
// Compile-time choices (glint_board_image DEFINITIONS):
//   GLINT_CAPTURE_FRAME=K   after frame K is on the panel: print "READY frame K" over semihosting and idle,
//                           so a test can take the screendump; without it the turntable runs for ever.
//   GLINT_CAPTURE_STEP=1    after every frame: print "FRAME n" and wait for a character on the semihosting
//                           console (SYS_READC) before the next, so a script can dump each frame in turn.
//   GLINT_BAND_ROWS=K       render in bands of K rows (a multiple of 8) into two alternating band buffers,
//                           each band sent while the next is drawn (glint/panel/stream.hpp): RAM for two
//                           bands instead of a frame; the panel shows the same picture.
// The capture modes need QEMU's -semihosting-config enable=on; the plain demo makes no semihosting call.
#include <cstdint>
#include <type_traits>

#include GLINT_SCENE_HEADER
#include "common/semihosting.hpp"
#include "glint/baked.hpp"
#include "glint/panel/panels.hpp"
#include "glint/panel/ssd0323.hpp"
#include "glint/panel/stream.hpp"
#include "lm3s6965evb/ssi_bus.hpp"

namespace {

namespace sh = glint::board::semihosting;
using Scene = GLINT_SCENE;
using Bus = glint::board::lm3s6965evb::SsiBus;
constexpr const glint::panel::PanelSpec& spec = glint::panel::ssd0323_128x64;
static_assert(std::is_same_v<Scene::format, glint::Grey4>, "the OLED shows 16 greys: bake a scene with format = \"grey4\"");
static_assert(Scene::width == spec.glass_width && Scene::height == spec.glass_height, "the OLED is 128x64: bake a scene of that size");

#ifdef GLINT_BAND_ROWS
constexpr int band_rows = GLINT_BAND_ROWS;
std::uint8_t bands[2][Scene::width * band_rows];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * band_rows : 1];
#else
std::uint8_t frame[Scene::width * Scene::height];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
#endif
glint::VertexScratch scratch[Scene::max_vertices];

}  // namespace

extern "C" void glint_board_main() {
    Bus bus;
    bus.init();
    const glint::panel::Ssd0323<Bus> panel(spec);
    panel.init(bus);
#ifdef GLINT_BAND_ROWS
    std::uint8_t* const band_buffers[2] = {bands[0], bands[1]};
#else
    const glint::RenderTarget<glint::Grey4> target{{frame, Scene::width, Scene::height, Scene::width},
                                                   Scene::features.depth_test ? depth : nullptr};
#endif
    for (int f = 0;; ++f) {
#ifdef GLINT_BAND_ROWS
        glint::panel::stream_baked<Scene, band_rows>(panel, bus, f, band_buffers, depth, scratch);
#else
        glint::clear_baked<Scene>(target);
        glint::render_baked<Scene>(f, target, scratch);
        panel.write(bus, target.frame);
#endif
#ifdef GLINT_CAPTURE_STEP
        sh::write("FRAME ");
        sh::write_unsigned(static_cast<std::uint32_t>(f));
        sh::write("\n");
        sh::read_char();
#endif
#ifdef GLINT_CAPTURE_FRAME
        if (f == GLINT_CAPTURE_FRAME) {
            sh::write("READY frame ");
            sh::write_unsigned(static_cast<std::uint32_t>(f));
            sh::write("\n");
            for (;;) asm volatile("wfi");
        }
#endif
    }
}
