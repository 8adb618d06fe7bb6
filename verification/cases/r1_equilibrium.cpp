// r1_equilibrium: at r = 1 the column is in equilibrium at T0, so the equilibrium FDR
//   omega S(omega) / (2 k_B T0) = chi''(omega),  in time chi(t) = -C'(t) / k_B T0,
// holds exactly at every frequency, and T_eff = M <V_z^2> = T0. S and the autocovariance C(t)
// from stationary realizations, chi'' from gravity steps dg/g = +-0.1 through the scaling
// relation (Eq. chi-scaled), the two signs averaged.
//
// The step estimator integrates the relaxation over a finite window with a tapered end, which
// smooths the peak of chi'': against omega S / 2 k_B T0 at the spectrum's resolution that
// biases T_FDR by ~+1% here, half its error. The checks therefore compare chi'' with the FDR's
// chi'' through the same window, computed from C(t) (windowed_fdr.hpp): exact at any
// resolution. The table also holds omega S / 2 k_B T0 at the spectrum's resolution, the form
// plotted.
#include "analysis/fdr.hpp"
#include "measure/column_scenes.hpp"
#include "measure/fdr_measurement.hpp"
#include "measure/fdr_reduction.hpp"
#include "measure/fdr_sum_rule.hpp"
#include "measure/fdr_time_domain.hpp"
#include "verification/cases.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gfdr::verify {
namespace {

// What the scale fixes. Quick: N_z = 2 (N = 200, L = 100) at g = 0.05: c/g = 28. The FDR at
// r = 1 is exact at any N_z; the signal-to-noise of a step response is ~ N^1/2 dg/g whatever
// N_z, while the cost per realization grows ~ N N_z, so a shallow column is the cheapest test
// of it. Full: the paper's system, N = 5000, L = 100, g = 1e-2.
struct Design {
    Scene scene;
    std::size_t segment = 1024; // samples of a Hann segment
    int segments = 8;           // per stationary realization
    int stationary = 96, steps = 960;
    // Realization i of every kind is in group i % groups: the jackknife of T_FDR leaves out one
    // group of both sides at a time (quick: each stationary realization and ten steps per sign).
    std::size_t groups = 96;
    // The +-dg average leaves an O(dg^2) remainder, bounded by dg/g times the first-order term:
    // ~0.01 of T_FDR at 0.1, ~0.04 at 0.2, while the jackknife error is ~0.017 at both.
    double relative_step = 0.1;
};

Design design(const CaseOptions& options) {
    const bool full = options.scale == Scale::full;
    Design d;
    d.scene = full ? column_scene("r1_equilibrium", 5000, 100.0, 0.01, 1.0, options.seed)
                   : column_scene("r1_equilibrium", 200, 100.0, 0.05, 1.0, options.seed);
    d.scene.sample_interval = full ? 5.0 : 1.0;
    if (full) {
        d.segments = 4;
        d.stationary = 400;
        d.steps = 400;
        d.groups = 100;
    }
    return d;
}

struct Records {
    std::vector<Realization> stationary, plus, minus;
};

Records run(const Design& d, double c_over_g, const CaseOptions& options) {
    const Scene& scene = d.scene;
    const EngineState start = equilibrate(scene, 40.0 * c_over_g);
    const double decorrelation = 10.0 * c_over_g;
    Records records;
    const double stationary_record =
        scene.sample_interval * static_cast<double>(d.segment * d.segments - 1);
    EnsemblePlan plan{scene, d.stationary, decorrelation,  stationary_record, false,
                      0,     0.25,         options.threads};
    records.stationary = run_ensemble(plan, start, [&](int done, int total) {
        report_progress(options, "r = 1 stationary", done, total);
    });
    for (const double sign : {+1.0, -1.0}) {
        plan.scene = stepped_scene(scene, d.relative_step, sign);
        plan.realizations = d.steps;
        plan.record = 20.0 * c_over_g; // integration window 12 c/g, tail 8 c/g
        (sign > 0 ? records.plus
                  : records.minus) = run_ensemble(plan, start, [&](int done, int total) {
            report_progress(options, sign > 0 ? "r = 1 +dg steps" : "r = 1 -dg steps", done, total);
        });
    }
    return records;
}

// chi'' (with errors `rhs_error`) against `lhs` divided by `temperature` [T0], scored.
analysis::FdrComparison compared(const analysis::FdrComparison& fdr, const WindowedPrediction& lhs,
                                 const analysis::FrequencyResponse& rhs,
                                 const std::vector<double>& rhs_error, double temperature,
                                 double lhs_dof, double rhs_dof) {
    analysis::FdrComparison out = fdr;
    out.lhs = lhs.value;
    out.lhs_error = lhs.error;
    for (std::size_t j = 0; j < out.lhs.size(); ++j) {
        out.lhs[j] /= temperature;
        out.lhs_error[j] /= temperature;
    }
    out.rhs = rhs.imag_part;
    out.rhs_error = rhs_error;
    analysis::score_fdr(out, lhs_dof, rhs_dof);
    return out;
}

// Both sides of the FDR from the records, on the response grid.
struct Measured {
    StationaryMeasurement stationary;
    analysis::FrequencyGrid grid;
    double window = 0.0; // the step estimator's integration window (whole samples)
    ResponseMeasurement response;
    // The errors of chi'' with the +-dg remainder bound: the average has no first-order term in dg;
    // the next is bounded per bin by dg/g times the half-difference of the two signs (the
    // first-order term), for the band's chi^2 (T_FDR carries its own bound as a systematic).
    std::vector<double> bounded_error;
    WindowedPredictions predictions; // the FDR's chi'' through each sign's window at T0
    analysis::FdrComparison fdr;     // omega S / 2 k_B T0 at the spectrum's resolution
    double omega_low = 0.0, omega_high = 0.0;
    std::size_t stride = 1; // bins apart by both resolutions: nearly independent z-scores
    double lhs_dof = 0.0;

