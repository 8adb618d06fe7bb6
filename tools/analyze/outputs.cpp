#include "outputs.hpp"

#include <cmath>
#include <cstdio>

namespace gfdr::analyze {
namespace {

using analysis::RunSet;
using nlohmann::json;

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
        const analysis::MeanAndError m = analysis::mean_and_standard_error(v);
        return value_and_error(m.mean, m.error);
    };
    return {{"source", "this_run of each stationary run, per unit time"},
            {"bottom_wall_collision_rate", both(collisions)},
            {"injected_power", both(injected)},
            {"dissipated_power", both(dissipated)}};
}

json options_json(const Reduction& r, const AnalyzeOptions& o) {
    return {{"window", o.window},
            {"segments", o.segments},
            {"groups", r.groups},
            {"groups_option", o.groups},
            {"integration_fraction", o.integration_fraction},
            {"integration_time", o.integration_time ? json(*o.integration_time) : json(nullptr)},
            {"omega_hat_max", o.omega_hat_max},
            {"skip_time", o.skip_time},
            {"units", "m = sigma = k_B T0 = 1; time in tau = sigma (m/k_B T0)^{1/2}; M = N"}};
}

} // namespace

std::string format(double value, int significant_digits) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
    return buffer;
}

json value_and_error(double value, double error) {
    return {{"value", value}, {"error", error}};
}

json to_json(const analysis::ChiSquareSummary& c) {
    return {{"chi_square", c.chi_square},
            {"points", c.points},
            {"fitted_parameters", c.fitted_parameters},
            {"matched_dof", c.effective_dof},
            {"matched_scale", c.scale},
            {"p_value", c.p_value},
            {"reduced_chi_square", c.reduced()}};
}

json to_json(const analysis::LangevinFit& f, const std::string& method,
             const NormalisationShift& shift) {
    const auto part = [](double value, double statistical, double normalisation) {
        return json{{"value", value},
                    {"error", std::hypot(statistical, normalisation)},
                    {"statistical_error", statistical},
                    {"normalisation_error", normalisation}};
    };
    return {{"mu_hat", part(f.mu_hat, f.mu_hat_error, shift.mu_hat)},
            {"Omega_hat", part(f.omega_hat, f.omega_hat_error, shift.omega_hat)},
            {"correlation", f.correlation},
            {"chi_square", f.chi_square},
            {"points", f.points},
            {"dof", f.dof},
            {"reduced_chi_square", f.reduced_chi_square},
            {"p_value", f.p_value},
            {"converged", f.converged},
            {"method", method}};
}

analysis::ScaleFactors scale_factors(const Reduction& r) {
    const double com = r.stationary ? 0.5 * r.stationary->temperature.mean : kNaN;
    return {r.c, r.series.scene.gravity, com, static_cast<double>(r.series.scene.particles)};
}

void add_overview(AnalysisOutput& out, const RunSet& set, const Reduction& r) {
    json& summary = out.summary;
    const Scene& scene = r.series.scene;
    summary["scene"] = analysis::physical_scene(set.any().scene.json);
    json inputs = {{"stationary_runs", json::array()}, {"step_runs", json::array()}};
    for (const auto& run : set.stationary) inputs["stationary_runs"].push_back(run.path.string());
    for (const auto* run : set.steps()) inputs["step_runs"].push_back(run->path.string());
    summary["inputs"] = inputs;
    const analysis::DimensionlessNumbers numbers = analysis::dimensionless_numbers(
        scene.particles, scene.width, scene.restitution, scene.gravity, r.kinetic.mean);
    summary["kinetic_energy_mean"] = value_and_error(r.kinetic.mean, r.kinetic.error);
    summary["kinetic_energy_source"] = set.stationary.empty()
                                           ? "pre-step samples of step runs, over runs"
                                           : "stationary runs, over groups";
    summary["wall"] = wall_rates(set);
    summary["dimensionless"] = {{"N_z", numbers.monolayers},
                                {"Lambda", numbers.lambda},
                                {"X", numbers.inelasticity_number},
                                {"c", value_and_error(r.c, r.c_error)},
                                {"l", numbers.length_scale},
                                {"c_over_g", r.time_scale},
                                {"tau_therm_estimate", numbers.thermal_time_estimate},
                                {"tau_diss_estimate", numbers.dissipation_time_estimate}};
}

AnalysisOutput analyze_runs(const RunSet& set, const AnalyzeOptions& options) {
    const Reduction r = reduce_runs(set, options);
    AnalysisOutput out;
    out.warnings = r.warnings;
    add_overview(out, set, r);
    add_stationary_outputs(out, set, r);
    out.summary["band"] = {r.band_low, r.band_high};
    add_response_outputs(out, r);
    add_fdr_outputs(out, r);
    if (!set.has_steps()) out.warnings.emplace_back("no gravity-step runs: no response, no FDR");
    out.summary["warnings"] = out.warnings;
    out.summary["analyze"] = options_json(r, options);
    out.files.emplace_back("summary.json", out.summary.dump(2) + "\n");
    return out;
}

} // namespace gfdr::analyze
