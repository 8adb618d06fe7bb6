// Weighted nonlinear least squares for the paper's two numbers μ̂, Ω̂ (GSL gsl_multifit_nlinear,
// Levenberg–Marquardt trust region), to the scaled spectrum Ŝ(ω̂) = μ̂/D, Eq. (scps), or jointly
// to χ̂'(ω̂), χ̂''(ω̂), Eqs. (scaledchireal), (scaledchiimag). Residuals are whitened by the errors
// (C = diag σ²) or by the Cholesky factor of a full covariance C; the parameter
// errors are the square roots of the diagonal of (Jᵀ C^{-1} J)^{-1} — not rescaled by the reduced
// χ², which is reported so that a poor model shows as reduced χ² ≫ 1 rather than as larger errors.
// The model depends on Ω̂ only through Ω̂², so |Ω̂| is reported. Several starts are tried (a
// grid around a moment-based guess) and the lowest χ² kept, so that a fit does not lock onto the
// wrong side of a resonance.
#pragma once

#include <cstddef>
#include <span>
#include <string>

namespace gfdr::analysis {

struct LangevinFit {
    double mu_hat = 0.0, mu_hat_error = 0.0;
    double omega_hat = 0.0, omega_hat_error = 0.0; // Ω̂
    double correlation = 0.0;                      // corr(μ̂, Ω̂)
    double chi_square = 0.0;
    std::size_t points = 0;
    std::size_t dof = 0; // points − 2
    double reduced_chi_square = 0.0;
    double p_value = 0.0; // P(χ²_dof ≥ χ²), errors taken as exact
    bool converged = false;
    std::string status;
};

// Needs ≥ 3 points with positive finite errors (others are skipped); throws
// std::invalid_argument otherwise.
//
// Spectrum points are weighted by σ_k = r̄ Ŝ_model(ω̂_k), with r̄ the rms relative error of the
// data, iterated to a fixed point: a spectral estimate's relative error is the same at every
// frequency, while a bin's own spread is correlated with its value (periodograms are
// exponential), so weighting by it favours low bins and biased μ̂ by −10% (12σ) for 16
// single-segment realizations. With model weights the estimating equation has zero mean at the
// truth.
LangevinFit fit_scaled_spectrum(std::span<const double> omega_hat, std::span<const double> s_hat,
                                std::span<const double> s_hat_error);

// Joint fit treating all points as independent. χ̂' errors are in fact strongly correlated
// across frequencies (step_response.hpp), which makes these parameter errors too small (by
// ~40% for Ω̂ in the tests): prefer the correlated fit below when realizations allow.
LangevinFit fit_scaled_response(std::span<const double> omega_hat, std::span<const double> chi_real,
                                std::span<const double> chi_real_error,
                                std::span<const double> chi_imag,
                                std::span<const double> chi_imag_error);

// Generalised least squares with the full covariance (row-major 2K×2K, of the stacked vector
// (χ̂'_0 .. χ̂'_{K−1}, χ̂''_0 .. χ̂''_{K−1})) estimated from `realizations` realizations, with
// the Hartlap factor (R − 1)/(R − 2K − 2) that unbiases its inverse. Needs R > 2K + 2.
LangevinFit fit_scaled_response_correlated(std::span<const double> omega_hat,
                                           std::span<const double> chi_real,
                                           std::span<const double> chi_imag,
                                           std::span<const double> covariance,
                                           std::size_t realizations);

} // namespace gfdr::analysis
