#include "velocity_distribution.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {
namespace {

void require_valid_input(const std::vector<std::vector<double>>& velocities,
                         const VelocityHistogramOptions& o) {
    if (velocities.size() < 2)
        throw std::invalid_argument("velocity distribution: need at least 2 realizations, got " +
                                    std::to_string(velocities.size()));
    if (!(o.bin_width > 0.0 && o.half_range > o.bin_width))
        throw std::invalid_argument("velocity distribution: bad bin width or range");
}

// <V²>_r^{1/2} per realization (the scale of its C), and the mean of <V²>_r over realizations
// (each weighted equally, as T_eff): the reported scale.
struct RealizationScales {
    std::vector<double> per_realization;
    double second_moment = 0.0;
};

RealizationScales realization_scales(const std::vector<std::vector<double>>& velocities) {
    RealizationScales scales;
    for (const auto& v : velocities) {
        if (v.empty()) throw std::invalid_argument("velocity distribution: empty realization");
        double sum = 0.0;
        for (double x : v) sum += x * x;
        const double m2 = sum / static_cast<double>(v.size());
        if (!(m2 > 0.0))
            throw std::invalid_argument("velocity distribution: zero velocity variance");
        scales.per_realization.push_back(std::sqrt(m2));
        scales.second_moment += m2;
    }
    scales.second_moment /= static_cast<double>(velocities.size());
    return scales;
}

// The bins, symmetric about C = 0, and the unit Gaussian's average over each.
void lay_out_bins(VelocityDistribution& out, std::size_t bins, double low, double bin_width) {
    out.bin_low.resize(bins);
    out.bin_high.resize(bins);
    out.gaussian_density.resize(bins);
    for (std::size_t b = 0; b < bins; ++b) {
        out.bin_low[b] = low + static_cast<double>(b) * bin_width;
        out.bin_high[b] = out.bin_low[b] + bin_width;
        const double p = 0.5 * (std::erf(out.bin_high[b] / std::numbers::sqrt2) -
                                std::erf(out.bin_low[b] / std::numbers::sqrt2));
        out.gaussian_density[b] = p / bin_width;
    }
}

// Each realization's histogram of C as a density; samples beyond the bins are counted apart
// (out.fraction_outside).
std::vector<std::vector<double>>
realization_densities(VelocityDistribution& out, const std::vector<std::vector<double>>& velocities,
                      const std::vector<double>& scale, std::size_t bins, double low,
                      double bin_width) {
    std::vector<std::vector<double>> densities;
    std::size_t outside = 0, total = 0;
    for (std::size_t r = 0; r < velocities.size(); ++r) {
        const auto& v = velocities[r];
        std::vector<double> counts(bins, 0.0);
        for (double x : v) {
            const double c = x / scale[r];
            const double position = (c - low) / bin_width;
            if (position >= 0.0 && position < static_cast<double>(bins))
                counts[static_cast<std::size_t>(position)] += 1.0;
            else
                ++outside;
        }
        total += v.size();
        for (double& n : counts) n /= static_cast<double>(v.size()) * bin_width;
        densities.push_back(std::move(counts));
    }
    out.fraction_outside = static_cast<double>(outside) / static_cast<double>(total);
    return densities;
}

// The mean density over realizations and its standard error from their spread.
void average_over_realizations(VelocityDistribution& out,
                               const std::vector<std::vector<double>>& densities,
                               std::size_t bins) {
    const double r = static_cast<double>(densities.size());
    out.density.assign(bins, 0.0);
    out.density_error.assign(bins, 0.0);
    for (const auto& d : densities)
        for (std::size_t b = 0; b < bins; ++b) out.density[b] += d[b] / r;
    for (const auto& d : densities)
        for (std::size_t b = 0; b < bins; ++b)
            out.density_error[b] += (d[b] - out.density[b]) * (d[b] - out.density[b]);
    for (double& e : out.density_error) e = std::sqrt(e / (r - 1.0) / r);
}

// Each bin's z-score against the Gaussian; those within the test range with an error enter
// the χ² (one fitted parameter: the per-realization scale).
void test_against_gaussian(VelocityDistribution& out, std::size_t realizations,
                           double test_half_range) {
    const std::size_t bins = out.density.size();
    const double r = static_cast<double>(realizations);
    out.z_score.resize(bins);
    out.used_in_test.assign(bins, 0);
    std::vector<double> z, dofs;
    for (std::size_t b = 0; b < bins; ++b) {
        out.z_score[b] = (out.density[b] - out.gaussian_density[b]) / out.density_error[b];
        const bool inside = out.bin_low[b] >= -test_half_range - 1e-12 &&
                            out.bin_high[b] <= test_half_range + 1e-12;
        if (inside && out.density_error[b] > 0.0 && std::isfinite(out.z_score[b])) {
            out.used_in_test[b] = 1;
            z.push_back(out.z_score[b]);
            dofs.push_back(r - 1.0);
        }
    }
    out.gaussian_test = chi_square_of_t_scores(z, dofs, 1);
}

} // namespace

VelocityDistribution
scaled_velocity_distribution(const std::vector<std::vector<double>>& velocities,
                             const VelocityHistogramOptions& o) {
    require_valid_input(velocities, o);
    const RealizationScales scales = realization_scales(velocities);
    VelocityDistribution out;
    out.velocity_scale = std::sqrt(scales.second_moment);
    const std::size_t bins =
        static_cast<std::size_t>(std::llround(2.0 * o.half_range / o.bin_width));
    const double low = -0.5 * static_cast<double>(bins) * o.bin_width;
    lay_out_bins(out, bins, low, o.bin_width);
    const auto densities =
        realization_densities(out, velocities, scales.per_realization, bins, low, o.bin_width);
    average_over_realizations(out, densities, bins);
    test_against_gaussian(out, velocities.size(), o.test_half_range);
    return out;
}

} // namespace gfdr::analysis
