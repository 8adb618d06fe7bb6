#include "staging.hpp"

#include <algorithm>

namespace gfdr::reproduce {
namespace {

// The scenes with work left, the cheapest first; masters alone, the longest first.
std::vector<std::size_t> scene_order(const std::vector<SceneWork>& scenes, bool& masters_only) {
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < scenes.size(); ++k)
        if (scenes[k].master || scenes[k].realizations > 0) order.push_back(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return scenes[a].cost < scenes[b].cost; });
    masters_only = std::all_of(order.begin(), order.end(),
                               [&](std::size_t k) { return scenes[k].realizations == 0; });
    if (masters_only) std::reverse(order.begin(), order.end());
    return order;
}

// Adds up to `count` masters not yet run, in order from `next_master`, to the stage; returns
// the positions (in `order`) of those it added.
std::vector<std::size_t> add_masters(const std::vector<std::size_t>& order,
                                     const std::vector<bool>& ready, std::size_t count,
                                     std::size_t& next_master, std::vector<StageTask>& stage) {
    std::vector<std::size_t> mastered;
    for (; next_master < order.size() && mastered.size() < count; ++next_master)
        if (!ready[next_master]) {
            stage.push_back({order[next_master], std::nullopt});
            mastered.push_back(next_master);
        }
    return mastered;
}

} // namespace

std::vector<std::vector<StageTask>> plan_stages(const std::vector<SceneWork>& scenes,
                                                std::size_t threads) {
    bool masters_only = false;
    const std::vector<std::size_t> order = scene_order(scenes, masters_only);
    const std::size_t workers = masters_only ? order.size() : threads;
    std::vector<bool> ready(order.size()); // its master is done (or had not to run)
    for (std::size_t k = 0; k < order.size(); ++k) ready[k] = !scenes[order[k]].master;

    std::vector<std::vector<StageTask>> stages;
    std::size_t next_master = 0;
    for (std::size_t next = 0; next < order.size();) {
        const SceneWork& scene = scenes[order[next]];
        if (ready[next] && scene.realizations == 0) { // a master that ran in an earlier stage
            ++next;
            continue;
        }
        std::vector<StageTask> stage;
        const bool realizations = ready[next];
        const auto mastered =
            add_masters(order, ready, realizations ? 1 : workers, next_master, stage);
        if (realizations) {
            for (std::size_t i = 0; i < scene.realizations; ++i) stage.push_back({order[next], i});
            ++next;
        }
        for (std::size_t k : mastered) ready[k] = true;
        stages.push_back(std::move(stage));
    }
    return stages;
}

} // namespace gfdr::reproduce
