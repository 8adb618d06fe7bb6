// Scene parsing and validation: the one place where a scene's fields get their ranges.
#include "scene.hpp"

#include "errors.hpp"
#include "henderson_eos.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace gfdr {
namespace {

// The shortest text that reads back to the same double: a value as the user wrote it (0.95,
// not 0.94999999999999996), in fixed notation unless very large or small.
std::string format_number(double value) {
    char text[64];
    const double size = std::fabs(value);
    const auto format = (size == 0.0 || (size >= 1e-4 && size < 1e15)) ? std::chars_format::fixed
                                                                       : std::chars_format::general;
    const char* const end = std::to_chars(text, text + sizeof text, value, format).ptr;
    return {text, static_cast<std::size_t>(end - text)};
}

std::string describe(const toml::node& node) {
    std::ostringstream out;
    if (node.is_string())
        out << '"' << node.as_string()->get() << '"';
    else if (node.is_table())
        out << "(a table)";
    else if (node.is_array())
        out << "(an array)";
    else if (node.is_integer())
        out << node.as_integer()->get();
    else if (auto d = node.value<double>())
        out << format_number(*d);
    else if (auto b = node.value<bool>())
        out << (*b ? "true" : "false");
    else
        out << "(a date or time)";
    return out.str();
}

// Reads fields of one scene, remembering every problem (one line each) and every key it knows.
class SceneReader {
  public:
    SceneReader(const toml::table& root, std::string source)
        : root_(root), source_(std::move(source)) {}

    void fail(const std::string& field, const std::string& value, const std::string& expected) {
        problems_.push_back(source_ + ": " + field + " = " + value + ": " + expected);
    }

    const toml::node* find(const std::string& table, const std::string& key) {
        known_[table].insert(key);
        const toml::node* section = root_.get(table);
        if (!section || !section->is_table()) return nullptr;
        return section->as_table()->get(key);
    }

    // A finite number in [low, high] (open ends where asked).
    // `valid` replaces the range in messages where the valid set is not one interval.
    void number(const std::string& table, const std::string& key, double& target, double low,
                double high, bool low_open = false, bool high_open = false,
                const char* valid = nullptr) {
        const toml::node* node = find(table, key);
        if (!node) return;
        const std::string field = table + "." + key;
        std::optional<double> value = node->value<double>();
        if (!value || node->is_boolean() || node->is_string()) {
            fail(field, describe(*node),
                 "expected a number" + (valid ? " " + std::string(valid)
                                              : range_text(low, high, low_open, high_open)));
            return;
        }
        const double v = *value;
        const bool below = low_open ? !(v > low) : !(v >= low);
        const bool above = high_open ? !(v < high) : !(v <= high);
        if (!std::isfinite(v) || below || above) {
            fail(field, format_number(v),
                 "valid range" + (valid ? " " + std::string(valid)
                                        : range_text(low, high, low_open, high_open)));
            return;
        }
        target = v;
    }

    template <class Integer>
    void integer(const std::string& table, const std::string& key, Integer& target,
                 std::int64_t low, std::int64_t high) {
        const toml::node* node = find(table, key);
        if (!node) return;
        const std::string field = table + "." + key;
        const std::string range = " [" + std::to_string(low) + ", " + std::to_string(high) + "]";
        if (!node->is_integer()) {
            fail(field, describe(*node), "expected an integer in" + range);
            return;
        }
        const std::int64_t v = node->as_integer()->get();
        if (v < low || v > high) {
            fail(field, std::to_string(v), "valid range" + range);
            return;
        }
        target = static_cast<Integer>(v);
    }

    std::optional<std::string> text(const std::string& table, const std::string& key) {
        const toml::node* node = find(table, key);
        if (!node) return std::nullopt;
        if (!node->is_string()) {
            fail(table + "." + key, describe(*node), "expected a string");
            return std::nullopt;
        }
        return node->as_string()->get();
    }

    bool has_table(const std::string& table) {
        known_[table];
        const toml::node* node = root_.get(table);
        return node && node->is_table();
    }

