// Closed forms of the paper's Langevin oscillator for the centre-of-mass height (Sec. III,
// Appendix B of Wakou & Isobe):
//   d²δZ/dt² = −Ω² δZ − μ dδZ/dt + R(t)/M,   <R(t) R(t')> = I δ(t − t'),   I = 4 M μ K_COMz,
// with K_COMz = M <V_z²>/2. These are the oracles the estimators are tested against.
#pragma once

namespace gfdr::analysis {

// What the Langevin equation needs: Ω, μ, M and the centre-of-mass z kinetic energy K_COMz
// (which fixes the noise intensity through I = 4 M μ K_COMz, Eq. (intensity)).
struct LangevinOscillator {
    double angular_frequency = 1.0;  // Ω
    double friction = 1.0;           // μ
    double total_mass = 1.0;         // M = N m
    double com_kinetic_energy = 0.5; // K_COMz = M <V²>/2; T_eff = 2 K_COMz (k_B = 1)
};

// Throws std::invalid_argument unless Ω > 0, μ > 0, M > 0, K_COMz > 0 (all finite).
void validate(const LangevinOscillator& oscillator);

// <V²> = 2 K_COMz / M and <δZ²> = <V²>/Ω² in the stationary state.
double velocity_variance(const LangevinOscillator& oscillator);
double height_variance(const LangevinOscillator& oscillator);
// Intensity of R/M (velocity noise): I/M² = 4 μ K_COMz / M.
double velocity_noise_intensity(const LangevinOscillator& oscillator);

// e^{At} for A = [[0, 1], [−Ω², −μ]] acting on (δZ, V), t ≥ 0. Written as
// e^{−μt/2} [c(t) 1 + s(t) (A + μ/2)], with c = cos ω0 t, s = sin(ω0 t)/ω0 (underdamped),
// cosh/sinh (overdamped) or 1, t (critical); evaluated without overflow or cancellation.
struct Propagator {
    double zz, zv, vz, vv;
};
Propagator propagator(const LangevinOscillator& oscillator, double t);

// G(t) = e^{−μt/2} sin(ω0 t)/ω0 (Eq. (gt)); the response function in time is χ(t) = G(t)/M.
double green_function(const LangevinOscillator& oscillator, double t);

// <δZ(0) δZ(t)>_st = <δZ²> [e^{At}]_zz(|t|).
double height_autocovariance(const LangevinOscillator& oscillator, double t);

// Eq. (powerspectrum): S(ω) = (4 μ K_COMz / M) / ((Ω² − ω²)² + (μω)²), two-sided.
double power_spectrum(const LangevinOscillator& oscillator, double omega);
// Eqs. (chi'), (chi"): χ(ω) = χ'(ω) − i χ''(ω) = 1/(M (Ω² − ω² + iμω)).
double response_real(const LangevinOscillator& oscillator, double omega);
double response_imag(const LangevinOscillator& oscillator, double omega);

// Mean height deviation after a constant extra force −M Δg switched on at t = 0, starting from
// the stationary state (mean 0) of any earlier dynamics; `after` is the dynamics for t > 0:
//   <δZ>_t = −(Δg/Ω²) (1 − [e^{At}]_zz(t)),  so −d<δZ>_t/dt /(M Δg) = G(t)/M.
double step_response_mean(const LangevinOscillator& after, double delta_g, double t);

// The paper's scaled forms, Eqs. (scps), (scaledchireal), (scaledchiimag), with ω̂ = ωc/g:
//   Ŝ = μ̂ / D,  χ̂' = (Ω̂² − ω̂²)/D,  χ̂'' = μ̂ω̂/D,  D = (Ω̂² − ω̂²)² + (μ̂ω̂)².
double scaled_power_spectrum(double mu_hat, double omega_hat_0, double omega_hat);
double scaled_response_real(double mu_hat, double omega_hat_0, double omega_hat);
double scaled_response_imag(double mu_hat, double omega_hat_0, double omega_hat);

} // namespace gfdr::analysis
