#include "windowed_fdr.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace gfdr::analysis {

double response_window_taper(double x) {
    if (x < 2.0 / 3.0) return 1.0;
    if (x >= 1.0) return 0.0;
    const double c = std::cos(std::numbers::pi / 2.0 * (x - 2.0 / 3.0) * 3.0);
    return c * c;
}

std::vector<double> mean_autocovariance(const std::vector<std::vector<double>>& records,
                                        double mean, std::size_t lags) {
    if (records.empty() || lags == 0)
        throw std::invalid_argument("mean_autocovariance: need records and lags >= 1");
    std::vector<double> out(lags, 0.0);
    std::vector<double> d;
    for (const auto& z : records) {
        if (z.size() < lags)
            throw std::invalid_argument("mean_autocovariance: a record is shorter than the lags");
        d.resize(z.size());
        for (std::size_t t = 0; t < z.size(); ++t) d[t] = z[t] - mean;
        for (std::size_t k = 0; k < lags; ++k) {
            double sum = 0.0;
            for (std::size_t t = 0; t + k < d.size(); ++t) sum += d[t] * d[t + k];
            out[k] += sum / static_cast<double>(d.size() - k);
        }
    }
    for (double& c : out) c /= static_cast<double>(records.size());
    return out;
}

std::vector<double> windowed_fdr_prediction(std::span<const double> c, double dt,
                                            double temperature, double window, double tail,
                                            const FrequencyGrid& grid) {
    if (!(dt > 0.0 && temperature > 0.0 && window >= 2.0 * dt && tail >= dt))
        throw std::invalid_argument("windowed_fdr_prediction: need dt, T > 0, window >= 2 dt, "
                                    "tail >= dt");
    // The estimator's samples: k dt < W integrated, W <= k dt < W + tail averaged for Z_inf.
    auto samples_before = [dt](double t) {
        return static_cast<std::size_t>(std::ceil(t / dt - 1e-9));
    };
    const std::size_t n = samples_before(window), end = samples_before(window + tail);
    if (c.size() < end || end <= n)
        throw std::invalid_argument("windowed_fdr_prediction: autocovariance shorter than "
                                    "window + tail");
    double tail_sum = 0.0;
    for (std::size_t k = n; k < end; ++k) tail_sum += c[k];
    const double c_tail = tail_sum / static_cast<double>(end - n);
    std::vector<double> u(n);
    for (std::size_t k = 0; k < n; ++k)
        u[k] = response_window_taper(static_cast<double>(k) * dt / window) * (c[k] - c_tail);
    const auto f = piecewise_linear_fourier_integral(u, dt, grid);
    std::vector<double> out(grid.count);
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double omega = grid.omega(j), theta = omega * dt;
        out[j] = omega * f[j].real() * (1.0 + theta * theta / 12.0) / temperature;
    }
    return out;
}

} // namespace gfdr::analysis
