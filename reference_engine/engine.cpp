// The event loop. Invariants:
//  - every scheduled event time is >= now (kernels never return a time in the past; asserted
//    in debug builds);
//  - each disk has exactly one queue entry, its pending event; a pair event is valid while
//    the partner's velocity counter is unchanged; every velocity change bumps the counter;
//  - no two disks overlap, nor a disk a wall, by more than overlap_tolerance
//    (roundoff only): checked on every initial state (place()), and along runs by the engine
//    and soak tests.
#include "engine.hpp"

#include "errors.hpp"
#include "initial_state.hpp"
#include "kernels.hpp"
#include "random_stream.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gfdr {
namespace {

// Relative clocks are re-origined when they pass this, keeping ~1e-13 absolute precision in
// event times over runs of 1e7 time units and more.
constexpr double reorigin_threshold = 1024.0;

// Grid height when the scene leaves it automatic: the top of the initial band plus twelve
// barometric scale heights at the wall temperature (k T0 / m g). The fraction of an
// equilibrium column above that is e^-12 ~ 6e-6; disks still higher are in the unbounded top
// row, only checked against more neighbours. The cell count is capped to bound memory.
double automatic_grid_height(const Scene& scene) {
    if (scene.top_wall_height) return *scene.top_wall_height;
    const double band = initial_band_top(scene);
    const double scale = scene.wall_temperature / std::max(scene.gravity, 1e-300);
    const double cell_size = cell_size_for(scene);
    const double cap = 4.0e6 / std::floor(scene.width / cell_size) * cell_size;
    return std::min(band + 12.0 * scale, std::max(band, cap));
}

} // namespace

Engine::Engine(const Scene& scene, EngineOptions options, int)
    : scene_(scene), options_(options), width_(scene.width),
      top_contact_height_(scene.top_wall_height ? *scene.top_wall_height - 0.5 : 0.0),
      gravity_(scene.gravity) {
    if (scene.gravity_step) step_time_ = scene.gravity_step->time;
    const double grid_height =
        scene.grid_height > 0.0 ? scene.grid_height : automatic_grid_height(scene);
    double cell_size = cell_size_for(scene);
    if (lists()) {
        if (!(options.shell > 0.0 && options.shell < 1e3))
            throw ConfigError(scene.source + ": neighbour shell = " +
                              std::to_string(options.shell) + ": valid range (0, 1000) sigma");
        list_radius_ = sigma_ + options.shell;
        shell_ = options.shell;
        // Three columns at least, so that the 3 x 3 cells around a centre are nine distinct
        // cells and the nearest periodic image is the only one in reach.
        if (scene.width < 3.0 * list_radius_)
            throw ConfigError(
                scene.source + ": neighbour lists: system.width = " + std::to_string(scene.width) +
                ": valid range >= 3 (sigma + shell) = " + std::to_string(3.0 * list_radius_));
        cell_size = list_radius_;
    }
    grid_.reset(scene.width, cell_size, grid_height, static_cast<std::uint32_t>(scene.particles));
}

Engine::Engine(const Scene& scene, EngineOptions options) : Engine(scene, options, 0) {
    const DiskArrays disks = random_initial_state(scene);
    place(disks.x, disks.z, disks.vx, disks.vz);
    build_cells_and_queue(true);
}

Engine Engine::from_positions(const Scene& scene, const std::vector<double>& x,
                              const std::vector<double>& z, const std::vector<double>& vx,
                              const std::vector<double>& vz, EngineOptions options) {
    Engine engine(scene, options, 0);
    engine.place(x, z, vx, vz);
    engine.build_cells_and_queue(true);
    return engine;
}

Engine::Engine(const Scene& scene, EngineState state, EngineOptions options)
    : Engine(scene, options, 0) {
    if (lists()) throw std::logic_error("Engine: the neighbour-list engine cannot restore a state");
    const std::size_t n = static_cast<std::size_t>(scene.particles);
    if (state.x.size() != n)
        throw ConfigError(scene.source + ": checkpoint holds " + std::to_string(state.x.size()) +
                          " disks but system.particles = " + std::to_string(n));
    for (const auto* a : {&state.z, &state.vx, &state.vz, &state.local_time})
        if (a->size() != n) throw ConfigError(scene.source + ": corrupt state (array sizes)");
    if (state.counter.size() != n)
        throw ConfigError(scene.source + ": corrupt state (array sizes)");
    disk_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        disk_[i] = {state.x[i],  state.z[i],          state.vx[i],
                    state.vz[i], state.local_time[i], state.counter[i]};
    last_collision_ = std::move(state.last_collision);
    wall_draws_ = std::move(state.wall_draws);
    rapid_collisions_ = std::move(state.rapid_collisions);
    cell_ = std::move(state.cell);
    event_ = std::move(state.event);
    candidate_ = std::move(state.candidate);
    runner_up_ = std::move(state.runner_up);
    now_ = state.now;
    time_offset_ = state.time_offset;
    gravity_ = state.gravity;
    last_event_time_ = state.last_event_time;
    gravity_step_done_ = state.gravity_step_done;
    same_time_events_ = state.same_time_events;
    counts_ = state.counts;
    books_ = state.books;
    if (step_time_) *step_time_ -= time_offset_;
    const std::size_t cells = static_cast<std::size_t>(grid_.columns()) * grid_.rows();
    if (last_collision_.size() != n || wall_draws_.size() != n || rapid_collisions_.size() != n ||
        cell_.size() != n || event_.size() != n || candidate_.size() != n || runner_up_.size() != n)
        throw ConfigError(scene.source + ": corrupt state (array sizes)");
    for (std::size_t i = 0; i < n; ++i)
        if (cell_[i] >= cells || event_[i].partner >= n || candidate_[i].partner >= n ||
            runner_up_[i].partner >= n)
            throw ConfigError(scene.source +
                              ": the state's cell grid or events do not fit this scene "
                              "(changed width, cell size, grid height or gravity?)");
    // Not stored: how many times each disk crossed the periodic edge since its stored state
    // follows from where it is now and the column it is in.
    const double column_width = grid_.cell_width();
    for (std::size_t i = 0; i < n; ++i) {
        const double x_now = disk_[i].x + disk_[i].vx * (now_ - disk_[i].time);
        const double centre = (grid_.column_of(cell_[i]) + 0.5) * column_width;
        disk_[i].wraps = static_cast<std::int32_t>(std::round((x_now - centre) / width_));
    }
    build_cells_and_queue(false);
}

