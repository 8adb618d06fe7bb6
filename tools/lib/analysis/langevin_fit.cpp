#include "langevin_fit.hpp"

#include "gsl_errors.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace gfdr::analysis {

namespace {

struct VectorFree {
    void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixFree {
    void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};
struct WorkspaceFree {
    void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
using Vector = std::unique_ptr<gsl_vector, VectorFree>;
using Matrix = std::unique_ptr<gsl_matrix, MatrixFree>;
using Workspace = std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceFree>;

Vector make_vector(std::size_t n) {
    Vector v(gsl_vector_alloc(n));
    if (!v) throw std::bad_alloc();
    return v;
}

// One data point of a residual: which model (Ŝ, χ̂' or χ̂''), at ω̂, with value and error.
enum class Observable { spectrum, response_real, response_imag };
struct DataPoint {
    Observable observable;
    double omega_hat;
    double value;
    double error;
};

// Model value and its derivatives with respect to (μ̂, Ω̂), with D = (Ω̂² − ω̂²)² + (μ̂ω̂)²:
//   ∂D/∂μ̂ = 2μ̂ω̂²,  ∂D/∂Ω̂ = 4Ω̂(Ω̂² − ω̂²).
void model(Observable o, double mu, double omega0, double w, double& f, double& d_mu,
           double& d_omega0) {
    const double detuning = omega0 * omega0 - w * w;
    const double d = detuning * detuning + mu * mu * w * w;
    const double dd_mu = 2.0 * mu * w * w;
    const double dd_omega0 = 4.0 * omega0 * detuning;
    switch (o) {
    case Observable::spectrum: // μ̂/D
        f = mu / d;
        d_mu = 1.0 / d - mu * dd_mu / (d * d);
        d_omega0 = -mu * dd_omega0 / (d * d);
        break;
    case Observable::response_real: // (Ω̂² − ω̂²)/D
        f = detuning / d;
        d_mu = -detuning * dd_mu / (d * d);
        d_omega0 = 2.0 * omega0 / d - detuning * dd_omega0 / (d * d);
        break;
    case Observable::response_imag: // μ̂ω̂/D
        f = mu * w / d;
        d_mu = w / d - mu * w * dd_mu / (d * d);
        d_omega0 = -mu * w * dd_omega0 / (d * d);
        break;
    }
}

// The least-squares problem in whitened form: minimise |W (model − data)|², where W divides
// by the errors (independent points) or is L^{-1} for a covariance C = L Lᵀ (correlated points).
struct FitProblem {
    std::vector<DataPoint> data;
    std::vector<double> cholesky; // n×n row-major lower factor of C; empty for diagonal errors
};

// v ← W v.
void whiten(const FitProblem& problem, double* v, std::size_t stride) {
    const std::size_t n = problem.data.size();
    if (problem.cholesky.empty()) {
        for (std::size_t i = 0; i < n; ++i) v[i * stride] /= problem.data[i].error;
        return;
    }
    // Forward substitution L w = v.
    for (std::size_t i = 0; i < n; ++i) {
        double sum = v[i * stride];
        for (std::size_t j = 0; j < i; ++j) sum -= problem.cholesky[i * n + j] * v[j * stride];
        v[i * stride] = sum / problem.cholesky[i * n + i];
    }
}

int residuals(const gsl_vector* x, void* params, gsl_vector* f) {
    const auto& problem = *static_cast<const FitProblem*>(params);
    const double mu = gsl_vector_get(x, 0), omega0 = gsl_vector_get(x, 1);
    for (std::size_t i = 0; i < problem.data.size(); ++i) {
        double value = 0.0, d_mu = 0.0, d_omega0 = 0.0;
        model(problem.data[i].observable, mu, omega0, problem.data[i].omega_hat, value, d_mu,
              d_omega0);
        gsl_vector_set(f, i, value - problem.data[i].value);
    }
    whiten(problem, f->data, f->stride);
    return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* params, gsl_matrix* j) {
    const auto& problem = *static_cast<const FitProblem*>(params);
    const double mu = gsl_vector_get(x, 0), omega0 = gsl_vector_get(x, 1);
    for (std::size_t i = 0; i < problem.data.size(); ++i) {
        double value = 0.0, d_mu = 0.0, d_omega0 = 0.0;
        model(problem.data[i].observable, mu, omega0, problem.data[i].omega_hat, value, d_mu,
              d_omega0);
        gsl_matrix_set(j, i, 0, d_mu);
        gsl_matrix_set(j, i, 1, d_omega0);
    }
    whiten(problem, j->data, j->tda);
    whiten(problem, j->data + 1, j->tda);
    return GSL_SUCCESS;
}

double chi_square_at(const FitProblem& problem, double mu, double omega0) {
    std::vector<double> r(problem.data.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
        double value = 0.0, d_mu = 0.0, d_omega0 = 0.0;
        model(problem.data[i].observable, mu, omega0, problem.data[i].omega_hat, value, d_mu,
              d_omega0);
        r[i] = value - problem.data[i].value;
    }
    whiten(problem, r.data(), 1);
    double sum = 0.0;
    for (double v : r) sum += v * v;
    return sum;
}

LangevinFit run_fit(const FitProblem& problem, double omega0_guess, double mu_guess,
                    bool multi_start = true) {
    if (problem.data.size() < 3)
        throw std::invalid_argument("Langevin fit: need at least 3 points with positive errors");
    const GslErrorsAsStatus errors_as_status;
    const std::size_t n = problem.data.size();
    const std::size_t p = 2;

    gsl_multifit_nlinear_parameters parameters = gsl_multifit_nlinear_default_parameters();
    Workspace workspace(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &parameters, n, p));
    if (!workspace) throw std::bad_alloc();
    gsl_multifit_nlinear_fdf fdf;
    fdf.f = residuals;
    fdf.df = jacobian;
    fdf.fvv = nullptr;
    fdf.n = n;
    fdf.p = p;
    fdf.params = const_cast<FitProblem*>(&problem);

