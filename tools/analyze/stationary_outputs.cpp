#include "analysis/langevin_closed_form.hpp"
#include "analysis/velocity_distribution.hpp"
#include "outputs.hpp"
#include "reference_engine/errors.hpp"
#include "run_io/tsv_table.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <tuple>
#include <utility>

namespace gfdr::analyze {
namespace {

using analysis::RunDirectory;
using analysis::TableColumn;
using nlohmann::json;

// Mean profile over runs with its error. Runs share the bin grid but each stops at its own
// highest occupied bin: beyond it, densities and counts are zero, while per-bin averages
// (kinetic energy, <m v²>) are undefined and are averaged over the runs that have the bin.
void check_profile_bins(const std::vector<const RunDirectory*>& runs, const RunDirectory& longest) {
    const analysis::TsvTable& grid = longest.profile;
    for (const RunDirectory* r : runs) {
        if (r->profile.header != grid.header)
            throw ConfigError(r->path.string() + "/profile.tsv: columns differ from " +
                              longest.path.string() + "/profile.tsv");
        const auto& z = r->profile.column("z");
        for (std::size_t i = 0; i < z.size(); ++i)
            if (std::abs(z[i] - grid.column("z")[i]) > 1e-9 * (1.0 + std::abs(z[i])))
                throw ConfigError(r->path.string() + "/profile.tsv: bin centre " +
                                  std::to_string(z[i]) + " differs from " + longest.path.string() +
                                  "/profile.tsv");
    }
}

std::string profile_unit(const std::string& name) {
    if (name == "z") return "[sigma]";
    if (name == "number_density") return "[1/sigma^2]";
    if (name == "area_fraction" || name == "count") return "[1]";
    if (name == "kinetic_energy" || name == "m_vx2" || name == "m_vz2") return "[k_B*T0]";
    return "";
}

// Column c of bin i over the runs that reach the bin, as (mean, standard error); a run that
// ends below the bin counts as 0 in the columns that vanish there.
std::pair<double, double> bin_mean_and_error(const std::vector<const RunDirectory*>& runs,
                                             std::size_t c, std::size_t i,
                                             bool zero_beyond_last_bin) {
    std::vector<double> values;
    for (const RunDirectory* r : runs) {
        if (i < r->profile.rows()) {
            if (std::isfinite(r->profile.columns[c][i])) values.push_back(r->profile.columns[c][i]);
        } else if (zero_beyond_last_bin) {
            values.push_back(0.0);
        }
    }
    if (values.size() >= 2) {
        const analysis::MeanAndError m = analysis::mean_and_standard_error(values);
        return {m.mean, m.error};
    }
    return {values.size() == 1 ? values.front() : kNaN, kNaN};
}

std::string profile_table(const std::vector<const RunDirectory*>& runs, const std::string& source) {
    const RunDirectory* longest = runs.front();
    for (const RunDirectory* r : runs)
        if (r->profile.rows() > longest->profile.rows()) longest = r;
    check_profile_bins(runs, *longest);
    const analysis::TsvTable& grid = longest->profile;
    const std::size_t rows = grid.rows();
    std::vector<TableColumn> columns{{"z[sigma]", grid.column("z")}};
    std::vector<double> runs_with_bin(rows, 0.0);
    for (std::size_t i = 0; i < rows; ++i)
        for (const RunDirectory* r : runs)
            if (i < r->profile.rows()) runs_with_bin[i] += 1.0;
    for (std::size_t c = 0; c < grid.header.size(); ++c) {
        const std::string& name = grid.header[c];
        if (name == "z") continue;
        const bool zero_beyond_last_bin =
            name == "number_density" || name == "area_fraction" || name == "count";
        std::vector<double> mean(rows), error(rows);
        for (std::size_t i = 0; i < rows; ++i)
            std::tie(mean[i], error[i]) = bin_mean_and_error(runs, c, i, zero_beyond_last_bin);
        columns.push_back({name + profile_unit(name), std::move(mean)});
        columns.push_back({name + "_err" + profile_unit(name), std::move(error)});
    }
    columns.push_back({"runs_with_bin[1]", std::move(runs_with_bin)});
    const std::vector<std::string> comments{
        "time-averaged profiles, mean over " + std::to_string(runs.size()) + " " + source +
            " runs; *_err = standard error over runs (nan where fewer than 2 runs reach the bin)",
        "beyond a run's last bin its number_density, area_fraction and count count as 0; per-bin "
        "averages are taken over the runs_with_bin runs that reach the bin"};
    return analysis::format_tsv_table(comments, columns);
}

// The fit of Ŝ on every independent reliable bin in the band (used[k] = 1 for its bins).
std::optional<analysis::LangevinFit> fit_spectrum(AnalysisOutput& out, const Reduction& r,
                                                  std::vector<double>& used) {
    const analysis::SpectrumEstimate& spectrum = r.stationary->spectrum;
    const analysis::ScaleFactors scales = scale_factors(r);
    const verify::MeanAndError& teff = r.stationary->temperature;
    std::vector<double> w, s, se;
    used.assign(spectrum.power.size(), 0.0);
    for (std::size_t k = spectrum.first_reliable_bin; k < spectrum.power.size();
         k += analysis::independent_bin_stride(spectrum.window)) {
        const double omega = spectrum.angular_frequency[k];
        if (omega < r.band_low || omega > r.band_high) continue;
        w.push_back(analysis::scaled_frequency(omega, scales));
        s.push_back(analysis::scaled_power(spectrum.power[k], scales));
        se.push_back(analysis::scaled_power(spectrum.standard_error[k], scales));
        used[k] = 1.0;
    }
    try {
        const analysis::LangevinFit fit = analysis::fit_scaled_spectrum(w, s, se);
        // Ŝ ∝ 1/K̄_COMz and ∝ c^{-3} at ω̂ ∝ c: refit with each moved by its error.
        const auto refit = [&](double k_factor, double c_factor) {
            std::vector<double> w2 = w, s2 = s, se2 = se;
            for (double& x : w2) x *= c_factor;
            const double f = 1.0 / (k_factor * c_factor * c_factor * c_factor);
            for (double& x : s2) x *= f;
            for (double& x : se2) x *= f;
            return analysis::fit_scaled_spectrum(w2, s2, se2);
        };
        const analysis::LangevinFit by_k = refit(1.0 + teff.error / teff.mean, 1.0);
        const analysis::LangevinFit by_c = refit(1.0, 1.0 + r.c_error / r.c);
        const NormalisationShift shift{
            std::hypot(by_k.mu_hat - fit.mu_hat, by_c.mu_hat - fit.mu_hat),
            std::hypot(by_k.omega_hat - fit.omega_hat, by_c.omega_hat - fit.omega_hat)};
        out.summary["fit_spectrum"] = to_json(
            fit, "weighted least squares on independent bins, model-proportional errors", shift);
        return fit;
    } catch (const std::invalid_argument& e) {
        out.warnings.push_back(std::string("spectrum fit skipped: ") + e.what());
        out.summary["fit_spectrum"] = nullptr;
        return std::nullopt;
    }
}

// Window smoothing biases μ̂ when segments span few correlation times τ_c (Hann: +2.2% at
// T = 12.8 τ_c, +0.5% at 25.6 τ_c, +0.14% at 51 τ_c for the paper's μ̂, Ω̂).
void check_segment_length(AnalysisOutput& out, const Reduction& r,
                          const analysis::LangevinFit& fit) {
    const double mu = fit.mu_hat / r.time_scale, omega0 = fit.omega_hat / r.time_scale;
    const double correlation_time =
        mu > 2.0 * omega0 ? 1.0 / (0.5 * mu - std::sqrt(0.25 * mu * mu - omega0 * omega0))
                          : 2.0 / mu;
    const double segment_time = static_cast<double>(r.segment) * r.series.scene.sample_interval;
    out.summary["spectrum"]["segment_over_correlation_time"] = segment_time / correlation_time;
    if (segment_time < 25.0 * correlation_time)
        out.warnings.push_back(
            "spectrum segments span only " + format(segment_time / correlation_time) +
            " correlation times: the window's smoothing biases mu_hat by ~+" +
            format(2.2 * std::pow(12.8 * correlation_time / segment_time, 2), 2) +
            "%; use fewer --segments");
}

json spectrum_summary(const Reduction& r) {
    const analysis::SpectrumEstimate& spectrum = r.stationary->spectrum;
    const double dt = r.series.scene.sample_interval;
    return {{"window", analysis::to_string(spectrum.window)},
            {"segment_length", r.segment},
            {"segments_per_realization", spectrum.segments_per_realization},
            {"realizations", spectrum.realizations},
            {"runs", r.series.stationary.size()},
            {"groups", r.groups},
            {"sample_interval", dt},
            {"frequency_resolution", spectrum.frequency_resolution()},
            {"nyquist_frequency", std::numbers::pi / dt},
            {"parseval",
             {{"integral_S_domega_over_2pi",
               analysis::integrate_two_sided(spectrum.power, r.segment, dt)},
              {"mean_windowed_variance", spectrum.mean_windowed_variance}}}};
}

std::string spectrum_table(const Reduction& r, const std::optional<analysis::LangevinFit>& fit,
                           const std::vector<double>& used) {
    const analysis::SpectrumEstimate& spectrum = r.stationary->spectrum;
    const analysis::ScaleFactors scales = scale_factors(r);
    std::vector<TableColumn> cols{{"omega[1/tau]", {}},       {"S[sigma^2*tau]", {}},
                                  {"S_err[sigma^2*tau]", {}}, {"omega_hat[1]", {}},
                                  {"S_hat[1]", {}},           {"S_hat_err[1]", {}},
                                  {"S_hat_fit[1]", {}},       {"S_hat_closed_form_paper[1]", {}},
                                  {"reliable[1]", {}},        {"used_in_fit[1]", used}};
    for (std::size_t k = 0; k < spectrum.power.size(); ++k) {
        const double wh = analysis::scaled_frequency(spectrum.angular_frequency[k], scales);
        cols[0].values.push_back(spectrum.angular_frequency[k]);
        cols[1].values.push_back(spectrum.power[k]);
        cols[2].values.push_back(spectrum.standard_error[k]);
        cols[3].values.push_back(wh);
        cols[4].values.push_back(analysis::scaled_power(spectrum.power[k], scales));
        cols[5].values.push_back(analysis::scaled_power(spectrum.standard_error[k], scales));
        cols[6].values.push_back(
            fit ? analysis::scaled_power_spectrum(fit->mu_hat, fit->omega_hat, wh) : kNaN);
        cols[7].values.push_back(analysis::scaled_power_spectrum(0.5, 1.7, wh));
        cols[8].values.push_back(k >= spectrum.first_reliable_bin ? 1.0 : 0.0);
    }
    const std::vector<std::string> comments{
        "two-sided power spectrum of dZ = Z - Zbar, S(w) = int dt e^{-iwt} <dZ(0) dZ(t)>, "
        "reduce_stationary: " +
            std::to_string(r.series.stationary.size()) + " runs in " +
            std::to_string(spectrum.realizations) +
            " groups (run r in group r % groups, a "
            "group's runs concatenated), " +
            std::to_string(spectrum.segments_per_realization) + " Hann segments of " +
            std::to_string(r.segment) + " samples per group",
        "*_err = standard error from the spread over groups; bins with reliable = 0 are changed "
        "by removing each segment's mean",
        "omega_hat = w c/g, S_hat = S / [4 (c/g)^3 K_COMz/M]; S_hat_fit: Eq. (scps) at the fitted "
        "mu_hat, Omega_hat; S_hat_closed_form_paper: Eq. (scps) at the paper's mu_hat = 0.50, "
        "Omega_hat = 1.7"};
    return analysis::format_tsv_table(comments, cols);
}

std::string spectrum_k_table(const analysis::SpectrumEstimate& s) {
    std::vector<TableColumn> cols{{"omega[1/tau]", s.angular_frequency},
                                  {"S_K[sigma^2*tau]", s.power},
                                  {"S_K_err[sigma^2*tau]", s.standard_error},
                                  {"reliable[1]", {}}};
    for (std::size_t k = 0; k < s.power.size(); ++k)
        cols[3].values.push_back(k >= s.first_reliable_bin ? 1.0 : 0.0);
    const std::vector<std::string> comments{
        "two-sided power spectrum of dK(t)/(m g), K = kinetic energy per disk (the paper's Fig. "
        "7), same segments, groups and window as spectrum.tsv"};
    return analysis::format_tsv_table(comments, cols);
}

void add_velocity_distribution(AnalysisOutput& out, const Reduction& r) {
    const analysis::VelocityDistribution p = analysis::scaled_velocity_distribution(
        verify::sample_series(r.series.stationary, &SystemSample::Vz));
    std::vector<TableColumn> cols{{"C_low[1]", p.bin_low},
                                  {"C_high[1]", p.bin_high},
                                  {"P[1]", p.density},
                                  {"P_err[1]", p.density_error},
                                  {"P_gaussian[1]", p.gaussian_density},
                                  {"z[1]", p.z_score},
                                  {"used_in_test[1]", {}}};
    for (int u : p.used_in_test) cols[6].values.push_back(u);
    const std::vector<std::string> comments{
        "scaled centre-of-mass velocity distribution P(C), C = V_z/(2 K_COMz,r/M)^{1/2} per "
        "realization; P_gaussian = bin average of the unit Gaussian; errors from the spread over "
        "realizations"};
    out.files.emplace_back("velocity_distribution.tsv", analysis::format_tsv_table(comments, cols));
    out.summary["velocity_distribution"] = {{"velocity_scale", p.velocity_scale},
                                            {"fraction_outside_table", p.fraction_outside},
                                            {"gaussian_test", to_json(p.gaussian_test)}};
}

} // namespace

void add_stationary_outputs(AnalysisOutput& out, const analysis::RunSet& set, const Reduction& r) {
    if (!r.stationary) {
        out.files.emplace_back("profile.tsv", profile_table(set.steps(), "gravity-step"));
        out.warnings.emplace_back("no stationary runs: no spectrum, T_eff, P(C) or FDR");
        return;
    }
    const verify::StationaryMeasurement& m = *r.stationary;
    out.summary["effective_temperature"] = value_and_error(m.temperature.mean, m.temperature.error);
    out.summary["com_kinetic_energy_z"] =
        value_and_error(0.5 * m.temperature.mean, 0.5 * m.temperature.error);
    out.summary["mean_height"] = value_and_error(m.height.mean, m.height.error);
    out.summary["effective_over_granular_temperature"] = m.temperature.mean / r.kinetic.mean;
    out.summary["spectrum"] = spectrum_summary(r);
    std::vector<double> used;
    const auto fit = fit_spectrum(out, r, used);
    if (fit) check_segment_length(out, r, *fit);
    out.files.emplace_back("spectrum.tsv", spectrum_table(r, fit, used));
    out.files.emplace_back("spectrum_K.tsv", spectrum_k_table(*r.spectrum_k));
    add_velocity_distribution(out, r);
    std::vector<const RunDirectory*> runs;
    for (const RunDirectory& run : set.stationary) runs.push_back(&run);
    out.files.emplace_back("profile.tsv", profile_table(runs, "stationary"));
}

} // namespace gfdr::analyze
