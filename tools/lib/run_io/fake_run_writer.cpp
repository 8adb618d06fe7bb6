#include "fake_run_writer.hpp"

#include "analysis/langevin_synthetic.hpp"
#include "analysis/scaling.hpp"
#include "tsv_table.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace gfdr::analysis {

namespace {

void write_file(const std::filesystem::path& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << content;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

} // namespace

void write_fake_run(const std::filesystem::path& directory, const FakeSceneSpec& spec,
                    std::uint64_t seed, long long realization, bool with_step) {
    std::filesystem::create_directories(directory);
    const double mass = static_cast<double>(spec.particles);
    const double c = thermal_velocity(spec.mean_kinetic_energy);
    const double rate = spec.gravity / c;
    const LangevinOscillator before{spec.omega_hat * rate, spec.mu_hat * rate, mass,
                                    0.5 * spec.effective_temperature};
    const double dt = spec.sample_interval;
    const std::uint64_t stream = stream_seed(seed, static_cast<std::uint64_t>(realization), 0);

    PhaseSpaceSeries motion;
    double step_time = 0.0;
    if (with_step) {
        const double lambda = (spec.gravity + spec.step_delta) / spec.gravity;
        LangevinOscillator after = before;
        after.angular_frequency *= lambda;
        after.friction *= lambda;
        motion = simulate_gravity_step({before, after, spec.step_delta}, dt, spec.pre_step_samples,
                                       spec.samples - spec.pre_step_samples, stream);
        step_time = static_cast<double>(spec.pre_step_samples) * dt;
    } else {
        motion = simulate_stationary(before, dt, spec.samples, stream);
    }
    // K(t): a slow, overdamped fluctuation (relaxation time ~ 20 c/g) of relative size
    // kinetic_noise, standing in for the paper's slow temperature mode.
    const LangevinOscillator slow{
        rate, 20.0 * rate, 1.0,
        0.5 * std::pow(spec.kinetic_noise * spec.mean_kinetic_energy * rate, 2)};
    const PhaseSpaceSeries kinetic = simulate_stationary(
        slow, dt, spec.samples, stream_seed(seed, static_cast<std::uint64_t>(realization), 1));

    const double mean_height = spec.mean_kinetic_energy / spec.gravity + 3.0; // Z̄ = K̄/mg + const
    std::vector<TableColumn> series{{"time", {}}, {"Z", {}},  {"Vz", {}},
                                    {"K", {}},    {"Kx", {}}, {"Kz", {}}};
    for (std::size_t k = 0; k < spec.samples; ++k) {
        const double kin = spec.mean_kinetic_energy + kinetic.height[k];
        series[0].values.push_back(static_cast<double>(k) * dt);
        series[1].values.push_back(mean_height + motion.height[k]);
        series[2].values.push_back(motion.velocity[k]);
        series[3].values.push_back(kin);
        series[4].values.push_back(0.5 * kin);
        series[5].values.push_back(0.5 * kin);
    }
    const std::vector<std::string> series_comments{
        "fake run: exact Langevin data (tools/lib/run_io/fake_run_writer.cpp), not a simulation",
        "units: time tau, Z sigma, Vz sigma/tau, K Kx Kz k_B T0 per disk"};
    write_file(directory / "timeseries.tsv", format_tsv_table(series_comments, series));

    // Isothermal atmosphere: n(z) = (N/L) e^{−z/l}/l, φ = n π σ²/4, kinetic energy K̄ per disk.
    const double l = c * c / spec.gravity;
    std::vector<TableColumn> profile{
        {"z", {}},     {"number_density", {}}, {"area_fraction", {}}, {"kinetic_energy", {}},
        {"m_vx2", {}}, {"m_vz2", {}}};
    const double jitter = 1.0 + 1e-3 * static_cast<double>(realization % 5 - 2);
    for (double z = 0.5 * l / 50; z < 6.0 * l; z += l / 50) {
        const double n = jitter * mass / spec.width * std::exp(-z / l) / l;
        profile[0].values.push_back(z);
        profile[1].values.push_back(n);
        profile[2].values.push_back(n * std::numbers::pi / 4.0);
        profile[3].values.push_back(spec.mean_kinetic_energy);
        profile[4].values.push_back(spec.mean_kinetic_energy);
        profile[5].values.push_back(spec.mean_kinetic_energy);
    }
    const std::vector<std::string> profile_comments{"fake run: isothermal atmosphere"};
    write_file(directory / "profile.tsv", format_tsv_table(profile_comments, profile));

    nlohmann::json scene = {
        {"particles", spec.particles}, {"width", spec.width},
        {"gravity", spec.gravity},     {"restitution", spec.restitution},
        {"wall_temperature", 1.0},     {"bottom_wall", "thermal"},
        {"top_wall_height", nullptr},  {"duration", static_cast<double>(spec.samples) * dt},
        {"sample_interval", dt},       {"seed", seed},
        {"realization", realization},  {"gravity_step", nullptr}};
    if (with_step) scene["gravity_step"] = {{"time", step_time}, {"delta", spec.step_delta}};
    // Totals of the run alone: 1000 + realization wall collisions, injected = dissipated.
    const double duration = static_cast<double>(spec.samples - 1) * dt;
    const auto collisions = static_cast<double>(1000 + realization);
    const nlohmann::json this_run = {
        {"counts", {{"bottom_wall_collisions", collisions}}},
        {"totals", {{"bottom_wall_energy", collisions}, {"dissipated_energy", collisions}}}};
    const nlohmann::json summary = {{"version", "fake_run_writer 1"},
                                    {"scene", scene},
                                    {"start_time", 0.0},
                                    {"end_time", duration},
                                    {"since_start", this_run},
                                    {"this_run", this_run},
                                    {"means", nlohmann::json::object()}};
    write_file(directory / "summary.json", summary.dump(2) + "\n");
}

} // namespace gfdr::analysis
