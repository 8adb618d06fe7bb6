// Property tests of the event queues: HeapQueue, ScanQueue and CalendarQueue give the same
// top() after every operation, and pop in the order std::sort gives on (time, index), on
// random workloads and on workloads recorded from the real engine. The queues are exact (no
// arithmetic on the times), so every comparison is exact equality.
#include "reference_engine/calendar_queue.hpp"
#include "reference_engine/engine.hpp"
#include "reference_engine/event_queue.hpp"
#include "reference_engine/recorded_workload.hpp"
#include "test_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace gfdr {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The pop order of a queue: pops the earliest finite entry (by setting it to +infinity) until
// only infinite ones are left. Works on a copy.
template <class Queue>
std::vector<std::pair<double, std::uint32_t>> drain(Queue queue) {
    std::vector<std::pair<double, std::uint32_t>> order;
    while (std::isfinite(queue.top_time())) {
        order.emplace_back(queue.top_time(), queue.top());
        queue.update(queue.top(), infinity);
    }
    return order;
}

// std::sort on (time, index) of the finite entries: the reference pop order.
std::vector<std::pair<double, std::uint32_t>> sorted_order(const std::vector<double>& time) {
    std::vector<std::pair<double, std::uint32_t>> order;
    for (std::uint32_t i = 0; i < time.size(); ++i)
        if (std::isfinite(time[i])) order.emplace_back(time[i], i);
    std::sort(order.begin(), order.end());
    return order;
}

template <class Queue>
::testing::AssertionResult pops_in_sorted_order(const Queue& queue, const std::vector<double>& time,
                                                const char* name) {
    const auto expected = sorted_order(time);
    const auto actual = drain(queue);
    for (std::size_t k = 0; k < std::min(expected.size(), actual.size()); ++k)
        if (actual[k] != expected[k])
            return ::testing::AssertionFailure()
                   << name << ": pop " << k << " of " << expected.size() << " is disk "
                   << actual[k].second << " at t = " << actual[k].first << ", std::sort says disk "
                   << expected[k].second << " at t = " << expected[k].first;
    if (actual.size() != expected.size())
        return ::testing::AssertionFailure()
               << name << ": popped " << actual.size() << " finite entries, std::sort has "
               << expected.size();
    return ::testing::AssertionSuccess();
}

// Drives the three queues and a std::set model (ordered exactly as std::sort on (time, index))
// through the same operations and compares top() and top_time() after each one.
class Harness {
  public:
    explicit Harness(std::uint32_t size) { reset(size); }

    void reset(std::uint32_t size) {
        time_.assign(size, infinity);
        model_.clear();
        for (std::uint32_t i = 0; i < size; ++i) model_.insert({infinity, i});
        heap_.reset(size);
        scan_.reset(size);
        calendar_.reset(size);
    }

    std::uint32_t size() const { return static_cast<std::uint32_t>(time_.size()); }
    double time(std::uint32_t i) const { return time_[i]; }
    std::uint32_t top() const { return model_.begin()->second; }
    double top_time() const { return model_.begin()->first; }
    std::uint64_t operations() const { return operations_; }
    const CalendarQueue& calendar() const { return calendar_; }

    ::testing::AssertionResult update(std::uint32_t i, double t) {
        model_.erase({time_[i], i});
        time_[i] = t;
        model_.insert({t, i});
        heap_.update(i, t);
        scan_.update(i, t);
        calendar_.update(i, t);
        ++operations_;
        return check_top();
    }

    // The engine's clock re-origin: every time decreases by `shift`, then every disk is
    // updated (in index order there; here in the given order).
    ::testing::AssertionResult shift(double amount, const std::vector<std::uint32_t>& order) {
        for (const std::uint32_t i : order) {
            auto result = update(i, time_[i] - amount);
            if (!result) return result << " (during a shift by " << amount << ")";
        }
        return ::testing::AssertionSuccess();
    }

