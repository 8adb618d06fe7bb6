#include "campaign.hpp"

#include "analysis/statistics.hpp"
#include "measure/fdr_measurement.hpp"
#include "realization_file.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/observers.hpp"
#include "reference_engine/simulation.hpp"
#include "run_ledger.hpp"
#include "staging.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace gfdr::reproduce {
namespace {

using Clock = std::chrono::steady_clock;

// Far from every realization index: the master trajectory's wall streams.
constexpr std::uint64_t master_realization = 1'000'000'000'000ULL;
// Seed offsets of the small- and large-step ensembles: streams distinct from the dg/g =
// relative_step ones and from each other.
constexpr std::uint64_t small_step_seed_offset = 7919, large_step_seed_offset = 104729;

std::string state_path(const std::string& out, const std::string& scene, int group) {
    return scene_folder(out, scene) + "/state_" + std::to_string(group) + ".ckpt";
}
std::string base_path(const std::string& out, const std::string& scene) {
    return scene_folder(out, scene) + "/base.json";
}

double guessed_time_scale(const Scene& scene) {
    return std::sqrt(2.0 *
                     guessed_kinetic_energy(scene.restitution, scene.particles / scene.width)) /
           scene.gravity;
}

struct Window {
    double kinetic = 0, kinetic_error = 0, height = 0, height_error = 0;
};

// Means of K and Z over `length`, with errors from `blocks` block means (sampled 16 per block).
Window measure_window(Engine& engine, double length, int blocks) {
    std::vector<double> k_blocks, z_blocks;
    const double block = length / blocks;
    for (int b = 0; b < blocks; ++b) {
        double k = 0, z = 0;
        const double t0 = engine.time();
        for (int s = 1; s <= 16; ++s) {
            engine.advance_to(t0 + block * s / 16.0);
            const SystemSample sample = engine.sample();
            k += sample.K / 16.0;
            z += sample.Z / 16.0;
        }
        k_blocks.push_back(k);
        z_blocks.push_back(z);
    }
    const auto k = verify::mean_error(k_blocks), z = verify::mean_error(z_blocks);
    return {k.mean, k.error, z.mean, z.error};
}

void write_json(const std::string& path, const nlohmann::json& json) {
    write_file_atomically(path, json.dump(1) + "\n");
}

std::string check_path(const std::string& out, const std::string& scene) {
    return scene_folder(out, scene) + "/check.json";
}

// The master trajectory from `engine` for `duration`, sampled every `interval`: one rung.
verify::Realization record_rung(Engine& engine, double duration, double interval,
                                double profile_bin_width, double width) {
    verify::Realization rung;
    rung.counts_start = engine.counts();
    rung.record_start = engine.time();
    ProfileAccumulator profile(profile_bin_width, width);
    const auto steps = std::lround(duration / interval);
    for (long k = 1; k <= steps; ++k) {
        engine.advance_to(rung.record_start + static_cast<double>(k) * interval);
        rung.samples.push_back(engine.sample());
        profile.record(engine);
    }
    rung.profile = profile.rows();
    engine.for_each_disk([&](double x, double z, double, double) {
        rung.snapshot_x.push_back(x);
        rung.snapshot_z.push_back(z);
    });
    rung.record_end = engine.time();
    rung.counts_end = engine.counts();
    return rung;
}

void write_checkpoint(const std::string& path, const Scene& scene, const Engine& engine) {
    Checkpoint checkpoint;
    checkpoint.scene_toml = scene_to_toml(scene);
    checkpoint.state = engine.state();
    write_file_atomically(path, serialize_checkpoint(checkpoint));
}

// The master scene of a scene of the campaign.
Scene master_scene(const SceneNeeds& needs, const ScaleSizes& sizes, std::uint64_t seed) {
    Scene master = campaign_scene(needs, sizes, seed);
    master.realization = master_realization;
    return master;
}

// Branch state `group` of the scene's master, which must have been laid out under `master`:
// a state from another scene (another version's sizes, a hand-edited folder) continued or
// branched under this one would mix two ensembles without a word.
EngineState read_master_state(const std::string& out, const Scene& master, const std::string& scene,
                              int group) {
    const std::string path = state_path(out, scene, group);
    Checkpoint checkpoint = read_checkpoint(path);
    if (checkpoint.scene_toml != scene_to_toml(master))
        throw ConfigError(path + ": laid out under another scene than this campaign's master of " +
                          scene + " (another version's sizes?): remove " +
                          scene_folder(out, scene) + " or choose another --out");
    return std::move(checkpoint.state);
}

// Whether branch state `state` of the scene's master and what came with it (the check for state
// 0, the rung otherwise) are there and read back: a damaged file (its checksum fails) counts as
// missing, so the master lays it out again from the state before it, with the same bytes.
bool branch_state_readable(const std::string& out, const std::string& scene, int state) {
    try {
        if (!std::filesystem::exists(state_path(out, scene, state))) return false;
        read_checkpoint(state_path(out, scene, state));
        return state == 0
                   ? std::filesystem::exists(check_path(out, scene))
                   : read_realization(realization_path(out, scene, RealizationKind::rung, state))
                         .has_value();
    } catch (const ConfigError&) {
        return false;
    }
}

// Equilibrate and check stationarity (check.json, state_0), then lay out the branch states
// rung by rung (rung_j.bin, state_j): each rung restarts from the state file before it, so a
// killed task resumes at its last whole rung with the same bytes. Writes base.json last.
// `report(events, c_g)` after the check and after each rung: a master runs for tens of minutes
// at paper scale, and the campaign's rate and ETA should see it advance.
// The stationarity check of a master (check.json and branch state 0): two adjacent windows must
// agree in K and Z within 3 combined block errors; otherwise the second becomes the first and
// the trajectory is extended (at most 20 times).
void check_stationarity(const SceneNeeds& needs, const ScaleSizes& sizes,
                        const CampaignOptions& options, const Scene& master,
                        const std::function<void(double events, double c_g)>& report) {
    Engine engine(master);
    double time_scale = guessed_time_scale(master);
    engine.advance_to(sizes.equilibration * time_scale);
    constexpr int blocks = 8, max_attempts = 20;
    Window first = measure_window(engine, sizes.check_window * time_scale, blocks), second;
    BaseState base;
    for (base.check_attempts = 1; base.check_attempts <= max_attempts; ++base.check_attempts) {
        second = measure_window(engine, sizes.check_window * time_scale, blocks);
        time_scale = std::sqrt(2.0 * second.kinetic) / master.gravity;
        base.kinetic_drift_z = (second.kinetic - first.kinetic) /
                               std::hypot(first.kinetic_error, second.kinetic_error);
        base.height_drift_z =
            (second.height - first.height) / std::hypot(first.height_error, second.height_error);
        if (std::fabs(base.kinetic_drift_z) < 3.0 && std::fabs(base.height_drift_z) < 3.0) {
            base.stationary = true;
            break;
        }
        first = second;
    }
    write_checkpoint(state_path(options.out, needs.name, 0), master, engine);
    write_json(
        check_path(options.out, needs.name),
        {{"time_scale", time_scale},
         {"kinetic", second.kinetic},
         {"height", second.height},
         {"kinetic_drift_z", base.kinetic_drift_z},
         {"height_drift_z", base.height_drift_z},
         {"check_attempts", std::min(base.check_attempts, max_attempts)},
         {"stationary", base.stationary},
         {"criterion", "two adjacent windows of " + std::to_string(sizes.check_window) +
                           " c/g agree in K and Z within 3 combined errors of 8 block means"}});
    report(static_cast<double>(engine.counts().events),
           sizes.equilibration + 2 * sizes.check_window);
}

// Branch states 1 .. groups - 1 of the master, each after a rung of ladder_spacing c/g recorded
// from the one before (those already there and readable are kept).
void lay_out_branch_states(const SceneNeeds& needs, const ScaleSizes& sizes,
                           const CampaignOptions& options, const Scene& master, double time_scale,
                           const std::function<void(double events, double c_g)>& report) {
    const auto rungs_start = Clock::now();
    double rung_events = 0.0; // of the rungs run here (for the rate)
    for (int group = 1; group < sizes.groups; ++group) {
        if (branch_state_readable(options.out, needs.name, group)) continue;
        Engine engine(master, read_master_state(options.out, master, needs.name, group - 1));
        const auto rung = record_rung(engine, sizes.ladder_spacing * time_scale,
                                      time_scale / sizes.samples_per_time_scale,
                                      master.profile_bin_width, master.width);
        const auto events = static_cast<double>(rung.counts_end.events - rung.counts_start.events);
        rung_events += events;
        write_realization(realization_path(options.out, needs.name, RealizationKind::rung, group),
                          rung);
        write_checkpoint(state_path(options.out, needs.name, group), master, engine);
        report(events, sizes.ladder_spacing);
        // A master is one long trajectory (tens of minutes at paper scale): progress per rung.
        if (!options.quiet) {
            const double seconds =
                std::chrono::duration<double>(Clock::now() - rungs_start).count();
            std::fprintf(stderr,
                         "[reproduce] master of %s: branch state %d / %d laid out (t = %.4g c/g), "
                         "%.3g events/s\n",
                         needs.name.c_str(), group + 1, sizes.groups, engine.time() / time_scale,
                         rung_events / std::max(seconds, 1e-9));
        }
    }
}

void run_base_task(const SceneNeeds& needs, const ScaleSizes& sizes, const CampaignOptions& options,
                   const std::function<void(double events, double c_g)>& report) {
    std::filesystem::create_directories(scene_folder(options.out, needs.name));
    const Scene master = master_scene(needs, sizes, options.seed);
    // Without its first branch state (a folder rebuilt from kept files) the check is run again:
    // it gives the same bytes.
    if (!branch_state_readable(options.out, needs.name, 0))
        check_stationarity(needs, sizes, options, master, report);
    std::ifstream in(check_path(options.out, needs.name));
    nlohmann::json base = nlohmann::json::parse(in);
    const double time_scale = base.at("time_scale");
    lay_out_branch_states(needs, sizes, options, master, time_scale, report);
    double master_time = 0.0, master_events = 0.0;
    {
        const Engine last(master,
                          read_master_state(options.out, master, needs.name, sizes.groups - 1));
        master_time = last.time();
        master_events = static_cast<double>(last.counts().events);
    }
    base["scene"] = needs.name;
    base["restitution"] = needs.restitution;
    base["gravity"] = needs.gravity;
    base["particles"] = sizes.particles;
    base["width"] = sizes.width;
    base["master_time"] = master_time;
    base["events"] = master_events;
    write_json(base_path(options.out, needs.name), base);
}

// Branch states of the scene's master laid out so far, each with its rung (a killed master
// resumes after the last).
int branch_states_laid_out(const std::string& out, const std::string& scene, int groups) {
    int states = 0;
    while (states < groups && branch_state_readable(out, scene, states)) ++states;
    return states;
}

// The master's files are all there: base.json, every branch state and rung (a folder rebuilt
// from golden_data holds base.json alone).
bool master_complete(const std::string& out, const std::string& scene, int groups) {
    return std::filesystem::exists(base_path(out, scene)) &&
           branch_states_laid_out(out, scene, groups) == groups;
}

// What the requested figures other than Fig. 11 need (nothing if Fig. 11 is the only one: an
// empty list would mean every figure to campaign_needs).
std::vector<SceneNeeds> needs_beside_fig11(const CampaignOptions& options) {
    std::vector<int> others;
    for (int figure = 1; figure <= 10; ++figure)
        if (wants_figure(options.figures, figure)) others.push_back(figure);
    return others.empty() ? std::vector<SceneNeeds>{} : campaign_needs(options.scale, others);
}

int realization_tasks(const SceneNeeds& needs) {
    int tasks = 0;
    for (const auto& kind_count : realization_counts(needs)) tasks += kind_count.second;
    return tasks;
}

// One file's worth of work: a realization of `kind`, or (no kind) the scene's master.
struct Task {
    const SceneNeeds* needs;
    std::optional<RealizationKind> kind;
    int index;
};

// Tasks done and the ETA of this rank's share. Tasks differ in cost (a stationary record is
// several times a step response, a dilute scene costs more per c/g), so the ETA is from their
// expected work, not their number.
class Progress {
  public:
    // `on_record(events, tasks)`: this stage's totals so far, after each completion or part.
    Progress(bool quiet, std::string stage,
             std::function<void(double events, std::size_t tasks)> on_record)
        : quiet_(quiet), stage_(std::move(stage)), on_record_(std::move(on_record)) {}
    // `later_work`: what follows this stage (joins the ETA).
    void start(std::size_t tasks, double work, double later_work) {
        total_ = tasks;
        total_work_ = work;
        later_work_ = later_work;
        start_ = Clock::now();
    }
    // A task finished, with the events and expected work it has not reported by `advance`.
    void done(double events, double work) {
        std::lock_guard lock(mutex_);
        ++done_;
        record(events, work);
    }
    // Part of a long task (a master's rung) done.
    void advance(double events, double work) {
        std::lock_guard lock(mutex_);
        record(events, work);
    }
    double events() const { return events_; }
    std::size_t tasks_done() const { return done_; }

