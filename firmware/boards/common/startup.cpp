// firmware/boards/common/startup.cpp — reset and exception vectors shared by every Cortex-M board.
//
// Conventions
//   - One startup for ARMv6-M (Cortex-M0/M0+) and ARMv7-M (M3/M4): the 16 system entries of the vector
//     table are the same on both (ARMv6-M leaves MemManage, BusFault, UsageFault and DebugMon reserved;
//     filling them costs nothing and keeps one table). Device interrupts are a board's business: a board
//     puts its own table of handlers in section .isr_vector.irq, which sections.ld places right after this.
//   - Every handler is weak and defaults to glint_default_handler (a tight loop, so a debugger or a test's
//     timeout finds the core parked there rather than running off); an application overrides one by
//     defining a function of the same name (e.g. HardFault_Handler reporting over semihosting).
//   - Reset: copy .data from flash, zero .bss, run .preinit_array and .init_array (static constructors),
//     then call glint_board_main(). If it returns, the core sleeps (WFI) forever.
//   - Linker symbols come from common/sections.ld; the stack is the top of RAM (word 0 of the table).
#include <cstdint>

extern "C" {

// What the application defines: its entry point.
void glint_board_main();

extern std::uint32_t __stack_top;
extern std::uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;
using InitFn = void (*)();
extern InitFn __preinit_array_start[], __preinit_array_end[], __init_array_start[], __init_array_end[];

void glint_default_handler() {
    for (;;) asm volatile("" ::: "memory");  // parked: an unexpected exception
}

#define GLINT_WEAK_HANDLER(name) void name() __attribute__((weak, alias("glint_default_handler")))
GLINT_WEAK_HANDLER(NMI_Handler);
GLINT_WEAK_HANDLER(HardFault_Handler);
GLINT_WEAK_HANDLER(MemManage_Handler);
GLINT_WEAK_HANDLER(BusFault_Handler);
GLINT_WEAK_HANDLER(UsageFault_Handler);
GLINT_WEAK_HANDLER(SVC_Handler);
GLINT_WEAK_HANDLER(DebugMon_Handler);
GLINT_WEAK_HANDLER(PendSV_Handler);
GLINT_WEAK_HANDLER(SysTick_Handler);
#undef GLINT_WEAK_HANDLER

[[noreturn]] void Reset_Handler() {
    // Plain word loops: memcpy/memset are not to be trusted before .data and .bss exist.
    const std::uint32_t* src = &__data_load;
    for (std::uint32_t* p = &__data_start; p < &__data_end;) *p++ = *src++;
    for (std::uint32_t* p = &__bss_start; p < &__bss_end;) *p++ = 0;
    for (InitFn* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
    for (InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
    glint_board_main();
    for (;;) asm volatile("wfi");
}

using Vector = void (*)();
// Word 0 is the initial stack pointer, then the 15 system exceptions (0 = reserved).
__attribute__((section(".isr_vector"), used)) const Vector glint_system_vectors[16] = {
    reinterpret_cast<Vector>(&__stack_top),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    SVC_Handler,
    DebugMon_Handler,
    nullptr,
    PendSV_Handler,
    SysTick_Handler,
};
}