    void reject_unknown_keys() {
        for (const auto& [name, node] : root_) {
            const std::string table(name.str());
            auto known = known_.find(table);
            if (known == known_.end()) {
                fail(table, describe(node),
                     "unknown table (known: system, initial, run, "
                     "gravity_step, collapse, numerics)");
                continue;
            }
            if (!node.is_table()) {
                fail(table, describe(node), "expected a table [" + table + "]");
                continue;
            }
            for (const auto& [key, value] : *node.as_table()) {
                if (!known->second.count(std::string(key.str())))
                    fail(table + "." + std::string(key.str()), describe(value), "unknown key");
            }
        }
    }

    void throw_if_problems() const {
        if (problems_.empty()) return;
        std::string message;
        for (const auto& line : problems_) message += (message.empty() ? "" : "\n") + line;
        throw ConfigError(message);
    }

  private:
    static std::string range_text(double low, double high, bool low_open, bool high_open) {
        return std::string(" ") + (low_open ? "(" : "[") + format_number(low) + ", " +
               format_number(high) + (high_open ? ")" : "]");
    }

    const toml::table& root_;
    std::string source_;
    std::vector<std::string> problems_;
    std::map<std::string, std::set<std::string>> known_;
};

void apply_override(toml::table& root, const SceneOverride& change, const std::string& source) {
    const auto dot = change.key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == change.key.size())
        throw ConfigError(source + ": --set " + change.key + "=" + change.value +
                          ": expected TABLE.KEY=VALUE, e.g. system.restitution=0.99");
    const std::string table = change.key.substr(0, dot), key = change.key.substr(dot + 1);
    toml::table parsed;
    try {
        parsed = toml::parse("value = " + change.value);
    } catch (const toml::parse_error&) {
        // A bare word is taken as a string (bottom_wall=elastic).
        parsed = toml::table{{"value", change.value}};
    }
    if (!root.contains(table)) root.insert(table, toml::table{});
    toml::table* section = root[table].as_table();
    if (!section)
        throw ConfigError(source + ": --set " + change.key + ": " + table + " is not a table");
    section->insert_or_assign(key, *parsed.get("value"));
}

} // namespace

SceneOverride parse_override(const std::string& assignment) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos)
        throw ConfigError("--set " + assignment + ": expected TABLE.KEY=VALUE");
    return {assignment.substr(0, equals), assignment.substr(equals + 1)};
}

double initial_band_top(const Scene& scene) {
    if (scene.top_wall_height) return *scene.top_wall_height - 0.5;
    const double disk_area = std::numbers::pi / 4.0;
    return 0.5 + scene.particles * disk_area / (scene.width * scene.initial_area_fraction);
}

namespace {

// p = n k_B T Z(phi), n = 4 phi/pi.
double hard_disk_pressure(double area_fraction, double temperature) {
    return 4.0 / std::numbers::pi * area_fraction * temperature *
           henderson_compressibility(area_fraction);
}

// Hydrostatic column (dp = -n m g dz, m = 1) of N/L disks per unit width: the wall carries
// p0 = N g / L, and the disk-weighted mean of phi is (1/p0) * integral of phi dp over [0, p0]
// = phi0 - (1/p0) * integral of p(phi) dphi over [0, phi0], phi0 the area fraction at the wall.
double column_mean_area_fraction(const Scene& scene, double temperature) {
    const double wall_pressure = scene.particles * scene.gravity / scene.width;
    double low = 0.0, high = 0.9; // p(phi) is increasing; the fluid stays below 0.9
    for (int step = 0; step < 60; ++step) {
        const double middle = 0.5 * (low + high);
        (hard_disk_pressure(middle, temperature) < wall_pressure ? low : high) = middle;
    }
    const double wall_fraction = low;
    constexpr int intervals = 64; // Simpson's rule: p(phi) is smooth below 0.9
    const double h = wall_fraction / intervals;
    double integral = 0.0;
    for (int k = 0; k <= intervals; ++k) {
        const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        integral += weight * hard_disk_pressure(k * h, temperature);
    }
    integral *= h / 3.0;
    return wall_fraction - integral / wall_pressure;
}

// An open column on a thermal wall is heated from below and cooled by its collisions. Its
// granular temperature is estimated as the wall temperature times the fit of the paper's
// Fig. 2 (Wakou & Isobe: kinetic energy per disk 1.04 Lambda^-1.48 k_B T0, fitted at
// g = 1e-3; K depends weakly on g), never above T0 (r -> 1 is equilibrium). The estimate only
// chooses cells (cell_size_for); a wrong one costs speed, never correctness.
bool heated_open_column(const Scene& scene) {
    return scene.gravity > 0.0 && !scene.top_wall_height &&
           scene.bottom_wall == BottomWall::thermal;
}
// Lambda = (sqrt(pi)/2) N_z (1 - r^2)^(1/2), N_z = N sigma / L the disks per unit width: the
// paper's measure of inelasticity; above ~1 the column is denser on top (density inversion).
double inelasticity_parameter(const Scene& scene) {
    const double layers = scene.particles / scene.width;
    return 0.5 * std::sqrt(std::numbers::pi) * layers *
           std::sqrt(1.0 - scene.restitution * scene.restitution);
}
double column_temperature(const Scene& scene) {
    if (scene.restitution >= 1.0 || !heated_open_column(scene)) return scene.wall_temperature;
    return scene.wall_temperature *
           std::min(1.0, 1.04 * std::pow(inelasticity_parameter(scene), -1.48));
}
// Up to this Lambda a heated column's cells follow its estimated area fraction (at
// column_temperature); beyond it the column gathers into a dense cluster that the estimate
// misses, whatever its height, and keeps cells of 1 sigma. bench_events measures the rule on
// columns either side of the cut (paper_r0.999_g1e-3, paper_r0.998_g1e-3: Lambda 1.98, 2.80;
// paper_r0.996_g5e-4: 3.96; paper_r0.992_g5e-4: 5.59); docs/performance.md.
constexpr double coarse_cells_max_inelasticity = 3.0;

} // namespace

