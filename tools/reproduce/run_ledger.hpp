// The cost of a campaign spread over sittings. Most sittings end with the campaign killed, and
// timings.json records completed runs only, so every process also keeps its own entry,
// DIR/runs/HOST-PID-START.json (version, start, threads, ranks, its rank's wall seconds, CPU
// seconds, events and tasks so far, finished or not), rewritten at most once a minute and at the
// end: a killed run leaves its cost up to its last minute. CPU seconds (all the process's
// threads) leave out the time a run was paused (SIGSTOP) or waited for a busy core, which wall
// seconds count.
#pragma once

#include "campaign.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace gfdr::reproduce {

class RunLedger {
  public:
    explicit RunLedger(const CampaignOptions& options);
    // `events` and `tasks` of this rank since the run began; not thread-safe (callers hold
    // the progress lock or run between stages).
    void update(double events, int tasks, bool finished = false);

  private:
    void write(std::chrono::steady_clock::time_point now, double events, int tasks, bool finished);
    std::string path_;
    nlohmann::json entry_;
    std::chrono::steady_clock::time_point start_, last_write_;
    double cpu_start_ = 0.0;
};

// The runs/ entries of a campaign folder, summed: wall seconds (rank 0's), thread seconds (rank
// 0's wall seconds x its threads x ranks), events (all ranks'), runs (rank 0's) and how many of
// those did not finish; CPU seconds and the events of the entries that record them (all ranks';
// entries of older builds may have none: docs/CHANGELOG.md).
struct LedgerTotals {
    double wall_seconds = 0.0, thread_seconds = 0.0, events = 0.0;
    double cpu_seconds = 0.0, cpu_timed_events = 0.0;
    int runs = 0, unfinished = 0;
};
LedgerTotals read_ledger(const std::string& out);

} // namespace gfdr::reproduce
