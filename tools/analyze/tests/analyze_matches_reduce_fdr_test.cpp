// analyze and verify give the same numbers on the same realizations. A small r = 1 column (N =
// 100, L = 50, g = 0.05) is run by the engine as verify runs it (measure/ensemble.hpp: 16
// stationary realizations, 32 steps dg/g = +0.1 and 32 of -0.1, realization r branched from the
// state of its group r % 16), each
// realization written as a `simulate` run directory (write_run_directory). analyze on those
// directories must give what reduce_fdr gives on the realizations in memory, bit for bit: the
// spectrum, T_eff, chi, the FDR at the spectrum's resolution and through the response window,
// kappa, T_FDR / T_eff and the band statistics. The adapter's round trip and the replicates of
// analyze's response fit are checked on the same records.
#include "../reduction.hpp"
#include "measure/column_scenes.hpp"
#include "measure/ensemble.hpp"
#include "measure/fdr_measurement.hpp"
#include "measure/fdr_reduction.hpp"
#include "reference_engine/simulation.hpp"
#include "run_io/realization_adapter.hpp"
#include "run_io/run_set.hpp"
#include "run_io/tsv_table.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#ifndef ANALYZE_EXECUTABLE
#error "ANALYZE_EXECUTABLE must be defined by CMake"
#endif

namespace gfdr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kStationary = 16, kSteps = 32;
constexpr std::size_t kSegment = 512, kSegments = 2, kGroups = 16;
constexpr double kRelativeStep = 0.1;
constexpr double kDecorrelation = 85.0, kStepRecord = 283.0, kWindow = 170.0; // ~3, 10, 6 c/g

Scene base_scene() {
    Scene scene = verify::column_scene("analyze_matches_reduce_fdr", 100, 50.0, 0.05, 1.0, 7);
    scene.sample_interval = 1.0;
    return scene;
}

// The realization's scene as run_realization runs it (its index, the step after the
// decorrelation), for its summary.json.
Scene realization_scene(Scene scene, int index) {
    scene.realization = static_cast<std::uint64_t>(index);
    scene.equilibration = kDecorrelation;
    if (scene.gravity_step) scene.gravity_step->time += kDecorrelation;
    return scene;
}

