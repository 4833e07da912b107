// glint/detail/fill.hpp — filling memory with a 32-bit pattern, the cost of clearing a frame.
//
// Conventions
//   - fill_words(p, n, w): n words at p (word-aligned) set to w. On Cortex-M several words go out per STM
//     instruction: four on ARMv6-M (STMIA takes low registers only), 8 words per turn of the loop; eight on
//     ARMv7-M, 16 per turn (about a quarter of an instruction per word). Elsewhere, and in -Os builds (size
//     first), a plain loop the compiler vectorises or keeps small.
#pragma once

#include <cstddef>
#include <cstdint>

namespace glint::detail {

#if defined(__arm__) && defined(__thumb2__) && !defined(__ARM_ARCH_6M__) && !defined(__OPTIMIZE_SIZE__)
#define GLINT_FILL_STM8 1
// (Not inlined there: eight fixed registers would otherwise shape the caller's allocation, where a frame's
// render loop is inlined around the clear: M3 edges_band16 +1.5 %.)
#define GLINT_FILL_INLINE [[gnu::noinline]] inline
#else
#define GLINT_FILL_INLINE inline
#endif

GLINT_FILL_INLINE void fill_words(std::uint32_t* p, std::size_t n, std::uint32_t w) {
#if defined(GLINT_FILL_STM8)
    // Fixed registers, so that the register list is ascending (what STM stores in order anyway).
    register std::uint32_t a asm("r0") = w;
    register std::uint32_t b asm("r1") = w;
    register std::uint32_t c asm("r2") = w;
    register std::uint32_t d asm("r3") = w;
    register std::uint32_t e asm("r4") = w;
    register std::uint32_t f asm("r5") = w;
    register std::uint32_t g asm("r6") = w;
    register std::uint32_t h asm("r7") = w;
    for (; n >= 16; n -= 16)
        asm volatile("stmia %0!, {%1, %2, %3, %4, %5, %6, %7, %8}\n\tstmia %0!, {%1, %2, %3, %4, %5, %6, %7, %8}"
                     : "+r"(p)
                     : "r"(a), "r"(b), "r"(c), "r"(d), "r"(e), "r"(f), "r"(g), "r"(h)
                     : "memory");
    if (n >= 8) {
        asm volatile("stmia %0!, {%1, %2, %3, %4, %5, %6, %7, %8}" : "+r"(p) : "r"(a), "r"(b), "r"(c), "r"(d), "r"(e), "r"(f), "r"(g), "r"(h) : "memory");
        n -= 8;
    }
#elif defined(__arm__) && defined(__thumb__) && !defined(__OPTIMIZE_SIZE__)
    // Fixed low registers, so that the register list is ascending (what STM stores in order anyway).
    register std::uint32_t a asm("r0") = w;
    register std::uint32_t b asm("r1") = w;
    register std::uint32_t c asm("r2") = w;
    register std::uint32_t d asm("r3") = w;
    for (; n >= 8; n -= 8)
        asm volatile("stmia %0!, {%1, %2, %3, %4}\n\tstmia %0!, {%1, %2, %3, %4}" : "+l"(p) : "l"(a), "l"(b), "l"(c), "l"(d) : "memory");
#endif
    for (; n > 0; --n) *p++ = w;
}

}  // namespace glint::detail
