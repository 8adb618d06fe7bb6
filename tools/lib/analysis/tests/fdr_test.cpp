// The FDR comparison (fdr.hpp) on exact synthetic data: stationary Langevin runs for
// ω S/(2 T_eff), gravity-step runs for χ''. The relation holds (band p ≥ 1e-3) with the
// measured T_eff = M<V²>, and the same test fails (p < 1e-3) when T_eff is 10% off either way.
#include "analysis/fdr.hpp"
#include "analysis/langevin_closed_form.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/statistics.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace gfdr::analysis {
namespace {

using test::consistent;
using test::rejected;

struct SyntheticFdrData {
    SpectrumEstimate spectrum;
    std::vector<double> temperatures;
    FrequencyResponse response;
    FrequencyGrid grid;
    std::size_t step_realizations = 0;
    std::size_t stride = 1;
};

// Stationary: 64 realizations × 16 Hann segments of 2048 samples at Δ = 0.1 (Δω = 0.031).
// Steps: 1000 realizations, Δg = 20, T_int = 30 (resolution 2π/30 = 0.21), tail 10.
SyntheticFdrData make_data(const LangevinOscillator& o, std::uint64_t seed) {
    const double dt = 0.1;
    const std::size_t segment = 2048, segments = 16, stationary = 64;
    SyntheticFdrData d;
    std::vector<std::vector<double>> heights;
    for (std::size_t r = 0; r < stationary; ++r) {
        const PhaseSpaceSeries s =
            simulate_stationary(o, dt, segment * segments, stream_seed(seed, r, 1));
        double v2 = 0.0;
        for (double v : s.velocity) v2 += v * v;
        d.temperatures.push_back(o.total_mass * v2 / static_cast<double>(s.velocity.size()));
        heights.push_back(s.height);
    }
    d.spectrum = estimate_power_spectrum(heights, {dt, segment, SpectralWindow::hann, true});

    const double delta_g = 20.0, t_int = 30.0;
    const std::size_t n_int = static_cast<std::size_t>(t_int / dt), n = n_int + 100;
    d.step_realizations = 1000;
    const auto steps = test::step_heights({o, o, delta_g}, dt, n, d.step_realizations, seed + 1);
    const double resolution = d.spectrum.frequency_resolution();
    const std::size_t last = static_cast<std::size_t>(6.0 / resolution);
    d.grid = {resolution, d.spectrum.first_reliable_bin, last - d.spectrum.first_reliable_bin};
    d.response = step_response_spectrum(steps, d.grid, {dt, o.total_mass, delta_g, n_int});
    d.stride = band_stride(resolution, independent_bin_stride(SpectralWindow::hann),
                           2 * std::numbers::pi / t_int);
    return d;
}

TEST(Fdr, HoldsForSyntheticDataAndFailsWithAWrongEffectiveTemperature) {
    const LangevinOscillator cases[] = {{1.7, 0.5, 1.0, 0.5}, {1.0, 2.5, 2.0, 0.75}};
    std::uint64_t seed = 500;
    for (const auto& o : cases) {
        const SyntheticFdrData d = make_data(o, seed += 10);
        EXPECT_EQ(d.stride, 7u);
        std::vector<int> used;
        const FdrComparison fdr = compare_fdr(d.spectrum, d.temperatures, d.response, d.grid,
                                              static_cast<double>(d.step_realizations) - 1.0);
        const ChiSquareSummary good = fdr_band_statistic(fdr, 0.5, 4.0, d.stride, &used);
        EXPECT_TRUE(consistent(good, "FDR with T_eff = M<V²>"));
        EXPECT_GE(good.points, 15u);

        for (double factor : {1.1, 0.9}) {
            std::vector<double> off = d.temperatures;
            for (double& t : off) t *= factor;
            const FdrComparison wrong = compare_fdr(d.spectrum, off, d.response, d.grid,
                                                    static_cast<double>(d.step_realizations) - 1.0);
            const ChiSquareSummary bad = fdr_band_statistic(wrong, 0.5, 4.0, d.stride);
            EXPECT_TRUE(rejected(bad, "FDR with T_eff × " + std::to_string(factor)));
            std::printf("[ stats    ] Ω=%.2f μ=%.2f: T_eff=%.5f (true %.5f) FDR %s | T_eff×%.1f: "
                        "chi2 = %.1f, p = %.2e\n",
                        o.angular_frequency, o.friction, fdr.effective_temperature,
                        2 * o.com_kinetic_energy, test::describe(good).c_str(), factor,
                        bad.chi_square, bad.p_value);
        }
    }
}

TEST(Fdr, LhsIsTheSpectrumOverTwiceTheTemperature) {
    // With identical per-realization temperatures the jackknife reduces to the spectrum's own
    // error: lhs = ω S/(2T), σ_lhs = ω σ_S/(2T) (roundoff).
    SpectrumEstimate s;
    s.per_realization = {{0, 1, 2, 3}, {0, 3, 4, 5}, {0, 2, 3, 4}};
    s.power = {0, 2, 3, 4};
    s.angular_frequency = {0, 0.5, 1.0, 1.5};
    s.segment_length = 6;
    s.sample_interval = 2 * std::numbers::pi / (6 * 0.5);
    const std::vector<double> temperatures(3, 2.0);
    FrequencyResponse r;
    r.angular_frequency = {0.5, 1.0};
    r.imag_part = {0.25, 0.75};
    r.imag_error = {0.1, 0.1};
    const FdrComparison f = compare_fdr(s, temperatures, r, {0.5, 1, 2}, 2.0);
    EXPECT_TRUE(test::within(f.lhs[0], 0.5 * 2 / 4.0, 1e-15, "lhs"));
    const double sigma_s = std::sqrt(((1 - 2) * (1 - 2) + (3 - 2) * (3 - 2) + 0.0) / 2 / 3);
    EXPECT_TRUE(test::within(f.lhs_error[0], 0.5 * sigma_s / 4.0, 1e-15, "lhs error"));
    EXPECT_TRUE(test::within(f.z_score[0], 0.0, 1e-15, "z"));
}

TEST(Fdr, BandStatisticTakesEveryStrideThBinInsideTheBand) {
    FdrComparison f;
    for (int i = 0; i < 10; ++i) {
        f.angular_frequency.push_back(i);
        f.z_score.push_back(1.0);
        f.dof.push_back(std::numeric_limits<double>::infinity());
    }
    std::vector<int> used;
    const ChiSquareSummary c = fdr_band_statistic(f, 2.0, 8.0, 3, &used);
    EXPECT_EQ(c.points, 3u); // bins 2, 5, 8
    EXPECT_EQ(used, (std::vector<int>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0}));
    EXPECT_EQ(band_stride(0.1, 2, 0.35), 4u);
    EXPECT_EQ(band_stride(0.1, 2, 0.1), 2u);
}

