// The engine against its naive twin (the oracle) and against exact conservation laws.
#include "long_run_statistics.hpp"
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

// Log events until every disk has had `collisions` pair collisions (or the time limit).
std::vector<LoggedEvent> log_first_collisions(const Scene& scene, EngineOptions options,
                                              int collisions, double time_limit) {
    Engine engine(scene, options);
    std::vector<LoggedEvent> log;
    engine.log_events_to(&log);
    std::vector<int> per_disk(static_cast<std::size_t>(scene.particles), 0);
    std::size_t scanned = 0;
    for (double t = 0.0; t < time_limit; t += 0.05) {
        engine.advance_to(t);
        for (; scanned < log.size(); ++scanned)
            if (log[scanned].kind == EventKind::pair) {
                ++per_disk[log[scanned].first];
                ++per_disk[log[scanned].second];
            }
        if (*std::min_element(per_disk.begin(), per_disk.end()) >= collisions) break;
    }
    return log;
}

// The fast engine and the oracle agree event by event (kind, disks, time to 1e-9) for the
// first five collisions per disk; beyond that, chaos amplifies roundoff differences.
void expect_same_events(const char* toml, double time_limit, double cell_size = 1.0,
                        double grid_height = 0.0, EngineOptions options = {}) {
    Scene scene = test::scene_from(toml);
    scene.cell_size = cell_size;
    scene.grid_height = grid_height;
    const auto fast = log_first_collisions(scene, options, 5, time_limit);
    const auto oracle = log_first_collisions(scene, EngineOptions{true}, 5, time_limit);
    // Compare up to the point where the fast log shows five collisions for every disk.
    std::vector<int> per_disk(static_cast<std::size_t>(scene.particles), 0);
    std::size_t compared = 0;
    for (; compared < fast.size(); ++compared) {
        if (*std::min_element(per_disk.begin(), per_disk.end()) >= 5) break;
        ASSERT_LT(compared, oracle.size());
        const LoggedEvent &a = fast[compared], &b = oracle[compared];
        ASSERT_EQ(a.kind, b.kind) << "event " << compared << " at t = " << a.time;
        ASSERT_EQ(a.first, b.first) << "event " << compared << " at t = " << a.time;
        ASSERT_EQ(a.second, b.second) << "event " << compared << " at t = " << a.time;
        ASSERT_NEAR(a.time, b.time, 1e-9)
            << "event " << compared << " of " << fast.size() << ", min collisions per disk so far "
            << *std::min_element(per_disk.begin(), per_disk.end());
        if (a.kind == EventKind::pair) {
            ++per_disk[a.first];
            ++per_disk[a.second];
        }
    }
    EXPECT_GE(*std::min_element(per_disk.begin(), per_disk.end()), 5)
        << "the run ended before every disk had five collisions";
    EXPECT_GT(compared, static_cast<std::size_t>(5 * scene.particles / 2));
}

TEST(Oracle, DenseColumn) {
    expect_same_events(test::dense_column, 50.0);
}
TEST(Oracle, DiluteColumn) {
    expect_same_events(test::dilute_column, 2000.0);
}
TEST(Oracle, InelasticColumn) {
    expect_same_events(test::inelastic_column, 60.0);
}
TEST(Oracle, GravityStep) {
    expect_same_events(test::gravity_step_column, 60.0);
}
TEST(Oracle, ClosedBox) {
    expect_same_events(test::closed_box, 100.0);
}
// The cell-size variants of numerics.cell_size that bench_events measures (1 is the default).
TEST(Oracle, DenseColumnCells1p5) {
    expect_same_events(test::dense_column, 50.0, 1.5);
}
TEST(Oracle, DiluteColumnCells2) {
    expect_same_events(test::dilute_column, 2000.0, 2.0);
}
TEST(Oracle, InelasticColumnCells2) {
    expect_same_events(test::inelastic_column, 60.0, 2.0);
}
TEST(Oracle, ClosedBoxCells1p5) {
    expect_same_events(test::closed_box, 100.0, 1.5);
}
TEST(Oracle, ClosedBoxCells2) {
    expect_same_events(test::closed_box, 100.0, 2.0);
}

// The lid's contact height (14.8) below the grid's top row ([15, inf) with cells of 1, [15, inf)
// again with 1.5): the rows that compute the top wall's time are found from its height.
TEST(Oracle, ClosedBoxLidBelowTopRow) {
    std::string toml = test::closed_box;
    toml.replace(toml.find("15.7"), 4, "15.3");
    expect_same_events(toml.c_str(), 100.0);
    expect_same_events(toml.c_str(), 100.0, 1.5);
}

// A grid only 3 rows high: most of the column crowds into the open top row, ~13 disks a cell.
TEST(Oracle, DenseColumnCrowdedTopRow) {
    expect_same_events(test::dense_column, 50.0, 1.0, 3.0);
}