  private:
    void record(double events, double work) {
        events_ += events;
        work_ += work;
        on_record_(events_, done_);
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        // The rate over the last completions, not since the stage began: a campaign paused
        // (kill -STOP) shows the right rate again a few tasks after it resumes.
        recent_.push_back({elapsed, work_, events_});
        if (recent_.size() > recent_tasks) recent_.pop_front();
        if (quiet_ || (elapsed - last_ < 2.0 && done_ < total_)) return;
        last_ = elapsed;
        const Mark from = recent_.size() > 1 ? recent_.front() : Mark{0.0, 0.0, 0.0};
        const double span = std::max(elapsed - from.elapsed, 1e-9);
        const double eta =
            span / std::max(work_ - from.work, 1e-300) * (total_work_ - work_ + later_work_);
        std::fprintf(stderr, "[reproduce] %s: %zu / %zu tasks, %.3g events/s, ETA %.0f s\n",
                     stage_.c_str(), done_, total_, (events_ - from.events) / span, eta);
    }
    struct Mark {
        double elapsed, work, events; // at a completion or a reported part, since the stage began
    };
    static constexpr std::size_t recent_tasks = 32;
    bool quiet_;
    std::string stage_;
    std::function<void(double, std::size_t)> on_record_;
    std::size_t total_ = 0, done_ = 0;
    double total_work_ = 0, later_work_ = 0, work_ = 0, events_ = 0, last_ = -1e9;
    std::deque<Mark> recent_;
    Clock::time_point start_ = Clock::now();
    std::mutex mutex_;
};

// Runs `run(task, progress)` for this rank's share of `tasks` on `threads` OpenMP threads; it
// returns the events and work it has not reported. `work(task)` is a task's expected cost (for
// the ETA, with `later_work` of this rank's stages to come).
template <class T, class Run, class Work>
void run_share(const std::vector<T>& tasks, const CampaignOptions& options, Progress& progress,
               Run run, Work work, double later_work) {
    std::vector<const T*> mine;
    double total_work = 0.0;
    for (std::size_t k = 0; k < tasks.size(); ++k)
        if (static_cast<int>(k % static_cast<std::size_t>(options.ranks)) == options.rank) {
            mine.push_back(&tasks[k]);
            total_work += work(tasks[k]);
        }
    progress.start(mine.size(), total_work, later_work);
    std::exception_ptr failure;
    std::mutex failure_mutex;
#pragma omp parallel for schedule(dynamic, 1) num_threads(options.threads)
    for (std::size_t k = 0; k < mine.size(); ++k) {
        try {
            const auto [events, work_left] = run(*mine[k], progress);
            progress.done(events, work_left);
        } catch (...) {
            std::lock_guard lock(failure_mutex);
            if (!failure) failure = std::current_exception();
        }
    }
    if (failure) std::rethrow_exception(failure);
}

} // namespace

