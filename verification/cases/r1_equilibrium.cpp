// r1_equilibrium: at r = 1 the column is in equilibrium at T0, so the equilibrium FDR
//   omega S(omega) / (2 k_B T0) = chi''(omega)
// holds exactly at every frequency, and T_eff = M <V_z^2> = T0. S from stationary
// realizations, chi'' from gravity steps dg/g = +-0.1 through the scaling relation
// (Eq. chi-scaled), the two signs averaged.
#include "column_scenes.hpp"
#include "fdr.hpp"
#include "fdr_measurement.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>

namespace gfdr::verify {

CaseResult r1_equilibrium(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    CaseResult result;
    // Quick: N_z = 2 (N = 200, L = 100) at g = 0.05: c/g = 28. The FDR at r = 1 is exact at any
    // N_z; the signal-to-noise of a step response is ~ N^1/2 dg/g whatever N_z, while the cost
    // per realization grows ~ N N_z, so a shallow column is the cheapest test of it.
    // Full: the paper's system, N = 5000, L = 100, g = 1e-2, 400 + 800 realizations.
    const Scene scene = full ? column_scene("r1_equilibrium", 5000, 100.0, 0.01, 1.0, options.seed)
                             : column_scene("r1_equilibrium", 200, 100.0, 0.05, 1.0, options.seed);
    const double c_over_g = std::sqrt(2.0) / scene.gravity; // c = (2 K/m)^1/2 = sqrt 2 at T0 = 1
    const std::size_t segment = 1024;                       // samples of 1 time unit (quick)
    Scene sampled = scene;
    sampled.sample_interval = full ? 5.0 : 1.0;
    const int stationary_realizations = full ? 400 : 96, step_realizations = full ? 400 : 900;
    const EngineState start = equilibrate(sampled, 40.0 * c_over_g);
    const double decorrelation = 10.0 * c_over_g;

    const StationaryMeasurement stationary =
        measure_stationary(sampled, start, stationary_realizations, decorrelation, segment,
                           full ? 4 : 8, options, "r = 1");
    const analysis::SpectrumEstimate& spectrum = stationary.spectrum;
    // Band: from the first reliable Hann bin up to omega_hat = omega c/g = 12, where the spectrum
    // has fallen by ~1e-4 from its peak and aliasing ((omega/2 omega_N)^4 < 1e-6) is negligible.
    const double omega_high = 12.0 / c_over_g;
    analysis::FrequencyGrid grid{spectrum.frequency_resolution(), spectrum.first_reliable_bin, 0};
    while (grid.omega(grid.count) <= omega_high) ++grid.count;
    const double integration_time = 12.0 * c_over_g, tail_time = 8.0 * c_over_g;
    // dg/g = +-0.2 (full: the paper's 0.1): the averaged estimate has no first-order term in dg;
    // the next term is estimated per bin as (dg/g) |chi''(+) - chi''(-)|/2 and added to the
    // errors as a systematic.
    const double relative_step = full ? 0.1 : 0.2;
    ResponseMeasurement response = measure_response(
        sampled, start, relative_step, step_realizations, decorrelation, integration_time,
        tail_time, grid, stationary.height.mean, options, "r = 1");

    ResponseMeasurement& measured = response;
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double systematic =
            relative_step * 0.5 *
            std::fabs(response.plus.imag_part[j] - response.minus.imag_part[j]);
        measured.response.imag_error[j] = std::hypot(response.response.imag_error[j], systematic);
    }
    const std::vector<double> t0(stationary.effective_temperature.size(), 1.0);
    const std::vector<double> cold(stationary.effective_temperature.size(), full ? 0.9 : 0.85);
    const auto fdr =
        analysis::compare_fdr(spectrum, t0, response.response, grid, response.response_error_dof);
    const auto fdr_cold =
        analysis::compare_fdr(spectrum, cold, response.response, grid, response.response_error_dof);
    const auto fdr_teff =
        analysis::compare_fdr(spectrum, stationary.effective_temperature, response.response, grid,
                              response.response_error_dof);
    // Bins are taken at a stride wide enough that the z-scores are nearly independent.
    const double response_resolution = 2.0 * M_PI / (1.1 * integration_time);
    const std::size_t stride = analysis::band_stride(
        grid.spacing, analysis::independent_bin_stride(spectrum.window), response_resolution);
    const double omega_low = grid.omega(0);
    const auto band = analysis::fdr_band_statistic(fdr, omega_low, omega_high, stride);
    const auto band_cold = analysis::fdr_band_statistic(fdr_cold, omega_low, omega_high, stride);
    const auto band_teff = analysis::fdr_band_statistic(fdr_teff, omega_low, omega_high, stride);

    // The temperature that makes the FDR hold over the band, T_FDR = kappa T0, on the same
    // strided bins as the chi^2.
    const analysis::FdrScale fit = analysis::fit_fdr_scale(fdr, omega_low, omega_high, stride);
    const double kappa = fit.ratio, kappa_error = fit.error;

