// The paper's scaled forms and dimensionless numbers (Secs. II B, IV B, IV C). Units: m = σ = 1,
// k_B T0 = 1, so that N_z = N σ/L (monolayers at rest) for disks on a bottom of width L.
//   c = (2 K̄/m)^{1/2}, ω̂ = ω c/g, Ŝ(ω̂) = S(ω̂ g/c) / [4 (c/g)³ K̄_COMz/M],  Eq. (scps)
//   χ̂(ω̂) = χ(ω̂ g/c) M g²/c²,                                            Eqs. (scaledchi...)
//   Ω = Ω̂ g/c, μ = μ̂ g/c,                                                Eq. (coefficients)
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

namespace gfdr::analysis {

struct ScaleFactors {
    double thermal_velocity = 1.0;                                   // c = (2 K̄/m)^{1/2}
    double gravity = 1.0;                                            // g
    double com_kinetic_energy = 0.5;                                 // K̄_COMz
    double total_mass = 1.0;                                         // M
    double time_scale() const { return thermal_velocity / gravity; } // c/g
};

inline double thermal_velocity(double mean_kinetic_energy_per_particle,
                               double particle_mass = 1.0) {
    return std::sqrt(2.0 * mean_kinetic_energy_per_particle / particle_mass);
}

inline double scaled_frequency(double omega, const ScaleFactors& s) {
    return omega * s.time_scale();
}

// Ŝ per unit S: 1 / [4 (c/g)³ K̄_COMz / M].
inline double spectrum_scale(const ScaleFactors& s) {
    const double t = s.time_scale();
    return 1.0 / (4.0 * t * t * t * s.com_kinetic_energy / s.total_mass);
}
inline double scaled_power(double power, const ScaleFactors& s) {
    return power * spectrum_scale(s);
}

// χ̂ per unit χ: M g²/c².
inline double response_scale(const ScaleFactors& s) {
    const double t = s.time_scale();
    return s.total_mass / (t * t);
}
inline double scaled_response(double chi, const ScaleFactors& s) {
    return chi * response_scale(s);
}

// The system's dimensionless numbers and time scales, Eqs. (lambda), (timescales).
struct DimensionlessNumbers {
    double monolayers = 0.0;                // N_z = N σ / L
    double lambda = 0.0;                    // Λ = (√π/2) N_z (1 − r²)^{1/2}
    double inelasticity_number = 0.0;       // X = N_z (1 − r)
    double thermal_velocity = 0.0;          // c
    double length_scale = 0.0;              // l = c²/g
    double time_scale = 0.0;                // c/g (τ_osc ~ τ_p ~ c/g)
    double thermal_time_estimate = 0.0;     // τ_therm ~ N_z c/g
    double dissipation_time_estimate = 0.0; // τ_diss ~ [N_z (1 − r²)]^{-1} c/g (∞ for r = 1)
};

inline DimensionlessNumbers dimensionless_numbers(double particles, double width,
                                                  double restitution, double gravity,
                                                  double mean_kinetic_energy,
                                                  double particle_diameter = 1.0,
                                                  double particle_mass = 1.0) {
    DimensionlessNumbers d;
    d.monolayers = particles * particle_diameter / width;
    const double one_minus_r_sq = (1.0 - restitution) * (1.0 + restitution);
    d.lambda = 0.5 * std::sqrt(std::numbers::pi) * d.monolayers * std::sqrt(one_minus_r_sq);
    d.inelasticity_number = d.monolayers * (1.0 - restitution);
    d.thermal_velocity = thermal_velocity(mean_kinetic_energy, particle_mass);
    d.length_scale = d.thermal_velocity * d.thermal_velocity / gravity;
    d.time_scale = d.thermal_velocity / gravity;
    d.thermal_time_estimate = d.monolayers * d.time_scale;
    d.dissipation_time_estimate = one_minus_r_sq > 0.0
                                      ? d.time_scale / (d.monolayers * one_minus_r_sq)
                                      : std::numeric_limits<double>::infinity();
    return d;
}

} // namespace gfdr::analysis
