#include "step_response.hpp"

#include "fourier_sum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {

namespace {

// E(θ) = ∫_0^1 (1 − s) e^{−iθs} ds: the weight of an end sample of a piecewise-linear u.
// The closed form 1/(iθ) + (1 − e^{−iθ})/θ² cancels for small θ, so below |θ| = 1 its Taylor
// series Σ (−iθ)^m/(m+2)! is used (20 terms: remainder < 1/22! ≈ 1e-21).
std::complex<double> end_weight(double theta) {
    if (std::abs(theta) <= 1.0) {
        std::complex<double> sum = 0.0;
        std::complex<double> power = 1.0; // (−iθ)^m
        double factorial = 2.0;           // (m+2)!
        for (int m = 0; m < 20; ++m) {
            sum += power / factorial;
            power *= std::complex<double>(0.0, -theta);
            factorial *= static_cast<double>(m + 3);
        }
        return sum;
    }
    const std::complex<double> i_theta(0.0, theta);
    return 1.0 / i_theta + (1.0 - std::exp(-i_theta)) / (theta * theta);
}

// (sin(θ/2)/(θ/2))², the weight of an interior sample (the transform of a hat function).
double interior_weight(double theta) {
    const double x = 0.5 * theta;
    const double sinc = std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
    return sinc * sinc;
}

// Exact ∫ of the piecewise-linear interpolant of n samples against e^{−iωt} on a grid.
class FilonIntegrator {
  public:
    FilonIntegrator(std::size_t n, double dt, const FrequencyGrid& grid)
        : n_(n), dt_(dt), sums_(n, grid.spacing * dt, grid.first_index, grid.count),
          interior_(grid.count), first_(grid.count), last_(grid.count) {
        for (std::size_t j = 0; j < grid.count; ++j) {
            const double omega = grid.omega(j);
            const double theta = omega * dt;
            const std::complex<double> e = end_weight(theta);
            interior_[j] = interior_weight(theta);
            first_[j] = e - interior_[j];
            last_[j] = (std::conj(e) - interior_[j]) *
                       std::polar(1.0, -omega * dt * static_cast<double>(n - 1));
        }
    }

    std::vector<std::complex<double>> integrate(std::span<const double> u) const {
        std::vector<std::complex<double>> f = sums_.evaluate(u);
        for (std::size_t j = 0; j < f.size(); ++j)
            f[j] = dt_ * (interior_[j] * f[j] + first_[j] * u[0] + last_[j] * u[n_ - 1]);
        return f;
    }

  private:
    std::size_t n_;
    double dt_;
    UniformFourierSum sums_;
    std::vector<double> interior_;
    std::vector<std::complex<double>> first_, last_;
};

void check_inputs(const std::vector<std::vector<double>>& heights, const StepResponseOptions& o) {
    if (heights.size() < 2)
        throw std::invalid_argument("step response: need at least 2 realizations for an error "
                                    "bar, got " +
                                    std::to_string(heights.size()));
    if (!(std::isfinite(o.delta_g) && o.delta_g != 0.0))
        throw std::invalid_argument("step response: delta_g must be finite and non-zero");
    if (!(o.total_mass > 0.0 && o.sample_interval > 0.0))
        throw std::invalid_argument("step response: mass and sample interval must be > 0");
    if (o.integration_samples < 2)
        throw std::invalid_argument("step response: need at least 2 integration samples");
    for (const auto& z : heights)
        if (z.size() < o.integration_samples + 2)
            throw std::invalid_argument(
                "step response: a realization has " + std::to_string(z.size()) +
                " samples after the step; need integration samples (" +
                std::to_string(o.integration_samples) + ") + at least 2 for the tail");
}

// Z_∞ of one realization: the mean of its tail window.
double tail_mean(const std::vector<double>& z, std::size_t integration_samples) {
    double sum = 0.0;
    for (std::size_t k = integration_samples; k < z.size(); ++k) sum += z[k];
    return sum / static_cast<double>(z.size() - integration_samples);
}

void mean_and_error(const std::vector<std::vector<double>>& values, std::vector<double>& mean,
                    std::vector<double>& error) {
    const std::size_t count = values.front().size();
    const double r = static_cast<double>(values.size());
    mean.assign(count, 0.0);
    error.assign(count, 0.0);
    for (const auto& v : values)
        for (std::size_t j = 0; j < count; ++j) mean[j] += v[j] / r;
    for (const auto& v : values)
        for (std::size_t j = 0; j < count; ++j) error[j] += (v[j] - mean[j]) * (v[j] - mean[j]);
    for (double& e : error) e = std::sqrt(e / (r - 1.0) / r);
}

} // namespace

