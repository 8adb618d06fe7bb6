#include "fdr_sum_rule.hpp"

#include "analysis/statistics.hpp"

#include <stdexcept>

namespace gfdr::verify {
namespace {

std::vector<double> grid_omegas(const analysis::FrequencyGrid& grid) {
    std::vector<double> omega;
    for (std::size_t j = 0; j < grid.count; ++j) omega.push_back(grid.omega(j));
    return omega;
}

double moment(const std::vector<double>& omega, const std::vector<double>& f, double cutoff) {
    return analysis::first_moment(omega, f, cutoff).value;
}

void finish(MomentEstimate& m) {
    m.error = std::sqrt(analysis::jackknife_variance(m.replicates));
}

} // namespace

MomentEstimate response_moment(const ResponseMeasurement& r, const analysis::FrequencyGrid& grid,
                               double cutoff, double relative_step) {
    if (r.imag_replicates.size() < 2)
        throw std::invalid_argument("response_moment: needs the chain's group replicates");
    if (r.response.imag_part.size() != grid.count)
        throw std::invalid_argument("response_moment: the response is not on the grid");
    const auto omega = grid_omegas(grid);
    MomentEstimate m;
    const auto all = analysis::first_moment(omega, r.response.imag_part, cutoff);
    m.upper = all.upper;
    m.value = all.value;
    for (const auto& replicate : r.imag_replicates)
        m.replicates.push_back(moment(omega, replicate, cutoff));
    finish(m);
    m.systematic = relative_step * 0.5 *
                   std::fabs(moment(omega, r.plus.imag_part, cutoff) -
                             moment(omega, r.minus.imag_part, cutoff));
    return m;
}

MomentEstimate fluctuation_moment(const StationaryMeasurement& s,
                                  const analysis::FrequencyGrid& grid, double cutoff) {
    const auto& periodograms = s.spectrum.per_realization;
    const auto& temperatures = s.effective_temperature;
    const std::size_t groups = periodograms.size();
    if (groups < 2 || temperatures.size() != groups)
        throw std::invalid_argument("fluctuation_moment: needs >= 2 groups, one T_eff each");
    if (grid.first_index + grid.count > s.spectrum.power.size())
        throw std::invalid_argument("fluctuation_moment: the grid extends beyond the spectrum");
    const auto omega = grid_omegas(grid);
    // omega S / (2 T) from every group but `left_out` (none: all of them).
    auto lhs = [&](std::size_t left_out) {
        double t = 0.0, n = 0.0;
        for (std::size_t g = 0; g < groups; ++g)
            if (g != left_out) t += temperatures[g], n += 1.0;
        std::vector<double> out(grid.count, 0.0);
        for (std::size_t j = 0; j < grid.count; ++j) {
            double power = 0.0;
            for (std::size_t g = 0; g < groups; ++g)
                if (g != left_out) power += periodograms[g][grid.first_index + j];
            out[j] = omega[j] * (power / n) / (2.0 * t / n);
        }
        return out;
    };
    MomentEstimate m;
    const auto all = analysis::first_moment(omega, lhs(groups), cutoff);
    m.upper = all.upper;
    m.value = all.value;
    for (std::size_t g = 0; g < groups; ++g) m.replicates.push_back(moment(omega, lhs(g), cutoff));
    finish(m);
    return m;
}

SumRule sum_rule(const StationaryMeasurement& stationary, const ResponseMeasurement& response,
                 const analysis::FrequencyGrid& grid, double time_scale, double total_mass,
                 double relative_step, const std::vector<double>& cutoff_hats) {
    SumRule out{analysis::sum_rule_value(total_mass), {}};
    for (const double hat : cutoff_hats) {
        SumRuleRow row{hat, response_moment(response, grid, hat / time_scale, relative_step),
                       fluctuation_moment(stationary, grid, hat / time_scale), 0.0, 0.0};
        if (row.response.replicates.size() != row.fluctuation.replicates.size())
            throw std::invalid_argument("sum_rule: the two sides have different groups");
        std::vector<double> difference;
        for (std::size_t g = 0; g < row.response.replicates.size(); ++g)
            difference.push_back(row.response.replicates[g] - row.fluctuation.replicates[g]);
        row.difference = row.response.value - row.fluctuation.value;
        row.difference_error = std::hypot(std::sqrt(analysis::jackknife_variance(difference)),
                                          row.response.systematic);
        out.rows.push_back(std::move(row));
    }
    return out;
}

} // namespace gfdr::verify
