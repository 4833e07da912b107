// tests/support/report.hpp — print a measured figure, and keep it for the README and the end of the test command.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace glint::test {

// Prints `text`; when $GLINT_REPORT_DIR is set (ctest sets it), also writes it to
// <dir>/<group>.<Suite>.<Test>.txt — one file per test, so the collected figures do not depend on the order in
// which ctest ran the tests. The first report of a test in this process replaces an older file.
inline void report(const std::string& group, const std::string& text) {
    std::printf("%s\n", text.c_str());
    const char* dir = std::getenv("GLINT_REPORT_DIR");
    if (dir == nullptr) return;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string path = std::string(dir) + "/" + group + "." + (info ? std::string(info->test_suite_name()) + "." + info->name() : "") + ".txt";
    static std::set<std::string> started;
    const bool first = started.insert(path).second;
    std::filesystem::create_directories(dir);
    std::ofstream out(path, first ? std::ios::trunc : std::ios::app);
    out << text << '\n';
    if (!out) ADD_FAILURE() << "cannot write the report " << path;
}

}  // namespace glint::test