    ::testing::AssertionResult check_top() const {
        const std::uint32_t expected = top();
        const double expected_time = top_time();
        const std::uint32_t tops[] = {heap_.top(), scan_.top(), calendar_.top()};
        const double times[] = {heap_.top_time(), scan_.top_time(), calendar_.top_time()};
        const char* names[] = {"HeapQueue", "ScanQueue", "CalendarQueue"};
        for (int q = 0; q < 3; ++q)
            if (tops[q] != expected || !same_time(times[q], expected_time))
                return ::testing::AssertionFailure()
                       << "after operation " << operations_ << ": " << names[q] << " top is disk "
                       << tops[q] << " at t = " << times[q] << ", std::sort says disk " << expected
                       << " at t = " << expected_time;
        return ::testing::AssertionSuccess();
    }

    // Every stored time and the full pop order of each queue (on copies).
    ::testing::AssertionResult check_all() const {
        for (std::uint32_t i = 0; i < size(); ++i)
            if (!same_time(heap_.time(i), time_[i]) || !same_time(scan_.time(i), time_[i]) ||
                !same_time(calendar_.time(i), time_[i]))
                return ::testing::AssertionFailure()
                       << "time(" << i << ") differs from " << time_[i];
        if (auto r = pops_in_sorted_order(heap_, time_, "HeapQueue"); !r) return r;
        if (auto r = pops_in_sorted_order(scan_, time_, "ScanQueue"); !r) return r;
        if (auto r = pops_in_sorted_order(calendar_, time_, "CalendarQueue"); !r) return r;
        return check_top();
    }

  private:
    static bool same_time(double a, double b) { return a == b; } // +inf == +inf

    std::vector<double> time_;
    std::set<std::pair<double, std::uint32_t>> model_;
    HeapQueue heap_;
    ScanQueue scan_;
    CalendarQueue calendar_;
    std::uint64_t operations_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Random workloads.

enum class Spread {
    uniform,     // now + U[0, 1)
    log_uniform, // now + 10^U[-4, 4): eight decades
    ties,        // floor(now) + k / 2, k = 0..7: many exact ties, also with the top
    infinite,    // one in four at +infinity, else now + Exp(1)
};

const char* spread_name(Spread spread) {
    switch (spread) {
    case Spread::uniform:
        return "uniform";
    case Spread::log_uniform:
        return "log_uniform";
    case Spread::ties:
        return "ties";
    case Spread::infinite:
        return "infinite";
    }
    return "?";
}

struct RandomCase {
    Spread spread;
    std::uint32_t size;
    std::uint64_t seed;
};

std::string case_name(const ::testing::TestParamInfo<RandomCase>& info) {
    return std::string(spread_name(info.param.spread)) + "_N" + std::to_string(info.param.size) +
           "_seed" + std::to_string(info.param.seed);
}

class RandomWorkload : public ::testing::TestWithParam<RandomCase> {};

// A random workload's state: the queues under test, the random stream and the clock.
struct Workload {
    RandomCase c;
    std::mt19937_64 random;
    std::uniform_real_distribution<double> uniform{0.0, 1.0};
    Harness h;
    double now = 0.0;

    explicit Workload(const RandomCase& random_case)
        : c(random_case), random(random_case.seed), h(random_case.size) {}

    double draw() {
        const double u = uniform(random);
        switch (c.spread) {
        case Spread::uniform:
            return now + u;
        case Spread::log_uniform:
            return now + std::pow(10.0, -4.0 + 8.0 * u);
        case Spread::ties:
            return std::floor(now) + 0.5 * std::floor(8.0 * u);
        case Spread::infinite:
            return u < 0.25 ? infinity : now - std::log1p(-uniform(random));
        }
        return now;
    }