    // chi'' against the window's FDR at `temperature` [T0], bound included or not.
    analysis::FdrComparison matched(double temperature, bool with_bound) const {
        return compared(fdr, predictions.average, response.response,
                        with_bound ? bounded_error : response.response.imag_error, temperature,
                        lhs_dof, response.response_error_dof);
    }
};

Measured measure(const Design& d, const Records& records, double c_over_g) {
    const Scene& scene = d.scene;
    const double dt = scene.sample_interval;
    Measured m;
    m.stationary = reduce_stationary(scene, records.stationary, d.segment, d.groups);
    // Band: from the first reliable Hann bin up to omega_hat = omega c/g = 12, where the spectrum
    // has fallen by ~1e-4 from its peak and aliasing ((omega/2 omega_N)^4 < 1e-6) is negligible.
    m.grid = response_grid(m.stationary.spectrum, c_over_g, 12.0);
    m.omega_low = m.grid.omega(0);
    m.omega_high = 12.0 / c_over_g;
    m.window =
        static_cast<double>(static_cast<std::size_t>(std::lround(12.0 * c_over_g / dt))) * dt;
    m.stride = fdr_band_stride(m.grid, m.stationary.spectrum, m.window);
    m.response = reduce_response(scene, d.relative_step, records.plus, records.minus, m.window,
                                 m.grid, m.stationary.height_groups, d.groups);
    if (m.response.imag_replicates.size() != d.groups)
        throw std::logic_error("r1_equilibrium: the steps need more realizations than groups");
    ResponseMeasurement bounded = m.response;
    bound_step_remainder(bounded, d.relative_step);
    m.bounded_error = bounded.response.imag_error;
    // Jackknifed over the same groups as the response.
    StationaryMeasurement at_t0 = m.stationary;
    at_t0.effective_temperature.assign(at_t0.effective_temperature.size(), 1.0);
    const double step_record = static_cast<double>(records.plus.front().samples.size()) * dt;
    const auto predictions =
        windowed_predictions(sample_series(records.stationary, &SystemSample::Z), at_t0, dt,
                             d.relative_step, m.window, step_record, m.grid);
    if (!predictions) throw std::logic_error("r1_equilibrium: stationary records too short");
    m.predictions = *predictions;
    m.fdr = analysis::compare_fdr(m.stationary.spectrum, at_t0.effective_temperature,
                                  m.response.response, m.grid, m.response.response_error_dof);
    m.lhs_dof = static_cast<double>(d.groups) - 1.0;
    return m;
}

// T_FDR = kappa T0: the least-chi^2 fit of the window's FDR at T0 = kappa chi'' (statistical
// errors only), its error from the delete-one-group jackknife of both sides; each sign alone
// against its own window, whose half-difference is the first-order term in dg: dg/g times it
// bounds the O(dg^2) remainder of the average.
struct FdrTemperatureFit {
    analysis::FdrScale fit;
    double error = 0.0, plus = 0.0, minus = 0.0, remainder = 0.0;
};

FdrTemperatureFit fit_temperature(const Measured& m, const Design& d) {
    FdrTemperatureFit t;
    const auto statistical = m.matched(1.0, false);
    t.fit = analysis::fit_fdr_scale(statistical, m.omega_low, m.omega_high, m.stride);
    t.error = analysis::fdr_scale_jackknife_error(
        statistical, t.fit, m.predictions.average.replicates, m.response.imag_replicates);
    auto sign_scale = [&](const WindowedPrediction& p, const analysis::FrequencyResponse& r) {
        const auto c = compared(m.fdr, p, r, r.imag_error, 1.0, m.lhs_dof, m.lhs_dof);
        return analysis::fit_fdr_scale(c, m.omega_low, m.omega_high, m.stride).ratio;
    };
    t.plus = sign_scale(m.predictions.plus, m.response.plus);
    t.minus = sign_scale(m.predictions.minus, m.response.minus);
    t.remainder = d.relative_step * 0.5 * std::fabs(t.plus - t.minus);
    return t;
}

// The band's chi^2 p-value as an equivalent one-sided normal z, as a check.
Check band_check(const std::string& name, const analysis::ChiSquareSummary& s, double threshold,
                 bool power) {
    const double z = gsl_cdf_ugaussian_Qinv(std::max(s.p_value, 1e-300));
    char note[160];
    std::snprintf(note, sizeof note, "chi2 = %.1f over %zu bins (reduced %.2f), p = %.3g",
                  s.chi_square, s.points, s.reduced(), s.p_value);
    return Check{name, z, 1.0, 0.0, 0.0, threshold, power, note};
}

std::vector<Check> checks(const Measured& m, const FdrTemperatureFit& t, const Design& d) {
    // Budget: T_eff, T_FDR, the band chi^2, the sum rule and the FDR in time share the case's
    // false-failure rate.
    const double rate = case_false_failure_rate / 5;
    const double threshold = z_threshold(rate, 1, static_cast<int>(d.groups) - 1);
    const double one_sided = gsl_cdf_ugaussian_Qinv(rate);
    auto band = [&](double temperature) {
        return analysis::fdr_band_statistic(m.matched(temperature, true), m.omega_low, m.omega_high,
                                            m.stride);
    };
    const MeanAndError& t_eff = m.stationary.temperature;
    char note[512];
    std::snprintf(note, sizeof note,
                  "least-chi2 fit over the band; error: delete-one-group jackknife of both sides "
                  "over %zu groups (the fit's linearised error, which takes the bins as "
                  "independent, is %.4f: the response window's bins are anti-correlated at the "
                  "band's stride); systematic: the +-dg remainder bound dg/g |T_FDR(+dg) - "
                  "T_FDR(-dg)|/2 = %.2f |%.4f - %.4f|/2",
                  d.groups, t.fit.error, d.relative_step, t.plus, t.minus);
    // Power: wrong temperatures that each check resolves with the design's margin (expected |z|
    // >= threshold + 3 at the errors measured over seeds: T_FDR ~2%, the band per bin 3-5%).
    return {{"T_eff = M <Vz^2> = T0 [k_B T0]", t_eff.mean, t_eff.error, 1.0, 0.0, threshold, false,
             std::to_string(d.stationary) + " stationary realizations"},
            {"T_FDR: omega S / 2 T_FDR = chi'' (window-matched) [T0]", t.fit.ratio, t.error, 1.0,
             t.remainder, threshold, false, note},
            band_check("FDR band: omega S / 2 k_B T0 = chi'' (window-matched; z of p)", band(1.0),
                       one_sided, false),
            {"POWER T_FDR = 0.8 T0", t.fit.ratio, t.error, 0.8, t.remainder, threshold, true,
             "a 20% wrong temperature must fail"},
            band_check("POWER FDR band at T = 0.7 T0", band(0.7), one_sided, true),
            {"POWER T_eff = 0.9 T0", t_eff.mean, t_eff.error, 0.9, 0.0, threshold, true,
             "a 10% wrong temperature must fail"}};
}

Table fdr_table(const Measured& m, const Design& d, double c_over_g) {
    Table table{"fdr",
                {"omega", "omega_hat", "lhs_T0", "lhs_error", "fdr_window_T0",
                 "fdr_window_T0_error", "chi2_imag", "chi2_imag_error", "z_score", "chi2_imag_plus",
                 "chi2_imag_plus_error", "chi2_imag_minus", "chi2_imag_minus_error", "S",
                 "S_error"},
                {},
                "omega S/(2 k_B T0) at the spectrum's resolution, the FDR's chi'' through the "
                "response window at T0 (from C(t)), and the measured chi'' [sigma^2 / (k_B T0)] "
                "per frequency; omega in 1/tau; chi'' from dg/g = +-" +
                    std::to_string(d.relative_step) +
                    " steps through the scaling relation, averaged (chi2_imag_error statistical; "
                    "z_score against fdr_window_T0 with the +-dg remainder bound too)"};
    const auto scored = m.matched(1.0, true);
    const auto& spectrum = m.stationary.spectrum;
    const auto& chi = m.response;
    for (std::size_t j = 0; j < m.grid.count; ++j) {
        const std::size_t k = m.grid.first_index + j;
        const double omega = m.fdr.angular_frequency[j];
        table.rows.push_back({omega, omega * c_over_g, m.fdr.lhs[j], m.fdr.lhs_error[j],
                              m.predictions.average.value[j], m.predictions.average.error[j],
                              chi.response.imag_part[j], chi.response.imag_error[j],
                              scored.z_score[j], chi.plus.imag_part[j], chi.plus.imag_error[j],
                              chi.minus.imag_part[j], chi.minus.imag_error[j], spectrum.power[k],
                              spectrum.standard_error[k]});
    }
    return table;
}

// The FDR without the band fit: the first moments of both sides below the band's top (the sum
// rule, docs/fdr_sum_rule.md), and the FDR in time, R(t) = (C(0) - C(t)) / T_eff at lags every
// c/g up to the records' end (no Fourier transform, no window). At r = 1 both are exact.
struct Diagnostics {
    SumRule sum_rule;
    TimeDomainReduction in_time;
};

Diagnostics diagnose(const Design& d, const Records& records, const Measured& m, double c_over_g) {
    Diagnostics out;
    out.sum_rule =
        sum_rule(m.stationary, m.response, m.grid, c_over_g, static_cast<double>(d.scene.particles),
                 d.relative_step, {2.0, 4.0, 8.0, 12.0});
    out.in_time = fdr_in_time(d.scene, records.stationary, records.plus, records.minus,
                              m.stationary, c_over_g, d.relative_step, d.groups, 1.0);
    return out;
}

// Hotelling's test of the FDR in time at every lag against `expected` (0: the FDR), as a z of
// its p-value.
Check time_check(const std::string& name, const TimeDomainFdr& fdr,
                 const std::vector<double>& expected, double threshold, bool power) {
    std::vector<std::size_t> lags(fdr.difference.size());
    for (std::size_t i = 0; i < lags.size(); ++i) lags[i] = i;
    const auto test = joint_time_test(fdr, lags, expected);
    if (!test) throw std::logic_error("r1_equilibrium: no joint test of the FDR in time");
    const double z = gsl_cdf_ugaussian_Qinv(std::max(test->p_value, 1e-300));
    char note[200];
    std::snprintf(note, sizeof note,
                  "Hotelling T^2 = %.1f over %zu lags (to %.0f c/g) and %zu groups, p = %.3g",
                  test->t_square, test->points, fdr.lag_hat.back(), test->groups, test->p_value);
    return Check{name, z, 1.0, 0.0, 0.0, threshold, power, note};
}

std::vector<Check> diagnostic_checks(const Diagnostics& g, const Design& d) {
    const double rate = case_false_failure_rate / 5;
    const double threshold = z_threshold(rate, 1, static_cast<int>(d.groups) - 1);
    const double one_sided = gsl_cdf_ugaussian_Qinv(rate);
    // The sum rule below omega_hat = 4 (higher cutoffs add the noisy tail of omega chi''), in
    // units of its full value pi / 2M; power: the fluctuation side at T = 0.7 T_eff.
    const SumRuleRow& row = g.sum_rule.rows.at(1);
    const double unit = g.sum_rule.value;
    const double wrong = row.response.value - row.fluctuation.value / 0.7;
    // The FDR in time; power: (C(0) - C) / (0.8 T_eff), 1.25 times the fluctuation side.
    const TimeDomainFdr& fdr = g.in_time.fdr;
    std::vector<double> zero(fdr.difference.size(), 0.0), cold(fdr.difference.size());
    for (std::size_t i = 0; i < cold.size(); ++i) cold[i] = 0.25 * fdr.fluctuation[i];
    const std::string sum_note =
        "int_0^omega_c omega chi'' d omega minus int_0^omega_c omega (omega S / 2 T_eff) d omega "
        "at omega_hat_c = 4, over pi / 2M; paired jackknife over " +
        std::to_string(d.groups) + " groups, the +-dg remainder bound in quadrature";
    return {{"sum rule: first moments of chi'' and omega S / 2 T_eff agree [pi / 2M]",
             row.difference / unit, row.difference_error / unit, 0.0, 0.0, threshold, false,
             sum_note},
            time_check("FDR in time: R(t) = (C(0) - C(t)) / T_eff (z of p)", fdr, zero, one_sided,
                       false),
            {"POWER sum rule with T = 0.7 T_eff", wrong / unit, row.difference_error / unit, 0.0,
             0.0, threshold, true, "a 30% wrong temperature must fail"},
            time_check("POWER FDR in time at T = 0.8 T_eff", fdr, cold, one_sided, true)};
}

Table sum_rule_table(const SumRule& s) {
    Table table{"sum_rule",
                {"cutoff_hat", "response", "response_error", "fluctuation", "fluctuation_error",
                 "difference", "difference_error"},
                {},
                "int_0^omega_c omega chi'' d omega (response) and int_0^omega_c omega (omega S / "
                "2 T_eff) d omega (fluctuation) below omega_hat_c = omega_c c/g, over their "
                "common limit pi / 2M"};
    for (const SumRuleRow& r : s.rows)
        table.rows.push_back({r.cutoff_hat, r.response.value / s.value,
                              r.response.total_error() / s.value, r.fluctuation.value / s.value,
                              r.fluctuation.error / s.value, r.difference / s.value,
                              r.difference_error / s.value});
    return table;
}

Table time_table(const TimeDomainFdr& f) {
    Table table{"fdr_in_time",
                {"lag_hat", "response", "response_error", "fluctuation", "fluctuation_error",
                 "difference", "difference_error"},
                {},
                "R(t) = -<dZ(t)> / (M dg) (+-dg average through the scaling relation) and "
                "(C(0) - C(t)) / T_eff [sigma^2 / (k_B T0)] at lags t = lag_hat g/c"};
    for (std::size_t i = 0; i < f.lag.size(); ++i)
        table.rows.push_back({f.lag_hat[i], f.response[i], f.response_error[i], f.fluctuation[i],
                              f.fluctuation_error[i], f.difference[i], f.difference_error[i]});
    return table;
}

Table relaxation_table(const Measured& m) {
    Table relaxation{
        "relaxation",
        {"t", "u_plus", "u_plus_error", "u_minus", "u_minus_error"},
        {},
        "<Z>_t - Z_inf [sigma] after g -> g (1 +- dg/g) at t = 0 (initial fluctuations removed by "
        "control variates); the integration window ends at t = " +
            std::to_string(m.window)};
    const auto &plus = m.response.relaxation_plus, &minus = m.response.relaxation_minus;
    for (std::size_t k = 0; k < plus.time.size(); ++k)
        relaxation.rows.push_back({plus.time[k], plus.mean[k], plus.standard_error[k],
                                   minus.mean[k], minus.standard_error[k]});
    return relaxation;
}

// What the window matching changes: omega S / 2 k_B T0 at the spectrum's resolution against
// the window's FDR (how much the window smooths the peak), and against chi'' (as plotted).
std::string window_note(const Measured& m) {
    analysis::FdrComparison smoothing = m.fdr;
    smoothing.rhs = m.predictions.average.value;
    smoothing.rhs_error.assign(smoothing.rhs.size(), 0.0);
    const double smoothed =
        analysis::fit_fdr_scale(smoothing, m.omega_low, m.omega_high, m.stride).ratio;
    const analysis::FdrScale plotted =
        analysis::fit_fdr_scale(m.fdr, m.omega_low, m.omega_high, m.stride);
    const auto band = analysis::fdr_band_statistic(m.fdr, m.omega_low, m.omega_high, m.stride);
    char note[512];
    std::snprintf(note, sizeof note,
                  "response window: omega S / 2 k_B T0 at the spectrum's resolution = %.4f times "
                  "the FDR's chi'' through the window (the window smooths the peak); as plotted, "
                  "omega S / 2 k_B T0 against chi'': T_FDR = %.4f, band chi2 = %.1f over %zu "
                  "bins, p = %.3g (statistical errors)",
                  smoothed, plotted.ratio, band.chi_square, band.points, band.p_value);
    return note;
}

std::vector<std::string> notes(const Measured& m, const FdrTemperatureFit& t, const Design& d,
                               double c_over_g) {
    std::vector<std::string> out{window_note(m)};
    double nonlinear = 0.0, scale = 0.0;
    for (std::size_t j = 0; j < m.grid.count; ++j) {
        nonlinear = std::max(
            nonlinear, std::fabs(m.response.plus.imag_part[j] - m.response.minus.imag_part[j]) / 2);
        scale = std::max(scale, std::fabs(m.response.response.imag_part[j]));
    }
    char note[512];
    std::snprintf(note, sizeof note,
                  "finite dg: |chi''(+dg) - chi''(-dg)|/2 <= %.3g of max chi'' = %.3g: the "
                  "first-order term, cancelled by the average; dg/g = %.2f times it bounds the "
                  "remainder (per bin in the band's errors)",
                  nonlinear, scale, d.relative_step);
    out.emplace_back(note);
    const double t_eff = m.stationary.temperature.mean;
    const auto band_teff =
        analysis::fdr_band_statistic(m.matched(t_eff, true), m.omega_low, m.omega_high, m.stride);
    std::snprintf(note, sizeof note,
                  "with the measured T_eff instead of T0: T_FDR / T_eff = %.4f, band chi2 = %.1f "
                  "over %zu bins, p = %.3g",
                  t.fit.ratio / t_eff, band_teff.chi_square, band_teff.points, band_teff.p_value);
    out.emplace_back(note);
    out.push_back("spectrum: Hann window, segments of " + std::to_string(d.segment) +
                  " samples; band omega_hat in [" + std::to_string(m.omega_low * c_over_g) +
                  ", 12], stride " + std::to_string(m.stride) + " bins; " +
                  std::to_string(d.groups) + " groups");
    return out;
}

} // namespace

