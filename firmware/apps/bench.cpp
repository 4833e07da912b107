// The benchmark firmware (mps2-an385 under QEMU -icount): draws frames of one baked scene into RAM and prints,
// per frame, the exact number of instructions it took, then the checksum of the last frame (glint/checksum.hpp),
// which must equal `glint-sim render <scene> --frame <last> --checksum`.
//
// Output (semihosting), one line each:
//   frame <f> instructions <n>       clear + draw of frame f, calibrated (the empty measurement subtracted)
//   checksum <f> 0x<hash>            of frame f's pixels as stored
// then exit code 0. Device I/O stays outside the measured region: the frame goes nowhere but RAM.
//
// Built with GLINT_SCENE_HEADER / GLINT_SCENE (a baked scene) and GLINT_BENCH_FRAMES (frames to draw).
#include <cstdint>

#include GLINT_SCENE_HEADER
#include "common/semihosting.hpp"
#include "common/systick.hpp"
#include "glint/baked.hpp"
#include "glint/checksum.hpp"

namespace {

using Scene = GLINT_SCENE;
using Format = Scene::format;

alignas(4) std::uint8_t frame[Scene::width * Scene::height * Format::bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
glint::VertexScratch scratch[Scene::max_vertices];

// Instructions from ticks: 3.2 ticks per instruction at -icount shift=7 (40 ns SysTick, 128 ns per instruction).
std::uint32_t instructions(std::uint64_t ticks) { return static_cast<std::uint32_t>((ticks * 10 + 16) / 32); }

void say(const char* a, std::uint32_t f, const char* b) {
    namespace sh = glint::board::semihosting;
    sh::write(a);
    sh::write_unsigned(f);
    sh::write(b);
}

}  // namespace

extern "C" void glint_board_main() {
    namespace sh = glint::board::semihosting;
    namespace st = glint::board::systick;
    const glint::RenderTarget<Format> target{{frame, Scene::width, Scene::height, Scene::width * Format::bytes},
                                             Scene::features.depth_test ? depth : nullptr};
    st::start();
    const std::uint64_t c0 = st::ticks();
    const std::uint64_t empty = st::ticks() - c0;  // what a reading itself costs
    for (int f = 0; f < GLINT_BENCH_FRAMES; ++f) {
        const std::uint64_t t0 = st::ticks();
        glint::clear_baked<Scene>(target);
        glint::render_baked<Scene>(f, target, scratch);
        const std::uint64_t t = st::ticks() - t0;
        say("frame ", static_cast<std::uint32_t>(f), " instructions ");
        sh::write_unsigned(instructions(t - empty));
        sh::write("\n");
    }
    say("checksum ", GLINT_BENCH_FRAMES - 1, " ");
    sh::write_hex(glint::frame_checksum(target.frame));
    sh::write("\n");
    sh::exit(0);
}
