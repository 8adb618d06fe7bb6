// `analyze` end to end on fake run directories made of exact Langevin data (fake_run_writer):
// it recovers the generating numbers, and bad input gives one error line, exit code 2 and no
// output at all.
#include "analysis/tests/test_support.hpp"
#include "run_io/fake_run_writer.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef ANALYZE_EXECUTABLE
#error "ANALYZE_EXECUTABLE must be defined by CMake"
#endif

namespace gfdr::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::kZThreshold;
using test::z_within;

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

std::string read_file(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class AnalyzeCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        root_ = fs::temp_directory_path() / ("gfdr_analyze_test_" + std::to_string(::getpid()));
        fs::remove_all(root_);
        // 32 stationary runs of 4096 samples (50 relaxation times 2/μ each) and 48 step runs of
        // each sign of 700 samples (100 before the step): small, but enough for every table
        // and error bar, and for 32 groups of the shared reduction.
        FakeSceneSpec spec;
        spec.samples = 4096;
        for (int r = 0; r < 32; ++r) {
            const fs::path d = root_ / "runs" / ("stationary_" + std::to_string(r));
            write_fake_run(d, spec, 11, r, false);
            stationary_.push_back(d.string());
        }
        FakeSceneSpec step = spec;
        step.samples = 700;
        step.pre_step_samples = 100;
        for (int r = 0; r < 48; ++r) {
            const fs::path d = root_ / "runs" / ("step_" + std::to_string(r));
            write_fake_run(d, step, 12, r, true);
            step_.push_back(d.string());
        }
        step.step_delta = -step.step_delta;
        for (int r = 0; r < 48; ++r) {
            const fs::path d = root_ / "runs" / ("step_minus_" + std::to_string(r));
            write_fake_run(d, step, 13, r, true);
            minus_.push_back(d.string());
        }
    }
    static void TearDownTestSuite() { fs::remove_all(root_); }

    static CommandResult run(const std::vector<std::string>& args) {
        std::string command = ANALYZE_EXECUTABLE;
        for (const std::string& a : args) command += " '" + a + "'";
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        command += " >" + out.string() + " 2>" + err.string();
        // NOLINTNEXTLINE(concurrency-mt-unsafe): the test runs the program from its only thread
        const int status = std::system(command.c_str());
        CommandResult r;
        r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = read_file(out);
        r.err = read_file(err);
        return r;
    }

    // Stationary runs and +dg steps, and with both_signs the -dg steps too.
    static std::vector<std::string> all_runs(bool both_signs = true) {
        std::vector<std::string> v = stationary_;
        v.insert(v.end(), step_.begin(), step_.end());
        if (both_signs) v.insert(v.end(), minus_.begin(), minus_.end());
        return v;
    }

    // Copies a run directory so that it can be damaged without touching the others.
    static fs::path copy_run(const std::string& from, const std::string& name) {
        fs::path to = root_ / "damaged" / name;
        fs::remove_all(to);
        fs::create_directories(to.parent_path());
        fs::copy(from, to, fs::copy_options::recursive);
        return to;
    }

    // Exit code 2, a single "analyze: ..." line, and `out` not created.
    static void expect_input_error(std::vector<std::string> args, const std::string& must_mention) {
        const fs::path out = root_ / "should_not_exist";
        fs::remove_all(out);
        args.emplace_back("--out");
        args.push_back(out.string());
        args.emplace_back("--no-plots");
        const CommandResult r = run(args);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("analyze: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(must_mention), std::string::npos) << "stderr: " << r.err;
        EXPECT_FALSE(fs::exists(out));
    }

    static inline fs::path root_;
    static inline std::vector<std::string> stationary_, step_, minus_;
};

