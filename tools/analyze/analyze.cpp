// analyze RUN_DIR... --out DIR: turns `simulate` runs (all realizations of one scene) into the
// paper's observables (Secs. III, IV): S(ω) and Ŝ(ω̂) of δZ and of δK/mg, χ(ω) from gravity-step
// runs via the scaling relation, the FDR with T_eff = M<V_z²>, fits of μ̂ and Ω̂, P(C), the mean
// profiles, and the system's dimensionless numbers; TSV tables with errors, summary.json, and
// PNG plots through /usr/bin/python3 plot_analysis.py (copied beside the program by the build).
//
// Data flow: read and check every run (run_directory, run_set) → compute everything in memory
// (pure gfdr_analysis functions) → write all files through StagedOutput (temporaries, then
// renames) → plot. So bad input (exit 2) writes nothing, and no half-written table is left.
// Exit codes: 0 ok, 2 usage or input error, 3 internal error.

#include "analysis/fdr.hpp"
#include "analysis/langevin_closed_form.hpp"
#include "analysis/langevin_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/statistics.hpp"
#include "analysis/step_response.hpp"
#include "analysis/velocity_distribution.hpp"
#include "program/program.hpp"
#include "reference_engine/errors.hpp"
#include "run_io/run_set.hpp"
#include "run_io/staged_output.hpp"
#include "run_io/tsv_table.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace gfdr::analysis;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct AnalyzeOptions {
    std::vector<std::string> run_directories;
    std::string out;
    std::optional<double> band_low, band_high;
    bool quiet = false;
    std::string window = "hann";
    std::size_t segments = 1;
    double integration_fraction = 0.75;
    double omega_hat_max = 10.0;
    double skip_time = 0.0; // dropped from the start of every stationary run (transients)
    bool step_scaling = true;
    bool plots = true;
    std::string python = "/usr/bin/python3";
    std::string plot_script = (gfdr::program::folder() / "plot_analysis.py").string();
};

// Everything analyze writes, computed before anything is written.
struct AnalysisOutput {
    std::vector<std::pair<std::string, std::string>> files;
    json summary;
    std::vector<std::string> warnings;
};

// Every file name analyze owns in an output directory (stale ones are removed).
const char* const kOwnedFiles[] = {"summary.json",      "spectrum.tsv",
                                   "spectrum_K.tsv",    "velocity_distribution.tsv",
                                   "profile.tsv",       "response.tsv",
                                   "response_time.tsv", "fdr.tsv",
                                   "spectrum.png",      "spectrum_scaled.png",
                                   "response.png",      "response_time.png",
                                   "fdr.png",           "velocity_distribution.png",
                                   "profile.png"};

std::string format(double value, int significant_digits = 3) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
    return buffer;
}

json value_and_error(double value, double error) {
    return {{"value", value}, {"error", error}};
}

json to_json(const ChiSquareSummary& c) {
    return {{"chi_square", c.chi_square},
            {"points", c.points},
            {"fitted_parameters", c.fitted_parameters},
            {"matched_dof", c.effective_dof},
            {"matched_scale", c.scale},
            {"p_value", c.p_value},
            {"reduced_chi_square", c.reduced()}};
}

// A fit's parameter shifts when the scale factors (K̄_COMz, c) move by one standard error: these
// move every scaled point together, so they are not in the fit's own (statistical) errors.
struct NormalisationShift {
    double mu_hat = 0.0, omega_hat = 0.0;
};

json to_json(const LangevinFit& f, const std::string& method,
             const NormalisationShift& shift = {}) {
    const double mu_total = std::hypot(f.mu_hat_error, shift.mu_hat);
    const double omega_total = std::hypot(f.omega_hat_error, shift.omega_hat);
    return {{"mu_hat",
             {{"value", f.mu_hat},
              {"error", mu_total},
              {"statistical_error", f.mu_hat_error},
              {"normalisation_error", shift.mu_hat}}},
            {"Omega_hat",
             {{"value", f.omega_hat},
              {"error", omega_total},
              {"statistical_error", f.omega_hat_error},
              {"normalisation_error", shift.omega_hat}}},
            {"correlation", f.correlation},
            {"chi_square", f.chi_square},
            {"points", f.points},
            {"dof", f.dof},
            {"reduced_chi_square", f.reduced_chi_square},
            {"p_value", f.p_value},
            {"converged", f.converged},
            {"method", method}};
}

