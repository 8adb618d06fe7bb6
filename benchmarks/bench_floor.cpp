// bench_floor: the least work of one event, every operand in the L1 cache: the floor this CPU
// allows the engine's algorithm (docs/performance.md, "How far from the limit"). Each part of
// an event is timed alone, on the engine's own kernels and queue:
//  - floor/partner_check: one partner of a prediction as Engine::offer_partner does it (both
//    disks at a common time on their parabolas, the contact-time kernel, the earliest two
//    kept), cycling over 1024 partners 1 to 2 sigma away with random velocities (40 KB: in L1,
//    and too long a cycle for the branch predictor to learn which ones approach);
//  - floor/cell_exits: the other events of one prediction: the disk's exits from its cell
//    (one linear, a rise and a fall under gravity), 1024 disks in L1;
//  - floor/queue_hold: one hold of the calendar queue of 5000 disks (pop the top, re-insert it
//    at its time plus an exponential increment): one queue update;
//  - floor/collision: the collision rule and the velocity updates of both disks.
// plot_benchmarks.py --floor weighs them with bench_events' partner checks, queue updates and
// collisions per event: the floor of each benchmark, and the engine's ratio to it.
//   bench_floor --benchmark_format=json
#include "benchmark_main.hpp"
#include "reference_engine/calendar_queue.hpp"
#include "reference_engine/kernels.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

struct DiskState {
    double x, z, vx, vz, time;
};

std::vector<DiskState> random_partners(std::mt19937_64& random, int count) {
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), distance(1.0, 2.0),
        time(0.0, 0.01);
    std::normal_distribution<double> velocity;
    std::vector<DiskState> partners;
    for (int k = 0; k < count; ++k) {
        const double a = angle(random), d = distance(random);
        partners.push_back({d * std::cos(a), 5.0 + d * std::sin(a), velocity(random),
                            velocity(random), time(random)});
    }
    return partners;
}

void partner_check(benchmark::State& state) {
    std::mt19937_64 random(1);
    const std::vector<DiskState> partners = random_partners(random, 1024);
    const DiskState d{0.0, 5.0, 0.3, -0.2, 0.005};
    const double now = 0.01, gravity = 1e-3;
    struct Pair {
        double time;
        std::uint32_t partner;
    } first{gfdr::never, 0}, second{gfdr::never, 0};
    std::uint32_t k = 0;
    for ([[maybe_unused]] auto _ : state) {
        const std::uint32_t j = k++ & 1023u;
        const DiskState& p = partners[j];
        const double reference = std::max(d.time, p.time);
        const double back_i = reference - d.time, back_j = reference - p.time;
        const double dx = (p.x + p.vx * back_j) - (d.x + d.vx * back_i);
        const double dz = gfdr::height_after(p.z, p.vz, gravity, back_j) -
                          gfdr::height_after(d.z, d.vz, gravity, back_i);
        const double dvz = gfdr::vertical_velocity_after(p.vz, gravity, back_j) -
                           gfdr::vertical_velocity_after(d.vz, gravity, back_i);
        const double tau = gfdr::pair_contact_time(dx, dz, p.vx - d.vx, dvz, 1.0);
        if (tau != gfdr::never) {
            const Pair e{std::max(now, reference + tau), j};
            if (e.time < first.time) {
                second = first;
                first = e;
            } else if (e.time < second.time) {
                second = e;
            }
        }
        if ((k & 7u) == 0) first = second = {gfdr::never, 0}; // a new prediction
        benchmark::DoNotOptimize(first);
    }
    state.counters["ns_per_operation"] =
        benchmark::Counter(1e-9 * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void cell_exits(benchmark::State& state) {
    std::mt19937_64 random(4);
    std::uniform_real_distribution<double> offset(0.0, 1.0);
    std::normal_distribution<double> velocity;
    std::vector<DiskState> disks;
    disks.reserve(1024);
    for (int k = 0; k < 1024; ++k)
        disks.push_back({offset(random), offset(random), velocity(random), velocity(random), 0.0});
    const double gravity = 1e-3;
    std::uint32_t k = 0;
    for ([[maybe_unused]] auto _ : state) {
        const DiskState& d = disks[k++ & 1023u];
        const double x_exit = gfdr::linear_exit_time(d.x, d.vx, 0.0, 1.0);
        const double up = gfdr::rise_time(1.0 - d.z, d.vz, gravity);
        const double down = gfdr::fall_time(d.z, d.vz, gravity);
        benchmark::DoNotOptimize(std::min(x_exit, std::min(up, down)));
    }
    state.counters["ns_per_operation"] =
        benchmark::Counter(1e-9 * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void queue_hold(benchmark::State& state) {
    constexpr std::uint32_t size = 5000;
    std::mt19937_64 random(2);
    std::exponential_distribution<double> increment(1.0);
    gfdr::CalendarQueue queue;
    queue.reset(size);
    for (std::uint32_t i = 0; i < size; ++i) queue.update(i, increment(random));
    std::vector<double> increments(4096);
    for (double& v : increments) v = increment(random);
    std::uint32_t k = 0;
    for ([[maybe_unused]] auto _ : state) {
        const std::uint32_t i = queue.top();
        queue.update(i, queue.top_time() + increments[k++ & 4095u]);
    }
    state.counters["ns_per_operation"] =
        benchmark::Counter(1e-9 * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Pairs at contact and approaching (what a collision always is); the new velocities are stored
// apart so that every pair stays approaching.
void collision(benchmark::State& state) {
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), speed(0.1, 2.0);
    struct Contact {
        double dx, dz, dvx, dvz;
    };
    std::vector<Contact> contacts;
    for (int k = 0; k < 1024; ++k) {
        const double a = angle(random), s = speed(random), t = speed(random) - 1.0;
        contacts.push_back({std::cos(a), std::sin(a), -s * std::cos(a) - t * std::sin(a),
                            -s * std::sin(a) + t * std::cos(a)});
    }
    std::vector<DiskState> out(2048, DiskState{0.0, 0.0, 0.0, 0.0, 0.0});
    std::uint32_t k = 0;
    for ([[maybe_unused]] auto _ : state) {
        const Contact& c = contacts[k & 1023u];
        const std::size_t slot = 2 * static_cast<std::size_t>(k & 1023u);
        DiskState &a = out[slot], &b = out[slot + 1];
        ++k;
        const gfdr::ImpulseResult impulse = gfdr::collision_impulse(c.dx, c.dz, c.dvx, c.dvz, 0.99);
        a.vx += impulse.dvx_i;
        a.vz += impulse.dvz_i;
        b.vx -= impulse.dvx_i;
        b.vz -= impulse.dvz_i;
        benchmark::DoNotOptimize(impulse.normal_speed);
    }
    benchmark::DoNotOptimize(out.data());
    state.counters["ns_per_operation"] =
        benchmark::Counter(1e-9 * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// MinTime as in bench_events: names end in /min_time:0.500, the smoke test's anchor.
BENCHMARK(partner_check)->Name("floor/partner_check")->MinTime(0.5);
BENCHMARK(cell_exits)->Name("floor/cell_exits")->MinTime(0.5);
BENCHMARK(queue_hold)->Name("floor/queue_hold")->MinTime(0.5);
BENCHMARK(collision)->Name("floor/collision")->MinTime(0.5);

} // namespace

int main(int argc, char** argv) {
    return gfdr::run_benchmarks(argc, argv);
}
