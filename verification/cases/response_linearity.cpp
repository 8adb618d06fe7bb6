// stability (b): where the linear-response estimate from a finite gravity step breaks. At r = 1
// the linear response is known exactly through the equilibrium FDR, chi(t) = -C'(t)/(k_B T0),
// so each step size dg/g = 0.01, 0.1, 0.3 is judged by kappa = chi''(step) / chi''(FDR) over
// omega_hat <= 6 (kappa = 1: linear). The FDR's chi'' is taken through the step estimator's own
// window (windowed_fdr.hpp), so kappa = 1 holds exactly for a linear response whatever the
// window smooths. The +dg and -dg estimates are kept apart: their half-difference is the
// first-order nonlinearity, their mean cancels it (the paper uses one sign with the scaling
// relation).
//
// Errors come from independent groups: realization r of every kind is in group r % G and
// branches from the group's own state on one trajectory, the states further apart than the
// column's memory. Realizations from one state share its slow fluctuations (the height's
// autocorrelation is still ~0.05 after the 10 c/g each realization decorrelates), which no
// spread within one state sees; across groups they are part of the spread.
#include "analysis/statistics.hpp"
#include "measure/column_scenes.hpp"
#include "measure/fdr_reduction.hpp"
#include "verification/cases.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gfdr::verify {
namespace {

constexpr std::size_t groups = 48;

// A fitted kappa, its delete-one-group replicates and their jackknife error.
struct Fit {
    double value = 0.0, error = 0.0;
    std::vector<double> replicates;
    double prediction_bias = 0.0; // relative, from the prediction's noise (see fit_kappa)
};

Fit with_jackknife(double value, std::vector<double> replicates) {
    Fit fit{value, std::sqrt(analysis::jackknife_variance(replicates)), std::move(replicates)};
    return fit;
}

// Least squares of measured = kappa prediction over every bin of the band. The prediction (from
// stationary records) is the regressor because it is the less noisy side: regressing it on the
// measured chi'' instead biases kappa up by ~ (bins) (relative error of kappa)^2, several %
// here. What the prediction's own noise leaves, sum w sigma_p^2 / sum w p^2 low, is reported.
// The weights 1/(sigma_m^2 + sigma_p^2) are fixed from the whole sample and shared by the
// replicates; the jackknife then carries every correlation: between bins (bins three apart
// are anticorrelated by ~0.2 through the response window), between the two signs (one
// prediction for both) and between the stationary and step records of a group.
Fit fit_kappa(const std::vector<double>& measured, const std::vector<double>& measured_error,
              const std::vector<std::vector<double>>& measured_replicates,
              const WindowedPrediction& prediction) {
    std::vector<double> weight(measured.size());
    double noise = 0.0, signal = 0.0;
    for (std::size_t j = 0; j < measured.size(); ++j) {
        weight[j] = 1.0 / (measured_error[j] * measured_error[j] +
                           prediction.error[j] * prediction.error[j]);
        noise += weight[j] * prediction.error[j] * prediction.error[j];
        signal += weight[j] * prediction.value[j] * prediction.value[j];
    }
    auto kappa = [&](const std::vector<double>& m, const std::vector<double>& p) {
        double numerator = 0.0, denominator = 0.0;
        for (std::size_t j = 0; j < m.size(); ++j) {
            numerator += weight[j] * m[j] * p[j];
            denominator += weight[j] * p[j] * p[j];
        }
        return numerator / denominator;
    };
    std::vector<double> replicates;
    for (std::size_t g = 0; g < measured_replicates.size(); ++g)
        replicates.push_back(kappa(measured_replicates[g], prediction.replicates[g]));
    Fit fit = with_jackknife(kappa(measured, prediction.value), std::move(replicates));
    fit.prediction_bias = -noise / signal;
    return fit;
}

// (kappa(+dg) - kappa(-dg)) / 2, replicate by replicate.
Fit half_difference(const Fit& plus, const Fit& minus) {
    std::vector<double> replicates;
    for (std::size_t g = 0; g < plus.replicates.size(); ++g)
        replicates.push_back(0.5 * (plus.replicates[g] - minus.replicates[g]));
    return with_jackknife(0.5 * (plus.value - minus.value), std::move(replicates));
}

struct StepFits {
    Fit plus, minus, mean, half;
    double events = 0.0;
};

// The +dg and -dg step ensembles of one size, reduced against the FDR through their windows.
StepFits step_fits(const Scene& scene, const std::vector<EngineState>& starts, double step,
                   int realizations, const StationaryMeasurement& stationary,
                   const std::vector<std::vector<double>>& stationary_heights,
                   const analysis::FrequencyGrid& grid, const CaseOptions& options) {
    const double c_over_g = std::sqrt(2.0) / scene.gravity;
    const double window = 12.0 * c_over_g, decorrelation = 10.0 * c_over_g;
    std::vector<Realization> runs[2];
    for (const double sign : {+1.0, -1.0}) {
        const EnsemblePlan plan{stepped_scene(scene, step, sign),
                                realizations,
                                decorrelation,
                                window + 8.0 * c_over_g,
                                false,
                                0,
                                0.25,
                                options.threads};
        const std::string label =
            "dg/g = " + std::to_string(step) + (sign > 0 ? " +dg steps" : " -dg steps");
        runs[sign > 0 ? 0 : 1] = run_ensemble(
            plan, starts, [&](int d, int t) { report_progress(options, label, d, t); });
    }
    const ResponseMeasurement m = reduce_response(scene, step, runs[0], runs[1], window, grid,
                                                  stationary.height_groups, groups);
    // The FDR at the known T0 = 1 (not each group's measured T_eff, which only adds noise).
    StationaryMeasurement at_t0 = stationary;
    at_t0.effective_temperature.assign(groups, 1.0);
    const double record =
        static_cast<double>(runs[0].front().samples.size()) * scene.sample_interval;
    const auto predicted = windowed_predictions(stationary_heights, at_t0, scene.sample_interval,
                                                step, window, record, grid);
    if (!predicted) throw std::logic_error("response_linearity: stationary records too short");
    StepFits fits;
    fits.plus =
        fit_kappa(m.plus.imag_part, m.plus.imag_error, m.plus_imag_replicates, predicted->plus);
    fits.minus =
        fit_kappa(m.minus.imag_part, m.minus.imag_error, m.minus_imag_replicates, predicted->minus);
    fits.mean = fit_kappa(m.response.imag_part, m.response.imag_error, m.imag_replicates,
                          predicted->average);
    fits.half = half_difference(fits.plus, fits.minus);
    fits.events = m.events;
    return fits;
}

} // namespace