double expected_area_fraction(const Scene& scene) {
    const double disk_area = std::numbers::pi / 4.0;
    const double box = scene.top_wall_height
                           ? scene.particles * disk_area / (scene.width * *scene.top_wall_height)
                           : 0.0;
    // Gravity only packs a closed box more: take the denser of the two.
    return scene.gravity > 0.0
               ? std::max(box, column_mean_area_fraction(scene, column_temperature(scene)))
               : box;
}

// Cells across the width the cell list needs: with 4 or more, every disk of a 3x3 block is
// within half the width, so the nearest periodic image is the one that can touch.
constexpr double min_cells_across = 4.0;

double cell_size_for(const Scene& scene) {
    if (scene.cell_size > 0.0) return scene.cell_size;
    // Inelastic scenes get 1 unless heated open columns (column_temperature) that do not
    // cluster: without heat they cool and pack without bound, and a clustered column is far
    // denser than its estimate (the paper's r = 0.99: 0.17 estimated, 0.34 measured).
    if (scene.restitution < 1.0 && (!heated_open_column(scene) ||
                                    inelasticity_parameter(scene) > coarse_cells_max_inelasticity))
        return 1.0;
    const double area_fraction = expected_area_fraction(scene);
    if (area_fraction < automatic_coarse_cell_threshold && scene.width >= min_cells_across * 2.0)
        return 2.0;
    if (area_fraction < automatic_cell_threshold && scene.width >= min_cells_across * 1.5)
        return 1.5;
    return 1.0;
}

