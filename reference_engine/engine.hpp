// The Engine owns the live state of N disks in flat arrays (position and velocity at each
// disk's own local time) and advances it event by event. It knows nothing of files.
#pragma once

#include "calendar_queue.hpp"
#include "cell_grid.hpp"
#include "event_queue.hpp"
#include "neighbour_lists.hpp"
#include "scene.hpp"

#include <cstdint>
#include <vector>

namespace gfdr {

enum class EventKind : std::uint8_t {
    none, // no event; at a finite time: a full search is due (a bound was reached)
    pair,
    bottom_wall,
    top_wall,
    cell_x_minus,
    cell_x_plus,
    cell_z_minus,
    cell_z_plus,
    horizon,    // oracle only: re-predict before another periodic image could come into reach
    shell_exit, // neighbour lists only: the disk left its shell, its list is rebuilt
};

// The one pending event of a disk. A pair event is valid while the partner's velocity counter
// still equals partner_counter (lazy invalidation).
struct Event {
    double time = 0.0;
    std::uint64_t partner_counter = 0;
    std::uint32_t partner = 0;
    EventKind kind = EventKind::none;
};

struct EventCounts {
    std::uint64_t events = 0; // everything popped from the queue
    std::uint64_t pair_collisions = 0;
    std::uint64_t bottom_wall_collisions = 0;
    std::uint64_t top_wall_collisions = 0;
    std::uint64_t cell_crossings = 0;
    std::uint64_t invalidated = 0; // pair events whose partner had changed velocity
    std::uint64_t tc_firings = 0;  // collisions made elastic by the TC model
    std::uint64_t horizon = 0;
};

// What the partner search did, for benchmarks (not part of the state: a restored engine counts
// from zero).
struct SearchCounts {
    std::uint64_t partner_checks = 0; // contact times computed
    std::uint64_t shell_exits = 0;    // neighbour lists only
};

// Running totals delivered to the disks (m = 1): z-momentum, kinetic energy.
struct Bookkeeping {
    double bottom_wall_momentum = 0.0;
    double bottom_wall_energy = 0.0;
    double top_wall_momentum = 0.0;
    double dissipated_energy = 0.0; // lost in inelastic pair collisions
    // The impulse of gravity is -M g(t) t + gravity_impulse_offset: the offset accumulates
    // M (g_new - g_old) t_step at each gravity change.
    double gravity_impulse_offset = 0.0;
};

// Everything counted since time 0, at one moment: what a run's totals are differences of.
struct EngineTotals {
    EventCounts counts;
    Bookkeeping books;
    double gravity_impulse = 0.0;
};

// Centre-of-mass height and velocity, kinetic energy per disk and its parts, at one time.
struct SystemSample {
    double time, Z, Vz, K, Kx, Kz;
};

// A collision or wall contact, for oracle comparisons.
struct LoggedEvent {
    EventKind kind;
    std::uint32_t first, second; // second == first for wall contacts
    double time;
};

// The raw state: everything needed to continue bit-identically (no synchronisation, no
// re-prediction on restore).
struct EngineState {
    std::vector<double> x, z, vx, vz, local_time, last_collision;
    std::vector<std::uint64_t> counter, wall_draws, rapid_collisions;
    std::vector<std::uint32_t> cell;
    std::vector<Event> event, candidate, runner_up;
    double now = 0.0, time_offset = 0.0, gravity = 0.0, last_event_time = 0.0;
    bool gravity_step_done = false;
    std::uint64_t same_time_events = 0;
    EventCounts counts;
    Bookkeeping books;
};

// Event queues: all pop in the same (time, index) order, so the choice changes speed only.
// Calendar is the default: measured ~3x faster per operation than the heap at N = 5000 on
// the event times of the paper's column (benchmarks/bench_queues.cpp).
enum class QueueKind { calendar, heap };

// How the partners of a disk are found: both give the oracle's trajectories (event by event),
// so the choice changes speed only.
//  - cells: the 3 x 3 cells around the disk, an event at every cell crossing (the default);
//  - lists: each disk's neighbour list, rebuilt when the disk leaves its shell around where
//    the list was built (a circle of radius 0.495 shell without gravity, a square of
//    half-width 0.35 shell with it: then any two disks that can meet before either leaves
//    its shell had list centres within sigma + shell, with 1% to spare).
enum class Neighbours { cells, lists };

struct EngineOptions {
    bool oracle = false; // all pairs, no cells, linear-scan queue: the slow twin for tests
    QueueKind queue = QueueKind::calendar;
    Neighbours neighbours = Neighbours::cells;
    double shell = 0.3; // lists only: the list radius minus sigma, in sigma
};

// How far disks may overlap (disk on disk, disk beyond a wall), in sigma: roundoff only. An
// initial state beyond it is refused; runs never reach it (the no-overlap tests).
inline constexpr double overlap_tolerance = 1e-10;

class Engine {
  public:
    // Random initial state (initial_state.cpp) from the scene's seed and realization.
    explicit Engine(const Scene& scene, EngineOptions options = {});
    // Continue from a raw state: bit-identical to never having stopped. The cell engine only
    // (the list engine's lists are not part of the state): std::logic_error otherwise.
    Engine(const Scene& scene, EngineState state, EngineOptions options = {});
    // Start from given positions and velocities at time 0 (tests, branching realizations).
    static Engine from_positions(const Scene& scene, const std::vector<double>& x,
                                 const std::vector<double>& z, const std::vector<double>& vx,
                                 const std::vector<double>& vz, EngineOptions options = {});

