// speed_accuracy: how much computer a given error bar costs. On the quick-scale column of
// verify's r1_equilibrium (N = 200, L = 100, g = 0.05, r = 1) and on the same column at
// r = 0.99, it measures (with verify's own measure_stationary / measure_response) the standard
// errors of T_eff = M <V_z^2>, of K-bar and of T_FDR (the temperature that makes the FDR hold
// over the band, fitted as in r1_equilibrium: the accuracy of the band statistic) against the
// CPU seconds spent, as the number of realizations and the record length grow; and, on both,
// the error of the linear-response estimate against dg/g at equal cost (same realizations),
// with T_FDR / T_eff at each dg/g (at r < 1 whether it tends to 1 as dg/g -> 0).
//   speed_accuracy [--smoke] --out speed_accuracy.json
// --smoke: tiny sizes, seconds (the CTest run); the figures then mean nothing.
#include "analysis/fdr.hpp"
#include "measure/column_scenes.hpp"
#include "measure/fdr_measurement.hpp"
#include "program/program.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace {

using namespace gfdr;
using namespace gfdr::verify;

// CPU seconds of the whole process (all threads): what the measurement costs, whatever the
// machine's load does to the wall clock.
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Setup {
    Scene scene;
    EngineState start;
    double c_over_g, decorrelation, integration_time, tail_time, omega_high;
    std::size_t segment;
    RunOptions options;
};

Setup make_setup(double restitution, bool smoke) {
    Setup s;
    s.scene = column_scene("speed_accuracy", 200, 100.0, 0.05, restitution, 1);
    s.scene.sample_interval = 1.0;
    s.c_over_g = std::sqrt(2.0) / s.scene.gravity;
    s.decorrelation = 10.0 * s.c_over_g;
    s.integration_time = 12.0 * s.c_over_g;
    s.tail_time = 8.0 * s.c_over_g;
    s.omega_high = 12.0 / s.c_over_g;
    s.segment = smoke ? 256 : 1024;
    s.options.threads = 2;
    s.options.quiet = true;
    s.start = equilibrate(s.scene, (smoke ? 2.0 : 40.0) * s.c_over_g);
    return s;
}

analysis::FrequencyGrid band_grid(const Setup& s, const analysis::SpectrumEstimate& spectrum) {
    analysis::FrequencyGrid grid{spectrum.frequency_resolution(), spectrum.first_reliable_bin, 0};
    while (grid.omega(grid.count) <= s.omega_high) ++grid.count;
    return grid;
}

// T_FDR/T0 and its error from the band, and the band chi^2, as r1_equilibrium computes them;
// and T_FDR/T_eff, the FDR's temperature against the measured T_eff (per realization, as Figs.
// 10-11 pair them): at r < 1 the FDR is expected with T_eff, not T0.
nlohmann::json fdr_fit(const Setup& s, const StationaryMeasurement& stationary,
                       const ResponseMeasurement& response, const analysis::FrequencyGrid& grid) {
    const std::vector<double> t0(stationary.effective_temperature.size(), 1.0);
    const auto fdr = analysis::compare_fdr(stationary.spectrum, t0, response.response, grid,
                                           response.response_error_dof);
    const auto fdr_teff =
        analysis::compare_fdr(stationary.spectrum, stationary.effective_temperature,
                              response.response, grid, response.response_error_dof);
    const double response_resolution = 2.0 * M_PI / (1.1 * s.integration_time);
    const std::size_t stride = analysis::band_stride(
        grid.spacing, analysis::independent_bin_stride(stationary.spectrum.window),
        response_resolution);
    const auto band = analysis::fdr_band_statistic(fdr, grid.omega(0), s.omega_high, stride);
    const analysis::FdrScale scale =
        analysis::fit_fdr_scale(fdr, grid.omega(0), s.omega_high, stride);
    const analysis::FdrScale scale_teff =
        analysis::fit_fdr_scale(fdr_teff, grid.omega(0), s.omega_high, stride);
    return {{"t_fdr", scale.ratio},
            {"t_fdr_error", scale.error},
            {"t_fdr_over_t_eff", scale_teff.ratio},
            {"t_fdr_over_t_eff_error", scale_teff.error},
            {"band_chi_square", band.chi_square},
            {"band_points", band.points}};
}

struct Timed {
    StationaryMeasurement stationary;
    double cpu;
};

Timed stationary_run(const Setup& s, int realizations, int segments) {
    const double before = cpu_seconds();
    StationaryMeasurement m = measure_stationary(s.scene, s.start, realizations, s.decorrelation,
                                                 s.segment, segments, s.options, "stationary");
    return {std::move(m), cpu_seconds() - before};
}

