#include "sum_rule.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gfdr::analysis {

double sum_rule_value(double total_mass) {
    return std::numbers::pi / (2.0 * total_mass);
}

TruncatedMoment first_moment(std::span<const double> omega, std::span<const double> f,
                             double cutoff) {
    if (omega.size() != f.size())
        throw std::invalid_argument("first_moment: frequencies and values differ in number");
    TruncatedMoment out;
    double previous_omega = 0.0, previous_value = 0.0;
    for (std::size_t j = 0; j < omega.size() && omega[j] <= cutoff; ++j) {
        if (!(omega[j] > previous_omega))
            throw std::invalid_argument("first_moment: frequencies must be ascending and > 0");
        const double value = omega[j] * f[j];
        out.value += 0.5 * (omega[j] - previous_omega) * (value + previous_value);
        previous_omega = omega[j];
        previous_value = value;
        out.upper = omega[j];
        ++out.nodes;
    }
    if (out.nodes == 0) throw std::invalid_argument("first_moment: no frequency below the cutoff");
    return out;
}

} // namespace gfdr::analysis
