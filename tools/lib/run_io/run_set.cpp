#include "run_set.hpp"

#include "reference_engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <utility>

namespace gfdr::analysis {

namespace {

using nlohmann::json;

json without(const json& scene, std::initializer_list<const char*> keys) {
    json copy = scene;
    for (const char* k : keys) copy.erase(k);
    return copy;
}

// The first key whose value differs (for the error message).
std::string first_difference(const json& a, const json& b) {
    for (auto it = a.begin(); it != a.end(); ++it)
        if (!b.contains(it.key()) || b.at(it.key()) != it.value())
            return it.key() + " (" + it.value().dump() + " vs " +
                   (b.contains(it.key()) ? b.at(it.key()).dump() : std::string("absent")) + ")";
    for (auto it = b.begin(); it != b.end(); ++it)
        if (!a.contains(it.key())) return it.key() + " (absent vs " + it.value().dump() + ")";
    return "?";
}

void require_same(const json& a, const json& b, const RunDirectory& run_a,
                  const RunDirectory& run_b, const char* what) {
    if (a != b)
        throw gfdr::ConfigError("runs " + run_a.path.string() + " and " + run_b.path.string() +
                                " are not " + what + ": scene." + first_difference(a, b) +
                                " differs");
}

void check_group(const std::vector<RunDirectory>& group, const std::string& name) {
    if (group.size() == 1)
        throw gfdr::ConfigError("only 1 " + name + " (" + group.front().path.string() +
                                "): need at least 2 realizations for an error bar");
    // A copied run is not a new realization: (seed, realization) must be unique in a group.
    std::set<std::pair<std::string, std::string>> seen;
    for (const RunDirectory& r : group) {
        const json& s = r.scene.json;
        if (!s.contains("seed") && !s.contains("realization")) continue;
        const auto id =
            std::make_pair(s.value("seed", json()).dump(), s.value("realization", json()).dump());
        if (!seen.insert(id).second)
            throw gfdr::ConfigError(r.path.string() + ": another " + name + " has the same seed " +
                                    id.first + " and realization " + id.second +
                                    " (a copied run is not a new realization)");
    }
    for (std::size_t i = 1; i < group.size(); ++i)
        require_same(without(group[0].scene.json, {"seed", "realization"}),
                     without(group[i].scene.json, {"seed", "realization"}), group[0], group[i],
                     "realizations of the same scene");
}

// The scene of a step run with |dg| for dg (and no seed or realization): equal for the +dg and
// -dg runs of one protocol.
json unsigned_step_scene(const RunDirectory& run) {
    json scene = without(run.scene.json, {"seed", "realization"});
    scene["gravity_step"]["delta"] = std::fabs(run.scene.gravity_step->delta);
    return scene;
}

// Realization order: scene.realization, then seed, then the path.
void sort_by_realization(std::vector<RunDirectory>& group) {
    const auto key = [](const RunDirectory& r) {
        return std::make_tuple(r.scene.json.value("realization", json()),
                               r.scene.json.value("seed", json()), r.path.string());
    };
    std::stable_sort(group.begin(), group.end(),
                     [&](const RunDirectory& a, const RunDirectory& b) { return key(a) < key(b); });
}

} // namespace

json physical_scene(const json& scene) {
    return without(scene, {"seed", "realization", "equilibration", "duration", "sample_interval",
                           "gravity_step"});
}

std::vector<const RunDirectory*> RunSet::steps() const {
    std::vector<const RunDirectory*> out;
    for (const auto* group : {&plus, &minus})
        for (const RunDirectory& r : *group) out.push_back(&r);
    return out;
}

const RunDirectory& RunSet::any() const {
    if (!stationary.empty()) return stationary.front();
    return plus.empty() ? minus.front() : plus.front();
}

RunSet group_runs(std::vector<RunDirectory> runs) {
    if (runs.empty()) throw gfdr::ConfigError("no run directories given");
    std::set<std::filesystem::path> seen_paths;
    for (const RunDirectory& r : runs)
        if (!seen_paths.insert(std::filesystem::weakly_canonical(r.path)).second)
            throw gfdr::ConfigError(r.path.string() + ": run directory given twice");
    for (std::size_t i = 1; i < runs.size(); ++i)
        require_same(physical_scene(runs[0].scene.json), physical_scene(runs[i].scene.json),
                     runs[0], runs[i], "of the same physical scene");
    RunSet set;
    for (RunDirectory& r : runs) {
        const auto& step = r.scene.gravity_step;
        (!step ? set.stationary : step->delta > 0 ? set.plus : set.minus).push_back(std::move(r));
    }
    for (auto* group : {&set.stationary, &set.plus, &set.minus}) sort_by_realization(*group);
    check_group(set.stationary, "stationary run");
    check_group(set.plus, "gravity-step run with dg > 0");
    check_group(set.minus, "gravity-step run with dg < 0");
    if (!set.plus.empty() && !set.minus.empty())
        require_same(unsigned_step_scene(set.plus.front()), unsigned_step_scene(set.minus.front()),
                     set.plus.front(), set.minus.front(),
                     "+dg and -dg steps of one protocol (equal but for the sign of dg)");
    return set;
}

} // namespace gfdr::analysis
