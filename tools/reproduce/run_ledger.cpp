#include "run_ledger.hpp"

#include "reference_engine/atomic_file.hpp"
#include "reference_engine/run_info.hpp"

#include <array>
#include <ctime>
#include <filesystem>
#include <fstream>

namespace gfdr::reproduce {

namespace {

std::string utc_now(const char* format = "%Y-%m-%dT%H:%M:%SZ") {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::array<char, 32> text{};
    std::strftime(text.data(), text.size(), format, &utc);
    return text.data();
}

// CPU time of every thread of this process so far.
double process_cpu_seconds() {
    timespec cpu{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
    return static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec);
}

} // namespace

RunLedger::RunLedger(const CampaignOptions& options)
    : start_(std::chrono::steady_clock::now()), last_write_(start_),
      cpu_start_(process_cpu_seconds()) {
    std::filesystem::create_directories(options.out + "/runs");
    // The start in the name too: a folder carried to another machine (from golden_data) may
    // meet the same host name and process id again.
    path_ = options.out + "/runs/" + host_and_process() + "-" + utc_now("%Y%m%dT%H%M%SZ") + ".json";
    entry_ = {{"version", version_string()}, {"started", utc_now()},   {"figures", options.figures},
              {"threads", options.threads},  {"ranks", options.ranks}, {"rank", options.rank}};
    write(start_, 0.0, 0, false);
}

void RunLedger::update(double events, int tasks, bool finished) {
    const auto now = std::chrono::steady_clock::now();
    if (finished || now - last_write_ >= std::chrono::minutes(1))
        write(now, events, tasks, finished);
}

void RunLedger::write(std::chrono::steady_clock::time_point now, double events, int tasks,
                      bool finished) {
    last_write_ = now;
    entry_["wall_seconds"] = std::chrono::duration<double>(now - start_).count();
    entry_["cpu_seconds"] = process_cpu_seconds() - cpu_start_;
    entry_["events"] = events;
    entry_["tasks"] = tasks;
    entry_["finished"] = finished;
    entry_["updated"] = utc_now();
    write_file_atomically(path_, entry_.dump(1) + "\n");
}

LedgerTotals read_ledger(const std::string& out) {
    LedgerTotals totals;
    std::error_code missing;
    for (const auto& file : std::filesystem::directory_iterator(out + "/runs", missing)) {
        if (file.path().extension() != ".json") continue;
        std::ifstream in(file.path());
        const auto entry = nlohmann::json::parse(in, nullptr, false);
        if (!entry.is_object()) continue;
        totals.events += entry.value("events", 0.0);
        if (entry.contains("cpu_seconds")) {
            totals.cpu_seconds += entry.value("cpu_seconds", 0.0);
            totals.cpu_timed_events += entry.value("events", 0.0);
        }
        if (entry.value("rank", 0) != 0) continue;
        totals.wall_seconds += entry.value("wall_seconds", 0.0);
        totals.thread_seconds +=
            entry.value("wall_seconds", 0.0) * entry.value("threads", 1) * entry.value("ranks", 1);
        ++totals.runs;
        if (!entry.value("finished", false)) ++totals.unfinished;
    }
    return totals;
}

} // namespace gfdr::reproduce