ResponseMeasurement response_run(const Setup& s, double relative_step, int realizations,
                                 const analysis::FrequencyGrid& grid, double height, double* cpu) {
    const double before = cpu_seconds();
    ResponseMeasurement m =
        measure_response(s.scene, s.start, relative_step, realizations, s.decorrelation,
                         s.integration_time, s.tail_time, grid, height, s.options, "response");
    *cpu = cpu_seconds() - before;
    return m;
}

nlohmann::json stationary_point(const Timed& t, int realizations, int segments,
                                std::size_t segment) {
    return {{"realizations", realizations},
            {"segments", segments},
            {"record_length", static_cast<double>(segments) * static_cast<double>(segment)},
            {"cpu_seconds", t.cpu},
            {"events", t.stationary.events},
            {"t_eff", t.stationary.temperature.mean},
            {"t_eff_error", t.stationary.temperature.error},
            {"k_bar", t.stationary.kinetic.mean},
            {"k_bar_error", t.stationary.kinetic.error}};
}

// Realizations grow at a fixed record (`base_segments`), then the record grows at fixed
// realizations (`record_realizations`).
struct SweepSizes {
    std::vector<int> realization_counts, segment_counts;
    int base_segments, record_realizations;
};

SweepSizes sweep_sizes(bool smoke) {
    return {smoke ? std::vector<int>{2, 4} : std::vector<int>{8, 16, 32, 64, 128},
            smoke ? std::vector<int>{1} : std::vector<int>{2, 4}, smoke ? 2 : 8, smoke ? 2 : 16};
}

// Each stationary run with its (realizations, segments).
using SizedRuns = std::vector<std::pair<std::pair<int, int>, Timed>>;

SizedRuns stationary_runs(const char* name, const Setup& s, const SweepSizes& sizes) {
    SizedRuns runs;
    for (const int r : sizes.realization_counts) {
        std::fprintf(stderr, "%s: %d realizations x %d segments\n", name, r, sizes.base_segments);
        runs.push_back({{r, sizes.base_segments}, stationary_run(s, r, sizes.base_segments)});
    }
    for (const int segments : sizes.segment_counts) {
        std::fprintf(stderr, "%s: %d realizations x %d segments\n", name, sizes.record_realizations,
                     segments);
        runs.push_back({{sizes.record_realizations, segments},
                        stationary_run(s, sizes.record_realizations, segments)});
    }
    return runs;
}

// The response every stationary point's T_FDR is fitted with.
struct ReferenceResponse {
    double step = 0.2;
    int realizations = 0;
    double cpu = 0.0;
    ResponseMeasurement response;
};

ReferenceResponse reference_response(const char* name, const Setup& s, bool smoke,
                                     const analysis::FrequencyGrid& grid, double height) {
    ReferenceResponse reference;
    reference.realizations = smoke ? 8 : 400;
    std::fprintf(stderr, "%s: response, dg/g = %.2f, %d realizations per sign\n", name,
                 reference.step, reference.realizations);
    reference.response =
        response_run(s, reference.step, reference.realizations, grid, height, &reference.cpu);
    return reference;
}

nlohmann::json scene_json(const Setup& s) {
    return {{"particles", s.scene.particles},
            {"width", s.scene.width},
            {"gravity", s.scene.gravity},
            {"restitution", s.scene.restitution},
            {"seed", s.scene.seed},
            {"segment_length", s.segment},
            {"decorrelation_time", s.decorrelation}};
}

void add_stationary_points(nlohmann::json& out, const Setup& s, const SweepSizes& sizes,
                           const SizedRuns& runs, const ReferenceResponse& reference,
                           const analysis::FrequencyGrid& grid) {
    for (const auto& [size, run] : runs) {
        nlohmann::json point = stationary_point(run, size.first, size.second, s.segment);
        point["fdr"] = fdr_fit(s, run.stationary, reference.response, grid);
        if (size.second == sizes.base_segments) out["by_realizations"].push_back(point);
        if (size.first == sizes.record_realizations) out["by_record_length"].push_back(point);
    }
}

// More realizations at the reference dg/g, ending with the reference itself.
void add_response_by_realizations(nlohmann::json& out, const char* name, const Setup& s, bool smoke,
                                  const StationaryMeasurement& best,
                                  const ReferenceResponse& reference,
                                  const analysis::FrequencyGrid& grid) {
    const std::vector<int> response_counts =
        smoke ? std::vector<int>{4} : std::vector<int>{50, 100, 200};
    for (const int r : response_counts) {
        std::fprintf(stderr, "%s: response, %d realizations per sign\n", name, r);
        double cpu = 0.0;
        const ResponseMeasurement m =
            response_run(s, reference.step, r, grid, best.height.mean, &cpu);
        nlohmann::json point = fdr_fit(s, best, m, grid);
        point["realizations_per_sign"] = r;
        point["cpu_seconds"] = cpu;
        out["response_by_realizations"].push_back(point);
    }
    nlohmann::json reference_point = fdr_fit(s, best, reference.response, grid);
    reference_point["realizations_per_sign"] = reference.realizations;
    reference_point["cpu_seconds"] = reference.cpu;
    out["response_by_realizations"].push_back(reference_point);
}

