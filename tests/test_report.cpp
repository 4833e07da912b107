// The Pareto front of glint-sim report (sim/tools/report.hpp): dominance, ties, fronts.
#include <gtest/gtest.h>

#include <vector>

#include "report.hpp"

using glint::sim::report::dominates;
using glint::sim::report::pareto_front;
using P = glint::sim::report::ParetoPoint;

TEST(Pareto, FasterAndMoreAccurateDominates) {
    EXPECT_TRUE(dominates(P{1, 0.5, 2}, P{2, 0.6, 2}));
    EXPECT_FALSE(dominates(P{2, 0.6, 2}, P{1, 0.5, 2}));
}

TEST(Pareto, ATradeOffDominatesNeither) {
    const P fast_rough{1, 3.0, 9}, slow_fine{10, 0.1, 1};
    EXPECT_FALSE(dominates(fast_rough, slow_fine));
    EXPECT_FALSE(dominates(slow_fine, fast_rough));
    EXPECT_EQ(pareto_front({fast_rough, slow_fine}), (std::vector<bool>{true, true}));
}

TEST(Pareto, EqualErrorButSlowerIsDominated) {
    // Bands: the same image (the same error), more time.
    EXPECT_TRUE(dominates(P{1, 0.5, 2}, P{1.2, 0.5, 2}));
    EXPECT_EQ(pareto_front({P{1, 0.5, 2}, P{1.2, 0.5, 2}, P{1.1, 0.5, 2}}), (std::vector<bool>{true, false, false}));
}

TEST(Pareto, EqualTimeButLessAccurateIsDominated) {
    EXPECT_TRUE(dominates(P{1, 0.4, 2}, P{1, 0.5, 2}));
    EXPECT_FALSE(dominates(P{1, 0.5, 2}, P{1, 0.4, 2}));
}

TEST(Pareto, TiesOfTheMeanAreBrokenByTheMax) {
    EXPECT_TRUE(dominates(P{1, 0.5, 1}, P{1, 0.5, 2}));
    EXPECT_TRUE(dominates(P{1, 0.5, 1}, P{2, 0.5, 2}));
    EXPECT_FALSE(dominates(P{1, 0.5, 2}, P{1, 0.5, 1}));
    // A lower max does not make up for a higher mean: the mean decides first.
    EXPECT_FALSE(dominates(P{1, 0.6, 0}, P{1, 0.5, 9}));
    EXPECT_TRUE(dominates(P{1, 0.5, 9}, P{1, 0.6, 0}));
}

TEST(Pareto, IdenticalPointsAreAllOnTheFront) {
    EXPECT_FALSE(dominates(P{1, 0.5, 2}, P{1, 0.5, 2}));
    EXPECT_EQ(pareto_front({P{1, 0.5, 2}, P{1, 0.5, 2}}), (std::vector<bool>{true, true}));
}

TEST(Pareto, FrontOfASweep) {
    const std::vector<P> pts = {
        {0.2, 5.0, 20},  // 0: fastest: on the front
        {0.3, 5.0, 20},  // 1: as accurate as 0, slower
        {0.3, 0.3, 6},   // 2: on the front
        {0.4, 0.3, 7},   // 3: slower than 2 and a worse max
        {2.5, 0.06, 1},  // 4: on the front
        {2.4, 0.06, 1},  // 5: faster than 4 with the same error: dominates it
        {0.25, 6.0, 1},  // 6: slower than 0 and a worse mean
        {9.0, 0.05, 1},  // 7: the most accurate: on the front
    };
    EXPECT_EQ(pareto_front(pts), (std::vector<bool>{true, false, true, false, false, true, false, true}));
    // Nothing on the front is dominated; everything off it is.
    const std::vector<bool> front = pareto_front(pts);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        bool dominated = false;
        for (std::size_t j = 0; j < pts.size(); ++j) dominated = dominated || (j != i && dominates(pts[j], pts[i]));
        EXPECT_EQ(front[i], !dominated) << i;
    }
}

TEST(Pareto, EmptyAndSingle) {
    EXPECT_TRUE(pareto_front({}).empty());
    EXPECT_EQ(pareto_front({P{3, 1, 1}}), (std::vector<bool>{true}));
}
