// The power-spectrum estimator (spectrum.hpp): Parseval, normalisation, the exact expected
// periodogram against its naive twin and the closed form, and the estimate from exact synthetic
// data against the expectation bin by bin in a χ² sense, with power.
#include "analysis/langevin_closed_form.hpp"
#include "analysis/spectrum.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

namespace gfdr::analysis {
namespace {

using test::consistent;
using test::rejected;
using test::within;

const LangevinOscillator kUnderdamped{1.7, 0.5, 1.0, 0.5};
const LangevinOscillator kOverdamped{1.0, 5.0, 3.0, 0.8};
const LangevinOscillator kCritical{1.0, 2.0, 2.0, 0.25};
constexpr double kEps = std::numeric_limits<double>::epsilon();

// χ² of the estimate against an expectation over bins [first, last] taken every `stride`.
ChiSquareSummary chi_square_against(const SpectrumEstimate& est,
                                    const std::vector<double>& expected, double omega_low,
                                    double omega_high, std::size_t stride) {
    std::vector<double> z, dofs;
    std::size_t taken = 0;
    for (std::size_t k = est.first_reliable_bin; k < est.power.size(); ++k) {
        const double w = est.angular_frequency[k];
        if (w < omega_low || w > omega_high) continue;
        if (taken++ % stride != 0) continue;
        z.push_back((est.power[k] - expected[k]) / est.standard_error[k]);
        dofs.push_back(static_cast<double>(est.realizations) - 1.0);
    }
    return chi_square_of_t_scores(z, dofs);
}

TEST(Spectrum, ParsevalHoldsForEverySegment) {
    // Σ_k S_k Δω/2π over all n two-sided bins = Σ w²(x − x̄)²/Σ w², to roundoff (n terms of
    // O(variance): tolerance 16 n ε · variance), for both windows and even and odd n.
    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal;
    for (std::size_t n : {64u, 65u, 1000u})
        for (SpectralWindow window : {SpectralWindow::rectangular, SpectralWindow::hann}) {
            std::vector<double> x(n);
            for (double& v : x) v = 3.0 + normal(rng);
            const double dt = 0.37;
            const auto p = segment_periodogram(x, dt, window);
            const std::vector<double> w = window_weights(window, n);
            double mean = 0, ww = 0, wvar = 0;
            for (double v : x) mean += v / n;
            for (std::size_t i = 0; i < n; ++i) {
                ww += w[i] * w[i];
                wvar += w[i] * w[i] * (x[i] - mean) * (x[i] - mean);
            }
            EXPECT_TRUE(
                within(integrate_two_sided(p, n, dt), wvar / ww, 16 * n * kEps * wvar / ww,
                       "Parseval n=" + std::to_string(n) + " " + std::string(to_string(window))));
            // Only the rectangular window leaves bin 0 exactly empty after removing the mean.
            if (window == SpectralWindow::rectangular) {
                EXPECT_TRUE(within(p[0], 0.0, 16 * n * kEps * wvar / ww * n * dt,
                                   "bin 0 after mean removal"));
            }
        }
}

TEST(Spectrum, SinusoidAtABinHasTheTextbookPower) {
    // x = A cos(ω_k nΔ) with rectangular window: P_k = Δ n A²/4, all other bins (but −k) zero.
    const std::size_t n = 256, k0 = 9;
    const double dt = 0.5, amplitude = 2.0;
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
        x[i] = amplitude * std::cos(2 * std::numbers::pi * k0 * i / static_cast<double>(n));
    const auto p = segment_periodogram(x, dt, SpectralWindow::rectangular);
    EXPECT_TRUE(within(p[k0], dt * n * amplitude * amplitude / 4, 1e-12 * p[k0], "peak"));
    EXPECT_TRUE(within(p[k0 + 3], 0.0, 1e-12 * p[k0], "off-peak"));
}

TEST(Spectrum, ExpectedPeriodogramMatchesItsNaiveTwin) {
    // E[P_k] by FFTs against the O(n²) double sum (Δ/Σw²) Σ_{m,n} w_m w_n C_{|m−n|} cos(ω_k(m−n)Δ),
    // to roundoff (n² terms: 4 n ε · max|E| is generous).
    const std::size_t n = 300;
    const double dt = 0.2;
    const auto c = langevin_autocovariance(kUnderdamped, dt, n);
    for (SpectralWindow window : {SpectralWindow::rectangular, SpectralWindow::hann}) {
        const auto fast = expected_periodogram(c, dt, window);
        const auto w = window_weights(window, n);
        double ww = 0;
        for (double v : w) ww += v * v;
        const double peak = *std::max_element(fast.begin(), fast.end());
        for (std::size_t k : {1u, 2u, 5u, 17u, 60u, 150u}) {
            double sum = 0;
            for (std::size_t a = 0; a < n; ++a)
                for (std::size_t b = 0; b < n; ++b) {
                    const std::size_t lag = a > b ? a - b : b - a;
                    sum += w[a] * w[b] * c[lag] *
                           std::cos(2 * std::numbers::pi * k * (double(a) - double(b)) / n);
                }
            EXPECT_TRUE(within(fast[k], dt * sum / ww, 4 * n * kEps * peak,
                               "E[P_k] k=" + std::to_string(k)));
        }
    }
}

TEST(Spectrum, ExpectationApproachesTheClosedFormWhereResultsAreReported) {
    // The size of aliasing and leakage: with Δ = 0.1 (ω_N = 31) and T = 409.6 (≈ 100 τ_corr),
    // the Hann expectation differs from Eq. (powerspectrum) by < 0.3% for ω ≤ 5 (measured
    // ≈ 0.1% near the resonance; a bound, not a statistical tolerance), while the rectangular
    // window's leakage at the same T is several times larger — the reason Hann is the default.
    const double dt = 0.1;
    const std::size_t n = 4096;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical}) {
        const auto c = langevin_autocovariance(o, dt, n);
        const auto hann = expected_periodogram(c, dt, SpectralWindow::hann);
        const auto rect = expected_periodogram(c, dt, SpectralWindow::rectangular);
        double worst_hann = 0, worst_rect = 0;
        for (std::size_t k = 2; k < n / 2; ++k) {
            const double w = 2 * std::numbers::pi * k / (n * dt);
            if (w > 5.0) break;
            const double s = power_spectrum(o, w);
            worst_hann = std::max(worst_hann, std::abs(hann[k] / s - 1));
            worst_rect = std::max(worst_rect, std::abs(rect[k] / s - 1));
        }
        std::printf("[ stats    ] max |E[P]/S - 1| for ω ≤ 5: Hann %.2e, rectangular %.2e\n",
                    worst_hann, worst_rect);
        EXPECT_LT(worst_hann, 3e-3);
        EXPECT_GT(worst_rect, 2 * worst_hann);
    }
}