double mean_of(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

double mean_square(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x * x;
    return s / static_cast<double>(v.size());
}

// Where the gravity step falls in a run's series (nearest sample; Z is continuous there).
std::size_t step_index(const RunDirectory& run) {
    const double dt = run.scene.sample_interval;
    const double position = (run.scene.gravity_step->time - run.series.time.front()) / dt;
    const long long index = std::llround(position);
    if (index < 0 || index + 4 > static_cast<long long>(run.series.time.size()))
        throw gfdr::ConfigError(run.path.string() +
                                ": gravity step at t = " + format(run.scene.gravity_step->time, 6) +
                                " leaves fewer than 4 samples of the recorded series after it");
    return static_cast<std::size_t>(index);
}

// Mean profile over runs with its error. Runs share the bin grid but each stops at its own
// highest occupied bin: beyond it, densities and counts are zero, while per-bin averages
// (kinetic energy, <m v²>) are undefined and are averaged over the runs that have the bin.
std::string profile_table(const std::vector<RunDirectory>& runs, const std::string& source) {
    const RunDirectory* longest = &runs.front();
    for (const RunDirectory& r : runs)
        if (r.profile.rows() > longest->profile.rows()) longest = &r;
    const TsvTable& grid = longest->profile;
    for (const RunDirectory& r : runs) {
        if (r.profile.header != grid.header)
            throw gfdr::ConfigError(r.path.string() + "/profile.tsv: columns differ from " +
                                    longest->path.string() + "/profile.tsv");
        const auto& z = r.profile.column("z");
        for (std::size_t i = 0; i < z.size(); ++i)
            if (std::abs(z[i] - grid.column("z")[i]) > 1e-9 * (1.0 + std::abs(z[i])))
                throw gfdr::ConfigError(r.path.string() + "/profile.tsv: bin centre " +
                                        std::to_string(z[i]) + " differs from " +
                                        longest->path.string() + "/profile.tsv");
    }
    const auto unit = [](const std::string& name) -> std::string {
        if (name == "z") return "[sigma]";
        if (name == "number_density") return "[1/sigma^2]";
        if (name == "area_fraction" || name == "count") return "[1]";
        if (name == "kinetic_energy" || name == "m_vx2" || name == "m_vz2") return "[k_B*T0]";
        return "";
    };
    const auto zero_beyond_last_bin = [](const std::string& name) {
        return name == "number_density" || name == "area_fraction" || name == "count";
    };
    const std::size_t rows = grid.rows();
    std::vector<TableColumn> columns{{"z[sigma]", grid.column("z")}};
    std::vector<double> runs_with_bin(rows, 0.0);
    for (std::size_t i = 0; i < rows; ++i)
        for (const RunDirectory& r : runs)
            if (i < r.profile.rows()) runs_with_bin[i] += 1.0;
    for (std::size_t c = 0; c < grid.header.size(); ++c) {
        const std::string& name = grid.header[c];
        if (name == "z") continue;
        std::vector<double> mean(rows, kNaN), error(rows, kNaN);
        for (std::size_t i = 0; i < rows; ++i) {
            std::vector<double> values;
            for (const RunDirectory& r : runs) {
                if (i < r.profile.rows()) {
                    if (std::isfinite(r.profile.columns[c][i]))
                        values.push_back(r.profile.columns[c][i]);
                } else if (zero_beyond_last_bin(name)) {
                    values.push_back(0.0);
                }
            }
            if (values.size() >= 2) {
                const MeanAndError m = mean_and_standard_error(values);
                mean[i] = m.mean;
                error[i] = m.standard_error;
            } else if (values.size() == 1) {
                mean[i] = values.front();
            }
        }
        columns.push_back({name + unit(name), std::move(mean)});
        columns.push_back({name + "_err" + unit(name), std::move(error)});
    }
    columns.push_back({"runs_with_bin[1]", std::move(runs_with_bin)});
    const std::vector<std::string> comments{
        "time-averaged profiles, mean over " + std::to_string(runs.size()) + " " + source +
            " runs; *_err = standard error over runs (nan where fewer than 2 runs reach the bin)",
        "beyond a run's last bin its number_density, area_fraction and count count as 0; per-bin "
        "averages are taken over the runs_with_bin runs that reach the bin"};
    return format_tsv_table(comments, columns);
}

// Rates of the stationary runs from their own totals (summary.json's this_run: a restart's
// totals since t = 0 would include its equilibration), mean and standard error over the runs;
// null unless every stationary run has them and there are at least two.
json wall_rates(const RunSet& set) {
    std::vector<double> collisions, injected, dissipated;
    for (const auto& r : set.stationary) {
        if (!r.this_run) return nullptr;
        collisions.push_back(r.this_run->bottom_wall_collisions / r.this_run->duration);
        injected.push_back(r.this_run->bottom_wall_energy / r.this_run->duration);
        dissipated.push_back(r.this_run->dissipated_energy / r.this_run->duration);
    }
    if (collisions.size() < 2) return nullptr;
    auto both = [](const std::vector<double>& v) {
        const MeanAndError m = mean_and_standard_error(v);
        return value_and_error(m.mean, m.standard_error);
    };
    return {{"source", "this_run of each stationary run, per unit time"},
            {"bottom_wall_collision_rate", both(collisions)},
            {"injected_power", both(injected)},
            {"dissipated_power", both(dissipated)}};
}

AnalysisOutput analyze_runs(const RunSet& set, const AnalyzeOptions& options) {
    AnalysisOutput out;
    json& summary = out.summary;
    const RunScene& scene = set.any().scene;
    const double mass = static_cast<double>(scene.particles); // M = N m, m = 1
    const double gravity = scene.gravity;
    const SpectralWindow window = parse_spectral_window(options.window);
    if (options.segments < 1) throw gfdr::ConfigError("--segments must be ≥ 1");
    if (!(options.integration_fraction > 0.0 && options.integration_fraction < 1.0))
        throw gfdr::ConfigError("--integration-fraction must lie in (0, 1)");
    if (!(options.omega_hat_max > 0.0)) throw gfdr::ConfigError("--omega-hat-max must be > 0");

    summary["scene"] = physical_scene(scene.json);
    json inputs = {{"stationary_runs", json::array()}, {"step_runs", json::array()}};
    for (const auto& r : set.stationary) inputs["stationary_runs"].push_back(r.path.string());
    for (const auto& r : set.step) inputs["step_runs"].push_back(r.path.string());
    summary["inputs"] = inputs;

    // --- K̄ (for c) from the stationary runs, else from the step runs' pre-step samples.
    std::vector<double> kinetic_means;
    if (!set.stationary.empty()) {
        for (const auto& r : set.stationary)
            kinetic_means.push_back(mean_of(r.series.kinetic_energy));
    } else {
        for (const auto& r : set.step) {
            const std::size_t k = step_index(r);
            if (k < 2)
                throw gfdr::ConfigError(r.path.string() +
                                        ": no stationary runs given and fewer than 2 "
                                        "samples before the gravity step: cannot "
                                        "measure K̄ (needed for c)");
            kinetic_means.push_back(mean_of(
                std::vector<double>(r.series.kinetic_energy.begin(),
                                    r.series.kinetic_energy.begin() + static_cast<long>(k))));
        }
    }
    const MeanAndError kinetic = mean_and_standard_error(kinetic_means);
    const double c = thermal_velocity(kinetic.mean);
    const double c_error = c * kinetic.standard_error / (2.0 * kinetic.mean);
    const DimensionlessNumbers numbers =
        dimensionless_numbers(mass, scene.width, scene.restitution, gravity, kinetic.mean);
    summary["kinetic_energy_mean"] = value_and_error(kinetic.mean, kinetic.standard_error);
    summary["kinetic_energy_source"] =
        set.stationary.empty() ? "pre-step samples of step runs" : "stationary runs";
    summary["wall"] = wall_rates(set);
    summary["dimensionless"] = {{"N_z", numbers.monolayers},
                                {"Lambda", numbers.lambda},
                                {"X", numbers.inelasticity_number},
                                {"c", value_and_error(c, c_error)},
                                {"l", numbers.length_scale},
                                {"c_over_g", numbers.time_scale},
                                {"tau_therm_estimate", numbers.thermal_time_estimate},
                                {"tau_diss_estimate", numbers.dissipation_time_estimate}};
    const double omega_max = options.omega_hat_max * gravity / c;

    // --- Stationary runs: T_eff, S(ω), S_K(ω), P(C), profiles.
    std::optional<SpectrumEstimate> spectrum;
    std::vector<double> temperatures;
    double com_kinetic_energy = kNaN;
    double band_low = options.band_low.value_or(0.0);
    double band_high = options.band_high.value_or(omega_max);
    if (!set.stationary.empty()) {
        std::vector<std::vector<double>> heights, velocities, kinetic_over_mg;
        std::vector<double> mean_heights;
        std::size_t shortest = std::numeric_limits<std::size_t>::max();
        for (const auto& r : set.stationary) {
            heights.push_back(r.series.height);
            velocities.push_back(r.series.velocity);
            std::vector<double> k = r.series.kinetic_energy;
            for (double& x : k) x /= gravity; // δK/mg, m = 1: a length like δZ
            kinetic_over_mg.push_back(std::move(k));
            temperatures.push_back(mass * mean_square(r.series.velocity));
            mean_heights.push_back(mean_of(r.series.height));
            shortest = std::min(shortest, r.series.height.size());
        }
        const MeanAndError teff = mean_and_standard_error(temperatures);
        com_kinetic_energy = 0.5 * teff.mean;
        summary["effective_temperature"] = value_and_error(teff.mean, teff.standard_error);
        summary["com_kinetic_energy_z"] =
            value_and_error(0.5 * teff.mean, 0.5 * teff.standard_error);
        summary["mean_height"] = value_and_error(
            mean_of(mean_heights), mean_and_standard_error(mean_heights).standard_error);
        summary["effective_over_granular_temperature"] =
            teff.mean / kinetic.mean; // T_eff/T, k_B T = K̄ (d = 2)

        const std::size_t segment = shortest / options.segments;
        if (segment < 16)
            throw gfdr::ConfigError("stationary runs have " + std::to_string(shortest) +
                                    " samples: too few for " + std::to_string(options.segments) +
                                    " segments of at least 16");
        const double dt = scene.sample_interval;
        spectrum = estimate_power_spectrum(heights, {dt, segment, window, true});
        const SpectrumEstimate spectrum_k =
            estimate_power_spectrum(kinetic_over_mg, {dt, segment, window, false});
        if (!options.band_low) band_low = spectrum->angular_frequency[spectrum->first_reliable_bin];
        const ScaleFactors scales{c, gravity, com_kinetic_energy, mass};

        summary["spectrum"] = {
            {"window", to_string(window)},
            {"segment_length", segment},
            {"segments_per_realization", spectrum->segments_per_realization},
            {"realizations", spectrum->realizations},
            {"sample_interval", dt},
            {"frequency_resolution", spectrum->frequency_resolution()},
            {"nyquist_frequency", std::numbers::pi / dt},
            {"parseval",
             {{"integral_S_domega_over_2pi", integrate_two_sided(spectrum->power, segment, dt)},
              {"mean_windowed_variance", spectrum->mean_windowed_variance}}}};

        // Fit Ŝ on every independent reliable bin in the band.
        std::vector<double> w, s, se;
        std::vector<double> used(spectrum->power.size(), 0.0);
        for (std::size_t k = spectrum->first_reliable_bin; k < spectrum->power.size();
             k += independent_bin_stride(window)) {
            const double omega = spectrum->angular_frequency[k];
            if (omega < band_low || omega > band_high) continue;
            w.push_back(scaled_frequency(omega, scales));
            s.push_back(scaled_power(spectrum->power[k], scales));
            se.push_back(scaled_power(spectrum->standard_error[k], scales));
            used[k] = 1.0;
        }
        std::optional<LangevinFit> fit;
        try {
            fit = fit_scaled_spectrum(w, s, se);
            // Ŝ ∝ 1/K̄_COMz and ∝ c^{-3} at ω̂ ∝ c: refit with each moved by its error.
            const auto refit = [&](double k_factor, double c_factor) {
                std::vector<double> w2 = w, s2 = s, se2 = se;
                for (double& x : w2) x *= c_factor;
                const double f = 1.0 / (k_factor * c_factor * c_factor * c_factor);
                for (double& x : s2) x *= f;
                for (double& x : se2) x *= f;
                return fit_scaled_spectrum(w2, s2, se2);
            };
            const LangevinFit by_k = refit(1.0 + teff.standard_error / teff.mean, 1.0);
            const LangevinFit by_c = refit(1.0, 1.0 + c_error / c);
            const NormalisationShift shift{
                std::hypot(by_k.mu_hat - fit->mu_hat, by_c.mu_hat - fit->mu_hat),
                std::hypot(by_k.omega_hat - fit->omega_hat, by_c.omega_hat - fit->omega_hat)};
            summary["fit_spectrum"] = to_json(
                *fit, "weighted least squares on independent bins, model-proportional errors",
                shift);
            // Window smoothing biases μ̂ when segments span few correlation times τ_c (Hann:
            // +2.2% at T = 12.8 τ_c, +0.5% at 25.6 τ_c, +0.14% at 51 τ_c for the paper's μ̂, Ω̂).
            const double mu = fit->mu_hat / numbers.time_scale,
                         omega0 = fit->omega_hat / numbers.time_scale;
            const double correlation_time =
                mu > 2.0 * omega0 ? 1.0 / (0.5 * mu - std::sqrt(0.25 * mu * mu - omega0 * omega0))
                                  : 2.0 / mu;
            const double segment_time = static_cast<double>(segment) * dt;
            summary["spectrum"]["segment_over_correlation_time"] = segment_time / correlation_time;
            if (segment_time < 25.0 * correlation_time)
                out.warnings.push_back(
                    "spectrum segments span only " + format(segment_time / correlation_time) +
                    " correlation times: the window's smoothing biases mu_hat by ~+" +
                    format(2.2 * std::pow(12.8 * correlation_time / segment_time, 2), 2) +
                    "%; use fewer --segments");
        } catch (const std::invalid_argument& e) {
            out.warnings.push_back(std::string("spectrum fit skipped: ") + e.what());
            summary["fit_spectrum"] = nullptr;
        }

        std::vector<TableColumn> cols{
            {"omega[1/tau]", {}},       {"S[sigma^2*tau]", {}},
            {"S_err[sigma^2*tau]", {}}, {"omega_hat[1]", {}},
            {"S_hat[1]", {}},           {"S_hat_err[1]", {}},
            {"S_hat_fit[1]", {}},       {"S_hat_closed_form_paper[1]", {}},
            {"reliable[1]", {}},        {"used_in_fit[1]", {}}};
        for (std::size_t k = 0; k < spectrum->power.size(); ++k) {
            const double wh = scaled_frequency(spectrum->angular_frequency[k], scales);
            cols[0].values.push_back(spectrum->angular_frequency[k]);
            cols[1].values.push_back(spectrum->power[k]);
            cols[2].values.push_back(spectrum->standard_error[k]);
            cols[3].values.push_back(wh);
            cols[4].values.push_back(scaled_power(spectrum->power[k], scales));
            cols[5].values.push_back(scaled_power(spectrum->standard_error[k], scales));
            cols[6].values.push_back(fit ? scaled_power_spectrum(fit->mu_hat, fit->omega_hat, wh)
                                         : kNaN);
            cols[7].values.push_back(scaled_power_spectrum(0.5, 1.7, wh));
            cols[8].values.push_back(k >= spectrum->first_reliable_bin ? 1.0 : 0.0);
            cols[9].values.push_back(used[k]);
        }
        const std::vector<std::string> spectrum_comments{
            "two-sided power spectrum of dZ = Z - Zbar, S(w) = int dt e^{-iwt} <dZ(0) dZ(t)>, mean "
            "over " +
                std::to_string(spectrum->realizations) + " realizations x " +
                std::to_string(spectrum->segments_per_realization) + " segments of " +
                std::to_string(segment) + " samples, " + std::string(to_string(window)) + " window",
            "*_err = standard error from the spread over realizations; bins with reliable = 0 are "
            "changed by removing each segment's mean",
            "omega_hat = w c/g, S_hat = S / [4 (c/g)^3 K_COMz/M]; S_hat_fit: Eq. (scps) at the "
            "fitted "
            "mu_hat, Omega_hat; S_hat_closed_form_paper: Eq. (scps) at the paper's mu_hat = 0.50, "
            "Omega_hat = 1.7"};
        out.files.emplace_back("spectrum.tsv", format_tsv_table(spectrum_comments, cols));

        std::vector<TableColumn> kcols{{"omega[1/tau]", spectrum_k.angular_frequency},
                                       {"S_K[sigma^2*tau]", spectrum_k.power},
                                       {"S_K_err[sigma^2*tau]", spectrum_k.standard_error},
                                       {"reliable[1]", {}}};
        for (std::size_t k = 0; k < spectrum_k.power.size(); ++k)
            kcols[3].values.push_back(k >= spectrum_k.first_reliable_bin ? 1.0 : 0.0);
        const std::vector<std::string> kcomments{"two-sided power spectrum of dK(t)/(m g), K = "
                                                 "kinetic energy per disk (the paper's Fig. 7), "
                                                 "same estimator and segments as spectrum.tsv"};
        out.files.emplace_back("spectrum_K.tsv", format_tsv_table(kcomments, kcols));

        const VelocityDistribution p = scaled_velocity_distribution(velocities);
        std::vector<TableColumn> vcols{{"C_low[1]", p.bin_low},
                                       {"C_high[1]", p.bin_high},
                                       {"P[1]", p.density},
                                       {"P_err[1]", p.density_error},
                                       {"P_gaussian[1]", p.gaussian_density},
                                       {"z[1]", p.z_score},
                                       {"used_in_test[1]", {}}};
        for (int u : p.used_in_test) vcols[6].values.push_back(u);
        const std::vector<std::string> vcomments{
            "scaled centre-of-mass velocity distribution P(C), C = V_z/(2 K_COMz,r/M)^{1/2} per "
            "realization; "
            "P_gaussian = bin average of the unit Gaussian; errors from the spread over "
            "realizations"};
        out.files.emplace_back("velocity_distribution.tsv", format_tsv_table(vcomments, vcols));
        summary["velocity_distribution"] = {{"velocity_scale", p.velocity_scale},
                                            {"fraction_outside_table", p.fraction_outside},
                                            {"gaussian_test", to_json(p.gaussian_test)}};
        out.files.emplace_back("profile.tsv", profile_table(set.stationary, "stationary"));
    } else {
        out.files.emplace_back("profile.tsv", profile_table(set.step, "gravity-step"));
        out.warnings.push_back("no stationary runs: no spectrum, T_eff, P(C) or FDR");
    }
    summary["band"] = {band_low, band_high};

    // --- Step runs: χ(ω) via the scaling relation, its fit, and the FDR.
    if (!set.step.empty()) {
        const RunScene& step_scene = set.step.front().scene;
        const double dt = step_scene.sample_interval;
        const double delta_g = step_scene.gravity_step->delta;
        const double lambda = options.step_scaling ? (gravity + delta_g) / gravity : 1.0;
        std::size_t post = std::numeric_limits<std::size_t>::max();
        std::vector<std::size_t> starts;
        for (const auto& r : set.step) {
            starts.push_back(step_index(r));
            post = std::min(post, r.series.height.size() - starts.back());
        }
        const std::size_t n_int = static_cast<std::size_t>(
            std::floor(options.integration_fraction * static_cast<double>(post)));
        if (n_int < 2 || post - n_int < 2)
            throw gfdr::ConfigError(
                "gravity-step runs have " + std::to_string(post) +
                " samples after the step: too few to split into integration window and tail");
        std::vector<std::vector<double>> heights;
        for (std::size_t i = 0; i < set.step.size(); ++i) {
            const auto& z = set.step[i].series.height;
            heights.emplace_back(z.begin() + static_cast<long>(starts[i]),
                                 z.begin() + static_cast<long>(starts[i] + post));
        }
        const double t_int = static_cast<double>(n_int - 1) * dt;
        const double resolution = 2.0 * std::numbers::pi / (lambda * t_int);

        FrequencyGrid grid;
        if (spectrum) {
            grid.spacing = spectrum->frequency_resolution();
            grid.first_index = spectrum->first_reliable_bin;
            const std::size_t last =
                std::min(spectrum->power.size() - 1,
                         static_cast<std::size_t>(std::floor(omega_max / grid.spacing)));
            grid.count = last >= grid.first_index ? last - grid.first_index + 1 : 0;
        } else {
            grid.spacing = 0.5 * resolution;
            grid.first_index = 1;
            grid.count = static_cast<std::size_t>(std::floor(omega_max / grid.spacing));
            if (!options.band_low) band_low = grid.spacing;
            summary["band"] = {band_low, band_high};
        }
        if (grid.count == 0)
            throw gfdr::ConfigError(
                "no frequency bins below omega_hat_max = " + format(options.omega_hat_max, 6) +
                " (omega = " + format(omega_max, 6) +
                "): raise --omega-hat-max or the record length");
        StepResponseOptions step_options{dt, mass, delta_g, n_int};
        step_options.keep_per_realization = true;
        const FrequencyResponse response =
            options.step_scaling ? linear_response_by_scaling(heights, grid, step_options, gravity)
                                 : step_response_spectrum(heights, grid, step_options);
        const MeanRelaxation relaxation = mean_relaxation(heights, step_options);

        const double theta_max = grid.omega(grid.count - 1) * lambda * dt;
        if (theta_max > 1.0)
            out.warnings.push_back(
                "response evaluated up to omega*dt = " + format(theta_max) +
                " > 1, where the interpolation remainder O((omega dt)^4) is no longer small");
        // Has the mean relaxed by the end of the integration window? (truncation bias ∝ |u|)
        const double u_end = relaxation.mean[n_int - 1],
                     u_end_error = relaxation.standard_error[n_int - 1];
        if (std::abs(u_end) > 3.0 * u_end_error &&
            std::abs(u_end) > 0.01 * std::abs(relaxation.mean[0]))
            out.warnings.push_back(
                "mean response has not relaxed by the end of the integration window "
                "(|u| = " +
                format(std::abs(u_end)) + " > 3 sigma): chi is truncated");

        const ScaleFactors scales{c, gravity, com_kinetic_energy, mass};
        const double chi_scale = response_scale(scales);
        // Fit points: every bin at the response's resolution within the band, thinned further
        // if needed so that the realizations determine their covariance well (2K ≤ (R − 3)/2,
        // i.e. a Hartlap factor ≤ 2).
        std::size_t response_stride = band_stride(grid.spacing, 1, resolution);
        const auto collect = [&](std::size_t stride) {
            std::vector<std::size_t> indices;
            for (std::size_t j = 0; j < grid.count; j += stride) {
                const double omega = grid.omega(j);
                if (omega >= band_low && omega <= band_high) indices.push_back(j);
            }
            return indices;
        };
        std::vector<std::size_t> fit_indices = collect(response_stride);
        const std::size_t covariance_points = set.step.size() >= 3 ? (set.step.size() - 3) / 4 : 0;
        const bool correlated_fit = covariance_points >= 3;
        if (correlated_fit && fit_indices.size() > covariance_points) {
            response_stride *= (fit_indices.size() + covariance_points - 1) / covariance_points;
            fit_indices = collect(response_stride);
        }
        std::vector<double> w, re, im, re_err, im_err;
        std::vector<std::vector<double>> stacked(response.realizations);
        for (std::size_t j : fit_indices) {
            w.push_back(scaled_frequency(grid.omega(j), scales));
            re.push_back(response.real_part[j] * chi_scale);
            im.push_back(response.imag_part[j] * chi_scale);
            re_err.push_back(response.real_error[j] * chi_scale);
            im_err.push_back(response.imag_error[j] * chi_scale);
        }
        for (std::size_t r = 0; r < response.realizations; ++r) {
            for (std::size_t j : fit_indices)
                stacked[r].push_back(response.per_realization_real[r][j] * chi_scale);
            for (std::size_t j : fit_indices)
                stacked[r].push_back(response.per_realization_imag[r][j] * chi_scale);
        }
        std::optional<LangevinFit> fit;
        try {
            // χ̂ ∝ c^{-2} at ω̂ ∝ c: the refit with c moved by its error gives the normalisation
            // part.
            const auto fit_with = [&](double c_factor) {
                std::vector<double> w2 = w, re2 = re, im2 = im, re_err2 = re_err, im_err2 = im_err;
                std::vector<double> covariance = covariance_of_mean(stacked);
                const double f = 1.0 / (c_factor * c_factor);
                for (double& x : w2) x *= c_factor;
                for (auto* v : {&re2, &im2, &re_err2, &im_err2})
                    for (double& x : *v) x *= f;
                for (double& x : covariance) x *= f * f;
                return correlated_fit ? fit_scaled_response_correlated(w2, re2, im2, covariance,
                                                                       response.realizations)
                                      : fit_scaled_response(w2, re2, re_err2, im2, im_err2);
            };
            fit = fit_with(1.0);
            const LangevinFit by_c = fit_with(1.0 + c_error / c);
            const NormalisationShift shift{std::abs(by_c.mu_hat - fit->mu_hat),
                                           std::abs(by_c.omega_hat - fit->omega_hat)};
            if (correlated_fit) {
                summary["fit_response"] = to_json(
                    *fit, "generalised least squares with the covariance over realizations", shift);
            } else {
                summary["fit_response"] =
                    to_json(*fit, "weighted least squares, points treated as independent", shift);
                out.warnings.push_back(
                    "only " + std::to_string(set.step.size()) +
                    " step runs (< 15): the response fit treats chi' points as independent, "
                    "so its errors are underestimated");
            }
        } catch (const std::invalid_argument& e) {
            out.warnings.push_back(std::string("response fit skipped: ") + e.what());
            summary["fit_response"] = nullptr;
        }

        std::vector<double> used(grid.count, 0.0);
        for (std::size_t j : fit_indices) used[j] = 1.0;
        std::vector<TableColumn> cols{{"omega[1/tau]", response.angular_frequency},
                                      {"chi_re[tau^2/m]", response.real_part},
                                      {"chi_re_err[tau^2/m]", response.real_error},
                                      {"chi_im[tau^2/m]", response.imag_part},
                                      {"chi_im_err[tau^2/m]", response.imag_error},
                                      {"omega_hat[1]", {}},
                                      {"chi_hat_re[1]", {}},
                                      {"chi_hat_re_err[1]", {}},
                                      {"chi_hat_im[1]", {}},
                                      {"chi_hat_im_err[1]", {}},
                                      {"chi_hat_re_fit[1]", {}},
                                      {"chi_hat_im_fit[1]", {}},
                                      {"used_in_fit[1]", used}};
        for (std::size_t j = 0; j < grid.count; ++j) {
            const double wh = scaled_frequency(grid.omega(j), scales);
            cols[5].values.push_back(wh);
            cols[6].values.push_back(response.real_part[j] * chi_scale);
            cols[7].values.push_back(response.real_error[j] * chi_scale);
            cols[8].values.push_back(response.imag_part[j] * chi_scale);
            cols[9].values.push_back(response.imag_error[j] * chi_scale);
            cols[10].values.push_back(fit ? scaled_response_real(fit->mu_hat, fit->omega_hat, wh)
                                          : kNaN);
            cols[11].values.push_back(fit ? scaled_response_imag(fit->mu_hat, fit->omega_hat, wh)
                                          : kNaN);
        }
        const std::vector<std::string> comments{
            std::string("frequency response chi = chi' - i chi'' from ") +
                std::to_string(response.realizations) +
                " gravity-step runs g -> g + dg, dg = " + format(delta_g, 6) +
                (options.step_scaling ? ", mapped to dg -> 0 by the scaling relation chi(w; g) = "
                                        "lambda^2 chi(lambda w; g, g+dg), lambda = " +
                                            format(lambda, 6)
                                      : ", unscaled chi(w; g, g+dg)"),
            "integration over T_int = " + format(t_int, 6) +
                " tau after the step, Z_inf from the remaining " + std::to_string(post - n_int) +
                " samples; *_err from the spread over realizations",
            "chi_hat = chi M g^2/c^2 at omega_hat = w c/g; *_fit: Eqs. (scaledchireal), "
            "(scaledchiimag) at the fitted mu_hat, Omega_hat"};
        out.files.emplace_back("response.tsv", format_tsv_table(comments, cols));

        std::vector<TableColumn> tcols{
            {"t_since_step[tau]", relaxation.time},
            {"mean_Z_minus_Z_inf[sigma]", relaxation.mean},
            {"mean_Z_minus_Z_inf_err[sigma]", relaxation.standard_error}};
        const std::vector<std::string> tcomments{"ensemble-mean relaxation <Z>_t - Z_inf after the "
                                                 "gravity step (Z_inf from each run's tail); "
                                                 "chi(t; g, g+dg) = -(d/dt of this)/(M dg)"};
        out.files.emplace_back("response_time.tsv", format_tsv_table(tcomments, tcols));

        summary["response"] = {{"gravity_step_delta", delta_g},
                               {"relative_step", delta_g / gravity},
                               {"scaling_relation_applied", options.step_scaling},
                               {"lambda", lambda},
                               {"realizations", response.realizations},
                               {"integration_time", t_int},
                               {"tail_samples", post - n_int},
                               {"resolution", resolution},
                               {"max_omega_dt", theta_max},
                               {"fit_stride_bins", response_stride}};

        if (spectrum) {
            const FdrComparison fdr = compare_fdr(*spectrum, temperatures, response, grid,
                                                  static_cast<double>(response.realizations) - 1.0);
            const std::size_t stride =
                band_stride(grid.spacing, independent_bin_stride(window), resolution);
            std::vector<int> in_band;
            const ChiSquareSummary statistic =
                fdr_band_statistic(fdr, band_low, band_high, stride, &in_band);
            std::vector<TableColumn> fcols{{"omega[1/tau]", fdr.angular_frequency},
                                           {"lhs_omega_S_over_2Teff[tau^2/m]", fdr.lhs},
                                           {"lhs_err[tau^2/m]", fdr.lhs_error},
                                           {"rhs_chi_im[tau^2/m]", fdr.rhs},
                                           {"rhs_err[tau^2/m]", fdr.rhs_error},
                                           {"z[1]", fdr.z_score},
                                           {"dof[1]", fdr.dof},
                                           {"used_in_band_statistic[1]", {}}};
            for (int u : in_band) fcols[7].values.push_back(u);
            const std::vector<std::string> fcomments{
                "FDR, Eq. (fdt): lhs = w S(w)/(2 T_eff), T_eff = M <V_z^2> = " +
                    format(fdr.effective_temperature, 6) +
                    " (jackknife error over stationary runs), rhs = chi''(w) from the step runs",
                "z = (lhs - rhs)/sqrt(lhs_err^2 + rhs_err^2), dof = Welch-Satterthwaite; the band "
                "statistic "
                "sums z^2 over bins with used_in_band_statistic = 1 (every " +
                    std::to_string(stride) +
                    "th bin, so that both estimates are independent between them)"};
            out.files.emplace_back("fdr.tsv", format_tsv_table(fcomments, fcols));
            json band_statistic = to_json(statistic);
            band_statistic["band"] = {band_low, band_high};
            band_statistic["stride_bins"] = stride;
            summary["fdr"] = band_statistic;
        } else {
            summary["fdr"] = nullptr;
        }
    } else {
        summary["response"] = nullptr;
        summary["fit_response"] = nullptr;
        summary["fdr"] = nullptr;
        out.warnings.push_back("no gravity-step runs: no response, no FDR");
    }
    summary["warnings"] = out.warnings;
    summary["analyze"] = {
        {"window", options.window},
        {"segments", options.segments},
        {"integration_fraction", options.integration_fraction},
        {"omega_hat_max", options.omega_hat_max},
        {"skip_time", options.skip_time},
        {"units", "m = sigma = k_B T0 = 1; time in tau = sigma (m/k_B T0)^{1/2}; M = N"}};
    out.files.emplace_back("summary.json", summary.dump(2) + "\n");
    return out;
}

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
    if (s.contains("fdr") && !s["fdr"].is_null())
        std::cout << "  FDR band statistic: chi2 = " << s["fdr"]["chi_square"] << " over "
                  << s["fdr"]["points"] << " bins, p = " << s["fdr"]["p_value"] << "\n";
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
    for (auto* column : {&s.time, &s.height, &s.velocity, &s.kinetic_energy})
        column->erase(column->begin(), column->begin() + static_cast<long>(first));
}

int run(const AnalyzeOptions& options) {
    if (!(options.skip_time >= 0.0)) throw gfdr::ConfigError("--skip-time must be ≥ 0");
    std::vector<RunDirectory> runs;
    for (const std::string& d : options.run_directories) runs.push_back(read_run_directory(d));
    RunSet set = group_runs(std::move(runs));
    for (RunDirectory& r : set.stationary) skip_transient(r, options.skip_time);
    const AnalysisOutput result = analyze_runs(set, options);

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
    app.add_option("--window", options.window, "spectral window: hann (default) or rectangular");
    app.add_option("--segments", options.segments, "segments per stationary run (default 1)");
    app.add_option(
        "--integration-fraction", options.integration_fraction,
        "fraction of the post-step record integrated for chi; the rest gives Z_inf (default 0.75)");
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
