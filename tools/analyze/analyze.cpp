// analyze RUN_DIR... --out DIR: turns `simulate` runs (all realizations of one scene) into the
// paper's observables (Secs. III, IV): S(ω) and Ŝ(ω̂) of δZ and of δK/mg, χ(ω) from gravity-step
// runs via the scaling relation, the FDR with T_eff = M<V_z²>, fits of μ̂ and Ω̂, P(C), the mean
// profiles, and the system's dimensionless numbers; TSV tables with errors, summary.json, and
// PNG plots through /usr/bin/python3 plot_analysis.py (copied beside the program by the build).
//
// Data flow: read and check every run (run_directory, run_set) → the runs as realizations
// (realization_adapter) → the shared reducers of verify and reproduce (reduction.cpp) → every
// table in memory (outputs.cpp and its parts) → all files written through StagedOutput
// (temporaries, then renames) → plot. So bad input (exit 2) writes nothing, and no half-written
// table is left. Exit codes: 0 ok, 2 usage or input error, 3 internal error.

#include "analyze_options.hpp"
#include "outputs.hpp"
#include "program/program.hpp"
#include "reference_engine/errors.hpp"
#include "run_io/run_set.hpp"
#include "run_io/staged_output.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace gfdr::analysis;
using gfdr::analyze::AnalysisOutput;
using gfdr::analyze::AnalyzeOptions;
using gfdr::analyze::format;
using nlohmann::json;

// Every file name analyze owns in an output directory (stale ones are removed).
const char* const kOwnedFiles[] = {"summary.json",      "spectrum.tsv",
                                   "spectrum_K.tsv",    "velocity_distribution.tsv",
                                   "profile.tsv",       "response.tsv",
                                   "response_time.tsv", "fdr.tsv",
                                   "spectrum.png",      "spectrum_scaled.png",
                                   "response.png",      "response_time.png",
                                   "fdr.png",           "velocity_distribution.png",
                                   "profile.png"};

// Runs the plotting script; never fails the analysis (the tables are the product).
void plot(const AnalyzeOptions& options) {
    std::cout.flush(); // the child must not inherit (and repeat) buffered output
    std::cerr.flush();
    const pid_t child = ::fork();
    if (child < 0) {
        std::cerr
            << "analyze: warning: cannot start the plotting script (fork failed); tables written\n";
        return;
    }
    if (child == 0) {
        std::vector<char*> argv{const_cast<char*>(options.python.c_str()),
                                const_cast<char*>(options.plot_script.c_str()),
                                const_cast<char*>(options.out.c_str())};
        std::string quiet = "--quiet";
        if (options.quiet) argv.push_back(quiet.data());
        argv.push_back(nullptr);
        ::execv(options.python.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 0) return;
    if (code == 4)
        std::cerr << "analyze: note: plots skipped (matplotlib not available to " << options.python
                  << "); tables written\n";
    else if (code == 127)
        std::cerr << "analyze: warning: cannot run " << options.python << " " << options.plot_script
                  << "; plots skipped, tables written\n";
    else
        std::cerr << "analyze: warning: plotting failed (exit " << code << "); tables written\n";
}

void print_report(const AnalysisOutput& out) {
    const json& s = out.summary;
    const auto show = [](const json& ve) {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "%.6g ± %.2g", ve.at("value").get<double>(),
                      ve.at("error").get<double>());
        return std::string(buffer);
    };
    std::cout << "analyze: " << s["inputs"]["stationary_runs"].size() << " stationary and "
              << s["inputs"]["step_runs"].size() << " gravity-step runs\n";
    std::cout << "  c = " << show(s["dimensionless"]["c"])
              << ", N_z = " << s["dimensionless"]["N_z"]
              << ", Lambda = " << s["dimensionless"]["Lambda"] << "\n";
    if (s.contains("effective_temperature"))
        std::cout << "  T_eff = " << show(s["effective_temperature"]) << "\n";
    for (const char* key : {"fit_spectrum", "fit_response"})
        if (s.contains(key) && !s[key].is_null())
            std::cout << "  " << key << ": mu_hat = " << show(s[key]["mu_hat"])
                      << ", Omega_hat = " << show(s[key]["Omega_hat"])
                      << ", reduced chi2 = " << s[key]["reduced_chi_square"] << "\n";
    if (s.contains("fdr") && !s["fdr"].is_null()) {
        const json& f = s["fdr"];
        std::cout << "  FDR band statistic: chi2 = " << f["chi_square"] << " over " << f["points"]
                  << " bins, p = " << f["p_value"] << "\n";
        if (!f["window_matched"].is_null())
            std::cout << "  FDR through the response window: chi2 = "
                      << f["window_matched"]["chi_square"] << " over "
                      << f["window_matched"]["points"]
                      << " bins, p = " << f["window_matched"]["p_value"] << "\n";
        if (!f["t_fdr_over_t_eff"].is_null())
            std::cout << "  T_FDR / T_eff = " << f["t_fdr_over_t_eff"]["value"].get<double>()
                      << " ± " << f["t_fdr_over_t_eff"]["error"].get<double>() << " over "
                      << f["groups"] << " groups\n";
    }
    for (const std::string& w : out.warnings) std::cout << "  warning: " << w << "\n";
}

