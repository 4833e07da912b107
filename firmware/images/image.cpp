// A firmware image that draws one baked scene, frame after frame, into RAM. It is what the link check and
// the size table measure: glint's renderer specialised to one scene, linked with nothing but libgcc.
// There is no board here, only a vector table and a reset handler; firmware/boards/ adds the startup code
// of real chips and the panels.
//
// Built by firmware/CMakeLists.txt with GLINT_SCENE_HEADER (the header `glint-sim bake` wrote) and
// GLINT_SCENE (the struct it defines).
#include <cstdint>

#include GLINT_SCENE_HEADER
#include "glint/baked.hpp"

namespace {

using Scene = GLINT_SCENE;
constexpr int bytes = Scene::format::bytes;

alignas(4) std::uint8_t frame[Scene::width * Scene::height * bytes];
std::uint16_t depth[Scene::features.depth_test ? Scene::width * Scene::height : 1];
glint::VertexScratch scratch[Scene::max_vertices];

}  // namespace

extern "C" [[noreturn]] void glint_image_main() {
    const glint::RenderTarget<Scene::format> target{{frame, Scene::width, Scene::height, Scene::width * bytes},
                                                    Scene::features.depth_test ? depth : nullptr};
    for (int f = 0;; ++f) {
        glint::clear_baked<Scene>(target);
        glint::render_baked<Scene>(f, target, scratch);
        asm volatile("" ::: "memory");  // the frame is "sent": keep the rendering
    }
}

extern "C" {
extern std::uint32_t __stack_top;
extern std::uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;

[[noreturn]] void glint_reset() {
    const std::uint32_t* src = &__data_load;
    for (std::uint32_t* p = &__data_start; p < &__data_end;) *p++ = *src++;
    for (std::uint32_t* p = &__bss_start; p < &__bss_end;) *p++ = 0;
    glint_image_main();
}

// Word 0: the initial stack pointer; word 1: the reset handler.
__attribute__((section(".isr_vector"), used)) const std::uintptr_t glint_vectors[2] = {
    reinterpret_cast<std::uintptr_t>(&__stack_top), reinterpret_cast<std::uintptr_t>(&glint_reset)};
}
