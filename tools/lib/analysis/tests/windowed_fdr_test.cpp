// The FDR seen through the response window (windowed_fdr.hpp), on the Langevin oscillator's
// closed forms: a long window gives χ'' itself; a window as short as the decay gives exactly
// what step_response_spectrum measures on the equilibrium relaxation, and differs from χ''.
#include "analysis/langevin_closed_form.hpp"
#include "analysis/step_response.hpp"
#include "analysis/windowed_fdr.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gfdr::analysis {
namespace {

// Ω = 1, μ = 0.2: quality factor 5, amplitude decay time 2/μ = 10. M = 1, K_COMz = 1/2: T = 1.
const LangevinOscillator oscillator{1.0, 0.2, 1.0, 0.5};
constexpr double dt = 0.05, temperature = 1.0;
const FrequencyGrid grid{0.02, 10, 100}; // ω from 0.2 to 2.18

std::vector<double> autocovariance(double until) {
    std::vector<double> c;
    for (std::size_t k = 0; static_cast<double>(k) * dt < until; ++k)
        c.push_back(height_autocovariance(oscillator, static_cast<double>(k) * dt));
    return c;
}

TEST(WindowedFdr, LongWindowGivesChiDoublePrime) {
    const auto c = autocovariance(260.0);
    const auto predicted = windowed_fdr_prediction(c, dt, temperature, 200.0, 50.0, grid);
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double exact = response_imag(oscillator, grid.omega(j));
        EXPECT_NEAR(predicted[j], exact, 1e-4 * std::fabs(exact) + 1e-6) << grid.omega(j);
    }
}

TEST(WindowedFdr, ShortWindowIsWhatTheEstimatorMeasures) {
    const double window = 8.0, tail = 4.0, delta_g = 0.3;
    const auto c = autocovariance(window + tail + 1.0);
    // The mean relaxation the FDR predicts after a step -M dg: M dg (C(t) - C_inf) / T, with
    // the estimator's taper applied towards its tail mean; two identical "realizations".
    const auto n = static_cast<std::size_t>(std::lround(window / dt));
    const auto end = static_cast<std::size_t>(std::lround((window + tail) / dt));
    std::vector<double> z(end);
    for (std::size_t k = 0; k < end; ++k) z[k] = delta_g * c[k] / temperature;
    double tail_mean = 0.0;
    for (std::size_t k = n; k < end; ++k) tail_mean += z[k] / static_cast<double>(end - n);
    for (std::size_t k = 0; k < n; ++k)
        z[k] = tail_mean +
               response_window_taper(static_cast<double>(k) * dt / window) * (z[k] - tail_mean);
    StepResponseOptions options;
    options.sample_interval = dt;
    options.total_mass = 1.0;
    options.delta_g = delta_g;
    options.integration_samples = n;
    const auto measured = step_response_spectrum({z, z}, grid, options);
    const auto predicted = windowed_fdr_prediction(c, dt, temperature, window, tail, grid);
    double largest_smoothing = 0.0;
    for (std::size_t j = 0; j < grid.count; ++j) {
        EXPECT_NEAR(predicted[j], measured.imag_part[j], 1e-12 * (1.0 + std::fabs(predicted[j])))
            << grid.omega(j);
        const double exact = response_imag(oscillator, grid.omega(j));
        largest_smoothing = std::max(largest_smoothing, std::fabs(predicted[j] - exact) / exact);
    }
    // The window this short smooths the peak (chi'' = 5 at omega = 1) by far more than 1%.
    EXPECT_GT(largest_smoothing, 0.1);
}

TEST(WindowedFdr, TaperAndAutocovariance) {
    EXPECT_EQ(response_window_taper(0.0), 1.0);
    EXPECT_EQ(response_window_taper(0.6), 1.0);
    EXPECT_NEAR(response_window_taper(5.0 / 6.0), 0.5, 1e-15);
    EXPECT_EQ(response_window_taper(1.0), 0.0);
    // Two records: lag 0 is the mean square about the given mean, lag 1 the mean of products.
    const auto c = mean_autocovariance({{1.0, 3.0, 1.0}, {2.0, 2.0, 2.0}}, 2.0, 2);
    EXPECT_DOUBLE_EQ(c[0], 0.5 * ((1.0 + 1.0 + 1.0) / 3.0 + 0.0));
    EXPECT_DOUBLE_EQ(c[1], 0.5 * ((-1.0 - 1.0) / 2.0 + 0.0));
    EXPECT_THROW(mean_autocovariance({{1.0}}, 0.0, 2), std::invalid_argument);
    EXPECT_THROW(windowed_fdr_prediction(c, dt, temperature, 8.0, 4.0, grid),
                 std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
