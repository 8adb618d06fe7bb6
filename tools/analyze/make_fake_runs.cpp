// make_fake_runs --out DIR: writes fake `simulate` run directories made of exact Langevin data
// (run_io/fake_run_writer.hpp) — stationary_NNN, step_NNN (+dg) and step_minus_NNN (-dg) — to
// try `analyze` and to test it end to end. Exit codes: 0 ok, 2 usage error, 3 internal error.
#include "program/program.hpp"
#include "run_io/fake_run_writer.hpp"

#include <cstdio>

int main(int argc, char** argv) {
    gfdr::analysis::FakeSceneSpec spec;
    std::string out;
    std::size_t stationary = 16, step = 64, minus_step = 64, step_samples = 1200;
    std::uint64_t seed = 1;
    CLI::App app{"make_fake_runs: exact synthetic Langevin data in the simulate output format"};
    app.add_option("--out", out, "directory to create the runs in")->required();
    app.add_option("--stationary", stationary, "number of stationary runs (default 16)");
    app.add_option("--step", step, "number of gravity-step runs g -> g + dg (default 64)");
    app.add_option("--minus-step", minus_step,
                   "number of gravity-step runs g -> g - dg (default 64)");
    app.add_option("--seed", seed, "base seed (default 1)");
    app.add_option("--samples", spec.samples, "samples per stationary run (default 16384)");
    app.add_option("--step-samples", step_samples,
                   "samples per step run, incl. pre-step (default 1200)");
    app.add_option("--pre-step-samples", spec.pre_step_samples,
                   "samples before the step (default 200)");
    app.add_option("--sample-interval", spec.sample_interval,
                   "sampling interval in tau (default 5)");
    app.add_option("--particles", spec.particles, "N (default 5000)");
    app.add_option("--width", spec.width, "L (default 100)");
    app.add_option("--gravity", spec.gravity, "g (default 0.01)");
    app.add_option("--delta-g", spec.step_delta, "gravity step dg > 0 (default 0.001)");
    app.add_option("--mu-hat", spec.mu_hat, "mu_hat (default 0.5)");
    app.add_option("--omega-hat", spec.omega_hat, "Omega_hat (default 1.7)");
    app.add_option("--effective-temperature", spec.effective_temperature,
                   "T_eff = M<V^2> (default 1.5)");
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "make_fake_runs")) return *code;
    return gfdr::program::run("make_fake_runs", [&] {
        const std::filesystem::path root(out);
        char name[32];
        for (std::size_t r = 0; r < stationary; ++r) {
            std::snprintf(name, sizeof name, "stationary_%03zu", r);
            gfdr::analysis::write_fake_run(root / name, spec, seed, static_cast<long long>(r),
                                           false);
        }
        gfdr::analysis::FakeSceneSpec step_spec = spec;
        step_spec.samples = step_samples;
        for (std::size_t r = 0; r < step; ++r) {
            std::snprintf(name, sizeof name, "step_%03zu", r);
            gfdr::analysis::write_fake_run(root / name, step_spec, seed + 1,
                                           static_cast<long long>(r), true);
        }
        step_spec.step_delta = -spec.step_delta;
        for (std::size_t r = 0; r < minus_step; ++r) {
            std::snprintf(name, sizeof name, "step_minus_%03zu", r);
            gfdr::analysis::write_fake_run(root / name, step_spec, seed + 2,
                                           static_cast<long long>(r), true);
        }
        return 0;
    });
}
