// The decay rate of a binned density profile over a height window, from its mean height in the
// window: for n(z) ∝ exp(-λ z) on [a, b] the mean of z - a is 1/λ - W / (exp(λ W) - 1), W = b - a.
// Linear in the density until the last step, so an ensemble-mean profile gives it without the
// bias of fitting ln n(z) to noisy counts.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace gfdr::verify {

// Mean of z - a for an exponential of rate lambda truncated to a window of width w (a decreasing
// function of lambda, w / 2 at lambda = 0).
inline double truncated_exponential_mean(double lambda, double w) {
    const double x = lambda * w;
    if (std::fabs(x) < 1e-6) return w / 2 - lambda * w * w / 12;
    return 1.0 / lambda - w / std::expm1(x);
}

// The rate lambda >= 0 whose truncated mean is mean_above (0 < mean_above < w / 2), by bisection.
inline double truncated_exponential_rate(double mean_above, double w) {
    if (!(mean_above > 0 && mean_above < w / 2))
        throw std::invalid_argument("truncated_exponential_rate: mean outside (0, w/2)");
    double lo = 0.0, hi = 1.0 / mean_above; // the mean is below 1 / lambda for every lambda > 0
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (truncated_exponential_mean(mid, w) > mean_above ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The rate of a profile given as bin densities (bin b spans [b h, (b + 1) h)) over the bins whose
// centres lie in [z_low, z_high]; the window is the union of those bins.
inline double barometric_rate(const std::vector<double>& density, double bin_width, double z_low,
                              double z_high) {
    double weight = 0, moment = 0, first_edge = 0, last_edge = 0;
    bool any = false;
    for (std::size_t b = 0; b < density.size(); ++b) {
        const double centre = (static_cast<double>(b) + 0.5) * bin_width;
        if (centre < z_low || centre > z_high) continue;
        if (!any) first_edge = centre - bin_width / 2;
        any = true;
        last_edge = centre + bin_width / 2;
        weight += density[b];
        moment += density[b] * centre;
    }
    if (!any || !(weight > 0)) return std::nan("");
    return truncated_exponential_rate(moment / weight - first_edge, last_edge - first_edge);
}

} // namespace gfdr::verify