void Engine::place(const std::vector<double>& x, const std::vector<double>& z,
                   const std::vector<double>& vx, const std::vector<double>& vz) {
    const std::size_t n = x.size();
    disk_.resize(n);
    for (std::size_t i = 0; i < n; ++i) disk_[i] = {x[i], z[i], vx[i], vz[i], 0.0, 0};
    last_collision_.assign(n, -std::numeric_limits<double>::infinity());
    wall_draws_.assign(n, 0);
    rapid_collisions_.assign(n, 0);
    event_.assign(n, Event{});
    candidate_.assign(n, Event{});
    runner_up_.assign(n, Event{});
    cell_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        disk_[i].x -= width_ * std::floor(disk_[i].x / width_);
        if (disk_[i].x >= width_) disk_[i].x = 0.0;
        cell_[i] = grid_.locate(disk_[i].x, disk_[i].z);
    }
    const double gap = min_gap_neighbours();
    if (gap < -overlap_tolerance) {
        std::ostringstream message;
        message << scene_.source << ": initial state: disks overlap by " << -gap
                << " sigma: valid range: no overlap beyond " << overlap_tolerance << " sigma";
        throw ConfigError(message.str());
    }
    for (std::size_t i = 0; i < n; ++i) {
        const bool below = disk_[i].z < 0.5 - overlap_tolerance;
        const bool above =
            scene_.top_wall_height && disk_[i].z > top_contact_height_ + overlap_tolerance;
        if (below || above || !std::isfinite(disk_[i].x) || !std::isfinite(disk_[i].z) ||
            !std::isfinite(disk_[i].vx) || !std::isfinite(disk_[i].vz)) {
            std::ostringstream message;
            message.precision(17);
            message << scene_.source << ": initial state: disk " << i << " at (x, z) = ("
                    << disk_[i].x << ", " << disk_[i].z << ") with velocity (" << disk_[i].vx
                    << ", " << disk_[i].vz << ") is outside the box: valid range z in [0.5, "
                    << (scene_.top_wall_height ? top_contact_height_
                                               : std::numeric_limits<double>::infinity())
                    << "], finite values";
            throw ConfigError(message.str());
        }
    }
}

void Engine::build_cells_and_queue(bool predict_all) {
    const auto n = static_cast<std::uint32_t>(disk_.size());
    if (options_.oracle)
        scan_queue_.reset(n);
    else if (options_.queue == QueueKind::calendar)
        calendar_queue_.reset(n);
    else
        heap_queue_.reset(n);
    if (lists()) {
        centre_.resize(n);
        lists_.reset(n);
        for (std::uint32_t i = 0; i < n; ++i) {
            centre_list(i);
            grid_.insert(i, cell_[i]);
        }
        for (std::uint32_t i = 0; i < n; ++i) find_neighbours(i, true);
    } else if (!options_.oracle) {
        for (std::uint32_t i = 0; i < n; ++i) grid_.insert(i, cell_[i]);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        if (predict_all)
            predict(i);
        else
            queue_update(i, event_[i].time);
    }
}

double Engine::height_at(std::uint32_t i, double dt) const {
    return height_after(disk_[i].z, disk_[i].vz, gravity_, dt);
}

// The multiple of the width nearest to dx. Nearly always 0: the branch avoids a libm call.
std::int32_t Engine::nearest_image_in_widths(double dx) const {
    if (dx > -0.5 * width_ && dx < 0.5 * width_) return 0;
    return static_cast<std::int32_t>(std::round(dx / width_));
}
double Engine::nearest_image(double dx) const {
    return width_ * static_cast<double>(nearest_image_in_widths(dx));
}

double Engine::minimum_image(double dx) const {
    if (dx > 0.5 * width_) return dx - width_ * std::round(dx / width_);
    if (dx < -0.5 * width_) return dx - width_ * std::round(dx / width_);
    return dx;
}