// Drops the first `skip_time` of a stationary run (the approach to the stationary state).
void skip_transient(RunDirectory& run, double skip_time) {
    if (skip_time <= 0.0) return;
    RunTimeSeries& s = run.series;
    std::size_t first = 0;
    while (first < s.time.size() && s.time[first] - s.time.front() < skip_time) ++first;
    if (s.time.size() - first < 4)
        throw gfdr::ConfigError(run.path.string() + ": --skip-time " + format(skip_time, 6) +
                                " leaves fewer than 4 samples of the time series");
    for (auto* column :
         {&s.time, &s.height, &s.velocity, &s.kinetic_energy, &s.kinetic_x, &s.kinetic_z})
        if (!column->empty())
            column->erase(column->begin(), column->begin() + static_cast<long>(first));
}

int run(const AnalyzeOptions& options) {
    if (!(options.skip_time >= 0.0)) throw gfdr::ConfigError("--skip-time must be ≥ 0");
    std::vector<RunDirectory> runs;
    for (const std::string& d : options.run_directories) runs.push_back(read_run_directory(d));
    RunSet set = group_runs(std::move(runs));
    for (RunDirectory& r : set.stationary) skip_transient(r, options.skip_time);
    const AnalysisOutput result = gfdr::analyze::analyze_runs(set, options);

    StagedOutput staged(options.out);
    std::vector<std::string> written;
    for (const auto& [name, content] : result.files) {
        staged.add(name, content);
        written.push_back(name);
    }
    staged.commit();
    for (const char* name : kOwnedFiles)
        if (std::find(written.begin(), written.end(), name) == written.end()) {
            std::error_code ignored;
            std::filesystem::remove(std::filesystem::path(options.out) / name, ignored);
        }
    if (!options.quiet) print_report(result);
    if (options.plots) plot(options);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    AnalyzeOptions options;
    CLI::App app{
        "analyze: power spectra, step responses, the FDR and Langevin fits from simulate runs"};
    app.add_option("run_dirs", options.run_directories,
                   "run directories (all realizations of one scene)")
        ->required();
    app.add_option("--out", options.out, "output directory")->required();
    app.add_option("--band-low", options.band_low,
                   "low end of the frequency band for fits and the FDR statistic [1/tau]");
    app.add_option("--band-high", options.band_high,
                   "high end of the band [1/tau] (default: omega_hat_max g/c)");
    app.add_flag("--quiet", options.quiet, "print nothing on success");
    app.add_option("--window", options.window,
                   "spectral window: hann (the shared reduction's, and the only one)");
    app.add_option("--segments", options.segments, "Hann segments per stationary run (default 1)");
    app.add_option("--groups", options.groups,
                   "groups of the errors: run r of each kind in group r % G (default 0: as many "
                   "as the runs allow)");
    app.add_option(
        "--integration-fraction", options.integration_fraction,
        "fraction of the post-step record integrated for chi; the rest gives Z_inf (default 0.75)");
    app.add_option("--integration-time", options.integration_time,
                   "integration window of chi [tau] (rounded to whole samples; overrides "
                   "--integration-fraction)");
    app.add_option("--omega-hat-max", options.omega_hat_max,
                   "largest scaled frequency of the response and FDR tables (default 10)");
    app.add_option("--skip-time", options.skip_time,
                   "drop this much time [tau] from the start of every stationary run (default 0)");
    bool no_step_scaling = false, no_plots = false;
    app.add_flag("--no-step-scaling", no_step_scaling,
                 "report chi(w; g, g+dg) instead of the scaling-relation estimate of chi(w; g)");
    app.add_flag("--no-plots", no_plots, "write tables only");
    app.add_option("--python", options.python,
                   "Python interpreter for the plots (default /usr/bin/python3)");
    app.add_option("--plot-script", options.plot_script, "plotting script");
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "analyze")) return *code;
    options.step_scaling = !no_step_scaling;
    options.plots = !no_plots;
    return gfdr::program::run("analyze", [&] {
        try {
            return run(options);
        } catch (const std::invalid_argument& e) {
            // The estimators reject inputs they cannot handle (too short, too few realizations).
            throw gfdr::ConfigError(e.what());
        }
    });
}