    // Starting points: the guess scaled by a small grid, best χ² after the fit wins.
    LangevinFit best;
    best.chi_square = std::numeric_limits<double>::infinity();
    Vector start = make_vector(p);
    const std::vector<double> omega_factors =
        multi_start ? std::vector<double>{0.5, 0.8, 1.0, 1.25, 2.0} : std::vector<double>{1.0};
    const std::vector<double> mu_factors =
        multi_start ? std::vector<double>{0.1, 0.3, 1.0, 3.0, 10.0} : std::vector<double>{1.0};
    for (double omega_factor : omega_factors)
        for (double mu_factor : mu_factors) {
            gsl_vector_set(start.get(), 0, mu_guess * mu_factor);
            gsl_vector_set(start.get(), 1, omega0_guess * omega_factor);
            if (gsl_multifit_nlinear_init(start.get(), &fdf, workspace.get()) != GSL_SUCCESS)
                continue;
            int info = 0;
            const int status = gsl_multifit_nlinear_driver(500, 1e-10, 1e-10, 0.0, nullptr, nullptr,
                                                           &info, workspace.get());
            const gsl_vector* x = gsl_multifit_nlinear_position(workspace.get());
            const double mu = gsl_vector_get(x, 0), omega0 = std::abs(gsl_vector_get(x, 1));
            if (!(std::isfinite(mu) && std::isfinite(omega0))) continue;
            const double chi2 = chi_square_at(problem, mu, omega0);
            if (!(chi2 < best.chi_square)) continue;

            Matrix covariance(gsl_matrix_alloc(p, p));
            if (!covariance) throw std::bad_alloc();
            gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(workspace.get()), 0.0,
                                       covariance.get());
            best.mu_hat = mu;
            best.omega_hat = omega0;
            best.mu_hat_error = std::sqrt(gsl_matrix_get(covariance.get(), 0, 0));
            best.omega_hat_error = std::sqrt(gsl_matrix_get(covariance.get(), 1, 1));
            best.correlation =
                gsl_matrix_get(covariance.get(), 0, 1) / (best.mu_hat_error * best.omega_hat_error);
            // The sign of Ω̂ is arbitrary (only Ω̂² enters): make the correlation refer to |Ω̂|.
            if (gsl_vector_get(x, 1) < 0.0) best.correlation = -best.correlation;
            best.chi_square = chi2;
            best.converged = status == GSL_SUCCESS;
            best.status = gsl_strerror(status);
        }
    best.points = n;
    best.dof = n - p;
    best.reduced_chi_square = best.chi_square / static_cast<double>(best.dof);
    best.p_value = gsl_cdf_chisq_Q(best.chi_square, static_cast<double>(best.dof));
    return best;
}

void add_points(std::vector<DataPoint>& data, Observable o, std::span<const double> omega_hat,
                std::span<const double> value, std::span<const double> error) {
    if (omega_hat.size() != value.size() || value.size() != error.size())
        throw std::invalid_argument("Langevin fit: array lengths differ");
    for (std::size_t i = 0; i < omega_hat.size(); ++i)
        if (std::isfinite(value[i]) && std::isfinite(error[i]) && error[i] > 0.0 &&
            std::isfinite(omega_hat[i]))
            data.push_back({o, omega_hat[i], value[i], error[i]});
}

// Guesses for χ̂ data: χ̂'' peaks near ω̂ ≈ Ω̂ with height ≈ 1/(μ̂Ω̂).
void response_guess(const std::vector<DataPoint>& data, std::size_t first_imag,
                    double& omega0_guess, double& mu_guess) {
    double peak = 0.0, omega_at_peak = 1.0;
    for (std::size_t i = first_imag; i < data.size(); ++i)
        if (data[i].value > peak) {
            peak = data[i].value;
            omega_at_peak = data[i].omega_hat;
        }
    omega0_guess = omega_at_peak > 0.0 ? omega_at_peak : 1.0;
    mu_guess = peak > 0.0 ? 1.0 / (peak * omega0_guess) : omega0_guess;
}

} // namespace