// The neighbour-list engine, at the default shell and at a thin and a thick one; with gravity,
// both walls, the gravity step and the top row of its grid crowded.
EngineOptions lists(double shell) {
    EngineOptions options;
    options.neighbours = Neighbours::lists;
    options.shell = shell;
    return options;
}
TEST(Oracle, ListsDenseColumn) {
    for (const double shell : {0.3, 0.05, 1.0})
        expect_same_events(test::dense_column, 50.0, 1.0, 0.0, lists(shell));
}
TEST(Oracle, ListsDiluteColumn) {
    expect_same_events(test::dilute_column, 2000.0, 1.0, 0.0, lists(0.3));
    expect_same_events(test::dilute_column, 2000.0, 1.0, 0.0, lists(2.0));
}
TEST(Oracle, ListsInelasticColumn) {
    expect_same_events(test::inelastic_column, 60.0, 1.0, 0.0, lists(0.3));
}
TEST(Oracle, ListsGravityStep) {
    expect_same_events(test::gravity_step_column, 60.0, 1.0, 0.0, lists(0.3));
}
TEST(Oracle, ListsClosedBox) {
    for (const double shell : {0.3, 0.05, 1.0})
        expect_same_events(test::closed_box, 100.0, 1.0, 0.0, lists(shell));
}
TEST(Oracle, ListsCrowdedTopRow) {
    expect_same_events(test::dense_column, 50.0, 1.0, 3.0, lists(0.3));
}

TEST(Oracle, ComparisonHasPower) {
    // The same comparison between the engine and a run with a different seed fails at once.
    Scene other = test::scene_from(test::dense_column);
    other.seed += 1;
    const auto a = log_first_collisions(test::scene_from(test::dense_column), {}, 1, 5.0);
    const auto b = log_first_collisions(other, {}, 1, 5.0);
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    EXPECT_FALSE(a[0].first == b[0].first && a[0].second == b[0].second &&
                 std::fabs(a[0].time - b[0].time) < 1e-9);
}

// Statistics over long runs agree between the fast engine and the oracle, each from its own
// initial states (10 independent runs each: other trajectories, the same physics): Welch's t of
// mean K and Z below 5, a false-failure rate of 3.7e-4 (long_run_statistics.hpp;
// long_run_calibration_test measures the spread over 200 seeds). From one shared initial state
// the two engines stayed on nearly one trajectory (t with sd 0.05-0.09 over 200 seeds); with
// blocks of one run as errors the spread was 3-5 times the stated one.
TEST(Oracle, SameLongRunStatistics) {
    const Scene scene = test::scene_from(test::inelastic_column);
    Scene other = scene;
    other.seed += 1000;
    const auto [k, z] = test::long_run_scores(scene, false, other, true);
    EXPECT_LT(std::fabs(k.t), test::long_run_threshold) << "K: Welch t " << k.t;
    EXPECT_LT(std::fabs(z.t), test::long_run_threshold) << "Z: Welch t " << z.t;
    EXPECT_GT(k.dof, 9.0);
}

// Power: a wall 30% too cold (the same engine, its own seeds) is resolved far beyond
// the threshold plus 3, in K and in Z.
TEST(Oracle, LongRunStatisticsHavePower) {
    const Scene scene = test::scene_from(test::inelastic_column);
    Scene wrong = scene;
    wrong.wall_temperature = 0.7;
    wrong.seed += 1000;
    const auto [k, z] = test::long_run_scores(scene, false, wrong, false);
    EXPECT_GT(std::fabs(k.t), test::long_run_threshold + 3) << "K: Welch t " << k.t;
    EXPECT_GT(std::fabs(z.t), test::long_run_threshold + 3) << "Z: Welch t " << z.t;
}

// No overlap beyond overlap_tolerance (1e-10 sigma) after 1e7 events in dense and inelastic scenes.
// The runs end at t ~ 9200 and ~14900: 8 and 14 clock re-origins, after each of which reused pair
// times (rounded at the old origin) meet fresh ones (rounded at the new).
void expect_no_overlap(const char* toml, std::uint64_t events, EngineOptions options = {}) {
    Scene scene = test::scene_from(toml);
    Engine engine(scene, options);
    double worst = 0.0;
    while (engine.counts().events < events) {
        engine.advance_to(engine.time() + 2.0);
        worst = std::min(worst, engine.min_gap_all_pairs());
        // The O(N log N) check used on initial states sees every pair closer than sigma.
        const double local = engine.min_gap_neighbours(), all = engine.min_gap_all_pairs();
        // (Equal up to the roundoff of wrapping x first: 1e-12 sigma.)
        ASSERT_TRUE(local >= all - 1e-12 && (all > 0.0 || std::fabs(local - all) < 1e-12))
            << local << " vs " << all;
        ASSERT_GT(worst, -overlap_tolerance) << "overlap at t = " << engine.time();
        const SystemSample s = engine.sample();
        ASSERT_TRUE(std::isfinite(s.K) && std::isfinite(s.Z));
    }
    ::testing::Test::RecordProperty("worst_gap", std::to_string(worst));
    ::testing::Test::RecordProperty("end_time", std::to_string(engine.time()));
}

