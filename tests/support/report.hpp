// tests/support/report.hpp — print a measured figure, and keep it for the end of the test command.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace glint::test {

// Prints `text` and appends it to $GLINT_REPORT_DIR/<file>.txt when the variable is set (ctest sets it).
inline void report(const std::string& file, const std::string& text) {
    std::printf("%s\n", text.c_str());
    if (const char* dir = std::getenv("GLINT_REPORT_DIR")) {
        std::ofstream out(std::string(dir) + "/" + file + ".txt", std::ios::app);
        out << text << '\n';
    }
}

}  // namespace glint::test
