#include "langevin_closed_form.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gfdr::analysis {

namespace {

// e^{−μt/2} c(t) and e^{−μt/2} s(t) (see Propagator). The decay factor is folded in so that
// the overdamped cosh/sinh never overflow, and sinh(κt)/κ is formed with expm1 so that it
// stays accurate as κ → 0 (near critical damping).
struct DampedKernel {
    double c;
    double s;
};

DampedKernel damped_kernel(double omega0_sq_signed, double mu, double t) {
    // omega0_sq_signed = Ω² − μ²/4: > 0 underdamped, < 0 overdamped.
    const double decay = std::exp(-0.5 * mu * t);
    if (omega0_sq_signed > 0.0) {
        const double omega0 = std::sqrt(omega0_sq_signed);
        const double x = omega0 * t;
        // sin(x)/x loses nothing for tiny x if taken from its series.
        const double sinc = std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
        return {decay * std::cos(x), decay * t * sinc};
    }
    if (omega0_sq_signed < 0.0) {
        const double kappa = std::sqrt(-omega0_sq_signed);
        // e^{−μt/2} cosh κt = e^{(κ−μ/2)t} (1 + e^{−2κt})/2, and likewise for sinh.
        const double slow = std::exp((kappa - 0.5 * mu) * t);
        const double one_minus = -std::expm1(-2.0 * kappa * t);
        return {slow * (2.0 - one_minus) * 0.5, slow * one_minus / (2.0 * kappa)};
    }
    return {decay, decay * t};
}

// Ω² − μ²/4 as a product, so that it is accurate near critical damping.
double signed_omega0_squared(const LangevinOscillator& o) {
    return (o.angular_frequency - 0.5 * o.friction) * (o.angular_frequency + 0.5 * o.friction);
}

} // namespace

void validate(const LangevinOscillator& o) {
    const auto check = [](double value, const char* name) {
        if (!(std::isfinite(value) && value > 0.0))
            throw std::invalid_argument(std::string("LangevinOscillator: ") + name +
                                        " must be finite and > 0, got " + std::to_string(value));
    };
    check(o.angular_frequency, "angular_frequency");
    check(o.friction, "friction");
    check(o.total_mass, "total_mass");
    check(o.com_kinetic_energy, "com_kinetic_energy");
}

double velocity_variance(const LangevinOscillator& o) {
    return 2.0 * o.com_kinetic_energy / o.total_mass;
}

double height_variance(const LangevinOscillator& o) {
    return velocity_variance(o) / (o.angular_frequency * o.angular_frequency);
}

double velocity_noise_intensity(const LangevinOscillator& o) {
    return 4.0 * o.friction * o.com_kinetic_energy / o.total_mass;
}

Propagator propagator(const LangevinOscillator& o, double t) {
    const DampedKernel k = damped_kernel(signed_omega0_squared(o), o.friction, t);
    const double half_mu = 0.5 * o.friction;
    const double omega_sq = o.angular_frequency * o.angular_frequency;
    return {k.c + half_mu * k.s, k.s, -omega_sq * k.s, k.c - half_mu * k.s};
}

double green_function(const LangevinOscillator& o, double t) {
    return damped_kernel(signed_omega0_squared(o), o.friction, t).s;
}

double height_autocovariance(const LangevinOscillator& o, double t) {
    return height_variance(o) * propagator(o, std::abs(t)).zz;
}

namespace {
double denominator(double omega_sq_0, double mu, double omega) {
    const double detuning = omega_sq_0 - omega * omega;
    return detuning * detuning + (mu * omega) * (mu * omega);
}
} // namespace

double power_spectrum(const LangevinOscillator& o, double omega) {
    const double omega_sq = o.angular_frequency * o.angular_frequency;
    return 4.0 * o.friction * o.com_kinetic_energy / o.total_mass /
           denominator(omega_sq, o.friction, omega);
}

double response_real(const LangevinOscillator& o, double omega) {
    const double omega_sq = o.angular_frequency * o.angular_frequency;
    return (omega_sq - omega * omega) / (o.total_mass * denominator(omega_sq, o.friction, omega));
}

double response_imag(const LangevinOscillator& o, double omega) {
    const double omega_sq = o.angular_frequency * o.angular_frequency;
    return o.friction * omega / (o.total_mass * denominator(omega_sq, o.friction, omega));
}

double step_response_mean(const LangevinOscillator& after, double delta_g, double t) {
    const double omega_sq = after.angular_frequency * after.angular_frequency;
    return -(delta_g / omega_sq) * (1.0 - propagator(after, t).zz);
}

double scaled_power_spectrum(double mu_hat, double omega_hat_0, double omega_hat) {
    return mu_hat / denominator(omega_hat_0 * omega_hat_0, mu_hat, omega_hat);
}

double scaled_response_real(double mu_hat, double omega_hat_0, double omega_hat) {
    const double omega_sq = omega_hat_0 * omega_hat_0;
    return (omega_sq - omega_hat * omega_hat) / denominator(omega_sq, mu_hat, omega_hat);
}

double scaled_response_imag(double mu_hat, double omega_hat_0, double omega_hat) {
    return mu_hat * omega_hat / denominator(omega_hat_0 * omega_hat_0, mu_hat, omega_hat);
}

} // namespace gfdr::analysis