// Moves disk i's stored state to now. Called only where its velocity changes (collisions,
// walls, the gravity step): cell crossings and re-predictions leave the stored state alone, so
// the fast engine and the oracle do the same arithmetic and agree bit for bit as long as their
// event orders agree.
void Engine::advance(std::uint32_t i) {
    const double dt = now_ - disk_[i].time;
    if (dt != 0.0) {
        disk_[i].x += disk_[i].vx * dt;
        disk_[i].z = height_at(i, dt);
        disk_[i].vz = vertical_velocity_after(disk_[i].vz, gravity_, dt);
        disk_[i].time = now_;
    }
    if (disk_[i].x < 0.0 || disk_[i].x >= width_) {
        disk_[i].x -= width_ * std::floor(disk_[i].x / width_);
        if (disk_[i].x >= width_) disk_[i].x = 0.0;
    }
    disk_[i].wraps = 0;
}

void Engine::advance_to(double t) {
    // A target in the past would leave the state where it is and let the caller record the
    // present as if it were time t: an error of the caller, never to pass quietly.
    if (t < time()) {
        std::ostringstream message;
        message << "Engine::advance_to(t = " << t << "): the engine is already at t = " << time();
        throw std::logic_error(message.str());
    }
    for (;;) {
        const double target = t - time_offset_; // the clock may re-origin inside the loop
        double next_global = target;
        bool step_next = false;
        if (step_time_ && !gravity_step_done_ && *step_time_ <= target) {
            next_global = *step_time_;
            step_next = true;
        }
        const std::uint32_t i = queue_top();
        const double event_time = event_[i].time;
        if (event_time > next_global) {
            now_ = std::max(now_, next_global);
            if (step_next) {
                apply_gravity_step();
                continue;
            }
            break;
        }
        assert(event_time >= now_);
        now_ = event_time;
        process(i);
        // Only ever after an event, so that where it happens depends on the trajectory alone
        // (not on how the run is cut into advance_to calls or checkpoints).
        if (now_ > reorigin_threshold) reorigin_clock();
    }
}

void Engine::process(std::uint32_t i) {
    ++counts_.events;
    const Event event = event_[i];
    if (event.time == last_event_time_) {
        if (++same_time_events_ > 10 * static_cast<std::uint64_t>(disk_.size()) +
                                      static_cast<std::uint64_t>(scene_.watchdog_collisions)) {
            std::ostringstream message;
            message.precision(17);
            message << "stalled clock: at t = " << time() << ", after " << counts_.events
                    << " events, " << same_time_events_
                    << " events happened at the same time (last: disk " << i << ")";
            throw SimulationError(message.str());
        }
    } else {
        same_time_events_ = 0;
        last_event_time_ = event.time;
    }
    switch (event.kind) {
    case EventKind::pair:
        if (!current(event)) {
            ++counts_.invalidated;
            predict(i, EventKind::pair);
            return;
        }
        collide(i, event.partner);
        predict(i);
        predict(event.partner);
        return;
    case EventKind::bottom_wall:
        bottom_wall_contact(i);
        return;
    case EventKind::top_wall:
        top_wall_contact(i);
        return;
    case EventKind::cell_x_minus:
    case EventKind::cell_x_plus:
    case EventKind::cell_z_minus:
    case EventKind::cell_z_plus:
        cross_cell(i, event.kind);
        return;
    case EventKind::horizon:
        ++counts_.horizon;
        predict(i);
        return;
    case EventKind::shell_exit:
        rebuild_list(i);
        predict(i);
        return;
    case EventKind::none:
        predict(i);
        return;
    }
}

void Engine::collide(std::uint32_t i, std::uint32_t j) {
    advance(i);
    advance(j);
    const double dx = minimum_image(disk_[j].x - disk_[i].x), dz = disk_[j].z - disk_[i].z;
    const double dvx = disk_[j].vx - disk_[i].vx, dvz = disk_[j].vz - disk_[i].vz;
    double restitution = scene_.restitution;
    if (restitution < 1.0 && (now_ - last_collision_[i] < scene_.tc_model_time ||
                              now_ - last_collision_[j] < scene_.tc_model_time)) {
        restitution = 1.0; // TC model: the pair was already in rapid contact
        ++counts_.tc_firings;
    }
    const ImpulseResult impulse = collision_impulse(dx, dz, dvx, dvz, restitution);
    disk_[i].vx += impulse.dvx_i;
    disk_[i].vz += impulse.dvz_i;
    disk_[j].vx -= impulse.dvx_i;
    disk_[j].vz -= impulse.dvz_i;
    books_.dissipated_energy +=
        0.25 * (1.0 - restitution * restitution) * impulse.normal_speed * impulse.normal_speed;
    check_stall(i, j);
    last_collision_[i] = last_collision_[j] = now_;
    ++disk_[i].counter;
    ++disk_[j].counter;
    ++counts_.pair_collisions;
    if (log_) log_->push_back({EventKind::pair, std::min(i, j), std::max(i, j), time()});
}

void Engine::check_stall(std::uint32_t i, std::uint32_t j) {
    // Inelastic collapse: collision intervals shrink geometrically towards a finite time, so a
    // disk with many consecutive collisions, each very soon after the last, is stalling the
    // clock. Stop with a clear error rather than loop forever.
    for (const std::uint32_t k : {i, j}) {
        if (now_ - last_collision_[k] < scene_.watchdog_interval)
            ++rapid_collisions_[k];
        else
            rapid_collisions_[k] = 0;
        if (rapid_collisions_[k] > static_cast<std::uint64_t>(scene_.watchdog_collisions)) {
            std::ostringstream message;
            message.precision(17);
            message << "stalled clock (inelastic collapse?): at t = " << time() << ", after "
                    << counts_.events << " events, disk " << k << " (colliding with disk "
                    << (k == i ? j : i) << ") had " << rapid_collisions_[k]
                    << " consecutive collisions each within collapse.watchdog_interval = "
                    << scene_.watchdog_interval
                    << " of the last; enable the TC model (collapse.tc_model_time > 0)";
            throw SimulationError(message.str());
        }
    }
}