    // Processes every event up to absolute time t (inclusive); the clock then reads t.
    // Throws std::logic_error if t is before the engine's time.
    void advance_to(double t);

    double time() const { return time_offset_ + now_; }
    double gravity() const { return gravity_; }
    int particles() const { return static_cast<int>(disk_.size()); }
    const Scene& scene() const { return scene_; }
    const EventCounts& counts() const { return counts_; }
    const SearchCounts& search_counts() const { return search_counts_; }
    const Bookkeeping& books() const { return books_; }
    double gravity_impulse() const; // integral of -M g dt from 0 to now
    EngineTotals totals() const { return {counts_, books_, gravity_impulse()}; }
    SystemSample sample() const;

    // Calls f(x, z, vx, vz) for every disk at the current time, in index order.
    template <class F>
    void for_each_disk(F&& f) const {
        for (std::uint32_t i = 0; i < disk_.size(); ++i) {
            const double dt = now_ - disk_[i].time;
            f(disk_[i].x + disk_[i].vx * dt, height_at(i, dt), disk_[i].vx,
              disk_[i].vz - gravity_ * dt);
        }
    }

    // The smallest pair distance minus sigma over all pairs (O(N^2); tests only).
    double min_gap_all_pairs() const;
    // The same where it matters (any overlap), in O(N log N) from a unit-cell binning.
    double min_gap_neighbours() const;

    EngineState state() const;        // the cell engine only (see the constructor)
    std::size_t memory_bytes() const; // the engine's arrays, cell grid and queue
    void log_events_to(std::vector<LoggedEvent>* log) { log_ = log; }

  private:
    Engine(const Scene& scene, EngineOptions options, int);
    void place(const std::vector<double>& x, const std::vector<double>& z,
               const std::vector<double>& vx, const std::vector<double>& vz);
    void build_cells_and_queue(bool predict_all);

