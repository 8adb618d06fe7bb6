// Provenance of a paper-scale campaign: its kept results must come from committed code, so a
// build of a tree with uncommitted changes (git describe ... -dirty) may write into one only when
// told to, and the report then names the versions that did.
#pragma once

#include "plan.hpp"

#include <optional>
#include <string>
#include <vector>

namespace gfdr::reproduce {

inline bool is_dirty_version(const std::string& version) {
    const std::string suffix = "-dirty";
    return version.size() >= suffix.size() &&
           version.compare(version.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Why this build may not write into a campaign of `scale`, or nothing if it may.
inline std::optional<std::string> dirty_tree_refusal(CampaignScale scale,
                                                     const std::string& version, bool allow_dirty) {
    if (scale != CampaignScale::paper || allow_dirty || !is_dirty_version(version)) return {};
    return "this build (" + version +
           ") has uncommitted changes: a paper-scale campaign's results must come from a "
           "committed version (commit and rebuild, or pass --allow-dirty, which REPORT.md then "
           "names)";
}

inline std::vector<std::string> dirty_versions(const std::vector<std::string>& versions) {
    std::vector<std::string> dirty;
    for (const std::string& v : versions)
        if (is_dirty_version(v)) dirty.push_back(v);
    return dirty;
}

} // namespace gfdr::reproduce