// The linear-response estimate's error: statistical (chi'' errors relative to the peak) and
// the finite-step remainder, dg/g times the half-difference of the +dg and -dg estimates (the
// first-order term the average cancels), as r1_equilibrium adds it.
void add_response_errors(nlohmann::json& point, const ResponseMeasurement& m, double step,
                         const analysis::FrequencyGrid& grid) {
    double peak = 0.0, statistical = 0.0, nonlinear = 0.0;
    for (std::size_t j = 0; j < grid.count; ++j) {
        peak = std::max(peak, std::fabs(m.response.imag_part[j]));
        statistical += m.response.imag_error[j];
        nonlinear =
            std::max(nonlinear, 0.5 * std::fabs(m.plus.imag_part[j] - m.minus.imag_part[j]));
    }
    statistical /= static_cast<double>(grid.count);
    point["chi2_statistical_relative"] = statistical / peak;
    point["chi2_first_order_relative"] = nonlinear / peak;
    point["chi2_remainder_relative"] = step * nonlinear / peak;
}

// dg/g at equal cost (the same realizations per sign).
void add_response_by_step(nlohmann::json& out, const char* name, const Setup& s, bool smoke,
                          const StationaryMeasurement& best, const analysis::FrequencyGrid& grid) {
    const int equal_cost = smoke ? 4 : 200;
    for (const double step :
         smoke ? std::vector<double>{0.4} : std::vector<double>{0.05, 0.1, 0.2, 0.4}) {
        std::fprintf(stderr, "%s: response, dg/g = %.2f, %d realizations per sign\n", name, step,
                     equal_cost);
        double cpu = 0.0;
        const ResponseMeasurement m =
            response_run(s, step, equal_cost, grid, best.height.mean, &cpu);
        nlohmann::json point = fdr_fit(s, best, m, grid);
        point["relative_step"] = step;
        point["realizations_per_sign"] = equal_cost;
        point["cpu_seconds"] = cpu;
        add_response_errors(point, m, step, grid);
        out["response_by_step"].push_back(point);
    }
}

// Each stationary point gets its T_FDR from one response measurement (its cost is listed
// apart); then the response: more realizations at dg/g = 0.2, then dg/g at equal cost.
nlohmann::json sweep(const char* name, double restitution, bool smoke) {
    std::fprintf(stderr, "%s: equilibrating\n", name);
    const Setup s = make_setup(restitution, smoke);
    const SweepSizes sizes = sweep_sizes(smoke);
    const SizedRuns runs = stationary_runs(name, s, sizes);
    const StationaryMeasurement& best =
        runs[sizes.realization_counts.size() - 1].second.stationary; // the most realizations
    const analysis::FrequencyGrid grid = band_grid(s, best.spectrum);
    const ReferenceResponse reference = reference_response(name, s, smoke, grid, best.height.mean);

    nlohmann::json out;
    out["scene"] = scene_json(s);
    add_stationary_points(out, s, sizes, runs, reference, grid);
    out["reference_response"] = {{"relative_step", reference.step},
                                 {"realizations_per_sign", reference.realizations},
                                 {"cpu_seconds", reference.cpu}};
    add_response_by_realizations(out, name, s, smoke, best, reference, grid);
    add_response_by_step(out, name, s, smoke, best, grid);
    return out;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Speed against accuracy: CPU time per error bar of verify's measurements"};
    bool smoke = false;
    std::string out_path = "speed_accuracy.json";
    app.add_flag("--smoke", smoke, "the smallest sizes (a test that it runs)");
    app.add_option("--out", out_path, "output JSON (default speed_accuracy.json)");
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "speed_accuracy")) return *code;
    return gfdr::program::run("speed_accuracy", [&] {
        const double start = cpu_seconds();
        const auto wall_start = std::chrono::steady_clock::now();
        nlohmann::json result;
        result["version"] = version_string();
        result["compiler"] = compiler_string();
        result["flags"] = compile_flags();
        result["smoke"] = smoke;
        result["r1_equilibrium"] = sweep("r1_equilibrium", 1.0, smoke);
        result["r0.99"] = sweep("r0.99", 0.99, smoke);
        result["total_cpu_seconds"] = cpu_seconds() - start;
        result["wall_seconds"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        gfdr::write_file_atomically(out_path, result.dump(1) + "\n");
        std::fprintf(stderr, "wrote %s (%.0f CPU s)\n", out_path.c_str(), cpu_seconds() - start);
        return 0;
    });
}
