#include "hard_disk_eos.hpp"

#include <cmath>
#include <numbers>

namespace gfdr::verify {

double hydrostatic_potential(double phi) {
    return std::log(phi) + 1.125 * phi / (1.0 - phi) - 0.875 * std::log1p(-phi) +
           henderson_compressibility(phi);
}

namespace {

// phi with F(phi) = target (F is increasing), by bisection in log phi.
double area_fraction_for(double target, bool ideal_gas) {
    if (ideal_gas) return std::exp(target - 1.0); // F = ln phi + 1 for Z = 1
    double low = -700.0, high = std::log(0.9);
    for (int k = 0; k < 64; ++k) {
        const double mid = 0.5 * (low + high);
        (hydrostatic_potential(std::exp(mid)) < target ? low : high) = mid;
    }
    return std::exp(0.5 * (low + high));
}

// Integral of n(z) over [a, b] by Simpson's rule on a fine grid (n is smooth for z >= 1/2).
double integrate_density(double constant, double beta_mg, double a, double b, bool ideal_gas) {
    const int steps = 16;
    const double h = (b - a) / steps;
    auto density = [&](double z) {
        return 4.0 / std::numbers::pi * area_fraction_for(constant - beta_mg * z, ideal_gas);
    };
    double sum = density(a) + density(b);
    for (int k = 1; k < steps; ++k) sum += (k % 2 ? 4.0 : 2.0) * density(a + k * h);
    return sum * h / 3.0;
}

} // namespace

std::vector<double> hydrostatic_bin_density(double disks_per_width, double temperature,
                                            double gravity, const std::vector<double>& edges,
                                            bool ideal_gas) {
    const double beta_mg = gravity / temperature;
    const double scale = 1.0 / beta_mg;
    // Total disks per unit width for a given constant: integrate from the contact height to
    // 60 scale heights (beyond it, e^-60 of the column).
    auto total = [&](double constant) {
        double sum = 0.0;
        const double top = 0.5 + 60.0 * scale;
        const int pieces = 120;
        for (int k = 0; k < pieces; ++k) {
            const double a = 0.5 + (top - 0.5) * k / pieces,
                         b = 0.5 + (top - 0.5) * (k + 1) / pieces;
            sum += integrate_density(constant, beta_mg, a, b, ideal_gas);
        }
        return sum;
    };
    double low = -700.0, high = hydrostatic_potential(0.85) + beta_mg * 0.5;
    for (int k = 0; k < 64; ++k) {
        const double mid = 0.5 * (low + high);
        (total(mid) < disks_per_width ? low : high) = mid;
    }
    const double constant = 0.5 * (low + high);
    std::vector<double> density;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        const double a = std::max(0.5, edges[k]), b = edges[k + 1];
        density.push_back(b > a ? integrate_density(constant, beta_mg, a, b, ideal_gas) /
                                      (edges[k + 1] - edges[k])
                                : 0.0);
    }
    return density;
}

} // namespace gfdr::verify
