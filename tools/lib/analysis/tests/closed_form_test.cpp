// The closed forms themselves (langevin_closed_form.hpp) against each other and against
// numerical integration: the paper's S, χ', χ'' (Eqs. powerspectrum, chi', chi"), the FDR
// Eq. (fdt) they imply, and the step-response mean.
#include "analysis/langevin_closed_form.hpp"
#include "test_support.hpp"

#include <gsl/gsl_integration.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace gfdr::analysis {
namespace {

using test::within;

const LangevinOscillator kUnderdamped{1.7, 0.5, 1.0, 0.5};
const LangevinOscillator kOverdamped{1.0, 5.0, 3.0, 0.8};
const LangevinOscillator kCritical{1.0, 2.0, 2.0, 0.25};

// GSL QAGI / QAWF for the closed forms' integrals; the quadrature is asked for a relative
// error of 1e-10, so comparisons use 1e-8 (a factor 100 for the estimate being an estimate).
class Integrator {
  public:
    Integrator()
        : w_(gsl_integration_workspace_alloc(2000)), c_(gsl_integration_workspace_alloc(2000)) {
        qawo_ = gsl_integration_qawo_table_alloc(1.0, 1.0, GSL_INTEG_COSINE, 50);
    }
    ~Integrator() {
        gsl_integration_qawo_table_free(qawo_);
        gsl_integration_workspace_free(c_);
        gsl_integration_workspace_free(w_);
    }
    // ∫_{−∞}^{∞} f
    double whole_line(const std::function<double(double)>& f) {
        gsl_function g{&call, const_cast<std::function<double(double)>*>(&f)};
        double result = 0.0, error = 0.0;
        gsl_integration_qagi(&g, 0.0, 1e-10, 2000, w_, &result, &error);
        return result;
    }
    // ∫_0^∞ f(t) cos(ωt) or sin(ωt) dt
    double fourier(const std::function<double(double)>& f, double omega, bool cosine) {
        gsl_integration_qawo_table_set(qawo_, omega, 1.0,
                                       cosine ? GSL_INTEG_COSINE : GSL_INTEG_SINE);
        gsl_function g{&call, const_cast<std::function<double(double)>*>(&f)};
        double result = 0.0, error = 0.0;
        gsl_integration_qawf(&g, 0.0, 1e-12, 2000, w_, c_, qawo_, &result, &error);
        return result;
    }

  private:
    static double call(double x, void* p) {
        return (*static_cast<std::function<double(double)>*>(p))(x);
    }
    gsl_integration_workspace* w_;
    gsl_integration_workspace* c_;
    gsl_integration_qawo_table* qawo_;
};

TEST(ClosedForm, FdrIdentityOfTheLangevinModel) {
    // Eq. (fdt): ω S/(2 T_eff) = χ'' with T_eff = 2 K_COMz, to roundoff (a few ulps).
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical})
        for (double omega : {0.01, 0.3, 1.0, 1.7, 4.0, 30.0}) {
            const double lhs =
                omega * power_spectrum(o, omega) / (2.0 * 2.0 * o.com_kinetic_energy);
            const double rhs = response_imag(o, omega);
            EXPECT_TRUE(within(lhs, rhs, 8 * std::numeric_limits<double>::epsilon() * rhs, "FDR"));
        }
}

TEST(ClosedForm, SpectrumIntegratesToTheHeightVariance) {
    // Parseval for the model: ∫ S dω/2π = <δZ²> = 2 K_COMz/(M Ω²).
    Integrator integrator;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical}) {
        const double integral = integrator.whole_line([&](double w) {
            return power_spectrum(o, w);
        }) / (2 * std::numbers::pi);
        EXPECT_TRUE(within(integral, height_variance(o), 1e-8 * height_variance(o), "∫S dω/2π"));
    }
}

TEST(ClosedForm, SpectrumIsTheTransformOfTheAutocovariance) {
    // Wiener–Khinchin, Eq. (psdefinition): S(ω) = 2 ∫_0^∞ C(t) cos ωt dt.
    Integrator integrator;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical})
        for (double omega : {0.2, 1.0, 2.5}) {
            const double s =
                2.0 * integrator.fourier([&](double t) { return height_autocovariance(o, t); },
                                         omega, true);
            EXPECT_TRUE(within(s, power_spectrum(o, omega), 1e-8 * power_spectrum(o, omega), "S"));
        }
}

