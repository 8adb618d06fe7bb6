// Frequency response from a gravity step g → g + Δg at t = 0 (a constant force −M Δg on the
// centre of mass), Sec. IV C. With χ(t; g, g+Δg) = −(d<δZ>_t/dt)/(M Δg), Eq. (chideltag), and
// u(t) = Z(t) − Z_∞, integration by parts of its Fourier transform gives
//   M Δg χ(ω) = u(0) − iω ∫_0^∞ u(t) e^{−iωt} dt,
//   χ'(ω)  = [u(0) − ω ∫ u sin ωt dt]/(M Δg),   χ''(ω) = ω ∫ u cos ωt dt /(M Δg),
// so the noisy record is integrated, never differentiated. The reference height cancels (only
// Z − Z_∞ enters), so no pre-step data are needed. u is taken piecewise linear between samples
// and integrated exactly against e^{−iωt} (Filon): no error from the oscillating factor at any
// θ = ωΔ. What remains is the interpolation of a smooth u: F_exact − F_lin ≈ (Δ²/12) ∫ u''
// e^{−iωt}, which after integrating by parts turns into χ_exact ≈ χ_lin (1 + θ²/12) plus a term
// ∝ V(0) whose mean is zero. That factor is applied, leaving O(θ⁴) (tested: < 1e-3 relative at
// θ ≤ 0.9); keep θ ≲ 1 in the band. The integral stops at the start of the tail window from
// which Z_∞ is taken, which must lie where the relaxation is over (truncation bias ∝ |u| there).
//
// Everything is linear in the data, so χ of the ensemble mean equals the mean of the
// per-realization χ; the standard errors are the spread of those over realizations.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace gfdr::analysis {

// ω_i = spacing · (first_index + i), i = 0 .. count−1 (typically spectrum bins).
struct FrequencyGrid {
    double spacing = 0.0;
    std::size_t first_index = 0;
    std::size_t count = 0;
    double omega(std::size_t i) const { return spacing * static_cast<double>(first_index + i); }
};

struct StepResponseOptions {
    double sample_interval = 1.0; // Δ
    double total_mass = 1.0;      // M
    double delta_g = 0.0;         // Δg (the force is −M Δg); must be ≠ 0
    // Samples from the step (sample 0 = step time) over which u is integrated; the remaining
    // samples form the tail window whose mean is Z_∞. Needs ≥ 2 here and ≥ 2 in the tail.
    std::size_t integration_samples = 0;
    // Keep each realization's χ', χ'' (for covariances across frequencies, e.g. for fits).
    bool keep_per_realization = false;
};

struct FrequencyResponse {
    std::vector<double> angular_frequency;
    std::vector<double> real_part, real_error; // χ'
    std::vector<double> imag_part, imag_error; // χ''
    std::size_t realizations = 0;
    // [realization][frequency], if kept. χ' errors are strongly correlated across frequencies
    // (u(0) = Z(0) − Z_∞ enters every χ'(ω)): a fit to χ' needs their covariance.
    std::vector<std::vector<double>> per_realization_real, per_realization_imag;
};

// χ(ω; g, g+Δg) on `grid` from heights Z(t_step + kΔ), one vector per realization (≥ 2).
FrequencyResponse step_response_spectrum(const std::vector<std::vector<double>>& heights_from_step,
                                         const FrequencyGrid& grid,
                                         const StepResponseOptions& options);

// The Δg → 0 estimate by the scaling relation, Eq. (chi-scaled):
//   χ(ω; g) = λ² χ(λω; g, g+Δg),  λ = (g + Δg)/g,
// i.e. the measured step response evaluated at λω (no interpolation: the transform is exact at
// any frequency). Errors scale by λ² as well.
FrequencyResponse
linear_response_by_scaling(const std::vector<std::vector<double>>& heights_from_step,
                           const FrequencyGrid& grid, const StepResponseOptions& options,
                           double gravity);

// The mean relaxation <Z>_t − Z_∞ with its standard error, t = kΔ from the step, for all
// samples of the shortest realization (Z_∞ from each realization's tail window).
struct MeanRelaxation {
    std::vector<double> time;
    std::vector<double> mean;
    std::vector<double> standard_error;
};
MeanRelaxation mean_relaxation(const std::vector<std::vector<double>>& heights_from_step,
                               const StepResponseOptions& options);

// ∫_0^{(n−1)Δ} u(t) e^{−iωt} dt for the piecewise-linear interpolant of u_k, at the frequencies
// of `grid`, using the chirp-z Fourier sums. Exposed for tests.
std::vector<std::complex<double>> piecewise_linear_fourier_integral(const std::vector<double>& u,
                                                                    double sample_interval,
                                                                    const FrequencyGrid& grid);

} // namespace gfdr::analysis