TEST(FdrScale, RecoversTheTemperatureAndRejectsAFivePercentWrongOne) {
    // The fitted T_FDR / T_eff is 1 within its error with the measured T_eff, and a 5% wrong
    // T_eff, which the band's chi^2 need not reject, moves it by ~5 errors.
    const LangevinOscillator o{1.7, 0.5, 1.0, 0.5};
    const SyntheticFdrData d = make_data(o, 900);
    const FdrComparison fdr = compare_fdr(d.spectrum, d.temperatures, d.response, d.grid,
                                          static_cast<double>(d.step_realizations) - 1.0);
    const FdrScale fit = fit_fdr_scale(fdr, 0.5, 4.0, d.stride);
    EXPECT_TRUE(test::z_within(fit.ratio, 1.0, fit.error, test::kZThreshold, "T_FDR / T_eff"));
    EXPECT_LT(fit.error, 0.015); // fine enough for a 5% test
    std::vector<double> hot = d.temperatures;
    for (double& t : hot) t *= 1.05;
    const FdrComparison wrong = compare_fdr(d.spectrum, hot, d.response, d.grid,
                                            static_cast<double>(d.step_realizations) - 1.0);
    const FdrScale off = fit_fdr_scale(wrong, 0.5, 4.0, d.stride);
    EXPECT_FALSE(test::z_within(off.ratio, 1.0, off.error, test::kZThreshold, "T_eff x 1.05"));
    const ChiSquareSummary band = fdr_band_statistic(wrong, 0.5, 4.0, d.stride);
    std::printf("[ stats    ] T_FDR / T_eff = %.4f +- %.4f; with T_eff x 1.05: %.4f +- %.4f "
                "(band chi2 %s)\n",
                fit.ratio, fit.error, off.ratio, off.error, test::describe(band).c_str());
}

