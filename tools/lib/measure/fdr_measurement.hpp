// The measurements behind the FDR cases: spectra of delta Z from stationary realizations, and
// the linear response from gravity steps, both with errors from independent realizations.
#pragma once

#include "analysis/spectrum.hpp"
#include "analysis/step_response.hpp"
#include "check.hpp"
#include "ensemble.hpp"
#include "progress.hpp"
#include "statistics_helpers.hpp"

namespace gfdr::verify {

struct StationaryMeasurement {
    analysis::SpectrumEstimate spectrum;       // of Z (per realization kept)
    std::vector<double> effective_temperature; // M <V_z^2> per realization
    MeanAndError kinetic, temperature, height; // K, T_eff, Z over realizations
    std::vector<double> height_groups;         // each group's mean Z (height's values)
    std::vector<double> kinetic_groups;        // each group's mean K (kinetic's values)
    double events = 0.0;
};

// Realizations that branch from the same state share its slow fluctuations: errors must come
// from the spread over independent groups. Realization r belongs to group r % groups; groups = 0
// makes every realization its own group.
// Each group's series, concatenated in realization order (for spectra: the records become
// segments of one group "realization", whose segments are not assumed independent).
std::vector<std::vector<double>> concatenate_groups(const std::vector<std::vector<double>>& series,
                                                    std::size_t groups);
// Each group's element-wise mean series (for estimators linear in the data).
std::vector<std::vector<double>> group_means(const std::vector<std::vector<double>>& series,
                                             std::size_t groups);
// Each group's mean of one number per realization.
std::vector<double> group_means(const std::vector<double>& values, std::size_t groups);

// Control variates for a step response: each realization's record starts from a random
// stationary fluctuation (delta Z(0), V_z(0)) whose free relaxation dominates the noise of
// Z(t) at short times. The stationary mean of both controls is known (Z_bar from the
// stationary runs, 0 for V_z), so removing the part of Z(t) linear in them, with coefficients
// fitted by least squares across realizations at each t, leaves the mean unchanged and
// shrinks the variance by the fraction the controls explain.
// The coefficients are fitted on the realizations outside group `excluded` of `groups` (all of
// them when `excluded` is no group), so that a delete-one-group replicate refits them without
// the group it leaves out, as it leaves it out of `stationary_height`.
void remove_initial_fluctuation(std::vector<std::vector<double>>& heights,
                                const std::vector<double>& velocity0, double stationary_height,
                                std::size_t groups, std::size_t excluded);

// The spectrum of Z, K_bar, T_eff and Z_bar from recorded stationary realizations, each
// `segment_length * segments` samples long.
StationaryMeasurement reduce_stationary(const Scene& scene, const std::vector<Realization>& runs,
                                        std::size_t segment_length, std::size_t groups = 0);

// `segments` Hann segments of `segment_length` samples per realization.
StationaryMeasurement measure_stationary(const Scene& scene, const EngineState& start,
                                         int realizations, double decorrelation,
                                         std::size_t segment_length, int segments,
                                         const RunOptions& options, const std::string& label);

struct ResponseMeasurement {
    analysis::FrequencyResponse response;    // chi(omega; g), Delta g -> 0 estimate
    analysis::FrequencyResponse plus, minus; // from +dg and -dg steps separately (scaled)
    analysis::MeanRelaxation relaxation_plus, relaxation_minus; // <Z>_t - Z_inf after the step
    int realizations = 0;                                       // per sign
    // The dofs of response's error, from each sign's G group means: 2 (G - 1), the
    // Welch-Satterthwaite value when the two signs' errors are equal (their upper bound).
    double response_error_dof = 0.0;
    // chi'' of `response` from every group but one, one per group (empty without groups), each
    // the whole reduction again without that group (control variates and Z_bar included): for
    // tests that carry the correlations between frequencies and with the stationary side.
    std::vector<std::vector<double>> imag_replicates;
    // The same for chi'' of `plus` and of `minus` alone (imag_replicates is their half-sum).
    std::vector<std::vector<double>> plus_imag_replicates, minus_imag_replicates;
    double events = 0.0;
};

// The scene of the +dg (sign > 0) or -dg steps at t = 0 of the record, with its own streams.
Scene stepped_scene(const Scene& scene, double relative_step, double sign);

// chi(omega; g) from recorded step realizations of both signs (see measure_response); with
// scaling = false, chi(omega; g, g + dg) of Eq. (chideltag) itself, without the scaling relation.
// `stationary_heights`: the stationary side's mean Z per group (Z_bar is their mean), one per
// group when the step realizations are grouped (`groups` >= 2): the replicate without group g
// leaves it out of Z_bar too. Throws std::invalid_argument if their number does not fit.
ResponseMeasurement reduce_response(const Scene& scene, double relative_step,
                                    const std::vector<Realization>& plus,
                                    const std::vector<Realization>& minus, double integration_time,
                                    const analysis::FrequencyGrid& grid,
                                    const std::vector<double>& stationary_heights,
                                    std::size_t groups = 0, bool scaling = true);

// Linear response from steps g -> g (1 +- relative_step) at t = 0 of the record, through the
// scaling relation (Eq. chi-scaled); the +dg and -dg estimates are averaged, which cancels the
// first-order nonlinearity in dg (their half-difference measures it). The free relaxation of
// each realization's initial fluctuation is removed by control variates (fdr_measurement.cpp),
// which needs the stationary mean height.
ResponseMeasurement measure_response(const Scene& scene, const EngineState& start,
                                     double relative_step, int realizations, double decorrelation,
                                     double integration_time, double tail_time,
                                     const analysis::FrequencyGrid& grid, double stationary_height,
                                     const RunOptions& options, const std::string& label);

} // namespace gfdr::verify