// A realization as simulate writes a run: its samples, its profile, its totals.
void write_run(const fs::path& directory, const Scene& scene, const verify::Realization& r) {
    RunResult run;
    for (const SystemSample& s : r.samples) run.timeseries.restore(s);
    run.profile = ProfileAccumulator(scene.profile_bin_width, scene.width);
    ProfileAccumulator::Sums sums;
    sums.samples = r.samples.size();
    for (const ProfileRow& row : r.profile) {
        sums.count.push_back(row.count);
        sums.vx2.push_back(row.m_vx2 * row.count);
        sums.vz2.push_back(row.m_vz2 * row.count);
    }
    run.profile.restore(sums);
    run.start_time = 0.0;
    run.end_time = r.record_end;
    run.at_start = {r.counts_start, r.books_start, r.gravity_impulse_start};
    run.at_end = {r.counts_end, r.books_end, r.gravity_impulse_end};
    run.final_checkpoint.scene_toml = scene_to_toml(scene);
    write_run_directory(directory.string(), scene, run);
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class AnalyzeMatchesReduceFdr : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        root_ = fs::temp_directory_path() / ("gfdr_analyze_fdr_" + std::to_string(::getpid()));
        fs::remove_all(root_);
        const Scene scene = base_scene();
        // One branch state per group, 10 c/g apart along one trajectory (after ~40 c/g).
        const std::vector<EngineState> starts =
            verify::branch_states(scene, 1130.0, static_cast<int>(kGroups), 283.0);
        verify::EnsemblePlan plan{
            scene,          kStationary,
            kDecorrelation, scene.sample_interval * static_cast<double>(kSegment * kSegments - 1),
            true,           0,
            0.25,           2};
        stationary_ = verify::run_ensemble(plan, starts);
        for (const double sign : {1.0, -1.0}) {
            plan.scene = verify::stepped_scene(scene, kRelativeStep, sign);
            plan.realizations = kSteps;
            plan.record = kStepRecord;
            (sign > 0 ? plus_ : minus_) = verify::run_ensemble(plan, starts);
        }
        const auto write = [&](const std::vector<verify::Realization>& runs, const Scene& kind,
                               const std::string& name) {
            for (std::size_t i = 0; i < runs.size(); ++i) {
                char leaf[64];
                std::snprintf(leaf, sizeof leaf, "%s_%03zu", name.c_str(), i);
                const fs::path d = root_ / "runs" / leaf;
                write_run(d, realization_scene(kind, static_cast<int>(i)), runs[i]);
                directories_.push_back(d.string());
            }
        };
        write(stationary_, scene, "stationary");
        write(plus_, verify::stepped_scene(scene, kRelativeStep, 1.0), "plus");
        write(minus_, verify::stepped_scene(scene, kRelativeStep, -1.0), "minus");
        // The directories in an order of their own: analyze orders each kind by realization.
        std::reverse(directories_.begin(), directories_.end());

        verify::FdrReductionOptions options;
        options.segment_samples = kSegment;
        options.groups = kGroups;
        options.relative_step = kRelativeStep;
        options.integration_time = kWindow;
        options.band_low_hat = 0.0;   // analyze's default band: every bin of the grid
        options.band_high_hat = 10.0; // omega_hat_max
        options.grid_high_hat = 10.0;
        expected_ = verify::reduce_fdr(scene, stationary_, plus_, minus_, options);
    }
    static void TearDownTestSuite() { fs::remove_all(root_); }

    // analyze on the run directories, with the reduction's segments, groups and window.
    static fs::path run_analyze() {
        fs::path out = root_ / "out";
        std::string command = ANALYZE_EXECUTABLE;
        for (const std::string& d : directories_) command += " '" + d + "'";
        command += " --out '" + out.string() +
                   "' --no-plots --quiet --segments 2 --groups 16 --integration-time 170";
        command += " >'" + (root_ / "stdout.txt").string() + "' 2>'" +
                   (root_ / "stderr.txt").string() + "'";
        // NOLINTNEXTLINE(concurrency-mt-unsafe): the test runs the program from its only thread
        const int status = std::system(command.c_str());
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
            << read_text(root_ / "stderr.txt");
        return out;
    }

    static inline fs::path root_;
    static inline std::vector<verify::Realization> stationary_, plus_, minus_;
    static inline std::vector<std::string> directories_;
    static inline verify::FdrReduction expected_;
};

// Equal as doubles, NaN equal to NaN.
::testing::AssertionResult same(const std::vector<double>& actual,
                                const std::vector<double>& expected, const std::string& what) {
    if (actual.size() != expected.size())
        return ::testing::AssertionFailure()
               << what << ": " << actual.size() << " values, not " << expected.size();
    for (std::size_t i = 0; i < actual.size(); ++i) {
        const bool both_nan = std::isnan(actual[i]) && std::isnan(expected[i]);
        if (!both_nan && actual[i] != expected[i])
            return ::testing::AssertionFailure()
                   << what << "[" << i << "]: " << actual[i] << " vs " << expected[i];
    }
    return ::testing::AssertionSuccess();
}

analysis::TsvTable table(const fs::path& path) {
    return analysis::read_tsv_table(path, {});
}

// A column by its name without the unit.
const std::vector<double>& column(const analysis::TsvTable& t, const std::string& name) {
    for (std::size_t c = 0; c < t.header.size(); ++c)
        if (t.header[c].substr(0, t.header[c].find('[')) == name) return t.columns[c];
    throw std::out_of_range("no column " + name);
}

std::vector<double> as_doubles(const std::vector<int>& v) {
    return {v.begin(), v.end()};
}

