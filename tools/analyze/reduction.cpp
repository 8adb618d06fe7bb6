#include "reduction.hpp"

#include "analysis/scaling.hpp"
#include "analysis/statistics.hpp"
#include "measure/fdr_measurement.hpp"
#include "reference_engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace gfdr::analyze {
namespace {

using analysis::RunSet;
using verify::Realization;

std::string number(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

void check_options(const AnalyzeOptions& o) {
    if (o.window != "hann")
        throw ConfigError("--window " + o.window +
                          ": the shared reduction (reduce_stationary) takes Hann segments only");
    if (o.segments < 1) throw ConfigError("--segments must be ≥ 1");
    if (o.groups == 1) throw ConfigError("--groups must be 0 (as many as the runs allow) or ≥ 2");
    if (!(o.integration_fraction > 0.0 && o.integration_fraction < 1.0))
        throw ConfigError("--integration-fraction must lie in (0, 1)");
    if (o.integration_time && !(*o.integration_time > 0.0))
        throw ConfigError("--integration-time must be > 0");
    if (!(o.omega_hat_max > 0.0)) throw ConfigError("--omega-hat-max must be > 0");
}

// Realization r of every kind in group r % G. Both signs: G <= stationary runs (the window's
// prediction is jackknifed over them) and G < the step runs of each sign (reduce_response
// replicates only then); by default the largest such G. Otherwise G <= stationary runs, by
// default one group per run.
std::size_t choose_groups(const analysis::RunRealizations& s, const AnalyzeOptions& o) {
    const std::size_t stationary = s.stationary.size();
    if (stationary == 0) return 0;
    const bool both = !s.plus.empty() && !s.minus.empty();
    const std::size_t steps = both ? std::min(s.plus.size(), s.minus.size()) - 1 : stationary;
    const std::size_t limit = std::min(stationary, steps);
    const std::size_t groups = o.groups == 0 ? limit : o.groups;
    if (groups < 2 || groups > limit)
        throw ConfigError(
            (o.groups == 0 ? std::string("the runs allow ") + std::to_string(limit) + " groups"
                           : "--groups " + std::to_string(o.groups)) +
            ": need 2 ≤ groups ≤ " + std::to_string(stationary) + " stationary runs" +
            (both ? " and groups < " + std::to_string(steps + 1) + " step runs of each sign" : ""));
    return groups;
}

// The segment length from the shortest stationary run, and every run cut to whole segments of
// it (a group's records are concatenated: a segment must not straddle two runs).
std::size_t cut_to_segments(std::vector<Realization>& runs, std::size_t segments) {
    std::size_t shortest = std::numeric_limits<std::size_t>::max();
    for (const Realization& r : runs) shortest = std::min(shortest, r.samples.size());
    const std::size_t segment = shortest / segments;
    if (segment < 16)
        throw ConfigError("stationary runs have " + std::to_string(shortest) +
                          " samples: too few for " + std::to_string(segments) +
                          " segments of at least 16");
    for (Realization& r : runs) r.samples.resize(segment * segments);
    return segment;
}

void set_kinetic(Reduction& out, const verify::MeanAndError& kinetic) {
    out.kinetic = kinetic;
    out.c = analysis::thermal_velocity(kinetic.mean);
    out.c_error = out.c * kinetic.error / (2.0 * kinetic.mean);
    out.time_scale = out.c / out.series.scene.gravity;
}

void reduce_stationary_side(Reduction& out, const AnalyzeOptions& o) {
    const Scene& scene = out.series.scene;
    out.segment = cut_to_segments(out.series.stationary, o.segments);
    out.stationary =
        verify::reduce_stationary(scene, out.series.stationary, out.segment, out.groups);
    set_kinetic(out, out.stationary->kinetic);
    // dK/mg (m = 1): a length like dZ, with the same segments and groups.
    analysis::SpectrumOptions options;
    options.sample_interval = scene.sample_interval;
    options.segment_length = out.segment;
    options.window = analysis::SpectralWindow::hann;
    out.spectrum_k = analysis::estimate_power_spectrum(
        verify::concatenate_groups(
            verify::sample_series(out.series.stationary, &SystemSample::K, 1.0 / scene.gravity),
            out.groups),
        options);
}

// Without stationary runs: K_bar from the samples before each run's step.
void kinetic_from_steps(Reduction& out, const RunSet& set) {
    std::vector<double> means;
    for (const analysis::RunDirectory* r : set.steps()) {
        const std::size_t k = analysis::step_index(*r);
        if (k < 2)
            throw ConfigError(r->path.string() +
                              ": no stationary runs given and fewer than 2 samples before the "
                              "gravity step: cannot measure K̄ (needed for c)");
        double sum = 0.0;
        for (std::size_t i = 0; i < k; ++i) sum += r->series.kinetic_energy[i];
        means.push_back(sum / static_cast<double>(k));
    }
    const analysis::MeanAndError m = analysis::mean_and_standard_error(means);
    set_kinetic(out, {m.mean, m.error});
}

// The protocol of the steps: dg, the records' length and the integration window.
StepReduction step_protocol(const RunSet& set, const Reduction& r, const AnalyzeOptions& o) {
    StepReduction s;
    s.both_signs = !set.plus.empty() && !set.minus.empty();
    s.scaling = o.step_scaling;
    s.delta_g = set.steps().front()->scene.gravity_step->delta;
    s.relative_step = r.series.relative_step;
    s.lambda = s.scaling && !s.both_signs ? 1.0 + s.delta_g / r.series.scene.gravity : 1.0;
    const auto& records = set.plus.empty() ? r.series.minus : r.series.plus;
    s.realizations = records.size();
    s.post_samples = std::numeric_limits<std::size_t>::max();
    for (const auto* runs : {&r.series.plus, &r.series.minus})
        for (const Realization& x : *runs)
            s.post_samples = std::min(s.post_samples, x.samples.size());
    const double dt = r.series.scene.sample_interval;
    // As reduce_response rounds the window to whole samples.
    s.integration_time = o.integration_time.value_or(0.0);
    s.integration_samples =
        o.integration_time ? static_cast<std::size_t>(std::lround(*o.integration_time / dt))
                           : static_cast<std::size_t>(std::floor(
                                 o.integration_fraction * static_cast<double>(s.post_samples)));
    if (!o.integration_time) s.integration_time = static_cast<double>(s.integration_samples) * dt;
    if (s.integration_samples < 2 || s.post_samples < s.integration_samples + 2)
        throw ConfigError("gravity-step runs have " + std::to_string(s.post_samples) +
                          " samples after the step: too few to split into an integration window "
                          "of " +
                          std::to_string(s.integration_samples) + " and a tail of ≥ 2");
    return s;
}

// The grid without stationary runs: half the response's resolution up to omega_hat_max.
analysis::FrequencyGrid step_grid(const StepReduction& s, double omega_max) {
    analysis::FrequencyGrid grid;
    grid.spacing = std::numbers::pi / (s.lambda * s.integration_time);
    grid.first_index = 1;
    grid.count = static_cast<std::size_t>(std::floor(omega_max / grid.spacing));
    return grid;
}

void require_bins(const analysis::FrequencyGrid& grid, const AnalyzeOptions& o, double omega_max) {
    if (grid.count == 0)
        throw ConfigError("no frequency bins below omega_hat_max = " + number(o.omega_hat_max) +
                          " (omega = " + number(omega_max) +
                          "): raise --omega-hat-max or the record length");
}

void reduce_both_signs(Reduction& out, StepReduction& s, const AnalyzeOptions& o) {
    if (!out.stationary)
        throw ConfigError("step runs of both signs need stationary runs: the shared reduction "
                          "takes Z̄ (control variates) and c from them");
    if (!o.step_scaling)
        throw ConfigError("--no-step-scaling: the shared +-dg reduction applies the scaling "
                          "relation; give step runs of one sign for chi(w; g, g+dg)");
    const double ts = out.time_scale;
    require_bins(verify::response_grid(out.stationary->spectrum, ts, o.omega_hat_max), o,
                 o.omega_hat_max / ts);
    verify::FdrReductionOptions f;
    f.segment_samples = out.segment;
    f.groups = out.groups;
    f.relative_step = s.relative_step;
    f.integration_time = s.integration_time;
    f.band_low_hat = o.band_low ? *o.band_low * ts : 0.0;
    f.band_high_hat = o.band_high ? *o.band_high * ts : o.omega_hat_max;
    f.grid_high_hat = o.omega_hat_max;
    const auto& series = out.series;
    verify::FdrReduction r =
        verify::reduce_fdr(series.scene, series.stationary, series.plus, series.minus, f);
    s.estimator = "reduce_fdr: the scaling relation on each sign with control variates, the "
                  "+-dg average with its remainder bound, delete-one-group jackknife";
    s.grid = r.grid;
    s.response = r.response.response;
    s.plus = r.response.plus;
    s.minus = r.response.minus;
    s.relaxation = r.response.relaxation_plus;
    s.relaxation_minus = r.response.relaxation_minus;
    const ResponseReplicates replicates =
        response_replicates(series.scene, s.relative_step, series.plus, series.minus,
                            s.integration_time, r.grid, r.stationary.height_groups, out.groups);
    s.fit_real = replicates.real;
    s.fit_imag = replicates.imag;
    s.covariance_factor = std::pow(static_cast<double>(out.groups) - 1.0, 2);
    FdrSide fdr;
    fdr.omega_low = f.band_low_hat / r.time_scale;
    fdr.omega_high = f.band_high_hat / r.time_scale;
    fdr.stride = verify::fdr_band_stride(r.grid, r.stationary.spectrum, s.integration_time);
    fdr.temperature = std::move(r.temperature);
    fdr.predictions = std::move(r.predictions);
    analysis::fdr_band_statistic(fdr.temperature.fdr, fdr.omega_low, fdr.omega_high, fdr.stride,
                                 &fdr.in_band);
    out.stationary = std::move(r.stationary);
    out.fdr = std::move(fdr);
}

void reduce_one_sign(Reduction& out, StepReduction& s, const AnalyzeOptions& o) {
    const Scene& scene = out.series.scene;
    const double omega_max = o.omega_hat_max / out.time_scale;
    s.grid = out.stationary
                 ? verify::response_grid(out.stationary->spectrum, out.time_scale, o.omega_hat_max)
                 : step_grid(s, omega_max);
    require_bins(s.grid, o, omega_max);
    auto heights = verify::sample_series(
        out.series.plus.empty() ? out.series.minus : out.series.plus, &SystemSample::Z);
    for (auto& z : heights) z.resize(s.post_samples);
    analysis::StepResponseOptions step{scene.sample_interval, static_cast<double>(scene.particles),
                                       s.delta_g, s.integration_samples, true};
    s.response = s.scaling
                     ? analysis::linear_response_by_scaling(heights, s.grid, step, scene.gravity)
                     : analysis::step_response_spectrum(heights, s.grid, step);
    s.relaxation = analysis::mean_relaxation(heights, step);
    s.estimator = std::string(s.scaling ? "the scaling relation" : "chi(w; g, g+dg)") +
                  " on each run of one sign, errors from the spread over runs (no control "
                  "variates, groups or window-matched FDR: those need both signs)";
    s.fit_real = s.response.per_realization_real;
    s.fit_imag = s.response.per_realization_imag;
    out.warnings.push_back("step runs of one sign only: chi from " + s.estimator);
    if (!out.stationary) return;
    verify::ResponseMeasurement m;
    m.response = s.response;
    m.response_error_dof = static_cast<double>(s.response.realizations) - 1.0;
    FdrSide fdr;
    fdr.omega_low = o.band_low.value_or(0.0);
    fdr.omega_high = o.band_high.value_or(omega_max);
    fdr.stride = verify::fdr_band_stride(s.grid, out.stationary->spectrum, s.integration_time);
    fdr.temperature = verify::fdr_temperature(*out.stationary, m, s.grid, std::nullopt,
                                              fdr.omega_low, fdr.omega_high, fdr.stride);
    analysis::fdr_band_statistic(fdr.temperature.fdr, fdr.omega_low, fdr.omega_high, fdr.stride,
                                 &fdr.in_band);
    out.fdr = std::move(fdr);
}

// Where the response estimate is outside what it is accurate for.
void step_warnings(Reduction& out, const StepReduction& s) {
    const double stretch = s.both_signs ? 1.0 + s.relative_step : s.lambda;
    const double theta_max =
        s.grid.omega(s.grid.count - 1) * stretch * out.series.scene.sample_interval;
    if (theta_max > 1.0)
        out.warnings.push_back(
            "response evaluated up to omega*dt = " + number(theta_max) +
            " > 1, where the interpolation remainder O((omega dt)^4) is no longer small");
    // Has the mean relaxed by the end of the integration window? (truncation bias ∝ |u|)
    for (const auto* relaxation :
         {&s.relaxation, s.relaxation_minus ? &*s.relaxation_minus : nullptr}) {
        if (!relaxation) continue;
        const std::size_t end = s.integration_samples - 1;
        const double u = relaxation->mean[end], error = relaxation->standard_error[end];
        if (std::abs(u) > 3.0 * error && std::abs(u) > 0.01 * std::abs(relaxation->mean[0]))
            out.warnings.push_back("mean response has not relaxed by the end of the integration "
                                   "window (|u| = " +
                                   number(std::abs(u)) + " > 3 sigma): chi is truncated");
    }
}

} // namespace

ResponseReplicates response_replicates(const Scene& scene, double relative_step,
                                       const std::vector<Realization>& plus,
                                       const std::vector<Realization>& minus,
                                       double integration_time, const analysis::FrequencyGrid& grid,
                                       const std::vector<double>& stationary_heights,
                                       std::size_t groups) {
    const auto outside = [&](const std::vector<Realization>& runs, std::size_t g) {
        std::vector<Realization> kept;
        for (std::size_t r = 0; r < runs.size(); ++r)
            if (r % groups != g) kept.push_back(runs[r]);
        return kept;
    };
    ResponseReplicates out;
    for (std::size_t g = 0; g < groups; ++g) {
        std::vector<double> heights = stationary_heights;
        heights.erase(heights.begin() + static_cast<std::ptrdiff_t>(g));
        const verify::ResponseMeasurement m =
            verify::reduce_response(scene, relative_step, outside(plus, g), outside(minus, g),
                                    integration_time, grid, heights);
        out.real.push_back(m.response.real_part);
        out.imag.push_back(m.response.imag_part);
    }
    return out;
}

Reduction reduce_runs(const RunSet& set, const AnalyzeOptions& o) {
    check_options(o);
    Reduction out;
    out.series = analysis::to_realizations(set);
    out.groups = choose_groups(out.series, o);
    if (!set.stationary.empty())
        reduce_stationary_side(out, o);
    else
        kinetic_from_steps(out, set);
    const double omega_max = o.omega_hat_max / out.time_scale;
    out.band_high = o.band_high.value_or(omega_max);
    if (out.stationary) {
        const auto& spectrum = out.stationary->spectrum;
        out.band_low = o.band_low.value_or(spectrum.angular_frequency[spectrum.first_reliable_bin]);
    }
    if (!set.has_steps()) return out;
    StepReduction step = step_protocol(set, out, o);
    if (step.both_signs)
        reduce_both_signs(out, step, o);
    else
        reduce_one_sign(out, step, o);
    if (!out.stationary) out.band_low = o.band_low.value_or(step.grid.spacing);
    step_warnings(out, step);
    out.step = std::move(step);
    return out;
}

} // namespace gfdr::analyze
