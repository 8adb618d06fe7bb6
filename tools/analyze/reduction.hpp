// What analyze computes from a checked run set, before any table is written: the runs as the
// measurement layer's realizations (run_io/realization_adapter.hpp) reduced by the shared
// reducers of verify and reproduce (measure/fdr_measurement.hpp, measure/fdr_reduction.hpp).
//  - Stationary runs: reduce_stationary (S of Z from Hann segments, T_eff, K_bar, Z_bar over
//    groups); the spectrum of dK/mg with the same segments and groups.
//  - Stationary and step runs of both signs: reduce_fdr, the whole chain of reproduce's figures
//    (chi through the scaling relation from each sign with control variates, the +-dg average
//    with its remainder bound, the FDR at the spectrum's resolution and through the response
//    window, T_FDR / T_eff, delete-one-group jackknife errors).
//  - Step runs of one sign only: the scaling relation (or with --no-step-scaling chi(w; g, g+dg))
//    on each run (analysis/step_response.hpp), errors from the spread over runs, without
//    control variates, groups or the window-matched FDR; the FDR at the spectrum's resolution
//    through fdr_temperature. Labelled and warned about: the shared reduction needs both signs.
#pragma once

#include "analysis/spectrum.hpp"
#include "analysis/step_response.hpp"
#include "analyze_options.hpp"
#include "measure/fdr_reduction.hpp"
#include "run_io/realization_adapter.hpp"
#include "run_io/run_set.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gfdr::analyze {

struct StepReduction {
    bool both_signs = false;
    bool scaling = true;          // chi(w; g) by the scaling relation, else chi(w; g, g + dg)
    std::string estimator;        // what computed chi (summary.json's response.estimator)
    double delta_g = 0.0;         // dg of the +dg runs, or of the one sign
    double relative_step = 0.0;   // |dg| / g
    double lambda = 1.0;          // the window's stretch: (g + dg)/g with scaling, else 1
    std::size_t realizations = 0; // step runs per sign
    std::size_t post_samples = 0; // samples from the step on (shortest run)
    std::size_t integration_samples = 0;
    double integration_time = 0.0; // [tau], as the reducers take it
    analysis::FrequencyGrid grid;
    analysis::FrequencyResponse response; // chi: the +-dg average, or the one sign
    std::optional<analysis::FrequencyResponse> plus, minus; // each sign alone (both signs)
    analysis::MeanRelaxation relaxation;                    // after the +dg step, or the one
    std::optional<analysis::MeanRelaxation> relaxation_minus;
    // Samples of chi' and chi'' on the grid ([sample][bin]) whose covariance of the mean times
    // covariance_factor is chi's covariance: each run's chi (one sign, factor 1) or the
    // delete-one-group replicates (both signs, factor (G - 1)^2).
    std::vector<std::vector<double>> fit_real, fit_imag;
    double covariance_factor = 1.0;
};

struct FdrSide {
    verify::FdrTemperature temperature;
    std::optional<verify::WindowedPredictions> predictions; // both signs only
    std::vector<int> in_band;                               // the bins of temperature.band
    double omega_low = 0.0, omega_high = 0.0;               // the band [1/tau]
    std::size_t stride = 1;
};

struct Reduction {
    analysis::RunRealizations series;
    std::size_t groups = 0;  // of the reductions (0 without stationary runs)
    std::size_t segment = 0; // samples of a Hann segment
    std::optional<verify::StationaryMeasurement> stationary;
    std::optional<analysis::SpectrumEstimate> spectrum_k; // of dK/mg
    verify::MeanAndError kinetic; // K_bar (for c): over groups, or the pre-step samples over runs
    double c = 0.0, c_error = 0.0, time_scale = 0.0; // c, its error, c/g
    double band_low = 0.0, band_high = 0.0;          // of the fits [1/tau]
    std::optional<StepReduction> step;
    std::optional<FdrSide> fdr;
    std::vector<std::string> warnings;
};

// Throws ConfigError for options or runs the reductions cannot take (and lets the estimators'
// std::invalid_argument through).
Reduction reduce_runs(const analysis::RunSet& set, const AnalyzeOptions& options);

// The delete-one-group replicates of chi' and chi'' of the +-dg average: reduce_response again
// on the realizations outside group g, with Z_bar from the other groups' stationary heights, as
// reduce_response makes its imag_replicates (control variates refitted without the group).
struct ResponseReplicates {
    std::vector<std::vector<double>> real, imag; // [group][bin]
};
ResponseReplicates response_replicates(const Scene& scene, double relative_step,
                                       const std::vector<verify::Realization>& plus,
                                       const std::vector<verify::Realization>& minus,
                                       double integration_time, const analysis::FrequencyGrid& grid,
                                       const std::vector<double>& stationary_heights,
                                       std::size_t groups);

} // namespace gfdr::analyze
