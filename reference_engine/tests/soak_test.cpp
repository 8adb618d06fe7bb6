// Soak (label soak, on demand: ctest --test-dir build/release -L soak, ~5 min): 1e9 events of the
// paper's r = 0.99 system. No overlap beyond 1e-10 sigma, no NaN, momentum and energy
// bookkeeping exact to roundoff, P_x = 0 kept, and the clock always advances.
#include "reference_engine/engine.hpp"
#include "reference_engine/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#ifndef GFDR_SCENE_DIR
#error "GFDR_SCENE_DIR must name reference_engine/scenes"
#endif

namespace gfdr {
namespace {

// Kinetic plus potential energy of all disks (m = 1).
double total_energy(const Engine& engine) {
    double e = 0.0;
    engine.for_each_disk([&](double, double z, double vx, double vz) {
        e += 0.5 * (vx * vx + vz * vz) + engine.gravity() * z;
    });
    return e;
}

double total_momentum_x(const Engine& engine) {
    double px = 0.0;
    engine.for_each_disk([&](double, double, double vx, double) { px += vx; });
    return px;
}

TEST(Soak, PaperR099BillionEvents) {
    const Scene scene = load_scene(std::string(GFDR_SCENE_DIR) + "/paper_r0.99_g1e-3.toml");
    Engine engine(scene);
    const double n = engine.particles();
    const double vz0 = engine.sample().Vz;
    const double e0 = total_energy(engine);
    double worst_momentum = 0.0, worst_energy = 0.0, worst_px = 0.0;
    double worst_gap = 1.0, last_time = engine.time();
    const std::uint64_t target = 1'000'000'000;
    while (engine.counts().events < target) {
        engine.advance_to(engine.time() + 500.0);
        ASSERT_GT(engine.time(), last_time) << "clock stalled";
        last_time = engine.time();
        worst_gap = std::min(worst_gap, engine.min_gap_neighbours());
        ASSERT_GT(worst_gap, -1e-10) << "overlap at t = " << engine.time();
        const SystemSample s = engine.sample();
        ASSERT_TRUE(std::isfinite(s.Z) && std::isfinite(s.Vz) && std::isfinite(s.K))
            << "NaN at t = " << s.time;
        const Bookkeeping& b = engine.books();
        const double impulses =
            b.bottom_wall_momentum + b.top_wall_momentum + engine.gravity_impulse();
        // Roundoff of sums of ~1e8 wall kicks: each add rounds at ulp(total) ~ 1e-16 total, a
        // random walk over the adds gives ~1e-12 total; 1e-9 total bounds it.
        ASSERT_NEAR(n * (s.Vz - vz0), impulses, 1e-9 * b.bottom_wall_momentum + 1e-9)
            << "momentum bookkeeping at t = " << s.time;
        worst_momentum = std::max(worst_momentum, std::fabs(n * (s.Vz - vz0) - impulses));
        // Energy: K + potential changes by what the wall gave minus what collisions dissipated.
        // Same roundoff argument with the wall's energy throughput as the scale.
        const double energy_change = total_energy(engine) - e0;
        const double delivered = b.bottom_wall_energy - b.dissipated_energy;
        const double energy_scale = std::fabs(b.bottom_wall_energy) + b.dissipated_energy + e0;
        ASSERT_NEAR(energy_change, delivered, 1e-9 * energy_scale)
            << "energy bookkeeping at t = " << s.time;
        worst_energy = std::max(worst_energy, std::fabs(energy_change - delivered) / energy_scale);
        // Pair collisions conserve P_x and the wall redraws only v_z, so P_x stays 0: roundoff of
        // ~1e-16 per collision random-walks to ~1e-12 over 1e9 events.
        worst_px = std::max(worst_px, std::fabs(total_momentum_x(engine)));
        ASSERT_LT(worst_px, 1e-9) << "P_x at t = " << s.time;
    }
    std::printf(
        "soak: %llu events, t = %.1f, worst gap %.3g sigma, %llu collisions, %llu TC firings\n",
        static_cast<unsigned long long>(engine.counts().events), engine.time(), worst_gap,
        static_cast<unsigned long long>(engine.counts().pair_collisions),
        static_cast<unsigned long long>(engine.counts().tc_firings));
    std::printf("soak: worst momentum residual %.3g (wall impulse %.3g), worst relative energy "
                "residual %.3g, "
                "max |P_x| %.3g\n",
                worst_momentum, engine.books().bottom_wall_momentum, worst_energy, worst_px);
}

} // namespace
} // namespace gfdr