void Engine::bottom_wall_contact(std::uint32_t i) {
    advance(i);
    disk_[i].z = 0.5; // the contact height, up to the roundoff of the root
    const double incoming = disk_[i].vz;
    double outgoing = -incoming;
    if (scene_.bottom_wall == BottomWall::thermal) {
        const RandomStream random(scene_.seed, scene_.realization);
        const RandomBits bits = random.bits(Stream::thermal_wall, i, wall_draws_[i]++);
        outgoing = thermal_wall_speed(bits.word[0], scene_.wall_temperature);
    }
    disk_[i].vz = outgoing;
    books_.bottom_wall_momentum += outgoing - incoming;
    books_.bottom_wall_energy += 0.5 * (outgoing * outgoing - incoming * incoming);
    ++disk_[i].counter;
    ++counts_.bottom_wall_collisions;
    if (log_) log_->push_back({EventKind::bottom_wall, i, i, time()});
    predict(i);
}

void Engine::top_wall_contact(std::uint32_t i) {
    advance(i);
    disk_[i].z = top_contact_height_;
    books_.top_wall_momentum += -2.0 * disk_[i].vz;
    disk_[i].vz = -disk_[i].vz;
    ++disk_[i].counter;
    ++counts_.top_wall_collisions;
    if (log_) log_->push_back({EventKind::top_wall, i, i, time()});
    predict(i);
}

void Engine::cross_cell(std::uint32_t i, EventKind kind) {
    const std::uint32_t old_cell = cell_[i];
    std::uint32_t column = grid_.column_of(old_cell), row = grid_.row_of(old_cell);
    const std::uint32_t columns = grid_.columns();
    switch (kind) {
    case EventKind::cell_x_plus:
        if (column + 1 == columns) ++disk_[i].wraps;
        column = column + 1 == columns ? 0 : column + 1;
        break;
    case EventKind::cell_x_minus:
        if (column == 0) --disk_[i].wraps;
        column = column == 0 ? columns - 1 : column - 1;
        break;
    case EventKind::cell_z_plus:
        ++row;
        break;
    default:
        --row;
        break;
    }
    cell_[i] = grid_.cell(column, row);
    grid_.remove(i, old_cell);
    grid_.insert(i, cell_[i]);
    ++counts_.cell_crossings;
    predict(i, kind);
}

[[gnu::always_inline]] inline void Engine::offer(EarliestPairs& pairs, const Event& e) {
    auto earlier = [](const Event& a, const Event& b) {
        return a.time < b.time || (a.time == b.time && a.partner < b.partner);
    };
    if (earlier(e, pairs.first)) {
        pairs.second = pairs.first;
        pairs.first = e;
    } else if (earlier(e, pairs.second)) {
        pairs.second = e;
    }
}

// Disk j as a partner of the predicted disk: its contact time, offered to `pairs`. The periodic
// image is the multiple of the width nearest to the disks' x distance now; neighbours in the cell
// grid have it from how often each crossed the periodic edge since its stored state
// (Disk::wraps) and which side column they are in: the same integer, so the same double, as
// nearest_image() of the distance, without computing the distance.
[[gnu::always_inline]] inline void Engine::offer_partner(const Predicting& d, std::uint32_t j,
                                                         std::int32_t image_in_widths,
                                                         EarliestPairs& pairs) const {
    const Disk& dj = disk_[j];
    const double image = width_ * static_cast<double>(image_in_widths + dj.wraps);
    assert(image == nearest_image(dj.x + dj.vx * (now_ - dj.time) - d.x_now));
    // Both disks at the later of their local times. One of the two shifts is exactly 0, and
    // x + v * 0, z + 0 * (...) and vz - g * 0 are exact: the same numbers as moving only the
    // earlier disk, without a branch that mispredicts half the time.
    const double reference = std::max(d.time, dj.time);
    const double back_i = reference - d.time, back_j = reference - dj.time;
    const double dx = (dj.x + dj.vx * back_j) - (d.x + d.vx * back_i) - image;
    double dz, dvz;
    if (gravity_ == 0.0) { // the same numbers as below with g = 0, in fewer operations
        dz = (dj.z + dj.vz * back_j) - (d.z + d.vz * back_i);
        dvz = dj.vz - d.vz;
    } else {
        dz = height_at(j, back_j) - height_after(d.z, d.vz, gravity_, back_i);
        dvz = vertical_velocity_after(dj.vz, gravity_, back_j) -
              vertical_velocity_after(d.vz, gravity_, back_i);
    }
    const double tau = pair_contact_time(dx, dz, dj.vx - d.vx, dvz, sigma_);
    if (tau == never) return;
    offer(pairs, {std::max(now_, reference + tau), dj.counter, j, EventKind::pair});
}

