// bench_events: events per second of the reference engine on
//  - the paper's systems (N = 5000, L = 100) started from their stationary states
//    (benchmarks/stationary/*.tsv, written by make_stationary);
//  - closed elastic boxes (g = 0, N = 5000) at area fractions 0.05, 0.2, 0.5, 0.7;
//  - square closed boxes at area fraction 0.5 and 0.2 with N = 1e3 .. 1e6 (cost per event
//    against N: cache effects);
//  - the cell-size variants (numerics.cell_size = automatic, 1, 1.5, 2, 3) and the heap queue.
// Each benchmark builds its engine, warms up (excluded from timing), then each iteration
// advances the simulated clock by a fixed interval.
//   bench_events --benchmark_format=json --benchmark_repetitions=5
#include "benchmark_main.hpp"
#include "reference_engine/engine.hpp"
#include "reference_engine/scene.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef GFDR_SCENE_DIR
#error "GFDR_SCENE_DIR must name reference_engine/scenes"
#endif
#ifndef GFDR_STATIONARY_DIR
#error "GFDR_STATIONARY_DIR must name benchmarks/stationary"
#endif

namespace {

struct Case {
    std::string name;
    std::string scene_toml; // file in GFDR_SCENE_DIR, or TOML text when `generated`
    bool generated = false;
    std::string stationary; // file in GFDR_STATIONARY_DIR: start from these disks
    double warmup = 0.0;    // simulated time before timing starts
    double interval = 1.0;  // simulated time per iteration
    double cell_size = 1.0; // 0: automatic
    gfdr::QueueKind queue = gfdr::QueueKind::calendar;
    std::vector<gfdr::SceneOverride> overrides = {}; // applied to scene_toml
    double shell = 0.0; // > 0: the neighbour-list engine with this shell (cell_size unused)
};

// x z vx vz per line after '#' comment lines (make_stationary's format).
gfdr::Engine engine_from_stationary(const gfdr::Scene& scene, const std::string& path,
                                    gfdr::EngineOptions options) {
    std::ifstream file(path);
    if (!file) throw std::runtime_error("cannot read " + path);
    std::vector<double> x, z, vx, vz;
    std::string line;
    while (std::getline(file, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        double a, b, c, d;
        if (!(fields >> a >> b >> c >> d)) throw std::runtime_error("bad line in " + path);
        x.push_back(a);
        z.push_back(b);
        vx.push_back(c);
        vz.push_back(d);
    }
    return gfdr::Engine::from_positions(scene, x, z, vx, vz, options);
}

void run_case(benchmark::State& state, const Case& c) {
    gfdr::Scene scene =
        c.generated
            ? gfdr::parse_scene(c.scene_toml, "<" + c.name + ">")
            : gfdr::load_scene(std::string(GFDR_SCENE_DIR) + "/" + c.scene_toml, c.overrides);
    scene.cell_size = c.cell_size;
    const gfdr::EngineOptions options{
        false, c.queue, c.shell > 0.0 ? gfdr::Neighbours::lists : gfdr::Neighbours::cells, c.shell};
    gfdr::Engine engine =
        c.stationary.empty()
            ? gfdr::Engine(scene, options)
            : engine_from_stationary(scene, std::string(GFDR_STATIONARY_DIR) + "/" + c.stationary,
                                     options);
    engine.advance_to(c.warmup);
    const gfdr::EventCounts before = engine.counts();
    const gfdr::SearchCounts search_before = engine.search_counts();
    for ([[maybe_unused]] auto _ : state) engine.advance_to(engine.time() + c.interval);
    const gfdr::EventCounts& after = engine.counts();
    const gfdr::SearchCounts& search_after = engine.search_counts();
    const auto events = static_cast<double>(after.events - before.events);
    const auto collisions = static_cast<double>(after.pair_collisions - before.pair_collisions);
    using benchmark::Counter;
    state.counters["events_per_second"] = Counter(events, Counter::kIsRate);
    state.counters["collisions_per_second"] = Counter(collisions, Counter::kIsRate);
    state.counters["ns_per_event"] = Counter(events * 1e-9, Counter::kIsRate | Counter::kInvert);
    state.counters["events_per_collision"] = Counter(events / collisions);
    state.counters["cell_crossings_per_collision"] =
        Counter(static_cast<double>(after.cell_crossings - before.cell_crossings) / collisions);
    state.counters["partner_checks_per_event"] = Counter(
        static_cast<double>(search_after.partner_checks - search_before.partner_checks) / events);
    state.counters["shell_exits_per_collision"] = Counter(
        static_cast<double>(search_after.shell_exits - search_before.shell_exits) / collisions);
    state.counters["bytes_per_disk"] =
        Counter(static_cast<double>(engine.memory_bytes()) / scene.particles);
}

// A closed elastic box of n disks at area fraction phi, `width` wide (0: square).
std::string closed_box(long n, double phi, double width = 0.0) {
    const double area = static_cast<double>(n) * M_PI / 4.0 / phi;
    if (width == 0.0) width = std::sqrt(area);
    std::ostringstream toml;
    toml.precision(17);
    toml << "[system]\nparticles = " << n << "\nwidth = " << width
         << "\ngravity = 0.0\nbottom_wall = \"elastic\"\ntop_wall_height = " << area / width
         << "\n[run]\nduration = 1.0\nseed = 1\n";
    return toml.str();
}

std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::vector<Case> all_cases() {
    std::vector<Case> cases;
    // cell 0: numerics.cell_size = 0, the automatic choice (scene.hpp, cell_size_for).
    for (const double cell : {0.0, 1.0, 1.5, 2.0, 3.0}) {
        const std::string suffix = cell == 0.0 ? "/cell:auto" : "/cell:" + number(cell);
        // A paper column from its stationary state (stationary/NAME.tsv), scene file `toml`
        // with `overrides`. 20 time units after the start: any transient of the restart
        // (fresh wall streams, events predicted afresh) is gone.
        auto column = [&](const std::string& name, const std::string& toml, double interval,
                          std::vector<gfdr::SceneOverride> overrides = {}) {
            cases.push_back({name + suffix, toml, false, name + ".tsv", 20.0, interval, cell,
                             gfdr::QueueKind::calendar, std::move(overrides)});
        };
        column("paper_r1_g1e-2", "paper_r1_g1e-2.toml", 2.0);
        column("paper_r0.99_g1e-3", "paper_r0.99_g1e-3.toml", 0.5);
        // The dilute columns of Fig. 11 (r = 0.996, 0.998, 0.999: K ~ 0.13, 0.23, 0.38): with
        // cells of 1 sigma, 3.7, 8 and 14 cell crossings per collision.
        column("paper_r0.996_g1e-3", "paper_r0.996_g1e-3.toml", 4.0);
        column("paper_r0.998_g1e-3", "paper_r0.998_g1e-3.toml", 20.0);
        column("paper_r0.999_g1e-3", "paper_r0.999_g1e-3.toml", 20.0);
        // Fig. 4's most dilute column, r = 0.992 at g = 5e-4: clustered like r = 0.99, but
        // twice as tall (estimate 0.093, where the estimate alone would give 1.5); r = 0.996
        // there (Lambda 3.96, estimate 0.054): between the measured ends of the Lambda <= 3 cut.
        column("paper_r0.992_g5e-4", "paper_r0.992_g1e-3.toml", 2.0, {{"system.gravity", "5e-4"}});
        column("paper_r0.996_g5e-4", "paper_r0.996_g1e-3.toml", 8.0, {{"system.gravity", "5e-4"}});
        for (const auto& [phi, interval] : std::vector<std::pair<const char*, double>>{
                 {"0.05", 2.0}, {"0.2", 1.0}, {"0.5", 0.2}, {"0.7", 0.05}})
            cases.push_back({std::string("box_phi") + phi + suffix,
                             std::string("box_phi") + phi + ".toml", false, "", 20.0, interval,
                             cell});
        // Between the dilute and the dense shipped boxes: where the faster cell size changes
        // (the rule of cell_size_for in scene.cpp).
        for (const auto& [phi, interval] :
             std::vector<std::pair<double, double>>{{0.1, 1.5}, {0.15, 1.0}})
            cases.push_back({"box_phi" + number(phi) + suffix, closed_box(5000, phi, 100.0), true,
                             "", 20.0, interval, cell});
    }
    // The neighbour-list engine against cells: the same columns and boxes at several shells.
    for (const double shell : {0.2, 0.4, 0.8, 1.6}) {
        auto lists = [&](const std::string& name, const std::string& toml, bool generated,
                         const std::string& stationary, double interval) {
            Case c{name + "/lists:" + number(shell), toml, generated, stationary, 20.0, interval};
            c.shell = shell;
            cases.push_back(c);
        };
        lists("paper_r1_g1e-2", "paper_r1_g1e-2.toml", false, "paper_r1_g1e-2.tsv", 2.0);
        lists("paper_r0.99_g1e-3", "paper_r0.99_g1e-3.toml", false, "paper_r0.99_g1e-3.tsv", 0.5);
        lists("paper_r0.998_g1e-3", "paper_r0.998_g1e-3.toml", false, "paper_r0.998_g1e-3.tsv",
              20.0);
        for (const auto& [phi, interval] : std::vector<std::pair<const char*, double>>{
                 {"0.05", 2.0}, {"0.2", 1.0}, {"0.5", 0.2}, {"0.7", 0.05}})
            lists(std::string("box_phi") + phi, std::string("box_phi") + phi + ".toml", false, "",
                  interval);
        for (const auto& [phi, interval] :
             std::vector<std::pair<double, double>>{{0.1, 1.5}, {0.15, 1.0}, {0.34, 0.3}})
            lists("box_phi" + number(phi), closed_box(5000, phi, 100.0), true, "", interval);
    }
    // The closed box at the mean density of the paper's r = 0.99 column in its stationary
    // state: the area fraction of the 1-sigma layer each disk is in, averaged over the disks,
    // 0.340 (benchmarks/README.md). Target: the column at most 1.5x slower per collision than it.
    cases.push_back({"box_phi0.34/cell:1", closed_box(5000, 0.34, 100.0), true, "", 20.0, 0.3});
    cases.push_back({"box_phi0.5/cell:1/queue:heap", "box_phi0.5.toml", false, "", 20.0, 0.2, 1.0,
                     gfdr::QueueKind::heap});
    cases.push_back({"paper_r0.99_g1e-3/cell:1/queue:heap", "paper_r0.99_g1e-3.toml", false,
                     "paper_r0.99_g1e-3.tsv", 20.0, 0.5, 1.0, gfdr::QueueKind::heap});
    // N scan: ~3e5 events per iteration whatever N (about 6 N events per time unit at 0.5,
    // 4 N at 0.2); a short warm-up (2 time units, ~20 collisions per disk at 0.5) because a
    // million disks cost ~1 s per time unit.
    for (const double phi : {0.5, 0.2})
        for (const long n : {1000L, 10000L, 100000L, 1000000L})
            cases.push_back({"box_square_phi" + number(phi) + "/N:" + std::to_string(n),
                             closed_box(n, phi), true, "", phi > 0.3 ? 2.0 : 4.0,
                             (phi > 0.3 ? 5.0e4 : 7.5e4) / static_cast<double>(n), 1.0});
    return cases;
}

const bool registered = [] {
    for (const Case& c : all_cases())
        benchmark::RegisterBenchmark(c.name.c_str(), [c](benchmark::State& s) { run_case(s, c); })
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.5);
    return true;
}();

} // namespace

int main(int argc, char** argv) {
    return gfdr::run_benchmarks(argc, argv);
}