    void process(std::uint32_t i);
    void advance(std::uint32_t i);
    void predict(std::uint32_t i, EventKind reason = EventKind::none);
    // predict()'s steps. The predicted disk's state at its local time, read once:
    struct Predicting {
        std::uint32_t i;
        double time, x, z, vx, vz, x_now;
    };
    // The two earliest pair events found so far (ties to the lower partner).
    struct EarliestPairs {
        Event first, second;
    };
    static void offer(EarliestPairs& pairs, const Event& e);
    EarliestPairs kept_candidates(std::uint32_t i) const;
    // The disk's cell, its neighbour columns and the periodic image of each, in widths.
    struct CellPlace {
        std::uint32_t column = 0, row = 0, left = 0, right = 0;
        std::int32_t image_left = 0, image_centre = 0, image_right = 0;
    };
    static void consider(double t, EventKind kind, Event& other) {
        if (t < other.time) other = {t, 0, other.partner, kind};
    }
    void consider_walls(const Predicting& d, bool bottom, bool top, Event& other) const;
    Event oracle_wall_and_horizon_events(const Predicting& d) const;
    Event wall_and_cell_exit_events(const Predicting& d, const CellPlace& p) const;
    CellPlace cell_place(std::uint32_t i) const;
    void offer_partner(const Predicting& d, std::uint32_t j, std::int32_t image_in_widths,
                       EarliestPairs& pairs) const;
    void offer_at_nearest_image(const Predicting& d, std::uint32_t j, EarliestPairs& pairs) const;
    std::uint32_t search_all_pairs(const Predicting& d, EarliestPairs& pairs) const;
    // The searches return how many partners they checked.
    std::uint32_t search_cells(const Predicting& d, const CellPlace& p, EventKind reason,
                               EarliestPairs& pairs) const;
    std::uint32_t scan_cell(const Predicting& d, std::uint32_t c, std::uint32_t r,
                            std::int32_t image_in_widths, EarliestPairs& pairs) const;
    std::uint32_t scan_row(const Predicting& d, const CellPlace& p, std::uint32_t r,
                           EarliestPairs& pairs) const;
    // A pair event whose partner's velocity has not changed since it was predicted.
    bool current(const Event& e) const {
        return e.kind == EventKind::pair && disk_[e.partner].counter == e.partner_counter;
    }
    void collide(std::uint32_t i, std::uint32_t j);
    void bottom_wall_contact(std::uint32_t i);
    void top_wall_contact(std::uint32_t i);
    void cross_cell(std::uint32_t i, EventKind kind);
    // The list engine: where disk i's list is centred and which disks are on it.
    void centre_list(std::uint32_t i);
    void find_neighbours(std::uint32_t i, bool later_only);
    void rebuild_list(std::uint32_t i);
    Event wall_and_shell_exit_events(const Predicting& d) const;
    void search_list(const Predicting& d, EarliestPairs& pairs) const;
    Event list_events(const Predicting& d, EventKind reason, EarliestPairs& pairs) const;
    void apply_gravity_step();
    void check_stall(std::uint32_t i, std::uint32_t j);
    void reorigin_clock();
    double height_at(std::uint32_t i, double dt) const;
    double minimum_image(double dx) const;
    double nearest_image(double dx) const;
    std::int32_t nearest_image_in_widths(double dx) const; // the same multiple, as an integer

    bool lists() const { return !options_.oracle && options_.neighbours == Neighbours::lists; }
    void queue_update(std::uint32_t i, double t) {
        if (options_.oracle)
            scan_queue_.update(i, t);
        else if (options_.queue == QueueKind::calendar)
            calendar_queue_.update(i, t);
        else
            heap_queue_.update(i, t);
    }
    std::uint32_t queue_top() const {
        if (options_.oracle) return scan_queue_.top();
        return options_.queue == QueueKind::calendar ? calendar_queue_.top() : heap_queue_.top();
    }

    Scene scene_;
    EngineOptions options_;
    double width_, sigma_ = 1.0, top_contact_height_;
    std::optional<double> step_time_; // relative to time_offset_
    // What predict() reads of every neighbour, in 56 bytes per disk instead of seven arrays:
    // the state at the disk's local time, its velocity counter and its edge crossings.
    struct Disk {
        double x, z, vx, vz, time;
        std::uint64_t counter;
        // Crossings of the periodic edge since the stored state (x + vx (now - time) is its
        // column's x plus wraps widths); 0 after every advance.
        std::int32_t wraps = 0;
    };
    std::vector<Disk> disk_;
    std::vector<double> last_collision_;
    std::vector<std::uint64_t> wall_draws_, rapid_collisions_;
    std::vector<std::uint32_t> cell_; // the disk's cell (the list engine: its list centre's)
    std::vector<Event> event_;
    // The best pair found since the last full search (possibly stale by now), or a bound.
    std::vector<Event> candidate_;
    std::vector<Event> runner_up_; // the next best, or a lower bound on it
    CellGrid grid_;
    HeapQueue heap_queue_;
    CalendarQueue calendar_queue_;
    ScanQueue scan_queue_;
    double now_ = 0.0, time_offset_ = 0.0, gravity_ = 0.0, last_event_time_ = 0.0;
    bool gravity_step_done_ = false;
    std::uint64_t same_time_events_ = 0;
    EventCounts counts_;
    Bookkeeping books_;
    std::vector<LoggedEvent>* log_ = nullptr;
    SearchCounts search_counts_;
    // The list engine (last: the cell engine's hot members keep the offsets they had before
    // the lists, which measured 2-3% faster):
    struct Centre {
        double x, z;
    };
    std::vector<Centre> centre_; // the list engine: where each disk's list was built
    NeighbourLists lists_;
    double shell_ = 0.0, list_radius_ = 0.0;
};

} // namespace gfdr