TEST(ClosedForm, ResponseIsTheTransformOfTheGreenFunction) {
    // χ(ω) = ∫_0^∞ G(t)/M e^{−iωt} dt: χ' = ∫ G cos /M, χ'' = ∫ G sin /M.
    Integrator integrator;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical})
        for (double omega : {0.2, 1.0, 2.5}) {
            const auto g = [&](double t) { return green_function(o, t) / o.total_mass; };
            const double re = integrator.fourier(g, omega, true);
            const double im = integrator.fourier(g, omega, false);
            EXPECT_TRUE(within(re, response_real(o, omega),
                               1e-8 * std::abs(response_imag(o, omega)) + 1e-12, "chi'"));
            EXPECT_TRUE(
                within(im, response_imag(o, omega), 1e-8 * response_imag(o, omega), "chi''"));
        }
}

TEST(ClosedForm, StepMeanDecaysWithTheGreenFunction) {
    // −d<δZ>_t/dt /(MΔg) = G(t)/M, checked by a central difference with h = 1e-5:
    // truncation ~h²|δZ'''| ≈ 1e-10, roundoff ~ε|δZ|/h ≈ 1e-11; tolerance 1e-8.
    const double delta_g = 0.3, h = 1e-5;
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical})
        for (double t : {0.1, 1.0, 3.0, 10.0}) {
            const double derivative =
                (step_response_mean(o, delta_g, t + h) - step_response_mean(o, delta_g, t - h)) /
                (2 * h);
            EXPECT_TRUE(within(-derivative / delta_g, green_function(o, t), 1e-8, "G(t)"));
        }
    EXPECT_EQ(step_response_mean(kUnderdamped, 0.3, 0.0), 0.0);
    EXPECT_TRUE(
        within(step_response_mean(kUnderdamped, 0.3, 200.0), -0.3 / (1.7 * 1.7), 1e-15, "δZ(∞)"));
}

TEST(ClosedForm, PropagatorIsContinuousThroughCriticalDamping) {
    // The under-, over- and critically damped branches meet: μ = 2Ω(1 ± 1e-9) against μ = 2Ω
    // differ by O(1e-9) relative in e^{At}, so 1e-7 absolute is generous and catches a wrong
    // branch.
    for (double t : {0.01, 0.5, 2.0, 8.0}) {
        const Propagator c = propagator(kCritical, t);
        for (double eps : {-1e-9, 1e-9}) {
            const LangevinOscillator near{1.0, 2.0 * (1 + eps), 1.0, 0.5};
            const Propagator p = propagator(near, t);
            EXPECT_TRUE(within(p.zz, c.zz, 1e-7, "zz"));
            EXPECT_TRUE(within(p.zv, c.zv, 1e-7, "zv"));
            EXPECT_TRUE(within(p.vz, c.vz, 1e-7, "vz"));
            EXPECT_TRUE(within(p.vv, c.vv, 1e-7, "vv"));
        }
    }
}

TEST(ClosedForm, PropagatorIsASemigroup) {
    // e^{A(t+s)} = e^{At} e^{As} to roundoff (products of O(1) numbers: 1e-13 absolute).
    for (const auto& o : {kUnderdamped, kOverdamped, kCritical}) {
        const Propagator a = propagator(o, 0.7), b = propagator(o, 1.3), ab = propagator(o, 2.0);
        EXPECT_TRUE(within(a.zz * b.zz + a.zv * b.vz, ab.zz, 1e-13, "zz"));
        EXPECT_TRUE(within(a.zz * b.zv + a.zv * b.vv, ab.zv, 1e-13, "zv"));
        EXPECT_TRUE(within(a.vz * b.zz + a.vv * b.vz, ab.vz, 1e-13, "vz"));
        EXPECT_TRUE(within(a.vz * b.zv + a.vv * b.vv, ab.vv, 1e-13, "vv"));
    }
}

TEST(ClosedForm, OverdampedPropagatorDoesNotOverflow) {
    // cosh(κt) alone overflows at κt > 710; folded with e^{−μt/2} it must stay finite.
    const LangevinOscillator strongly_overdamped{1.0, 400.0, 1.0, 0.5};
    const Propagator p = propagator(strongly_overdamped, 10.0);
    EXPECT_TRUE(std::isfinite(p.zz) && std::isfinite(p.vv));
    EXPECT_GT(p.zz, 0.0);
}

TEST(ClosedForm, RejectsInvalidParameters) {
    EXPECT_THROW(validate({0.0, 1.0, 1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(validate({1.0, -1.0, 1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(validate({1.0, 1.0, std::nan(""), 1.0}), std::invalid_argument);
}

} // namespace
} // namespace gfdr::analysis