TEST(NoOverlap, DenseColumnTenMillionEvents) {
    expect_no_overlap(test::dense_column, 10'000'000);
}
TEST(NoOverlap, InelasticColumnTenMillionEvents) {
    expect_no_overlap(test::inelastic_column, 10'000'000);
}
TEST(NoOverlap, ListsDenseAndInelasticColumnsThreeMillionEvents) {
    expect_no_overlap(test::dense_column, 3'000'000, lists(0.3));
    expect_no_overlap(test::inelastic_column, 3'000'000, lists(0.3));
}

double total_energy(const Engine& engine) {
    double e = 0.0;
    engine.for_each_disk([&](double, double z, double vx, double vz) {
        e += 0.5 * (vx * vx + vz * vz) + engine.gravity() * z;
    });
    return e;
}

// Elastic collisions and walls conserve energy exactly; roundoff is a random walk of ~1e-16
// per event, ~1e-13 after 1e6 events: 1e-10 is a bound with three decades to spare.
TEST(Conservation, ClosedElasticBoxEnergyOverMillionEvents) {
    Engine engine(test::scene_from(test::closed_box));
    const double e0 = total_energy(engine);
    while (engine.counts().events < 1'000'000) engine.advance_to(engine.time() + 5.0);
    EXPECT_NEAR(total_energy(engine) / e0, 1.0, 1e-10);
    EXPECT_GT(engine.counts().pair_collisions, 300'000u);
}

TEST(Conservation, ElasticColumnUnderGravityEnergy) {
    Scene scene = test::scene_from(test::closed_box);
    scene.gravity = 0.3;
    Engine engine(scene);
    const double e0 = total_energy(engine);
    while (engine.counts().events < 1'000'000) engine.advance_to(engine.time() + 5.0);
    EXPECT_NEAR(total_energy(engine) / e0, 1.0, 1e-10);
}

TEST(Conservation, ConservationTestHasPower) {
    // With r = 0.999 the same check fails: the bound is far tighter than any dissipation.
    Scene scene = test::scene_from(test::closed_box);
    scene.restitution = 0.999;
    Engine engine(scene);
    const double e0 = total_energy(engine);
    while (engine.counts().events < 100'000) engine.advance_to(engine.time() + 5.0);
    EXPECT_GT(std::fabs(total_energy(engine) / e0 - 1.0), 1e-10);
}

// M [V_z(t) - V_z(0)] = wall impulses + gravity impulse, to roundoff; energy likewise:
// K(t) - K(0) + potential change = wall energy - dissipated energy.
void expect_balances(const char* toml, double duration) {
    Engine engine(test::scene_from(toml));
    const double n = engine.particles();
    const SystemSample start = engine.sample();
    const double e0 = total_energy(engine);
    engine.advance_to(duration);
    const SystemSample end = engine.sample();
    const Bookkeeping& b = engine.books();
    const double momentum_change = n * (end.Vz - start.Vz);
    const double impulses = b.bottom_wall_momentum + b.top_wall_momentum + engine.gravity_impulse();
    const double scale = b.bottom_wall_momentum; // the sum's magnitude sets its roundoff
    EXPECT_NEAR(momentum_change, impulses,
                1e-12 * scale * std::sqrt(double(engine.counts().events)))
        << "momentum " << momentum_change << " vs " << impulses;
    if (!test::scene_from(toml).gravity_step) {
        const double energy_change = total_energy(engine) - e0;
        EXPECT_NEAR(energy_change, b.bottom_wall_energy - b.dissipated_energy,
                    1e-12 * (std::fabs(b.bottom_wall_energy) + e0) *
                        std::sqrt(double(engine.counts().events)));
    }
    EXPECT_GT(engine.counts().bottom_wall_collisions, 100u);
}

TEST(Bookkeeping, MomentumAndEnergyInelasticColumn) {
    expect_balances(test::inelastic_column, 60.0);
}
TEST(Bookkeeping, MomentumWithGravityStep) {
    expect_balances(test::gravity_step_column, 60.0);
}
TEST(Bookkeeping, MomentumAndEnergyDenseColumn) {
    expect_balances(test::dense_column, 50.0);
}

TEST(TotalMomentumX, ExactlyZeroInitiallyAndConservedToRoundoff) {
    Engine engine(test::scene_from(test::inelastic_column));
    double px = 0.0;
    engine.for_each_disk([&](double, double, double vx, double) { px += vx; });
    EXPECT_EQ(px, 0.0);
    engine.advance_to(60.0);
    px = 0.0;
    engine.for_each_disk([&](double, double, double vx, double) { px += vx; });
    EXPECT_NEAR(px, 0.0, 1e-10);
}

} // namespace
} // namespace gfdr
