// The FDR in the time domain, with no Fourier transform (docs/fdr_sum_rule.md). A step force
// F = −M Δg θ(t) on the centre of mass moves it by <δZ(t)> = −M Δg R(t), R(t) = ∫_0^t χ(s) ds,
// and in equilibrium the classical FDT for a step reads R(t) = (C(0) − C(t)) / T, C the
// autocovariance of Z. Both sides come from the records the FDR chain reads (fdr_reduction.hpp):
// the stationary records give C and T_eff per group, the ±dg step records give R through the
// chain's control variates, stationary Z_bar and scaling relation, averaged over the two signs;
// each with its delete-one-group jackknife. Both sides start as t² / (2M) (Newton's law on the
// response side; <V_z²> t² / (2 T) on the other, equal with T_eff = M <V_z²>: the sum rule), so
// they agree at short lags whatever the FDR does, and a violation shows where they part.
#pragma once

#include "analysis/statistics.hpp"
#include "fdr_measurement.hpp"

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace gfdr::verify {

// Lags t_i = (i + 1) stride dt, i < count (lag 0, where both sides vanish, left out).
struct LagGrid {
    double sample_interval = 0.0; // dt
    std::size_t stride = 1, count = 0;
    std::size_t samples(std::size_t i) const { return (i + 1) * stride; }
    double lag(std::size_t i) const { return sample_interval * static_cast<double>(samples(i)); }
};

// Every `spacing_hat` c/g (rounded to whole samples, at least one) up to `max_lag_hat` c/g.
LagGrid lag_grid(double sample_interval, double time_scale, double spacing_hat, double max_lag_hat);

// The largest lag (time units) that both kinds of record reach: the stationary records' length
// and, through the scaling relation (R at t needs the stepped record at t / lambda, lambda =
// 1 +- relative_step, and two samples beyond it for the interpolation), the step records'.
double longest_lag(std::size_t stationary_samples, std::size_t step_samples, double sample_interval,
                   double relative_step, bool scaling = true);

// y at x (in samples) by the cubic through the four samples around it (the first or last four
// at the ends). Exact for cubics; for a smooth record sampled at dt its error is
// O(dt⁴ y''''). Throws std::invalid_argument unless 0 <= x <= size − 1 and size >= 4.
double interpolate_cubic(std::span<const double> y, double x);

struct TimeCurve {
    std::vector<double> value, error;
    std::vector<std::vector<double>> replicates; // delete-one-group, one per group
};

// (C(0) − C(t)) / T_eff on `lags` from the stationary records: each record's C about
// stationary.height.mean (its lag-k sum over its n − k pairs), the records' mean per group
// (record r in group r % groups), T_eff from stationary.effective_temperature (per group, as
// reduce_stationary grouped them). Throws std::invalid_argument unless 2 <= groups <= records
// and every record reaches the largest lag.
TimeCurve fluctuation_in_time(const std::vector<std::vector<double>>& stationary_heights,
                              const StationaryMeasurement& stationary, const LagGrid& lags);

// R(t) on `lags` (times of the unperturbed system) from the step records of each sign, as
// reduce_response reduces them: the initial fluctuation removed by control variates about
// Z_bar, the mean over groups of each group's mean record, R_s(τ) = −(<Z(τ)> − Z_bar) / (M dg);
// through the scaling relation R(t; g) = λ² R_s(t / λ; g, g + dg) (scaling = false: R_s(t)
// itself), interpolated between samples; then the ±dg average. Each replicate is the whole
// reduction without group g (the control variates refitted and Z_bar without it too).
// `stationary_heights`: the stationary side's mean Z per group. `remainder`: relative_step
// times the two signs' half-difference, the chain's bound on what the average leaves.
struct StepInTime {
    TimeCurve average, plus, minus;
    std::vector<double> remainder;
};
StepInTime response_in_time(const Scene& scene, double relative_step,
                            const std::vector<Realization>& plus,
                            const std::vector<Realization>& minus,
                            const std::vector<double>& stationary_heights, std::size_t groups,
                            const LagGrid& lags, bool scaling = true);

// Both curves and their difference R − (C(0) − C)/T on the lags. The difference's error is the
// jackknife of the paired replicates (group g of every kind branches from branch state g: the
// pairing carries the correlation) with the remainder bound in quadrature, as is R's;
// z = difference / error.
struct TimeDomainFdr {
    std::vector<double> lag, lag_hat; // time units; in c/g
    std::vector<double> response, response_error, fluctuation, fluctuation_error;
    std::vector<double> difference, difference_error, z;
    std::vector<std::vector<double>> difference_replicates; // per group, over the lags
};
TimeDomainFdr compare_in_time(const TimeCurve& fluctuation, const StepInTime& response,
                              const LagGrid& lags, double time_scale);

// All of it from the records reduce_fdr reads (its stationary measurement gives T_eff and Z_bar
// per group, and the mean height): lags every `spacing_hat` c/g up to the longest the records
// reach. Throws std::invalid_argument when they reach none.
struct TimeDomainReduction {
    LagGrid lags;
    TimeCurve fluctuation;
    StepInTime response;
    TimeDomainFdr fdr;
};
TimeDomainReduction fdr_in_time(const Scene& scene, const std::vector<Realization>& stationary,
                                const std::vector<Realization>& plus,
                                const std::vector<Realization>& minus,
                                const StationaryMeasurement& measured, double time_scale,
                                double relative_step, std::size_t groups, double spacing_hat);

// The first lag where the two curves part by more than k errors (|z| > k; a NaN z counts), or
// none.
std::optional<std::size_t> parting_lag(const TimeDomainFdr& comparison, double k);

// Hotelling's test (statistics.hpp) that the difference minus `expected` (0 for the FDR) vanishes
// at the lags `which`, with its covariance from the paired replicates (statistical errors only:
// the remainder bound is not in it). None with too few groups for the lags or a covariance it
// cannot invert.
std::optional<analysis::JointTest> joint_time_test(const TimeDomainFdr& comparison,
                                                   const std::vector<std::size_t>& which,
                                                   const std::vector<double>& expected);

} // namespace gfdr::verify