// The generating numbers through the shared reduction (reduce_fdr: stationary runs and steps of
// both signs).
TEST_F(AnalyzeCli, RecoversTheGeneratingNumbers) {
    const fs::path out = root_ / "out";
    std::vector<std::string> args = all_runs();
    args.insert(args.end(), {"--out", out.string(), "--no-plots", "--segments", "4", "--quiet"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << "--quiet must print nothing: " << r.out;
    for (const char* f :
         {"summary.json", "spectrum.tsv", "spectrum_K.tsv", "response.tsv", "response_time.tsv",
          "fdr.tsv", "velocity_distribution.tsv", "profile.tsv"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    const json s = json::parse(read_file(out / "summary.json"));

    // Deterministic: the scene's dimensionless numbers (N = 5000, L = 100, r = 0.99).
    EXPECT_DOUBLE_EQ(s["dimensionless"]["N_z"].get<double>(), 50.0);
    EXPECT_NEAR(s["dimensionless"]["X"].get<double>(), 0.5, 1e-12);
    EXPECT_NEAR(s["dimensionless"]["Lambda"].get<double>(), 6.2509, 1e-4);
    // The shared reduction, with one group per stationary run (32 < 48 steps of each sign).
    EXPECT_EQ(s["analyze"]["groups"].get<int>(), 32);
    EXPECT_EQ(s["response"]["signs"].size(), 2u);
    EXPECT_EQ(s["response"]["estimator"].get<std::string>().rfind("reduce_fdr", 0), 0u);
    EXPECT_EQ(s["spectrum"]["realizations"].get<int>(), 32);
    // Statistical (|z| ≤ 3.29 each): T_eff = 1.5, c = 1 (K fluctuates by 1e-3 only), and the
    // fits recover μ̂ = 0.5, Ω̂ = 1.7 from Ŝ and, through the scaling relation, from χ̂.
    const auto check = [&](const json& ve, double truth, const std::string& what) {
        EXPECT_TRUE(z_within(ve["value"].get<double>(), truth, ve["error"].get<double>(),
                             kZThreshold, what));
    };
    check(s["effective_temperature"], 1.5, "T_eff");
    // Power: the fits' errors exclude an Ω̂ 10% off (T_eff is only known to ±3% from these
    // small runs; the FDR unit test shows the power against a 10% wrong T_eff).
    const auto excluded = [&](const json& ve, double wrong) {
        return !z_within(ve["value"].get<double>(), wrong, ve["error"].get<double>(), kZThreshold);
    };
    EXPECT_TRUE(excluded(s["fit_spectrum"]["Omega_hat"], 1.87));
    EXPECT_TRUE(excluded(s["fit_response"]["Omega_hat"], 1.87));
    check(s["dimensionless"]["c"], 1.0, "c");
    check(s["fit_spectrum"]["mu_hat"], 0.5, "spectrum fit mu_hat");
    check(s["fit_spectrum"]["Omega_hat"], 1.7, "spectrum fit Omega_hat");
    check(s["fit_response"]["mu_hat"], 0.5, "response fit mu_hat");
    check(s["fit_response"]["Omega_hat"], 1.7, "response fit Omega_hat");
    EXPECT_EQ(s["fit_response"]["method"],
              "generalised least squares with the covariance over the delete-one-group "
              "replicates");
    // The FDR holds with T_eff, at the spectrum's resolution and through the response window.
    EXPECT_GE(s["fdr"]["p_value"].get<double>(), test::kFalseFailureRate) << s["fdr"].dump();
    EXPECT_GE(s["fdr"]["window_matched"]["p_value"].get<double>(), test::kFalseFailureRate)
        << s["fdr"].dump();
    check(s["fdr"]["t_fdr_over_t_eff"], 1.0, "T_FDR / T_eff");
    check(s["fdr"]["t_fdr_over_t_eff"]["plus"], 1.0, "T_FDR / T_eff from +dg");
    check(s["fdr"]["t_fdr_over_t_eff"]["minus"], 1.0, "T_FDR / T_eff from -dg");
    EXPECT_GE(s["velocity_distribution"]["gaussian_test"]["p_value"].get<double>(),
              test::kFalseFailureRate);
    EXPECT_DOUBLE_EQ(s["response"]["lambda"].get<double>(), 1.1);
    // Parseval of the written spectrum: the same average on both sides, roundoff only.
    const double integral = s["spectrum"]["parseval"]["integral_S_domega_over_2pi"];
    const double variance = s["spectrum"]["parseval"]["mean_windowed_variance"];
    EXPECT_NEAR(integral / variance, 1.0, 1e-10);

    // Tables carry units and errors.
    const std::string fdr = read_file(out / "fdr.tsv");
    EXPECT_NE(fdr.find("lhs_err[tau^2/m]"), std::string::npos);
    EXPECT_NE(fdr.find("kappa_err[1]"), std::string::npos);
    EXPECT_NE(read_file(out / "spectrum.tsv").find("S_err[sigma^2*tau]"), std::string::npos);

    // Stationary runs alone: no response or FDR tables, and the stale ones are removed.
    const CommandResult again = run([&] {
        std::vector<std::string> a = stationary_;
        a.insert(a.end(), {"--out", out.string(), "--no-plots", "--quiet"});
        return a;
    }());
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_FALSE(fs::exists(out / "response.tsv"));
    EXPECT_FALSE(fs::exists(out / "fdr.tsv"));
    EXPECT_TRUE(json::parse(read_file(out / "summary.json"))["fdr"].is_null());
}

// Steps of one sign: chi from each run by the scaling relation (no control variates, groups or
// window-matched FDR), labelled and warned about; it too recovers the generating numbers.
TEST_F(AnalyzeCli, OneSignHasItsOwnLabelledEstimator) {
    const fs::path out = root_ / "out_one_sign";
    std::vector<std::string> args = all_runs(false);
    args.insert(args.end(), {"--out", out.string(), "--no-plots", "--segments", "4", "--quiet"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json s = json::parse(read_file(out / "summary.json"));
    EXPECT_EQ(s["response"]["signs"], json::array({"+dg"}));
    EXPECT_FALSE(s["response"]["control_variates"].get<bool>());
    EXPECT_NE(s["warnings"].dump().find("one sign only"), std::string::npos) << s["warnings"];
    EXPECT_TRUE(s["fdr"]["window_matched"].is_null());
    EXPECT_TRUE(s["fdr"]["t_fdr_over_t_eff"].is_null());
    EXPECT_DOUBLE_EQ(s["response"]["lambda"].get<double>(), 1.1);
    const auto check = [&](const json& ve, double truth, const std::string& what) {
        EXPECT_TRUE(z_within(ve["value"].get<double>(), truth, ve["error"].get<double>(),
                             kZThreshold, what));
    };
    check(s["fit_response"]["mu_hat"], 0.5, "response fit mu_hat");
    check(s["fit_response"]["Omega_hat"], 1.7, "response fit Omega_hat");
    EXPECT_FALSE(z_within(s["fit_response"]["Omega_hat"]["value"].get<double>(), 1.87,
                          s["fit_response"]["Omega_hat"]["error"].get<double>(), kZThreshold));
    EXPECT_EQ(s["fit_response"]["method"],
              "generalised least squares with the covariance over realizations");
    EXPECT_GE(s["fdr"]["p_value"].get<double>(), test::kFalseFailureRate) << s["fdr"].dump();
    // The window-matched columns are there, and nan.
    const std::string fdr = read_file(out / "fdr.tsv");
    EXPECT_NE(fdr.find("kappa[1]"), std::string::npos);
}

// What the shared reduction cannot take is an input error, not a silent fallback.
TEST_F(AnalyzeCli, OptionsAndRunsTheReductionCannotTakeAreInputErrors) {
    std::vector<std::string> args = all_runs();
    args.insert(args.end(), {"--groups", "1"});
    expect_input_error(args, "--groups");
    args.back() = "33"; // more groups than the 32 stationary runs
    expect_input_error(args, "--groups 33");
    expect_input_error({stationary_[0], stationary_[1], "--window", "rectangular"}, "Hann");
    std::vector<std::string> steps = step_;
    steps.insert(steps.end(), minus_.begin(), minus_.end());
    expect_input_error(steps, "need stationary runs");
    // -dg steps of another |dg| are not the same protocol as the +dg ones.
    std::vector<std::string> mixed = all_runs(false);
    for (int i = 0; i < 2; ++i) {
        const fs::path bad = copy_run(minus_[i], "other_dg_" + std::to_string(i));
        json summary = json::parse(read_file(bad / "summary.json"));
        summary["scene"]["gravity_step"]["delta"] = -0.002;
        std::ofstream(bad / "summary.json") << summary.dump(2);
        mixed.push_back(bad.string());
    }
    expect_input_error(mixed, "one protocol");
}

// The wall rates come from each stationary run's own totals (this_run), not from the totals
// since t = 0: the fake runs carry 1000 + r wall collisions over 4095 intervals of 5 (r = 0..7).
TEST_F(AnalyzeCli, WallRatesFromEachRunsOwnTotals) {
    const fs::path out = root_ / "out_wall";
    std::vector<std::string> args(stationary_.begin(), stationary_.begin() + 8);
    args.insert(args.end(), {"--out", out.string(), "--no-plots", "--quiet"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json wall = json::parse(read_file(out / "summary.json")).at("wall");
    const double duration = 4095 * 5.0;
    const double error = std::sqrt(6.0 / 8.0) / duration; // sd of 0..7 is sqrt(6)
    for (const char* rate : {"bottom_wall_collision_rate", "injected_power", "dissipated_power"}) {
        EXPECT_NEAR(wall.at(rate).at("value").get<double>(), 1003.5 / duration, 1e-12) << rate;
        EXPECT_NEAR(wall.at(rate).at("error").get<double>(), error, 1e-12) << rate;
    }
}

TEST_F(AnalyzeCli, WritesPlotsOrSaysWhyNot) {
    const fs::path out = root_ / "out_plots";
    std::vector<std::string> args = all_runs();
    args.insert(args.end(), {"--out", out.string(), "--segments", "4", "--quiet"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const bool have_matplotlib =
        // NOLINTNEXTLINE(concurrency-mt-unsafe): the test's only thread
        std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") == 0;
    if (have_matplotlib) {
        for (const char* f : {"fdr.png", "spectrum.png", "spectrum_scaled.png", "response.png",
                              "velocity_distribution.png", "profile.png"})
            EXPECT_TRUE(fs::exists(out / f)) << f << "\n" << r.err;
    } else {
        EXPECT_NE(r.err.find("matplotlib"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::exists(out / "fdr.tsv"));
    }
    // No temporaries left behind.
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST_F(AnalyzeCli, SkipTimeDropsTheStartOfStationaryRuns) {
    // 4096 samples at Δ = 5: skipping 5000 τ leaves 3096 samples, one segment of that length.
    const fs::path out = root_ / "out_skip";
    std::vector<std::string> args = stationary_;
    args.insert(args.end(),
                {"--out", out.string(), "--no-plots", "--quiet", "--skip-time", "5000"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json s = json::parse(read_file(out / "summary.json"));
    EXPECT_EQ(s["spectrum"]["segment_length"].get<int>(), 3096);
    EXPECT_EQ(s["analyze"]["skip_time"].get<double>(), 5000.0);
    expect_input_error({stationary_[0], stationary_[1], "--skip-time", "1e9"}, "--skip-time");
}

TEST_F(AnalyzeCli, WithoutMatplotlibTheTablesAreStillWritten) {
    // An interpreter that cannot see matplotlib: /usr/bin/python3 -S skips site-packages.
    const fs::path python = root_ / "python_without_site";
    std::ofstream(python) << "#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n";
    fs::permissions(python, fs::perms::owner_all);
    const fs::path out = root_ / "out_no_matplotlib";
    std::vector<std::string> args = all_runs();
    args.insert(args.end(), {"--out", out.string(), "--python", python.string(), "--quiet"});
    const CommandResult r = run(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("matplotlib"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(out / "fdr.tsv"));
    EXPECT_FALSE(fs::exists(out / "fdr.png"));
}

TEST_F(AnalyzeCli, MissingFileIsAnInputError) {
    const fs::path bad = copy_run(stationary_[0], "missing");
    fs::remove(bad / "timeseries.tsv");
    std::vector<std::string> args = stationary_;
    args[0] = bad.string();
    expect_input_error(args, "timeseries.tsv");
}

TEST_F(AnalyzeCli, MissingDirectoryIsAnInputError) {
    expect_input_error({stationary_[0], stationary_[1], (root_ / "no_such_run").string()},
                       "not a directory");
}

TEST_F(AnalyzeCli, MismatchedScenesAreAnInputError) {
    const fs::path bad = copy_run(stationary_[0], "other_scene");
    json summary = json::parse(read_file(bad / "summary.json"));
    summary["scene"]["restitution"] = 0.95;
    summary["scene"]["realization"] = 1000;
    std::ofstream(bad / "summary.json") << summary.dump(2);
    std::vector<std::string> args = stationary_;
    args.push_back(bad.string());
    expect_input_error(args, "restitution");
}

TEST_F(AnalyzeCli, OneRealizationIsTooFewForAnErrorBar) {
    expect_input_error({stationary_[0]}, "at least 2 realizations");
    std::vector<std::string> args = stationary_;
    args.push_back(step_[0]);
    expect_input_error(args, "only 1 gravity-step run");
}

TEST_F(AnalyzeCli, CopiedRunIsNotANewRealization) {
    const fs::path copy = copy_run(stationary_[0], "copy");
    expect_input_error({stationary_[0], stationary_[1], copy.string()}, "same seed");
}

TEST_F(AnalyzeCli, MalformedTablesAreInputErrors) {
    const fs::path bad = copy_run(stationary_[0], "malformed");
    std::string text = read_file(bad / "timeseries.tsv");
    const std::size_t row = text.find("\n5\t");
    ASSERT_NE(row, std::string::npos);
    text.replace(row + 1, 1, "five");
    std::ofstream(bad / "timeseries.tsv") << text;
    std::vector<std::string> args = stationary_;
    args[0] = bad.string();
    expect_input_error(args, "is not a number");

    const fs::path short_row = copy_run(stationary_[0], "short_row");
    std::ofstream(short_row / "timeseries.tsv", std::ios::app) << "1\t2\n";
    args[0] = short_row.string();
    expect_input_error(args, "tab-separated fields");

    const fs::path bad_json = copy_run(stationary_[0], "bad_json");
    std::ofstream(bad_json / "summary.json") << "{\"scene\": ";
    args[0] = bad_json.string();
    expect_input_error(args, "not valid JSON");
}

TEST_F(AnalyzeCli, UsageErrorsExitWithTwo) {
    const CommandResult r = run({stationary_[0]});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("(see --help)"), std::string::npos) << r.err;
    const CommandResult help = run({"--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("--band-low"), std::string::npos);
}

TEST_F(AnalyzeCli, FailureLeavesAnExistingOutputDirectoryUntouched) {
    const fs::path out = root_ / "existing";
    fs::create_directories(out);
    std::ofstream(out / "keep.txt") << "mine\n";
    const CommandResult r = run({stationary_[0], "--out", out.string(), "--no-plots"});
    EXPECT_EQ(r.exit_code, 2);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"keep.txt"});
}

} // namespace
} // namespace gfdr::analysis
