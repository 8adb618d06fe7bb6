// Reproducibility of whole runs: same seed -> same bytes, different seed -> different output,
// checkpoint + restart -> the uninterrupted run, bit for bit.
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/simulation.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gfdr {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The data rows of a table (comment lines dropped).
std::vector<std::string> data_rows(const std::string& text) {
    std::vector<std::string> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') rows.push_back(line);
    return rows;
}

fs::path run_to(const Scene& scene, const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("gfdr_sim_test_" + name);
    fs::remove_all(dir);
    Engine engine = make_engine(scene);
    write_run_directory(dir.string(), scene, run_simulation(engine, 0, true));
    return dir;
}

Scene gravity_step_scene() {
    Scene scene = test::scene_from(test::gravity_step_column);
    scene.duration = 40.0;
    scene.sample_interval = 0.25;
    return scene;
}

TEST(Reproducible, SameSeedSameBytes) {
    const Scene scene = gravity_step_scene();
    const fs::path a = run_to(scene, "a"), b = run_to(scene, "b");
    for (const char* file : {"timeseries.tsv", "profile.tsv", "checkpoint.bin"})
        EXPECT_EQ(read_file(a / file), read_file(b / file)) << file;
    EXPECT_GT(data_rows(read_file(a / "timeseries.tsv")).size(), 150u);
}

TEST(Reproducible, DifferentSeedDifferentOutput) {
    Scene scene = gravity_step_scene();
    const fs::path a = run_to(scene, "seed1");
    scene.seed += 1;
    const fs::path b = run_to(scene, "seed2");
    const auto rows_a = data_rows(read_file(a / "timeseries.tsv"));
    const auto rows_b = data_rows(read_file(b / "timeseries.tsv"));
    ASSERT_EQ(rows_a.size(), rows_b.size());
    EXPECT_NE(rows_a[1], rows_b[1]); // rows_a[0] is the header
    // A different realization with the same seed differs too (branching ensembles).
    scene.seed -= 1;
    scene.realization = 1;
    const fs::path c = run_to(scene, "realization1");
    EXPECT_NE(data_rows(read_file(c / "timeseries.tsv"))[1], rows_a[1]);
}

TEST(Reproducible, CheckpointRestartEqualsUninterruptedRun) {
    Scene whole = gravity_step_scene();
    const fs::path full = run_to(whole, "whole");

    // First half (the gravity step at t = 5 falls in it), then continue from the checkpoint.
    Scene half = whole;
    half.duration = 20.0;
    const fs::path first = run_to(half, "first_half");
    Checkpoint checkpoint = read_checkpoint((first / "checkpoint.bin").string());
    const Scene resumed_scene =
        parse_scene(checkpoint.scene_toml, "<checkpoint>", {{"run.duration", "20.0"}});
    Engine resumed(resumed_scene, std::move(checkpoint.state));
    const RunResult second = run_simulation(resumed, checkpoint.next_sample, true);
    const fs::path second_dir = fs::temp_directory_path() / "gfdr_sim_test_second_half";
    fs::remove_all(second_dir);
    write_run_directory(second_dir.string(), resumed_scene, second);

    auto rows_full = data_rows(read_file(full / "timeseries.tsv"));
    auto rows_first = data_rows(read_file(first / "timeseries.tsv"));
    auto rows_second = data_rows(read_file(second_dir / "timeseries.tsv"));
    // Header + first half + second half (without repeating the sample at t = 20).
    std::vector<std::string> joined(rows_first);
    joined.insert(joined.end(), rows_second.begin() + 1, rows_second.end());
    ASSERT_EQ(joined.size(), rows_full.size());
    for (std::size_t k = 0; k < joined.size(); ++k)
        ASSERT_EQ(joined[k], rows_full[k]) << "row " << k;
    // The final raw states agree bit for bit.
    const Checkpoint a = read_checkpoint((full / "checkpoint.bin").string());
    const Checkpoint b = read_checkpoint((second_dir / "checkpoint.bin").string());
    EXPECT_EQ(a.state.x, b.state.x);
    EXPECT_EQ(a.state.vz, b.state.vz);
    EXPECT_EQ(a.state.local_time, b.state.local_time);
    EXPECT_EQ(a.state.counts.events, b.state.counts.events);
}

TEST(Branching, RealizationsFromACheckpointStartThereAndDiverge) {
    const fs::path base = run_to(gravity_step_scene(), "branch_base");
    Scene branch = test::scene_from(test::inelastic_column);
    branch.particles = 100;
    branch.duration = 10.0;
    branch.initial_checkpoint = (base / "checkpoint.bin").string();
    const Checkpoint saved = read_checkpoint(branch.initial_checkpoint);
    branch.realization = 1;
    Engine one = make_engine(branch);
    EXPECT_EQ(one.time(), 0.0);
    // Same positions as the checkpoint at its clock.
    const double dt = saved.state.now - saved.state.local_time[7];
    double z7 = 0.0;
    std::uint32_t k = 0;
    one.for_each_disk([&](double, double z, double, double) {
        if (k++ == 7) z7 = z;
    });
    EXPECT_DOUBLE_EQ(z7,
                     saved.state.z[7] + dt * (saved.state.vz[7] - 0.5 * saved.state.gravity * dt));
    branch.realization = 2;
    Engine two = make_engine(branch);
    one.advance_to(10.0);
    two.advance_to(10.0);
    EXPECT_NE(one.sample().Z, two.sample().Z); // different thermal-wall draws
    branch.particles = 99;
    EXPECT_THROW(make_engine(branch), ConfigError);
}

TEST(Checkpoint, CorruptTruncatedAndForeignFilesAreRejected) {
    const fs::path dir = run_to(gravity_step_scene(), "corrupt");
    const std::string bytes = read_file(dir / "checkpoint.bin");
    EXPECT_NO_THROW(deserialize_checkpoint(bytes, "good"));
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    EXPECT_THROW(deserialize_checkpoint(flipped, "flipped"), ConfigError);
    EXPECT_THROW(deserialize_checkpoint(bytes.substr(0, bytes.size() - 9), "truncated"),
                 ConfigError);
    EXPECT_THROW(deserialize_checkpoint("not a checkpoint at all", "foreign"), ConfigError);
    std::string other_version = bytes;
    other_version[8] = 7;
    try {
        deserialize_checkpoint(other_version, "v7");
        FAIL();
    } catch (const ConfigError& error) {
        EXPECT_NE(std::string(error.what()).find("format version 7"), std::string::npos);
    }
}

// A version 3 file has no runner-up pairs: it is read with each candidate's time as a lower
// bound in their place, and the run continues on the same trajectory (the same samples and
// collisions bit for bit, only a few more full searches).
TEST(Checkpoint, Version3IsReadWithLowerBoundsAndContinuesTheSameTrajectory) {
    const Scene scene = test::scene_from(test::closed_box);
    Engine engine(scene);
    engine.advance_to(20.0);
    Checkpoint checkpoint;
    checkpoint.scene_toml = scene_to_toml(scene);
    checkpoint.state = engine.state();
    const std::string bytes = serialize_checkpoint(checkpoint);
    // The runner-up block, as serialize_checkpoint writes it, cut out of the file.
    std::string block;
    for (const Event& e : checkpoint.state.runner_up) {
        block.append(reinterpret_cast<const char*>(&e.time), sizeof(e.time));
        block.append(reinterpret_cast<const char*>(&e.partner_counter), sizeof(e.partner_counter));
        block.append(reinterpret_cast<const char*>(&e.partner), sizeof(e.partner));
        block.push_back(static_cast<char>(e.kind));
    }
    const std::size_t at = bytes.find(block);
    ASSERT_NE(at, std::string::npos);
    std::string version3 = bytes.substr(0, at) + bytes.substr(at + block.size());
    version3[8] = 3;
    version3.resize(version3.size() - sizeof(std::uint64_t));
    const std::uint64_t sum = checkpoint_checksum(version3.data(), version3.size());
    version3.append(reinterpret_cast<const char*>(&sum), sizeof(sum));

    const EngineState read = deserialize_checkpoint(version3, "v3").state;
    ASSERT_EQ(read.runner_up.size(), checkpoint.state.runner_up.size());
    for (std::size_t i = 0; i < read.runner_up.size(); ++i) {
        EXPECT_EQ(read.runner_up[i].kind, EventKind::none);
        EXPECT_EQ(read.runner_up[i].time, checkpoint.state.candidate[i].time);
    }
    Engine from_version3(scene, read), from_version4(scene, engine.state());
    std::vector<LoggedEvent> log3, log4;
    from_version3.log_events_to(&log3);
    from_version4.log_events_to(&log4);
    for (double t = 21.0; t <= 60.0; t += 1.0) {
        from_version3.advance_to(t);
        from_version4.advance_to(t);
        const SystemSample a = from_version3.sample(), b = from_version4.sample();
        ASSERT_EQ(a.Z, b.Z) << "t = " << t;
        ASSERT_EQ(a.K, b.K) << "t = " << t;
        ASSERT_EQ(a.Kx, b.Kx) << "t = " << t;
    }
    ASSERT_EQ(log3.size(), log4.size());
    for (std::size_t k = 0; k < log3.size(); ++k) {
        ASSERT_EQ(log3[k].first, log4[k].first) << "collision " << k;
        ASSERT_EQ(log3[k].second, log4[k].second) << "collision " << k;
        ASSERT_EQ(log3[k].time, log4[k].time) << "collision " << k;
    }
    EXPECT_GT(log4.size(), static_cast<std::size_t>(10 * scene.particles));
    // Power (checked by hand): bounds at +infinity instead miss pairs and fail the samples.
}

TEST(Output, FilesCarryProvenance) {
    const fs::path dir = run_to(gravity_step_scene(), "provenance");
    const std::string summary = read_file(dir / "summary.json");
    for (const char* key : {"\"version\"", "\"compiler\"", "\"flags\"", "\"seed\"", "\"scene\"",
                            "\"wall_time_s\"", "\"events_per_second\"", "\"pair_collisions\""})
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    const std::string series = read_file(dir / "timeseries.tsv");
    EXPECT_NE(series.find("# granular-fdr "), std::string::npos);
    EXPECT_NE(series.find("seed: 14"), std::string::npos);
    EXPECT_NE(series.find("time\tZ\tVz\tK\tKx\tKz"), std::string::npos);
}

TEST(Scene, RoundTripsThroughToml) {
    const Scene scene = gravity_step_scene();
    const Scene back = parse_scene(scene_to_toml(scene), "<round trip>");
    EXPECT_EQ(scene_to_toml(back), scene_to_toml(scene));
    EXPECT_EQ(back.gravity, scene.gravity);
    EXPECT_EQ(back.gravity_step->delta, scene.gravity_step->delta);
    EXPECT_EQ(back.restitution, scene.restitution);
}

} // namespace
} // namespace gfdr
