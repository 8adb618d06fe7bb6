// bench_queues: the event queues (HeapQueue, CalendarQueue; ScanQueue at small N) on
//  - the hold model: pop the top and re-insert it at now + an increment, with increments
//    exponential (mean 1), log-uniform over six decades (1e-3..1e3), or drawn from those
//    recorded in a real run of the paper's column (paper_r0.99_g1e-3: N = 5000, L = 100);
//  - a replay of that run's own queue operations (pops, partner re-predictions,
//    invalidations) at its N = 5000.
// Counter ns_per_operation: CPU time (Google Benchmark's rate counters divide by it, which
// keeps a loaded 2-core machine's preemptions out) per hold (one top(), top_time() and
// update()), or per update in the replay (ns_per_event there: one top() plus its updates).
// With N != 5000 the recorded increments model the same column scaled in N.
//   bench_queues --benchmark_format=json --benchmark_min_time=0.5
#include "benchmark_main.hpp"
#include "reference_engine/calendar_queue.hpp"
#include "reference_engine/engine.hpp"
#include "reference_engine/event_queue.hpp"
#include "reference_engine/recorded_workload.hpp"
#include "reference_engine/scene.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#ifndef GFDR_SCENE_DIR
#error "GFDR_SCENE_DIR must name reference_engine/scenes"
#endif

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

using Recording = gfdr::RecordedWorkload; // reference_engine/recorded_workload.hpp

Recording record(const gfdr::Scene& scene, double warmup, std::size_t steps) {
    gfdr::Engine engine(scene);
    engine.advance_to(warmup);
    return gfdr::record_workload(engine, infinity, steps);
}

// 200 time units from the random start (as bench_events' warm-up), then 10^4 events: about
// 2 time units of the column (increments 1e-6..17, median 0.7), 2-5 s of setup, done once and
// only if a benchmark needs it.
const Recording& paper_column() {
    static const Recording recording = record(
        gfdr::load_scene(std::string(GFDR_SCENE_DIR) + "/paper_r0.99_g1e-3.toml"), 200.0, 10000);
    return recording;
}

enum class Increments { exponential, log_uniform, recorded };

const char* increments_name(Increments kind) {
    switch (kind) {
    case Increments::exponential:
        return "exponential";
    case Increments::log_uniform:
        return "log_uniform_6_decades";
    case Increments::recorded:
        return "recorded_paper_column";
    }
    return "?";
}

// 2^20 increments (8 MB), drawn once with a fixed seed, read cyclically: a draw costs one
// sequential load, not a random-number generation, and every queue sees the same sequence.
constexpr std::size_t table_size = std::size_t{1} << 20;

const std::vector<double>& increment_table(Increments kind) {
    static std::map<Increments, std::vector<double>> tables;
    std::vector<double>& table = tables[kind];
    if (!table.empty()) return table;
    std::mt19937_64 random(20070615);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    table.resize(table_size);
    for (double& v : table) {
        switch (kind) {
        case Increments::exponential:
            v = -std::log1p(-uniform(random));
            break;
        case Increments::log_uniform:
            v = std::pow(10.0, -3.0 + 6.0 * uniform(random));
            break;
        case Increments::recorded: {
            const std::vector<double>& recorded = paper_column().increments;
            v = recorded[random() % recorded.size()];
            break;
        }
        }
    }
    return table;
}

// The stationary state of the hold model, so that timing starts in steady state: a pending
// time is the residual of an increment picked with probability proportional to its length,
// times a uniform fraction (renewal theory: residual density P(tau > s) / E[tau]).
std::vector<double> stationary_times(const std::vector<double>& table, std::uint32_t n) {
    std::vector<double> cumulative(table.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < table.size(); ++k) cumulative[k] = sum += table[k];
    std::mt19937_64 random(1988);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::vector<double> times(n);
    for (double& t : times) {
        const auto picked =
            std::lower_bound(cumulative.begin(), cumulative.end(), uniform(random) * sum) -
            cumulative.begin();
        t = table[static_cast<std::size_t>(
                std::min<std::ptrdiff_t>(picked, static_cast<std::ptrdiff_t>(table.size()) - 1))] *
            uniform(random);
    }
    return times;
}

void report(benchmark::State& state, double operations) {
    using benchmark::Counter;
    state.counters["ns_per_operation"] =
        Counter(operations * 1e-9, Counter::kIsRate | Counter::kInvert);
}

