#include "../staging.hpp"

#include <gtest/gtest.h>

#include <string>

namespace gfdr::reproduce {
namespace {

// A stage as text: "A" the master of scene 0, "a0" its realization 0, scenes lettered by index.
std::vector<std::string> text(const std::vector<std::vector<StageTask>>& stages) {
    std::vector<std::string> out;
    for (const auto& stage : stages) {
        std::string s;
        for (const StageTask& t : stage) {
            if (!s.empty()) s += ' ';
            // Appended piece by piece: GCC 12 sees a false overlap in string + string here.
            s += static_cast<char>((t.realization ? 'a' : 'A') + t.scene);
            if (t.realization) s += std::to_string(*t.realization);
        }
        out.push_back(s);
    }
    return out;
}

using Stages = std::vector<std::string>;

TEST(Staging, MastersAloneRunInOneStageLongestFirst) {
    EXPECT_EQ(text(plan_stages({{true, 0, 2.0}, {true, 0, 5.0}, {true, 0, 1.0}}, 2)),
              Stages({"B A C"}));
}

TEST(Staging, MastersFillTheThreadsThenEachSceneRunsBesideTheNextMaster) {
    // Cheapest first: b (cost 1), then a (2), then c (3). Two threads: the first stage runs two
    // masters; each scene's realizations then run beside the next master still to run.
    EXPECT_EQ(text(plan_stages({{true, 2, 2.0}, {true, 3, 1.0}, {true, 1, 3.0}}, 2)),
              Stages({"B A", "C b0 b1 b2", "a0 a1", "c0"}));
}

TEST(Staging, ADoneMasterLetsItsRealizationsStartAtOnce) {
    EXPECT_EQ(text(plan_stages({{false, 2, 1.0}, {true, 1, 2.0}}, 4)), Stages({"B a0 a1", "b0"}));
}

TEST(Staging, ScenesWithNothingLeftHaveNoTask) {
    EXPECT_EQ(text(plan_stages({{false, 0, 0.0}, {false, 2, 1.0}}, 2)), Stages({"b0 b1"}));
    EXPECT_TRUE(plan_stages({{false, 0, 0.0}}, 2).empty());
    EXPECT_TRUE(plan_stages({}, 2).empty());
}

TEST(Staging, EqualCostsKeepTheirOrder) {
    EXPECT_EQ(text(plan_stages({{false, 1, 1.0}, {false, 1, 1.0}}, 2)), Stages({"a0", "b0"}));
}

} // namespace
} // namespace gfdr::reproduce
