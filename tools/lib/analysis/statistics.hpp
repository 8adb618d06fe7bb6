// Small statistics shared by the estimators: means with standard errors over realizations, and
// the χ² of a set of z-scores whose denominators are themselves estimated from few samples.
//
// A z-score (x − y)/σ̂ with σ̂² from ν-dof estimates is t-distributed, heavier-tailed than the
// normal: E[t²] = ν/(ν−2), Var[t²] = 2ν²(ν−1)/((ν−2)²(ν−4)). Summing K of them and reading the
// p-value off χ²_K would reject too often for small ν, so the sum is matched to a·χ²_f with the
// same mean and variance (Satterthwaite) before taking the tail probability.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace gfdr::analysis {

struct MeanAndError {
    double mean = 0.0;
    double error = 0.0; // the standard error: sample standard deviation / √n
    std::size_t samples = 0;
};
// Needs ≥ 2 values (throws std::invalid_argument otherwise).
MeanAndError mean_and_standard_error(std::span<const double> values);

// Variance of an estimate from its G delete-one-group jackknife replicates x_g:
// (G − 1)/G · Σ (x_g − x̄)². Needs ≥ 2 replicates (throws std::invalid_argument otherwise).
double jackknife_variance(std::span<const double> replicates);

// Covariance matrix (row-major d×d) of the mean of R samples of a d-vector: sample covariance
// / R. samples[r] is the r-th realization's vector (all of length d, R ≥ 2).
std::vector<double> covariance_of_mean(const std::vector<std::vector<double>>& samples);

// The normalized autocorrelation rho(k) = C(k) / C(0), k = 0 .. max_lag, of one stationary
// series about its mean, C(k) = Σ_i (x_i − x̄)(x_{i+k} − x̄) / n (the biased estimator, whose
// rho is positive semidefinite). Needs max_lag < n and a series that is not constant
// (std::invalid_argument otherwise).
std::vector<double> autocorrelation(std::span<const double> series, std::size_t max_lag);

// Bartlett's standard error of rho(lag) estimated from n samples, if the true rho vanishes
// from lag on: √((1 + 2 Σ_{k=1}^{lag−1} rho(k)²) / n), with rho from autocorrelation()
// (its size must exceed lag − 1; std::invalid_argument otherwise). A |rho(lag)| within a few
// of these says the series has forgotten itself after lag samples.
double bartlett_error(std::span<const double> rho, std::size_t lag, std::size_t samples);

// Hotelling's test that k correlated estimates are all zero, with their covariance from G
// delete-one-group jackknife replicates (each a k-vector computed without one group):
//   T² = d^T C⁻¹ d,  C = (G − 1)/G · Σ_g (d_g − d̄)(d_g − d̄)^T,
// and (G − k) / (k (G − 1)) T² ~ F(k, G − k) for Gaussian group means (for a mean over groups
// C is their sample covariance / G exactly). Unlike a sum of z², it carries every correlation
// between the estimates. Needs G > k ≥ 1, finite values and C positive definite with a
// reciprocal condition number above 1e-12 (std::invalid_argument otherwise).
struct JointTest {
    double t_square = 0.0;
    std::size_t points = 0, groups = 0;
    double p_value = 1.0; // P(F(k, G − k) ≥ (G − k) T² / (k (G − 1)))
};
JointTest hotelling_jackknife(std::span<const double> estimate,
                              const std::vector<std::vector<double>>& replicates);

// Welch–Satterthwaite degrees of freedom of σ₁² + σ₂² with ν₁, ν₂-dof estimates.
double welch_satterthwaite_dof(double variance_1, double dof_1, double variance_2, double dof_2);

struct ChiSquareSummary {
    double chi_square = 0.0; // Σ z²
    std::size_t points = 0;  // number of z-scores
    std::size_t fitted_parameters = 0;
    double effective_dof = 0.0; // f of the matched a·χ²_f
    double scale = 1.0;         // a
    double p_value = 1.0;       // P(a·χ²_f ≥ Σ z²)
    double reduced() const;     // Σ z² / (points − fitted_parameters)
};

// z-scores with error-estimate dofs (use +∞ for known errors); each fitted parameter removes one
// term from the reference sum.
ChiSquareSummary chi_square_of_t_scores(std::span<const double> z_scores,
                                        std::span<const double> error_dofs,
                                        std::size_t fitted_parameters = 0);

// P(χ²_dof ≥ x).
double chi_square_upper_tail(double x, double dof);
// Two-sided normal |z| for a false-alarm probability, e.g. 1e-3 → 3.29.
double two_sided_normal_quantile(double false_alarm_probability);

} // namespace gfdr::analysis
