// glint-accuracy: how far glint's fixed-point illumination is from the double-precision judge.
//
// Prints, for each standard specular exponent, the exhaustive error of its lookup table, then the error
// distribution of the whole illumination model over random cases, for both direction formats.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "glint_sim/accuracy.hpp"
#include "glint_sim/exponents.hpp"
#include "glint_sim/quantize.hpp"

int main(int argc, char** argv) {
    CLI::App app{"glint-accuracy: error of the fixed-point illumination model against the double-precision judge"};
    glint::sim::ModelOptions opt;
    opt.cases = 200000;
    bool tables_only = false;
    app.add_option("--cases", opt.cases, "random model cases per direction format")->check(CLI::Range(1ull, 100000000ull));
    app.add_option("--seed", opt.seed, "seed of the random cases");
    app.add_option("--first-case", opt.first_case, "index of the first case (to reproduce a reported worst case)");
    app.add_option("--max-n", opt.max_n, "largest specular exponent drawn")->check(CLI::Range(1.0, 1e6));
    app.add_option("--max-intensity", opt.max_intensity, "largest light intensity drawn")->check(CLI::Range(0.0, 31.0));
    app.add_flag("--tables-only", tables_only, "only the specular tables");
    CLI11_PARSE(app, argc, argv);

    try {
        std::printf("Specular tables x^n (exhaustive over every q2_30 input in [0, 1]; %zu bytes per table)\n",
                    sizeof(glint::PowerTable<>));
        std::printf("%12s %14s %12s %9s\n", "n", "max err (LSB)", "worst x", "monotone");
        auto row = [](double n) {
            const auto r = glint::sim::measure_table(glint::sim::power_table_at_run_time(n), n);
            std::printf("%12.4f %14.4f %12.8f %9s\n", n, r.max_error_lsb, r.worst_x,
                        r.monotone && r.classes_constant ? "yes" : "NO");
            return r.max_error_lsb;
        };
        double worst = 0;
        for (double n : glint::sim::standard_exponents()) worst = std::max(worst, row(n));
        std::printf("max over n in [1, 1024]: %.4f LSB\n", worst);
        std::printf("beyond the target:\n");
        for (double n : glint::sim::extreme_exponents) row(n);
        if (tables_only) return 0;

        std::printf("\nIllumination model, q2_30 directions, n <= %g, Ip <= %g, 1-8 lights of every type:\n", opt.max_n,
                    opt.max_intensity);
        std::printf("%s\n", glint::sim::compare_model(opt).summary().c_str());
        // The 32-bit-products variant: its direction error (~2^-15) is amplified by n near the highlight.
        opt.fast_directions = true;
        opt.spots = false;
        for (double n : {32.0, 128.0, 1024.0}) {
            opt.max_n = n;
            std::printf("\nIllumination model, q2_14 directions (32-bit products only), n <= %g, directional and point lights:\n", n);
            std::printf("%s\n", glint::sim::compare_model(opt).summary().c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "glint-accuracy: %s\n", e.what());
        return 1;
    }
    return 0;
}
