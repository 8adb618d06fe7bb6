// The two-bath model (two_bath_closed_form.hpp, two_bath_synthetic.hpp): the note's example
// numbers, the identity behind the FDR in equilibrium, the sum rule, the scaling with g, the
// reduction to the Langevin oscillator without hidden modes, and the generator's moments and
// step mean against the closed forms.
#include "analysis/langevin_closed_form.hpp"
#include "analysis/langevin_synthetic.hpp"
#include "analysis/two_bath_closed_form.hpp"
#include "analysis/two_bath_synthetic.hpp"
#include "test_support.hpp"

#include <cmath>
#include <numbers>

namespace gfdr::analysis {
namespace {

using test::kZThreshold;
using test::within;
using test::z_within;

// The note's example: M = 1, m = 0.5, K_x = 1, K_y = 0.7, k = 0.4, γ_x = 0.3, γ_y = 0.2,
// T_x = 1, T_y = 3.
TwoBathModel note_example() {
    TwoBathModel m{1.0, 1.0, 0.3, 1.0, {}};
    m.hidden.push_back({0.5, 0.7, 0.4, 0.2, 3.0});
    return m;
}

// Two hidden modes, one slow and overdamped.
TwoBathModel with_slow_mode(double hot) {
    TwoBathModel m = note_example();
    m.hidden[0].temperature = hot;
    m.hidden.push_back({0.2, 0.05, 0.3, 6.0, 1.0});
    return m;
}

TEST(TwoBathClosedForm, TheNotesExample) {
    // The note quotes T_eff = 1.533 and the ratios to three decimals: half a unit of the last.
    // Its ratios take T_eff = 1.5327 from ∫ ω² S over ω <= 400 (the tail beyond, 4.8e-4, cut:
    // the exact T_eff is 1.5332), and its 1.104 at ω = 1.2 is 1.1034 rounded up: tolerance 1e-3.
    const TwoBathModel m = note_example();
    EXPECT_TRUE(within(two_bath_effective_temperature(m), 1.533, 5e-4, "T_eff"));
    const double t_eff = 1.5327;
    const double omega[] = {0.3, 0.8, 1.2, 2.0, 3.0};
    const double ratio[] = {0.766, 0.840, 1.104, 0.782, 0.664};
    for (int k = 0; k < 5; ++k)
        EXPECT_TRUE(within(two_bath_fdr_ratio(m, omega[k], t_eff), ratio[k], 1e-3, "ratio"));
}

TEST(TwoBathClosedForm, TheFdrHoldsAtEveryFrequencyWithOneTemperature) {
    // χ'' = ω Σ_b γ_b |χ_xb|² identically, so with T_b = T the ratio is 1 to roundoff; and
    // T_eff = M <ẋ²> = T (equipartition).
    TwoBathModel m = with_slow_mode(1.0);
    m.temperature = 1.0;
    EXPECT_TRUE(within(two_bath_effective_temperature(m), 1.0, 1e-12, "T_eff"));
    for (double omega : {0.01, 0.1, 0.5, 1.0, 1.3, 2.0, 5.0, 50.0})
        EXPECT_TRUE(within(two_bath_fdr_ratio(m, omega, 1.0), 1.0, 1e-12, "ratio"));
    // Power: with a hot hidden bath it is not 1.
    EXPECT_GT(std::fabs(two_bath_fdr_ratio(with_slow_mode(3.0), 1.2, 1.0) - 1.0), 0.3);
}

// ∫_0^W f(ω) dω by Simpson's rule on `intervals` (even) intervals.
template <class F>
double simpson(F f, double high, int intervals) {
    const double h = high / intervals;
    double sum = f(0.0) + f(high);
    for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
    return sum * h / 3.0;
}

TEST(TwoBathClosedForm, SumRulesAndTheLyapunovVariance) {
    // ∫ ω χ'' dω = π / (2M) and (M/π) ∫ ω² S dω = M <ẋ²>: each over ω <= 400, plus the tails of
    // χ'' → γ_x / (M² ω³) and S → 2 γ_x T_x / (M² ω⁴) beyond (next order ω^-5: < 1e-7 here).
    // Simpson's error on the peaks (width ~0.1) with h = 0.005: < 1e-8.
    for (const TwoBathModel& m : {note_example(), with_slow_mode(3.0)}) {
        const double high = 400.0;
        const int intervals = 80000;
        const double first =
            simpson([&](double w) { return w * two_bath_response(m, w).imag; }, high, intervals);
        const double tail = m.friction / (m.mass * m.mass * high);
        EXPECT_TRUE(within(first + tail, std::numbers::pi / (2.0 * m.mass), 1e-6, "sum rule"));
        const double second =
            simpson([&](double w) { return w * w * two_bath_spectrum(m, w); }, high, intervals);
        const double s_tail = 2.0 * m.friction * m.temperature / (m.mass * m.mass * high);
        EXPECT_TRUE(within(m.mass / std::numbers::pi * (second + s_tail),
                           two_bath_effective_temperature(m), 1e-6, "T_eff"));
    }
}

TEST(TwoBathClosedForm, TruncatedMomentsApproachTheSumRule) {
    // The QAG moments against Simpson's rule (above) up to 400, and their approach to π / (2M)
    // as the tails of γ_x / (M² ω³) beyond the cutoff: at 400 within the next order (1e-7).
    for (const TwoBathModel& m : {note_example(), with_slow_mode(3.0)}) {
        const double t_eff = two_bath_effective_temperature(m), high = 400.0;
        const int intervals = 80000;
        const double first =
            simpson([&](double w) { return w * two_bath_response(m, w).imag; }, high, intervals);
        EXPECT_TRUE(within(two_bath_response_moment(m, high), first, 1e-8, "response moment"));
        const double second =
            simpson([&](double w) { return w * w * two_bath_spectrum(m, w) / (2.0 * t_eff); }, high,
                    intervals);
        EXPECT_TRUE(within(two_bath_fluctuation_moment(m, t_eff, high), second, 1e-8,
                           "fluctuation moment"));
        const double value = std::numbers::pi / (2.0 * m.mass),
                     tail = m.friction / (m.mass * m.mass);
        EXPECT_TRUE(
            within(two_bath_response_moment(m, high) + tail / high, value, 1e-6, "response"));
        EXPECT_TRUE(within(two_bath_fluctuation_moment(m, t_eff, high) +
                               tail * m.temperature / (t_eff * high),
                           value, 1e-6, "fluctuation"));
    }
    // With two temperatures the sides differ below a finite cutoff (the weight moved between
    // frequencies), by more than the tails.
    const TwoBathModel hot = with_slow_mode(3.0);
    const double t_eff = two_bath_effective_temperature(hot);
    EXPECT_GT(std::fabs(two_bath_fluctuation_moment(hot, t_eff, 1.5) -
                        two_bath_response_moment(hot, 1.5)),
              0.05);
    EXPECT_THROW(two_bath_response_moment(hot, 0.0), std::invalid_argument);
    EXPECT_THROW(two_bath_fluctuation_moment(hot, -1.0, 1.0), std::invalid_argument);
}

TEST(TwoBathClosedForm, FrequenciesScaleWithGravity) {
    const TwoBathModel m = with_slow_mode(3.0);
    for (double lambda : {0.9, 1.1}) {
        const TwoBathModel scaled = at_gravity_ratio(m, lambda);
        for (double omega : {0.2, 1.0, 1.7}) {
            const auto a = two_bath_response(scaled, omega);
            const auto b = two_bath_response(m, omega / lambda);
            EXPECT_TRUE(within(a.imag, b.imag / (lambda * lambda), 1e-12 * std::fabs(b.imag)));
            EXPECT_TRUE(within(a.real, b.real / (lambda * lambda), 1e-12 * std::fabs(b.real)));
        }
        // The velocity variance (T_eff) does not change; the temperatures are the same.
        EXPECT_TRUE(within(two_bath_effective_temperature(scaled),
                           two_bath_effective_temperature(m), 1e-12, "T_eff"));
    }
}

TEST(TwoBathClosedForm, WithoutHiddenModesItIsTheLangevinOscillator) {
    // M ẍ = −K x − γ ẋ + ξ is the paper's oscillator with Ω² = K/M, μ = γ/M, K_COMz = T/2.
    const TwoBathModel m{2.0, 5.78, 1.0, 0.8, {}};
    const LangevinOscillator o{std::sqrt(m.stiffness / m.mass), m.friction / m.mass, m.mass,
                               0.5 * m.temperature};
    for (double omega : {0.3, 1.7, 4.0}) {
        EXPECT_TRUE(within(two_bath_spectrum(m, omega), power_spectrum(o, omega),
                           1e-13 * power_spectrum(o, omega), "S"));
        const double size = std::hypot(response_real(o, omega), response_imag(o, omega));
        EXPECT_TRUE(within(two_bath_response(m, omega).imag, response_imag(o, omega), 1e-13 * size,
                           "chi''"));
        EXPECT_TRUE(within(two_bath_response(m, omega).real, response_real(o, omega), 1e-13 * size,
                           "chi'"));
    }
    const double dt = 0.25, force = -0.3;
    const auto c = two_bath_autocovariance(m, dt, 40);
    const auto step = two_bath_step_mean(m, force, dt, 40);
    for (std::size_t k = 0; k < 40; ++k) {
        const double t = dt * static_cast<double>(k);
        EXPECT_TRUE(within(c[k], height_autocovariance(o, t), 1e-12 * c[0], "C(t)"));
        // A force −M Δg: Δg = −force / M.
        EXPECT_TRUE(within(step[k], step_response_mean(o, -force / m.mass, t),
                           1e-12 * std::fabs(step.back()), "<x>_t"));
    }
    // The update's noise covariance against langevin_synthetic's (Gauss–Legendre) integral.
    const TwoBathUpdate u = two_bath_update(m, 0.0, dt);
    const ExactUpdate e = exact_update(o, dt);
    auto q = [&](std::size_t i, std::size_t j) {
        double s = 0.0;
        for (std::size_t k = 0; k < 2; ++k) s += u.noise_root[i * 2 + k] * u.noise_root[j * 2 + k];
        return s;
    };
    EXPECT_TRUE(within(q(0, 0), e.cov_zz, 1e-12 * height_variance(o), "Q zz"));
    EXPECT_TRUE(within(q(0, 1), e.cov_zv, 1e-12 * height_variance(o), "Q zv"));
    EXPECT_TRUE(within(q(1, 1), e.cov_vv, 1e-12 * velocity_variance(o), "Q vv"));
}

TEST(TwoBathSynthetic, MomentsAndStepMeanMatchTheClosedForms) {
    // 4000 independent records of 24 samples at Δ = 0.5 from the stationary distribution: the
    // sample <x_0 x_k>, <ẋ²> and, under a force, <x_k> against the closed forms, each a z-score
    // from the spread over records (independent): |z| <= 3.29 at 1e-3 per check.
    const TwoBathModel m = with_slow_mode(3.0);
    const double dt = 0.5, force = -0.4;
    const std::size_t records = 4000, samples = 24, n = m.hidden.size() + 1;
    const TwoBathUpdate free = two_bath_update(m, 0.0, dt);
    const TwoBathUpdate pushed = two_bath_update(m, force, dt);
    const auto c = two_bath_autocovariance(m, dt, samples);
    const auto mean = two_bath_step_mean(m, force, dt, samples);
    const double t_eff = two_bath_effective_temperature(m);
    std::vector<std::vector<double>> lag(samples), height(samples);
    std::vector<double> velocity2;
    for (std::size_t r = 0; r < records; ++r) {
        const auto start = draw_two_bath_state(m, stream_seed(7, r, 0));
        const auto a = simulate_two_bath(free, start, samples, stream_seed(7, r, 1));
        const auto b = simulate_two_bath(pushed, start, samples, stream_seed(7, r, 2));
        for (std::size_t k = 0; k < samples; ++k) {
            lag[k].push_back(a[0][0] * a[k][0]);
            height[k].push_back(b[k][0]);
        }
        velocity2.push_back(m.mass * a[samples - 1][n] * a[samples - 1][n]);
    }
    for (std::size_t k : {std::size_t{0}, std::size_t{3}, std::size_t{10}, samples - 1}) {
        const auto l = mean_and_standard_error(lag[k]);
        EXPECT_TRUE(z_within(l.mean, c[k], l.error, kZThreshold, "<x0 xk>"));
        const auto h = mean_and_standard_error(height[k]);
        if (k > 0) {
            EXPECT_TRUE(z_within(h.mean, mean[k], h.error, kZThreshold, "<x>_t"));
        }
    }
    const auto v = mean_and_standard_error(velocity2);
    EXPECT_TRUE(z_within(v.mean, t_eff, v.error, kZThreshold, "M <v^2>"));
    // Power: twice the force is told apart at the step's end (|z| above 3.29 + 3).
    const auto other = two_bath_step_mean(m, 2.0 * force, dt, samples);
    const auto h = mean_and_standard_error(height[samples - 1]);
    EXPECT_GT(std::fabs(h.mean - other[samples - 1]) / h.error, kZThreshold + 3.0);
}

} // namespace
} // namespace gfdr::analysis
