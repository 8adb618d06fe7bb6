// The scaled forms and dimensionless numbers (scaling.hpp) against the paper's statements.
#include "analysis/langevin_closed_form.hpp"
#include "analysis/scaling.hpp"
#include "test_support.hpp"

#include <limits>

namespace gfdr::analysis {
namespace {

using test::within;

TEST(Scaling, ScaledClosedFormsAreTheUnscaledOnesInScaledVariables) {
    // Eqs. (scps), (scaledchireal), (scaledchiimag) with Ω = Ω̂ g/c, μ = μ̂ g/c, to roundoff.
    const ScaleFactors s{0.7, 1e-3, 2.3, 5000.0};
    const double mu_hat = 0.5, omega_hat = 1.7;
    const double rate = s.gravity / s.thermal_velocity;
    const LangevinOscillator o{omega_hat * rate, mu_hat * rate, s.total_mass, s.com_kinetic_energy};
    for (double w_hat : {0.1, 1.0, 1.7, 3.0}) {
        const double w = w_hat / s.time_scale();
        EXPECT_DOUBLE_EQ(scaled_frequency(w, s), w_hat);
        const double tol = 32 * std::numeric_limits<double>::epsilon();
        const double sh = scaled_power_spectrum(mu_hat, omega_hat, w_hat);
        EXPECT_TRUE(within(scaled_power(power_spectrum(o, w), s), sh, tol * sh, "S_hat"));
        const double re = scaled_response_real(mu_hat, omega_hat, w_hat);
        const double im = scaled_response_imag(mu_hat, omega_hat, w_hat);
        EXPECT_TRUE(
            within(scaled_response(response_real(o, w), s), re, tol * std::abs(re), "chi_hat'"));
        EXPECT_TRUE(within(scaled_response(response_imag(o, w), s), im, tol * im, "chi_hat''"));
    }
}

TEST(Scaling, DimensionlessNumbersOfThePapersRuns) {
    // Sec. IV: N = 5000, L = 100 give N_z = 50, and r = 0.99 .. 0.999 give 0.05 ≤ X ≤ 0.5 and
    // 1.98 ≤ Λ < 6.25 (the paper rounds; we check to the printed digits).
    const DimensionlessNumbers a = dimensionless_numbers(5000, 100, 0.99, 1e-3, 0.5);
    EXPECT_DOUBLE_EQ(a.monolayers, 50.0);
    EXPECT_TRUE(within(a.inelasticity_number, 0.5, 1e-12, "X(r=0.99)"));
    EXPECT_TRUE(within(a.lambda, 6.25, 0.005, "Λ(r=0.99)"));
    const DimensionlessNumbers b = dimensionless_numbers(5000, 100, 0.999, 1e-3, 0.5);
    EXPECT_TRUE(within(b.inelasticity_number, 0.05, 1e-12, "X(r=0.999)"));
    EXPECT_TRUE(within(b.lambda, 1.98, 0.005, "Λ(r=0.999)"));
    EXPECT_DOUBLE_EQ(b.thermal_velocity, 1.0);
    EXPECT_DOUBLE_EQ(b.length_scale, 1000.0);
    EXPECT_DOUBLE_EQ(b.time_scale, 1000.0);
    EXPECT_DOUBLE_EQ(b.thermal_time_estimate, 50000.0);
    const DimensionlessNumbers elastic = dimensionless_numbers(5000, 100, 1.0, 1e-2, 1.0);
    EXPECT_EQ(elastic.lambda, 0.0);
    EXPECT_TRUE(std::isinf(elastic.dissipation_time_estimate));
}

} // namespace
} // namespace gfdr::analysis