std::string scene_folder(const std::string& out, const std::string& scene) {
    return out + "/scenes/" + scene;
}

std::string realization_path(const std::string& out, const std::string& scene, RealizationKind kind,
                             int index) {
    return scene_folder(out, scene) + "/" + to_string(kind) + "_" + std::to_string(index) + ".bin";
}

BaseState read_base_state(const std::string& out, const std::string& scene) {
    std::ifstream in(base_path(out, scene));
    if (!in)
        throw NotComputedYet(base_path(out, scene) +
                             ": missing (the campaign has not reached this scene)");
    const nlohmann::json j = nlohmann::json::parse(in);
    BaseState b;
    b.time_scale = j.at("time_scale");
    b.kinetic = j.at("kinetic");
    b.height = j.at("height");
    b.kinetic_drift_z = j.at("kinetic_drift_z");
    b.height_drift_z = j.at("height_drift_z");
    b.check_attempts = j.at("check_attempts");
    b.stationary = j.at("stationary");
    b.master_time = j.at("master_time");
    b.events = j.at("events");
    return b;
}

std::string fig11_result_path(const std::string& out, const std::string& scene) {
    return scene_folder(out, scene) + "/fig11.json";
}

nlohmann::json fig11_counts_json(CampaignScale scale, const std::string& scene) {
    nlohmann::json counts = nlohmann::json::object();
    for (const SceneNeeds& n : campaign_needs(scale, {11}))
        if (n.name == scene)
            for (const auto& [kind, count] : realization_counts(n))
                if (count > 0) counts[to_string(kind)] = count;
    return counts;
}