LangevinFit fit_scaled_spectrum(std::span<const double> omega_hat, std::span<const double> s_hat,
                                std::span<const double> s_hat_error) {
    std::vector<DataPoint> data;
    add_points(data, Observable::spectrum, omega_hat, s_hat, s_hat_error);
    // A power is positive; a zero bin (e.g. a constant series) carries no relative error.
    std::erase_if(data, [](const DataPoint& d) { return !(d.value > 0.0); });
    if (data.size() < 3)
        throw std::invalid_argument("fit_scaled_spectrum: need at least 3 usable points");
    // Moment guesses from the model: ∫ Ŝ dω̂/2π (two-sided) = 1/(2Ω̂²), and Ŝ(0) = μ̂/Ω̂⁴. Over
    // the available band only, hence just a starting point.
    double integral = 0.0;
    for (std::size_t i = 1; i < data.size(); ++i)
        integral +=
            0.5 * (data[i].value + data[i - 1].value) * (data[i].omega_hat - data[i - 1].omega_hat);
    integral /= std::numbers::pi; // two-sided ∫ dω̂/2π of an even function
    const double omega0_guess = integral > 0.0 ? std::sqrt(0.5 / integral) : 1.0;
    const double low_value = std::max(data.front().value, 1e-300);
    const double mu_guess = std::max(low_value * std::pow(omega0_guess, 4), 1e-3 * omega0_guess);

    // Pooled relative error r̄ (the same at every frequency for a spectral estimate), then
    // iteratively reweighted fits with σ_k = r̄ Ŝ_model(ω̂_k) until μ̂, Ω̂ settle.
    double relative_sq = 0.0;
    for (const DataPoint& d : data) relative_sq += (d.error / d.value) * (d.error / d.value);
    const double relative = std::sqrt(relative_sq / static_cast<double>(data.size()));
    FitProblem problem{std::move(data), {}};
    LangevinFit fit = run_fit(problem, omega0_guess, mu_guess); // data-weighted start
    for (int iteration = 0; iteration < 20; ++iteration) {
        for (DataPoint& d : problem.data) {
            double value = 0.0, d_mu = 0.0, d_omega0 = 0.0;
            model(Observable::spectrum, fit.mu_hat, fit.omega_hat, d.omega_hat, value, d_mu,
                  d_omega0);
            d.error = relative * value;
        }
        // Start a little off the previous optimum: started exactly on it, LM can only reject
        // steps and never meets its convergence test.
        const LangevinFit next = run_fit(problem, 1.02 * fit.omega_hat, 1.05 * fit.mu_hat, false);
        const bool settled = std::abs(next.mu_hat - fit.mu_hat) < 1e-9 * std::abs(fit.mu_hat) &&
                             std::abs(next.omega_hat - fit.omega_hat) < 1e-9 * fit.omega_hat;
        fit = next;
        if (settled) break;
    }
    return fit;
}

