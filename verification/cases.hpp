// The verification cases: each runs the smallest scene that tests its claim and returns its
// checks (with power checks), tables and notes.
#pragma once

#include "measure/check.hpp"
#include "measure/progress.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gfdr::verify {

enum class Scale { quick, full };

// A case's options: its scale and seed, and how its measurements run (threads, quiet).
struct CaseOptions : RunOptions {
    Scale scale = Scale::quick;
    std::uint64_t seed = 1;
};

struct CaseInfo {
    std::string name;
    std::string claim;     // one line: what the case shows
    std::string full_cost; // what --scale full costs, said before it runs
    std::function<CaseResult(const CaseOptions&)> run;
};

const std::vector<CaseInfo>& all_cases();

// Total false-failure rate of one case (all its checks together): 1e-3, so that the six cases
// at fixed seeds fail by chance with probability < 1%.
inline constexpr double case_false_failure_rate = 1e-3;

} // namespace gfdr::verify
