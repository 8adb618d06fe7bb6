// The exact discrete-time generator (langevin_synthetic.hpp): its one-step covariance against
// the stationary identity, its sample moments and lag covariances against the closed forms, and
// the mean of synthetic step responses against the paper's closed form.
#include "analysis/langevin_synthetic.hpp"
#include "test_support.hpp"

#include <cmath>

namespace gfdr::analysis {
namespace {

using test::kZThreshold;
using test::within;
using test::z_within;

const LangevinOscillator kUnderdamped{1.7, 0.5, 1.0, 0.5};
const LangevinOscillator kOverdamped{1.0, 5.0, 3.0, 0.8};
const LangevinOscillator kCritical{1.0, 2.0, 2.0, 0.25};

TEST(ExactUpdate, NoiseCovarianceMatchesTheStationaryIdentity) {
    // Σ_Δ = Σ∞ − Φ Σ∞ Φᵀ with Σ∞ = diag(<δZ²>, <V²>). At Δ = 0.5 the identity cancels only
    // ~2 digits, so the two agree to ~1e-13 relative of Σ∞; tolerance 1e-11 · Σ∞.
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical}) {
        const double dt = 0.5;
        const ExactUpdate u = exact_update(o, dt);
        const Propagator& f = u.transition;
        const double szz = height_variance(o), svv = velocity_variance(o);
        const double id_zz = szz - (f.zz * f.zz * szz + f.zv * f.zv * svv);
        const double id_zv = -(f.zz * f.vz * szz + f.zv * f.vv * svv);
        const double id_vv = svv - (f.vz * f.vz * szz + f.vv * f.vv * svv);
        EXPECT_TRUE(within(u.cov_zz, id_zz, 1e-11 * szz, "Σzz"));
        EXPECT_TRUE(within(u.cov_zv, id_zv, 1e-11 * std::sqrt(szz * svv), "Σzv"));
        EXPECT_TRUE(within(u.cov_vv, id_vv, 1e-11 * svv, "Σvv"));
        // The Cholesky factor reproduces Σ_Δ.
        EXPECT_TRUE(within(u.chol_zz * u.chol_zz, u.cov_zz, 1e-14 * szz, "LLᵀ zz"));
        EXPECT_TRUE(
            within(u.chol_zz * u.chol_vz, u.cov_zv, 1e-14 * std::sqrt(szz * svv), "LLᵀ zv"));
        EXPECT_TRUE(
            within(u.chol_vz * u.chol_vz + u.chol_vv * u.chol_vv, u.cov_vv, 1e-14 * svv, "LLᵀ vv"));
        EXPECT_GT(u.cov_zv, 0.0); // the components are correlated: the point of the full covariance
    }
}

TEST(ExactUpdate, SmallIntervalsKeepTheirLeadingOrder) {
    // For Δ → 0: Σ_vv ≈ DΔ, Σ_zv ≈ DΔ²/2, Σ_zz ≈ DΔ³/3 (D = 4μK/M), where the stationary
    // identity would have lost all digits of Σ_zz. Relative corrections are O(μΔ, ΩΔ) ~ 1e-4.
    const LangevinOscillator o = kUnderdamped;
    const double dt = 1e-4, d = velocity_noise_intensity(o);
    const ExactUpdate u = exact_update(o, dt);
    EXPECT_TRUE(within(u.cov_vv / (d * dt), 1.0, 1e-3, "Σvv/(DΔ)"));
    EXPECT_TRUE(within(u.cov_zv / (d * dt * dt / 2), 1.0, 1e-3, "Σzv/(DΔ²/2)"));
    EXPECT_TRUE(within(u.cov_zz / (d * dt * dt * dt / 3), 1.0, 1e-3, "Σzz/(DΔ³/3)"));
    EXPECT_GT(u.chol_vv, 0.0);
}

// Per-realization sample moments over R independent realizations: z-tests against closed forms.
struct Moments {
    std::vector<double> zz, vv, zv, lag_zz;
};
Moments sample_moments(const LangevinOscillator& o, double dt, std::size_t n, std::size_t r,
                       std::size_t lag, std::uint64_t seed) {
    Moments m;
    for (std::size_t i = 0; i < r; ++i) {
        const PhaseSpaceSeries s = simulate_stationary(o, dt, n, stream_seed(seed, i, 0));
        double zz = 0, vv = 0, zv = 0, lz = 0;
        for (std::size_t k = 0; k < n; ++k) {
            zz += s.height[k] * s.height[k];
            vv += s.velocity[k] * s.velocity[k];
            zv += s.height[k] * s.velocity[k];
            if (k + lag < n) lz += s.height[k] * s.height[k + lag];
        }
        m.zz.push_back(zz / n);
        m.vv.push_back(vv / n);
        m.zv.push_back(zv / n);
        m.lag_zz.push_back(lz / (n - lag));
    }
    return m;
}