namespace {

toml::table parse_toml(const std::string& toml_text, const std::string& source) {
    toml::table root;
    try {
        root = toml::parse(toml_text, source);
    } catch (const toml::parse_error& error) {
        const auto& where = error.source().begin;
        throw ConfigError(source + ":" + std::to_string(where.line) + ":" +
                          std::to_string(where.column) +
                          ": malformed TOML: " + std::string(error.description()));
    }
    return root;
}

void read_system(SceneReader& read, Scene& scene) {
    read.integer("system", "particles", scene.particles, 1, 10'000'000);
    read.number("system", "width", scene.width, 4.0, 1e7);
    read.number("system", "gravity", scene.gravity, 0.0, 1e3);
    read.number("system", "restitution", scene.restitution, 0.0, 1.0, true, false);
    read.number("system", "wall_temperature", scene.wall_temperature, 0.0, 1e6, true, false);
    if (auto wall = read.text("system", "bottom_wall")) {
        if (*wall == "thermal")
            scene.bottom_wall = BottomWall::thermal;
        else if (*wall == "elastic")
            scene.bottom_wall = BottomWall::elastic;
        else
            read.fail("system.bottom_wall", '"' + *wall + '"',
                      "expected \"thermal\" or \"elastic\"");
    }
    double top = 0.0;
    if (read.find("system", "top_wall_height")) {
        read.number("system", "top_wall_height", top, 1.0, 1e9, true, false);
        if (top > 1.0) scene.top_wall_height = top;
    }
}

void read_initial_and_run(SceneReader& read, Scene& scene) {
    read.number("initial", "area_fraction", scene.initial_area_fraction, 0.0, 0.7, true, false);
    if (auto path = read.text("initial", "checkpoint")) scene.initial_checkpoint = *path;

    read.number("run", "equilibration", scene.equilibration, 0.0, 1e10);
    read.number("run", "duration", scene.duration, 0.0, 1e10, true, false);
    read.number("run", "sample_interval", scene.sample_interval, 0.0, 1e10, true, false);
    read.number("run", "profile_bin_width", scene.profile_bin_width, 0.0, 1e6, true, false);
    read.integer("run", "seed", scene.seed, 0, std::numeric_limits<std::int64_t>::max());
    read.integer("run", "realization", scene.realization, 0,
                 std::numeric_limits<std::int64_t>::max());
}

void read_gravity_step(SceneReader& read, Scene& scene) {
    if (read.has_table("gravity_step")) {
        GravityStep step;
        step.time = -1.0;
        step.delta = std::numeric_limits<double>::quiet_NaN();
        read.number("gravity_step", "time", step.time, 0.0, 1e10);
        read.number("gravity_step", "delta", step.delta, -1e3, 1e3);
        if (!read.find("gravity_step", "time"))
            read.fail("gravity_step.time", "(missing)", "required when [gravity_step] is given");
        if (!read.find("gravity_step", "delta"))
            read.fail("gravity_step.delta", "(missing)", "required when [gravity_step] is given");
        scene.gravity_step = step;
    }
}

void read_collapse_and_numerics(SceneReader& read, Scene& scene) {
    read.number("collapse", "tc_model_time", scene.tc_model_time, 0.0, 1.0);
    read.number("collapse", "watchdog_interval", scene.watchdog_interval, 0.0, 1.0, true, false);
    read.integer("collapse", "watchdog_collisions", scene.watchdog_collisions, 10,
                 1'000'000'000'000);

    read.number("numerics", "cell_size", scene.cell_size, 0.0, 1e6, false, false,
                "0 (automatic) or [1, 1e6]");
    if (scene.cell_size > 0.0 && scene.cell_size < 1.0)
        read.fail("numerics.cell_size", format_number(scene.cell_size),
                  "valid range 0 (automatic) or [1, 1e6]: a cell narrower than a disk "
                  "would miss contacts");
    read.number("numerics", "grid_height", scene.grid_height, 0.0, 1e9);
}

void require_fields(SceneReader& read) {
    auto required = [&](const char* table, const char* key) {
        if (!read.find(table, key))
            read.fail(std::string(table) + "." + key, "(missing)", "required field");
    };
    required("system", "particles");
    required("system", "width");
    required("system", "gravity");
    required("run", "duration");
}

// The relations between fields, once each field is within its own range.
void check_relations(SceneReader& read, const Scene& scene) {
    if (scene.gravity == 0.0 && !scene.top_wall_height)
        read.fail("system.gravity", "0",
                  "g = 0 needs a top wall (system.top_wall_height), "
                  "or the disks fly away: valid range (0, 1e3]");
    const double cell_size = cell_size_for(scene); // the automatic size always fits
    if (scene.width < min_cells_across * cell_size)
        read.fail(
            "system.width", format_number(scene.width),
            "the cell list needs at least 4 cells across: valid range [4 * numerics.cell_size = " +
                format_number(min_cells_across * cell_size) + ", 1e7]");
    if (scene.duration / scene.sample_interval > 1e8)
        read.fail("run.sample_interval", format_number(scene.sample_interval),
                  "at most 1e8 samples per run: valid range [run.duration / 1e8 = " +
                      format_number(scene.duration / 1e8) + ", run.duration]");
    if (scene.grid_height / cell_size * (scene.width / cell_size) > 1e8)
        read.fail("numerics.grid_height", format_number(scene.grid_height),
                  "at most 1e8 cells: valid range [0, " +
                      format_number(1e8 * cell_size * cell_size / scene.width) + "]");
    if (scene.sample_interval > scene.duration)
        read.fail("run.sample_interval", format_number(scene.sample_interval),
                  "valid range (0, run.duration = " + format_number(scene.duration) + "]");
    if (scene.gravity_step) {
        const auto& step = *scene.gravity_step;
        const double end = scene.equilibration + scene.duration;
        if (step.time > end)
            read.fail("gravity_step.time", format_number(step.time),
                      "valid range [0, run.equilibration + run.duration = " + format_number(end) +
                          "]");
        if (!(scene.gravity + step.delta >= 0.0))
            read.fail("gravity_step.delta", format_number(step.delta),
                      "g + delta must stay >= 0: valid range [" + format_number(-scene.gravity) +
                          ", 1e3]");
        if (scene.gravity + step.delta == 0.0 && !scene.top_wall_height)
            read.fail("gravity_step.delta", format_number(step.delta),
                      "g + delta = 0 needs a top wall");
    }
    if (scene.top_wall_height) {
        // A square lattice of unit spacing must hold the disks (see initial_state.cpp).
        const double rows = std::floor(*scene.top_wall_height - 1.0) + 1.0;
        const double capacity = rows * std::floor(scene.width);
        if (scene.particles > capacity)
            read.fail("system.particles", std::to_string(scene.particles),
                      "too many disks for the box " + format_number(scene.width) + " x " +
                          format_number(*scene.top_wall_height) + ": valid range [1, " +
                          format_number(capacity) + "]");
    }
}

} // namespace

