// firmware/apps/runtime_check.cpp — does the shared startup keep its promises on this board?
//
// Checks what every other image silently relies on: .data holds its initial values (copied from flash),
// .bss is zero, static constructors ran (.init_array), numbers print over semihosting. Prints one line per
// check and exits through SYS_EXIT_EXTENDED with the number of failed checks plus 40, so a test sees both a
// verdict and that the exit code travelled (0 would also be QEMU's status for a plain exit).
#include <cstdint>

#include "common/semihosting.hpp"

namespace {

namespace sh = glint::board::semihosting;

volatile std::uint32_t initialised = 0xC0FFEE42u;  // .data
volatile std::uint32_t zeroed[16];                 // .bss

struct Constructed {
    volatile std::uint32_t value;
    Constructed() : value(12345u) {}
};
Constructed constructed;  // dynamic initialisation: runs from .init_array

int failures = 0;

void check(const char* what, bool ok) {
    sh::write(ok ? "ok   " : "FAIL ");
    sh::write(what);
    sh::write("\n");
    failures += ok ? 0 : 1;
}

}  // namespace

extern "C" void glint_board_main() {
    check(".data copied", initialised == 0xC0FFEE42u);
    bool all_zero = true;
    for (const volatile std::uint32_t& z : zeroed) all_zero = all_zero && z == 0;
    check(".bss zeroed", all_zero);
    check("static constructor ran", constructed.value == 12345u);
    sh::write("numbers ");
    sh::write_unsigned(0);
    sh::write(" ");
    sh::write_unsigned(4294967295u);
    sh::write(" ");
    sh::write_hex(0x0123abcdu);
    sh::write("\n");
    sh::exit(40u + static_cast<std::uint32_t>(failures));
}
