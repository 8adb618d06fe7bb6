// Exact synthetic data for the Langevin oscillator (langevin_closed_form.hpp): the sampled
// (δZ, V) is a Gaussian AR process, x_{n+1} = x* + Φ (x_n − x*) + L ξ_n, with Φ = e^{AΔ} and
// L the Cholesky factor of the full 2×2 covariance of the noise accumulated over one interval,
//   Σ_Δ = (I/M²) ∫_0^Δ φ(s) φ(s)ᵀ ds,  φ(s) = e^{As} (0, 1)ᵀ.
// The two noise components are correlated (Σ_zv ≠ 0); drawing them independently would give the
// wrong spectrum at high frequency. Exact for any Δ: no discretisation error to tolerate.
#pragma once

#include "langevin_closed_form.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gfdr::analysis {

// One sampling interval of the process. Σ_Δ is integrated by Gauss–Legendre quadrature on
// panels short against every rate of the integrand, i.e. to roundoff (its naive twin, the
// stationary identity Σ_Δ = Σ∞ − Φ Σ∞ Φᵀ, cancels badly for small Δ; the tests compare both).
struct ExactUpdate {
    Propagator transition;                              // Φ = e^{AΔ}
    double cov_zz = 0.0, cov_zv = 0.0, cov_vv = 0.0;    // Σ_Δ
    double chol_zz = 0.0, chol_vz = 0.0, chol_vv = 0.0; // L, lower triangular, L Lᵀ = Σ_Δ
};
ExactUpdate exact_update(const LangevinOscillator& oscillator, double sample_interval);

struct PhaseSpaceSeries {
    std::vector<double> height;   // δZ at t_n
    std::vector<double> velocity; // V = dδZ/dt at t_n
};

// n samples of the stationary process, the first drawn from the stationary distribution
// (δZ, V independent Gaussians with variances <δZ²>, <V²>). Seeded GSL mt19937 + ziggurat.
PhaseSpaceSeries simulate_stationary(const LangevinOscillator& oscillator, double sample_interval,
                                     std::size_t samples, std::uint64_t seed);

// A gravity step g → g + Δg at t = 0, i.e. a constant extra force −M Δg: stationary `before`
// dynamics up to the step, `after` dynamics (which may have other Ω, μ, as the paper's
// time-scale argument expects, Eq. (scaling)) from it. Samples 0 .. pre_step_samples−1 lie
// before the step; sample `pre_step_samples` is at the step time, followed by
// post_step_samples − 1 more. Its exact mean is step_response_mean(after, Δg, t).
struct GravityStepExperiment {
    LangevinOscillator before;
    LangevinOscillator after;
    double delta_g = 0.0;
};
PhaseSpaceSeries simulate_gravity_step(const GravityStepExperiment& experiment,
                                       double sample_interval, std::size_t pre_step_samples,
                                       std::size_t post_step_samples, std::uint64_t seed);

// Independent 64-bit seeds for (base seed, realization, named stream), via splitmix64, so that
// realizations and streams never share random numbers whatever order they are generated in.
std::uint64_t stream_seed(std::uint64_t base_seed, std::uint64_t realization, std::uint64_t stream);

} // namespace gfdr::analysis