std::optional<nlohmann::json> read_fig11_result(const CampaignOptions& options,
                                                const std::string& scene) {
    const std::string path = fig11_result_path(options.out, scene);
    std::ifstream in(path);
    if (!in) return std::nullopt;
    const auto result = nlohmann::json::parse(in, nullptr, false);
    // A number, or null (how a NaN is written).
    auto number = [](const nlohmann::json& j) { return j.is_number() || j.is_null(); };
    bool valid = result.is_object();
    try {
        valid = valid && result.at("scene").is_string() && result.at("scale").is_string() &&
                result.at("seed").is_number_unsigned() && result.at("version").is_string() &&
                result.at("format").is_number_integer() && result.at("realizations").is_object() &&
                number(result.at("events")) && result.at("panel").is_object() &&
                number(result.at("t_eff_over_t").at("ratio")) &&
                number(result.at("t_eff_over_t").at("error")) && result.at("claims").is_array();
        for (const auto& c : valid ? result.at("claims") : nlohmann::json::array())
            valid = valid && c.at("figure").is_number_integer() && c.at("claim").is_string() &&
                    c.at("paper").is_string() && number(c.at("ours")) && number(c.at("error")) &&
                    c.at("agree").is_boolean() && c.at("criterion").is_string();
    } catch (const nlohmann::json::exception&) {
        valid = false;
    }
    if (!valid)
        throw ConfigError(path + ": not a Fig. 11 result (needs scene, scale, seed, version, "
                                 "format, realizations, events, panel, t_eff_over_t, claims)");
    if (result.at("scene") != scene)
        throw ConfigError(path + ": the result of scene " + result.at("scene").get<std::string>() +
                          ", in the folder of " + scene);
    if (result.at("scale") != to_string(options.scale) || result.at("seed") != options.seed)
        throw ConfigError(path + ": reduced at scale " + result.at("scale").get<std::string>() +
                          ", seed " + std::to_string(result.at("seed").get<std::uint64_t>()) +
                          "; this campaign is " + to_string(options.scale) + ", seed " +
                          std::to_string(options.seed));
    // Another reduction or other ensemble sizes: reduced again from the files.
    if (result.at("format") != fig11_result_format ||
        result.at("realizations") != fig11_counts_json(options.scale, scene))
        return std::nullopt;
    return result;
}

