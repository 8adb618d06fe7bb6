// The engine's queue operations, recovered from outside (its queue is private), for the queue
// property tests (queue_test.cpp) and the queue replay benchmark (benchmarks/bench_queues.cpp).
//
// The engine is stepped one event at a time (advance_to the earliest pending time in its raw
// state), and after each step every disk whose pending time changed yields one
// update(disk, new time) -- the popped disk first (as in the engine), then the others
// (partners, invalidations) in index order. A clock re-origin (time_offset moved) yields those
// updates in the old frame and then one update per disk in index order, exactly like
// Engine::reorigin_clock(). Updates that leave a time unchanged are not seen; they are no-ops
// for every queue.
#pragma once

#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace gfdr {

struct RecordedWorkload {
    std::vector<double> initial; // pending times when recording starts, loaded in index order
    struct Update {
        std::uint32_t disk;
        double time;
    };
    std::vector<Update> updates;
    std::vector<std::size_t> step_begin; // first update of each step; one top() per step
    std::vector<double> increments;      // new time minus the clock, per update (shifts excluded)
    std::uint64_t events = 0, shifts = 0;
    std::uint64_t bulk_steps = 0; // steps that changed more than half the pending times
};

// Records from the engine's current state until its clock passes `until` or `max_steps`
// events have been processed.
inline RecordedWorkload record_workload(Engine& engine, double until, std::size_t max_steps) {
    constexpr double infinity = std::numeric_limits<double>::infinity();
    EngineState state = engine.state();
    RecordedWorkload w;
    for (const Event& e : state.event) w.initial.push_back(e.time);
    std::vector<double> pending = w.initial;
    const std::uint64_t first_event = engine.counts().events;
    for (std::size_t step = 0; step < max_steps && engine.time() < until; ++step) {
        const auto next = static_cast<std::uint32_t>(
            std::min_element(pending.begin(), pending.end()) - pending.begin());
        if (!std::isfinite(pending[next])) break;
        // The engine compares t - time_offset with the relative event time: round up so the
        // event is processed.
        double target = state.time_offset + pending[next];
        while (target - state.time_offset < pending[next])
            target = std::nextafter(target, infinity);
        engine.advance_to(target);
        const EngineState after = engine.state();
        const double shift = after.time_offset - state.time_offset;
        w.step_begin.push_back(w.updates.size());
        // Changes in the frame before the step (the new time plus any shift), popped disk first.
        auto emit_if_changed = [&](std::uint32_t i) {
            if (after.event[i].time == pending[i] - shift) return;
            w.updates.push_back({i, after.event[i].time + shift});
            w.increments.push_back(after.event[i].time - after.now);
        };
        const std::size_t before = w.updates.size();
        emit_if_changed(next);
        for (std::uint32_t i = 0; i < pending.size(); ++i)
            if (i != next) emit_if_changed(i);
        if (2 * (w.updates.size() - before) > pending.size()) ++w.bulk_steps;
        if (shift != 0.0) {
            ++w.shifts;
            for (std::uint32_t i = 0; i < pending.size(); ++i)
                w.updates.push_back({i, after.event[i].time});
        }
        for (std::uint32_t i = 0; i < pending.size(); ++i) pending[i] = after.event[i].time;
        state = after;
    }
    w.events = engine.counts().events - first_event;
    return w;
}

} // namespace gfdr