    // Clock re-origin by floor(now), the entries shifted in index, reverse or random order.
    ::testing::AssertionResult shift_clock(double r) {
        std::vector<std::uint32_t> order(c.size);
        for (std::uint32_t j = 0; j < c.size; ++j) order[j] = j;
        if (r < 0.9517)
            std::reverse(order.begin(), order.end());
        else if (r < 0.9523)
            std::shuffle(order.begin(), order.end(), random);
        const double amount = std::floor(now);
        auto result = h.shift(amount, order);
        now -= amount;
        return result;
    }

    // One operation of the mix (see the test).
    ::testing::AssertionResult operate() {
        const double r = uniform(random);
        const auto i = static_cast<std::uint32_t>(random() % c.size);
        if (r < 0.55) { // pop and re-insert (hold)
            if (std::isfinite(h.top_time())) now = std::max(now, h.top_time());
            return h.update(h.top(), draw());
        }
        if (r < 0.85) { // invalidation: another entry moves earlier or later
            const double old = h.time(i);
            const double t = std::isfinite(old) && old > now && uniform(random) < 0.5
                                 ? now + uniform(random) * (old - now)
                                 : draw();
            return h.update(i, t);
        }
        if (r < 0.90) return h.update(i, infinity);
        if (r < 0.95) { // earlier than the top (not in the engine; the interface allows it)
            const double top = std::isfinite(h.top_time()) ? h.top_time() : now;
            return h.update(i, top - uniform(random));
        }
        if (r < 0.951) { // all trajectories change at once (gravity step)
            for (std::uint32_t j = 0; j < c.size; ++j)
                if (auto result = h.update(j, draw()); !result) return result;
            return ::testing::AssertionSuccess();
        }
        if (r < 0.953 && now >= 1.0) return shift_clock(r);
        return ::testing::AssertionSuccess();
    }
};

// A mix of the engine's operations and harsher ones: pops re-inserted later (55%), updates of
// other entries moved earlier or later (30%), entries sent to +infinity (5%), entries moved
// before the current top (5%), whole-queue re-draws (gravity step, 0.1%) and clock shifts in
// index, reverse or random order (0.2%). Full pop orders are compared at eight checkpoints.
TEST_P(RandomWorkload, AllQueuesPopInSortedOrder) {
    Workload w(GetParam());
    for (std::uint32_t i = 0; i < w.c.size; ++i) ASSERT_TRUE(w.h.update(i, w.draw()));
    ASSERT_TRUE(w.h.check_all());
    const int operations = 40000;
    for (int k = 0; k < operations; ++k) {
        ASSERT_TRUE(w.operate()) << "at operation " << k;
        if ((k + 1) % (operations / 8) == 0) {
            ASSERT_TRUE(w.h.check_all()) << "at operation " << k;
        }
    }
}

std::vector<RandomCase> random_cases() {
    std::vector<RandomCase> cases;
    for (const Spread spread :
         {Spread::uniform, Spread::log_uniform, Spread::ties, Spread::infinite})
        for (const std::uint32_t size : {1u, 2u, 5u, 64u, 1000u})
            cases.push_back({spread, size, 1000u * static_cast<std::uint64_t>(spread) + size});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Queues, RandomWorkload, ::testing::ValuesIn(random_cases()), case_name);

// ---------------------------------------------------------------------------------------------
// Targeted cases.

TEST(Queues, AllInfiniteTopIsSmallestIndex) {
    Harness h(7);
    ASSERT_TRUE(h.check_top());
    EXPECT_EQ(h.top(), 0u);
    ASSERT_TRUE(h.update(0, 3.0));
    ASSERT_TRUE(h.update(0, infinity)); // back to all infinite
    ASSERT_TRUE(h.update(4, 2.0));
    ASSERT_TRUE(h.update(3, 2.0)); // exact tie: the smaller index first
    EXPECT_EQ(h.top(), 3u);
    ASSERT_TRUE(h.check_all());
}

TEST(Queues, ResetReusesTheQueues) {
    Harness h(100);
    for (std::uint32_t i = 0; i < 100; ++i) ASSERT_TRUE(h.update(i, 100.0 - i));
    for (const std::uint32_t size : {3u, 1000u, 1u}) {
        h.reset(size);
        ASSERT_TRUE(h.check_top());
        for (std::uint32_t i = 0; i < size; ++i) ASSERT_TRUE(h.update(i, 0.5 * (i % 7)));
        ASSERT_TRUE(h.check_all());
    }
}

// The time scale jumps by nine decades: up (the calendar sees it only through the pops) and
// down (all times re-drawn at once, as at a gravity step). The calendar re-sizes its buckets
// (shown by its rebuild count) and still pops exactly in sorted order.
TEST(Queues, CalendarAdaptsToAChangeOfScale) {
    std::mt19937_64 random(7);
    std::exponential_distribution<double> exponential(1.0);
    const std::uint32_t size = 2000;
    Harness h(size);
    double now = 0.0;
    for (const double scale : {1e-6, 1e3, 1e-6}) {
        const std::uint64_t rebuilds = h.calendar().rebuilds();
        if (scale < 1.0) {
            for (std::uint32_t i = 0; i < size; ++i)
                ASSERT_TRUE(h.update(i, now + scale * exponential(random)));
        }
        for (int k = 0; k < 20000; ++k) {
            now = h.top_time();
            ASSERT_TRUE(h.update(h.top(), now + scale * exponential(random)));
        }
        ASSERT_TRUE(h.check_all());
        EXPECT_GT(h.calendar().rebuilds(), rebuilds) << "scale " << scale;
        // Pops come every scale / N; the calendar keeps 3 per bucket within its factor-2 band
        // (checked here with another factor 2 for the noise of the estimate).
        const double wanted = 3.0 * scale / size;
        EXPECT_LT(h.calendar().bucket_width(), 4.0 * wanted) << "scale " << scale;
        EXPECT_GT(h.calendar().bucket_width(), 0.25 * wanted) << "scale " << scale;
    }
    EXPECT_GE(h.calendar().memory_bytes(), 24u * size);
    EXPECT_LE(h.calendar().memory_bytes(), 72u * size);
}

// Far from zero, near the limits of double, and with gaps of 1e300 between events.
TEST(Queues, ExtremeTimes) {
    const double values[] = {0.0,   -0.0,  1e-310, -1e-310, 1e15, 1e15 + 0.125, -1e300,
                             1e300, 1e308, -1e308, 1.0,     1.0,  infinity,     1e-300};
    Harness h(64);
    std::mt19937_64 random(3);
    for (int k = 0; k < 20000; ++k) {
        const auto i = static_cast<std::uint32_t>(random() % 64);
        const double t = values[random() % std::size(values)];
        ASSERT_TRUE(h.update(k % 3 == 0 ? h.top() : i, t));
        if (k % 1000 == 0) {
            ASSERT_TRUE(h.check_all());
        }
    }
    // A huge offset with tiny increments (bucket width limited by the resolution of the times).
    for (int k = 0; k < 20000; ++k) {
        const double t = 1e15 + 0.125 * static_cast<double>(random() % 1024);
        ASSERT_TRUE(h.update(k % 2 ? h.top() : static_cast<std::uint32_t>(random() % 64), t));
    }
    ASSERT_TRUE(h.check_all());
}

// The comparison has power: a queue that breaks ties by the larger index, and one that loses
// an invalidation, are caught.
struct LargerIndexFirst {
    void reset(std::uint32_t size) { time_.assign(size, infinity); }
    std::uint32_t top() const {
        std::uint32_t best = 0;
        for (std::uint32_t i = 1; i < time_.size(); ++i)
            if (time_[i] <= time_[best]) best = i;
        return best;
    }
    double top_time() const { return time_[top()]; }
    double time(std::uint32_t i) const { return time_[i]; }
    void update(std::uint32_t i, double t) { time_[i] = t; }
    std::vector<double> time_;
};

TEST(Queues, ComparisonHasPower) {
    const std::vector<double> times = {2.0, 1.0, 1.0, 3.0, infinity};
    LargerIndexFirst wrong;
    wrong.reset(5);
    ScanQueue right;
    right.reset(5);
    for (std::uint32_t i = 0; i < 5; ++i) {
        wrong.update(i, times[i]);
        right.update(i, times[i]);
    }
    EXPECT_TRUE(pops_in_sorted_order(right, times, "ScanQueue"));
    const auto result = pops_in_sorted_order(wrong, times, "LargerIndexFirst");
    EXPECT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("pop 0"), std::string::npos) << result.message();
    // A stale time (an update the queue did not see) is caught too.
    std::vector<double> moved = times;
    moved[3] = 0.5;
    EXPECT_FALSE(pops_in_sorted_order(right, moved, "ScanQueue"));
}

