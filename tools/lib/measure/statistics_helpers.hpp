// Small statistics for the cases: means over independent realizations and the worst of many
// z-scores (Bonferroni: valid whatever the correlations between the scores).
#pragma once

#include "check.hpp"

#include "analysis/statistics.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace gfdr::verify {

using analysis::MeanAndError;

// The mean and its standard error. Unlike analysis::mean_and_standard_error it sums v / n term by
// term (the verify cases' numbers were made so) and gives NaN, not an exception, below 2 values.
inline MeanAndError mean_error(const std::vector<double>& values) {
    const double n = static_cast<double>(values.size());
    double mean = 0.0;
    for (double v : values) mean += v / n;
    double variance = 0.0;
    for (double v : values) variance += (v - mean) * (v - mean) / (n - 1.0);
    return {mean, std::sqrt(variance / n), values.size()};
}

// Solves a x = b (a: n x n, row-major) by Gaussian elimination with partial pivoting.
inline std::vector<double> solve_linear(std::vector<double> a, std::vector<double> b) {
    const std::size_t n = b.size();
    for (std::size_t c = 0; c < n; ++c) {
        std::size_t pivot = c;
        for (std::size_t r = c + 1; r < n; ++r)
            if (std::fabs(a[r * n + c]) > std::fabs(a[pivot * n + c])) pivot = r;
        for (std::size_t k = 0; k < n; ++k) std::swap(a[c * n + k], a[pivot * n + k]);
        std::swap(b[c], b[pivot]);
        for (std::size_t r = c + 1; r < n; ++r) {
            const double f = a[r * n + c] / a[c * n + c];
            for (std::size_t k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
            b[r] -= f * b[c];
        }
    }
    std::vector<double> x(n);
    for (std::size_t c = n; c-- > 0;) {
        double sum = b[c];
        for (std::size_t k = c + 1; k < n; ++k) sum -= a[c * n + k] * x[k];
        x[c] = sum / a[c * n + c];
    }
    return x;
}

// Weights w_b such that sum_b w_b y_b is the value at z0 of the least-squares polynomial of
// `degree` in z - z0 fitted to y_b, the averages of a profile over the bins
// [z0 + b h, z0 + (b + 1) h), b < bins. The basis is averaged over each bin as the data are, so
// a polynomial profile of that degree is reproduced exactly (evaluating it at bin centres would
// not be). The weights do not depend on h; z - z0 is scaled to [0, 1] for conditioning.
inline std::vector<double> extrapolation_weights(int bins, int degree) {
    const auto n = static_cast<std::size_t>(degree) + 1, m = static_cast<std::size_t>(bins);
    std::vector<double> basis(m * n); // bin average of u^k, u = (z - z0) / (bins h)
    for (std::size_t b = 0; b < m; ++b)
        for (std::size_t k = 0; k < n; ++k) {
            const double lo = double(b) / double(m), hi = double(b + 1) / double(m);
            const double p = double(k + 1);
            basis[b * n + k] = (std::pow(hi, p) - std::pow(lo, p)) * double(m) / p;
        }
    std::vector<double> normal(n * n, 0.0), unit(n, 0.0);
    for (std::size_t b = 0; b < m; ++b)
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                normal[i * n + j] += basis[b * n + i] * basis[b * n + j];
    unit[0] = 1.0;
    // The intercept is row 0 of (X^T X)^-1 X^T, i.e. X a with (X^T X) a = e_0 (symmetric).
    const std::vector<double> a = solve_linear(normal, unit);
    std::vector<double> weights(m, 0.0);
    for (std::size_t b = 0; b < m; ++b)
        for (std::size_t k = 0; k < n; ++k) weights[b] += basis[b * n + k] * a[k];
    return weights;
}

// The largest |z| of `z_scores` as one check, against the threshold for that many comparisons
// sharing `false_failure_rate` (each error estimated with `dof` degrees of freedom). A NaN or
// infinite score, or none at all, fails the check, power check or not.
inline Check worst_z_check(const std::string& quantity, const std::vector<double>& z_scores,
                           int dof, double false_failure_rate, bool power) {
    double worst = 0.0;
    for (double z : z_scores) {
        if (std::isnan(z)) { // no finite score may replace it: the check must fail
            worst = z;
            break;
        }
        if (std::fabs(z) > std::fabs(worst)) worst = z;
    }
    Check check{quantity, worst,
                1.0,      0.0,
                0.0,      z_threshold(false_failure_rate, static_cast<int>(z_scores.size()), dof),
                power,    "worst of " + std::to_string(z_scores.size()) + " z-scores (Bonferroni)"};
    if (z_scores.empty()) check.measured = std::nan("");
    return check;
}

} // namespace gfdr::verify
