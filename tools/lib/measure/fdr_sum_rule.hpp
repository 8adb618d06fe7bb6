// The first-moment sum rule on the FDR chain's outputs (docs/fdr_sum_rule.md): below a cutoff,
// ∫ ω χ'' dω from the chain's ±dg-averaged χ'' (step records) and ∫ ω (ω S / 2 T_eff) dω from
// its stationary spectrum, each with its delete-one-group jackknife (the chain's groups), and
// their difference with the groups paired (group g of every kind branches from branch state g).
// Both sides tend to π / (2M) as the cutoff grows, whatever the FDR does: the response side by
// Newton's law, the fluctuation side identically with T_eff = M <V_z²>. So the response side
// checks the response's normalisation (M Δg) with no temperature in it, and their difference
// below a cutoff measures how much weight a violation of the FDR moves across the cutoff.
#pragma once

#include "analysis/sum_rule.hpp"
#include "fdr_measurement.hpp"

#include <cmath>
#include <vector>

namespace gfdr::verify {

struct MomentEstimate {
    double upper = 0.0;              // the integral's upper limit: the last bin taken (omega)
    double value = 0.0, error = 0.0; // error: delete-one-group jackknife
    // The response's +-dg remainder bound: relative_step times half the difference of the two
    // signs' moments (bound_step_remainder's bound for the integral); 0 on the fluctuation side.
    double systematic = 0.0;
    std::vector<double> replicates; // one per group, that group left out
    double total_error() const { return std::hypot(error, systematic); }
};

// ∫_0^cutoff ω χ'' dω (first_moment's rule on `grid`) of response.response, its error from
// response.imag_replicates. Throws std::invalid_argument without replicates (a sum over bins
// needs their correlation) or when the response is not on `grid`.
MomentEstimate response_moment(const ResponseMeasurement& response,
                               const analysis::FrequencyGrid& grid, double cutoff,
                               double relative_step);

// ∫_0^cutoff ω (ω S / 2 T_eff) dω on `grid`, S and T_eff from the groups of `stationary`
// (compare_fdr's left side: its per-group periodograms, one T_eff each), the jackknife the
// ratio without one group. Throws std::invalid_argument with fewer than 2 groups.
MomentEstimate fluctuation_moment(const StationaryMeasurement& stationary,
                                  const analysis::FrequencyGrid& grid, double cutoff);

// Both sides below one cutoff, and response minus fluctuation with its paired jackknife (and
// the response's remainder bound in quadrature).
struct SumRuleRow {
    double cutoff_hat = 0.0; // omega_hat = omega c/g
    MomentEstimate response, fluctuation;
    double difference = 0.0, difference_error = 0.0;
};
struct SumRule {
    double value = 0.0; // pi / (2M)
    std::vector<SumRuleRow> rows;
};
SumRule sum_rule(const StationaryMeasurement& stationary, const ResponseMeasurement& response,
                 const analysis::FrequencyGrid& grid, double time_scale, double total_mass,
                 double relative_step, const std::vector<double>& cutoff_hats);

} // namespace gfdr::verify