// A queue in the hold model's steady state. Google Benchmark calls a benchmark several times
// in a row (to pick the iteration count), so the warmed queue is kept for the next call.
template <class Queue>
struct HoldModel {
    Increments kind{};
    std::uint32_t n = 0;
    Queue queue;
    std::size_t draws = 0;

    void hold_once(const std::vector<double>& table) {
        const std::uint32_t i = queue.top();
        queue.update(i, queue.top_time() + table[draws++ & (table_size - 1)]);
    }
};

template <class Queue>
void hold(benchmark::State& state, Increments kind) {
    const auto n = static_cast<std::uint32_t>(state.range(0));
    const std::vector<double>& table = increment_table(kind);
    static HoldModel<Queue> model;
    if (model.n != n || model.kind != kind) {
        model.kind = kind;
        model.n = n;
        model.draws = 0;
        const std::vector<double> start = stationary_times(table, n);
        model.queue.reset(n);
        for (std::uint32_t i = 0; i < n; ++i) model.queue.update(i, start[i]);
        // Warm-up: the calendar sizes its buckets at the first pop and checks the width every
        // 1024 pops; caches fill.
        for (std::size_t w = 0; w < std::max<std::size_t>(n, 65536); ++w) model.hold_once(table);
    }
    constexpr int batch = 1024;
    for ([[maybe_unused]] auto _ : state)
        for (int b = 0; b < batch; ++b) model.hold_once(table);
    benchmark::DoNotOptimize(model.queue.top());
    report(state, static_cast<double>(state.iterations()) * batch);
}

template <class Queue>
void replay(benchmark::State& state) {
    const Recording& r = paper_column();
    const auto n = static_cast<std::uint32_t>(r.initial.size());
    Queue queue;
    std::uint64_t sink = 0;
    for ([[maybe_unused]] auto _ : state) {
        // Excluded: loading the queue and the first step, which triggers the calendar's sizing
        // (the engine does this once per run, not once per 10^4 events).
        state.PauseTiming();
        queue.reset(n);
        for (std::uint32_t i = 0; i < n; ++i) queue.update(i, r.initial[i]);
        sink += queue.top();
        for (std::size_t u = 0; u < r.step_begin[1]; ++u)
            queue.update(r.updates[u].disk, r.updates[u].time);
        state.ResumeTiming();
        for (std::size_t s = 1; s < r.step_begin.size(); ++s) {
            sink += queue.top();
            const std::size_t end =
                s + 1 < r.step_begin.size() ? r.step_begin[s + 1] : r.updates.size();
            for (std::size_t u = r.step_begin[s]; u < end; ++u)
                queue.update(r.updates[u].disk, r.updates[u].time);
        }
    }
    benchmark::DoNotOptimize(sink);
    const auto iterations = static_cast<double>(state.iterations());
    report(state, iterations * static_cast<double>(r.updates.size() - r.step_begin[1]));
    using benchmark::Counter;
    state.counters["ns_per_event"] =
        Counter(iterations * static_cast<double>(r.step_begin.size() - 1) * 1e-9,
                Counter::kIsRate | Counter::kInvert);
    state.counters["updates_per_event"] =
        static_cast<double>(r.updates.size()) / static_cast<double>(r.step_begin.size());
}

const bool registered = [] {
    for (const Increments kind :
         {Increments::exponential, Increments::log_uniform, Increments::recorded}) {
        const std::string suffix = std::string("/") + increments_name(kind);
        auto add = [&](const char* queue, auto function, const std::vector<std::int64_t>& sizes) {
            auto* b = benchmark::RegisterBenchmark((std::string("hold/") + queue + suffix).c_str(),
                                                   [=](benchmark::State& s) { function(s, kind); });
            for (const std::int64_t n : sizes) b->Arg(n);
            b->ArgName("N");
        };
        add("HeapQueue", hold<gfdr::HeapQueue>, {1000, 5000, 100000, 1000000});
        add("CalendarQueue", hold<gfdr::CalendarQueue>, {1000, 5000, 100000, 1000000});
        add("ScanQueue", hold<gfdr::ScanQueue>, {1000, 5000}); // O(N) per top(): small N only
    }
    benchmark::RegisterBenchmark("replay/HeapQueue/paper_column", replay<gfdr::HeapQueue>);
    benchmark::RegisterBenchmark("replay/CalendarQueue/paper_column", replay<gfdr::CalendarQueue>);
    return true;
}();

} // namespace

int main(int argc, char** argv) {
    return gfdr::run_benchmarks(argc, argv);
}
