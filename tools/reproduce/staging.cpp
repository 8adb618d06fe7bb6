#include "staging.hpp"

#include <algorithm>

namespace gfdr::reproduce {

std::vector<std::vector<StageTask>> plan_stages(const std::vector<SceneWork>& scenes,
                                                std::size_t threads) {
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < scenes.size(); ++k)
        if (scenes[k].master || scenes[k].realizations > 0) order.push_back(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return scenes[a].cost < scenes[b].cost; });
    const bool masters_only = std::all_of(
        order.begin(), order.end(), [&](std::size_t k) { return scenes[k].realizations == 0; });
    if (masters_only) std::reverse(order.begin(), order.end());
    const std::size_t workers = masters_only ? order.size() : threads;
    std::vector<bool> ready(order.size());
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
        std::vector<std::size_t> mastered;
        const bool realizations = ready[next];
        for (; next_master < order.size() && mastered.size() < (realizations ? 1 : workers);
             ++next_master)
            if (!ready[next_master]) {
                stage.push_back({order[next_master], std::nullopt});
                mastered.push_back(next_master);
            }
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