TEST_F(AnalyzeMatchesReduceFdr, RunDirectoriesGiveBackTheRealizations) {
    std::vector<analysis::RunDirectory> runs;
    runs.reserve(directories_.size());
    for (const std::string& d : directories_) runs.push_back(analysis::read_run_directory(d));
    const analysis::RunRealizations series =
        analysis::to_realizations(analysis::group_runs(std::move(runs)));
    EXPECT_EQ(series.scene.sample_interval, base_scene().sample_interval);
    EXPECT_EQ(series.scene.particles, base_scene().particles);
    EXPECT_EQ(series.scene.gravity, base_scene().gravity);
    EXPECT_DOUBLE_EQ(series.relative_step, kRelativeStep);
    const auto check = [](const std::vector<verify::Realization>& read,
                          const std::vector<verify::Realization>& made, const char* kind) {
        ASSERT_EQ(read.size(), made.size()) << kind;
        for (std::size_t i = 0; i < made.size(); ++i) {
            ASSERT_EQ(read[i].samples.size(), made[i].samples.size()) << kind << i;
            for (std::size_t k = 0; k < made[i].samples.size(); ++k) {
                const SystemSample &a = read[i].samples[k], &b = made[i].samples[k];
                ASSERT_TRUE(a.time == b.time && a.Z == b.Z && a.Vz == b.Vz && a.K == b.K &&
                            a.Kx == b.Kx && a.Kz == b.Kz)
                    << kind << " " << i << " sample " << k;
            }
            ASSERT_EQ(read[i].profile.size(), made[i].profile.size()) << kind << i;
        }
    };
    check(series.stationary, stationary_, "stationary");
    check(series.plus, plus_, "+dg");
    check(series.minus, minus_, "-dg");
}