// ---------------------------------------------------------------------------------------------
// Recorded workloads (recorded_workload.hpp: how the engine's queue operations are recovered).
using gfdr::RecordedWorkload;

RecordedWorkload record(const char* toml, double warmup, double until, std::size_t max_steps) {
    Engine engine(parse_scene(toml, "<queue test scene>"));
    engine.advance_to(warmup);
    return record_workload(engine, until, max_steps);
}

void replay(const RecordedWorkload& w) {
    Harness h(static_cast<std::uint32_t>(w.initial.size()));
    for (std::uint32_t i = 0; i < w.initial.size(); ++i) ASSERT_TRUE(h.update(i, w.initial[i]));
    ASSERT_TRUE(h.check_all());
    const std::size_t checkpoint = std::max<std::size_t>(w.updates.size() / 8, 1);
    for (std::size_t k = 0; k < w.updates.size(); ++k) {
        ASSERT_TRUE(h.update(w.updates[k].disk, w.updates[k].time)) << "recorded update " << k;
        if ((k + 1) % checkpoint == 0) {
            ASSERT_TRUE(h.check_all()) << "recorded update " << k;
        }
    }
    ASSERT_TRUE(h.check_all());
}

// A small version of the paper's column (g = 1e-3, r = 0.99, thermal floor): dense bottom
// layers, and disks above that fly for 1e3 time units (their pending events are mostly cell
// crossings).
const char* paper_like_column = R"(
[system]
particles = 400
width = 20.0
gravity = 1e-3
restitution = 0.99
bottom_wall = "thermal"
[initial]
area_fraction = 0.2
[run]
duration = 100.0
seed = 21
)";

TEST(RecordedWorkload, PaperLikeColumn) {
    const RecordedWorkload w = record(paper_like_column, 20.0, infinity, 20000);
    EXPECT_GE(w.events, 20000u);
    EXPECT_GT(w.updates.size(), w.events); // partners and invalidations too
    replay(w);
}

// Long flights and two clock re-origins (at t > 1024 and t > 2048).
TEST(RecordedWorkload, DiluteColumnWithClockShifts) {
    const RecordedWorkload w = record(test::dilute_column, 0.0, 2100.0, 1000000);
    EXPECT_EQ(w.shifts, 2u);
    replay(w);
}

// The gravity step at t = 5 re-predicts every disk at once.
TEST(RecordedWorkload, GravityStep) {
    const RecordedWorkload w = record(test::gravity_step_column, 4.0, 6.0, 1000000);
    EXPECT_EQ(w.bulk_steps, 1u);
    replay(w);
}

TEST(RecordedWorkload, DenseColumn) {
    replay(record(test::dense_column, 5.0, infinity, 20000));
}

TEST(RecordedWorkload, ClosedBox) {
    replay(record(test::closed_box, 1.0, infinity, 20000));
}

} // namespace
} // namespace gfdr
