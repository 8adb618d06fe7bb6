// Small statistics for the cases: means over independent realizations and the worst of many
// z-scores (Bonferroni: valid whatever the correlations between the scores).
#pragma once

#include "../check.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace gfdr::verify {

struct MeanError {
    double mean = 0.0, error = 0.0;
};

inline MeanError mean_error(const std::vector<double>& values) {
    const double n = static_cast<double>(values.size());
    double mean = 0.0;
    for (double v : values) mean += v / n;
    double variance = 0.0;
    for (double v : values) variance += (v - mean) * (v - mean) / (n - 1.0);
    return {mean, std::sqrt(variance / n)};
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
