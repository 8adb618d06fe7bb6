// The chirp-z Fourier sums against their naive twin, and the piecewise-linear (Filon)
// transform against exact integrals of piecewise-linear functions.
#include "analysis/fourier_sum.hpp"
#include "analysis/step_response.hpp"
#include "test_support.hpp"

#include <complex>
#include <limits>
#include <random>

namespace gfdr::analysis {
namespace {

using test::within;

TEST(FourierSum, ChirpZMatchesTheDirectSum) {
    // Roundoff of FFT-based sums grows like ε log2(L) Σ|x|; the direct sum's own phase
    // roundoff is ε · α j k ~ 1e-16 · 1e3. Tolerance 64 ε Σ|x| covers both with margin.
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal;
    for (std::size_t n : {1u, 7u, 1000u}) {
        std::vector<double> x(n);
        double l1 = 0.0;
        for (double& v : x) {
            v = normal(rng);
            l1 += std::abs(v);
        }
        for (double alpha : {0.0123, 1.9, -0.3}) {
            const std::size_t first = 17, count = 301;
            const UniformFourierSum fast(n, alpha, first, count);
            const auto a = fast.evaluate(x);
            const auto b = uniform_fourier_sum_direct(x, alpha, first, count);
            for (std::size_t j = 0; j < count; ++j) {
                EXPECT_TRUE(within(a[j].real(), b[j].real(),
                                   64 * std::numeric_limits<double>::epsilon() * l1, "Re"));
                EXPECT_TRUE(within(a[j].imag(), b[j].imag(),
                                   64 * std::numeric_limits<double>::epsilon() * l1, "Im"));
            }
        }
    }
}

TEST(FourierSum, RejectsLengthMismatch) {
    const UniformFourierSum s(10, 0.1, 0, 5);
    const std::vector<double> x(9, 1.0);
    EXPECT_THROW(s.evaluate(x), std::invalid_argument);
}

TEST(Filon, IsExactForPiecewiseLinearFunctions) {
    // u(t) = a + b t sampled at kΔ is its own piecewise-linear interpolant, so the transform
    // must equal ∫_0^T (a + bt) e^{−iωt} dt exactly, for small θ = ωΔ (series branch) and large
    // θ (closed-form branch) alike. Tolerance: 1e-12 relative to ∫|u| (roundoff of n terms).
    const double a = 0.7, b = -0.3, dt = 0.05;
    const std::size_t n = 401;
    const double t_end = dt * (n - 1);
    std::vector<double> u(n);
    for (std::size_t k = 0; k < n; ++k) u[k] = a + b * k * dt;
    const FrequencyGrid grid{0.37, 0, 200}; // θ from 0 up to 3.7
    const auto f = piecewise_linear_fourier_integral(u, dt, grid);
    double scale = 0.0;
    for (double v : u) scale += std::abs(v) * dt;
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double w = grid.omega(j);
        std::complex<double> exact;
        if (w == 0.0) {
            exact = a * t_end + 0.5 * b * t_end * t_end;
        } else {
            const std::complex<double> iw(0.0, w);
            const std::complex<double> e = std::exp(-iw * t_end);
            // ∫ (a + bt) e^{−iωt} = a(1 − e)/(iω) + b[(1 − e)/(iω)² − T e/(iω)]
            exact = a * (1.0 - e) / iw + b * ((1.0 - e) / (iw * iw) - t_end * e / iw);
        }
        EXPECT_TRUE(
            within(f[j].real(), exact.real(), 1e-12 * scale, "Re at ω=" + std::to_string(w)));
        EXPECT_TRUE(
            within(f[j].imag(), exact.imag(), 1e-12 * scale, "Im at ω=" + std::to_string(w)));
    }
}

TEST(Filon, KinkedFunctionToo) {
    // A tent u = max(0, 1 − |t − 5|/2) on a grid with the kinks at samples: still exact.
    const double dt = 0.25;
    const std::size_t n = 41;
    std::vector<double> u(n);
    for (std::size_t k = 0; k < n; ++k) u[k] = std::max(0.0, 1.0 - std::abs(k * dt - 5.0) / 2.0);
    const FrequencyGrid grid{0.9, 1, 30};
    const auto f = piecewise_linear_fourier_integral(u, dt, grid);
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double w = grid.omega(j);
        // Tent of half-width h centred at c: e^{−iωc} h sinc²(ωh/2).
        const double h = 2.0, x = 0.5 * w * h;
        const std::complex<double> exact =
            std::polar(1.0, -w * 5.0) * h * std::pow(std::sin(x) / x, 2);
        EXPECT_TRUE(within(f[j].real(), exact.real(), 1e-13, "Re"));
        EXPECT_TRUE(within(f[j].imag(), exact.imag(), 1e-13, "Im"));
    }
}

} // namespace
} // namespace gfdr::analysis
