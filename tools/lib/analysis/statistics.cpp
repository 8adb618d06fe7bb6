#include "statistics.hpp"

#include "gsl_errors.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_linalg.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {

MeanAndError mean_and_standard_error(std::span<const double> values) {
    if (values.size() < 2)
        throw std::invalid_argument("mean_and_standard_error: need at least 2 values, got " +
                                    std::to_string(values.size()));
    const double n = static_cast<double>(values.size());
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= n;
    double sum_sq = 0.0;
    for (double v : values) sum_sq += (v - mean) * (v - mean);
    return {mean, std::sqrt(sum_sq / (n - 1.0) / n), values.size()};
}

double jackknife_variance(std::span<const double> replicates) {
    if (replicates.size() < 2)
        throw std::invalid_argument("jackknife_variance: need at least 2 replicates, got " +
                                    std::to_string(replicates.size()));
    const double groups = static_cast<double>(replicates.size());
    double mean = 0.0, spread = 0.0;
    for (const double x : replicates) mean += x / groups;
    for (const double x : replicates) spread += (x - mean) * (x - mean);
    return (groups - 1.0) / groups * spread;
}

std::vector<double> covariance_of_mean(const std::vector<std::vector<double>>& samples) {
    if (samples.size() < 2)
        throw std::invalid_argument("covariance_of_mean: need at least 2 samples");
    const std::size_t d = samples.front().size();
    const double r = static_cast<double>(samples.size());
    std::vector<double> mean(d, 0.0);
    for (const auto& s : samples) {
        if (s.size() != d) throw std::invalid_argument("covariance_of_mean: ragged samples");
        for (std::size_t i = 0; i < d; ++i) mean[i] += s[i] / r;
    }
    std::vector<double> c(d * d, 0.0);
    for (const auto& s : samples)
        for (std::size_t i = 0; i < d; ++i) {
            const double di = s[i] - mean[i];
            for (std::size_t j = 0; j <= i; ++j) c[i * d + j] += di * (s[j] - mean[j]);
        }
    for (std::size_t i = 0; i < d; ++i)
        for (std::size_t j = 0; j <= i; ++j) {
            c[i * d + j] /= (r - 1.0) * r;
            c[j * d + i] = c[i * d + j];
        }
    return c;
}

std::vector<double> autocorrelation(std::span<const double> series, std::size_t max_lag) {
    const std::size_t n = series.size();
    if (max_lag >= n)
        throw std::invalid_argument("autocorrelation: max_lag (" + std::to_string(max_lag) +
                                    ") must be below the series length (" + std::to_string(n) +
                                    ")");
    double mean = 0.0;
    for (const double x : series) mean += x / static_cast<double>(n);
    std::vector<double> centred(n);
    for (std::size_t i = 0; i < n; ++i) centred[i] = series[i] - mean;
    std::vector<double> rho(max_lag + 1, 0.0);
    for (std::size_t k = 0; k <= max_lag; ++k)
        for (std::size_t i = 0; i + k < n; ++i) rho[k] += centred[i] * centred[i + k];
    if (!(rho[0] > 0.0)) throw std::invalid_argument("autocorrelation: a constant series");
    for (std::size_t k = max_lag + 1; k-- > 0;) rho[k] /= rho[0];
    return rho;
}

double bartlett_error(std::span<const double> rho, std::size_t lag, std::size_t samples) {
    if (lag == 0 || rho.size() < lag || samples == 0)
        throw std::invalid_argument("bartlett_error: needs rho up to lag - 1 (lag " +
                                    std::to_string(lag) + ", " + std::to_string(rho.size()) +
                                    " values) and samples");
    double sum = 1.0;
    for (std::size_t k = 1; k < lag; ++k) sum += 2.0 * rho[k] * rho[k];
    return std::sqrt(sum / static_cast<double>(samples));
}

