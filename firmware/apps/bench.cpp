// The benchmark firmware (mps2-an385 under QEMU -icount): draws frames of one baked scene into RAM and prints,
// per frame, the exact number of instructions it took, then the checksum of the last frame (glint/checksum.hpp),
// which must equal `glint-sim render <scene> --frame <last> --checksum`.
//
// Output (semihosting), one line each:
//   frame <f> instructions <n>       clear + draw of frame f, calibrated (the empty measurement subtracted)
//   checksum <f> 0x<hash>            of frame f's pixels as stored
// then exit code 0. Device I/O stays outside the measured region: the frame goes nowhere but RAM.
//
// Built with GLINT_SCENE_HEADER / GLINT_SCENE (a baked scene) and GLINT_BENCH_FRAMES (frames to draw); with
// GLINT_BENCH_BAND = K the frame is drawn in bands of K rows (glint::render_baked_in_bands), in K rows of RAM.
#include <cstdint>

#include GLINT_SCENE_HEADER
#include "common/semihosting.hpp"
#include "common/systick.hpp"
#include "glint/baked.hpp"
#include "glint/checksum.hpp"

namespace {

using Scene = GLINT_SCENE;
using Format = Scene::format;

#ifdef GLINT_BENCH_BAND
// Band rendering: colour and depth for GLINT_BENCH_BAND rows only (the RAM the linker map shows).
constexpr int band = GLINT_BENCH_BAND;
alignas(4) std::uint8_t frame[Scene::width * band * Format::bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * band : 1];
#else
alignas(4) std::uint8_t frame[Scene::width * Scene::height * Format::bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
#endif
glint::VertexScratch scratch[Scene::max_vertices];
#ifdef GLINT_BENCH_BAND
glint::TriangleBands triangle_bands[glint::max_triangles<Scene>()];  // the later bands skip what is outside them
#endif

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
    st::start();
    const std::uint64_t c0 = st::ticks();
    const std::uint64_t empty = st::ticks() - c0;  // what a reading itself costs
    std::uint32_t checksum = 0;
    for (int f = 0; f < GLINT_BENCH_FRAMES; ++f) {
        const std::uint64_t t0 = st::ticks();
#ifdef GLINT_BENCH_BAND
        // Each finished band goes into the checksum (the stand-in for the panel), timed apart and left out.
        std::uint64_t outside = 0;
        checksum = glint::fnv1a_basis;
        glint::render_baked_in_bands<Scene, band>(f, frame, depth, scratch, [&](int, int rows, const std::uint8_t* p) {
            const std::uint64_t s0 = st::ticks();
            checksum = glint::fnv1a(p, static_cast<std::uint32_t>(rows * Scene::width * Format::bytes), checksum);
            outside += st::ticks() - s0 + empty;
        }, triangle_bands);
        const std::uint64_t t = st::ticks() - t0 - outside;
#else
        const glint::RenderTarget<Format> target{{frame, Scene::width, Scene::height, Scene::width * Format::bytes},
                                                 Scene::features.depth_test ? depth : nullptr};
        glint::clear_baked<Scene>(target);
        glint::render_baked<Scene>(f, target, scratch);
        const std::uint64_t t = st::ticks() - t0;
        checksum = glint::frame_checksum(target.frame);
#endif
        say("frame ", static_cast<std::uint32_t>(f), " instructions ");
        sh::write_unsigned(instructions(t - empty));
        sh::write("\n");
    }
    say("checksum ", GLINT_BENCH_FRAMES - 1, " ");
    sh::write_hex(checksum);
    sh::write("\n");
    sh::exit(0);
}
