// The main() of the host tests that run one case at a time under umockdev (--gtest_filter per ctest test):
// a filter that selects no test fails instead of passing with nothing run (a renamed test would otherwise
// turn its ctest entry silently green).
#include <gtest/gtest.h>

#include <cstdio>

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    const int status = RUN_ALL_TESTS();
    if (::testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
        std::fprintf(stderr, "%s: the filter selected no test\n", argc > 0 ? argv[0] : "test");
        return 1;
    }
    return status;
}
