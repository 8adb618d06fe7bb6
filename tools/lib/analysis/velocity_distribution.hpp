// The scaled centre-of-mass velocity distribution P(C), C = V_z / (2 K̄_COMz/M)^{1/2}
// (Sec. IV A, Fig. vdistrib), as a histogram against the unit Gaussian. Successive samples of a
// time series are correlated, so Poisson errors would be too small: each bin's error is the
// spread of the per-realization densities over realizations. The Gaussian is compared as its
// bin average (erf differences), not its value at the bin centre.
//
// Each realization's C uses its own (2K_COMz,r/M)^{1/2} = <V_z²>_r^{1/2}. Over a long run this is
// the paper's C up to that realization's sampling error in K_COMz; a single global scale would
// instead cancel exactly the dominant noise mode of the mean histogram (realizations differing
// in width) while the spread still contained it, and the χ² came out ~15% low with p-values far
// from uniform in calibration runs (100 seeds: KS distance 0.19 global, 0.09 per realization).
// The per-realization scale counts as one fitted parameter in the χ².
#pragma once

#include "statistics.hpp"

#include <cstddef>
#include <vector>

namespace gfdr::analysis {

struct VelocityHistogramOptions {
    double bin_width = 0.25;      // in C
    double half_range = 5.0;      // bins cover [−half_range, half_range]
    double test_half_range = 3.0; // bins entirely within |C| ≤ this enter the χ²
};

struct VelocityDistribution {
    std::vector<double> bin_low, bin_high;
    std::vector<double> density, density_error; // P(C), mean over realizations, and its error
    std::vector<double> gaussian_density;       // bin average of e^{−C²/2}/√(2π)
    std::vector<double> z_score;
    std::vector<int> used_in_test;
    double velocity_scale = 0.0;   // <V_z²>^{1/2} = (2 K̄_COMz/M)^{1/2}, all realizations
    double fraction_outside = 0.0; // samples with |C| > half_range
    ChiSquareSummary gaussian_test;
};

// velocities: V_z series, one per realization (≥ 2).
VelocityDistribution
scaled_velocity_distribution(const std::vector<std::vector<double>>& velocities,
                             const VelocityHistogramOptions& options = {});

} // namespace gfdr::analysis