CaseResult r1_equilibrium(const CaseOptions& options) {
    const Design d = design(options);
    const double c_over_g = std::sqrt(2.0) / d.scene.gravity; // c = (2 K/m)^1/2 = sqrt 2 at T0
    const Records records = run(d, c_over_g, options);
    const Measured m = measure(d, records, c_over_g);
    const FdrTemperatureFit t = fit_temperature(m, d);
    const Diagnostics g = diagnose(d, records, m, c_over_g);
    CaseResult result;
    result.checks = checks(m, t, d);
    for (const Check& c : diagnostic_checks(g, d)) result.checks.push_back(c);
    result.tables = {fdr_table(m, d, c_over_g), relaxation_table(m), sum_rule_table(g.sum_rule),
                     time_table(g.in_time.fdr)};
    result.notes = notes(m, t, d, c_over_g);
    result.events = m.stationary.events + m.response.events;
    return result;
}

CaseInfo r1_equilibrium_case() {
    return {
        "r1_equilibrium",
        "r = 1: the equilibrium FDR omega S / 2 k_B T0 = chi'' over the measured band, T_eff = T0",
        "N = 5000, L = 100, g = 1e-2: 400 stationary + 2 x 400 step realizations, ~1.2e11 events, "
        "~9 CPU hours at 4e6 events/s",
        r1_equilibrium};
}

} // namespace gfdr::verify
