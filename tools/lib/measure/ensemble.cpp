#include "ensemble.hpp"

#include "reference_engine/simulation.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace gfdr::verify {

EngineState equilibrate(const Scene& scene, double time) {
    Engine engine(scene);
    engine.advance_to(time);
    return engine.state();
}

std::vector<EngineState> branch_states(const Scene& scene, double time, int count, double spacing) {
    Engine engine(scene);
    std::vector<EngineState> states;
    for (int k = 0; k < count; ++k) {
        engine.advance_to(time + static_cast<double>(k) * spacing);
        states.push_back(engine.state());
    }
    return states;
}

Realization run_realization(const EnsemblePlan& plan, const EngineState& start, int index) {
    Scene scene = plan.scene;
    scene.realization = static_cast<std::uint64_t>(index);
    if (scene.gravity_step) scene.gravity_step->time += plan.decorrelation;
    Engine engine = branch_engine(scene, start);
    engine.advance_to(plan.decorrelation);
    Realization r;
    r.books_start = engine.books();
    r.counts_start = engine.counts();
    r.gravity_impulse_start = engine.gravity_impulse();
    r.record_start = engine.time();
    ProfileAccumulator profile(scene.profile_bin_width, scene.width);
    const auto steps = std::lround(plan.record / scene.sample_interval);
    if (plan.record_samples) r.samples.reserve(static_cast<std::size_t>(steps) + 1);
    const auto bins = static_cast<std::size_t>(plan.velocity_bins);
    r.vx_histogram.assign(bins, 0.0);
    r.vz_histogram.assign(bins, 0.0);
    auto bin_of = [&](double v) -> long {
        const double position = v / plan.velocity_bin_width + 0.5 * static_cast<double>(bins);
        return position >= 0.0 && position < static_cast<double>(bins) ? static_cast<long>(position)
                                                                       : -1;
    };
    for (long k = 0; k <= steps; ++k) {
        engine.advance_to(plan.decorrelation + static_cast<double>(k) * scene.sample_interval);
        if (plan.record_samples) r.samples.push_back(engine.sample());
        if (plan.record_profile) profile.record(engine);
        if (bins > 0)
            engine.for_each_disk([&](double, double, double vx, double vz) {
                if (const long b = bin_of(vx); b >= 0)
                    r.vx_histogram[static_cast<std::size_t>(b)] += 1;
                if (const long b = bin_of(vz); b >= 0)
                    r.vz_histogram[static_cast<std::size_t>(b)] += 1;
            });
    }
    r.record_end = engine.time();
    r.books_end = engine.books();
    r.counts_end = engine.counts();
    r.gravity_impulse_end = engine.gravity_impulse();
    if (plan.record_profile) r.profile = profile.rows();
    if (plan.record_snapshot)
        engine.for_each_disk([&](double x, double z, double, double) {
            r.snapshot_x.push_back(x);
            r.snapshot_z.push_back(z);
        });
    return r;
}

std::vector<Realization> run_ensemble(const EnsemblePlan& plan, const EngineState& start,
                                      const std::function<void(int, int)>& progress) {
    return run_ensemble(plan, std::vector<EngineState>{start}, progress);
}

std::vector<Realization> run_ensemble(const EnsemblePlan& plan,
                                      const std::vector<EngineState>& starts,
                                      const std::function<void(int, int)>& progress) {
    if (starts.empty()) throw std::invalid_argument("run_ensemble: no state to branch from");
    std::vector<Realization> results(static_cast<std::size_t>(plan.realizations));
    std::atomic<int> next{0}, done{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto worker = [&] {
        for (int k; (k = next++) < plan.realizations;) {
            try {
                results[static_cast<std::size_t>(k)] =
                    run_realization(plan, starts[static_cast<std::size_t>(k) % starts.size()], k);
            } catch (...) {
                std::lock_guard lock(failure_mutex);
                if (!failure) failure = std::current_exception();
                next = plan.realizations;
            }
            ++done;
        }
    };
    const int threads = std::max(1, std::min(plan.threads, plan.realizations));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    // The calling thread works too and reports progress between its realizations.
    std::thread reporter;
    std::atomic<bool> finished{false};
    if (progress)
        reporter = std::thread([&] {
            while (!finished) {
                progress(done.load(), plan.realizations);
                std::this_thread::sleep_for(std::chrono::milliseconds(500));
            }
        });
    worker();
    for (auto& thread : pool) thread.join();
    finished = true;
    if (reporter.joinable()) reporter.join();
    if (progress) progress(done.load(), plan.realizations);
    if (failure) std::rethrow_exception(failure);
    return results;
}

std::vector<std::vector<double>> sample_series(const std::vector<Realization>& runs,
                                               double SystemSample::*field, double scale) {
    std::vector<std::vector<double>> out;
    for (const Realization& r : runs) {
        std::vector<double> v;
        for (const SystemSample& s : r.samples) v.push_back(s.*field * scale);
        out.push_back(std::move(v));
    }
    return out;
}

} // namespace gfdr::verify