std::vector<std::pair<RealizationKind, int>> realization_counts(const SceneNeeds& needs) {
    using enum RealizationKind;
    return {{stationary, needs.stationary},
            {plus, needs.steps},
            {minus, needs.steps},
            {small_plus, needs.small_steps},
            {small_minus, needs.small_steps},
            {large_plus, needs.large_steps},
            {large_minus, needs.large_steps}};
}

double step_of(const ScaleSizes& sizes, StepSize size) {
    return size == StepSize::small   ? sizes.small_step
           : size == StepSize::large ? sizes.large_step
                                     : sizes.relative_step;
}

double record_samples(const ScaleSizes& sizes, RealizationKind kind) {
    return kind == RealizationKind::stationary
               ? static_cast<double>(sizes.segment_samples * sizes.segments) - 1.0
               : (sizes.integration + sizes.tail) * sizes.samples_per_time_scale;
}

Scene realization_scene(const SceneNeeds& needs, const ScaleSizes& sizes, std::uint64_t seed,
                        RealizationKind kind, double time_scale) {
    Scene scene = campaign_scene(needs, sizes, seed);
    scene.sample_interval = time_scale / sizes.samples_per_time_scale;
    const std::optional<StepSize> size = step_size(kind);
    if (!size) return scene;
    if (size == StepSize::small) scene.seed += small_step_seed_offset;
    if (size == StepSize::large) scene.seed += large_step_seed_offset;
    return verify::stepped_scene(scene, step_of(sizes, *size), is_plus(kind) ? 1.0 : -1.0);
}

