// Fits of μ̂, Ω̂ (langevin_fit.hpp) to the scaled spectrum Ŝ and to χ̂', χ̂'' of exact synthetic
// data, across under-, critically and overdamped parameter sets: each recovers the true values
// within |z| ≤ 3 with its reported errors, the errors are small enough to exclude values 10%
// off (power), and the fit's χ² is acceptable (p ≥ 1e-3). Data are generated in physical units
// with c/g = 40 and scaled with scaling.hpp, so the scaled forms are exercised too.
#include "analysis/langevin_closed_form.hpp"
#include "analysis/langevin_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/step_response.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace gfdr::analysis {
namespace {

using test::kFitZThreshold;
using test::within;
using test::z_within;

struct FitCase {
    const char* name;
    double mu_hat, omega_hat;
    double integration_time_hat; // T_int in units of c/g: ≥ 7.5 relaxation times
};

const FitCase kCases[] = {
    {"paper (0.50, 1.7)", 0.5, 1.7, 30.0},
    {"underdamped (0.15, 1.0)", 0.15, 1.0, 100.0},
    {"critical (2.0, 1.0)", 2.0, 1.0, 20.0},
    {"overdamped (5.0, 1.0)", 5.0, 1.0, 40.0},
};

const ScaleFactors kScales{0.8, 0.02, 0.5, 1.0}; // c, g, K_COMz, M

LangevinOscillator physical(const FitCase& c) {
    const double rate = kScales.gravity / kScales.thermal_velocity; // g/c
    return {c.omega_hat * rate, c.mu_hat * rate, kScales.total_mass, kScales.com_kinetic_energy};
}

void expect_recovered(const LangevinFit& fit, const FitCase& c, const std::string& what) {
    EXPECT_TRUE(z_within(fit.mu_hat, c.mu_hat, fit.mu_hat_error, kFitZThreshold, what + " μ̂"));
    EXPECT_TRUE(
        z_within(fit.omega_hat, c.omega_hat, fit.omega_hat_error, kFitZThreshold, what + " Ω̂"));
    // Power: 10% wrong values are excluded by the same errors.
    EXPECT_FALSE(z_within(fit.mu_hat, 1.1 * c.mu_hat, fit.mu_hat_error, kFitZThreshold));
    EXPECT_FALSE(z_within(fit.omega_hat, 1.1 * c.omega_hat, fit.omega_hat_error, kFitZThreshold));
    EXPECT_GE(fit.p_value, test::kFalseFailureRate)
        << what << " fit χ² = " << fit.chi_square << " / " << fit.dof;
    EXPECT_TRUE(fit.converged) << fit.status;
    std::printf("[ stats    ] %-24s %-9s mu = %.4f ± %.4f (z %+.2f)  Omega = %.4f ± %.4f (z %+.2f) "
                " chi2/dof = %.1f/%zu p = %.3f\n",
                c.name, what.c_str(), fit.mu_hat, fit.mu_hat_error,
                (fit.mu_hat - c.mu_hat) / fit.mu_hat_error, fit.omega_hat, fit.omega_hat_error,
                (fit.omega_hat - c.omega_hat) / fit.omega_hat_error, fit.chi_square, fit.dof,
                fit.p_value);
}

TEST(LangevinFit, NoiseFreeDataAreFittedExactly) {
    // Exact Ŝ and χ̂ with 1% nominal errors: the minimum is at the truth, reached to ~1e-9.
    for (const FitCase& c : kCases) {
        std::vector<double> w, s, se, re, ree, im, ime;
        for (int i = 1; i <= 80; ++i) {
            const double x = 0.05 * i;
            w.push_back(x);
            s.push_back(scaled_power_spectrum(c.mu_hat, c.omega_hat, x));
            se.push_back(0.01 * s.back());
            re.push_back(scaled_response_real(c.mu_hat, c.omega_hat, x));
            im.push_back(scaled_response_imag(c.mu_hat, c.omega_hat, x));
            ree.push_back(0.01 * std::hypot(re.back(), im.back()));
            ime.push_back(ree.back());
        }
        const LangevinFit fs = fit_scaled_spectrum(w, s, se);
        const LangevinFit fr = fit_scaled_response(w, re, ree, im, ime);
        for (const LangevinFit& f : {fs, fr}) {
            EXPECT_TRUE(within(f.mu_hat, c.mu_hat, 1e-8 * c.mu_hat, std::string(c.name) + " μ̂"));
            EXPECT_TRUE(
                within(f.omega_hat, c.omega_hat, 1e-8 * c.omega_hat, std::string(c.name) + " Ω̂"));
            EXPECT_LT(f.chi_square, 1e-12);
        }
    }
}

TEST(LangevinFit, RecoversParametersFromTheSyntheticSpectrum) {
    // Ŝ from 32 realizations × 8 Hann segments of 4096 samples at Δ = 0.1 c/g, every second
    // bin with 0.05 ≤ ω̂ ≤ 4.
    std::uint64_t seed = 700;
    for (const FitCase& c : kCases) {
        const LangevinOscillator o = physical(c);
        const double dt = 0.1 * kScales.time_scale();
        const std::size_t segment = 4096;
        const auto data = test::stationary_heights(o, dt, 8 * segment, 32, ++seed);
        const SpectrumEstimate est =
            estimate_power_spectrum(data, {dt, segment, SpectralWindow::hann, false});
        std::vector<double> w, s, se;
        for (std::size_t k = est.first_reliable_bin; k < est.power.size(); k += 2) {
            const double x = scaled_frequency(est.angular_frequency[k], kScales);
            if (x < 0.05 || x > 4.0) continue;
            w.push_back(x);
            s.push_back(scaled_power(est.power[k], kScales));
            se.push_back(scaled_power(est.standard_error[k], kScales));
        }
        expect_recovered(fit_scaled_spectrum(w, s, se), c, "S_hat");
    }
}

TEST(LangevinFit, RecoversParametersFromSyntheticStepResponses) {
    // χ̂ from 1000 step realizations at Δ = 0.05 c/g, on frequencies 2π/T_int apart up to
    // ω̂ = 4, fitted with the covariance of (χ̂', χ̂'') across frequencies (the independent-point
    // fit underestimates the Ω̂ error by ~40% because χ̂' errors share u(0)). Per realization the
    // static shift Δg/Ω² over the height noise <V²>^{1/2}/Ω is set to 20 (the model is linear: Δg
    // only sets the signal-to-noise).
    std::uint64_t seed = 800;
    for (const FitCase& c : kCases) {
        const LangevinOscillator o = physical(c);
        const double dt = 0.05 * kScales.time_scale();
        const double t_int = c.integration_time_hat * kScales.time_scale();
        const std::size_t n_int = static_cast<std::size_t>(t_int / dt), n = n_int + 200;
        const double delta_g = 20.0 * std::sqrt(velocity_variance(o)) * o.angular_frequency;
        const auto heights = test::step_heights({o, o, delta_g}, dt, n, 1000, ++seed);
        const double spacing = 2 * std::numbers::pi / t_int;
        const FrequencyGrid grid{spacing, 1,
                                 static_cast<std::size_t>(4.0 / kScales.time_scale() / spacing)};
        StepResponseOptions options{dt, o.total_mass, delta_g, n_int};
        options.keep_per_realization = true;
        const FrequencyResponse r = step_response_spectrum(heights, grid, options);
        // χ̂ per realization, stacked (χ̂', χ̂''), for the covariance of the mean.
        std::vector<std::vector<double>> stacked;
        for (std::size_t i = 0; i < r.realizations; ++i) {
            std::vector<double> v;
            for (double x : r.per_realization_real[i]) v.push_back(scaled_response(x, kScales));
            for (double x : r.per_realization_imag[i]) v.push_back(scaled_response(x, kScales));
            stacked.push_back(std::move(v));
        }
        std::vector<double> w, re, im;
        for (std::size_t j = 0; j < grid.count; ++j) {
            w.push_back(scaled_frequency(r.angular_frequency[j], kScales));
            re.push_back(scaled_response(r.real_part[j], kScales));
            im.push_back(scaled_response(r.imag_part[j], kScales));
        }
        expect_recovered(
            fit_scaled_response_correlated(w, re, im, covariance_of_mean(stacked), r.realizations),
            c, "chi_hat");
    }
}

TEST(LangevinFit, CorrelatedFitNeedsEnoughRealizations) {
    const std::vector<double> w{1, 2, 3}, v{1, 1, 1};
    std::vector<double> identity(36, 0.0);
    for (int i = 0; i < 6; ++i) identity[i * 6 + i] = 1.0;
    EXPECT_THROW(fit_scaled_response_correlated(w, v, v, identity, 8), std::invalid_argument);
    EXPECT_NO_THROW(fit_scaled_response_correlated(w, v, v, identity, 9));
}

TEST(LangevinFit, RejectsTooFewPoints) {
    const std::vector<double> two{1.0, 2.0};
    EXPECT_THROW(fit_scaled_spectrum(two, two, two), std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
