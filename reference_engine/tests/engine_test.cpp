// The engine's robustness policies (TC, watchdog), its clock, initial states and edge cases
// with hand-derived outcomes.
#include "reference_engine/engine.hpp"
#include "reference_engine/errors.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace gfdr {
namespace {

TEST(TcModel, FiresInACollapsingColumnAndNotInANormalOne) {
    Scene scene = test::scene_from(test::inelastic_column);
    scene.restitution = 0.3;
    scene.tc_model_time = 1e-4;
    Engine engine(scene);
    engine.advance_to(30.0);
    EXPECT_GT(engine.counts().tc_firings, 0u);
    Engine normal(test::scene_from(test::dense_column));
    normal.advance_to(20.0);
    EXPECT_EQ(normal.counts().tc_firings, 0u); // r = 1: the model has nothing to do
}

TEST(Watchdog, CollapseWithoutTcModelStopsWithClearError) {
    Scene scene = test::scene_from(test::inelastic_column);
    scene.restitution = 0.05;
    scene.tc_model_time = 0.0;
    scene.particles = 200;
    scene.watchdog_collisions = 1000;
    Engine engine(scene);
    try {
        engine.advance_to(1e4);
        FAIL() << "expected the watchdog to stop the run";
    } catch (const SimulationError& error) {
        const std::string message = error.what();
        std::printf("%s\n", message.c_str());
        EXPECT_NE(message.find("stalled clock"), std::string::npos) << message;
        EXPECT_NE(message.find("at t = "), std::string::npos) << message;
        EXPECT_NE(message.find("events"), std::string::npos) << message;
        EXPECT_NE(message.find("disk "), std::string::npos) << message;
    }
}

TEST(Watchdog, SameSceneWithTcModelRuns) {
    Scene scene = test::scene_from(test::inelastic_column);
    scene.restitution = 0.05;
    scene.particles = 200;
    scene.watchdog_collisions = 1000;
    Engine engine(scene);
    EXPECT_NO_THROW(engine.advance_to(10.0));
    EXPECT_GT(engine.counts().tc_firings, 0u);
    EXPECT_GT(engine.min_gap_all_pairs(), -overlap_tolerance);
}

TEST(Clock, ReoriginKeepsPrecisionOverLongRuns) {
    // A single disk bouncing elastically with vz0 = sqrt(2), g = 1: period 2 vz0, irrational.
    // After 1e7 time units (3.5e6 bounces) its height still follows the closed form. With
    // absolute clocks each bounce time is rounded at ulp(1e7) = 2e-9: measured height error
    // 3.1e-4. Re-origined clocks round at ulp(1e3) = 1e-13: measured 1.1e-6, the roundoff of
    // each bounce's flight time feeding into its velocity, summed over the bounces. 1e-5
    // separates the two (the test fails without re-origin).
    Scene scene = test::scene_from(test::dilute_column);
    scene.particles = 1;
    scene.bottom_wall = BottomWall::elastic;
    scene.gravity = 1.0;
    const double vz0 = std::sqrt(2.0);
    Engine engine = Engine::from_positions(scene, {1.0}, {0.5}, {0.0}, {vz0});
    const double t = 1e7 + 1.5;
    engine.advance_to(t);
    const long double period = 2.0L * vz0;
    const double phase = static_cast<double>(std::fmod(static_cast<long double>(t), period));
    const double expected = 0.5 + vz0 * phase - 0.5 * phase * phase;
    EXPECT_NEAR(engine.sample().Z, expected, 1e-5);
}

TEST(InitialState, NoOverlapZeroMomentumMaxwellian) {
    Scene scene = test::scene_from(test::dense_column);
    scene.particles = 2000;
    scene.width = 50.0;
    Engine engine(scene);
    EXPECT_GT(engine.min_gap_all_pairs(), 0.0);
    double kx = 0, kz = 0;
    engine.for_each_disk([&](double, double z, double vx, double vz) {
        EXPECT_GE(z, 0.5);
        kx += vx * vx / 2000;
        kz += vz * vz / 2000;
    });
    // <v^2> = T0 = 1 per component; standard error sqrt(2/N) = 0.032 (vx pairs: sqrt(2) more).
    EXPECT_NEAR(kx, 1.0, 5 * 0.045);
    EXPECT_NEAR(kz, 1.0, 5 * 0.032);
}

TEST(InitialState, OverlappingDisksAreRejected) {
    const Scene scene = test::scene_from(test::dilute_column);
    std::vector<double> x(40), z(40), v(40, 0.0);
    for (int i = 0; i < 40; ++i) {
        x[i] = i;
        z[i] = 5.0;
    }
    x[1] = 0.5; // overlaps disk 0
    EXPECT_THROW(Engine::from_positions(scene, x, z, v, v), ConfigError);
    x[1] = 1.0;
    z[3] = 0.2; // below the wall contact height
    EXPECT_THROW(Engine::from_positions(scene, x, z, v, v), ConfigError);
}

// The list engine refuses a shell out of range and a box too narrow for three cells of the
// list radius, and has no restorable state (its lists are not part of it).
TEST(ListEngine, RefusesBadShellNarrowBoxAndStates) {
    Scene scene = test::scene_from(test::dense_column);
    EngineOptions options;
    options.neighbours = Neighbours::lists;
    for (const double shell : {0.0, -1.0, std::nan("")}) {
        options.shell = shell;
        EXPECT_THROW(Engine(scene, options), ConfigError) << shell;
    }
    options.shell = scene.width / 3.0; // 3 (sigma + shell) > width
    EXPECT_THROW(Engine(scene, options), ConfigError);
    options.shell = 0.3;
    Engine engine(scene, options);
    engine.advance_to(1.0);
    EXPECT_GT(engine.search_counts().shell_exits, 0u);
    EXPECT_THROW(static_cast<void>(engine.state()), std::logic_error);
    EXPECT_THROW(Engine(scene, Engine(scene).state(), options), std::logic_error);
}

} // namespace
} // namespace gfdr

