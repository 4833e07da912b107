// glint-sim report: error against run time over a sweep of configurations, and the accuracy baseline.
//
// Conventions
//   - A configuration is a scene with its shading algorithm, specular model (Phong or Blinn-Phong, for scenes
//     with a specular term), mesh density and normal estimation (the standard scenes), band height (whole
//     frame, 16 or 32 rows) and depth buffer (the 16-bit z-buffer, or none where the scene needs none).
//   - Error: the fixed-point image against the ideal one, the double-precision reference with the model
//     evaluated at every pixel (Phong shading) on the same mesh and materials, with the scene's normals (the
//     standard sphere with its analytic ones): what the algorithm, the normals and the arithmetic cost together. Beside it (fx_*), the error against the reference drawn with the
//     same algorithm: what the fixed-point arithmetic alone costs. Both on frame 0 of the turntable.
//   - Run time: host milliseconds per frame of the fixed-point path alone (clear, transform, clip, rasterize,
//     shade, store, in the scene's pixel format, every feature compiled in), the median over frames of the
//     turntable of each frame's fastest repetition; and Cortex-M3 / M0 instructions per frame where the QEMU
//     harness (tests/mcu) measured the same configuration, read from its CSV lines, never estimated.
//   - Bands and the absence of a depth buffer change the time only: each such image is asserted equal to the
//     whole frame drawn with the z-buffer, pixel for pixel, so its error is that frame's.
//   - Pareto-optimal (within a scene): no other row of the same scene is at least as fast and at least as
//     accurate and strictly better in one of the two. Accuracy orders by mean LSB, ties by max LSB. Two
//     fronts: by host time over every row, and by M3 instructions over the rows that have them.
//   - Precision variants the design has but the renderer cannot be asked for: q2_14 directions
//     (illumination.hpp; glint::render evaluates the model with q2_30) and power tables of other sizes
//     (Material and Light hold PowerTable<128>). The report says so instead of varying them.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace glint::sim::report {

struct Options {
    bool quick = false;               // a small subset, for tests (a few seconds)
    std::string out = "docs/report";  // report.csv, report.md, report.svg
    std::string mcu_reports;          // a directory holding tests/mcu's mcu.*.csv lines (empty: none)
    std::string scenes = "sim/scenes";
    std::string write_baseline;       // only write the accuracy baseline (every example scene x mode) here
    std::string readme;               // also replace the <!-- report:pareto --> block of this Markdown file
    std::function<std::string()> missing_value;  // add_command's: the name of an option given without its value
};

// The `report` subcommand of glint-sim: its options, into `options`. Unknown arguments and options without
// their value are left to run_report (exit code 2), not to CLI11.
CLI::App* add_command(CLI::App& app, Options& options);

// Runs the sweep (or writes the baseline). 0; 2 with a message on stderr for bad options or input files.
int run_report(const Options& options, const std::vector<std::string>& unparsed);

// One configuration as the Pareto front sees it: a cost (time) and its accuracy (lower is better for all).
struct ParetoPoint {
    double cost = 0;
    double mean = 0;  // mean error, LSB
    double max = 0;   // max error, LSB: breaks ties of the mean
};

// a is at least as accurate as b / strictly more accurate than b (mean first, then max).
inline bool accurate_at_least(const ParetoPoint& a, const ParetoPoint& b) {
    return a.mean < b.mean || (a.mean == b.mean && a.max <= b.max);
}
inline bool more_accurate(const ParetoPoint& a, const ParetoPoint& b) {
    return a.mean < b.mean || (a.mean == b.mean && a.max < b.max);
}

// a dominates b: no slower and no less accurate, and strictly better in one.
inline bool dominates(const ParetoPoint& a, const ParetoPoint& b) {
    return a.cost <= b.cost && accurate_at_least(a, b) && (a.cost < b.cost || more_accurate(a, b));
}

// For each point: true when no other point dominates it. Identical points are all on the front.
inline std::vector<bool> pareto_front(const std::vector<ParetoPoint>& points) {
    std::vector<bool> front(points.size(), true);
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = 0; j < points.size() && front[i]; ++j)
            if (j != i && dominates(points[j], points[i])) front[i] = false;
    return front;
}

}  // namespace glint::sim::report
