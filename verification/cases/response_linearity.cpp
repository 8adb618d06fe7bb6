// stability (b): where the linear-response estimate from a finite gravity step breaks. At r = 1
// the linear response is known exactly through the equilibrium FDR, chi''(omega) =
// omega S(omega)/(2 k_B T0), so each step size dg/g = 0.01, 0.1, 0.3 is judged by the ratio
// kappa = chi''(step)/chi''(FDR) fitted over omega_hat <= 6 (kappa = 1: linear). The +dg and -dg
// estimates are kept apart: their half-difference is the first-order nonlinearity, their mean
// cancels it (the paper uses one sign with the scaling relation).
#include "column_scenes.hpp"
#include "fdr_measurement.hpp"

#include <cmath>

namespace gfdr::verify {
namespace {

struct Ratio {
    double value = 1.0, error = 0.0;
};

// Weighted least-squares ratio of `reference` to `measured` over every `stride`-th point.
Ratio fitted_ratio(const std::vector<double>& reference, const std::vector<double>& reference_error,
                   const std::vector<double>& measured, const std::vector<double>& measured_error,
                   std::size_t stride) {
    Ratio r;
    for (int iteration = 0; iteration < 30; ++iteration) {
        double numerator = 0, denominator = 0;
        for (std::size_t j = 0; j < reference.size(); j += stride) {
            const double w = 1.0 / (reference_error[j] * reference_error[j] +
                                    r.value * r.value * measured_error[j] * measured_error[j]);
            numerator += w * reference[j] * measured[j];
            denominator += w * measured[j] * measured[j];
        }
        r.value = numerator / denominator;
        r.error = 1.0 / std::sqrt(denominator);
    }
    // kappa as measured/reference: invert (first order in the error).
    return {1.0 / r.value, r.error / (r.value * r.value)};
}

} // namespace

void response_linearity(const CaseOptions& options, CaseResult& result) {
    const bool full = options.scale == Scale::full;
    Scene scene =
        column_scene("stability: response linearity", 200, 100.0, 0.05, 1.0, options.seed + 5);
    const double c_over_g = std::sqrt(2.0) / scene.gravity;
    const EngineState start = equilibrate(scene, 40.0 * c_over_g);
    const StationaryMeasurement stationary = measure_stationary(
        scene, start, full ? 192 : 48, 10.0 * c_over_g, 1024, 4, options, "linearity");
    result.events += stationary.events;
    const auto& spectrum = stationary.spectrum;
    analysis::FrequencyGrid grid{spectrum.frequency_resolution(), spectrum.first_reliable_bin, 0};
    const double omega_high = 6.0 / c_over_g; // where chi'' is resolved at these ensemble sizes
    while (grid.omega(grid.count) <= omega_high) ++grid.count;
    std::vector<double> reference(grid.count), reference_error(grid.count);
    for (std::size_t j = 0; j < grid.count; ++j) {
        const std::size_t k = grid.first_index + j;
        reference[j] = spectrum.angular_frequency[k] * spectrum.power[k] / 2.0; // T0 = 1
        reference_error[j] = spectrum.angular_frequency[k] * spectrum.standard_error[k] / 2.0;
    }
    const std::size_t stride = 3;
    Table table{
        "response_linearity",
        {"dg_over_g", "kappa_plus", "kappa_plus_error", "kappa_minus", "kappa_minus_error",
         "kappa_mean", "kappa_mean_error", "first_order_nonlinearity"},
        {},
        "kappa = chi''(from the step, scaling relation) / chi''(FDR), fitted over omega_hat <= 6"};
    // dg/g = 0.01 needs ~1e4 realizations (the paper used 41000): full scale only.
    const std::vector<double> steps =
        full ? std::vector<double>{0.01, 0.1, 0.3} : std::vector<double>{0.1, 0.3};
    for (const double step : steps) {
        const int realizations = full ? 1200 : (step == 0.1 ? 300 : 150);
        const double threshold = z_threshold(case_false_failure_rate / 4, 1, realizations - 1);
        const ResponseMeasurement m = measure_response(
            scene, start, step, realizations, 10.0 * c_over_g, 12.0 * c_over_g, 8.0 * c_over_g,
            grid, stationary.height.mean, options, "dg/g = " + std::to_string(step));
        result.events += m.events;
        const Ratio plus =
            fitted_ratio(reference, reference_error, m.plus.imag_part, m.plus.imag_error, stride);
        const Ratio minus =
            fitted_ratio(reference, reference_error, m.minus.imag_part, m.minus.imag_error, stride);
        const Ratio mean = fitted_ratio(reference, reference_error, m.response.imag_part,
                                        m.response.imag_error, stride);
        table.rows.push_back({step, plus.value, plus.error, minus.value, minus.error, mean.value,
                              mean.error, 0.5 * (plus.value - minus.value)});
        if (step == 0.1)
            result.checks.push_back({"response at dg/g = +-0.1, mean of both signs: kappa = 1",
                                     mean.value, mean.error, 1.0, 0.0, threshold, false,
                                     "chi'' from steps vs omega S/2 k_B T0 from stationary runs"});
        if (step == 0.1)
            result.checks.push_back({"POWER the same kappa against 0.75", mean.value, mean.error,
                                     0.75, 0.0, threshold, true, "a 25% wrong response must fail"});
    }
    result.tables.push_back(table);
    for (const auto& row : table.rows) {
        char note[200];
        std::snprintf(
            note, sizeof note,
            "dg/g = %.2f: kappa(+dg) = %.3f +- %.3f, kappa(-dg) = %.3f +- %.3f, first-order "
            "nonlinearity (kappa+ - kappa-)/2 = %.3f",
            row[0], row[1], row[2], row[3], row[4], row[7]);
        result.notes.push_back(note);
    }
}

} // namespace gfdr::verify