struct SpectrumCase {
    const char* name;
    LangevinOscillator oscillator;
    SpectralWindow window;
    LangevinOscillator wrong_shape; // for the power check
};

LangevinOscillator scaled(LangevinOscillator o, double omega_factor, double mu_factor,
                          double k_factor) {
    o.angular_frequency *= omega_factor;
    o.friction *= mu_factor;
    o.com_kinetic_energy *= k_factor;
    return o;
}

TEST(Spectrum, SyntheticEstimateMatchesTheExactExpectationBinByBin) {
    // 64 realizations × 8 segments of 2048 samples at Δ = 0.1; bins with 0.1 ≤ ω ≤ 10, every
    // second one for Hann (adjacent Hann bins are correlated). p ≥ 1e-3 against the exact
    // expected periodogram; power: the same estimate against the expectation of a wrong shape
    // (Ω 3% off when underdamped, μ 10% off otherwise) and of a 5% wrong amplitude (K_COMz)
    // must give p < 1e-3.
    const double dt = 0.1;
    const std::size_t segment = 2048;
    const SpectrumCase cases[] = {
        {"underdamped/hann", kUnderdamped, SpectralWindow::hann, scaled(kUnderdamped, 1.03, 1, 1)},
        {"underdamped/rectangular", kUnderdamped, SpectralWindow::rectangular,
         scaled(kUnderdamped, 1.03, 1, 1)},
        {"overdamped/hann", kOverdamped, SpectralWindow::hann, scaled(kOverdamped, 1, 1.1, 1)},
        {"critical/hann", kCritical, SpectralWindow::hann, scaled(kCritical, 1, 1.1, 1)},
    };
    std::uint64_t seed = 100;
    for (const auto& c : cases) {
        const auto data = test::stationary_heights(c.oscillator, dt, 8 * segment, 64, ++seed);
        const SpectrumEstimate est = estimate_power_spectrum(data, {dt, segment, c.window, false});
        EXPECT_EQ(est.segments_per_realization, 8u);
        const std::size_t stride = independent_bin_stride(c.window);
        const auto expected =
            expected_periodogram(langevin_autocovariance(c.oscillator, dt, segment), dt, c.window);
        const ChiSquareSummary good = chi_square_against(est, expected, 0.1, 10.0, stride);
        EXPECT_TRUE(consistent(good, std::string(c.name) + " vs exact expectation"));

        const auto power_check = [&](const LangevinOscillator& wrong, const std::string& what) {
            const auto expected_wrong =
                expected_periodogram(langevin_autocovariance(wrong, dt, segment), dt, c.window);
            const ChiSquareSummary bad = chi_square_against(est, expected_wrong, 0.1, 10.0, stride);
            EXPECT_TRUE(rejected(bad, std::string(c.name) + " vs " + what));
            return bad;
        };
        const ChiSquareSummary shape = power_check(c.wrong_shape, "wrong shape");
        const ChiSquareSummary amplitude =
            power_check(scaled(c.oscillator, 1, 1, 1.05), "K_COMz 5% off");
        std::printf("[ stats    ] %s: %s | wrong shape p = %.2e | K+5%% p = %.2e\n", c.name,
                    test::describe(good).c_str(), shape.p_value, amplitude.p_value);

        // Parseval for the averaged estimate (both sides are the same average of linear
        // functionals): roundoff only.
        EXPECT_TRUE(within(integrate_two_sided(est.power, segment, dt), est.mean_windowed_variance,
                           1e-12 * est.mean_windowed_variance, "Parseval of the estimate"));
    }
}

TEST(Spectrum, RejectsTooFewRealizationsOrShortSegments) {
    const std::vector<std::vector<double>> one(1, std::vector<double>(100, 0.0));
    EXPECT_THROW(estimate_power_spectrum(one, {0.1, 0, SpectralWindow::hann, false}),
                 std::invalid_argument);
    const std::vector<std::vector<double>> two(2, std::vector<double>(100, 0.0));
    EXPECT_THROW(estimate_power_spectrum(two, {0.1, 200, SpectralWindow::hann, false}),
                 std::invalid_argument);
    EXPECT_THROW(parse_spectral_window("hamming"), std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