JointTest hotelling_jackknife(std::span<const double> estimate,
                              const std::vector<std::vector<double>>& replicates) {
    const std::size_t k = estimate.size(), groups = replicates.size();
    if (k == 0 || groups <= k)
        throw std::invalid_argument("hotelling_jackknife: needs groups (" + std::to_string(groups) +
                                    ") > points (" + std::to_string(k) + ") >= 1");
    auto finite = [](double x) { return std::isfinite(x); };
    if (!std::all_of(estimate.begin(), estimate.end(), finite))
        throw std::invalid_argument("hotelling_jackknife: a non-finite estimate");
    std::vector<double> mean(k, 0.0);
    for (const auto& r : replicates) {
        if (r.size() != k || !std::all_of(r.begin(), r.end(), finite))
            throw std::invalid_argument("hotelling_jackknife: a replicate of another length or "
                                        "not finite");
        for (std::size_t i = 0; i < k; ++i) mean[i] += r[i] / static_cast<double>(groups);
    }
    std::vector<double> covariance(k * k, 0.0), solution(estimate.begin(), estimate.end());
    const double factor = static_cast<double>(groups - 1) / static_cast<double>(groups);
    for (const auto& r : replicates)
        for (std::size_t i = 0; i < k; ++i)
            for (std::size_t j = 0; j < k; ++j)
                covariance[i * k + j] += factor * (r[i] - mean[i]) * (r[j] - mean[j]);
    gsl_matrix_view c = gsl_matrix_view_array(covariance.data(), k, k);
    gsl_vector_view x = gsl_vector_view_array(solution.data(), k);
    const GslErrorsAsStatus errors_as_status;
    double rcond = 0.0;
    gsl_vector* work = gsl_vector_alloc(3 * k);
    int status = gsl_linalg_cholesky_decomp1(&c.matrix);
    if (status == GSL_SUCCESS) status = gsl_linalg_cholesky_rcond(&c.matrix, &rcond, work);
    gsl_vector_free(work);
    // Replicates that span fewer than k directions (to rounding) test nothing in the others.
    if (status != GSL_SUCCESS || !(rcond > 1e-12))
        throw std::invalid_argument("hotelling_jackknife: covariance not positive definite");
    gsl_linalg_cholesky_svx(&c.matrix, &x.vector);
    JointTest test;
    test.points = k;
    test.groups = groups;
    for (std::size_t i = 0; i < k; ++i) test.t_square += estimate[i] * solution[i];
    const double n = static_cast<double>(groups), p = static_cast<double>(k);
    test.p_value = gsl_cdf_fdist_Q((n - p) / (p * (n - 1.0)) * test.t_square, p, n - p);
    return test;
}

double welch_satterthwaite_dof(double v1, double nu1, double v2, double nu2) {
    const double total = v1 + v2;
    const double denominator =
        (std::isinf(nu1) ? 0.0 : v1 * v1 / nu1) + (std::isinf(nu2) ? 0.0 : v2 * v2 / nu2);
    if (denominator == 0.0) return std::numeric_limits<double>::infinity();
    return total * total / denominator;
}

double ChiSquareSummary::reduced() const {
    const double dof = static_cast<double>(points) - static_cast<double>(fitted_parameters);
    return dof > 0.0 ? chi_square / dof : std::numeric_limits<double>::quiet_NaN();
}

namespace {
// Mean and variance of t² for a t distribution with ν dof (ν → ∞: χ²_1, mean 1, variance 2).
// Below ν = 5 the variance is infinite; such few-realization errors are clamped to ν = 5 so
// that the p-value stays finite (and conservative in the wrong direction is then possible:
// callers should not ask for p-values from 2-realization error bars).
void t_square_moments(double nu, double& mean, double& variance) {
    if (std::isinf(nu)) {
        mean = 1.0;
        variance = 2.0;
        return;
    }
    nu = std::max(nu, 5.0);
    mean = nu / (nu - 2.0);
    variance = 2.0 * nu * nu * (nu - 1.0) / ((nu - 2.0) * (nu - 2.0) * (nu - 4.0));
}
} // namespace

ChiSquareSummary chi_square_of_t_scores(std::span<const double> z, std::span<const double> dofs,
                                        std::size_t fitted_parameters) {
    if (z.size() != dofs.size())
        throw std::invalid_argument("chi_square_of_t_scores: z and dof lengths differ");
    ChiSquareSummary out;
    out.points = z.size();
    out.fitted_parameters = fitted_parameters;
    double mean_sum = 0.0, variance_sum = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
        out.chi_square += z[i] * z[i];
        double m = 0.0, v = 0.0;
        t_square_moments(dofs[i], m, v);
        mean_sum += m;
        variance_sum += v;
    }
    const double kept = static_cast<double>(z.size()) - static_cast<double>(fitted_parameters);
    if (kept <= 0.0 || z.empty()) {
        out.p_value = std::numeric_limits<double>::quiet_NaN();
        out.effective_dof = 0.0;
        return out;
    }
    // Each fitted parameter removes one average term from the reference sum.
    const double fraction = kept / static_cast<double>(z.size());
    mean_sum *= fraction;
    variance_sum *= fraction;
    out.scale = variance_sum / (2.0 * mean_sum);
    out.effective_dof = mean_sum / out.scale;
    out.p_value = chi_square_upper_tail(out.chi_square / out.scale, out.effective_dof);
    return out;
}

double chi_square_upper_tail(double x, double dof) {
    return gsl_cdf_chisq_Q(x, dof);
}

double two_sided_normal_quantile(double p) {
    return gsl_cdf_ugaussian_Qinv(0.5 * p);
}

} // namespace gfdr::analysis