std::vector<std::complex<double>> piecewise_linear_fourier_integral(const std::vector<double>& u,
                                                                    double dt,
                                                                    const FrequencyGrid& grid) {
    if (u.size() < 2) throw std::invalid_argument("piecewise_linear_fourier_integral: n < 2");
    return FilonIntegrator(u.size(), dt, grid).integrate(u);
}

FrequencyResponse step_response_spectrum(const std::vector<std::vector<double>>& heights,
                                         const FrequencyGrid& grid, const StepResponseOptions& o) {
    check_inputs(heights, o);
    if (grid.count == 0) throw std::invalid_argument("step response: empty frequency grid");
    const std::size_t n = o.integration_samples;
    const FilonIntegrator integrator(n, o.sample_interval, grid);
    const double force_scale = o.total_mass * o.delta_g;

    std::vector<std::vector<double>> real_parts, imag_parts;
    real_parts.reserve(heights.size());
    imag_parts.reserve(heights.size());
    std::vector<double> u(n);
    for (const auto& z : heights) {
        const double z_infinity = tail_mean(z, n);
        for (std::size_t k = 0; k < n; ++k) u[k] = z[k] - z_infinity;
        const std::vector<std::complex<double>> f = integrator.integrate(u);
        std::vector<double> re(grid.count), im(grid.count);
        for (std::size_t j = 0; j < grid.count; ++j) {
            // M Δg χ = u(0) − iω F, and χ = χ' − iχ''; (1 + θ²/12) undoes the leading
            // interpolation bias (see the header).
            const double omega = grid.omega(j);
            const double theta = omega * o.sample_interval;
            const std::complex<double> chi = (u[0] - std::complex<double>(0.0, omega) * f[j]) *
                                             ((1.0 + theta * theta / 12.0) / force_scale);
            re[j] = chi.real();
            im[j] = -chi.imag();
        }
        real_parts.push_back(std::move(re));
        imag_parts.push_back(std::move(im));
    }

    FrequencyResponse out;
    out.realizations = heights.size();
    out.angular_frequency.resize(grid.count);
    for (std::size_t j = 0; j < grid.count; ++j) out.angular_frequency[j] = grid.omega(j);
    mean_and_error(real_parts, out.real_part, out.real_error);
    mean_and_error(imag_parts, out.imag_part, out.imag_error);
    if (o.keep_per_realization) {
        out.per_realization_real = std::move(real_parts);
        out.per_realization_imag = std::move(imag_parts);
    }
    return out;
}

FrequencyResponse linear_response_by_scaling(const std::vector<std::vector<double>>& heights,
                                             const FrequencyGrid& grid,
                                             const StepResponseOptions& o, double gravity) {
    if (!(std::isfinite(gravity) && gravity > 0.0))
        throw std::invalid_argument("linear_response_by_scaling: gravity must be > 0");
    const double lambda = (gravity + o.delta_g) / gravity;
    if (!(lambda > 0.0))
        throw std::invalid_argument("linear_response_by_scaling: g + Δg must be > 0");
    FrequencyGrid stretched = grid;
    stretched.spacing = grid.spacing * lambda;
    FrequencyResponse r = step_response_spectrum(heights, stretched, o);
    const double lambda_sq = lambda * lambda;
    for (std::size_t j = 0; j < grid.count; ++j) {
        r.angular_frequency[j] = grid.omega(j);
        r.real_part[j] *= lambda_sq;
        r.real_error[j] *= lambda_sq;
        r.imag_part[j] *= lambda_sq;
        r.imag_error[j] *= lambda_sq;
    }
    for (auto* parts : {&r.per_realization_real, &r.per_realization_imag})
        for (auto& values : *parts)
            for (double& v : values) v *= lambda_sq;
    return r;
}

MeanRelaxation mean_relaxation(const std::vector<std::vector<double>>& heights,
                               const StepResponseOptions& o) {
    check_inputs(heights, o);
    std::size_t shortest = heights.front().size();
    for (const auto& z : heights) shortest = std::min(shortest, z.size());
    std::vector<std::vector<double>> relaxations;
    relaxations.reserve(heights.size());
    for (const auto& z : heights) {
        const double z_infinity = tail_mean(z, o.integration_samples);
        std::vector<double> u(shortest);
        for (std::size_t k = 0; k < shortest; ++k) u[k] = z[k] - z_infinity;
        relaxations.push_back(std::move(u));
    }
    MeanRelaxation out;
    out.time.resize(shortest);
    for (std::size_t k = 0; k < shortest; ++k)
        out.time[k] = static_cast<double>(k) * o.sample_interval;
    mean_and_error(relaxations, out.mean, out.standard_error);
    return out;
}

} // namespace gfdr::analysis
