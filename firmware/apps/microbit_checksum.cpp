// firmware/apps/microbit_checksum.cpp — one frame of a baked scene on the micro:bit, proven by its checksum.
//
// The nRF51's 16 KiB of RAM holds the frame, the depth buffer if the scene needs one, one VertexScratch per
// vertex and the stack (the board's linker script fails the link when they do not fit). The app renders
// frame GLINT_CHECKSUM_FRAME once, prints "frame K checksum 0x..." (glint/checksum.hpp) over semihosting
// and ends the QEMU session with exit code 0; `glint-sim render SCENE --frame K --checksum` prints the
// same number when the device drew exactly what the host draws (tests/qemu).
#include <cstdint>

#include GLINT_SCENE_HEADER
#include "common/semihosting.hpp"
#include "glint/baked.hpp"
#include "glint/checksum.hpp"

#ifndef GLINT_CHECKSUM_FRAME
#define GLINT_CHECKSUM_FRAME 0
#endif

namespace {

namespace sh = glint::board::semihosting;
using Scene = GLINT_SCENE;
constexpr int bytes = Scene::format::bytes;

alignas(4) std::uint8_t frame[Scene::width * Scene::height * bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
glint::VertexScratch scratch[Scene::max_vertices];

}  // namespace

extern "C" void glint_board_main() {
    const glint::RenderTarget<Scene::format> target{{frame, Scene::width, Scene::height, Scene::width * bytes},
                                                    Scene::features.depth_test ? depth : nullptr};
    glint::clear_baked<Scene>(target);
    glint::render_baked<Scene>(GLINT_CHECKSUM_FRAME, target, scratch);
    sh::write("frame ");
    sh::write_unsigned(GLINT_CHECKSUM_FRAME);
    sh::write(" checksum ");
    sh::write_hex(glint::frame_checksum(target.frame));
    sh::write("\n");
    sh::exit(0);
}