void response_linearity(const CaseOptions& options, CaseResult& result) {
    const bool full = options.scale == Scale::full;
    const Scene scene =
        column_scene("stability: response linearity", 200, 100.0, 0.05, 1.0, options.seed + 5);
    const double c_over_g = std::sqrt(2.0) / scene.gravity;
    // States 20 c/g apart: the height's and K's autocorrelations there are below 0.02.
    const auto starts =
        branch_states(scene, 40.0 * c_over_g, static_cast<int>(groups), 20.0 * c_over_g);
    const std::size_t segment = 1024;
    const EnsemblePlan plan{scene,
                            full ? 192 : 96,
                            10.0 * c_over_g,
                            scene.sample_interval * (segment * 4 - 1),
                            false,
                            0,
                            0.25,
                            options.threads};
    const auto records = run_ensemble(plan, starts, [&](int d, int t) {
        report_progress(options, "linearity stationary", d, t);
    });
    const StationaryMeasurement stationary = reduce_stationary(scene, records, segment, groups);
    result.events += stationary.events;
    // The spectrum's bins up to omega_hat = 6, where chi'' is resolved at these ensemble sizes.
    const analysis::FrequencyGrid grid = response_grid(stationary.spectrum, c_over_g, 6.0);
    const auto heights = sample_series(records, &SystemSample::Z);

    Table table{"response_linearity",
                {"dg_over_g", "kappa_plus", "kappa_plus_error", "kappa_minus", "kappa_minus_error",
                 "kappa_mean", "kappa_mean_error", "first_order_nonlinearity",
                 "first_order_nonlinearity_error"},
                {},
                "kappa = chi''(from the step, scaling relation) / chi''(FDR at T0 through the same "
                "window), fitted over omega_hat <= 6; errors: jackknife over 48 groups"};
    // dg/g = 0.01 needs ~1e4 realizations (the paper used 41000): full scale only.
    const std::vector<double> steps =
        full ? std::vector<double>{0.01, 0.1, 0.3} : std::vector<double>{0.1, 0.3};
    const double threshold =
        z_threshold(case_false_failure_rate / 4, 1, static_cast<int>(groups) - 1);
    for (const double step : steps) {
        const int realizations = full ? 1200 : (step == 0.1 ? 576 : 192);
        const StepFits f =
            step_fits(scene, starts, step, realizations, stationary, heights, grid, options);
        result.events += f.events;
        table.rows.push_back({step, f.plus.value, f.plus.error, f.minus.value, f.minus.error,
                              f.mean.value, f.mean.error, f.half.value, f.half.error});
        char note[320];
        std::snprintf(note, sizeof note,
                      "dg/g = %.2f (%d realizations per sign): kappa(+dg) = %.3f +- %.3f, "
                      "kappa(-dg) = %.3f +- %.3f, mean %.3f +- %.3f, first-order nonlinearity "
                      "(kappa+ - kappa-)/2 = %.3f +- %.3f; the fit's bias from the prediction's "
                      "noise %.4f",
                      step, realizations, f.plus.value, f.plus.error, f.minus.value, f.minus.error,
                      f.mean.value, f.mean.error, f.half.value, f.half.error,
                      f.mean.prediction_bias);
        result.notes.emplace_back(note);
        if (step == 0.1) {
            result.checks.push_back(
                {"response at dg/g = +-0.1, mean of both signs: kappa = 1", f.mean.value,
                 f.mean.error, 1.0, 0.0, threshold, false,
                 "chi'' from steps vs the FDR at T0 through the same window; statistical error "
                 "only (jackknife over 48 groups), no systematic allowance"});
            result.checks.push_back({"POWER the same kappa against 0.75", f.mean.value,
                                     f.mean.error, 0.75, 0.0, threshold, true,
                                     "a 25% wrong response must fail"});
        }
        if (step == 0.3)
            result.checks.push_back(
                {"POWER dg/g = 0.3: (kappa(+dg) - kappa(-dg))/2 = 0 (a linear response)",
                 f.half.value, f.half.error, 0.0, 0.0, threshold, true,
                 "one sign of a 30% step must be resolved as non-linear"});
    }
    result.tables.push_back(table);
}

} // namespace gfdr::verify