namespace gfdr {
namespace {

TEST(EdgeCases, DiskLaunchedFarAboveTheColumnFallsBack) {
    // One disk released at rest at 1e6 sigma above a small column: it lives in the unbounded
    // top row, falls for sqrt(2 (1e6 - 1/2) / g), and hits the wall at the closed-form time.
    Scene scene = test::scene_from(test::dilute_column);
    scene.particles = 3;
    scene.bottom_wall = BottomWall::elastic;
    scene.gravity = 1.0;
    const double height = 1e6;
    Engine engine = Engine::from_positions(scene, {1.0, 5.0, 9.0}, {height, 0.5, 0.5},
                                           {0.0, 0.0, 0.0}, {0.0, 1.0, 2.0});
    std::vector<LoggedEvent> log;
    engine.log_events_to(&log);
    const double fall = std::sqrt(2.0 * (height - 0.5) / scene.gravity);
    engine.advance_to(fall + 1.0);
    bool hit = false;
    for (const LoggedEvent& e : log)
        if (e.kind == EventKind::bottom_wall && e.first == 0) {
            EXPECT_NEAR(e.time, fall, 1e-9 * fall);
            hit = true;
        }
    EXPECT_TRUE(hit);
    const SystemSample s = engine.sample();
    EXPECT_TRUE(std::isfinite(s.Z) && std::isfinite(s.K));
}

TEST(EdgeCases, DiskAtRestOnAnElasticWallStopsWithAClearError) {
    // At rest on the wall under gravity a disk would bounce with zero flights forever: a
    // parabola cannot represent resting contact. The outcome is defined: the watchdog stops.
    Scene scene = test::scene_from(test::dilute_column);
    scene.particles = 1;
    scene.bottom_wall = BottomWall::elastic;
    Engine engine = Engine::from_positions(scene, {1.0}, {0.5}, {0.0}, {0.0});
    try {
        engine.advance_to(1.0);
        FAIL() << "expected the stall watchdog";
    } catch (const SimulationError& error) {
        EXPECT_NE(std::string(error.what()).find("same time"), std::string::npos) << error.what();
    }
}

TEST(EdgeCases, ExactlySimultaneousCollisionsHaveADefinedOutcome) {
    // Two disks hit a resting middle disk from both sides at exactly the same time (a symmetric
    // configuration in a box without gravity). The queue orders ties by disk index, so the
    // outcome is fixed; energy and momentum are conserved and nothing overlaps.
    Scene scene = test::scene_from(test::closed_box);
    scene.particles = 3;
    auto run = [&](std::vector<LoggedEvent>* log) {
        Engine engine = Engine::from_positions(scene, {5.0, 8.0, 11.0}, {5.0, 5.0, 5.0},
                                               {1.0, 0.0, -1.0}, {0.0, 0.0, 0.0});
        engine.log_events_to(log);
        engine.advance_to(10.0);
        return engine;
    };
    std::vector<LoggedEvent> log;
    const Engine a = run(&log), b = run(nullptr);
    double energy = 0.0, px = 0.0;
    a.for_each_disk([&](double, double, double vx, double vz) {
        energy += 0.5 * (vx * vx + vz * vz);
        px += vx;
    });
    EXPECT_NEAR(energy, 1.0, 1e-14);
    EXPECT_NEAR(px, 0.0, 1e-14);
    EXPECT_GT(a.min_gap_all_pairs(), -overlap_tolerance);
    EXPECT_GE(a.counts().pair_collisions, 2u);
    EXPECT_EQ(a.state().vx, b.state().vx);

    // By hand: both gaps (2) close at speed 1, so both contacts are at t = 2 (x = 7, 8, 9), and
    // n = +x for each pair. With r = 1 a pair exchanges its normal velocities:
    //   (0,1): v_n = 0 - 1 = -1, v = (0, 1, -1); then (1,2): v_n = -1 - 1 = -2, v = (0, -1, 1);
    //   then (0,1) again, still in contact and now approaching: v_n = -1, v = (-1, 0, 1).
    // Disks 0 and 2 then part and would meet across the periodic edge (width 20) only when
    // 20 - 2 - 2 (t - 2) = 1, at t = 10.5: nothing else happens before t = 10.
    const std::uint32_t pairs[3][2] = {{0, 1}, {1, 2}, {0, 1}};
    ASSERT_EQ(log.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        SCOPED_TRACE("event " + std::to_string(k));
        EXPECT_EQ(log[k].kind, EventKind::pair);
        EXPECT_EQ(log[k].first, pairs[k][0]);
        EXPECT_EQ(log[k].second, pairs[k][1]);
        EXPECT_NEAR(log[k].time, 2.0, 1e-12);
    }
    const double x_at_10[3] = {7.0 - 8.0, 8.0, 9.0 + 8.0}, vx_after[3] = {-1.0, 0.0, 1.0};
    std::size_t i = 0;
    a.for_each_disk([&](double x, double z, double vx, double vz) {
        SCOPED_TRACE("disk " + std::to_string(i));
        EXPECT_NEAR(std::remainder(x - x_at_10[i], scene.width), 0.0, 1e-12);
        EXPECT_EQ(z, 5.0);
        EXPECT_DOUBLE_EQ(vx, vx_after[i]);
        EXPECT_EQ(vz, 0.0);
        ++i;
    });
}

} // namespace
} // namespace gfdr
