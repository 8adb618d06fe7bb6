// Running a campaign: per scene one task reaches the stationary state (checked: no drift of
// K and Z between two windows beyond their block errors) and lays out the branch states along
// one master trajectory, `ladder_spacing` c/g apart; then every realization is one task that
// branches from branch state (index % groups). The campaign runs in stages, the scene with the
// fewest expected events left first: a stage runs one scene's realizations beside the next
// scene's master (or, when that master is not done, the next masters, one per thread), so that
// a campaign spread over sittings completes whole scenes early (staging.hpp). Each task writes
// one file, atomically, whose contents depend only on (scene, seed, index): tasks are spread over
// MPI ranks (index % ranks) and OpenMP threads in any order, files already present are skipped,
// so a killed campaign resumes without losing or repeating a realization and gives the same
// bytes at any thread or rank count.
#pragma once

#include "plan.hpp"
#include "realization_kind.hpp"

#include "measure/ensemble.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gfdr::reproduce {

struct CampaignOptions {
    CampaignScale scale = CampaignScale::preview;
    std::vector<int> figures; // empty: all
    std::string out;          // campaign folder
    int threads = 1;
    std::uint64_t seed = 1;
    bool quiet = false;
    // Reduce what the folder holds and run nothing: figures with incomplete ensembles are left
    // out, and Fig. 11 reports the restitutions that are complete (a long campaign's interim).
    bool report_only = false;
    int rank = 0, ranks = 1;
    std::function<void()> barrier = [] {}; // waits for every rank
    std::function<double(double)> sum_over_ranks = [](double x) { return x; };
};

// A file the reductions need is not there yet (the campaign has not reached it): an interim
// report (--report-only) leaves out what needed it; anywhere else it is an internal error. Bad
// or damaged files are ConfigErrors, never this.
class NotComputedYet : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// What the stationarity task found, read back by the realizations and the reductions.
struct BaseState {
    double time_scale = 0.0; // c/g from K over the second check window
    double kinetic = 0.0, height = 0.0;
    double kinetic_drift_z = 0.0, height_drift_z = 0.0; // window difference / its error
    int check_attempts = 0;
    bool stationary = false;
    double master_time = 0.0; // simulated time of the master trajectory
    double events = 0.0;
};

std::string scene_folder(const std::string& out, const std::string& scene);
std::string realization_path(const std::string& out, const std::string& scene, RealizationKind kind,
                             int index);
BaseState read_base_state(const std::string& out, const std::string& scene);

// How many realizations of each kind but the rungs (the master's) these needs.
std::vector<std::pair<RealizationKind, int>> realization_counts(const SceneNeeds& needs);

// dg/g of a step size.
double step_of(const ScaleSizes& sizes, StepSize size);

// Sample intervals recorded by a realization of this kind (after its decorrelation).
double record_samples(const ScaleSizes& sizes, RealizationKind kind);

// The scene of a realization kind with its sample interval set from the base state.
Scene realization_scene(const SceneNeeds& needs, const ScaleSizes& sizes, std::uint64_t seed,
                        RealizationKind kind, double time_scale);

// Fig. 11's result for one scene (its panel, claims and T_eff / T), written to the scene's folder
// when its ensembles are reduced complete. It is small, where the realization files it comes
// from are ~45 MB per scene at paper scale: kept in golden_data, it lets a campaign that lost
// its folder (a replaced machine) go on with the other scenes. A scene whose result is kept runs
// only what the other requested figures need of it (nothing for Fig. 11 alone).
std::string fig11_result_path(const std::string& out, const std::string& scene);
// Bumped when the Fig. 11 reduction changes what it computes: results kept by an older one are
// then reduced again (or, without their realizations, left pending). The formats are listed in
// docs/CHANGELOG.md.
inline constexpr int fig11_result_format = 3;
// The scene's kept result, or nullopt if there is none or it was reduced in another format or
// from other ensemble sizes than Fig. 11 now needs; throws ConfigError if it is malformed or
// belongs to another scene, scale or seed.
std::optional<nlohmann::json> read_fig11_result(const CampaignOptions& options,
                                                const std::string& scene);
// What Fig. 11 reads of the scene (realization counts by kind), as a kept result records it:
// not what other figures of the campaign need of the same scene.
nlohmann::json fig11_counts_json(CampaignScale scale, const std::string& scene);

struct CampaignTotals {
    double events = 0.0, wall_seconds = 0.0;
    int tasks_run = 0, tasks_skipped = 0;
};

// What is done and what is left of the campaign, a line per scene and a total (realizations
// present of each kind, the master, kept Fig. 11 results; the expected events left, in hours at
// `events_per_second`, whose origin `rate_source` names), and for each scene whose master is
// laid out the autocorrelation of K and Z at the branch spacing along it (are the branch states
// independent?). Reads the folder, runs nothing.
std::string campaign_status(const CampaignOptions& options, double events_per_second,
                            const std::string& rate_source);

// Runs (or resumes) every task of the campaign on this rank; returns after all ranks finished.
CampaignTotals run_campaign(const CampaignOptions& options);

} // namespace gfdr::reproduce