// Disk j as a partner at the periodic image nearest to the two disks' x distance now (the
// oracle's and the lists' partners, which carry no cell column to give it).
[[gnu::always_inline]] inline void
Engine::offer_at_nearest_image(const Predicting& d, std::uint32_t j, EarliestPairs& pairs) const {
    const double raw_now = disk_[j].x + disk_[j].vx * (now_ - disk_[j].time) - d.x_now;
    offer_partner(d, j, nearest_image_in_widths(raw_now) - disk_[j].wraps, pairs);
}

// The oracle: every other disk, at its nearest image. A disk's own motion between predictions
// is bounded by `reach` (its horizon event), so between two checks of a pair the relative x
// displacement stays below width/2 - sigma and only the image nearest at the check can come
// into contact.
[[gnu::always_inline]] inline std::uint32_t Engine::search_all_pairs(const Predicting& d,
                                                                     EarliestPairs& pairs) const {
    for (std::uint32_t j = 0; j < disk_.size(); ++j)
        if (j != d.i) offer_at_nearest_image(d, j, pairs);
    return static_cast<std::uint32_t>(disk_.size()) - 1;
}

// The oracle's events other than pairs: both walls, and the horizon of its all-pairs search.
[[gnu::always_inline]] inline Event
Engine::oracle_wall_and_horizon_events(const Predicting& d) const {
    Event other{never, 0, d.i, EventKind::none};
    consider_walls(d, true, true, other);
    const double reach = 0.45 * (0.5 * width_ - sigma_);
    if (d.vx != 0.0) consider(now_ + reach / std::fabs(d.vx), EventKind::horizon, other);
    return other;
}

// The wall contacts of the predicted disk (those asked for) into `other` (the earliest wins;
// a tie keeps the first considered).
[[gnu::always_inline]] inline void Engine::consider_walls(const Predicting& d, bool bottom,
                                                          bool top, Event& other) const {
    if (bottom)
        consider(std::max(now_, d.time + fall_time(d.z - 0.5, d.vz, gravity_)),
                 EventKind::bottom_wall, other);
    if (top && scene_.top_wall_height)
        consider(std::max(now_, d.time + rise_time(top_contact_height_ - d.z, d.vz, gravity_)),
                 EventKind::top_wall, other);
}

[[gnu::always_inline]] inline Engine::CellPlace Engine::cell_place(std::uint32_t i) const {
    CellPlace p;
    const std::uint32_t cell = cell_[i];
    p.column = grid_.column_of(cell);
    p.row = grid_.row_of(cell);
    const std::uint32_t columns = grid_.columns();
    p.left = p.column == 0 ? columns - 1 : p.column - 1;
    p.right = p.column + 1 == columns ? 0 : p.column + 1;
    // Each column's periodic image for this disk, once per prediction: the left column of
    // column 0 is the last one, one width further on (and mirrored on the right).
    const std::int32_t own_wraps = disk_[i].wraps;
    p.image_left = (p.column == 0 ? 1 : 0) - own_wraps;
    p.image_centre = -own_wraps;
    p.image_right = (p.column + 1 == columns ? -1 : 0) - own_wraps;
    return p;
}

// The cell engine's events other than pairs: the walls its row can reach and its cell exits.
[[gnu::always_inline]] inline Event Engine::wall_and_cell_exit_events(const Predicting& d,
                                                                      const CellPlace& p) const {
    Event other{never, 0, d.i, EventKind::none};
    const std::uint32_t rows = grid_.rows();
    const double w = grid_.cell_width(), h = grid_.cell_height();
    // A wall whose contact height is half a diameter or more beyond the row's edge is reached
    // only after the disk has left the row, whose crossing predicts afresh: its time could
    // never be the earliest, so it is not computed (most rows of a column).
    consider_walls(d, p.row * h < 0.5 + 0.5 * sigma_,
                   p.row + 1 == rows || (p.row + 1) * h > top_contact_height_ - 0.5 * sigma_,
                   other);
    // Cell exits only decide cell membership, so they are computed from now.
    const double age = now_ - d.time;
    double offset = d.x_now - p.column * w; // position within the column, periodic
    offset -= nearest_image(offset);
    const double z_now = height_at(d.i, age);
    const double vz_now = vertical_velocity_after(d.vz, gravity_, age);
    consider(now_ + linear_exit_time(offset, d.vx, 0.0, w),
             d.vx > 0.0 ? EventKind::cell_x_plus : EventKind::cell_x_minus, other);
    if (p.row + 1 < rows)
        consider(now_ + rise_time((p.row + 1) * h - z_now, vz_now, gravity_),
                 EventKind::cell_z_plus, other);
    if (p.row > 0)
        consider(now_ + fall_time(z_now - p.row * h, vz_now, gravity_), EventKind::cell_z_minus,
                 other);
    return other;
}

// Every disk in cell (c, r) but the predicted one, at the column's image. Returns how many
// (the partner checks; counted in a register: counting into `pairs` cost ~2% at 0.5).
[[gnu::always_inline]] inline std::uint32_t Engine::scan_cell(const Predicting& d, std::uint32_t c,
                                                              std::uint32_t r,
                                                              std::int32_t image_in_widths,
                                                              EarliestPairs& pairs) const {
    std::uint32_t checked = 0;
    for (std::uint32_t j = grid_.first(grid_.cell(c, r)); j != CellGrid::none; j = grid_.next(j))
        if (j != d.i) {
            offer_partner(d, j, image_in_widths, pairs);
            ++checked;
        }
    return checked;
}