Scene parse_scene(const std::string& toml_text, const std::string& source,
                  const std::vector<SceneOverride>& overrides) {
    toml::table root = parse_toml(toml_text, source);
    for (const auto& change : overrides) apply_override(root, change, source);

    Scene scene;
    scene.source = source;
    SceneReader read(root, source);
    read_system(read, scene);
    read_initial_and_run(read, scene);
    read_gravity_step(read, scene);
    read_collapse_and_numerics(read, scene);
    read.reject_unknown_keys();
    require_fields(read);
    read.throw_if_problems();
    check_relations(read, scene);
    read.throw_if_problems();
    return scene;
}

Scene load_scene(const std::string& path, const std::vector<SceneOverride>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in || !std::filesystem::is_regular_file(path))
        throw ConfigError(path + ": cannot read the scene file (not a readable file)");
    std::ostringstream text;
    text << in.rdbuf();
    Scene scene = parse_scene(text.str(), path, overrides);
    // A relative initial checkpoint is found next to the scene file.
    if (!scene.initial_checkpoint.empty() &&
        std::filesystem::path(scene.initial_checkpoint).is_relative())
        scene.initial_checkpoint =
            (std::filesystem::path(path).parent_path() / scene.initial_checkpoint).string();
    return scene;
}

std::string scene_to_toml(const Scene& scene) {
    toml::table system{
        {"particles", scene.particles},
        {"width", scene.width},
        {"gravity", scene.gravity},
        {"restitution", scene.restitution},
        {"wall_temperature", scene.wall_temperature},
        {"bottom_wall", scene.bottom_wall == BottomWall::thermal ? "thermal" : "elastic"}};
    if (scene.top_wall_height) system.insert("top_wall_height", *scene.top_wall_height);
    toml::table initial{{"area_fraction", scene.initial_area_fraction}};
    if (!scene.initial_checkpoint.empty()) initial.insert("checkpoint", scene.initial_checkpoint);
    toml::table run{{"duration", scene.duration},
                    {"sample_interval", scene.sample_interval},
                    {"profile_bin_width", scene.profile_bin_width},
                    {"seed", static_cast<std::int64_t>(scene.seed)},
                    {"realization", static_cast<std::int64_t>(scene.realization)}};
    // Only when set: the checkpoints of scenes without it keep their bytes.
    if (scene.equilibration > 0.0) run.insert("equilibration", scene.equilibration);
    toml::table root{{"system", system}, {"initial", initial}, {"run", run}};
    if (scene.gravity_step)
        root.insert("gravity_step", toml::table{{"time", scene.gravity_step->time},
                                                {"delta", scene.gravity_step->delta}});
    root.insert("collapse", toml::table{{"tc_model_time", scene.tc_model_time},
                                        {"watchdog_interval", scene.watchdog_interval},
                                        {"watchdog_collisions", scene.watchdog_collisions}});
    root.insert("numerics",
                toml::table{{"cell_size", scene.cell_size}, {"grid_height", scene.grid_height}});
    std::ostringstream out;
    out << root;
    return out.str();
}

} // namespace gfdr
