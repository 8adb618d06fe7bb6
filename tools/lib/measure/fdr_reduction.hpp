// The FDR's temperature from recorded realizations, as Figs. 10 and 11 reduce them: omega S /
// 2 T_eff from the stationary records against chi'' from the +-dg step records (both grouped),
// the FDR's chi'' through the response window (windowed_fdr.hpp) with its delete-one-group
// jackknife, and kappa = T_FDR / T_eff fitted over a band (fdr.hpp), from the +-dg average and
// from each sign alone. Pure functions of the records: reproduce's figures call the pieces (to
// reuse what several panels share), reduce_fdr chains them the same way for tests.
#pragma once

#include "analysis/fdr.hpp"
#include "fdr_measurement.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace gfdr::verify {

// The response grid: the spectrum's bins from its first reliable one up to omega_hat_high
// (omega_hat = omega time_scale, time_scale = c/g).
analysis::FrequencyGrid response_grid(const analysis::SpectrumEstimate& spectrum, double time_scale,
                                      double omega_hat_high = 8.0);

// The +-dg average cancels the first order in dg; relative_step times the half-difference
// bounds the rest and joins the errors of chi' and chi'' as a systematic.
void bound_step_remainder(ResponseMeasurement& m, double relative_step);

// Stride between the bins of a band statistic: apart by both the spectrum's resolution and the
// response window's (2 pi / (1.1 integration_time)).
std::size_t fdr_band_stride(const analysis::FrequencyGrid& grid,
                            const analysis::SpectrumEstimate& spectrum, double integration_time);

// A prediction of chi'' per bin with its delete-one-group jackknife.
struct WindowedPrediction {
    std::vector<double> value, error;
    std::vector<std::vector<double>> replicates; // delete-one-group jackknife
};
struct WindowedPredictions {
    WindowedPrediction average, plus, minus;
};

// The chi'' the FDR predicts for the response estimators: from the stationary records'
// autocovariance (about stationary.height.mean), through the window of the +dg and of the -dg
// estimate (lambda = 1 +- relative_step stretches each in the unperturbed time), and their
// average as the +-dg estimate averages them. Jackknife over the groups of stationary records
// (record r in group r % groups, as reduce_stationary groups them: its T_eff are per group).
// `window`: the integration time of the step estimator; `step_record`: the duration of a step
// record (samples times sample_interval), window plus tail. None when the stationary records
// are shorter than the stretched step records. Throws std::invalid_argument unless 2 <= groups
// <= records.
std::optional<WindowedPredictions>
windowed_predictions(const std::vector<std::vector<double>>& stationary_heights,
                     const StationaryMeasurement& stationary, double sample_interval,
                     double relative_step, double window, double step_record,
                     const analysis::FrequencyGrid& grid);

// kappa(omega) = prediction / chi'' per bin, with its delete-one-group jackknife error (both
// sides' replicates: it carries their correlation through the shared branch states; statistical
// only, without the +-dg remainder bound). Whether kappa departs from 1 is told by z, the
// difference prediction - chi'' over its jackknife (the replicates paired the same way): linear
// in the data, it keeps its t distribution where chi'' is noisy, which the ratio's jackknife does
// not (the ratio of two noisy numbers is skewed: on the equilibrium two-bath campaigns its z has
// rms 1.3-3 above omega_hat ~ 3.5). Without replicates, z and the error take the two sides'
// errors as independent.
struct BinRatio {
    std::vector<double> angular_frequency, value, error;
    std::vector<double> difference_error, z; // of prediction - chi''; z = difference / its error
};

struct FdrTemperature {
    analysis::FdrComparison fdr;     // omega S / 2 T_eff (spectrum resolution) against chi''
    analysis::ChiSquareSummary band; // fdr over the band
    // With the window-matched prediction as the left side (none without predictions):
    std::optional<analysis::FdrComparison> matched;
    std::optional<analysis::ChiSquareSummary> matched_band;
    std::vector<int> used; // the bins matched_band took (and the fits)
    // T_FDR / T_eff from the +-dg average, then from +dg and -dg alone against their own window.
    std::optional<analysis::FdrScale> scale;
    std::vector<analysis::FdrScale> per_sign; // +dg, -dg
    // chi'' minus the prediction on the used bins, jointly over the groups (none with too few).
    std::optional<analysis::JointTest> joint;
    BinRatio ratio; // the matched comparison's, every bin
};

// The comparisons over [omega_low, omega_high] (angular frequencies) with `stride` between bins.
FdrTemperature fdr_temperature(const StationaryMeasurement& stationary,
                               const ResponseMeasurement& response,
                               const analysis::FrequencyGrid& grid,
                               const std::optional<WindowedPredictions>& predictions,
                               double omega_low, double omega_high, std::size_t stride);

// Where kappa(omega) departs from 1: the ratio's z (prediction - chi'' over its error) on every
// `stride`-th bin of [omega_low, omega_high] (taken as the band statistic takes them, so that
// their errors are nearly independent), and those with |z| above the Bonferroni threshold for
// that many bins at `false_failure_rate` in all, with Student t of `dof` (the groups - 1 of the
// jackknife).
struct RatioDepartures {
    std::vector<std::size_t> tested; // bins of the ratio
    std::vector<double> z;           // per tested bin
    std::vector<std::size_t> departed;
    double threshold = 0.0;
};
RatioDepartures ratio_departures(const BinRatio& ratio, double omega_low, double omega_high,
                                 std::size_t stride, double false_failure_rate, int dof);

// What the reproduce campaign fixes for a scene.
struct FdrReductionOptions {
    std::size_t segment_samples = 1024;             // of the stationary spectrum's Hann segments
    std::size_t groups = 16;                        // realization r in group r % groups, every kind
    double relative_step = 0.1;                     // dg/g of the step records
    double integration_time = 0.0;                  // of the step-response window (time units)
    double band_low_hat = 1.0, band_high_hat = 4.0; // omega_hat = omega c/g
    bool bound_remainder = true;                    // bound_step_remainder on chi's errors
    double grid_high_hat = 8.0;                     // response_grid's omega_hat_high
};

struct FdrReduction {
    StationaryMeasurement stationary;
    ResponseMeasurement response;
    analysis::FrequencyGrid grid;
    double time_scale = 0.0; // c/g, c from the stationary K_bar
    std::optional<WindowedPredictions> predictions;
    FdrTemperature temperature;
};

// The whole chain from records, as fdr_panel in reproduce's figures runs it: `scene` gives the
// sample interval, M = particles and g; the step records start at the step (+dg: `plus`).
FdrReduction reduce_fdr(const Scene& scene, const std::vector<Realization>& stationary,
                        const std::vector<Realization>& plus, const std::vector<Realization>& minus,
                        const FdrReductionOptions& options);

} // namespace gfdr::verify