[[gnu::always_inline]] inline std::uint32_t Engine::scan_row(const Predicting& d,
                                                             const CellPlace& p, std::uint32_t r,
                                                             EarliestPairs& pairs) const {
    return scan_cell(d, p.left, r, p.image_left, pairs) +
           scan_cell(d, p.column, r, p.image_centre, pairs) +
           scan_cell(d, p.right, r, p.image_right, pairs);
}

// The two pairs kept from the last full search, a stale one (its partner has moved since)
// replaced by the lower bound the runner-up carries.
[[gnu::always_inline]] inline Engine::EarliestPairs Engine::kept_candidates(std::uint32_t i) const {
    const Event &best = candidate_[i], &next = runner_up_[i];
    const Event bound{next.time, 0, i, EventKind::none};
    if (best.kind == EventKind::pair && !current(best))
        return {current(next) ? next : bound, bound};
    return {best, current(next) ? next : bound};
}

// The cell search. A full one (reason none) scans the 3 x 3 cells around the disk. After a
// cell crossing only the cells that came into reach are new: the pairs kept from the last
// search are reused (kept_candidates). The order of the scans does not matter: offer() keeps
// the two earliest by a total order (time, then partner), and each neighbour sits in one cell.
[[gnu::always_inline]] inline std::uint32_t Engine::search_cells(const Predicting& d,
                                                                 const CellPlace& p,
                                                                 EventKind reason,
                                                                 EarliestPairs& pairs) const {
    const std::uint32_t rows = grid_.rows();
    const std::uint32_t row_low = p.row > 0 ? p.row - 1 : 0;
    const std::uint32_t row_high = p.row + 1 < rows ? p.row + 1 : p.row;
    std::uint32_t checked = 0;
    if (reason == EventKind::none) {
        for (std::uint32_t r = row_low; r <= row_high; ++r) checked += scan_row(d, p, r, pairs);
        return checked;
    }
    pairs = kept_candidates(d.i);
    switch (reason) {
    case EventKind::cell_x_plus:
    case EventKind::cell_x_minus: {
        const bool to_right = reason == EventKind::cell_x_plus;
        for (std::uint32_t r = row_low; r <= row_high; ++r)
            checked += scan_cell(d, to_right ? p.right : p.left, r,
                                 to_right ? p.image_right : p.image_left, pairs);
        break;
    }
    case EventKind::cell_z_plus:
    case EventKind::cell_z_minus: {
        const bool up = reason == EventKind::cell_z_plus;
        if (up ? p.row + 1 < rows : p.row > 0)
            checked = scan_row(d, p, up ? p.row + 1 : p.row - 1, pairs);
        break;
    }
    default: // an invalidated pair: no new neighbours
        break;
    }
    return checked;
}

// Event times that matter for the physics (pairs, walls) are computed from the disks' stored
// states at their local times, not from "now": the result then does not depend on when the
// prediction is made (cell crossing, invalidation, horizon), only on the two trajectories.
// A root that roundoff places before now is clamped to now (collide now).
//
// A full search (reason none: this disk's velocity changed, or a bound was reached) checks
// every neighbour and keeps the two earliest pairs (candidate_, runner_up_). Otherwise
// (reason: a cell crossing, or the pair event was invalidated) only the strip of cells that
// just became adjacent is searched, if any, and the pairs found before are reused: a partner
// whose velocity changed since re-predicted itself then (fully), checking this disk if it was
// a neighbour, so that pair is held by the partner; a disk that became a neighbour since was
// checked by whichever of the two crossed (it scans the cells that became adjacent). The
// pairs left are with unchanged partners, whose times are the ones found before. Past a stale
// pair only a lower bound on the next one is known: an event of kind none at that time, which
// makes a full search when it is reached.
//
// The next event of disk i: the earliest of its pair events and its wall, cell-exit or
// horizon events (a tie goes to the latter: a fixed order), queued at its time.
void Engine::predict(std::uint32_t i, EventKind reason) {
    const Disk& di = disk_[i];
    const Predicting d{i, di.time, di.x, di.z, di.vx, di.vz, di.x + di.vx * (now_ - di.time)};
    EarliestPairs pairs{{never, 0, i, EventKind::none}, {never, 0, i, EventKind::none}};
    Event other;
    std::uint32_t checked = 0;
    if (options_.oracle) {
        other = oracle_wall_and_horizon_events(d);
        checked = search_all_pairs(d, pairs);
    } else if (lists()) {
        other = list_events(d, reason, pairs);
        checked = reason == EventKind::pair ? 0 : static_cast<std::uint32_t>(lists_.of(i).size());
    } else {
        const CellPlace place = cell_place(i);
        other = wall_and_cell_exit_events(d, place);
        checked = search_cells(d, place, reason, pairs);
    }
    candidate_[i] = pairs.first;
    runner_up_[i] = pairs.second;
    search_counts_.partner_checks += checked;
    const Event& best = pairs.first.time < other.time ? pairs.first : other;
    assert(best.time >= now_);
    event_[i] = best;
    queue_update(i, best.time);
}

void Engine::apply_gravity_step() {
    // All trajectories change at once: bring every disk to now, then predict afresh.
    const auto n = static_cast<std::uint32_t>(disk_.size());
    for (std::uint32_t i = 0; i < n; ++i) advance(i);
    const double old_gravity = gravity_;
    gravity_ += scene_.gravity_step->delta;
    books_.gravity_impulse_offset += static_cast<double>(n) * (gravity_ - old_gravity) * time();
    gravity_step_done_ = true;
    for (std::uint32_t i = 0; i < n; ++i) ++disk_[i].counter;
    for (std::uint32_t i = 0; i < n; ++i) predict(i);
}

