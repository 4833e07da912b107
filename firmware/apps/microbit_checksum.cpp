// firmware/apps/microbit_checksum.cpp — one frame of a baked scene on the micro:bit, proven by its checksum.
//
// The nRF51's 16 KiB of RAM holds the frame, the depth buffer if the scene needs one, one VertexScratch per
// vertex and the stack (the board's linker script fails the link when they do not fit). The app renders
// frame GLINT_CHECKSUM_FRAME once, prints "frame K checksum 0x..." (glint/checksum.hpp) over semihosting
// and ends the QEMU session with exit code 0; `glint-sim render SCENE --frame K --checksum` prints the
// same number when the device drew exactly what the host draws (tests/qemu).
//
// It also measures its stack: the free RAM between .bss and the stack pointer is painted with a pattern
// before rendering, and the deepest word overwritten afterwards gives the peak use, printed as
// "stack N of M bytes"; beyond the M bytes the linker script reserved, the exit code is 3.
#include <cstdint>

#include GLINT_SCENE_HEADER
#include "common/semihosting.hpp"
#include "glint/baked.hpp"
#include "glint/checksum.hpp"

#ifndef GLINT_CHECKSUM_FRAME
#define GLINT_CHECKSUM_FRAME 0
#endif

extern "C" std::uint32_t __bss_end, __stack_top, __stack_size;

namespace {

constexpr std::uint32_t paint = 0x5A17C0DEu;

// Fills the free RAM below the stack pointer (less a margin for this function's own frame).
__attribute__((noinline)) void paint_stack() {
    std::uint32_t* sp;
    asm volatile("mov %0, sp" : "=r"(sp));
    for (volatile std::uint32_t* p = &__bss_end; p < sp - 16; ++p) *p = paint;
}

// Bytes of stack used so far: from the top of RAM down to the deepest word no longer painted.
std::uint32_t stack_used() {
    const std::uint32_t* p = &__bss_end;
    while (p < &__stack_top && *p == paint) ++p;
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) - reinterpret_cast<std::uintptr_t>(p));
}

namespace sh = glint::board::semihosting;
using Scene = GLINT_SCENE;
constexpr int bytes = Scene::format::bytes;

alignas(4) std::uint8_t frame[Scene::width * Scene::height * bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
glint::VertexScratch scratch[Scene::max_vertices];

}  // namespace

extern "C" void glint_board_main() {
    paint_stack();
    const glint::RenderTarget<Scene::format> target{{frame, Scene::width, Scene::height, Scene::width * bytes},
                                                    Scene::features.depth_test ? depth : nullptr};
    glint::clear_baked<Scene>(target);
    glint::render_baked<Scene>(GLINT_CHECKSUM_FRAME, target, scratch);
    sh::write("frame ");
    sh::write_unsigned(GLINT_CHECKSUM_FRAME);
    sh::write(" checksum ");
    sh::write_hex(glint::frame_checksum(target.frame));
    const std::uint32_t used = stack_used(), reserved = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_size));
    sh::write("\nstack ");
    sh::write_unsigned(used);
    sh::write(" of ");
    sh::write_unsigned(reserved);
    sh::write(" bytes\n");
    sh::exit(used <= reserved ? 0 : 3);
}