TEST(Synthetic, StationaryMomentsMatchTheClosedForms) {
    // 64 realizations × 20000 samples; each check a z-test at p = 1e-3 (|z| ≤ 3.29).
    const double dt = 0.1;
    const std::size_t lag = 7;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical}) {
        const Moments m = sample_moments(o, dt, 20000, 64, lag, 11);
        const MeanAndError zz = mean_and_standard_error(m.zz), vv = mean_and_standard_error(m.vv),
                           zv = mean_and_standard_error(m.zv),
                           lz = mean_and_standard_error(m.lag_zz);
        EXPECT_TRUE(z_within(zz.mean, height_variance(o), zz.error, kZThreshold, "<δZ²>"));
        EXPECT_TRUE(z_within(vv.mean, velocity_variance(o), vv.error, kZThreshold, "<V²>"));
        EXPECT_TRUE(z_within(zv.mean, 0.0, zv.error, kZThreshold, "<δZ V>"));
        EXPECT_TRUE(z_within(lz.mean, height_autocovariance(o, lag * dt), lz.error, kZThreshold,
                             "<δZ(0)δZ(7Δ)>"));
        // Power: the same data exclude a 5% wrong Ω (variance 10% off) and a 5% wrong K_COMz.
        LangevinOscillator wrong = o;
        wrong.angular_frequency *= 1.05;
        EXPECT_FALSE(z_within(zz.mean, height_variance(wrong), zz.error, kZThreshold));
        wrong = o;
        wrong.com_kinetic_energy *= 1.05;
        EXPECT_FALSE(z_within(vv.mean, velocity_variance(wrong), vv.error, kZThreshold));
    }
}

TEST(Synthetic, StepResponseMeanMatchesTheClosedForm) {
    // 4000 step realizations from the stationary state; the ensemble mean at times 8 apart
    // (noise correlation e^{−μ·8/2} ≈ 0.14, small enough to test them one by one at p = 1e-3),
    // against <δZ>_t = −(Δg/Ω²)(1 − [e^{At}]_zz). After-dynamics differ from before-dynamics
    // (Ω, μ × 1.1, as after a 10% gravity step), which the mean must not remember.
    const double dt = 0.1, delta_g = 0.5;
    LangevinOscillator after = kUnderdamped;
    after.angular_frequency *= 1.1;
    after.friction *= 1.1;
    const GravityStepExperiment e{kUnderdamped, after, delta_g};
    const auto heights = test::step_heights(e, dt, 401, 4000, 5);
    int rejected = 0;
    for (std::size_t k : {0, 10, 90, 170, 250, 400}) {
        std::vector<double> at_k;
        at_k.reserve(heights.size());
        for (const auto& h : heights) at_k.push_back(h[k]);
        const MeanAndError m = mean_and_standard_error(at_k);
        const double t = k * dt;
        EXPECT_TRUE(z_within(m.mean, step_response_mean(after, delta_g, t), m.error, kZThreshold,
                             "<δZ>_t at t=" + std::to_string(t)));
        // Power: a 25% larger step (z ≈ 5 once relaxed, t ≳ 9) is excluded at the late times.
        if (!z_within(m.mean, step_response_mean(after, 1.25 * delta_g, t), m.error, kZThreshold))
            ++rejected;
    }
    EXPECT_GE(rejected, 3);
}

TEST(Synthetic, SeedsAreReproducibleAndStreamsDiffer) {
    const auto a = simulate_stationary(kUnderdamped, 0.1, 100, 42);
    const auto b = simulate_stationary(kUnderdamped, 0.1, 100, 42);
    EXPECT_EQ(a.height, b.height);
    EXPECT_NE(stream_seed(1, 0, 0), stream_seed(1, 1, 0));
    EXPECT_NE(stream_seed(1, 0, 0), stream_seed(1, 0, 1));
    const auto c = simulate_stationary(kUnderdamped, 0.1, 100, stream_seed(42, 1, 0));
    EXPECT_NE(a.height, c.height);
}

} // namespace
} // namespace gfdr::analysis
