// The fluctuation–dissipation relation with an effective temperature, Eq. (fdt):
//   ω S(ω) / (2 k_B T_eff) = χ''(ω),   T_eff = 2 K̄_COMz / k_B = M <V_z²> / k_B   (k_B = 1).
// The left side comes from stationary runs (S and T_eff from the same realizations: its error is
// a delete-one-realization jackknife, which carries their correlation), the right side from
// gravity-step runs (independent realizations). Per frequency z = (lhs − rhs)/√(σ_l² + σ_r²),
// with Welch–Satterthwaite dofs; over a band, Σ z² against the matched χ² (statistics.hpp).
//
// Treating the z's of a band as independent needs bins further apart than both estimates'
// resolutions: the spectrum's (one bin; two for Hann) and the response's, 2π/(λ T_int) for an
// integration time T_int (step_response.hpp). `band_stride` chooses the stride accordingly.
#pragma once

#include "statistics.hpp"
#include "step_response.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace gfdr::analysis {

struct SpectrumEstimate;

struct FdrComparison {
    std::vector<double> angular_frequency;
    std::vector<double> lhs, lhs_error; // ω S / (2 T_eff)
    std::vector<double> rhs, rhs_error; // χ''
    std::vector<double> z_score;
    std::vector<double> dof; // Welch–Satterthwaite dof of the combined error
    double effective_temperature = 0.0;
};

// `spectrum` must keep its per-realization periodograms, paired with the per-realization
// T_eff,r = M <V_z²>_r; `response` must lie on spectrum bins grid.first_index + i (same ω).
// `response_error_dof`: the dofs of the response's error estimate (realizations − 1 for one
// estimate from independent realizations).
FdrComparison compare_fdr(const SpectrumEstimate& spectrum,
                          std::span<const double> effective_temperature_per_realization,
                          const FrequencyResponse& response, const FrequencyGrid& grid,
                          double response_error_dof);

// Fills z_score and dof from lhs, rhs and their errors, with lhs_dof and rhs_dof the dofs of
// the two error estimates (what compare_fdr does; for another left side, e.g. windowed_fdr).
void score_fdr(FdrComparison& fdr, double lhs_dof, double rhs_dof);

// Smallest stride (in bins of spacing Δω) so that chosen bins are ≥ both resolutions apart.
std::size_t band_stride(double bin_spacing, std::size_t spectrum_stride,
                        double response_resolution);

// Σ z² over every `stride`-th bin with ω in [omega_low, omega_high] (starting at the first such
// bin); `used` (if given) is set to 1 for the bins that entered, 0 otherwise.
ChiSquareSummary fdr_band_statistic(const FdrComparison& fdr, double omega_low, double omega_high,
                                    std::size_t stride, std::vector<int>* used = nullptr);

// The temperature that makes the FDR hold over a band: lhs = κ rhs, κ minimising
//   χ²(κ) = Σ (lhs − κ rhs)² / (σ_l² + κ² σ_r²)
// over the bins fdr_band_statistic takes, so that for a left side computed with temperature T,
// T_FDR = κ T. Errors in both variables: the plain weighted regression Σ w lhs rhs / Σ w rhs²
// (weights iterated) is pulled towards 0 by the noise in rhs (by half on a noisy preview). A
// single number over the band: a wrong temperature shifts every bin the same way, which the
// band's χ² dilutes among noisy bins. `error` (linearised, 1/√(Σ w rhs²)) treats the bins'
// errors as independent.
struct FdrScale {
    double ratio = 1.0, error = 0.0;
    std::vector<std::size_t> bins; // the bins of the fit
};
FdrScale fit_fdr_scale(const FdrComparison& fdr, double omega_low, double omega_high,
                       std::size_t stride);

// The fit's error when the left side's errors are correlated across bins (one temperature and
// one autocovariance behind every bin): the left side's part from its delete-one-group jackknife
// replicates `lhs_replicates` (same bins as fdr.lhs; each refitted), the right side's from its
// independent bins.
double fdr_scale_error(const FdrComparison& fdr, const FdrScale& fit,
                       const std::vector<std::vector<double>>& lhs_replicates);

// The fit's error from delete-one-group replicates of both sides, replicate g of each leaving
// out group g (each pair refitted with the bins and errors of `fit`): it carries the
// correlations between the bins of either side and between the sides, which the linearised
// error and fdr_scale_error's right-side part take as absent. A response estimated through a
// tapered window has bins anti-correlated at the band's stride (about -0.1 to -0.3 next to the
// peak of verify r1_equilibrium), so the independent-bin error overstates the fit's spread.
double fdr_scale_jackknife_error(const FdrComparison& fdr, const FdrScale& fit,
                                 const std::vector<std::vector<double>>& lhs_replicates,
                                 const std::vector<std::vector<double>>& rhs_replicates);

} // namespace gfdr::analysis
