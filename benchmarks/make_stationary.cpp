// make_stationary: runs a scene from its random start until it is stationary, then writes the
// disks (x z vx vz at one time) as text, for bench_events to start from.
//   make_stationary SCENE.toml OUT.tsv WINDOW [MAX_TIME]
// Stationarity criterion, checked every WINDOW/2 time units on the last WINDOW: the means of
// K (kinetic energy per disk) and Z (centre-of-mass height) over the two halves of the window
// differ by less than twice their combined block error (8 blocks per half), for both, at two
// consecutive checks. Text, not a checkpoint: positions and velocities are all that a
// benchmark needs, and the file stays readable whatever the checkpoint format becomes.
#include "program/program.hpp"
#include "reference_engine/engine.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

namespace {

struct HalfMean {
    double mean, error;
};

// Mean and standard error from `blocks` block means (the block length must exceed the
// correlation time for the error to be honest; with 8 blocks per half of a window that is
// many relaxation times long, it does).
HalfMean block_mean(const std::vector<double>& v, std::size_t begin, std::size_t end, int blocks) {
    const std::size_t length = (end - begin) / static_cast<std::size_t>(blocks);
    std::vector<double> means;
    for (int b = 0; b < blocks; ++b) {
        const auto first = v.begin() + static_cast<std::ptrdiff_t>(begin + b * length);
        means.push_back(std::accumulate(first, first + static_cast<std::ptrdiff_t>(length), 0.0) /
                        static_cast<double>(length));
    }
    const double mean = std::accumulate(means.begin(), means.end(), 0.0) / blocks;
    double square = 0.0;
    for (const double m : means) square += (m - mean) * (m - mean);
    return {mean, std::sqrt(square / (blocks - 1) / blocks)};
}

} // namespace

// Runs the scene until stationary; returns 3 if it is not by max_time.
int make_stationary(const std::string& scene_path, const std::string& out, double window,
                    double max_time) {
    const gfdr::Scene scene = gfdr::load_scene(scene_path);
    const double sample_interval = window / 400.0; // 200 samples per half window
    gfdr::Engine engine(scene);
    std::vector<double> k, z;
    int passed = 0;
    const std::size_t half = 200;
    for (std::size_t step = 1;; ++step) {
        engine.advance_to(static_cast<double>(step) * sample_interval);
        const gfdr::SystemSample s = engine.sample();
        k.push_back(s.K);
        z.push_back(s.Z);
        if (k.size() < 2 * half || k.size() % half != 0) continue;
        bool steady = true;
        std::fprintf(stderr, "t = %.0f:", engine.time());
        for (const auto* series : {&k, &z}) {
            const std::size_t end = series->size();
            const HalfMean a = block_mean(*series, end - 2 * half, end - half, 8);
            const HalfMean b = block_mean(*series, end - half, end, 8);
            const double combined = std::hypot(a.error, b.error);
            steady = steady && std::fabs(a.mean - b.mean) < 2.0 * combined;
            std::fprintf(stderr, " %s %.5g -> %.5g (+-%.2g)", series == &k ? "K" : "Z", a.mean,
                         b.mean, combined);
        }
        std::fprintf(stderr, "%s\n", steady ? "  steady" : "");
        passed = steady ? passed + 1 : 0;
        if (passed >= 2) break;
        if (engine.time() >= max_time) {
            std::fprintf(stderr, "not stationary by t = %g\n", max_time);
            return 3;
        }
    }
    std::FILE* file = std::fopen(out.c_str(), "w");
    if (!file) throw gfdr::ConfigError(out + ": cannot write");
    std::fprintf(file, "# stationary state of %s (seed %llu) at t = %.17g, window %g\n",
                 scene_path.c_str(), static_cast<unsigned long long>(scene.seed), engine.time(),
                 window);
    std::fprintf(file, "# x\tz\tvx\tvz\n");
    engine.for_each_disk([&](double x, double zz, double vx, double vz) {
        std::fprintf(file, "%.17g\t%.17g\t%.17g\t%.17g\n", x, zz, vx, vz);
    });
    return std::fclose(file) == 0 ? 0 : 3;
}

int main(int argc, char** argv) {
    CLI::App app{"Run a scene until stationary and write its disks for bench_events"};
    std::string scene_path, out;
    double window = 0.0, max_time = 1e7;
    app.add_option("scene", scene_path, "scene file (TOML)")->required();
    app.add_option("out", out, "output .tsv")->required();
    app.add_option("window", window, "stationarity window [time]")
        ->required()
        ->check(CLI::PositiveNumber);
    app.add_option("max_time", max_time, "give up at this time (default 1e7)")
        ->check(CLI::PositiveNumber);
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "make_stationary")) return *code;
    return gfdr::program::run("make_stationary",
                              [&] { return make_stationary(scene_path, out, window, max_time); });
}