namespace {

// Events per c/g of the scene's column before its master has measured them (the planning
// guess).
double guessed_events_per_c_g(const ScaleSizes& sizes, const SceneNeeds& n) {
    return sizes.particles *
           guessed_events_per_time_scale(n.restitution, n.gravity, sizes.particles / sizes.width);
}

// Expected events of what is left of a master trajectory with `states` branch states laid out
// (for the order and the ETA): the r -> 1 columns cost several times more per c/g.
double expected_master_events(const ScaleSizes& sizes, const SceneNeeds& n, int states) {
    const double time_scales = (states == 0 ? sizes.equilibration + 2 * sizes.check_window : 0.0) +
                               (sizes.groups - std::max(states, 1)) * sizes.ladder_spacing;
    return time_scales * guessed_events_per_c_g(sizes, n);
}
double expected_master_events(const std::string& out, const ScaleSizes& sizes,
                              const SceneNeeds& n) {
    return expected_master_events(sizes, n, branch_states_laid_out(out, n.name, sizes.groups));
}

// Events per c/g of the scene's master trajectory (a realization's cost per c/g).
double measured_events_per_time_scale(const BaseState& base) {
    return base.events / std::max(base.master_time / base.time_scale, 1e-300);
}

// c/g of simulated time in one realization of `kind`: its decorrelation and its record.
double realization_time_scales(const ScaleSizes& sizes, RealizationKind kind) {
    return sizes.decorrelation + record_samples(sizes, kind) / sizes.samples_per_time_scale;
}

// What is still to run of one scene: its master unless complete, and the realizations not yet
// present (a damaged file counts as missing); of a scene whose Fig. 11 result is kept, only what
// the other requested figures need of it.
struct ScenePending {
    const SceneNeeds* runs = nullptr; // what is run of the scene (nullptr: nothing)
    bool kept = false;                // its Fig. 11 result is kept
    bool master = false;              // its master is to run
    std::vector<std::pair<RealizationKind, int>> realizations; // (kind, index) to run
    int skipped = 0; // tasks of the requested figures found done, or not needed (kept)
};

// Whether a realization file holds a whole realization; a damaged file is run again.
bool realization_present(const std::string& path) {
    try {
        return read_realization(path).has_value();
    } catch (const ConfigError&) {
        return false;
    }
}

// The realizations of p.runs still to run go into p.realizations; those present count as skipped.
void add_missing_realizations(const std::string& out, const std::string& scene, ScenePending& p) {
    for (const auto& [kind, count] : realization_counts(*p.runs))
        for (int i = 0; i < count; ++i) {
            if (realization_present(realization_path(out, scene, kind, i)))
                ++p.skipped;
            else
                p.realizations.emplace_back(kind, i);
        }
}

// The result points into `needs` and `beside_fig11`.
std::vector<ScenePending> pending_work(const CampaignOptions& options,
                                       const std::vector<SceneNeeds>& needs,
                                       const std::vector<SceneNeeds>& beside_fig11) {
    const int groups = sizes_for(options.scale).groups;
    std::vector<ScenePending> pending;
    for (const SceneNeeds& all : needs) {
        ScenePending p;
        p.runs = &all;
        if (std::filesystem::exists(base_path(options.out, all.name)) &&
            read_fig11_result(options, all.name)) {
            p.kept = true;
            auto other = std::find_if(beside_fig11.begin(), beside_fig11.end(),
                                      [&](const SceneNeeds& o) { return o.name == all.name; });
            p.runs = other == beside_fig11.end() ? nullptr : &*other;
            p.skipped += realization_tasks(all) - (p.runs ? realization_tasks(*p.runs) : 0);
        }
        if (p.runs) {
            p.master = !master_complete(options.out, all.name, groups);
            add_missing_realizations(options.out, all.name, p);
        }
        if (!p.master) ++p.skipped;
        pending.push_back(std::move(p));
    }
    return pending;
}

// Events per c/g of a realization of the scene: as its master measured them, or the planning
// guess before the master ran.
double events_per_time_scale_of(const std::string& out, const ScaleSizes& sizes,
                                const SceneNeeds& needs) {
    if (std::filesystem::exists(base_path(out, needs.name)))
        return measured_events_per_time_scale(read_base_state(out, needs.name));
    return guessed_events_per_c_g(sizes, needs);
}

// The expected events of what is left of one scene (its master and missing realizations).
double events_left_in(const std::string& out, const ScaleSizes& sizes, const ScenePending& p) {
    if (!p.runs) return 0.0;
    double events = p.master ? expected_master_events(out, sizes, *p.runs) : 0.0;
    const double per_time_scale = events_per_time_scale_of(out, sizes, *p.runs);
    for (const auto& kind_index : p.realizations)
        events += realization_time_scales(sizes, kind_index.first) * per_time_scale;
    return events;
}

// Whether the branch states are further apart than the column's memory: the autocorrelation of
// K and Z at the ladder spacing along the master (its rungs, concatenated: one evenly sampled
// stationary record), with Bartlett's error. Empty until every rung is there and readable (a
// damaged rung is the master's to rerun, as the scene's line says; not a reason to stop).
std::string branch_spacing_line(const std::string& out, const std::string& scene,
                                const ScaleSizes& sizes) {
    std::vector<double> kinetic, height;
    try {
        for (int group = 1; group < sizes.groups; ++group) {
            const auto rung =
                read_realization(realization_path(out, scene, RealizationKind::rung, group));
            if (!rung) return "";
            for (const SystemSample& s : rung->samples) {
                kinetic.push_back(s.K);
                height.push_back(s.Z);
            }
        }
    } catch (const ConfigError&) {
        return "";
    }
    const auto lag = static_cast<std::size_t>(sizes.ladder_spacing * sizes.samples_per_time_scale);
    if (lag == 0 || kinetic.size() <= lag) return "";
    std::vector<double> rho_k, rho_z;
    try {
        rho_k = analysis::autocorrelation(kinetic, lag);
        rho_z = analysis::autocorrelation(height, lag);
    } catch (const std::invalid_argument&) { // a constant record: nothing to measure
        return "";
    }
    char line[256];
    std::snprintf(line, sizeof line,
                  "branch states of %s, %g c/g apart: autocorrelation there K %.3f +- %.3f, Z "
                  "%.3f +- %.3f (the master's %d rungs, %g c/g; Bartlett errors)\n",
                  scene.c_str(), sizes.ladder_spacing, rho_k[lag],
                  analysis::bartlett_error(rho_k, lag, kinetic.size()), rho_z[lag],
                  analysis::bartlett_error(rho_z, lag, height.size()), sizes.groups - 1,
                  static_cast<double>(kinetic.size()) / sizes.samples_per_time_scale);
    return line;
}
} // namespace