void Engine::reorigin_clock() {
    // An integer shift keeps time_offset_ an exact integer (no rounding accumulates in it),
    // and subtracting it from times near now is exact (Sterbenz).
    const double shift = std::floor(now_);
    for (std::size_t i = 0; i < disk_.size(); ++i) {
        disk_[i].time -= shift;
        last_collision_[i] -= shift;
        event_[i].time -= shift;
        candidate_[i].time -= shift;
        runner_up_[i].time -= shift;
    }
    now_ -= shift;
    last_event_time_ -= shift;
    time_offset_ += shift;
    if (step_time_) *step_time_ -= shift;
    for (std::uint32_t i = 0; i < disk_.size(); ++i) queue_update(i, event_[i].time);
}

double Engine::gravity_impulse() const {
    return -static_cast<double>(disk_.size()) * gravity_ * time() + books_.gravity_impulse_offset;
}

SystemSample Engine::sample() const {
    double z_sum = 0.0, vz_sum = 0.0, kx_sum = 0.0, kz_sum = 0.0;
    for_each_disk([&](double, double z, double vx, double vz) {
        z_sum += z;
        vz_sum += vz;
        kx_sum += vx * vx;
        kz_sum += vz * vz;
    });
    const double n = static_cast<double>(disk_.size());
    const double kx = 0.5 * kx_sum / n, kz = 0.5 * kz_sum / n;
    return {time(), z_sum / n, vz_sum / n, kx + kz, kx, kz};
}

double Engine::min_gap_all_pairs() const {
    std::vector<double> x(disk_.size()), z(disk_.size());
    std::size_t k = 0;
    for_each_disk([&](double xi, double zi, double, double) {
        x[k] = xi;
        z[k++] = zi;
    });
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < x.size(); ++i)
        for (std::size_t j = i + 1; j < x.size(); ++j) {
            const double dx = minimum_image(x[j] - x[i]), dz = z[j] - z[i];
            gap = std::min(gap, std::sqrt(dx * dx + dz * dz) - sigma_);
        }
    return gap;
}

double Engine::min_gap_neighbours() const {
    // Disks binned into unit cells (sorted by cell key); only pairs in adjacent cells can be
    // closer than one diameter, so the result equals min_gap_all_pairs() whenever that is < 0.
    const auto n = disk_.size();
    const auto columns = static_cast<std::int64_t>(std::floor(width_));
    const double cell_width = width_ / static_cast<double>(columns);
    std::vector<double> x(n), z(n);
    std::size_t k = 0;
    for_each_disk([&](double xi, double zi, double, double) {
        x[k] = xi - width_ * std::floor(xi / width_);
        z[k++] = zi;
    });
    std::vector<std::pair<std::int64_t, std::uint32_t>> keyed(n);
    auto key_of = [&](std::int64_t column, std::int64_t row) { return row * columns + column; };
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto column =
            std::min<std::int64_t>(columns - 1, static_cast<std::int64_t>(x[i] / cell_width));
        keyed[i] = {key_of(column, static_cast<std::int64_t>(std::floor(z[i]))), i};
    }
    std::sort(keyed.begin(), keyed.end());
    double gap = std::numeric_limits<double>::infinity();
    for (const auto& [key, i] : keyed) {
        const std::int64_t row = key / columns, column = key % columns;
        for (std::int64_t dr = -1; dr <= 1; ++dr)
            for (std::int64_t dc = -1; dc <= 1; ++dc) {
                const std::int64_t c = (column + dc + columns) % columns,
                                   neighbour = key_of(c, row + dr);
                auto it = std::lower_bound(keyed.begin(), keyed.end(), std::pair{neighbour, 0u});
                for (; it != keyed.end() && it->first == neighbour; ++it) {
                    if (it->second <= i) continue;
                    const double dx = minimum_image(x[it->second] - x[i]),
                                 dz = z[it->second] - z[i];
                    gap = std::min(gap, std::sqrt(dx * dx + dz * dz) - sigma_);
                }
            }
    }
    return gap;
}

std::size_t Engine::memory_bytes() const {
    const std::size_t n = disk_.size();
    const std::size_t per_disk = sizeof(Disk) + sizeof(double) + 2 * sizeof(std::uint64_t) +
                                 sizeof(std::uint32_t) + 3 * sizeof(Event) +
                                 2 * sizeof(std::uint32_t) /* cell links */;
    const std::size_t queue = options_.queue == QueueKind::calendar
                                  ? calendar_queue_.memory_bytes()
                                  : n * (sizeof(double) + 2 * sizeof(std::uint32_t));
    return n * per_disk + grid_.memory_bytes() + queue + centre_.capacity() * sizeof(Centre) +
           lists_.memory_bytes();
}