TEST(FdrScale, ExactRatioAndItsErrorsFromBothSides) {
    FdrComparison f;
    for (int i = 0; i < 6; ++i) {
        f.angular_frequency.push_back(i);
        f.rhs.push_back(1.0 + i);
        f.rhs_error.push_back(0.1);
        f.lhs.push_back(2.0 * (1.0 + i));
        f.lhs_error.push_back(0.0);
        f.z_score.push_back(0.0);
        f.dof.push_back(10.0);
    }
    // Bins 1, 3, 5: sum of rhs^2 = 4 + 16 + 36; error = kappa sigma_r / sqrt(sum rhs^2).
    const FdrScale fit = fit_fdr_scale(f, 1.0, 5.0, 2);
    EXPECT_EQ(fit.bins, (std::vector<std::size_t>{1, 3, 5}));
    EXPECT_TRUE(test::within(fit.ratio, 2.0, 1e-9, "ratio"));
    EXPECT_TRUE(test::within(fit.error, 2.0 * 0.1 / std::sqrt(56.0), 1e-9, "error"));
    // Replicates equal to lhs: only the right side's part remains, the same number.
    const std::vector<std::vector<double>> same(4, f.lhs);
    EXPECT_TRUE(test::within(fdr_scale_error(f, fit, same), fit.error, 1e-9, "rhs part"));
    // Replicates scaled by 1 +- 0.01 (a common factor, correlated over the bins): jackknife
    // variance (G-1)/G sum (k_g - mean)^2 = 3/4 * 4 * (0.02)^2 for G = 4.
    std::vector<std::vector<double>> scaled;
    for (const double factor : {1.01, 0.99, 1.01, 0.99}) {
        scaled.push_back(f.lhs);
        for (double& v : scaled.back()) v *= factor;
    }
    const double expected = std::sqrt(3.0 * 0.02 * 0.02 + fit.error * fit.error);
    EXPECT_TRUE(test::within(fdr_scale_error(f, fit, scaled), expected, 1e-9, "both parts"));
    EXPECT_THROW(fit_fdr_scale(f, 10.0, 20.0, 1), std::invalid_argument);
    EXPECT_THROW(fdr_scale_error(f, fit, {f.lhs}), std::invalid_argument);
    EXPECT_THROW(fdr_scale_error(f, fit, {f.lhs, {1.0}}), std::invalid_argument);
}

TEST(FdrScale, JackknifeOfBothSidesIsExactAndCarriesTheirCorrelation) {
    FdrComparison f;
    for (int i = 0; i < 6; ++i) {
        f.angular_frequency.push_back(i);
        f.rhs.push_back(1.0 + i);
        f.rhs_error.push_back(0.1);
        f.lhs.push_back(2.0 * (1.0 + i));
        f.lhs_error.push_back(0.05);
        f.z_score.push_back(0.0);
        f.dof.push_back(10.0);
    }
    const FdrScale fit = fit_fdr_scale(f, 1.0, 5.0, 2);
    // Replicate g: lhs times a_g, rhs times b_g, so kappa_g = 2 a_g / b_g exactly.
    auto replicates = [](const std::vector<double>& side, const std::vector<double>& factors) {
        std::vector<std::vector<double>> out;
        for (const double factor : factors) {
            out.push_back(side);
            for (double& v : out.back()) v *= factor;
        }
        return out;
    };
    const std::vector<double> ones(4, 1.0), wobble{1.01, 0.99, 1.01, 0.99};
    // Only the left side varies: (G-1)/G sum (k_g - mean)^2 = 3/4 * 4 * (0.02)^2.
    EXPECT_TRUE(test::within(
        fdr_scale_jackknife_error(f, fit, replicates(f.lhs, wobble), replicates(f.rhs, ones)),
        std::sqrt(3.0) * 0.02, 1e-9, "left side only"));
    // Both sides move together (one factor common to a group's two sides): kappa never moves.
    EXPECT_TRUE(test::within(
        fdr_scale_jackknife_error(f, fit, replicates(f.lhs, wobble), replicates(f.rhs, wobble)),
        0.0, 1e-9, "correlated sides"));
    EXPECT_THROW(fdr_scale_jackknife_error(f, fit, {f.lhs}, {f.rhs}), std::invalid_argument);
    EXPECT_THROW(fdr_scale_jackknife_error(f, fit, replicates(f.lhs, wobble), {f.rhs, f.rhs}),
                 std::invalid_argument);
    EXPECT_THROW(fdr_scale_jackknife_error(f, fit, {f.lhs, {1.0}}, {f.rhs, f.rhs}),
                 std::invalid_argument);
}

// The mean over the groups of a side (group by bin) without group `left_out` (none when it is
// out of range).
std::vector<double> mean_without(const std::vector<std::vector<double>>& side, int left_out) {
    const int groups = static_cast<int>(side.size());
    const std::size_t bins = side.front().size();
    std::vector<double> mean(bins, 0.0);
    for (int g = 0; g < groups; ++g)
        if (g != left_out)
            for (std::size_t j = 0; j < bins; ++j)
                mean[j] += side[g][j] / (groups - (left_out < groups ? 1 : 0));
    return mean;
}