std::string campaign_status(const CampaignOptions& options, double events_per_second,
                            const std::string& rate_source) {
    const ScaleSizes sizes = sizes_for(options.scale);
    const std::vector<SceneNeeds> needs = campaign_needs(options.scale, options.figures);
    const std::vector<SceneNeeds> beside_fig11 = needs_beside_fig11(options);
    const auto pending = pending_work(options, needs, beside_fig11);
    std::ostringstream text;
    char line[160];
    std::size_t tasks_left = 0;
    double events_left = 0.0;
    for (std::size_t k = 0; k < needs.size(); ++k) {
        const ScenePending& p = pending[k];
        text << needs[k].name << ":";
        if (p.kept) text << " Fig. 11 result kept;";
        if (!p.runs) {
            text << " nothing to run\n";
            continue;
        }
        text << " master ";
        if (p.master) {
            text << "to run (branch states "
                 << branch_states_laid_out(options.out, needs[k].name, sizes.groups) << "/"
                 << sizes.groups << ")";
        } else {
            text << "done";
        }
        for (const auto& [kind, count] : realization_counts(*p.runs)) {
            if (count == 0) continue;
            const auto this_kind = kind; // a lambda may not capture a structured binding (C++17)
            const auto missing = std::count_if(p.realizations.begin(), p.realizations.end(),
                                               [&](const auto& r) { return r.first == this_kind; });
            text << ", " << to_string(kind) << " " << count - missing << "/" << count;
        }
        const double scene_events = events_left_in(options.out, sizes, p);
        tasks_left += p.realizations.size() + (p.master ? 1 : 0);
        events_left += scene_events;
        std::snprintf(line, sizeof line, "; left ~%.2g events\n", scene_events);
        text << line;
    }
    std::snprintf(line, sizeof line, "left: %zu tasks, ~%.3g events: ~%.1f h at %.3g events/s (",
                  tasks_left, events_left, events_left / events_per_second / 3600,
                  events_per_second);
    text << line << rate_source << ")\n";
    if (const LedgerTotals spent = read_ledger(options.out); spent.runs > 0) {
        std::snprintf(line, sizeof line,
                      "spent: %d runs (%d killed or still running), %.2f h of wall time, %.3g "
                      "events (runs/)\n",
                      spent.runs, spent.unfinished, spent.wall_seconds / 3600, spent.events);
        text << line;
        // The planning rate is a guess made before any run; the ledger measured this machine.
        // Per thread (runs of other thread or rank counts, or overlapping ones, count by the
        // threads they used), then on this invocation's threads and ranks; once from wall time,
        // once from CPU time (what the threads do while they run, without the pauses and the
        // waits for a shared core that wall time counts).
        auto rate_line = [&](const char* rate, double events, double seconds, const char* per,
                             const char* note) {
            if (!(events > 0.0 && seconds > 0.0)) return;
            const double measured = events / seconds * options.threads * options.ranks;
            std::snprintf(line, sizeof line,
                          "left at the %s so far: ~%.3g h at %.3g events/s (runs/: events per %s "
                          "second x %d threads x %d ranks%s)\n",
                          rate, events_left / measured / 3600, measured, per, options.threads,
                          options.ranks, note);
            text << line;
        };
        rate_line("rate measured", spent.events, spent.thread_seconds, "thread", "");
        rate_line("CPU rate", spent.cpu_timed_events, spent.cpu_seconds, "CPU",
                  "; pauses not counted");
    }
    for (const SceneNeeds& scene : needs)
        text << branch_spacing_line(options.out, scene.name, sizes);
    return text.str();
}

namespace {

// Runs one rank's tasks: reads each branch state once per scene and group (by whichever thread
// needs it first) and knows each task's expected events, for the ETA.
class TaskRunner {
  public:
    TaskRunner(const CampaignOptions& options, const ScaleSizes& sizes,
               const std::vector<ScenePending>& scenes)
        : options_(options), sizes_(sizes), scenes_(scenes) {}

    // A realization's c/g times its scene's events per c/g, measured on the master trajectory
    // once it is done; a master's, from the branch states it has left to lay out. Read again
    // before each stage.
    void measure() {
        for (const ScenePending& p : scenes_) {
            per_time_scale_[p.runs->name] = events_per_time_scale_of(options_.out, sizes_, *p.runs);
            master_left_[p.runs->name] = expected_master_events(options_.out, sizes_, *p.runs);
        }
    }
    double work(const Task& task) const {
        if (!task.kind) return master_left_.at(task.needs->name);
        return realization_time_scales(sizes_, *task.kind) * per_time_scale_.at(task.needs->name);
    }
    // Runs the task; returns its events and the work it reported beyond its progress calls.
    std::pair<double, double> run(const Task& task, Progress& progress) {
        if (!task.kind) {
            const double per_c_g = guessed_events_per_c_g(sizes_, *task.needs);
            double reported = 0.0;
            run_base_task(*task.needs, sizes_, options_, [&](double events, double c_g) {
                reported += c_g * per_c_g;
                progress.advance(events, c_g * per_c_g);
            });
            return {0.0, work(task) - reported};
        }
        const BaseState base = read_base_state(options_.out, task.needs->name);
        verify::EnsemblePlan plan;
        plan.scene =
            realization_scene(*task.needs, sizes_, options_.seed, *task.kind, base.time_scale);
        plan.decorrelation = sizes_.decorrelation * base.time_scale;
        plan.record = plan.scene.sample_interval * record_samples(sizes_, *task.kind);
        const EngineState& state = branch_state(*task.needs, task.index % sizes_.groups);
        const verify::Realization r = verify::run_realization(plan, state, task.index);
        write_realization(realization_path(options_.out, task.needs->name, *task.kind, task.index),
                          r);
        return {static_cast<double>(r.counts_end.events), work(task)};
    }

