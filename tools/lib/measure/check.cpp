#include "check.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>

namespace gfdr::verify {

double Check::z() const {
    const double sigma = std::sqrt(error * error + systematic * systematic);
    if (sigma == 0.0) // an exact (yes/no) check
        return measured == expected ? 0.0 : std::copysign(INFINITY, measured - expected);
    return (measured - expected) / sigma;
}

bool Check::finite() const {
    return std::isfinite(measured) && std::isfinite(error) && std::isfinite(expected) &&
           std::isfinite(systematic) && std::isfinite(threshold);
}

double z_threshold(double false_failure_rate, int checks, int dof) {
    const double tail = false_failure_rate / (2.0 * std::max(1, checks));
    return dof > 0 ? gsl_cdf_tdist_Qinv(tail, dof) : gsl_cdf_ugaussian_Qinv(tail);
}

bool all_passed(const CaseResult& result) {
    for (const Check& check : result.checks)
        if (!check.passed()) return false;
    return !result.checks.empty();
}

} // namespace gfdr::verify
