// simulate SCENE.toml [--set table.key=value]... --out DIR [--quiet]
// simulate --restart CHECKPOINT [--set run.FIELD=V]... --out DIR: continue bit-identically
// (run.duration, run.equilibration, run.sample_interval, run.profile_bin_width may change).
// simulate ... --checkpoint-every S: an in-progress checkpoint in DIR every S wall seconds;
// simulate --resume DIR: continue a run killed after one (the outputs equal an uninterrupted run).
// Exit codes: 0 ok, 2 bad usage or input, 3 internal or simulation error.
#include "program/program.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/simulation.hpp"

#include <csignal>
#include <cstdio>

namespace {

// SIGINT/SIGTERM: finish the current sample, write the outputs and a final checkpoint, exit
// with 128 + the signal number (the shell convention), naming how to continue.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void request_stop(int signal_number) {
    stop_signal = signal_number;
}

// The command line.
struct Request {
    std::string scene_path, restart_path, resume_dir, out_dir;
    double checkpoint_every = 0.0;
    std::vector<std::string> assignments;
    bool quiet = false;
};

// A stopped run names the restart that finishes it; exit 128 + the signal.
int finish(const gfdr::RunResult& run, const gfdr::Scene& scene, const std::string& out_dir) {
    if (!run.stopped) return 0;
    std::string sets;
    for (const gfdr::SceneOverride& change : gfdr::overrides_to_finish(run, scene))
        sets += " --set " + change.key + "=" + change.value;
    std::fprintf(stderr,
                 "simulate: stopped by signal %d at t = %.17g; continue with: simulate "
                 "--restart %s/checkpoint.bin%s --out DIR\n",
                 static_cast<int>(stop_signal), run.end_time, out_dir.c_str(), sets.c_str());
    return 128 + static_cast<int>(stop_signal);
}

// Signals stop the run; in-progress checkpoints every checkpoint_every wall seconds.
gfdr::RunControl run_control(const Request& request) {
    gfdr::RunControl control;
    control.stop = &stop_signal;
    control.checkpoint_every = request.checkpoint_every;
    control.save = [out_dir = request.out_dir](const gfdr::Checkpoint& checkpoint) {
        // Written aside and renamed: a kill never leaves half a checkpoint.
        const std::string bytes = gfdr::serialize_checkpoint(checkpoint);
        const gfdr::OutputFile file{"checkpoint.bin", bytes};
        gfdr::write_files_atomically(out_dir, {&file, 1});
    };
    return control;
}

// --resume DIR: the run exactly as it was, from its in-progress checkpoint.
int resume(const Request& request) {
    if (!request.assignments.empty())
        throw gfdr::ConfigError("--resume continues a run exactly as it was: --set is not allowed");
    const std::string path = request.resume_dir + "/checkpoint.bin";
    gfdr::Checkpoint checkpoint = gfdr::read_checkpoint(path);
    if (!checkpoint.in_progress)
        throw gfdr::ConfigError(path + ": the run is complete (use --restart to extend it)");
    const gfdr::Scene scene = gfdr::parse_scene(checkpoint.scene_toml, path + " (embedded scene)");
    gfdr::Engine engine(scene, checkpoint.state);
    gfdr::RunControl control = run_control(request);
    control.resume = &checkpoint;
    const gfdr::RunResult run =
        gfdr::run_simulation(engine, checkpoint.next_sample, request.quiet, control);
    gfdr::write_run_directory(request.out_dir, scene, run);
    return finish(run, scene, request.out_dir);
}

// A scene file, or --restart CHECKPOINT, with the --set overrides.
int start_or_restart(const Request& request) {
    std::vector<gfdr::SceneOverride> overrides;
    for (const auto& a : request.assignments) overrides.push_back(gfdr::parse_override(a));
    if (!request.restart_path.empty()) {
        gfdr::Continuation next = gfdr::continue_from(gfdr::read_checkpoint(request.restart_path),
                                                      request.restart_path, overrides);
        const gfdr::RunResult run = gfdr::run_simulation(next.engine, next.first_sample,
                                                         request.quiet, run_control(request));
        gfdr::write_run_directory(request.out_dir, next.scene, run);
        return finish(run, next.scene, request.out_dir);
    }
    const gfdr::Scene scene = gfdr::load_scene(request.scene_path, overrides);
    gfdr::Engine engine = gfdr::make_engine(scene);
    const gfdr::RunResult run =
        gfdr::run_simulation(engine, 0, request.quiet, run_control(request));
    gfdr::write_run_directory(request.out_dir, scene, run);
    return finish(run, scene, request.out_dir);
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Event-driven MD of inelastic hard disks on a thermal wall under gravity"};
    Request request;
    app.add_option("scene", request.scene_path, "scene file (TOML)");
    app.add_option("--restart", request.restart_path, "continue from this checkpoint.bin");
    app.add_option("--set", request.assignments, "override a scene field: table.key=value");
    app.add_option("--resume", request.resume_dir,
                   "continue the run in this folder from its in-progress checkpoint");
    app.add_option("--checkpoint-every", request.checkpoint_every,
                   "in-progress checkpoint every S wall seconds")
        ->check(CLI::PositiveNumber);
    app.add_option("--out", request.out_dir, "output folder (default: the --resume folder)");
    app.add_flag("--quiet", request.quiet, "no progress on stderr");
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "simulate")) return *code;
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    return gfdr::program::run("simulate", [&] {
        if (!request.resume_dir.empty() && request.out_dir.empty())
            request.out_dir = request.resume_dir;
        if (request.out_dir.empty()) throw gfdr::ConfigError("--out is required");
        if (int(!request.scene_path.empty()) + int(!request.restart_path.empty()) +
                int(!request.resume_dir.empty()) !=
            1)
            throw gfdr::ConfigError(
                "give one of: a scene file, --restart CHECKPOINT, --resume DIR");
        return request.resume_dir.empty() ? start_or_restart(request) : resume(request);
    });
}
