// firmware/boards/common/semihosting.hpp — text out and an exit code through the debugger (or QEMU).
//
// Conventions
//   - ARM semihosting on ARMv6-M and ARMv7-M: `BKPT 0xAB` with the operation in r0 and its argument in r1.
//     QEMU serves it with `-semihosting-config enable=on,target=native`; without a debugger or that flag the
//     BKPT faults (QEMU locks up): call these only in images meant to run under one.
//   - SYS_WRITE0 (0x04) prints a NUL-terminated string. SYS_READC (0x07) waits for one character from the
//     host's console (QEMU: its stdin), a way for a script to pace the firmware. SYS_EXIT_EXTENDED (0x20) ends
//     the session with an exit code (QEMU's own exit status), so a test can assert on the firmware's verdict;
//     plain SYS_EXIT can only say 0 or 1.
//   - Numbers are printed without libc: decimal (unsigned) and hexadecimal ("0x" and 8 digits), each built in
//     a small buffer on the stack and written in one call.
#pragma once

#include <cstdint>

namespace glint::board::semihosting {

enum class Op : std::uint32_t { write0 = 0x04, readc = 0x07, exit = 0x18, exit_extended = 0x20 };

// ADP_Stopped_ApplicationExit: "the program ended normally"; the exit code travels beside it.
inline constexpr std::uint32_t application_exit = 0x20026;

inline std::uint32_t call(Op op, const void* arg) {
    register std::uint32_t r0 asm("r0") = static_cast<std::uint32_t>(op);
    register const void* r1 asm("r1") = arg;
    asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

inline void write(const char* text) { call(Op::write0, text); }

// Blocks until the host sends a character; returns it.
inline char read_char() { return static_cast<char>(call(Op::readc, nullptr)); }

inline void write_unsigned(std::uint32_t v) {
    char buf[11];  // 4294967295 and the NUL
    char* p = buf + sizeof buf;
    *--p = '\0';
    do {
        *--p = static_cast<char>('0' + v % 10);
        v /= 10;
    } while (v != 0);
    write(p);
}

inline void write_hex(std::uint32_t v) {
    char buf[11] = {'0', 'x'};
    for (int i = 0; i < 8; ++i) buf[2 + i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 0xF];
    buf[10] = '\0';
    write(buf);
}

// Ends the session: QEMU exits with status `code`.
[[noreturn]] inline void exit(std::uint32_t code) {
    const std::uint32_t block[2] = {application_exit, code};
    call(Op::exit_extended, block);
    for (;;) asm volatile("wfi");  // a host that ignores the request: stay parked
}

}  // namespace glint::board::semihosting