EngineState Engine::state() const {
    if (lists()) throw std::logic_error("Engine::state(): the neighbour-list engine has no state");
    EngineState s;
    for (const Disk& d : disk_) {
        s.x.push_back(d.x);
        s.z.push_back(d.z);
        s.vx.push_back(d.vx);
        s.vz.push_back(d.vz);
        s.local_time.push_back(d.time);
        s.counter.push_back(d.counter);
    }
    s.last_collision = last_collision_;
    s.wall_draws = wall_draws_;
    s.rapid_collisions = rapid_collisions_;
    s.cell = cell_;
    s.event = event_;
    s.candidate = candidate_;
    s.runner_up = runner_up_;
    s.now = now_;
    s.time_offset = time_offset_;
    s.gravity = gravity_;
    s.last_event_time = last_event_time_;
    s.gravity_step_done = gravity_step_done_;
    s.same_time_events = same_time_events_;
    s.counts = counts_;
    s.books = books_;
    return s;
}

// The list engine's own steps, at the end of the file: placed among the cell engine's hot
// functions they shifted its code and measured it 2-3% slower (interleaved bench_events).

// The list engine: disk i's shell centred where it is now, in the cell of that point.
void Engine::centre_list(std::uint32_t i) {
    const double age = now_ - disk_[i].time;
    double x = disk_[i].x + disk_[i].vx * age;
    x -= width_ * std::floor(x / width_);
    if (x >= width_) x = 0.0;
    centre_[i] = {x, height_at(i, age)};
    cell_[i] = grid_.locate(centre_[i].x, centre_[i].z);
}

// Every disk whose centre is within the list radius of disk i's goes on i's list and i on
// its (cells at least that size: the 3 x 3 around i's centre hold them all). later_only: only
// disks after i, so that the initial build adds each pair once.
void Engine::find_neighbours(std::uint32_t i, bool later_only) {
    const CellPlace p = cell_place(i);
    const std::uint32_t row_low = p.row > 0 ? p.row - 1 : 0;
    const std::uint32_t row_high = p.row + 1 < grid_.rows() ? p.row + 1 : p.row;
    const Centre ci = centre_[i];
    for (std::uint32_t r = row_low; r <= row_high; ++r)
        for (const std::uint32_t c : {p.left, p.column, p.right})
            for (std::uint32_t j = grid_.first(grid_.cell(c, r)); j != CellGrid::none;
                 j = grid_.next(j)) {
                if (j == i || (later_only && j < i)) continue;
                const double dx = minimum_image(centre_[j].x - ci.x), dz = centre_[j].z - ci.z;
                if (dx * dx + dz * dz < list_radius_ * list_radius_) lists_.add_pair(i, j);
            }
}

[[gnu::noinline]] void Engine::rebuild_list(std::uint32_t i) {
    lists_.remove_disk(i);
    grid_.remove(i, cell_[i]);
    centre_list(i);
    grid_.insert(i, cell_[i]);
    find_neighbours(i, false);
    ++search_counts_.shell_exits;
}

// The list engine: every disk on i's list, at its nearest image (the only one in reach: the
// lists' centres are within sigma + shell, at most a third of the width).
void Engine::search_list(const Predicting& d, EarliestPairs& pairs) const {
    for (const std::uint32_t j : lists_.of(d.i)) offer_at_nearest_image(d, j, pairs);
}

// The list engine's events other than pairs: the walls its shell can reach and its shell exit
// (computed from now, like cell exits: it only decides when the list is rebuilt).
Event Engine::wall_and_shell_exit_events(const Predicting& d) const {
    Event other{never, 0, d.i, EventKind::none};
    const Centre c = centre_[d.i];
    // 0.35 < 1/(2 sqrt 2): two disks each within a square of this half-width around its centre
    // are less than sigma + shell apart in centres when they touch, with 1% to spare for the
    // roundoff of the exit times.
    const double h = 0.35 * shell_;
    // A wall more than the shell's half-width beyond the shell (the square's; the circle's
    // radius, used without gravity, is less than twice that) is reached only after the
    // disk has left the shell: its time could never be the earliest.
    const bool bottom = c.z - 2.0 * h<0.5, top = c.z + 2.0 * h> top_contact_height_;
    consider_walls(d, bottom, top, other);
    const double age = now_ - d.time;
    double offset = d.x_now - c.x;
    offset -= nearest_image(offset);
    const double z_now = height_at(d.i, age);
    const double vz_now = vertical_velocity_after(d.vz, gravity_, age);
    if (gravity_ == 0.0) { // straight flights: the circle of radius 0.495 shell, a quadratic
        consider(now_ + circle_exit_time(offset, z_now - c.z, d.vx, vz_now, 0.495 * shell_),
                 EventKind::shell_exit, other);
        return other;
    }
    consider(now_ + linear_exit_time(offset, d.vx, -h, h), EventKind::shell_exit, other);
    consider(now_ + rise_time(c.z + h - z_now, vz_now, gravity_), EventKind::shell_exit, other);
    consider(now_ + fall_time(z_now - (c.z - h), vz_now, gravity_), EventKind::shell_exit, other);
    return other;
}

// The list engine's prediction, out of line (the cell engine's predict() stays as small as it
// was). An invalidated pair reuses the kept pairs, as in the cell
// search: a disk that came onto the list since was checked against this one when it built its
// own list.
[[gnu::noinline]] Event Engine::list_events(const Predicting& d, EventKind reason,
                                            EarliestPairs& pairs) const {
    if (reason == EventKind::pair)
        pairs = kept_candidates(d.i);
    else
        search_list(d, pairs);
    return wall_and_shell_exit_events(d);
}

} // namespace gfdr
