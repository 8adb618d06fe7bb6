// The step-response transform (step_response.hpp): exact on the noise-free mean, consistent
// with the paper's χ', χ'' (Eqs. chi', chi") on synthetic step responses in a χ² sense with
// power, and the scaling relation Eq. (chi-scaled) recovering the linear response from a 10%
// gravity step whose dynamics run on the time scale c/(g + Δg).
#include "analysis/langevin_closed_form.hpp"
#include "analysis/step_response.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace gfdr::analysis {
namespace {

using test::consistent;
using test::rejected;
using test::within;

const LangevinOscillator kUnderdamped{1.7, 0.5, 1.0, 0.5};
const LangevinOscillator kOverdamped{1.0, 5.0, 1.0, 0.5};

LangevinOscillator time_scaled(LangevinOscillator o, double lambda) {
    // After g → λg with c unchanged, Ω = Ω̂ g/c and μ = μ̂ g/c both grow by λ, Eq. (coefficients).
    o.angular_frequency *= lambda;
    o.friction *= lambda;
    return o;
}

std::vector<double> exact_mean(const LangevinOscillator& after, double delta_g, double dt,
                               std::size_t n) {
    std::vector<double> z(n);
    for (std::size_t k = 0; k < n; ++k) z[k] = step_response_mean(after, delta_g, k * dt);
    return z;
}

TEST(StepResponse, NoiseFreeMeanGivesTheClosedForm) {
    // Deterministic: the exact mean (two identical "realizations"), Δ = 0.1, ω ≤ 8.4 (θ ≤ 0.84),
    // integrated long enough that truncation is < 1e-5 |χ| (T_int = 60 and 100: e^{−15}, e^{−21}
    // of u(0)). What is left is the O(θ⁴) interpolation remainder after the (1 + θ²/12)
    // correction: measured ≈ θ⁴/120 relative; tolerance (θ⁴/50 + 2e-5) |χ|.
    const double dt = 0.1, delta_g = 1.0;
    const std::pair<LangevinOscillator, double> cases[] = {{kUnderdamped, 60.0},
                                                           {kOverdamped, 100.0}};
    for (const auto& [o, t_int] : cases) {
        const std::size_t n_int = static_cast<std::size_t>(t_int / dt), n = n_int + 200;
        const auto z = exact_mean(o, delta_g, dt, n);
        const FrequencyGrid grid{0.3, 0, 29};
        const FrequencyResponse r =
            step_response_spectrum({z, z}, grid, {dt, o.total_mass, delta_g, n_int});
        for (std::size_t j = 0; j < grid.count; ++j) {
            const double w = grid.omega(j), theta = w * dt;
            const double tolerance = (std::pow(theta, 4) / 50 + 2e-5) *
                                     std::hypot(response_real(o, w), response_imag(o, w));
            EXPECT_TRUE(within(r.real_part[j], response_real(o, w), tolerance,
                               "chi' at ω=" + std::to_string(w)));
            EXPECT_TRUE(within(r.imag_part[j], response_imag(o, w), tolerance,
                               "chi'' at ω=" + std::to_string(w)));
            EXPECT_EQ(r.real_error[j], 0.0);
        }
    }
}

TEST(StepResponse, ScalingRelationUndoesTheFasterDynamicsOfTheStep) {
    // Deterministic: after g → 1.1 g the mean relaxes with Ω, μ × 1.1 (time scale c/(g+Δg)).
    // χ(ω; g, g+Δg) then differs from χ(ω; g) by up to ~30%, and Eq. (chi-scaled) maps it back.
    const double dt = 0.05, gravity = 10.0, delta_g = 1.0, lambda = 1.1;
    const LangevinOscillator after = time_scaled(kUnderdamped, lambda);
    const std::size_t n_int = 1200, n = 1500;
    const auto z = exact_mean(after, delta_g, dt, n);
    const FrequencyGrid grid{0.25, 1, 20};
    const StepResponseOptions options{dt, 1.0, delta_g, n_int};
    const FrequencyResponse raw = step_response_spectrum({z, z}, grid, options);
    const FrequencyResponse linear = linear_response_by_scaling({z, z}, grid, options, gravity);
    double worst_raw = 0.0;
    for (std::size_t j = 0; j < grid.count; ++j) {
        const double w = grid.omega(j);
        const double magnitude =
            std::hypot(response_real(kUnderdamped, w), response_imag(kUnderdamped, w));
        EXPECT_TRUE(within(linear.imag_part[j], response_imag(kUnderdamped, w), 1e-3 * magnitude,
                           "scaled chi''"));
        EXPECT_TRUE(within(linear.real_part[j], response_real(kUnderdamped, w), 1e-3 * magnitude,
                           "scaled chi'"));
        EXPECT_EQ(linear.angular_frequency[j], w);
        worst_raw = std::max(
            worst_raw, std::abs(raw.imag_part[j] - response_imag(kUnderdamped, w)) / magnitude);
    }
    EXPECT_GT(worst_raw, 0.1);
}

struct ResponseCase {
    const char* name;
    LangevinOscillator oscillator;
    double integration_time;
};

ChiSquareSummary chi_square_of(const std::vector<double>& estimate,
                               const std::vector<double>& error,
                               const std::vector<double>& expected, std::size_t realizations) {
    std::vector<double> z, dofs;
    for (std::size_t j = 0; j < estimate.size(); ++j) {
        z.push_back((estimate[j] - expected[j]) / error[j]);
        dofs.push_back(static_cast<double>(realizations) - 1.0);
    }
    return chi_square_of_t_scores(z, dofs);
}

TEST(StepResponse, SyntheticStepsGiveThePapersChiPrimeAndChiDoublePrime) {
    // 1000 realizations, Δ = 0.05, Δg = 20 (the model is exactly linear, so Δg only sets the
    // signal-to-noise), integration over T_int ≥ 6 relaxation times, tail of 10 for Z_∞.
    // Frequencies 2π/T_int apart (the estimate's resolution, so the z's are nearly independent),
    // up to ω = 5. p ≥ 1e-3 against the closed forms; power: μ 10% off gives p < 1e-3.
    const double dt = 0.05, delta_g = 20.0;
    const ResponseCase cases[] = {{"underdamped", kUnderdamped, 30.0},
                                  {"overdamped", kOverdamped, 40.0}};
    std::uint64_t seed = 300;
    for (const auto& c : cases) {
        const std::size_t n_int = static_cast<std::size_t>(c.integration_time / dt);
        const std::size_t n = n_int + static_cast<std::size_t>(10.0 / dt);
        const GravityStepExperiment e{c.oscillator, c.oscillator, delta_g};
        const auto heights = test::step_heights(e, dt, n, 1000, ++seed);
        const double spacing = 2 * std::numbers::pi / c.integration_time;
        const FrequencyGrid grid{spacing, 1, static_cast<std::size_t>(5.0 / spacing)};
        const FrequencyResponse r =
            step_response_spectrum(heights, grid, {dt, c.oscillator.total_mass, delta_g, n_int});

        const auto closed_form = [&](const LangevinOscillator& o, bool imag) {
            std::vector<double> v;
            for (double w : r.angular_frequency)
                v.push_back(imag ? response_imag(o, w) : response_real(o, w));
            return v;
        };
        LangevinOscillator wrong = c.oscillator;
        wrong.friction *= 1.1;
        const auto re_good = chi_square_of(r.real_part, r.real_error,
                                           closed_form(c.oscillator, false), r.realizations);
        const auto im_good = chi_square_of(r.imag_part, r.imag_error,
                                           closed_form(c.oscillator, true), r.realizations);
        const auto re_bad =
            chi_square_of(r.real_part, r.real_error, closed_form(wrong, false), r.realizations);
        const auto im_bad =
            chi_square_of(r.imag_part, r.imag_error, closed_form(wrong, true), r.realizations);
        EXPECT_TRUE(consistent(re_good, std::string(c.name) + " chi'"));
        EXPECT_TRUE(consistent(im_good, std::string(c.name) + " chi''"));
        // Power: one of the two parts must reject μ 10% off; in practice both do.
        EXPECT_TRUE(rejected(im_bad, std::string(c.name) + " chi'' vs μ+10%"));
        std::printf("[ stats    ] %s: chi' %s\n[ stats    ] %s: chi'' %s\n[ stats    ]   mu+10%%: "
                    "chi' p = %.2e, chi'' p = %.2e\n",
                    c.name, test::describe(re_good).c_str(), c.name,
                    test::describe(im_good).c_str(), re_bad.p_value, im_bad.p_value);
    }
}

TEST(StepResponse, ScalingRelationOnSyntheticSteps) {
    // A 10% gravity step (g = 40, Δg = 4) whose dynamics speed up by λ = 1.1: the scaled
    // estimate must agree with χ''(ω; g) (p ≥ 1e-3) and the unscaled one must not (p < 1e-3).
    const double dt = 0.05, gravity = 40.0, delta_g = 4.0, t_int = 30.0;
    const GravityStepExperiment e{kUnderdamped, time_scaled(kUnderdamped, 1.1), delta_g};
    const std::size_t n_int = static_cast<std::size_t>(t_int / dt), n = n_int + 200;
    const auto heights = test::step_heights(e, dt, n, 1000, 77);
    const double spacing = 2 * std::numbers::pi / t_int;
    const FrequencyGrid grid{spacing, 1, static_cast<std::size_t>(5.0 / spacing)};
    const StepResponseOptions options{dt, 1.0, delta_g, n_int};
    const FrequencyResponse linear = linear_response_by_scaling(heights, grid, options, gravity);
    const FrequencyResponse raw = step_response_spectrum(heights, grid, options);
    std::vector<double> expected;
    for (double w : linear.angular_frequency) expected.push_back(response_imag(kUnderdamped, w));
    const auto good =
        chi_square_of(linear.imag_part, linear.imag_error, expected, linear.realizations);
    const auto bad = chi_square_of(raw.imag_part, raw.imag_error, expected, raw.realizations);
    EXPECT_TRUE(consistent(good, "scaled chi'' vs chi''(ω; g)"));
    EXPECT_TRUE(rejected(bad, "unscaled chi''(ω; g, g+Δg) vs chi''(ω; g)"));
    std::printf("[ stats    ] scaling relation: scaled %s | unscaled p = %.2e\n",
                test::describe(good).c_str(), bad.p_value);
}

TEST(StepResponse, MeanRelaxationOfTheExactMean) {
    // u(t) = <δZ>_t − Z_∞ = (Δg/Ω²) [e^{At}]_zz(t) up to the tail mean's tiny offset.
    const double dt = 0.1, delta_g = 2.0;
    const auto z = exact_mean(kUnderdamped, delta_g, dt, 800);
    const MeanRelaxation m = mean_relaxation({z, z}, {dt, 1.0, delta_g, 600});
    const double omega_sq = kUnderdamped.angular_frequency * kUnderdamped.angular_frequency;
    for (std::size_t k : {0u, 5u, 50u, 300u})
        EXPECT_TRUE(within(m.mean[k], delta_g / omega_sq * propagator(kUnderdamped, k * dt).zz,
                           1e-6, "u(t)"));
}

TEST(StepResponse, RejectsBadInput) {
    const std::vector<double> z(100, 0.0);
    const FrequencyGrid grid{0.1, 1, 5};
    EXPECT_THROW(step_response_spectrum({z}, grid, {0.1, 1.0, 1.0, 50}), std::invalid_argument);
    EXPECT_THROW(step_response_spectrum({z, z}, grid, {0.1, 1.0, 0.0, 50}), std::invalid_argument);
    EXPECT_THROW(step_response_spectrum({z, z}, grid, {0.1, 1.0, 1.0, 99}), std::invalid_argument);
    EXPECT_THROW(linear_response_by_scaling({z, z}, grid, {0.1, 1.0, -2.0, 50}, 1.0),
                 std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