LangevinFit fit_scaled_response(std::span<const double> omega_hat, std::span<const double> chi_real,
                                std::span<const double> chi_real_error,
                                std::span<const double> chi_imag,
                                std::span<const double> chi_imag_error) {
    std::vector<DataPoint> data;
    add_points(data, Observable::response_real, omega_hat, chi_real, chi_real_error);
    const std::size_t real_points = data.size();
    add_points(data, Observable::response_imag, omega_hat, chi_imag, chi_imag_error);
    if (data.size() < 3)
        throw std::invalid_argument("fit_scaled_response: need at least 3 usable points");
    double omega0_guess = 1.0, mu_guess = 1.0;
    response_guess(data, real_points, omega0_guess, mu_guess);
    return run_fit({std::move(data), {}}, omega0_guess, mu_guess);
}

LangevinFit fit_scaled_response_correlated(std::span<const double> omega_hat,
                                           std::span<const double> chi_real,
                                           std::span<const double> chi_imag,
                                           std::span<const double> covariance,
                                           std::size_t realizations) {
    const std::size_t k = omega_hat.size();
    if (chi_real.size() != k || chi_imag.size() != k || covariance.size() != 4 * k * k)
        throw std::invalid_argument("fit_scaled_response_correlated: array sizes do not match");
    const std::size_t n = 2 * k;
    if (realizations < n + 3)
        throw std::invalid_argument(
            "fit_scaled_response_correlated: " + std::to_string(realizations) +
            " realizations cannot determine a " + std::to_string(n) +
            "-point covariance (need > points + 2)");
    FitProblem problem;
    for (std::size_t i = 0; i < k; ++i)
        problem.data.push_back({Observable::response_real, omega_hat[i], chi_real[i],
                                std::sqrt(covariance[i * n + i])});
    for (std::size_t i = 0; i < k; ++i)
        problem.data.push_back({Observable::response_imag, omega_hat[i], chi_imag[i],
                                std::sqrt(covariance[(k + i) * n + k + i])});
    for (const DataPoint& d : problem.data)
        if (!(std::isfinite(d.value) && std::isfinite(d.omega_hat) && d.error > 0.0))
            throw std::invalid_argument(
                "fit_scaled_response_correlated: non-finite data or zero variance");

    // Hartlap et al. (2007): the inverse of a covariance estimated from R samples is biased
    // high by (R − 1)/(R − n − 2); inflating C by that factor unbiases the χ².
    const double hartlap = (static_cast<double>(realizations) - 1.0) /
                           (static_cast<double>(realizations) - static_cast<double>(n) - 2.0);
    problem.cholesky.assign(covariance.begin(), covariance.end());
    for (double& c : problem.cholesky) c *= hartlap;
    gsl_matrix_view view = gsl_matrix_view_array(problem.cholesky.data(), n, n);
    {
        const GslErrorsAsStatus errors_as_status;
        if (gsl_linalg_cholesky_decomp1(&view.matrix) != GSL_SUCCESS)
            throw std::invalid_argument(
                "fit_scaled_response_correlated: covariance is not positive definite");
    }
    // decomp1 leaves L in the lower triangle and Lᵀ in the upper: clear the upper part.
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) problem.cholesky[i * n + j] = 0.0;

    double omega0_guess = 1.0, mu_guess = 1.0;
    response_guess(problem.data, k, omega0_guess, mu_guess);
    return run_fit(problem, omega0_guess, mu_guess);
}

} // namespace gfdr::analysis