  private:
    const EngineState& branch_state(const SceneNeeds& scene_needs, int group) {
        std::lock_guard lock(states_mutex_);
        auto key = std::make_pair(scene_needs.name, group);
        auto it = states_.find(key);
        if (it == states_.end())
            it = states_
                     .emplace(key,
                              read_master_state(options_.out,
                                                master_scene(scene_needs, sizes_, options_.seed),
                                                scene_needs.name, group))
                     .first;
        return it->second;
    }

    const CampaignOptions& options_;
    const ScaleSizes& sizes_;
    const std::vector<ScenePending>& scenes_;
    std::map<std::pair<std::string, int>, EngineState> states_;
    std::mutex states_mutex_;
    std::map<std::string, double> per_time_scale_, master_left_;
};

// The stage's label in the progress line: its masters and whose realizations it runs.
std::string stage_label(const std::vector<Task>& stage, std::size_t k, std::size_t stages) {
    std::string label = "stage " + std::to_string(k + 1) + " of " + std::to_string(stages);
    const auto masters =
        std::count_if(stage.begin(), stage.end(), [](const Task& t) { return !t.kind; });
    if (masters == 1) label += ", master of " + stage.front().needs->name;
    if (masters > 1) label += ", " + std::to_string(masters) + " masters";
    if (stage.back().kind) label += ", realizations of " + stage.back().needs->name;
    return label;
}

} // namespace

CampaignTotals run_campaign(const CampaignOptions& options) {
    const auto start = Clock::now();
    const ScaleSizes sizes = sizes_for(options.scale);
    const std::vector<SceneNeeds> needs = campaign_needs(options.scale, options.figures);
    CampaignTotals totals;

    // Every rank lists the pending tasks before any rank writes: the shares stay consistent.
    const std::vector<SceneNeeds> beside_fig11 = needs_beside_fig11(options);
    std::vector<ScenePending> scenes;
    for (ScenePending& p : pending_work(options, needs, beside_fig11)) {
        totals.tasks_skipped += p.skipped;
        if (p.runs && (p.master || !p.realizations.empty())) scenes.push_back(std::move(p));
    }
    std::vector<SceneWork> work_left;
    work_left.reserve(scenes.size());
    for (const ScenePending& p : scenes)
        work_left.push_back(
            {p.master, p.realizations.size(), events_left_in(options.out, sizes, p)});
    std::vector<std::vector<Task>> stages;
    for (const auto& planned :
         plan_stages(work_left, static_cast<std::size_t>(options.threads) *
                                    static_cast<std::size_t>(options.ranks))) {
        std::vector<Task> stage;
        for (const StageTask& t : planned) {
            const ScenePending& p = scenes[t.scene];
            if (!t.realization)
                stage.push_back({p.runs, std::nullopt, 0});
            else
                stage.push_back({p.runs, p.realizations[*t.realization].first,
                                 p.realizations[*t.realization].second});
        }
        stages.push_back(std::move(stage));
    }

    TaskRunner runner(options, sizes, scenes);
    options.barrier();
    RunLedger ledger(options);
    double events_before = 0.0; // this rank's, in the stages before this one
    int tasks_before = 0;
    for (std::size_t k = 0; k < stages.size(); ++k) {
        runner.measure();
        // This rank's work in the stages after this one, for the ETA of the whole campaign.
        double later_work = 0.0;
        for (std::size_t j = k + 1; j < stages.size(); ++j)
            for (std::size_t t = 0; t < stages[j].size(); ++t)
                if (static_cast<int>(t % static_cast<std::size_t>(options.ranks)) == options.rank)
                    later_work += runner.work(stages[j][t]);
        Progress progress(options.quiet, stage_label(stages[k], k, stages.size()),
                          [&](double events, std::size_t tasks) {
                              ledger.update(events_before + events,
                                            tasks_before + static_cast<int>(tasks));
                          });
        run_share(
            stages[k], options, progress,
            [&](const Task& task, Progress& p) { return runner.run(task, p); },
            [&](const Task& task) { return runner.work(task); }, later_work);
        options.barrier();
        totals.tasks_run += static_cast<int>(stages[k].size());
        events_before += progress.events();
        tasks_before += static_cast<int>(progress.tasks_done());
    }
    ledger.update(events_before, tasks_before, true);
    totals.events = options.sum_over_ranks(events_before); // tasks_run counts every rank's
    totals.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return totals;
}

} // namespace gfdr::reproduce