TEST_F(AnalyzeMatchesReduceFdr, AnalyzeGivesTheNumbersOfReduceFdr) {
    const fs::path out = run_analyze();
    const verify::FdrReduction& e = expected_;
    ASSERT_TRUE(e.predictions) << "the records must allow the window-matched FDR";
    ASSERT_TRUE(e.temperature.matched && e.temperature.scale);

    const analysis::TsvTable spectrum = table(out / "spectrum.tsv");
    EXPECT_TRUE(same(column(spectrum, "S"), e.stationary.spectrum.power, "S"));
    EXPECT_TRUE(same(column(spectrum, "S_err"), e.stationary.spectrum.standard_error, "S_err"));

    const analysis::TsvTable response = table(out / "response.tsv");
    const analysis::FrequencyResponse& chi = e.response.response;
    EXPECT_TRUE(same(column(response, "omega"), chi.angular_frequency, "omega"));
    EXPECT_TRUE(same(column(response, "chi_re"), chi.real_part, "chi'"));
    EXPECT_TRUE(same(column(response, "chi_re_err"), chi.real_error, "chi' error"));
    EXPECT_TRUE(same(column(response, "chi_im"), chi.imag_part, "chi''"));
    EXPECT_TRUE(same(column(response, "chi_im_err"), chi.imag_error, "chi'' error"));
    EXPECT_TRUE(same(column(response, "chi_im_plus"), e.response.plus.imag_part, "chi'' +dg"));
    EXPECT_TRUE(same(column(response, "chi_im_minus"), e.response.minus.imag_part, "chi'' -dg"));

    const analysis::TsvTable fdr = table(out / "fdr.tsv");
    const verify::FdrTemperature& t = e.temperature;
    EXPECT_TRUE(same(column(fdr, "lhs_omega_S_over_2Teff"), t.fdr.lhs, "omega S / 2 T_eff"));
    EXPECT_TRUE(same(column(fdr, "lhs_err"), t.fdr.lhs_error, "its error"));
    EXPECT_TRUE(same(column(fdr, "rhs_chi_im"), t.fdr.rhs, "chi'' (rhs)"));
    EXPECT_TRUE(same(column(fdr, "rhs_err"), t.fdr.rhs_error, "rhs error"));
    EXPECT_TRUE(same(column(fdr, "z"), t.fdr.z_score, "z"));
    EXPECT_TRUE(same(column(fdr, "dof"), t.fdr.dof, "dof"));
    EXPECT_TRUE(same(column(fdr, "lhs_window_matched"), t.matched->lhs, "window-matched lhs"));
    EXPECT_TRUE(same(column(fdr, "lhs_window_matched_err"), t.matched->lhs_error, "its error"));
    EXPECT_TRUE(same(column(fdr, "z_window_matched"), t.matched->z_score, "matched z"));
    EXPECT_TRUE(same(column(fdr, "used_in_window_matched_band"), as_doubles(t.used), "used"));
    EXPECT_TRUE(same(column(fdr, "kappa"), t.ratio.value, "kappa"));
    EXPECT_TRUE(same(column(fdr, "kappa_err"), t.ratio.error, "kappa error"));
    EXPECT_TRUE(same(column(fdr, "kappa_z"), t.ratio.z, "kappa z"));

    const json s = json::parse(read_text(out / "summary.json"));
    EXPECT_EQ(s["effective_temperature"]["value"].get<double>(), e.stationary.temperature.mean);
    EXPECT_EQ(s["effective_temperature"]["error"].get<double>(), e.stationary.temperature.error);
    EXPECT_EQ(s["dimensionless"]["c_over_g"].get<double>(), e.time_scale);
    const json& f = s["fdr"];
    EXPECT_EQ(f["chi_square"].get<double>(), t.band.chi_square);
    EXPECT_EQ(f["p_value"].get<double>(), t.band.p_value);
    EXPECT_EQ(f["points"].get<std::size_t>(), t.band.points);
    EXPECT_EQ(f["window_matched"]["chi_square"].get<double>(), t.matched_band->chi_square);
    EXPECT_EQ(f["window_matched"]["p_value"].get<double>(), t.matched_band->p_value);
    EXPECT_EQ(f["t_fdr_over_t_eff"]["value"].get<double>(), t.scale->ratio);
    EXPECT_EQ(f["t_fdr_over_t_eff"]["error"].get<double>(), t.scale->error);
    EXPECT_EQ(f["t_fdr_over_t_eff"]["plus"]["value"].get<double>(), t.per_sign.at(0).ratio);
    EXPECT_EQ(f["t_fdr_over_t_eff"]["minus"]["error"].get<double>(), t.per_sign.at(1).error);
    if (t.joint) {
        EXPECT_EQ(f["joint_test"]["t_square"].get<double>(), t.joint->t_square);
        EXPECT_EQ(f["joint_test"]["p_value"].get<double>(), t.joint->p_value);
    } else {
        EXPECT_TRUE(f["joint_test"].is_null());
    }
    std::printf("[ stats    ] T_FDR / T_eff = %.4f +- %.4f over %zu bins; matched band chi2 = "
                "%.1f over %zu bins, p = %.3g\n",
                t.scale->ratio, t.scale->error, t.scale->bins.size(), t.matched_band->chi_square,
                t.matched_band->points, t.matched_band->p_value);
}

// analyze's fit of chi takes its covariance from delete-one-group replicates it makes by
// calling reduce_response without each group: for groups of equal size those are the
// replicates reduce_response makes itself (chi'' of each, to roundoff).
TEST_F(AnalyzeMatchesReduceFdr, FitReplicatesAreReduceResponsesOwn) {
    const verify::FdrReduction& e = expected_;
    const analyze::ResponseReplicates r =
        analyze::response_replicates(base_scene(), kRelativeStep, plus_, minus_, kWindow, e.grid,
                                     e.stationary.height_groups, kGroups);
    ASSERT_EQ(r.imag.size(), e.response.imag_replicates.size());
    double scale = 0.0;
    for (const double v : e.response.response.imag_part) scale = std::max(scale, std::fabs(v));
    for (std::size_t g = 0; g < kGroups; ++g)
        for (std::size_t j = 0; j < e.grid.count; ++j)
            ASSERT_NEAR(r.imag[g][j], e.response.imag_replicates[g][j], 1e-12 * scale)
                << "group " << g << " bin " << j;
}

} // namespace
} // namespace gfdr
