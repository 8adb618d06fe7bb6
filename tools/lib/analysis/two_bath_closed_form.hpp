// Closed forms of the two-bath model (shared notes, two_bath_fdr.md): the observed coordinate x
// (mass M, the centre-of-mass height) is tied by springs k_i to hidden modes y_i, each with its
// own friction and its own bath,
//   M ẍ  = −K_x x − γ_x ẋ + Σ k_i (y_i − x) + ξ_x + F(t),      <ξ_x ξ_x> = 2 γ_x T_x δ
//   m_i ÿ_i = −K_i y_i − γ_i ẏ_i − k_i (y_i − x) + ξ_i,         <ξ_i ξ_i> = 2 γ_i T_i δ,
// F the external force on x (a gravity step: F = −M Δg θ(t)). The note's model has one hidden
// mode; a second, slow one is the same construction. With all temperatures equal the FDR holds
// at T; otherwise ω S / (2 T χ'') is a frequency-dependent mean of the T_b / T with weights
// w_b = γ_b |χ_xb|² (which bath drives x at that ω). The oracles of the known-answer tests.
#pragma once

#include <cstddef>
#include <vector>

namespace gfdr::analysis {

struct HiddenMode {
    double mass = 1.0;
    double stiffness = 1.0; // K_i, to the ground
    double coupling = 0.0;  // k_i, the spring to x
    double friction = 1.0;  // γ_i
    double temperature = 1.0;
};

struct TwoBathModel {
    double mass = 1.0;      // M
    double stiffness = 1.0; // K_x
    double friction = 1.0;  // γ_x
    double temperature = 1.0;
    std::vector<HiddenMode> hidden;
};

// Throws std::invalid_argument unless masses, frictions and temperatures are > 0, stiffnesses
// and couplings >= 0, and the potential is confining (K_x + Σ k_i²/(K_i + k_i) ... > 0).
void validate(const TwoBathModel& model);

// The same model at gravity λ g under the paper's scaling (every time scale ∝ 1/g): every rate
// λ times faster, stiffnesses λ², frictions λ, masses and temperatures unchanged. Its response
// is then χ(ω; λg) = χ(ω/λ; g) / λ², the scaling relation the estimator assumes.
TwoBathModel at_gravity_ratio(const TwoBathModel& model, double lambda);

// χ_xx(ω) = χ' − i χ'' (the project's convention, e^{−iωt}): the response of x to F.
struct ComplexResponse {
    double real = 0.0, imag = 0.0; // χ', χ''
};
ComplexResponse two_bath_response(const TwoBathModel& model, double omega);

// S_x(ω) = 2 γ_x T_x |χ_xx|² + Σ 2 γ_i T_i |χ_xi|², two-sided (spectrum.hpp's convention).
double two_bath_spectrum(const TwoBathModel& model, double omega);

// The stationary covariance of (x, y_1.., ẋ, ẏ_1..), row-major (2n)², from the Lyapunov equation
// A C + C Aᵀ + B Bᵀ = 0 of the drift A and noise B.
std::vector<double> two_bath_covariance(const TwoBathModel& model);

// T_eff = M <ẋ²> (the paper's 2 K_COMz).
double two_bath_effective_temperature(const TwoBathModel& model);

// ω S_x / (2 T χ''_xx): the FDR's temperature at ω in units of T.
double two_bath_fdr_ratio(const TwoBathModel& model, double omega, double temperature);

// The parts below `cutoff` of the sum rule's two sides (sum_rule.hpp): ∫_0^cutoff ω χ''_xx dω,
// which tends to π / (2M), and ∫_0^cutoff ω (ω S_x / 2T) dω, which tends to π <ẋ²> / (2T), both
// as γ_x / (M² cutoff) (times T_x / T for the second): the large-ω tails χ'' → γ_x / (M² ω³),
// S → 2 γ_x T_x / (M² ω⁴). Adaptive quadrature (GSL QAG) on 256 equal pieces, relative accuracy
// 1e-10 each: the peaks are narrow against the cutoffs of interest. Throws std::invalid_argument
// unless cutoff > 0 and temperature > 0.
double two_bath_response_moment(const TwoBathModel& model, double cutoff);
double two_bath_fluctuation_moment(const TwoBathModel& model, double temperature, double cutoff);

// <x(0) x(t)> at t = k dt, k = 0 .. count − 1: [e^{At} C]_xx.
std::vector<double> two_bath_autocovariance(const TwoBathModel& model, double dt,
                                            std::size_t count);

// <x>_t after a constant force F on x from t = 0, from a stationary state of mean 0 (of any
// earlier dynamics), `after` the dynamics for t > 0, at t = k dt, k = 0 .. count − 1:
// [(1 − e^{At}) s_F]_x, s_F the equilibrium under F.
std::vector<double> two_bath_step_mean(const TwoBathModel& after, double force, double dt,
                                       std::size_t count);

} // namespace gfdr::analysis