TEST(FdrScale, JackknifeMatchesTheSpreadWhenTheBinsAreAntiCorrelated) {
    // 300 bands of 12 bins from 32 groups each; each group's right side has noise
    // x_j = n_j - 0.3 (n_{j-1} + n_{j+1}) (neighbours correlated -0.51, as a tapered response
    // window makes them). The fitted ratio's spread matches the mean jackknife error over the
    // groups within 15%; the linearised error, which takes the bins as independent, is more
    // than 1.5 times the spread.
    std::mt19937_64 generator(2027);
    auto normal = [&] { // Box-Muller: the same numbers with any standard library
        const double u = (static_cast<double>(generator() >> 11) + 0.5) * 0x1p-53;
        const double v = static_cast<double>(generator() >> 11) * 0x1p-53;
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    };
    constexpr int trials = 300, groups = 32, bins = 12;
    double sum = 0.0, sum2 = 0.0, jackknife = 0.0, linearised = 0.0;
    for (int t = 0; t < trials; ++t) {
        std::vector<std::vector<double>> lhs(groups), rhs(groups);
        for (int g = 0; g < groups; ++g) {
            std::vector<double> n(bins + 2);
            for (double& v : n) v = normal();
            for (int j = 0; j < bins; ++j) {
                const double truth = 1.0 + 0.5 * j;
                lhs[g].push_back(truth * (1.0 + 0.02 * normal()));
                rhs[g].push_back(truth * (1.0 + 0.1 * (n[j + 1] - 0.3 * (n[j] + n[j + 2]))));
            }
        }
        FdrComparison f;
        f.lhs = mean_without(lhs, groups);
        f.rhs = mean_without(rhs, groups);
        std::vector<std::vector<double>> lhs_replicates, rhs_replicates;
        for (int g = 0; g < groups; ++g) {
            lhs_replicates.push_back(mean_without(lhs, g));
            rhs_replicates.push_back(mean_without(rhs, g));
        }
        for (int j = 0; j < bins; ++j) {
            f.angular_frequency.push_back(j);
            std::vector<double> l, r;
            for (int g = 0; g < groups; ++g) {
                l.push_back(lhs_replicates[g][j]);
                r.push_back(rhs_replicates[g][j]);
            }
            f.lhs_error.push_back(std::sqrt(jackknife_variance(l)));
            f.rhs_error.push_back(std::sqrt(jackknife_variance(r)));
            f.z_score.push_back(0.0);
            f.dof.push_back(groups - 1.0);
        }
        const FdrScale fit = fit_fdr_scale(f, 0.0, bins - 1.0, 1);
        sum += fit.ratio;
        sum2 += fit.ratio * fit.ratio;
        jackknife += fdr_scale_jackknife_error(f, fit, lhs_replicates, rhs_replicates) / trials;
        linearised += fit.error / trials;
    }
    const double mean = sum / trials, spread = std::sqrt(sum2 / trials - mean * mean);
    EXPECT_TRUE(test::within(spread / jackknife, 1.0, 0.15, "spread / jackknife error"));
    EXPECT_GT(linearised, 1.5 * spread);
    std::printf("[ stats    ] spread %.4f, mean jackknife error %.4f, mean linearised error %.4f\n",
                spread, jackknife, linearised);
}

TEST(FdrScale, UnbiasedAndCalibratedWhenBothSidesAreNoisy) {
    // 1000 bands of 16 bins, true lhs = rhs, noise 10% on lhs and 30% on rhs (a preview's
    // chi'' near its peak): the fitted ratio's bias is below a quarter of its error (a
    // regression of lhs on rhs is biased by about -1 error), and the spread of the fits matches
    // their mean quoted error within 15%.
    std::mt19937_64 generator(2026);
    auto normal = [&] { // Box-Muller: the same numbers with any standard library
        const double u = (static_cast<double>(generator() >> 11) + 0.5) * 0x1p-53;
        const double v = static_cast<double>(generator() >> 11) * 0x1p-53;
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    };
    const int trials = 1000;
    double sum = 0.0, sum2 = 0.0, quoted = 0.0;
    for (int t = 0; t < trials; ++t) {
        FdrComparison f;
        for (int i = 0; i < 16; ++i) {
            const double truth = 1.0 + 0.5 * i;
            f.angular_frequency.push_back(i);
            f.lhs_error.push_back(0.1 * truth);
            f.rhs_error.push_back(0.3 * truth);
            f.lhs.push_back(truth + f.lhs_error.back() * normal());
            f.rhs.push_back(truth + f.rhs_error.back() * normal());
            f.z_score.push_back(0.0);
            f.dof.push_back(1e9);
        }
        const FdrScale fit = fit_fdr_scale(f, 0.0, 15.0, 1);
        sum += fit.ratio;
        sum2 += fit.ratio * fit.ratio;
        quoted += fit.error / trials;
    }
    const double mean = sum / trials, spread = std::sqrt(sum2 / trials - mean * mean);
    EXPECT_TRUE(test::within(mean, 1.0, 0.25 * quoted, "mean fitted ratio"));
    EXPECT_TRUE(test::within(spread / quoted, 1.0, 0.15, "spread / quoted error"));
    std::printf("[ stats    ] mean ratio %.4f, spread %.4f, mean quoted error %.4f\n", mean, spread,
                quoted);
}

} // namespace
} // namespace gfdr::analysis