    // Budget: T_eff, T_FDR and the band chi^2 share the case's false-failure rate.
    const double rate = case_false_failure_rate / 3;
    const double one_sided = gsl_cdf_ugaussian_Qinv(rate);
    auto band_check = [&](const std::string& name, const analysis::ChiSquareSummary& s,
                          bool power) {
        // The band's chi^2 p-value as an equivalent one-sided normal z.
        const double z = gsl_cdf_ugaussian_Qinv(std::max(s.p_value, 1e-300));
        char note[160];
        std::snprintf(note, sizeof note, "chi2 = %.1f over %zu bins (reduced %.2f), p = %.3g",
                      s.chi_square, s.points, s.reduced(), s.p_value);
        return Check{name, z, 1.0, 0.0, 0.0, one_sided, power, note};
    };
    const double t_threshold = z_threshold(rate, 1, stationary_realizations - 1);
    result.checks.push_back({"T_eff = M <Vz^2> = T0 [k_B T0]", stationary.temperature.mean,
                             stationary.temperature.error, 1.0, 0.0, t_threshold, false,
                             std::to_string(stationary_realizations) + " stationary realizations"});
    const double kappa_threshold = z_threshold(rate, 1, stationary_realizations - 1);
    result.checks.push_back({"FDR temperature T_FDR: omega S / 2 T_FDR = chi'' over the band [T0]",
                             kappa, kappa_error, 1.0, 0.0, kappa_threshold, false,
                             "least-chi2 fit of lhs(T0) = (T_FDR/T0) chi'', errors of both sides"});
    result.checks.push_back(
        band_check("FDR band: omega S / (2 k_B T0) = chi'' (z of chi2 p-value)", band, false));
    // Quick scale resolves T_FDR to ~3%: its power check uses a 15% wrong temperature (full
    // scale, 10%); T_eff itself is resolved to < 1% and checked against 0.9 T0.
    const double wrong = full ? 0.9 : 0.85;
    result.checks.push_back({"POWER T_FDR = " + std::string(full ? "0.9" : "0.85") + " T0", kappa,
                             kappa_error, wrong, 0.0, kappa_threshold, true,
                             "a wrong temperature in the FDR must fail"});
    result.notes.push_back(
        "power of the band chi^2 alone with the wrong T: chi2 = " +
        std::to_string(band_cold.chi_square) + ", p = " + std::to_string(band_cold.p_value) +
        " (the high-frequency bins, dominated by the response noise, dilute it; T_FDR carries "
        "the power)");
    result.checks.push_back({"POWER T_eff = 0.9 T0", stationary.temperature.mean,
                             stationary.temperature.error, 0.9, 0.0, t_threshold, true,
                             "a 10% wrong temperature must fail"});

    Table table{"fdr",
                {"omega", "omega_hat", "lhs_T0", "lhs_error", "chi2_imag", "chi2_imag_error",
                 "z_score", "chi2_imag_plus", "chi2_imag_minus", "S", "S_error"},
                {},
                "omega S/(2 k_B T0) and chi'' [sigma^2 / (k_B T0)] per frequency; omega in 1/tau; "
                "chi'' from "
                "dg/g = +-" +
                    std::to_string(relative_step) +
                    " steps through the scaling relation, averaged"};
    for (std::size_t j = 0; j < grid.count; ++j) {
        const std::size_t k = grid.first_index + j;
        table.rows.push_back({fdr.angular_frequency[j], fdr.angular_frequency[j] * c_over_g,
                              fdr.lhs[j], fdr.lhs_error[j], fdr.rhs[j], fdr.rhs_error[j],
                              fdr.z_score[j], response.plus.imag_part[j],
                              response.minus.imag_part[j], spectrum.power[k],
                              spectrum.standard_error[k]});
    }
    result.tables.push_back(table);
    Table relaxation{
        "relaxation",
        {"t", "u_plus", "u_plus_error", "u_minus", "u_minus_error"},
        {},
        "<Z>_t - Z_inf [sigma] after g -> g (1 +- dg/g) at t = 0 (initial fluctuations removed by "
        "control variates); the integration window ends at t = " +
            std::to_string(integration_time)};
    for (std::size_t k = 0; k < response.relaxation_plus.time.size(); ++k)
        relaxation.rows.push_back(
            {response.relaxation_plus.time[k], response.relaxation_plus.mean[k],
             response.relaxation_plus.standard_error[k], response.relaxation_minus.mean[k],
             response.relaxation_minus.standard_error[k]});
    result.tables.push_back(relaxation);
    // Systematic from the finite step: the half-difference of the +dg and -dg estimates is the
    // first-order nonlinearity that the average cancels; what remains is O(dg^2), ~0.1 of it.
    double nonlinear = 0.0, scale = 0.0;
    for (std::size_t j = 0; j < grid.count; ++j) {
        nonlinear = std::max(
            nonlinear, std::fabs(response.plus.imag_part[j] - response.minus.imag_part[j]) / 2);
        scale = std::max(scale, std::fabs(response.response.imag_part[j]));
    }
    char note[256];
    std::snprintf(
        note, sizeof note,
        "finite dg: |chi''(+dg) - chi''(-dg)|/2 <= %.3g of max chi'' = %.3g: the first-order term, "
        "cancelled by the average; dg/g = %.2f times it is added to the chi'' errors as the "
        "remainder",
        nonlinear, scale, relative_step);
    result.notes.push_back(note);
    std::snprintf(note, sizeof note,
                  "with the measured T_eff instead of T0: chi2 = %.1f over %zu bins, p = %.3g",
                  band_teff.chi_square, band_teff.points, band_teff.p_value);
    result.notes.push_back(note);
    result.notes.push_back("spectrum: Hann window, segments of " + std::to_string(segment) +
                           " samples; band omega_hat in [" + std::to_string(omega_low * c_over_g) +
                           ", 12], stride " + std::to_string(stride) + " bins");
    result.events = stationary.events + response.events;
    return result;
}

} // namespace gfdr::verify
