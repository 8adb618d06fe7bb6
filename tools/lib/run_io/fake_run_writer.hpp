// Fake `simulate` run directories made of exact Langevin data (langevin_synthetic.hpp), so that
// `analyze` can be tested end to end, and tried, before the engine exists. Z = Z̄ + δZ with δZ
// the paper's oscillator at Ω = Ω̂ g/c, μ = μ̂ g/c, c = (2K̄)^{1/2}, M = N; V_z = dδZ/dt; K a slow
// Ornstein–Uhlenbeck-like fluctuation around K̄ (an overdamped oscillator), Kz = K/2 = Kx;
// profile.tsv an isothermal atmosphere n(z) ∝ e^{−z/l}, l = c²/g. A step run switches on
// g → g + Δg at `step_time` with Ω, μ scaled by λ = (g + Δg)/g, the paper's time-scale
// assumption behind Eq. (scaling), so that the scaling relation recovers χ(ω; g) exactly.
#pragma once

#include <cstdint>
#include <filesystem>

namespace gfdr::analysis {

struct FakeSceneSpec {
    long long particles = 5000;
    double width = 100.0;
    double gravity = 0.01;
    double restitution = 0.99;
    double mean_kinetic_energy = 0.5;   // K̄ per disk: c = 1
    double effective_temperature = 1.5; // T_eff = 2 K̄_COMz = M <V²> (non-equipartition)
    double mu_hat = 0.5;
    double omega_hat = 1.7;
    double sample_interval = 5.0;
    std::size_t samples = 16384;
    // Gravity step (used by write_fake_run when with_step is true).
    double step_delta = 0.001; // Δg (either sign, g + Δg > 0)
    std::size_t pre_step_samples = 200;
    double kinetic_noise = 1e-3; // relative size of the K(t) fluctuation
};

// Writes timeseries.tsv, profile.tsv and summary.json into `directory` (created if needed).
void write_fake_run(const std::filesystem::path& directory, const FakeSceneSpec& spec,
                    std::uint64_t seed, long long realization, bool with_step);

} // namespace gfdr::analysis
