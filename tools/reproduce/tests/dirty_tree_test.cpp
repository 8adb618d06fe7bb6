// A paper-scale campaign refuses a build with uncommitted changes unless told, and names it.
#include "../dirty_tree.hpp"

#include <gtest/gtest.h>

namespace gfdr::reproduce {
namespace {

TEST(DirtyTree, APaperCampaignRefusesUncommittedCodeUnlessAllowed) {
    const auto refusal = dirty_tree_refusal(CampaignScale::paper, "85e3e8d-dirty", false);
    ASSERT_TRUE(refusal.has_value());
    EXPECT_NE(refusal->find("85e3e8d-dirty"), std::string::npos);
    EXPECT_NE(refusal->find("--allow-dirty"), std::string::npos);
    EXPECT_FALSE(dirty_tree_refusal(CampaignScale::paper, "85e3e8d-dirty", true));
    EXPECT_FALSE(dirty_tree_refusal(CampaignScale::paper, "85e3e8d", false));
    EXPECT_FALSE(dirty_tree_refusal(CampaignScale::paper, "v1.0-3-g85e3e8d", false));
    // Previews and test campaigns are not kept as results.
    EXPECT_FALSE(dirty_tree_refusal(CampaignScale::preview, "85e3e8d-dirty", false));
    EXPECT_FALSE(dirty_tree_refusal(CampaignScale::tiny, "85e3e8d-dirty", false));
}

TEST(DirtyTree, TheReportNamesTheDirtyVersions) {
    EXPECT_EQ(dirty_versions({"a1", "b2-dirty", "c3", "dirty", "d4-dirty"}),
              (std::vector<std::string>{"b2-dirty", "d4-dirty"}));
    EXPECT_TRUE(dirty_versions({"a1", "b2"}).empty());
}

} // namespace
} // namespace gfdr::reproduce
